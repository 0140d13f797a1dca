"""Trajectories of the inertial conveyor's four isolator fastening points (seed 001 Fig. 9-10).

Two configurations of scenes/inertial_conveyor.xml, 20 s each from rest (start-up and
synchronization included): the lab bench as shipped (gamma 7 deg, nu 23 deg, centre of mass
0.132 m above the vibrators' line of action) and the resultant through the centre of mass
(seed 001 Table 2 row 1, vibro.builders.conveyor_variants.conveyor_variant). For each
fastening point its path in the vertical longitudinal plane over the last four rotor periods
of the steady segment (relative to its mean), and the summary's `point_trajectories`
(double amplitudes and angle of the major axis).

Reference: the paper's figures are not in the source text, only their reading (the feed and the
discharge section move differently when the resultant misses the centre of mass); the
quantitative reference is the free body in translation, 2 m_w e / (m_k + 2 m_w) along the
30 deg work direction (seed 001 Table 1: m_w = 4 kg, e = 21.1 mm, m_k = 50.92 kg), as
`vibro validate` checks it.

    python -m bench run isolator_trajectories [--seconds 20]

Writes bench/results/isolator_trajectories.json; about 6 s on one core.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.analysis.vibrators import fastening_points, point_positions
from vibro.builders.conveyor_variants import conveyor_variant
from vibro.core.scene import from_spec, load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "inertial_conveyor.xml"
CONFIGS = {"lab bench": None, "resultant through the centre of mass": (30.0, 0.0, 0.151, 0.0)}
M_W, E_M, M_K = 4.0, 0.0211, 50.92        # seed 001 Table 1, as vibro.validation.inertial_conveyor
PERIODS = 4


def scene_of(variant):
    return load(SCENE) if variant is None else from_spec(conveyor_variant(SCENE, *variant), SCENE)


def run(variant, seconds: float) -> dict:
    scene = scene_of(variant)
    summary, record = simulate(scene, seconds)
    dt = float(scene.model.opt.timestep)
    speed = float(np.mean(summary["rotor_speed_hz"]))
    count = round(PERIODS / speed / dt)
    seg = slice(len(record.time) - count, len(record.time))
    sites = fastening_points(scene)
    paths = {}
    for site, world in point_positions(scene, record, sites, seg).items():
        rel = (world - world.mean(axis=0)) * 1e3
        paths[site] = {"x_mm": rel[::4, 0].round(5).tolist(), "y_mm": rel[::4, 1].round(5).tolist(),
                       "z_mm": rel[::4, 2].round(5).tolist(),
                       "site_x_m": float(scene.model.site(site).pos[0])}
    return {"rotor_speed_hz": summary["rotor_speed_hz"], "synchronized": summary.get("synchronized"),
            "work_direction_double_amplitude_mm": summary.get("work_direction_double_amplitude_mm"),
            "work_direction_angle_deg": summary.get("work_direction_angle_deg"),
            "rocking_amplitude_rad": summary.get("rocking_amplitude_rad"),
            "point_trajectories": summary.get("point_trajectories"), "paths": paths,
            "path_sample_s": 4 * dt, "periods": PERIODS, "wall_time_s": record.wall_time_s}


@suite.case(results=("isolator_trajectories.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--out", help="the results file (default bench/results/isolator_trajectories.json)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    runs = {}
    for name, variant in CONFIGS.items():
        runs[name] = run(variant, args.seconds)
        for site, p in runs[name]["point_trajectories"].items():
            print(f"{name}: {site} {p['longitudinal_double_amplitude_mm']:.2f} / "
                  f"{p['vertical_double_amplitude_mm']:.2f} mm at {p['angle_deg']:.1f} deg", flush=True)
    free_body = 2 * M_W * E_M / (M_K + 2 * M_W) * 1e3
    result = {"scene": str(SCENE.relative_to(ROOT)),
              "seconds": args.seconds, "runs": runs,
              "free_body": {"amplitude_mm": free_body, "angle_deg": 30.0,
                            "source": "free body 2 m_w e / (m_k + 2 m_w), seed 001 Table 1; work direction 30 deg"},
              "wall_s": time.perf_counter() - started}
    write_results("isolator_trajectories", result, args.out)
    return 0

