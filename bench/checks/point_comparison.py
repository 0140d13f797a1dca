"""One particle on the kinematic trough against the material-point theory, Gamma 0.5 to 3.

mu = 0.5, beta = 30 deg, alpha = 0, f = 50 Hz. Columns: the theory (vibro.references.point_theory,
plastic impact), MuJoCo's cube (cannot roll; e = 0.1), a sphere with rolling resistance
(mu_r = 1: cannot roll) and a free sphere. The table of docs/validation/point_theory.md.

    python -m bench run point_comparison   # writes bench/results/point_comparison.json
"""

from __future__ import annotations

import argparse
import json
import math

from bench import suite
from bench.suite import write_results
from vibro.references import point_theory
from vibro.validation import single_particle

GAMMAS = (0.5, 0.8, 1.2, 1.6, 2.0, 2.5, 3.0)
BETA = math.radians(30.0)


@suite.case(results=("point_comparison.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    rows = []
    for gamma in GAMMAS:
        amplitude = point_theory.amplitude_for_throw_number(gamma, 50.0, BETA)
        theory = point_theory.simulate_point(amplitude, 50.0, BETA, 0.0, 0.5)
        box = single_particle(gamma)
        held = single_particle(gamma, shape="sphere", rolling=1.0)
        free = single_particle(gamma, shape="sphere")
        rows.append({"gamma": gamma, "amplitude_mm": amplitude * 1e3,
                     "theory_mm_s": theory.mean_velocity * 1e3, "theory_flight": theory.flight_fraction,
                     "box_mm_s": box["transport_velocity_mm_s"], "box_airborne": box["airborne_fraction"],
                     "held_sphere_mm_s": held["transport_velocity_mm_s"], "free_sphere_mm_s": free["transport_velocity_mm_s"],
                     "free_sphere_airborne": free["airborne_fraction"]})
        print(json.dumps({k: round(v, 3) for k, v in rows[-1].items()}), flush=True)
    write_results("point_comparison", {"rows": rows})
    return 0
