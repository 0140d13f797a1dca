"""The material-point theory's transport velocity against the throw number, on a fine grid:
the reference curve under the particles and beds of docs/validation/ (point_theory.md, liggghts.md).

vibro.references.point_theory.simulate_point (Blekhman; Goncharevich, seed 000 ref. [1]:
event-driven, piecewise exact, no MuJoCo) at mu = 0.5, beta = 30 deg, alpha = 0, f = 50 Hz,
plastic impact (the setting of bench/point_comparison.py), Gamma = 0.2 to 3.2 in steps of 0.02.

    python bench/point_theory_curve.py

Writes bench/results/point_theory_curve.json; about 2 s.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import vibro  # noqa: E402
from vibro.core.versions import versions  # noqa: E402
from vibro.references import point_theory  # noqa: E402

OUT = ROOT / "bench" / "results" / "point_theory_curve.json"
FREQUENCY_HZ, BETA, MU = 50.0, math.radians(30.0), 0.5


def main() -> int:
    started = time.perf_counter()
    rows = []
    for gamma in np.round(np.arange(0.2, 3.2 + 1e-9, 0.02), 4):
        amplitude = point_theory.amplitude_for_throw_number(float(gamma), FREQUENCY_HZ, BETA)
        theory = point_theory.simulate_point(amplitude, FREQUENCY_HZ, BETA, 0.0, MU)
        rows.append({"gamma": float(gamma), "amplitude_mm": amplitude * 1e3,
                     "velocity_mm_s": theory.mean_velocity * 1e3, "flight_fraction": theory.flight_fraction})
    result = {"versions": {**versions(), "vibro": vibro.__version__},
              "settings": {"frequency_hz": FREQUENCY_HZ, "beta_deg": 30.0, "alpha_deg": 0.0, "mu": MU,
                           "restitution": 0.0},
              "rows": rows, "wall_s": time.perf_counter() - started}
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {OUT} ({len(rows)} points, {result['wall_s']:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
