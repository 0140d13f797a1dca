"""Convergence of the bed's transport velocity: time step, measurement window, initial packing.

The bed of bench/transport_speed.py (N = 1 000 spheres, periodic trough 0.1 m x 50 mm,
f = 50 Hz, beta = 30 deg, mu = 0.5, e = 0.5) in the hopping (Gamma = 2) and the sliding
(Gamma = 0.8) regime. For each: the velocity with the time step halved and doubled around the
scene's 0.2 ms, over the last half and the last quarter of the run, and for three pour
seeds. These are the vibro numbers of docs/validation.md, "Bulk transport".

    python bench/transport_convergence.py [--seconds 1.0] [--out bench/results/transport_convergence.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from transport_speed import SCENE, bed  # noqa: E402
from vibro import point_theory  # noqa: E402
from vibro.scene import load  # noqa: E402
from vibro.simulation import Simulation  # noqa: E402
from vibro.summary import bulk_load, summarize_load, versions  # noqa: E402

CASES = {"hopping": 2.0, "sliding": 0.8}


def run(gamma: float, seconds: float, timestep: float = 2e-4, seed: int = 1, contact_time: float = 0.0) -> dict:
    amplitude = point_theory.amplitude_for_throw_number(gamma, 50.0, np.radians(30.0))
    scene = load(SCENE, bed(1000, [f"drive.amplitude_m={amplitude}", f"sim.timestep_s={timestep}", f"load.seed={seed}",
                                   f"load.contact_time_s={contact_time}"]))
    sim = Simulation(scene, frame_rate_hz=0)
    start = time.perf_counter()
    record = sim.run(seconds)
    wall = time.perf_counter() - start
    figures = summarize_load(scene, bulk_load(scene), record)
    velocity = record["load.velocity_m_s"]
    per_period = round(0.02 / timestep)
    n = len(velocity) // per_period * per_period
    half = velocity[n // 2 // per_period * per_period:n]
    quarter = velocity[3 * n // 4 // per_period * per_period:n]
    return {"gamma": gamma, "timestep_s": timestep, "seed": seed, "seconds": seconds, "wall_s": wall,
            "contact_time_s": contact_time or 10 * timestep,
            "transport_velocity_mm_s": figures["transport_velocity_mm_s"],
            "last_half_mm_s": float(half.mean() * 1e3), "last_quarter_mm_s": float(quarter.mean() * 1e3),
            "block_spread_mm_s": figures["transport_velocity_block_spread_mm_s"],
            "window_s": figures["transport_window_s"], "airborne_fraction": figures["airborne_fraction"],
            "bed_height_mm": figures.get("bed_height_mm"), "median_mm_s": figures.get("transport_velocity_median_mm_s")}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    parser.add_argument("--contact-time", type=float, default=0.0,
                        help="collision duration held fixed while the step changes [s]; 0: 10 steps (changes with it)")
    parser.add_argument("--timesteps", type=float, nargs="+", default=[2e-4, 1e-4, 4e-4])
    parser.add_argument("--seeds", type=int, nargs="*", default=[2, 3], help="further pour seeds at the first time step")
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "transport_convergence.json"))
    args = parser.parse_args(argv)
    runs = []
    for case in args.cases:
        gamma = CASES[case]
        for timestep in args.timesteps:
            print(f"{case}: dt = {timestep:g} s", flush=True)
            runs.append(dict(run(gamma, args.seconds, timestep, contact_time=args.contact_time), case=case))
        for seed in args.seeds:
            print(f"{case}: seed {seed}", flush=True)
            runs.append(dict(run(gamma, args.seconds, args.timesteps[0], seed=seed, contact_time=args.contact_time),
                             case=case))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps({"versions": versions(), "runs": runs}, indent=2) + "\n")
    for r in runs:
        print(f"{r['case']:8s} dt={r['timestep_s']:.0e} seed={r['seed']}: {r['transport_velocity_mm_s']:.2f} mm/s "
              f"(last half {r['last_half_mm_s']:.2f}, last quarter {r['last_quarter_mm_s']:.2f}), {r['wall_s']:.0f} s wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
