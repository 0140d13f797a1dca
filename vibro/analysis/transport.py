"""Transport figures of a bulk load: velocity, mass flow, throw number, bed height, forces.

Everything is taken over whole vibration periods of the steady part of the run: the run is
cut into blocks of ``BLOCK_PERIODS`` periods; the steady part starts at the first block
after which every block's mean transport velocity stays within ``STEADY_TOL`` (relative,
with a floor of ``STEADY_FLOOR``) of the mean of the last half of the blocks.
"""

from __future__ import annotations

import math

import numpy as np

from vibro.analysis import periodic
from vibro.core.simulation import Record

G = 9.81               # standard gravity in the throw number [m/s^2]
BLOCK_PERIODS = 5      # periods per block of the steady-state test
STEADY_TOL = 0.05      # relative band of the block means around the final mean
STEADY_FLOOR = 0.002   # [m/s] absolute floor of that band (a nearly still bed)


def steady_blocks(velocity: np.ndarray, per_block: int) -> tuple[int, np.ndarray]:
    """Index of the first steady block and the block means of ``velocity`` (per-step samples)."""
    nblocks = len(velocity) // per_block
    if nblocks == 0:
        return 0, np.array([float(np.mean(velocity))]) if len(velocity) else np.zeros(1)
    means = velocity[: nblocks * per_block].reshape(nblocks, per_block).mean(axis=1)
    final = float(np.mean(means[nblocks // 2:]))
    band = max(STEADY_TOL * abs(final), STEADY_FLOOR)
    outside = np.flatnonzero(np.abs(means - final) > band)
    first = int(outside[-1] + 1) if outside.size else 0
    return min(first, nblocks // 2), means


def summarize_transport(load, rec: Record, dt: float, frequency_hz: float, tilt_rad: float,
                        trough_normal: np.ndarray | None) -> dict:
    """The load's transport figures over the steady part of ``rec``.

    load: the bound bulk-load model (its snapshots and geometry); trough_normal: the trough's
    displacement normal to its bottom per step [m] (from the drive or the machine's trough body).
    """
    name = load.name
    velocity = rec[f"{name}.velocity_m_s"]
    period = 1.0 / frequency_hz
    per_period = max(1, round(period / dt))
    per_block = per_period * BLOCK_PERIODS
    first, means = steady_blocks(velocity, per_block)
    start = first * per_block
    whole = (len(velocity) - start) // per_period * per_period
    window = slice(start, start + whole) if whole else slice(0, len(velocity))
    t0, t1 = rec.time[window][0], rec.time[window][-1] + dt
    out = {
        "transport_window_s": [float(t0), float(t1)],
        "transport_velocity_mm_s": float(np.mean(velocity[window]) * 1e3),
        "transport_velocity_block_spread_mm_s": float(np.std(means[first:]) * 1e3) if len(means) > first + 1 else None,
        "airborne_fraction": _airborne(rec[f"{name}.flight_particle_steps"][window], load.n),
        "normal_force_n": float(np.mean(rec[f"{name}.normal_force_n"][window])),
        "load_weight_normal_n": load.total_mass * G * math.cos(tilt_rad),
    }
    passed = rec[f"{name}.passed_mass_kg"][window]
    out["mass_flow_kg_h"] = float((passed[-1] - passed[0]) / (t1 - t0) * 3600.0) if t1 > t0 else 0.0
    out.update(_particle_figures(load, t0, t1, period))
    if trough_normal is not None:
        out.update(throw_number(trough_normal[window], dt, frequency_hz, tilt_rad))
    return out


def _airborne(flight_steps: np.ndarray, count: int) -> float:
    """Share of particle-time in flight over the window, from the running count of flight steps."""
    steps = len(flight_steps) - 1
    return float((flight_steps[-1] - flight_steps[0]) / (count * steps)) if steps > 0 else 0.0


def throw_number(normal: np.ndarray, dt: float, frequency_hz: float, tilt_rad: float) -> dict:
    """Gamma = A_n w^2 / (g cos alpha) from the trough's simulated motion normal to its bottom
    (A_n = A sin beta, the fundamental's amplitude by a least-squares harmonic fit)."""
    omega = 2.0 * math.pi * frequency_hz
    _, cos, sin = periodic.fit_harmonic(np.degrees(omega * np.arange(len(normal)) * dt), normal)
    amplitude = float(math.hypot(cos, sin))
    return {"trough_normal_amplitude_mm": amplitude * 1e3,
            "throw_number": amplitude * omega**2 / (G * math.cos(tilt_rad))}


def local_vibration(motion: np.ndarray, dt: float, frequency_hz: float) -> dict:
    """Amplitude and vibration angle (to the bottom) of a trough point's motion in the trough's
    x-z plane (n, 2), from the fundamental's harmonic fit: the major axis of its ellipse."""
    omega = 2.0 * math.pi * frequency_hz
    coef = periodic.fit_harmonic(np.degrees(omega * np.arange(len(motion)) * dt), motion)
    _, singular, vt = np.linalg.svd(coef[1:])             # rows: cos and sin parts of (x, z)
    direction = vt[0] if vt[0][0] >= 0 else -vt[0]
    return {"bed_point_amplitude_mm": float(singular[0] * 1e3),     # semi-major axis of the ellipse
            "bed_point_vibration_angle_deg": math.degrees(math.atan2(direction[1], direction[0])),
            "bed_point_ellipse_ratio": float(singular[1] / singular[0]) if singular[0] > 0 else 0.0}


def _particle_figures(load, t0: float, t1: float, period: float) -> dict:
    """Median velocity, profile over bed height and bed height from the load's snapshots."""
    times = np.asarray(load.snap_time)
    if len(times) < 2:
        return {}
    inside = np.flatnonzero((times >= t0 - 1e-9) & (times <= t1 + 1e-9))
    if len(inside) < 2:
        return {}
    a = inside[0]
    span = times[inside[-1]] - times[a]
    periods = math.floor(span / period + 1e-6)
    if periods < 1:
        return {}
    b = int(inside[np.argmin(np.abs(times[inside] - (times[a] + periods * period)))])
    x = np.asarray(load.snap_x[a:b + 1], dtype=float)
    z = np.asarray(load.snap_z[a:b + 1], dtype=float)
    travelled = ~np.isnan(z).any(axis=0)                  # particles in the trough throughout
    if not travelled.any():
        return {}
    velocity = (x[-1] - x[0]) / (times[b] - times[a])
    height = np.nanmean(z, axis=0)
    tops = z + load.top
    bed = float(np.nanmean(np.nanpercentile(tops, 95, axis=1)))
    layers = int(load.p["layers"])
    edges = np.linspace(0.0, bed, layers + 1)
    profile = []
    for k in range(layers):
        members = travelled & (height >= edges[k]) & ((height < edges[k + 1]) if k < layers - 1 else True)
        profile.append({"height_mm": float((edges[k] + edges[k + 1]) / 2 * 1e3),
                        "velocity_mm_s": float(np.mean(velocity[members]) * 1e3) if members.any() else None,
                        "particles": int(members.sum())})
    return {"transport_velocity_median_mm_s": float(np.median(velocity[travelled]) * 1e3),
            "velocity_profile": profile, "bed_height_mm": bed * 1e3,
            "section_profile": _section_profile(load, times[a:b + 1], x, a, b)}


def _section_profile(load, times: np.ndarray, travel: np.ndarray, a: int, b: int) -> list[dict]:
    """Transport along the trough, section by section (``load.sections``): the mean velocity of
    the particles in a section (travel between snapshots, by the section at the start of each
    interval), their mean number, and their world vertical velocity: RMS over particles and
    time, and the interquartile range across the section's particles (mean over snapshots)."""
    where = np.asarray(load.snap_local[a:b], dtype=float)          # interval starts
    vz = np.asarray(load.snap_vz[a:b], dtype=float)
    live = ~np.isnan(np.asarray(load.snap_z[a:b], dtype=float))
    step = (np.diff(travel, axis=0) / np.diff(times)[:, None])     # [m/s] per interval
    count = int(load.p["sections"])
    edges = np.linspace(0.0, load.length, count + 1)
    index = np.clip(np.searchsorted(edges, where, side="right") - 1, 0, count - 1)
    out = []
    for k in range(count):
        inside = live & (index == k) & (where >= 0.0) & (where <= load.length)
        entry = {"from_mm": float(edges[k] * 1e3), "to_mm": float(edges[k + 1] * 1e3),
                 "particles": float(inside.sum() / len(inside)), "velocity_mm_s": None,
                 "vertical_velocity_rms_mm_s": None, "vertical_velocity_iqr_mm_s": None}
        if inside.any():
            entry["velocity_mm_s"] = float(step[inside].mean() * 1e3)
            entry["vertical_velocity_rms_mm_s"] = float(np.sqrt(np.mean(vz[inside] ** 2)) * 1e3)
            spread = [np.subtract(*np.percentile(vz[i][inside[i]], [75, 25])) for i in range(len(vz))
                      if inside[i].sum() >= 4]
            entry["vertical_velocity_iqr_mm_s"] = float(np.mean(spread) * 1e3) if spread else None
        out.append(entry)
    return out
