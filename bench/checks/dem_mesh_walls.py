"""The peer's bed on a trough of triangles against the same trough of boxes (vibro.dem).

The case of bench/peers/README.md (1000 spheres r = 2 mm +-10 %, E = 1e7 Pa, nu = 0.3, mu = 0.5,
e = 0.5, 50 Hz, beta = 30 deg; sliding Gamma 0.8 and hopping Gamma 2) on a trough 50 mm wide,
periodic along its 0.1 m length (the engine's own periodic boundary, as LIGGGHTS's `boundary p`),
in the trough's frame (the drive as an inertial field). Its floor and side walls are either
three box geoms or one open shell mesh of six triangles with the same inner faces, both longer
than the period. The engine's pour (native/pour.c) is stirred by random velocities and settles for 0.4 s;
three seeds of those; the transport velocity is the mean velocity of all
spheres along the trough over the last 0.5 s of 1 s of drive, in whole periods. The box trough is
the reference: it agrees with LIGGGHTS on this case (docs/validation/liggghts.md,
"vibro.dem against LIGGGHTS"); the mesh trough should agree with it within the seeds' spread.

    python -m bench run dem_mesh_walls [--seeds 1 2 3] [--seconds 1.0]

Writes bench/results/dem_mesh_walls.json.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from bench.peers.bed import (BETA_DEG, DENSITY, FREQUENCY, FRICTION, POISSON, RADIUS, RESTITUTION, SPREAD, WIDTH,
                             YOUNGS, timestep)
from bench import suite
from bench.suite import write_results

LENGTH, DEPTH, MARGIN, WALL = 0.1, 0.06, 0.02, 0.005
CASES = {"sliding": 0.8, "hopping": 2.0}


def walls_xml(kind: str) -> tuple[str, str]:
    """(assets, geoms) of the trough: floor z = 0 and side walls y = +-W/2, from x = -MARGIN to
    LENGTH + MARGIN."""
    x0, x1, w = -MARGIN, LENGTH + MARGIN, WIDTH / 2
    if kind == "boxes":
        half = (x1 - x0) / 2
        mid = (x0 + x1) / 2
        return "", (f'<geom type="box" size="{half} {w + WALL} {WALL}" pos="{mid} 0 {-WALL}"/>'
                    f'<geom type="box" size="{half} {WALL} {DEPTH}" pos="{mid} {w + WALL} {DEPTH}"/>'
                    f'<geom type="box" size="{half} {WALL} {DEPTH}" pos="{mid} {-w - WALL} {DEPTH}"/>')
    corners = [(x0, -w, 0), (x1, -w, 0), (x1, w, 0), (x0, w, 0), (x0, -w, 2 * DEPTH), (x1, -w, 2 * DEPTH),
               (x1, w, 2 * DEPTH), (x0, w, 2 * DEPTH)]
    faces = [(0, 1, 2), (0, 2, 3), (0, 4, 5), (0, 5, 1), (3, 2, 6), (3, 6, 7)]   # floor, y = -w, y = +w
    from vibro.plugins.load import dem

    return dem.mesh_asset("trough", corners, faces, shell=True), '<geom type="mesh" mesh="trough"/>'


def run(kind: str, gamma: float, seed: int, seconds: float) -> dict:
    import mujoco

    from vibro.plugins.load import dem

    dt = timestep()
    config = {"count": 1000, "radius": RADIUS, "radius_spread": SPREAD, "density": DENSITY, "youngs_modulus": YOUNGS,
              "poisson": POISSON, "friction": FRICTION, "restitution": RESTITUTION, "seed": seed,
              "fill": f"0 {-WIDTH / 2} 0 {LENGTH} {WIDTH / 2} {DEPTH}", "periodic": f"0 0 0 1 0 0 {LENGTH}"}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
    assets, geoms = walls_xml(kind)
    model = mujoco.MjModel.from_xml_string(f"""<mujoco><option timestep="{dt}" integrator="Euler"/>
      <asset>{assets}</asset>
      <extension><plugin plugin="vibro.dem"><instance name="load">{entries}</instance></plugin></extension>
      <worldbody><body name="trough"><plugin instance="load"/>{geoms}</body></worldbody></mujoco>""")
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    # the pour is a jittered lattice, which on a level floor may settle in rows; random starting
    # velocities (0.1 m/s) make it a random packing, the same for both troughs at a seed
    bed.vel[:] = np.random.default_rng(seed).normal(0.0, 0.1, bed.vel.shape)
    mujoco.mj_step(model, data, nstep=round(0.4 / dt))                    # settle, undriven
    omega = 2 * math.pi * FREQUENCY
    beta = math.radians(BETA_DEG)
    amplitude = gamma * 9.81 / (omega**2 * math.sin(beta))
    bed.frame_acceleration(amplitude=amplitude * omega**2 * np.array([math.cos(beta), 0.0, math.sin(beta)]),
                           omega=omega, phase=-omega * data.time)
    per_period = round(1 / FREQUENCY / dt)
    sample = max(per_period // 20, 1)
    periods = round(seconds * FREQUENCY)
    velocities = []
    start = time.perf_counter()
    for k in range(periods * per_period // sample):
        mujoco.mj_step(model, data, nstep=sample)
        if k * sample >= periods * per_period / 2:
            velocities.append(float(bed.vel[:, 0].mean()))
    wall = time.perf_counter() - start
    return {"walls": kind, "gamma": gamma, "seed": seed, "transport_velocity_mm_s": 1e3 * float(np.mean(velocities)),
            "wall_s": wall, "inside": bool(np.all(np.abs(bed.pos[:, 1]) < WIDTH / 2) and np.all(bed.pos[:, 2] > 0))}


@suite.case(results=("dem_mesh_walls.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--out", help="the results file (default bench/results/dem_mesh_walls.json)")
    args = parser.parse_args(argv)

    runs = []
    for case, gamma in CASES.items():
        for kind in ("boxes", "mesh"):
            for seed in args.seeds:
                row = {"case": case, **run(kind, gamma, seed, args.seconds)}
                runs.append(row)
                print(json.dumps(row), flush=True)
    summary = {}
    for case in CASES:
        means = {kind: [r["transport_velocity_mm_s"] for r in runs if r["case"] == case and r["walls"] == kind]
                 for kind in ("boxes", "mesh")}
        walls = {kind: float(np.mean([r["wall_s"] for r in runs if r["case"] == case and r["walls"] == kind]))
                 for kind in ("boxes", "mesh")}
        summary[case] = {kind: {"mean_mm_s": float(np.mean(v)), "std_mm_s": float(np.std(v, ddof=1))}
                         for kind, v in means.items()}
        summary[case]["mesh_over_boxes"] = summary[case]["mesh"]["mean_mm_s"] / summary[case]["boxes"]["mean_mm_s"]
        summary[case]["wall_time_mesh_over_boxes"] = walls["mesh"] / walls["boxes"]
    print(json.dumps(summary, indent=1))
    write_results("dem_mesh_walls", {"seconds": args.seconds, "timestep_s": timestep(), "runs": runs,
                                     "summary": summary}, args.out)
    return 0
