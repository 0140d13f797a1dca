"""What a hand-held tool sends into the operator: figures of a run with ``hand_arm`` models.

Over the evaluated part of the run (t >= ``exposure.from_s``, after the start-up):

- ``rms``: RMS (about zero, as seed 002 Table 1) of acceleration, velocity and displacement
  of every reference point, ``<hand>.<point>`` ordered handle -> m2 -> m1 -> m0 (shoulder side),
  each by direction x, y, z of the tool's frame;
- ``weighted_acceleration_m_s2``: a_hw of each hand's handle per direction (ISO 5349-1 W_h);
- ``vibration_total_value_m_s2``: a_hv per hand; ``a8_m_s2``: A(8) for ``exposure.hours``;
- the EU Directive 2002/44/EC assessment of the worse hand, and the daily times at which it
  reaches the action and limit values;
- ``startup_s``: when the handle's motion has settled (see :func:`startup_time`), in windows of
  whole periods of the exciting force.
"""

from __future__ import annotations

import math

import numpy as np

from vibro.references import iso5349
from vibro.references.hand_arm_model import AXES
from vibro.core.scene import Scene
from vibro.core.simulation import Record

KINDS = (("acceleration_m_s2", "m_s2"), ("velocity_m_s", "m_s"), ("displacement_m", "m"))
SETTLED = 0.05      # start-up over when every later window's RMS is within 5 % of the final one [-]
WINDOW_S = 0.1      # window for the running RMS of the start-up test [s]


def hands(scene: Scene) -> list:
    """The scene's hand_arm models, in scene order."""
    return [f for f in scene.forces if getattr(type(f), "TYPE", "") == "hand_arm"]


def startup_time(signal: np.ndarray, dt: float, window_s: float = WINDOW_S, tol: float = SETTLED) -> float:
    """Start of the first window after which every window's RMS stays within ``tol`` of the
    last window's [s] (the run's end if it never settles)."""
    n = max(1, int(round(window_s / dt)))
    count = len(signal) // n
    if count < 2:
        return float(len(signal) * dt)
    windows = np.sqrt(np.mean(signal[:count * n].reshape(count, n) ** 2, axis=1))
    final = windows[-1]
    off = np.abs(windows - final) > tol * max(final, 1e-300)
    bad = np.flatnonzero(off)
    first = int(bad[-1]) + 1 if bad.size else 0
    return float(first * n * dt)


def _startup(rec: Record, hand: str, dt: float, frequency_hz: float | None) -> float:
    """Start-up time of a handle: the latest over the directions it really moves in (an axis
    whose displacement is below 1e-3 of the largest is round-off, not motion), in windows of
    whole periods of the exciting force (at least ``WINDOW_S`` long) [s]."""
    window = WINDOW_S if not frequency_hz else math.ceil(WINDOW_S * frequency_hz) / frequency_hz
    moves = {a: rec[f"{hand}.handle_{a}_m"] for a in AXES}
    size = {a: float(np.sqrt(np.mean(x ** 2))) for a, x in moves.items()}
    largest = max(size.values())
    return max(startup_time(x, dt, window) for a, x in moves.items() if size[a] >= 1e-3 * largest)


def summarize_exposure(scene: Scene, rec: Record) -> dict:
    """The hand-arm figures of a run (empty for a scene without hand_arm models)."""
    models = hands(scene)
    if not models or len(rec.time) < 2:
        return {}
    dt = float(scene.model.opt.timestep)
    hours, from_s = scene.exposure["hours"], scene.exposure["from_s"]
    part = rec.time >= from_s
    if part.sum() < 2:
        part = np.ones_like(rec.time, dtype=bool)
    exciter = scene.force(scene.machine["exciter"])
    frequency = exciter.p.get("frequency_hz") if exciter is not None else None
    rms, weighted, total, a8, startup = {}, {}, {}, {}, {}
    for hand in models:
        for point, axes in hand.reference_points().items():
            rms[f"{hand.name}.{point}"] = {
                key: {a: float(np.sqrt(np.mean(rec[f"{hand.name}.{point}_{a}_{suffix}"][part] ** 2))) for a in axes}
                for key, suffix in KINDS}
        weighted[hand.name] = {a: iso5349.weighted_rms(rec[f"{hand.name}.handle_{a}_m_s2"][part], dt) for a in AXES}
        total[hand.name] = iso5349.total_value(*(weighted[hand.name][a] for a in AXES))
        a8[hand.name] = iso5349.daily_exposure(total[hand.name], hours)
        startup[hand.name] = _startup(rec, hand.name, dt, frequency)
    worst = max(a8, key=a8.get)
    return {
        "rms": rms,
        "weighted_acceleration_m_s2": weighted,
        "vibration_total_value_m_s2": total,
        "exposure_hours": hours,
        "a8_m_s2": a8,
        "exposure_assessment": {"hand": worst, "a8_m_s2": a8[worst], "verdict": iso5349.assessment(a8[worst]),
                                "hours_to_action_value": iso5349.hours_to_reach(total[worst], iso5349.EU_ACTION_M_S2),
                                "hours_to_limit_value": iso5349.hours_to_reach(total[worst], iso5349.EU_LIMIT_M_S2)},
        "evaluated_from_s": float(rec.time[part][0]),
        "startup_s": startup,
    }
