"""Transport figures of a bulk load: velocity, mass flow, throw number, bed height, forces.

Everything is taken over whole vibration periods of the steady part of the run: the run is
cut into blocks of ``BLOCK_PERIODS`` periods; the steady part starts at the first block
after which every block's mean transport velocity stays within ``STEADY_TOL`` (relative,
with a floor of ``STEADY_FLOOR``) of the mean of the last half of the blocks, or later: after
the bed has reached the mass-flow section, where neither the blocks' velocity drifts
(:func:`drift`) nor their mass flow varies slowly (:func:`flow_varies`).

Whether the figures are steady (``transport_steady``, the reasons in
``transport_unsteady_reasons``): no material crossed the section, or it first did inside the
window (the bed has not reached it, or was still arriving), the window holds fewer than
``MIN_BLOCKS`` blocks, the velocity drifts or the mass flow varies over the window, or (a
recirculating or periodic feed) the mass flow differs from what continuity gives for the load's
mass and velocity, M v / lap (the bed has not spread round the loop).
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
#: fewest blocks in the window: below 10 the trend test (n - 3 degrees of freedom) needs a trend
#: beyond 4.4 standard errors (Student's quantile at DRIFT_LEVEL), 9.2 at 6 blocks: a drift passes unseen
MIN_BLOCKS = 10
DRIFT_LEVEL = 0.0027   # two-sided false-alarm rate of the trend test: the normal 3-sigma level
#: smallest drift across the window worth a longer run: the spread of the hopping bed's transport
#: velocity over pour seeds (+-1 %, docs/validation/liggghts.md)
DRIFT_TOL = 0.01
DRIFT_FLOOR = STEADY_FLOOR * DRIFT_TOL / STEADY_TOL   # [m/s] its floor, scaled as the steady band's
#: continuity's allowance for the recirculated particles' re-entry anywhere in the hopper and the
#: particle mean of the velocity (not weighted by mass): a spread bed holds it within 1 % (5000
#: spheres on 400 mm, 6-20 s); three standard errors of the window's mean flow come on top
CONTINUITY_TOL = 0.05
REASONS = {
    "section_not_reached": "no material crossed the mass-flow section: the bed has not reached it "
                           "(lengthen the run, or fill up to the discharge end)",
    "section_reached_late": "material first crossed the mass-flow section at {reached_s:.3g} s, inside the "
                            "window: the bed was still arriving (lengthen the run)",
    "window_too_short": "the steady window holds fewer than {min_periods} periods (lengthen the run)",
    "velocity_drift": "the transport velocity still drifts ({velocity_drift:+.3g} mm/s across the window)",
    "mass_flow_drift": "the mass flow still varies slowly over the window (trend {flow_drift:+.3g} kg/h across it)",
    "flow_continuity": "the mass flow is not M v / lap = {continuity:.4g} kg/h: the bed has not spread "
                       "along the trough yet (lengthen the run)",
}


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


def block_flows(passed: np.ndarray, per_block: int, dt: float) -> np.ndarray:
    """Mass flow through the section in each block [kg/s], from the running passed mass (per step)."""
    nblocks = len(passed) // per_block
    increments = np.diff(passed[: nblocks * per_block], prepend=passed[0]) if nblocks else np.zeros(0)
    return increments.reshape(nblocks, per_block).sum(axis=1) / (per_block * dt)


def drift(blocks: np.ndarray, floor: float = 0.0) -> tuple[float, bool]:
    """Change of the blocks' least-squares linear trend across them (slope x count), and whether it
    is a drift: beyond Student's t quantile at ``DRIFT_LEVEL`` times its standard error, and beyond
    ``DRIFT_TOL`` of the blocks' mean (``floor`` at least). The standard error takes the blocks'
    scatter about a quadratic fit (so a curved drift is not counted as scatter; n - 3 degrees of
    freedom), widened by sqrt((1 + r) / (1 - r)) for the lag-1 autocorrelation r of those
    residuals (an AR(1) series of block means; r clipped to 0..0.9)."""
    n = len(blocks)
    if n < 4:
        return 0.0, False
    y = np.asarray(blocks, dtype=float)
    k = np.arange(n) - (n - 1) / 2
    kk = float(np.dot(k, k))
    slope = float(np.dot(k, y) / kk)
    residual = y - np.polyval(np.polyfit(k, y, 2), k)
    scatter = float(np.dot(residual, residual))
    r = min(max(float(np.dot(residual[1:], residual[:-1]) / scatter), 0.0), 0.9) if scatter > 0 else 0.0
    error = math.sqrt(scatter / (n - 3) / kk * (1 + r) / (1 - r))
    change = slope * n
    from scipy.special import stdtrit   # Student's t quantile (scipy.stats.t.ppf's; scipy.stats takes 0.7 s to import)

    significant = abs(slope) > stdtrit(n - 3, 1 - DRIFT_LEVEL / 2) * error
    return change, bool(significant and abs(change) > max(DRIFT_TOL * abs(float(np.mean(y))), floor))


def flow_varies(flows: np.ndarray) -> bool:
    """Whether the blocks' mass flows vary slowly beyond their block-to-block scatter: von Neumann's
    ratio of the mean square successive difference to the variance, eta = sum (q_k+1 - q_k)^2 /
    sum (q_k - q)^2 (2 for independent blocks, variance 4 (n - 2) / (n^2 - 1)), below 2 by the
    normal quantile at ``DRIFT_LEVEL``, one-sided, times its standard deviation, and the slow part's
    standard deviation, sqrt(var - msd / 2), beyond ``DRIFT_TOL`` of the mean flow. A flowing bed
    crosses the section in blocks that alternate about their mean (eta above 2); a ramp, a hump of
    material passing or a flow that stops gives eta well below 2."""
    n = len(flows)
    if n < 4:
        return False
    y = np.asarray(flows, dtype=float)
    spread = float(np.dot(y - y.mean(), y - y.mean()))
    if spread <= 0:
        return False
    successive = float(np.sum(np.diff(y) ** 2))
    eta = successive / spread
    from scipy.special import ndtri     # the normal quantile (scipy.stats.norm.ppf's)

    limit = 2.0 - ndtri(1 - DRIFT_LEVEL) * math.sqrt(4.0 * (n - 2) / (n * n - 1))
    slow = math.sqrt(max(spread / (n - 1) - successive / (2 * (n - 1)), 0.0))
    return bool(eta < limit and slow > DRIFT_TOL * abs(float(y.mean())))


def steady_window(means: np.ndarray, flows: np.ndarray, first: int) -> tuple[int, int | None]:
    """First block of the steady window, and the first block in which material crossed the section
    (None: none did). The window starts at ``first`` (the band test of :func:`steady_blocks`) or
    later: after the block in which the bed reached the section, at the first block from which on
    neither the blocks' velocity ``means`` drift nor (the bed at the section) their mass ``flows``
    vary (:func:`flow_varies`), with ``MIN_BLOCKS`` left; where there is no such block, at that
    lower bound. A bed that reaches the section too late to leave ``MIN_BLOCKS`` after it (a single
    grain crossing once) does not move the window."""
    crossed = np.flatnonzero(flows != 0)
    reached = int(crossed[0]) if crossed.size else None
    lower = first
    if reached and max(first, reached + 1) <= len(means) - MIN_BLOCKS:   # block 0 flowing: the record's start
        lower = max(first, reached + 1)
    lower = min(lower, max(len(means) - 1, 0))
    for start in range(lower, len(means) - MIN_BLOCKS + 1):
        if not drift(means[start:], DRIFT_FLOOR)[1] and (
                reached is None or not flow_varies(flows[start:])):
            return start, reached
    return lower, reached


def continuity_flow(mass_kg: float, velocity_m_s: float, length_m: float, hopper_m: float, feed: str) -> float | None:
    """Steady mass flow through any section of a load that goes round [kg/s]: by continuity the flow
    is the same along the trough, so the load's sum of mass x velocity, M v, is the flow times the
    lap. Periodic feed: the lap is the trough length L; recirculating: L - hopper / 2 (the particles
    re-enter anywhere in the hopper, the flow growing through it). None for a batch feed."""
    lap = {"periodic": length_m, "recirculate": length_m - hopper_m / 2}.get(feed)
    return mass_kg * velocity_m_s / lap if lap else None


def steadiness(means: np.ndarray, flows: np.ndarray, reached: int | None, flow_kg_s: float,
               continuity_kg_s: float | None, periods: int, reached_late_s: float | None = None) -> dict:
    """Whether the window's figures are steady, and why not: ``means`` and ``flows`` are the
    window's blocks (velocity [m/s], mass flow [kg/s]), ``reached`` the block in
    which material first crossed the section (None: never), ``flow_kg_s`` the window's mass flow,
    ``continuity_kg_s`` its value by :func:`continuity_flow` (None: not a loop), ``periods`` the
    window's whole periods, ``reached_late_s`` when material first crossed the section if that is
    inside the window (None: before it, or at the record's start). Continuity holds within
    ``CONTINUITY_TOL`` plus three standard errors of the window's flow (the blocks' scatter)."""
    velocity_change, velocity_drifts = drift(means, DRIFT_FLOOR)
    flow_change = drift(flows)[0] if reached is not None else 0.0
    reasons = []
    if reached is None:
        reasons.append("section_not_reached")
    elif reached_late_s is not None:
        reasons.append("section_reached_late")
    if len(means) < MIN_BLOCKS:
        reasons.append("window_too_short")
    if velocity_drifts:
        reasons.append("velocity_drift")
    if reached is not None and flow_varies(flows):
        reasons.append("mass_flow_drift")
    if reached is not None and continuity_kg_s and len(flows) > 1:
        error = float(np.std(flows, ddof=1)) / math.sqrt(len(flows))
        if abs(flow_kg_s - continuity_kg_s) > CONTINUITY_TOL * abs(continuity_kg_s) + 3.0 * error:
            reasons.append("flow_continuity")
    values = {"min_periods": MIN_BLOCKS * BLOCK_PERIODS, "reached_s": reached_late_s,
              "velocity_drift": velocity_change * 1e3, "flow_drift": flow_change * 3600.0, "continuity": (continuity_kg_s or 0.0) * 3600.0}
    return {"transport_steady": not reasons,
            # a bed that has not reached the section is still spreading: its velocity is not the steady one
            "transport_velocity_steady": not {"section_not_reached", "section_reached_late", "window_too_short",
                                              "velocity_drift"} & set(reasons),
            "transport_unsteady_reasons": reasons,
            "transport_unsteady_reason": "; ".join(REASONS[r].format(**values) for r in reasons) or None,
            "transport_periods": periods,
            "transport_velocity_drift_mm_s": velocity_change * 1e3,
            "mass_flow_drift_kg_h": flow_change * 3600.0,
            "mass_flow_continuity_kg_h": continuity_kg_s * 3600.0 if continuity_kg_s is not None else None}


def summarize_transport(load, rec: Record, dt: float, frequency_hz: float, tilt_rad: float,
                        trough_normal: np.ndarray | None, run_up_s: float = 0.0) -> dict:
    """The load's transport figures over the steady part of ``rec``.

    load: the bound bulk-load model (its snapshots and geometry); trough_normal: the trough's
    displacement normal to its bottom per step [m] (from the drive or the machine's trough body);
    run_up_s: the drive's run-up, which no window starts inside (the block it ends in left out).
    """
    name = load.name
    velocity = rec[f"{name}.velocity_m_s"]
    period = 1.0 / frequency_hz
    per_period = max(1, round(period / dt))
    per_block = per_period * BLOCK_PERIODS
    first, means = steady_blocks(velocity, per_block)
    after_run_up = math.ceil(round(run_up_s / (per_block * dt), 9))   # the first block wholly after it
    first = max(first, min(after_run_up, len(means) - 1))
    passed_all = rec[f"{name}.passed_mass_kg"]
    flows = block_flows(passed_all, per_block, dt)
    first, reached = steady_window(means, flows, first) if len(flows) else (first, None)
    start = first * per_block
    whole = (len(velocity) - start) // per_period * per_period
    window = slice(start, start + whole) if whole else slice(0, len(velocity))
    t0, t1 = rec.time[window][0], rec.time[window][-1] + dt
    out = {
        "transport_window_s": [float(t0), float(t1)],
        "transport_velocity_mm_s": float(np.mean(velocity[window]) * 1e3),
        "transport_velocity_block_spread_mm_s": float(np.std(means[first:]) * 1e3) if len(means) > first + 1 else None,
        "section_reached_s": float(rec.time[reached * per_block]) if reached is not None else None,
        "airborne_fraction": _airborne(rec[f"{name}.flight_particle_steps"][window], load.n),
        "normal_force_n": float(np.mean(rec[f"{name}.normal_force_n"][window])),
        "load_weight_normal_n": load.total_mass * G * math.cos(tilt_rad),
    }
    passed = passed_all[window]
    out["mass_flow_kg_h"] = float((passed[-1] - passed[0]) / (t1 - t0) * 3600.0) if t1 > t0 else 0.0
    inflow = load.n > load.n_fill
    loop = None if inflow else continuity_flow(load.total_mass, out["transport_velocity_mm_s"] * 1e-3, load.length,
                                               load.p["hopper_length_m"], load.p["feed"])
    late = out["section_reached_s"] if reached and reached >= first else None   # inside the window
    out.update(steadiness(means[first:], flows[first:], reached, out["mass_flow_kg_h"] / 3600.0, loop,
                          round((t1 - t0) / period), late))
    out.update(_particle_figures(load, t0, t1, period))
    if trough_normal is not None:
        out.update(throw_number(trough_normal[window], dt, frequency_hz, tilt_rad))
    return out


def _airborne(flight_steps: np.ndarray, count: int) -> float:
    """Share of particle-time in flight over the window, from the running count of flight steps."""
    steps = len(flight_steps) - 1
    return float((flight_steps[-1] - flight_steps[0]) / (count * steps)) if steps > 0 else 0.0


def throw_height(gamma: float | None, frequency_hz: float, wall_height_m: float | None) -> dict:
    """How high a particle leaving the bottom flies [mm], beside the trough's walls: the material
    point lifts off where sin(phi) = 1 / Gamma with the bottom's normal velocity
    (g / omega) sqrt(Gamma^2 - 1) (the point theory's lift-off, vibro.references.point_theory),
    so it rises h = g (Gamma^2 - 1) / (2 omega^2) above where it left; 0 below lift-off."""
    out = {"wall_height_mm": None if wall_height_m is None else wall_height_m * 1e3}
    if gamma is None or not math.isfinite(gamma):
        return out
    omega = 2 * math.pi * frequency_hz
    out["throw_height_mm"] = G * max(gamma * gamma - 1.0, 0.0) / (2 * omega * omega) * 1e3
    return out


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
