"""The two-gap exciter (seed 000 Part III section 4) in its three readings of eq. III.8, against
the seed's statements (Fig. III.4, III.5):

- amplitude-frequency curves, run up and run down with continuation (vibro.experiments.sweep), of
  the `relay`, `parallel` and `switching` readings on scenes/two_gap_25hz.xml at the scene's
  120 V and the seed's 212.1 V (U0 = 300 V), and of the relay reading on two_gap_27p5hz.xml;
- switch-on from rest: the response at 41-47 Hz for eight supply phases at the scene's step and
  at half of it (how robust the seed's 46/47 Hz boundary is);
- without the diode: switch-on from rest at a voltage zero, 20 s runs (the mode must last),
  against the same with the diode, at 150 V and 212.1 V.

    python -m bench run two_gap_readings [--step 1.0]

Writes bench/results/two_gap_readings.json (about 5 minutes on two cores).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments import sweep
from vibro.experiments.run import simulate

SCENE_25 = ROOT / "scenes" / "two_gap_25hz.xml"
SCENE_27 = ROOT / "scenes" / "two_gap_27p5hz.xml"
READINGS = ("relay", "parallel", "switching")
PHASES_DEG = (0, 45, 90, 135, 180, 225, 270, 315)


def curves(step: float) -> dict:
    """Run-up and run-down curves of every reading and voltage: {label: [rows]}."""
    jobs = {}
    for reading in READINGS:
        for volts in (120.0, 212.1):
            jobs[f"25 Hz, {reading}, {volts:g} V"] = (SCENE_25, [f"magnet.model={reading}", f"magnet.voltage_v={volts}"],
                                                       f"magnet.frequency_hz=36:56:{step}")
    jobs["27.5 Hz, relay, 120 V"] = (SCENE_27, ["magnet.run_up_s=0"], f"magnet.frequency_hz=40:58:{step}")
    out = {}
    for label, (scene, assignments, text) in jobs.items():
        rows = sweep.sweep(sweep.curves(str(scene), assignments, text, "both"))
        out[label] = [{k: row[k] for k in ("direction", "value", "frequency_ratio", "double_amplitude_mm",
                                           "force_peak_n", "force_min_n", "impacts")} for row in rows]
        band = {d: [r["value"] for r in rows if r["direction"] == d and abs(r["frequency_ratio"] - 0.5) < 0.01]
                for d in ("up", "down")}
        print(f"{label}: half-frequency mode up {_span(band['up'])}, down {_span(band['down'])}", flush=True)
    return out


def _span(values: list[float]) -> str:
    return f"{min(values):g}-{max(values):g} Hz" if values else "none"


def point(scene: Path, duration_s: float, assignments: list[str]) -> dict:
    summary, _ = simulate(load(scene, assignments), duration_s)
    return {"frequency_ratio": summary["frequency_ratio"], "double_amplitude_mm": summary["double_amplitude_mm"],
            "steady_state": summary["steady_state"]}


def switch_on(frequencies: list[float]) -> dict:
    """From rest at every phase, at the scene's step and at half of it."""
    out = {}
    for timestep in (1e-4, 5e-5):
        for f in frequencies:
            rows = [point(SCENE_25, 6.0, [f"magnet.frequency_hz={f}", f"magnet.phase_deg={p}",
                                          f"sim.timestep_s={timestep}"]) for p in PHASES_DEG]
            formed = sum(abs(r["frequency_ratio"] - 0.5) < 0.01 for r in rows)
            out[f"{f:g} Hz, step {timestep:g} s"] = {"phases_deg": list(PHASES_DEG), "rows": rows,
                                                      "half_frequency_mode_from_phases": formed}
            print(f"switch-on {f:g} Hz, step {timestep:g} s: the mode from {formed} of {len(rows)} phases", flush=True)
    return out


def without_diode(frequencies: list[float]) -> dict:
    """From rest at a voltage zero (phase 0), 20 s each, with and without the diode."""
    out = {}
    for volts in (150.0, 212.1):
        for supply in ("halfwave", "ac"):
            rows = [dict(point(SCENE_25, 20.0, [f"magnet.voltage_v={volts}", f"magnet.frequency_hz={f}",
                                                f"magnet.supply={supply}", "magnet.phase_deg=0"]), frequency_hz=f)
                    for f in frequencies]
            formed = [r["frequency_hz"] for r in rows if abs(r["frequency_ratio"] - 0.5) < 0.01 and r["steady_state"]]
            out[f"{volts:g} V, {supply}"] = rows
            print(f"switch-on at phase 0, {volts:g} V, {supply}: the mode lasts 20 s at {_span(formed)}", flush=True)
    return out


@suite.case(results=("two_gap_readings.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=1.0, help="frequency step of the curves [Hz]")
    parser.add_argument("--out", help="the results file (default bench/results/two_gap_readings.json)")
    args = parser.parse_args(argv)
    write_results("two_gap_readings", {"curves": curves(args.step),
                                       "switch_on": switch_on([41.0, 44.0, 45.0, 46.0, 46.5, 47.0]),
                                       "without_diode": without_diode([float(f) for f in np.arange(36.0, 47.01, 1.0)])},
                  args.out)
    return 0
