"""Summary of a machine driven by unbalanced vibrators (inertial conveyors, seed 001).

Rotor speeds, their phase difference and whether they run in synchronism, and the
spatial motion of the body: double amplitude along its work direction (the major axis of
the centre of mass's steady trajectory), across it laterally, and the rocking amplitude.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.analysis import periodic
from vibro.core.scene import Scene
from vibro.core.simulation import Record

MOTOR_TYPE = "induction_motor"
SYNC_SPREAD_DEG = 10.0    # phase-difference spread below which the rotors run in synchronism [deg]
SYNC_SPEED_TOL = 1e-3     # relative speed difference allowed in synchronism [-]
MOVING_AXIS = 0.05        # steady-state test: world axes whose swing is at least this share of
                          # the largest (a lateral swing 20 times smaller is contact noise under a load)


def motors(scene: Scene) -> list:
    return [f for f in scene.forces if getattr(type(f), "TYPE", "") == MOTOR_TYPE]


def summarize_vibrators(scene: Scene, rec: Record) -> dict:
    """JSON-ready figures of the rotors and the body, over the detected steady segment."""
    drives = motors(scene)
    if not drives or not rec.has(f"{scene.machine['trough']}.pos_x_m"):
        return {}
    dt = float(scene.model.opt.timestep)
    speeds = [rec[f"{m.name}.speed_hz"] for m in drives]
    mean_speed = float(np.mean(np.abs(speeds[0][len(speeds[0]) // 2:])))
    window = max(2, round(5.0 / max(mean_speed, 1e-3) / dt))  # five rotor periods
    pos = np.column_stack([rec[f"{scene.machine['trough']}.pos_{c}_m"] for c in "xyz"])
    swing = np.ptp(pos[len(pos) // 2:], axis=0)
    moving = [axis for axis in range(3) if swing[axis] >= MOVING_AXIS * swing.max()]
    from vibro.core.machine import bulk_load   # summary imports this module

    loaded = bulk_load(scene) is not None
    steady = periodic.steady_all([pos[:, axis] for axis in moving], window,
                                 periodic.LOADED_TOL if loaded else 0.01)
    seg = steady.last(round(periodic.SUMMARY_WINDOW_S / dt))
    out = {"steady_state": steady.steady, "steady_from_s": float(rec.time[steady.start]),
           "rotor_speed_hz": [float(np.mean(s[seg])) for s in speeds]}
    if len(drives) >= 2:
        out.update(_phase(phase_difference(scene, rec)[seg], out["rotor_speed_hz"]))
    out.update(_body_motion(scene, rec, pos[seg], seg))
    points = fastening_points(scene)
    if points:
        out["point_trajectories"] = point_trajectories(scene, rec, points, seg)
    return out


def fastening_points(scene: Scene) -> list[str]:
    """The moving sites of the scene's bushings (the isolators' fastening points on the body)."""
    return [pair.split(":")[0] for f in scene.forces if getattr(type(f), "TYPE", "") == "bushing"
            for pair in f.p["sites"].replace(",", " ").split()]


def point_positions(scene: Scene, rec: Record, sites: list[str], seg: slice) -> dict[str, np.ndarray]:
    """World positions (n, 3) [m] of sites on the trough body at every step of ``seg``."""
    body = scene.machine["trough"]
    pos = np.column_stack([rec[f"{body}.pos_{c}_m"][seg] for c in "xyz"])
    quat = np.column_stack([rec[f"{body}.quat_{c}"][seg] for c in "wxyz"])
    return {site: pos + np.array([_rotate(q, scene.model.site(site).pos) for q in quat]) for site in sites}


def point_trajectories(scene: Scene, rec: Record, sites: list[str], seg: slice) -> dict:
    """Steady trajectory of body points (seed 001 Fig. 9-10): double amplitudes along the
    conveyor (x), laterally (y) and vertically (z) [mm], and the angle of the trajectory's major
    axis in the vertical longitudinal plane to the horizontal [deg]."""
    out = {}
    for site, world in point_positions(scene, rec, sites, seg).items():
        rel = world - world.mean(axis=0)
        _, _, vt = np.linalg.svd(rel[:, [0, 2]], full_matrices=False)
        major = vt[0] * (1.0 if vt[0][0] >= 0 else -1.0)
        out[site] = {"longitudinal_double_amplitude_mm": float(np.ptp(rel[:, 0]) * 1e3),
                     "lateral_double_amplitude_mm": float(np.ptp(rel[:, 1]) * 1e3),
                     "vertical_double_amplitude_mm": float(np.ptp(rel[:, 2]) * 1e3),
                     "angle_deg": math.degrees(math.atan2(major[1], major[0]))}
    return out


def _rotate(quat: np.ndarray, vector: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, vector, quat)
    return out


def phase_difference(scene: Scene, rec: Record) -> np.ndarray | None:
    """Phase difference of the first two rotors at every step, each angle in its own sense [deg]."""
    pair = motors(scene)[:2]
    if len(pair) < 2:
        return None
    angles = [m.p["direction"] * rec[f"{m.name}.angle_rad"] for m in pair]
    return np.degrees(angles[0] - angles[1])


def _phase(diff: np.ndarray, speeds: list[float]) -> dict:
    """Steady phase difference of two rotors [deg], its spread, and whether they are in step."""
    spread = float(np.ptp(diff))
    mean = float((np.mean(diff) + 180.0) % 360.0 - 180.0)
    same_speed = abs(abs(speeds[0]) - abs(speeds[1])) <= SYNC_SPEED_TOL * max(abs(speeds[0]), 1e-9)
    return {"phase_difference_deg": mean, "phase_difference_spread_deg": spread,
            "synchronized": bool(same_speed and spread < SYNC_SPREAD_DEG)}


def _body_motion(scene: Scene, rec: Record, pos: np.ndarray, seg: slice) -> dict:
    """Work direction = major axis of the steady centre-of-mass trajectory."""
    rel = pos - pos.mean(axis=0)
    _, _, vt = np.linalg.svd(rel, full_matrices=False)
    work = vt[0] * (1.0 if vt[0][0] >= 0 else -1.0)
    along = rel @ work
    lateral = rel[:, 1]
    body = scene.machine["trough"]
    quat = np.column_stack([rec[f"{body}.quat_{c}"][seg] for c in "wxyz"])
    return {
        "work_direction_double_amplitude_mm": float(np.ptp(along) * 1e3),
        "work_direction_angle_deg": math.degrees(math.atan2(work[2], math.hypot(work[0], work[1]))),
        "transverse_double_amplitude_mm": float(np.ptp(lateral) * 1e3),
        "rocking_amplitude_rad": 0.5 * float(np.ptp(rotation_about(quat, np.array([0.0, 1.0, 0.0])))),
    }


def rotation_about(quat: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Rotation angle about a world axis of each orientation relative to the mean one [rad]."""
    ref = quat[0]
    out = np.empty(len(quat))
    rotvec = np.zeros(3)
    for i, q in enumerate(quat):
        mujoco.mju_subQuat(rotvec, q, ref)          # ref * exp(rotvec) = q, rotvec in ref's frame
        world = np.zeros(3)
        mujoco.mju_rotVecQuat(world, rotvec, ref)
        out[i] = world @ axis
    return out - out.mean()
