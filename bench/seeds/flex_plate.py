"""Elastic trough bottom: MuJoCo 4's 2D flex shell against the simply supported plate (seed 000 Part I ch. 2).

A steel plate 400 x 200 x 2 mm, simply supported on all edges (boundary vertices pinned), as a
flexcomp grid with shell elasticity (elastic2d="both": stretching and the discrete-hinge bending
with D = E t^3 / (12 (1 - nu^2)), the book's eq. I.48), lumped mass rho t dx dy per vertex. Its
natural frequencies (vibro.core.modes.linearize, the same that `vibro modes` uses) beside the plate
formula p_ij = pi^2 ((i/a)^2 + (j/b)^2) sqrt(D / (rho t)) (the book's p_ij; f = p / (2 pi)) for
three grid refinements, to decide how vibro models an elastic bottom.

    python -m bench run flex_plate [--grids 9x5 17x9 33x17]

Writes bench/results/flex_plate.json (about 30 s; the finest grid most of it).
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np
from scipy.linalg import eigh

from bench import suite
from bench.suite import write_results
from vibro.core.modes import linearize
from vibro.plugins.elastic.elastic_bottom import plate_frequencies_hz

A, B, T, E, NU, RHO = 0.4, 0.2, 0.002, 2.1e11, 0.3, 7850.0


def plate_model(nx: int, ny: int) -> mujoco.MjModel:
    dx, dy = A / (nx - 1), B / (ny - 1)
    pins = [i * ny + j for i in range(nx) for j in range(ny) if i in (0, nx - 1) or j in (0, ny - 1)]
    return mujoco.MjModel.from_xml_string(f"""
<mujoco><option timestep="1e-5" gravity="0 0 0" integrator="discrete"/>
<worldbody><flexcomp name="plate" type="grid" count="{nx} {ny} 1" spacing="{dx} {dy} 1" dim="2" radius="0.001"
  mass="{RHO * T * dx * dy * nx * ny}">
  <elasticity young="{E}" poisson="{NU}" thickness="{T}" elastic2d="both"/>
  <contact contype="0" conaffinity="0"/>
  <pin id="{' '.join(map(str, pins))}"/>
</flexcomp></worldbody></mujoco>""")


def plate_formula_hz(count: int = 4) -> list[float]:
    """The lowest plate frequencies p_ij / (2 pi) [Hz] (vibro.plugins.elastic.elastic_bottom's formula)."""
    return sorted(float(f) for f in plate_frequencies_hz(A, B, T, E, NU, RHO, 5, 3).ravel())[:count]


def flex_modes_hz(nx: int, ny: int, count: int = 4) -> list[float]:
    model = plate_model(nx, ny)
    mass, stiffness, _ = linearize(model, model.qpos0.copy())
    lam = eigh(0.5 * (stiffness + stiffness.T), mass, eigvals_only=True)
    f = np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * math.pi)
    return [float(x) for x in f[f > 1.0][:count]]


@suite.case(results=("flex_plate.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grids", nargs="+", default=["9x5", "17x9", "33x17"])
    parser.add_argument("--out", help="the results file (default bench/results/flex_plate.json)")
    args = parser.parse_args(argv)
    reference = plate_formula_hz()
    rows = []
    for grid in args.grids:
        nx, ny = (int(v) for v in grid.split("x"))
        start = time.perf_counter()
        ours = flex_modes_hz(nx, ny)
        rows.append({"grid": grid, "flex_hz": ours, "ratio": [o / r for o, r in zip(ours, reference)],
                     "wall_s": time.perf_counter() - start})
        print(f"{grid:>6}: " + ", ".join(f"{o:.1f} Hz (x{o / r:.3f})" for o, r in zip(ours, reference)), flush=True)
    print("plate formula: " + ", ".join(f"{r:.1f} Hz" for r in reference))
    write_results("flex_plate", {"plate": {"a_m": A, "b_m": B, "t_m": T, "E_pa": E, "nu": NU, "rho_kg_m3": RHO},
                                 "plate_formula_hz": reference, "flex": rows}, args.out)
    return 0

