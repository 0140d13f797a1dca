"""The transported load's trajectory over one vibration period (seed 000 Part I §1.4.5, Fig. I.12-I.20).

The book reports, beside the load's transport velocity V, its vertical trajectory z3 and (Fig.
I.16) its transverse trajectory. From a bulk load's snapshots over the steady transport window
(whole periods), folded onto one period and averaged over periods and particles:

- ``hop_height_mm``: the highest point of the mean gap between the load's underside and the
  bottom (trough frame), 0 for a load that never leaves it;
- ``vertical_double_amplitude_mm``: peak-to-peak of the load's mean world height z3;
- ``transverse_double_amplitude_mm`` and ``transverse_velocity_mm_s``: the load's motion
  across the trough (world y less the trough's), peak-to-peak of the mean (the drift removed) and the drift.

Needs snapshots at a whole number per period (``load.snapshot_hz`` a multiple of f).
"""

from __future__ import annotations

import numpy as np

from vibro.core.simulation import Record


def load_trajectory(load, rec: Record, trough: str, window_s: list[float], frequency_hz: float) -> dict:
    """Figures of the load's mean path over one period in ``window_s`` [s] (see the module)."""
    times = np.asarray(load.snap_time)
    per_period = (1.0 / frequency_hz) / (times[1] - times[0])
    if abs(per_period - round(per_period)) > 1e-6:
        raise ValueError(f"load.snapshot_hz must be a multiple of {frequency_hz:g} Hz")
    per_period = int(round(per_period))
    inside = np.flatnonzero((times >= window_s[0] - 1e-9) & (times < window_s[1] - 1e-9))
    periods = len(inside) // per_period
    if periods < 1:
        return {}
    take = inside[: periods * per_period]
    gap = np.asarray(load.snap_z, dtype=float)[take] - load.top          # (snapshots, particles)
    world = np.asarray([load.frames[i][1] for i in take], dtype=float)  # (snapshots, particles, 3)
    steps = np.searchsorted(rec.time, times[take] - 1e-12)
    across = world[:, :, 1] - rec[f"{trough}.pos_y_m"][steps][:, None]

    def fold(x: np.ndarray) -> np.ndarray:
        return x.reshape(periods, per_period, -1).mean(axis=(0, 2))

    t = times[take] - times[take[0]]
    drift = np.polyfit(t, across, 1)                                    # per particle: [m/s, m]
    across = across - np.outer(t, drift[0]) - drift[1]
    return {"hop_height_mm": float(max(fold(gap).max(), 0.0) * 1e3),
            "vertical_double_amplitude_mm": float(np.ptp(fold(world[:, :, 2])) * 1e3),
            "transverse_double_amplitude_mm": float(np.ptp(fold(across)) * 1e3),
            "transverse_velocity_mm_s": float(np.mean(drift[0]) * 1e3)}
