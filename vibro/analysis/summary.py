"""The run summary of a feeder: amplitudes, frequency, phase, current, force, energy.

All figures except ``gap_min_mm`` and ``impacts`` (whole run) are taken over the
detected steady segment, a whole number of windows of two supply periods (so a
25/50 subharmonic is a whole number of its own periods too).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.analysis import periodic, transport
from vibro.analysis.operator_exposure import summarize_exposure
from vibro.core.scene import Scene
from vibro.core.machine import axis_and_normal, bulk_load
from vibro.core.simulation import Record
from vibro.analysis.trajectory import planar_shape
from vibro.analysis.vibrators import rotation_about, summarize_vibrators

G = 9.81  # standard gravity used in the throw number [m/s^2]


def summarize(scene: Scene, rec: Record, axis: np.ndarray | None) -> dict:
    """JSON-ready summary of one run (SI-derived units in the key names).

    If the exciter is switched off during the run (``switch_off_s``), the figures are those of
    the part before, and ``free_decay`` describes the decay after it.
    """
    exciter = scene.force(scene.machine["exciter"])
    off = exciter.p.get("switch_off_s", math.inf) if exciter is not None else math.inf
    if len(rec.time) and rec.time[0] < off < rec.time[-1]:
        out = _summarize(scene, rec.until(off), axis)
        out["duration_s"] = float(rec.total_steps * float(scene.model.opt.timestep))
        gap = rec[f"{exciter.name}.gap_m"][int(np.searchsorted(rec.time, off)):] if rec.has(f"{exciter.name}.gap_m") else None
        out["free_decay"] = periodic.free_decay(-gap, float(scene.model.opt.timestep)) if gap is not None else None
        out["switch_off_s"] = off
        return out
    return _summarize(scene, rec, axis)


def _summarize(scene: Scene, rec: Record, axis: np.ndarray | None) -> dict:
    out = _summarize_machine(scene, rec, axis)
    load = bulk_load(scene)
    if load is not None:
        rotors = out.get("rotor_speed_hz")   # a machine driven by unbalanced vibrators
        out["load"] = summarize_load(scene, load, rec, float(np.mean(rotors)) if rotors else None)
        out["load"].update(load.summary())
    out.update(summarize_parts(scene, rec, out))
    out.update(summarize_exposure(scene, rec))
    return out


def summarize_parts(scene: Scene, rec: Record, out: dict) -> dict:
    """Figures of the parts that report on their own motion (force models with ``report``), at
    the exciter's frequency over the load's transport window, or the second half of the run."""
    exciter = scene.force(scene.machine["exciter"])
    frequency = exciter.p.get("frequency_hz") if exciter is not None else None
    parts = [f for f in scene.forces if hasattr(f, "report")]
    if not parts or not frequency or len(rec.time) < 4:
        return {}
    span = out.get("load", {}).get("transport_window_s")
    seg = rec.steps(span) if span else slice(len(rec.time) // 2, len(rec.time))
    channel = f"{exciter.name}.displacement_normal_m"
    normal = rec[channel] if rec.has(channel) else None
    dt = float(scene.model.opt.timestep)
    return {f.name: f.report(rec, seg, dt, frequency, normal) for f in parts}


def summarize_load(scene: Scene, load, rec: Record, frequency_hz: float | None = None) -> dict:
    """Transport figures of the bulk load at the vibration frequency ``frequency_hz`` (default:
    the exciter's ``frequency_hz``; for unbalanced vibrators, their measured speed)."""
    dt = float(scene.model.opt.timestep)
    exciter = scene.force(scene.machine["exciter"])
    frequency = frequency_hz or (exciter.p.get("frequency_hz") if exciter is not None else None)
    if not frequency:
        return {"error": f"no exciter frequency (machine.exciter = {scene.machine['exciter']!r})"}
    origin, axes = load.initial_frame
    tilt = math.atan2(-axes[2, 0], axes[0, 0])  # +x running downhill: alpha > 0
    local = None
    if rec.has(f"{exciter.name}.displacement_normal_m"):
        normal = rec[f"{exciter.name}.displacement_normal_m"]
    else:
        middle = float(np.nanmedian(load.snap_local[0])) if load.snap_local else 0.0
        local = bottom_point_motion(scene, rec, origin, axes, middle)
        normal = local[:, 2] if local is not None else None
    out = transport.summarize_transport(load, rec, dt, frequency, tilt, normal, float(exciter.p.get("ramp_s", 0.0)))
    out["trough_tilt_deg"] = math.degrees(tilt)
    out["load_threads"] = load.bed.threads
    out.update(transport.throw_height(out.get("throw_number"), frequency, load.wall_height_m))
    if local is not None:
        out.update(transport.local_vibration(local[:, [0, 2]], dt, frequency))
        window = rec.steps(out["transport_window_s"])
        for section in out.get("section_profile", []):   # the trough's motion under each section
            centre = (section["from_mm"] + section["to_mm"]) / 2e3
            motion = bottom_point_motion(scene, rec, origin, axes, centre)[window]
            section.update(transport.local_vibration(motion[:, [0, 2]], dt, frequency))
            section.update(transport.throw_number(motion[:, 2], dt, frequency, tilt))
    return out


def bottom_point_motion(scene: Scene, rec: Record, origin: np.ndarray, axes: np.ndarray,
                        along_m: float) -> np.ndarray | None:
    """Displacement (trough axes, per step) of the bottom point ``along_m`` from the inlet end on
    the trough's centre line: the motion the material there feels, rocking included."""
    body = scene.machine["trough"]
    if not rec.has(f"{body}.quat_w"):
        return None
    pos = trough_positions(scene, rec)
    quat = np.column_stack([rec[f"{body}.quat_{c}"] for c in "wxyz"])
    point = origin + axes @ np.array([along_m, 0.0, 0.0])
    rot0 = np.empty(9)
    mujoco.mju_quat2Mat(rot0, quat[0])
    arm = rot0.reshape(3, 3).T @ (point - pos[0])            # the point in the trough body's frame
    points = np.empty_like(pos)
    rot = np.empty(9)
    for i, q in enumerate(quat):
        mujoco.mju_quat2Mat(rot, q)
        points[i] = pos[i] + rot.reshape(3, 3) @ arm
    return (points - points[0]) @ axes


def _summarize_machine(scene: Scene, rec: Record, axis: np.ndarray | None) -> dict:
    dt = float(scene.model.opt.timestep)
    out: dict = {
        "scene": str(scene.path),
        "overrides": dict(scene.overrides),
        "duration_s": float(rec.total_steps * dt),
        "timestep_s": dt,
        "steps": rec.total_steps,
        "wall_time_s": rec.wall_time_s,
    }
    if rec.meta.get("record_truncated"):   # a long run: the figures are of its last part
        out["record_from_s"] = rec.meta["record_from_s"]
    name = scene.machine["exciter"]
    exciter = scene.force(name)
    supply_hz = exciter.p.get("frequency_hz") if exciter is not None else None
    out["supply_frequency_hz"] = supply_hz
    if exciter is None or not rec.has(f"{name}.gap_m"):
        out.update(summarize_vibrators(scene, rec))
        out.setdefault("steady_state", False)
        return out
    window = max(2, round(2.0 / supply_hz / dt)) if supply_hz else max(2, round(0.1 / dt))
    gap = rec[f"{name}.gap_m"]
    trough = trough_positions(scene, rec) if axis is not None else None
    steady = _steady(gap, trough, window, axis)
    seg = steady.last(round(periodic.SUMMARY_WINDOW_S / dt))
    out.update(_motion(gap[seg], dt, rec[f"{name}.force_n"][seg], supply_hz))
    if trough is not None:
        out.update(_trough(trough[seg], axis, out["dominant_frequency_hz"]))
        out.update(_trough_in_space(scene, rec, trough[seg], seg))
        out["trajectory"] = planar_shape(trough[seg], axis, dt, supply_hz)
    if rec.has(f"{name}.current_a"):
        current = rec[f"{name}.current_a"][seg]
        out["current_rms_a"] = periodic.rms(current)
        out["current_peak_a"] = float(np.max(np.abs(current)))
    out["force_peak_n"] = float(np.max(rec[f"{name}.force_n"][seg]))
    out["force_min_n"] = float(np.min(rec[f"{name}.force_n"][seg]))   # < 0 with force_peak_n > 0: pulls both ways
    out.update(exciter.summary())
    out["gap_min_mm"] = rec.minimum(f"{name}.gap_m") * 1e3   # over the whole run
    out.update(_energy(rec, name, seg, dt))
    out["steady_state"] = steady.steady
    out["steady_from_s"] = float(rec.time[steady.start])
    out["steady_spread"] = steady.spread
    return out


def trough_positions(scene: Scene, rec: Record) -> np.ndarray | None:
    """World position of the trough body's origin at every step (n, 3) [m], if recorded."""
    body = scene.machine["trough"]
    if not rec.has(f"{body}.pos_x_m"):
        return None
    return np.column_stack([rec[f"{body}.pos_{c}_m"] for c in "xyz"])


def _steady(gap: np.ndarray, trough: np.ndarray | None, window: int, axis: np.ndarray | None) -> periodic.Steady:
    """Steady when both the relative motion and the trough's own motion along the axis have settled."""
    signals = [gap] if trough is None else [gap, trough @ axis]
    return periodic.steady_all(signals, window)


def _motion(gap: np.ndarray, dt: float, force: np.ndarray, supply_hz: float | None) -> dict:
    """Relative trough-reactive-mass motion along the exciter axis: x = -(gap change)."""
    x = -gap
    freqs, xs = periodic.spectrum(x, dt)
    k = periodic.dominant(freqs, xs)
    _, fs = periodic.spectrum(force, dt)
    f_dom = periodic.refine_frequency(freqs, xs, k)
    strongest = np.max(np.abs(fs[1:])) if len(fs) > 1 else 0.0
    phase = periodic.lag_deg(fs[k], xs[k]) if strongest > 0 and abs(fs[k]) > 0.05 * strongest else None
    return {
        "dominant_frequency_hz": f_dom,
        "frequency_ratio": f_dom / supply_hz if supply_hz else None,
        "double_amplitude_mm": float((x.max() - x.min()) * 1e3),
        "phase_deg": phase,
    }


def _trough(pos: np.ndarray, axis: np.ndarray, f_dom: float) -> dict:
    """Trough motion along the exciter axis and across it; throw number (tilt alpha = 0)."""
    axis, normal = axis_and_normal(axis)
    along, across = pos @ axis, pos @ normal
    p2p_along = float(np.ptp(along))
    beta = math.asin(max(-1.0, min(1.0, float(axis[2]))))
    omega = 2 * math.pi * f_dom
    return {
        "trough_double_amplitude_mm": p2p_along * 1e3,
        "trough_normal_double_amplitude_mm": float(np.ptp(across)) * 1e3,
        "vibration_angle_deg": math.degrees(abs(beta)),
        # Gamma = A w^2 sin(beta) / (g cos(alpha)), trough tilt alpha = 0.
        "throw_number": 0.5 * p2p_along * omega**2 * abs(math.sin(beta)) / G,
    }


def _trough_in_space(scene: Scene, rec: Record, pos: np.ndarray, seg: slice) -> dict:
    """The trough's parasitic motion (seed 000 Part I ch. 1): double amplitudes across (world y)
    and vertically (world z), amplitudes of rocking (about y), torsion (about x, the trough's
    length) and yaw (about z) [mm, rad]."""
    body = scene.machine["trough"]
    if not rec.has(f"{body}.quat_w"):
        return {}
    quat = np.column_stack([rec[f"{body}.quat_{c}"][seg] for c in "wxyz"])
    amplitude = {name: 0.5 * float(np.ptp(rotation_about(quat, axis))) for name, axis in
                 (("torsion", np.eye(3)[0]), ("rocking", np.eye(3)[1]), ("yaw", np.eye(3)[2]))}
    return {"transverse_double_amplitude_mm": float(np.ptp(pos[:, 1])) * 1e3,
            "vertical_double_amplitude_mm": float(np.ptp(pos[:, 2])) * 1e3,
            "rocking_amplitude_rad": amplitude["rocking"], "torsion_amplitude_rad": amplitude["torsion"],
            "yaw_amplitude_rad": amplitude["yaw"]}


def _energy(rec: Record, name: str, seg: slice, dt: float) -> dict:
    """Energy balance of the electromagnet over the steady segment (whole periods)."""
    def delta(signal: str) -> float:
        values = rec[f"{name}.{signal}"][seg]
        return float(values[-1] - values[0])

    if not rec.has(f"{name}.energy_in_j"):
        return {}
    e_in, e_r = delta("energy_in_j"), delta("energy_resistive_j")
    e_mech, e_mag = delta("energy_mechanical_j"), delta("magnetic_energy_j")
    span = (seg.stop - 1 - seg.start) * dt
    error = abs(e_in - (e_r + e_mech + e_mag)) / abs(e_in) if e_in else None
    return {
        "electrical_power_w": e_in / span if span else None,
        "resistive_loss_w": e_r / span if span else None,
        "mechanical_power_w": e_mech / span if span else None,
        "energy_balance_error": error,
    }


def value_at(summary: dict, path: str):
    """The summary's value at a dotted path ("load.transport_velocity_mm_s"); KeyError naming the
    first key that is not there."""
    value = summary
    for key in path.split("."):
        if not isinstance(value, dict) or key not in value:
            raise KeyError(key)
        value = value[key]
    return value


