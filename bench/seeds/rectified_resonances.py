"""Frequency response of the electromagnetic oscillator fed through a diode (seed 000 Part II
section 14, eq. II.103, Fig. II.31), with the Duffing reference of eq. II.104 (Fig. II.29).

scenes/rectified_oscillator.xml is swept over 7-61 Hz in both directions with continuation
(vibro.experiments.sweep, the up and down curves in two processes). Read off the curves: the main
resonance with its jump and hysteresis band (the hardening spring), and the low-frequency
resonances where n times the supply frequency meets f0 (f0 from vibro.core.modes), with the
frequency ratio dominant / supply of each.

Independent references, from linear mechanics and the force's shape only
(vibro.references.rectified_drive):
- positions: f0 / n;
- heights: the half-wave pull F0 sin^2(w t) (0 <= w t <= pi, else 0; the resistive coil)
  expanded in a Fourier series (analytic coefficients, checked with numpy on the measured
  force), each harmonic times the linear receptance H(n f) = 1 / (k - m (2 pi n f)^2 +
  i c 2 pi n f), summed and taken peak to peak;
- the main band: harmonic balance of x'' + 2 zeta w0 x' + w0^2 x + (k3/m) x^3 = (F1/m) cos w t
  with F1 the fundamental of the pull (the same cubic as tests/test_sweep.py).

    python -m bench run rectified_resonances [--step 0.5] [--spring hardening|linear]

Writes bench/results/rectified_resonances.json, .csv and .png (about 45 s on two cores);
``--spring linear`` (k3 = 0: the rectified drive alone) writes rectified_resonances_linear.*.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bench import suite
from bench.suite import ROOT, results_path, write_results
from vibro.analysis import periodic
from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.experiments import sweep
from vibro.experiments.rectified_resonances import SCENE, oscillator
from vibro.experiments.run import simulate
from vibro.references.rectified_drive import halfwave_coefficients, harmonic_balance_band, linear_p2p

RANGE = "magnet.frequency_hz=7:61:{step}"
CHUNK_S, MAX_S = 1.5, 6.0      # a chunk holds >= 5 steadiness windows of 2 periods down to 7 Hz
ORDERS = (1, 2, 3, 4, 5)


def resonances(values: np.ndarray, amplitude: np.ndarray, f0_hz: float, orders=ORDERS) -> list[dict]:
    """For each n the highest point of a curve in [0.9, 1.15] f0 / n (hardening shifts peaks up),
    and whether it is a local maximum (a resonance) rather than the window's edge."""
    out = []
    for n in orders:
        inside = np.flatnonzero((values >= 0.9 * f0_hz / n) & (values <= 1.15 * f0_hz / n))
        i = int(inside[np.argmax(amplitude[inside])])
        peak = 0 < i < len(values) - 1 and amplitude[i] > amplitude[i - 1] and amplitude[i] >= amplitude[i + 1]
        out.append({"n": n, "f0_over_n_hz": f0_hz / n, "position_hz": float(values[i]),
                    "height_mm": float(amplitude[i]), "local_maximum": bool(peak)})
    return out


def jumps(values: np.ndarray, up: np.ndarray, down: np.ndarray) -> dict:
    """The up sweep's largest drop and the down sweep's largest rise (midpoints of the steps) and
    the points where the two curves differ by more than 5 %: the hysteresis band."""
    drop = int(np.argmin(np.diff(up)))
    rise = int(np.argmin(np.diff(down)))          # down[i] is at values[i]; rising while decreasing f
    apart = values[np.abs(up - down) > 0.05 * np.maximum(up, down)]
    return {"up_drop_hz": float(0.5 * (values[drop] + values[drop + 1])),
            "up_drop_mm": [float(up[drop]), float(up[drop + 1])],
            "down_rise_hz": float(0.5 * (values[rise] + values[rise + 1])),
            "down_rise_mm": [float(down[rise + 1]), float(down[rise])],
            "band_hz": [float(apart.min()), float(apart.max())] if apart.size else None}


def force_harmonics(f_supply_hz: float, assignments: tuple[str, ...] = (), seconds: float = 2.0,
                    n_max: int = 5) -> dict:
    """|F_n| / F0 of the measured pull (numpy FFT over the steady part of a run from rest)."""
    scene = load(SCENE, list(assignments) + [f"magnet.frequency_hz={f_supply_hz}"])
    summary, rec = simulate(scene, seconds)
    dt = float(scene.model.opt.timestep)
    period = round(1.0 / f_supply_hz / dt)
    force = rec["magnet.force_n"]
    force = force[len(force) - (len(force) // period - 1) * period:]     # whole periods at the end
    freqs, spectrum = periodic.spectrum(force, dt)
    f0 = oscillator()["f0_peak_n"]
    out = {"supply_hz": f_supply_hz, "mean_over_f0": float(force.mean() / f0)}
    for n in range(1, n_max + 1):
        out[f"F{n}_over_f0"] = float(abs(spectrum[int(np.argmin(np.abs(freqs - n * f_supply_hz)))]) / f0)
    return out


def measure(step: float = 0.5, workers: int | None = 2, assignments: tuple[str, ...] = ()) -> dict:
    """Sweep (--set assignments on the scene) and compare with the references."""
    osc = oscillator(SCENE, assignments)
    modes, _ = natural_modes(spec=load(SCENE).spec)
    f0 = modes[0].frequency_hz
    start = time.perf_counter()
    rows = sweep.sweep(sweep.curves(str(SCENE), list(assignments), RANGE.format(step=step), "both",
                                    chunk_s=CHUNK_S, max_s=MAX_S), workers)
    wall = time.perf_counter() - start
    up = sorted((r for r in rows if r["direction"] == "up"), key=lambda r: r["value"])
    down = sorted((r for r in rows if r["direction"] == "down"), key=lambda r: r["value"])
    values = np.array([r["value"] for r in up])
    a_up = np.array([r["double_amplitude_mm"] for r in up])
    a_down = np.array([r["double_amplitude_mm"] for r in down])
    fine = np.arange(values[0], values[-1] + 1e-9, 0.01)
    linear = linear_p2p(fine, osc) * 1e3
    peaks_up = resonances(values, a_up, f0)
    peaks_linear = resonances(fine, linear, f0)
    ratio = {r["value"]: r["frequency_ratio"] for r in up}
    for measured, reference in zip(peaks_up, peaks_linear):
        measured["frequency_ratio"] = ratio[measured["position_hz"]]
        measured["linear_position_hz"] = reference["position_hz"]
        measured["linear_height_mm"] = reference["height_mm"]
        measured["height_over_n1"] = measured["height_mm"] / peaks_up[0]["height_mm"]
        measured["linear_height_over_n1"] = reference["height_mm"] / peaks_linear[0]["height_mm"]
    coeffs = halfwave_coefficients()
    band = harmonic_balance_band(osc, abs(coeffs[1]) * osc["f0_peak_n"], 40.0, 61.0) if osc["k3_n_m3"] else None
    return {
        "scene": str(SCENE.relative_to(ROOT)), "set": list(assignments), "sweep": RANGE.format(step=step), "chunk_s": CHUNK_S, "max_s": MAX_S,
        "sweep_wall_s": wall, "simulated_s": float(sum(r["point_time_s"] for r in rows)),
        "points_not_steady": int(sum(not r["steady_state"] for r in rows)),
        "oscillator": osc, "f0_modes_hz": f0, "zeta_modes": modes[0].damping_ratio,
        "fourier_over_f0": {f"C{n}": float(abs(coeffs[n])) for n in range(0, 8)},
        "force_harmonics_measured": [force_harmonics(f0, assignments), force_harmonics(f0 / 2, assignments)],
        "resonances": peaks_up,
        "jumps": jumps(values, a_up, a_down),
        "harmonic_balance_band_hz": band,
        "max_up_down_difference_outside_band": _outside_band(values, a_up, a_down),
        "rows": rows,
    }


def _outside_band(values, up, down) -> float:
    """Largest relative up/down difference away from the points that differ by > 5 %."""
    apart = np.abs(up - down) > 0.05 * np.maximum(up, down)
    keep = ~apart
    if apart.any():
        lo, hi = values[apart].min(), values[apart].max()
        keep &= (values < lo - 0.6) | (values > hi + 0.6)
    return float(np.max(np.abs(up - down)[keep] / np.maximum(up, down)[keep]))


@suite.case(results=("rectified_resonances.*", "rectified_resonances_linear.*"))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=0.5, help="sweep step [Hz]")
    parser.add_argument("--spring", choices=("hardening", "linear"), default="hardening",
                        help="the scene's hardening spring, or k3 = 0")
    args = parser.parse_args(argv)
    linear = args.spring == "linear"
    result = measure(args.step, assignments=("hardening.stiffness_n_m3=0",) if linear else ())
    out = "rectified_resonances_linear" if linear else "rectified_resonances"
    name = "magnet.frequency_hz"
    results_path(out).parent.mkdir(parents=True, exist_ok=True)
    sweep.write_csv(str(results_path(f"{out}.csv")), result["rows"], name)
    sweep.plot(str(results_path(f"{out}.png")), result["rows"], name)
    result.pop("rows")
    print(f"f0 {result['f0_modes_hz']:.2f} Hz; sweep {result['sweep_wall_s']:.1f} s wall "
          f"({result['simulated_s']:.0f} s simulated, {result['points_not_steady']} points not steady)")
    for r in result["resonances"]:
        print(f"  n={r['n']}: f0/n {r['f0_over_n_hz']:.2f} Hz, peak {r['position_hz']:.1f} Hz "
              f"(linear {r['linear_position_hz']:.2f}) {r['height_mm']:.3f} mm (linear {r['linear_height_mm']:.3f}),"
              f" /n=1 {r['height_over_n1']:.3f} (linear {r['linear_height_over_n1']:.3f}),"
              f" ratio {r['frequency_ratio']:.2f}, local max {r['local_maximum']}")
    print(f"  jumps {result['jumps']}; harmonic balance band {result['harmonic_balance_band_hz']}")
    print(f"  up/down outside the band within {result['max_up_down_difference_outside_band']:.4f}")
    print(f"  force harmonics {result['force_harmonics_measured']}")
    write_results(out, result)
    return 0
