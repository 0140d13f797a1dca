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
    import mujoco
    import test_dem_clumps as grains
    from vibro.references import point_theory

    model, data, bed, spheres = grains.engine_scene(members, timestep=timestep, youngs_modulus=youngs)
    bed.pos[0] = [0.0, 0.0, -0.005 * float((spheres[:, 2] - spheres[:, 3]).min())]
    bed.flag[:] = 3.0
    mujoco.mj_step(model, data, nstep=round(0.3 / timestep))
    amplitude = point_theory.amplitude_for_throw_number(gamma, grains.F, grains.BETA)
    omega = 2 * math.pi * grains.F
    direction = np.array([math.cos(grains.BETA), 0.0, math.sin(grains.BETA)])
    bed.frame_acceleration(amplitude=amplitude * omega**2 * direction, omega=omega, phase=-omega * data.time)
    per = round(1 / grains.F / timestep)
    mujoco.mj_step(model, data, nstep=10 * per)
    x0, t0, tilts = bed.pos[0, 0], data.time, []
    for _ in range(30):
        mujoco.mj_step(model, data, nstep=per)
        q = bed.quat[0]
        tilts.append(math.degrees(2 * math.asin(min(1.0, math.hypot(q[1], q[2])))))
    ours = (bed.pos[0, 0] - x0) / (data.time - t0)
    theory = point_theory.simulate_point(amplitude, grains.F, grains.BETA, 0.0, grains.MU, e=0.1).mean_velocity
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
