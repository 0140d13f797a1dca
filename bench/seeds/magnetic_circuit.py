"""Core saturation and hysteresis (Table III.1) and the bias current's frequency shift (seed 000 Part III §6, §8-§9).

1. Table III.1: scenes/em_feeder_25_50.xml with the coil of §6 (W1 = 1300, r1 = 22 ohm,
   U1 = 380 V amplitude, half-wave, l = 1.0 m, S = 120 cm^2 per pole) and iron=hysteretic,
   one run per loop field H (the table's row), in two readings of "H": (A) H = H_max of the loop
   with the printed skeleton a = 480 A/m, c = 340e-4 Wb; (B) the loop's tip (Phi_max, H_max) on
   the skeleton, a = H (c - Phi_max) / Phi_max. Double amplitude, response frequency, the loop
   loss per period, Q by III.22 (Phi_max) and Q from the simulated flux swing.
2. Bias current: the natural frequency after switch-off with only the bias ampere-turns left
   (free decay) against sqrt(1 + k_m / k) with the constant-NI magnetic stiffness k_m = dF/dg
   at the rest gap; and supply-frequency sweeps (continuation) at two bias values: the peak
   of the driven response, on scenes/em_feeder_50hz.xml (main 50/50 mode) and
   scenes/em_feeder_25_50.xml (25/50).

    python -m bench run magnetic_circuit

Writes bench/results/magnetic_circuit.json (about 2 min on one core).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.experiments.sweep import curves, sweep
from vibro.plugins.exciters import iron as core
from vibro.plugins.exciters.electromagnet import constant_mmf_pull, constant_mmf_stiffness, reluctance

S25 = ROOT / "scenes" / "em_feeder_25_50.xml"
S50 = ROOT / "scenes" / "em_feeder_50hz.xml"
COIL6 = ["magnet.turns=1300", "magnet.resistance_ohm=22", "magnet.voltage_v=268.7", "magnet.iron_path_m=1.0"]
# a short iron path (l / mu_r = 0.1 mm beside 2 x 4 mm of air) keeps a closed gap's flux finite
IRON25 = ["magnet.iron_path_m=0.1", "magnet.iron_permeability=1000"]
A, C, PHI_MAX, AREA = 480.0, 340e-4, 38e-4, 120e-4
TABLE = {"h_a_m": [None, 60, 340, 650, 1300, 2400], "double_amplitude_mm": [4.0, 4.0, 2.0, 1.8, 1.3, 0.9],
         "q_1e2": [None, 0.6, 1.8, 4.2, 10.5, 20.4], "psi": [0.04, 0.04, 0.06, 0.08, 0.09, 0.19]}


def table_iii_1(duration_s: float = 2.0) -> list[dict]:
    rows = []
    for reading in ("A", "B"):
        for h in TABLE["h_a_m"]:
            if h is None and reading == "B":
                continue
            sets = list(COIL6)
            if h is not None:
                a = A if reading == "A" else h * (C - PHI_MAX) / PHI_MAX
                sets += ["magnet.iron=hysteretic", f"magnet.skeleton_a_a_m={a}", f"magnet.skeleton_c_wb={C}",
                         f"magnet.loop_h_max_a_m={h}", f"magnet.loop_flux_max_wb={PHI_MAX}"]
            summary, record = simulate(load(S25, sets), duration_s)
            flux = record["magnet.flux_wb"][len(record.time) // 2:]
            swing = 0.5 * float(flux.max() - flux.min())
            periods = 0.5 * duration_s * 50.0
            first, _ = simulate(load(S25, sets), 0.5 * duration_s) if h is not None else ({}, None)
            loss = (summary.get("iron_loss_j", 0.0) - first.get("iron_loss_j", 0.0)) / periods if h else 0.0
            rows.append({"reading": reading, "h_a_m": h, "skeleton_a_a_m": (A if reading == "A" else
                         (h * (C - PHI_MAX) / PHI_MAX if h else None)),
                         "double_amplitude_mm": summary["double_amplitude_mm"],
                         "frequency_ratio": summary["frequency_ratio"], "impacts": summary["impacts"],
                         "flux_peak_wb": float(flux.max()), "flux_swing_half_wb": swing,
                         "iron_loss_per_period_j": loss,
                         "q_iii22_1e2": core.loop_loss_density(h, PHI_MAX, AREA) * 1e-2 if h else None,
                         "q_swing_1e2": math.pi * swing * h / AREA * 1e-2 if h else None,
                         "q_simulated_1e2": loss / (1.0 * AREA) * 1e-2 if h else None})
    return rows


def free_decay_shift(scene: Path, bias_values, sets=()) -> list[dict]:
    """Frequency of the free decay with only the bias's ampere-turns left, against k_m (constant NI)."""
    rows = []
    base = None
    for ni in bias_values:
        summary, record = simulate(load(scene, list(sets) + ["magnet.voltage_v=0", "magnet.switch_off_s=0.001",
                                                            f"magnet.bias_ampere_turns={ni}"]), 1.0)
        sc = load(scene, list(sets))
        p = sc.force("magnet").p
        gap = float(record["magnet.gap_m"][-2000:].mean())
        lr = p["iron_path_m"] / p["iron_permeability"]
        k_m = constant_mmf_stiffness(ni, gap, p["poles"], p["pole_area_m2"], lr)
        f = summary["free_decay"]["frequency_hz"] if summary.get("free_decay") else None
        if ni == 0:
            base = f
        rows.append({"bias_ampere_turns": ni, "rest_gap_m": gap, "free_decay_hz": f,
                     "free_decay_psi": summary["free_decay"]["psi"] if summary.get("free_decay") else None,
                     "magnetic_stiffness_n_m": k_m, "pull_n": constant_mmf_pull(ni, gap, p["poles"],
                                                                                     p["pole_area_m2"], lr),
                     "flux_wb": ni / reluctance(gap, p["poles"], p["pole_area_m2"], p["iron_path_m"],
                                                p["iron_permeability"])})
    for r in rows:  # f = f0 sqrt(1 + k_m / k0), k0 = mu (2 pi f0)^2, mu the reduced mass along the axis
        r["predicted_hz"] = (base * math.sqrt(max(0.0, 1.0 + r["magnetic_stiffness_n_m"] / MODE_K[str(scene)]))
                             if base else None)
    return rows


MODE_K = {}


def reduced_mass(scene: Path) -> float:
    sc = load(scene)
    m = sc.model
    masses = [float(m.body_mass[m.body(n).id]) for n in ("trough", "reactive_mass")]
    return masses[0] * masses[1] / (masses[0] + masses[1])


def peak(rows, direction="up") -> dict:
    best = max((r for r in rows if r["direction"] == direction), key=lambda r: r["double_amplitude_mm"])
    return {"frequency_hz": best["value"], "double_amplitude_mm": best["double_amplitude_mm"],
            "frequency_ratio": best["frequency_ratio"]}


def frequency_sweeps(scene: Path, bias_values, spec: str, max_s: float, sets=()) -> list[dict]:
    out = []
    curve_list = [c for ni in bias_values
                  for c in curves(str(scene), list(sets) + [f"magnet.bias_ampere_turns={ni}"], spec, "up", chunk_s=0.4,
                                  max_s=max_s, tol=0.02)]
    rows = sweep(curve_list, workers=1)
    n = len(curve_list[0].values)
    for i, ni in enumerate(bias_values):
        part = rows[i * n:(i + 1) * n]
        out.append({"bias_ampere_turns": ni, "peak": peak(part),
                    "points": [{k: r[k] for k in ("value", "double_amplitude_mm", "frequency_ratio", "impacts")}
                               for r in part]})
    return out


@suite.case(results=("magnetic_circuit.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    start = time.time()
    result = {"book_table_iii_1": TABLE}
    result["table_iii_1"] = table_iii_1()
    for scene in (S50, S25):
        mu = reduced_mass(scene)
        base, _ = simulate(load(scene, ["magnet.voltage_v=20", "magnet.switch_off_s=0.3"]), 1.0)
        MODE_K[str(scene)] = mu * (2 * math.pi * base["free_decay"]["frequency_hz"]) ** 2
    result["free_decay_50hz"] = free_decay_shift(S50, (0, 500, 1000, 1500))
    result["free_decay_25_50"] = free_decay_shift(S25, (0, 872, 1744))
    result["sweep_50hz"] = frequency_sweeps(S50, (0, 1000), "magnet.frequency_hz=44:60:1", 2.0)
    result["sweep_25_50"] = frequency_sweeps(S25, (0, 872), "magnet.frequency_hz=46:54:1", 2.0, IRON25)
    result["mode_stiffness_n_m"] = MODE_K
    result["wall_s"] = time.time() - start
    for r in result["table_iii_1"]:
        print(f"{r['reading']} H={r['h_a_m']}: 2A {r['double_amplitude_mm']:.2f} mm ratio {r['frequency_ratio']:.3f} "
              f"impacts {r['impacts']} swing {r['flux_swing_half_wb']:.2e} Q22 {r['q_iii22_1e2']} "
              f"Qsw {r['q_swing_1e2']} Qsim {r['q_simulated_1e2']}")
    for key in ("free_decay_50hz", "free_decay_25_50"):
        for r in result[key]:
            print(key, {k: (round(v, 5) if isinstance(v, float) else v) for k, v in r.items()})
    for key in ("sweep_50hz", "sweep_25_50"):
        for r in result[key]:
            print(key, r["bias_ampere_turns"], r["peak"], [(p["value"], round(p["double_amplitude_mm"], 3),
                                                             round(p["frequency_ratio"], 2)) for p in r["points"]])
    print(f"wall {result['wall_s']:.0f} s")
    write_results("magnetic_circuit", result)
    return 0

