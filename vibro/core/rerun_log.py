"""Recordings for the rerun viewer: machine geometry, body motion, springs and signals.

Entities:

* ``/world/<body>`` -- body pose over time (world frame), geoms below it as meshes
  (``/world/<body>/<geom>``) with their pose relative to the body;
* ``/world/springs`` -- one line strip per tendon per 3D frame;
* ``/signals/<group>/<instance>`` -- scalar series, e.g. ``/signals/gap_mm/magnet``.

Everything goes to the stream passed in; the global rerun stream is never used.
"""

from __future__ import annotations

import re
import uuid

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb
import trimesh

from vibro.core.simulation import Record
from vibro.core.machine import axis_and_normal

TIMELINE = "sim_time"
WORLD = "/world"
SPRINGS = "/world/springs"
DISPLAY_NOTE = "/world/display_scale"
VISIBLE_GROUPS = 3  # geoms of groups 0..2 are drawn (MuJoCo's default visible groups)
DEFAULT_RGBA = (0.5, 0.5, 0.5, 1.0)  # MuJoCo's geom rgba when none is given
PLANE_THICKNESS = 0.005  # [m] planes are drawn as boxes this thick, top face on the plane

#: signal name (after ``<instance>.``) -> (group, factor to the group's unit[, sub-entity])
SIGNALS = {
    "gap_m": ("gap_mm", 1e3),
    "flux_wb": ("flux_mwb", 1e3),
    "current_a": ("current_a", 1.0),
    "force_n": ("force_n", 1.0),
    "supply_voltage_v": ("voltage_v", 1.0),
    "speed_hz": ("rotor_speed_hz", 1.0),
    "torque_nm": ("rotor_torque_nm", 1.0),
    "setpoint_double_amplitude_mm": ("controller_amplitude_mm", 1.0, "setpoint"),
    "double_amplitude_mm": ("controller_amplitude_mm", 1.0, "measured"),
    "frequency_hz": ("controller_frequency_hz", 1.0),
    "voltage_v": ("controller_voltage_v", 1.0),
    "phase_deg": ("controller_phase_deg", 1.0),
}
#: reference-point signals of a hand-arm model, "<point>_<axis>_<unit>" -> (group, factor)
POINT_SIGNAL = re.compile(r"^(handle|m\d)_([xyz])_(m|m_s|m_s2)$")
POINT_GROUPS = {"m_s2": ("point_acceleration_m_s2", 1.0), "m_s": ("point_velocity_m_s", 1.0),
                "m": ("point_displacement_mm", 1e3)}
ALONG, ACROSS = "trough_along_mm", "trough_across_mm"
#: group -> title of its plot, in display order
TITLES = {
    "gap_mm": "air gap [mm]",
    "flux_mwb": "flux [mWb]",
    "current_a": "current [A]",
    "force_n": "force [N]",
    "voltage_v": "supply voltage [V]",
    ALONG: "trough along the exciter axis [mm]",
    ACROSS: "trough across the exciter axis [mm]",
    "rotor_speed_hz": "rotor speed [Hz]",
    "rotor_torque_nm": "motor torque [N m]",
    "phase_difference_deg": "rotor phase difference [deg]",
    "transport": "transport velocity, mean over a period [mm/s]",
    "mass_flow": "mass flow, mean over a period [kg/h]",
    "point_acceleration_m_s2": "hand-arm reference points: acceleration [m/s^2]",
    "point_velocity_m_s": "hand-arm reference points: velocity [m/s]",
    "point_displacement_mm": "hand-arm reference points: displacement [mm]",
    "controller_amplitude_mm": "controller: setpoint and measured double amplitude [mm]",
    "controller_frequency_hz": "controller: supply frequency [Hz]",
    "controller_voltage_v": "controller: supply voltage, RMS [V]",
    "controller_phase_deg": "controller: displacement behind the pull [deg]",
}


# ---------------------------------------------------------------------------------------------
# stream and layout


def open_stream(application: str = "vibro", save: str | None = None, spawn: bool = False,
                recording_id: str | None = None, channels: list[str] | None = None) -> rr.RecordingStream:
    """A new recording stream, writing to ``save`` (.rrd) and/or a spawned viewer.

    Without ``recording_id`` every stream gets a fresh one, so two runs in one
    process stay two recordings. ``channels`` (a Record's) trims the layout to
    the plots that will have data.
    """
    rec = rr.RecordingStream(application, recording_id=recording_id or str(uuid.uuid4()))
    layout = blueprint(channels)
    if save and spawn:
        rec.spawn(connect=False)
        rec.set_sinks(rr.FileSink(str(save)), rr.GrpcSink(), default_blueprint=layout)
    elif save:
        rec.save(str(save), default_blueprint=layout)
    elif spawn:
        rec.spawn(default_blueprint=layout)
    from vibro.core.versions import versions

    rec.send_property("versions", rr.AnyValues(**versions()))   # vibro, mujoco, numpy, python
    return rec


def close(rec: rr.RecordingStream) -> None:
    """Flush and detach the sinks; a saved .rrd is then complete (footer included)."""
    rec.flush()
    rec.disconnect()


def signal_groups(channels: list[str] | None, trough: str = "trough", extra: tuple[str, ...] = ()) -> list[str]:
    """Plot groups the channels (and the extra series) feed, in display order (all without channels)."""
    if channels is None:
        return list(TITLES)
    present = {group[0] for group in (_group(c.partition(".")[2]) for c in channels) if group}
    present |= set(extra)
    if all(f"{trough}.pos_{c}_m" in channels for c in "xyz"):
        present |= {ALONG, ACROSS}
    return [g for g in TITLES if g in present]


def blueprint(channels: list[str] | None = None, exaggerate: float = 1.0, trough: str = "trough",
              along_across: bool = True, extra: tuple[str, ...] = ()) -> rrb.Blueprint:
    """3D view of /world on the left, one time-series plot per signal group on the right."""
    groups = [g for g in signal_groups(channels, trough, extra) if along_across or g not in (ALONG, ACROSS)]
    world = rrb.Spatial3DView(origin=WORLD, name=_world_title(exaggerate))
    if not groups:
        return rrb.Blueprint(world)
    plots = rrb.Vertical(*[rrb.TimeSeriesView(origin=f"/signals/{g}", name=TITLES[g]) for g in groups])
    return rrb.Blueprint(rrb.Horizontal(world, plots, column_shares=[3, 2]))


def _world_title(exaggerate: float) -> str:
    return "machine" if exaggerate == 1 else f"machine (displacements x{exaggerate:g})"


def _scale_note(exaggerate: float) -> str:
    if exaggerate == 1:
        return "3D motion at true scale."
    return (f"3D motion exaggerated x{exaggerate:g}: body displacements and rotations from the first "
            "frame, and the spring end points, are scaled; plotted signals are true scale.")


# ---------------------------------------------------------------------------------------------
# static geometry


def log_model(rec: rr.RecordingStream, model: mujoco.MjModel) -> None:
    """World geometry: every geom of group < 3 as a mesh under its body, plus the bodies' rest pose."""
    rec.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for g in range(model.ngeom):
        if model.geom_group[g] >= VISIBLE_GROUPS or is_particle(model, int(model.geom_bodyid[g])):
            continue
        mesh = geom_mesh(model, g)
        rgba = geom_rgba(model, g)
        if mesh is None or rgba[3] <= 0:
            continue
        path = f"{body_path(model, int(model.geom_bodyid[g]))}/{_part(model.geom(g).name or f'geom_{g}')}"
        rec.log(path, rr.Transform3D(translation=model.geom_pos[g],
                                     quaternion=rr.Quaternion(xyzw=_xyzw(model.geom_quat[g]))), static=True)
        rec.log(path, rr.Mesh3D(vertex_positions=mesh.vertices, triangle_indices=mesh.faces,
                                vertex_normals=mesh.vertex_normals,
                                albedo_factor=np.round(np.asarray(rgba) * 255).astype(np.uint8)), static=True)
    _log_rest_pose(rec, model)


def _log_rest_pose(rec: rr.RecordingStream, model: mujoco.MjModel) -> None:
    """Body poses at the initial state (keyframe 0, else qpos0) at t = 0, so the model alone shows the machine."""
    data = mujoco.MjData(model)
    if model.nkey > 0:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_kinematics(model, data)
    t0 = [_time_column(np.zeros(1))]
    for b in range(1, model.nbody):
        if is_particle(model, b):
            continue
        rec.send_columns(body_path(model, b), indexes=t0,
                         columns=rr.Transform3D.columns(translation=data.xpos[b][None],
                                                        quaternion=_xyzw(data.xquat[b])[None]))


def geom_mesh(model: mujoco.MjModel, g: int) -> trimesh.Trimesh | None:
    """Triangle mesh of geom ``g`` in its own frame, or None for types not drawn (hfield, sdf)."""
    kind, size = model.geom_type[g], model.geom_size[g]
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_BOX:
        mesh = trimesh.creation.box(extents=2 * size)
    elif kind == T.mjGEOM_PLANE:
        half = [s if s > 0 else 2 * max(model.stat.extent, 1.0) for s in size[:2]]
        mesh = trimesh.creation.box(extents=[2 * half[0], 2 * half[1], PLANE_THICKNESS])
        mesh.apply_translation([0, 0, -PLANE_THICKNESS / 2])
    elif kind == T.mjGEOM_SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    elif kind == T.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size)
    elif kind == T.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1])
    elif kind == T.mjGEOM_CAPSULE:
        mesh = trimesh.creation.capsule(height=2 * size[1], radius=size[0])
    elif kind == T.mjGEOM_MESH:
        mesh = _mujoco_mesh(model, int(model.geom_dataid[g]))
    else:
        return None
    return trimesh.graph.smooth_shade(mesh, angle=np.radians(30))


def _mujoco_mesh(model: mujoco.MjModel, mid: int) -> trimesh.Trimesh:
    v0, nv = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
    f0, nf = model.mesh_faceadr[mid], model.mesh_facenum[mid]
    return trimesh.Trimesh(vertices=model.mesh_vert[v0:v0 + nv], faces=model.mesh_face[f0:f0 + nf], process=False)


def geom_rgba(model: mujoco.MjModel, g: int) -> tuple[float, float, float, float]:
    """Colour as MuJoCo draws it: the material's unless the geom sets its own rgba."""
    rgba = tuple(float(c) for c in model.geom_rgba[g])
    mat = int(model.geom_matid[g])
    if mat >= 0 and np.allclose(rgba, DEFAULT_RGBA):
        return tuple(float(c) for c in model.mat_rgba[mat])
    return rgba


def body_path(model: mujoco.MjModel, b: int) -> str:
    return f"{WORLD}/{_part(model.body(b).name or f'body_{b}')}"


def _part(name: str) -> str:
    return rr.escape_entity_path_part(name)


# ---------------------------------------------------------------------------------------------
# time series


def log_record(rec: rr.RecordingStream, model: mujoco.MjModel, record: Record, axis: np.ndarray | None = None,
               signal_rate_hz: float = 2000.0, exaggerate: float = 1.0, trough: str = "trough",
               extra: dict[str, np.ndarray] | None = None) -> None:
    """Body poses and springs at the record's frame rate, signals decimated to ``signal_rate_hz``.

    ``axis``: world direction of the exciter; with it the trough displacement is
    plotted along it and across it (in the vertical plane through it).
    ``exaggerate``: factor on the bodies' displacements (and rotations) from their
    first frame; 1 is true scale.
    ``extra``: further per-step series by plot group (e.g. ``phase_difference_deg``).
    """
    extra = extra or {}
    log_bodies(rec, model, record, exaggerate)
    log_springs(rec, model, record, exaggerate)
    log_signals(rec, record, axis, signal_rate_hz, trough)
    if extra and len(record.time):
        step = decimation(record, signal_rate_hz)
        for group, values in extra.items():
            _series(rec, f"/signals/{group}/{group}", group, record.time[::step], np.asarray(values)[::step])
    rec.log(DISPLAY_NOTE, rr.TextDocument(_scale_note(exaggerate)), static=True)
    rec.send_blueprint(blueprint(record.channels, exaggerate, trough, along_across=axis is not None,
                                 extra=tuple(extra)))
    rec.flush()


def log_bodies(rec: rr.RecordingStream, model: mujoco.MjModel, record: Record, exaggerate: float = 1.0) -> None:
    """World pose of every body but the world, one row per 3D frame."""
    if len(record.frame_time) == 0:
        return
    pos = exaggerated(record.body_pos, exaggerate)
    quat = exaggerated_rotation(record.body_quat, exaggerate)
    times = [_time_column(record.frame_time)]
    for b in range(1, min(model.nbody, pos.shape[1])):
        rec.send_columns(body_path(model, b), indexes=times,
                         columns=rr.Transform3D.columns(translation=pos[:, b], quaternion=_xyzw(quat[:, b])))


def is_particle(model: mujoco.MjModel, b: int) -> bool:
    """Bodies of a bulk load (``load/...``) are drawn as points by :func:`log_load`, not as meshes."""
    return (model.body(b).name or "").startswith("load/")


def log_load(rec: rr.RecordingStream, load, record: Record, shift=None, model: mujoco.MjModel | None = None,
             trough: str = "trough") -> None:
    """The bulk load: particles as points coloured by their velocity along the trough (blue
    backwards, grey still, red forwards, full colour at 2x the mean), and the transport
    velocity and mass flow as series (means over one vibration period).

    shift: optional callable t -> (3,) world displacement added to the points (the lab-frame
    motion of a kinematically driven trough, whose particles are simulated in its frame);
    with ``model`` the body ``trough`` is moved by it too.
    """
    if load.frames:
        times = np.array([f[0] for f in load.frames])
        speed = np.stack([f[2] for f in load.frames])
        points = np.stack([f[1] for f in load.frames])
        if shift is not None:
            points = points + np.stack([shift(t) for t in times])[:, None, :].astype(np.float32)
        scale = max(float(np.abs(np.mean(speed))) * 2.0, 1e-3)
        colours = _speed_colours(speed.ravel() / scale)
        path = f"{WORLD}/load"
        rec.log(path, rr.Points3D.from_fields(radii=np.asarray(load.top, dtype=np.float32)), static=True)
        rec.send_columns(path, indexes=[_time_column(times)],
                         columns=rr.Points3D.columns(positions=points.reshape(-1, 3), colors=colours)
                         .partition([points.shape[1]] * len(times)))
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, trough) if model is not None else -1
        if shift is not None and body > 0:
            data = mujoco.MjData(model)
            mujoco.mj_kinematics(model, data)
            moved = data.xpos[body] + np.stack([shift(t) for t in times])
            rec.send_columns(body_path(model, body), indexes=[_time_column(times)],
                             columns=rr.Transform3D.columns(translation=moved,
                                                            quaternion=np.tile(_xyzw(data.xquat[body]), (len(times), 1))))
    if len(record.time) == 0:
        return
    name = load.name
    dt = float(record.time[1] - record.time[0]) if len(record.time) > 1 else 1.0
    period = max(1, int(round(getattr(load, "period_s", 0.02) / dt)))
    kernel = np.ones(period) / period
    velocity = np.convolve(record[f"{name}.velocity_m_s"], kernel, mode="valid") * 1e3
    passed = record[f"{name}.passed_mass_kg"]
    flow = (passed[period:] - passed[:-period]) / (period * dt) * 3600.0
    step = max(1, period // 4)
    t = record.time[period - 1::step][:len(velocity[::step])]
    _series(rec, "/signals/transport/velocity_mm_s", "transport velocity [mm/s]", t, velocity[::step])
    t = record.time[period::step][:len(flow[::step])]
    _series(rec, "/signals/mass_flow/kg_h", "mass flow [kg/h]", t, flow[::step])
    rec.send_blueprint(blueprint(record.channels, extra=("transport", "mass_flow")))
    rec.flush()


def _speed_colours(relative: np.ndarray) -> np.ndarray:
    """RGB: grey at 0, towards red for +1 and blue for -1 (clipped)."""
    r = np.clip(relative, -1.0, 1.0)[:, None]
    grey = np.array([150, 150, 150], dtype=float)
    red, blue = np.array([220, 40, 30], dtype=float), np.array([40, 80, 220], dtype=float)
    colours = np.where(r >= 0, grey + r * (red - grey), grey - r * (blue - grey))
    return np.round(colours).astype(np.uint8)


def log_trajectories(rec: rr.RecordingStream, paths: dict[str, np.ndarray], exaggerate: float = 1.0) -> None:
    """Static line strips of point trajectories (n, 3) [m] under /world/trajectories, scaled by
    ``exaggerate`` about each path's mean point (sub-millimetre paths are invisible otherwise)."""
    for name, points in paths.items():
        centre = points.mean(axis=0)
        rec.log(f"{WORLD}/trajectories/{_part(name)}",
                rr.LineStrips3D([centre + exaggerate * (points - centre)], radii=0.002, colors=[[220, 40, 40]]),
                static=True)


def log_springs(rec: rr.RecordingStream, model: mujoco.MjModel, record: Record, exaggerate: float = 1.0) -> None:
    """Tendon paths as line strips, one strip per tendon per 3D frame."""
    ids, counts = tendon_points(model, record.wrap_pos.shape[1])
    if not ids or len(record.frame_time) == 0:
        return
    points = exaggerated(record.wrap_pos, exaggerate)
    if len(set(counts)) == 1:
        strips = points.reshape(-1, counts[0], 3)
    else:
        ends = np.cumsum(counts)
        strips = [frame[e - n:e] for frame in points for n, e in zip(counts, ends)]
    rec.log(SPRINGS, rr.LineStrips3D.from_fields(
        radii=model.tendon_width[ids].astype(np.float32),
        colors=np.round(model.tendon_rgba[ids] * 255).astype(np.uint8)), static=True)
    rec.send_columns(SPRINGS, indexes=[_time_column(record.frame_time)],
                     columns=rr.LineStrips3D.columns(strips=strips).partition([len(ids)] * len(points)))


def tendon_points(model: mujoco.MjModel, nwrap: int) -> tuple[list[int], list[int]]:
    """Tendons with a path and their path-point counts, matching ``nwrap`` recorded points.

    Fixed tendons have no path and are left out; ([], []) when the points cannot be split.
    """
    if model.ntendon == 0 or nwrap == 0:
        return [], []
    data = mujoco.MjData(model)
    if model.nkey > 0:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    ids = [t for t in range(model.ntendon) if data.ten_wrapnum[t] >= 2]
    counts = [int(data.ten_wrapnum[t]) for t in ids]
    if sum(counts) == nwrap:
        return ids, counts
    if nwrap == 2 * model.ntendon:
        return list(range(model.ntendon)), [2] * model.ntendon
    return [], []


def log_signals(rec: rr.RecordingStream, record: Record, axis: np.ndarray | None = None,
                signal_rate_hz: float = 2000.0, trough: str = "trough") -> None:
    """Scalar series of the force models and the trough, decimated to about ``signal_rate_hz``."""
    if len(record.time) == 0:
        return
    step = decimation(record, signal_rate_hz)
    times = record.time[::step]
    for channel in record.channels:
        instance, _, signal = channel.partition(".")
        found = _group(signal)
        if found:
            group, factor, part = found
            path = f"/signals/{group}/{_part(instance)}" + (f"/{part}" if part else "")
            _series(rec, path, f"{instance} {part}".strip(), times, record[channel][::step] * factor)
    if axis is not None and all(record.has(f"{trough}.pos_{c}_m") for c in "xyz"):
        along, across = trough_components(record, np.asarray(axis, float), trough)
        _series(rec, f"/signals/{ALONG}/{_part(trough)}", trough, times, along[::step] * 1e3)
        _series(rec, f"/signals/{ACROSS}/{_part(trough)}", trough, times, across[::step] * 1e3)


def _group(signal: str) -> tuple[str, float, str] | None:
    """(plot group, factor to its unit, sub-entity) of a force model's signal, None if not plotted."""
    if signal in SIGNALS:
        return (SIGNALS[signal] + ("",))[:3]
    match = POINT_SIGNAL.match(signal)
    if match:
        return POINT_GROUPS[match[3]] + (f"{match[1]}_{match[2]}",)
    return None


def decimation(record: Record, signal_rate_hz: float) -> int:
    """Keep every n-th step: n = round(1 / (rate * dt)), at least 1 (rate <= 0: every step)."""
    if signal_rate_hz <= 0 or len(record.time) < 2:
        return 1
    dt = (record.time[-1] - record.time[0]) / (len(record.time) - 1)
    return max(1, round(1.0 / (signal_rate_hz * dt)))


def trough_components(record: Record, axis: np.ndarray, trough: str = "trough") -> tuple[np.ndarray, np.ndarray]:
    """Trough displacement from its first sample along ``axis`` and across it in the vertical plane [m]."""
    axis, normal = axis_and_normal(axis)
    pos = np.column_stack([record[f"{trough}.pos_{c}_m"] for c in "xyz"])
    rel = pos - pos[0]
    return rel @ axis, rel @ normal


def _series(rec: rr.RecordingStream, path: str, name: str, times: np.ndarray, values: np.ndarray) -> None:
    rec.log(path, rr.SeriesLines(names=name), static=True)
    rec.send_columns(path, indexes=[_time_column(times)],
                     columns=rr.Scalars.columns(scalars=values))


# ---------------------------------------------------------------------------------------------
# exaggerated motion


def exaggerated(points: np.ndarray, factor: float) -> np.ndarray:
    """``points`` (frames, n, 3) with their displacement from the first frame scaled by ``factor``."""
    if factor == 1 or len(points) == 0:
        return points
    return points[0] + factor * (points - points[0])


def exaggerated_rotation(quat: np.ndarray, factor: float) -> np.ndarray:
    """Orientations (frames, n, 4 wxyz) with their rotation from the first frame scaled by ``factor``."""
    if factor == 1 or len(quat) == 0:
        return quat
    out = np.array(quat, dtype=float)
    for f in range(1, len(quat)):
        for b in range(quat.shape[1]):
            out[f, b] = scaled_rotation(quat[0, b], quat[f, b], factor)
    return out


def scaled_rotation(rest: np.ndarray, now: np.ndarray, factor: float) -> np.ndarray:
    """rest * exp(factor * log(rest^-1 now)): the rotation from ``rest`` to ``now`` (wxyz) times ``factor``."""
    rotvec = np.zeros(3)
    mujoco.mju_subQuat(rotvec, np.asarray(now, dtype=float), np.asarray(rest, dtype=float))  # rest * exp(rotvec) = now
    out = np.array(rest, dtype=float)
    mujoco.mju_quatIntegrate(out, rotvec, factor)
    return out


def _time_column(seconds: np.ndarray) -> rr.TimeColumn:
    """``sim_time`` column, rounded to the nanosecond (summed time steps drift by ~1e-16 s)."""
    return rr.TimeColumn(TIMELINE, duration=np.round(np.asarray(seconds) * 1e9).astype("timedelta64[ns]"))


def _xyzw(q: np.ndarray) -> np.ndarray:
    """MuJoCo wxyz -> rerun xyzw."""
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)
