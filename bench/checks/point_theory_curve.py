"""The material-point theory's transport velocity against the throw number, on a fine grid:
the reference curve under the particles and beds of docs/validation/ (point_theory.md, liggghts.md).

vibro.references.point_theory.simulate_point (Blekhman; Goncharevich, seed 000 ref. [1]:
event-driven, piecewise exact, no MuJoCo) at mu = 0.5, beta = 30 deg, alpha = 0, f = 50 Hz,
plastic impact (the setting of bench/checks/point_comparison.py), Gamma = 0.2 to 3.2 in steps of 0.02.

    python -m bench run point_theory_curve

Writes bench/results/point_theory_curve.json; about 2 s.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from bench import suite
from bench.suite import write_results
from vibro.references import point_theory

FREQUENCY_HZ, BETA, MU = 50.0, math.radians(30.0), 0.5


@suite.case(results=("point_theory_curve.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    started = time.perf_counter()
    rows = []
    for gamma in np.round(np.arange(0.2, 3.2 + 1e-9, 0.02), 4):
        amplitude = point_theory.amplitude_for_throw_number(float(gamma), FREQUENCY_HZ, BETA)
        theory = point_theory.simulate_point(amplitude, FREQUENCY_HZ, BETA, 0.0, MU)
        rows.append({"gamma": float(gamma), "amplitude_mm": amplitude * 1e3,
                     "velocity_mm_s": theory.mean_velocity * 1e3, "flight_fraction": theory.flight_fraction})
    result = {"settings": {"frequency_hz": FREQUENCY_HZ, "beta_deg": 30.0, "alpha_deg": 0.0, "mu": MU,
                           "restitution": 0.0},
              "rows": rows, "wall_s": time.perf_counter() - started}
    print(f"{len(rows)} points, {result['wall_s']:.1f} s")
    write_results("point_theory_curve", result)
    return 0
