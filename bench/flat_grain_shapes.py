"""Row 3 of the native engine's checks beyond its tests: non-rolling grains of three footprints
on the kinematic trough against the material-point theory, at two contact stiffnesses.

The grain of tests/test_dem_clumps.py (4 spheres of 0.6 r in a square of side r: "tablet"), a
wider square (side 2 r) and a hexagon (7 spheres of 0.6 r, r from the centre), radius 5 mm,
2500 kg/m^3, mu = 0.5, e = 0.1, 50 Hz, beta = 30 deg, on a plane; settled 0.3 s, then 10
periods of run-in and 30 timed. Reference: vibro.references.point_theory.simulate_point
(impact with restitution e = 0.1, Coulomb impulse at landing). Also the grain's tilt (the angle
of its axis from the vertical), sampled once a period.

    python bench/flat_grain_shapes.py

Writes bench/results/flat_grain_shapes.json.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

SHAPES = {
    "tablet (test)": [[sx * 0.5, sy * 0.5, 0.0, 0.6] for sx in (-1, 1) for sy in (-1, 1)],
    "wide square": [[sx * 1.0, sy * 1.0, 0.0, 0.6] for sx in (-1, 1) for sy in (-1, 1)],
    "hexagon": [[0.0, 0.0, 0.0, 0.6]] + [[math.cos(a), math.sin(a), 0.0, 0.6] for a in np.arange(6) * math.pi / 3],
}
STIFFNESS = {1e7: 2e-5, 1e9: 3e-6}   # Young's modulus [Pa]: time step [s]


def run(members: np.ndarray, gamma: float, youngs: float, timestep: float) -> dict:
    from test_dem_clumps import grain_on_trough   # the test's grain procedure

    ours, theory, tilts = grain_on_trough(members, gamma, 0.1, youngs, timestep)
    return {"velocity_mm_s": 1e3 * ours, "theory_mm_s": 1e3 * theory, "difference": ours / theory - 1,
            "tilt_mean_deg": float(np.mean(tilts)), "tilt_max_deg": float(np.max(tilts))}


def main() -> int:
    from vibro.analysis.summary import versions

    out = {"versions": versions(), "runs": []}
    for name, members in SHAPES.items():
        for youngs, timestep in STIFFNESS.items():
            for gamma in (2.0, 3.0):
                r = dict(run(np.array(members), gamma, youngs, timestep), shape=name, youngs_modulus=youngs,
                         timestep_s=timestep, gamma=gamma)
                out["runs"].append(r)
                print(f"{name:14} E {youngs:.0e} Gamma {gamma}: {r['velocity_mm_s']:.2f} against "
                      f"{r['theory_mm_s']:.2f} mm/s ({100 * r['difference']:+.1f} %), tilt {r['tilt_mean_deg']:.2f} "
                      f"(max {r['tilt_max_deg']:.2f}) deg", flush=True)
    path = ROOT / "bench" / "results" / "flat_grain_shapes.json"
    path.write_text(json.dumps(out, indent=1))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
