"""Convergence of the bed's transport velocity: time step, collision time, window, initial packing.

The bed of bench/transport_speed.py (N = 1 000 spheres, periodic trough 0.1 m x 50 mm,
f = 50 Hz, beta = 30 deg, mu = 0.5, e = 0.5) in the hopping (Gamma = 2) and the sliding
(Gamma = 0.8) regime, at the settings of scenes/trough_kinematic.xml (1 ms collisions,
0.25 ms Euler steps). For each regime: the step halved with the collision held at 1 ms (a
doubled step would leave the contact's time constant under two steps, which vibro refuses);
3 and 6 steps per collision (a step of 1/3000 s and its half);
the collision time halved and doubled at 4 steps per collision; the last half and the last
quarter of the run; two more pour seeds. These are the vibro numbers of
docs/validation/mujoco_contacts.md, "A bed on the kinematic trough: convergence".

    python bench/transport_convergence.py [--seconds 1.0] [--cases hopping sliding]
                                          [--out bench/results/transport_convergence.json]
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
from vibro.references import point_theory  # noqa: E402
from vibro.core.scene import load  # noqa: E402
from vibro.core.simulation import Simulation  # noqa: E402
from vibro.core.machine import bulk_load  # noqa: E402
from vibro.analysis.summary import summarize_load  # noqa: E402
from vibro.core.versions import versions  # noqa: E402

CASES = {"hopping": 2.0, "sliding": 0.8}


def run(gamma: float, seconds: float, timestep: float | None = None, seed: int = 1,
        contact_time: float | None = None, assignments: list[str] | None = None) -> dict:
    """One bed run; ``timestep`` / ``contact_time`` None: the scene's; more ``--set`` assignments."""
    amplitude = point_theory.amplitude_for_throw_number(gamma, 50.0, np.radians(30.0))
    extra = [f"drive.amplitude_m={amplitude}", f"load.seed={seed}"] + (assignments or [])
    extra += [f"sim.timestep_s={timestep}"] if timestep else []
    extra += [f"load.contact_time_s={contact_time}"] if contact_time else []
    scene = load(SCENE, bed(1000, extra))
    timestep = scene.model.opt.timestep
    sim = Simulation(scene, frame_rate_hz=0)
    start = time.perf_counter()
    record = sim.run(seconds)
    wall = time.perf_counter() - start
    load_model = bulk_load(scene)
    figures = summarize_load(scene, load_model, record)
    velocity = record["load.velocity_m_s"]
    per_period = round(0.02 / timestep)
    n = len(velocity) // per_period * per_period
    half = velocity[n // 2 // per_period * per_period:n]
    quarter = velocity[3 * n // 4 // per_period * per_period:n]
    return {"gamma": gamma, "timestep_s": timestep, "seed": seed, "seconds": seconds, "wall_s": wall,
            "contact_time_s": load_model.p["contact_time_s"] or 10 * timestep,
            "transport_velocity_mm_s": figures["transport_velocity_mm_s"],
            "last_half_mm_s": float(half.mean() * 1e3), "last_quarter_mm_s": float(quarter.mean() * 1e3),
            "block_spread_mm_s": figures["transport_velocity_block_spread_mm_s"],
            "window_s": figures["transport_window_s"], "airborne_fraction": figures["airborne_fraction"],
            "bed_height_mm": figures.get("bed_height_mm"), "median_mm_s": figures.get("transport_velocity_median_mm_s")}


def plan(step: float, contact: float) -> list[tuple[str, dict]]:
    """(what is varied, run arguments) around the scene's step and collision time."""
    return [("scene", {}),
            ("step halved", {"timestep": step / 2, "contact_time": contact}),
            ("3 steps per collision", {"timestep": step * 4 / 3, "contact_time": contact}),
            ("6 steps per collision", {"timestep": step * 2 / 3, "contact_time": contact}),
            ("collision halved", {"timestep": step / 2, "contact_time": contact / 2}),
            ("collision doubled", {"timestep": step * 2, "contact_time": contact * 2}),
            ("seed 2", {"seed": 2}), ("seed 3", {"seed": 3})]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "transport_convergence.json"))
    args = parser.parse_args(argv)
    scene = load(SCENE, bed(1000))
    step, contact = scene.model.opt.timestep, bulk_load(scene).p["contact_time_s"]
    runs = []
    for case in args.cases:
        for varied, kwargs in plan(step, contact):
            print(f"{case}: {varied}", flush=True)
            runs.append(dict(run(CASES[case], args.seconds, **kwargs), case=case, varied=varied))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps({"versions": versions(), "runs": runs}, indent=2) + "\n")
    for r in runs:
        print(f"{r['case']:8s} {r['varied']:18s} dt={r['timestep_s'] * 1e3:.3f} ms tc={r['contact_time_s'] * 1e3:.2f} ms "
              f"seed={r['seed']}: {r['transport_velocity_mm_s']:.2f} mm/s (last half {r['last_half_mm_s']:.2f}, "
              f"last quarter {r['last_quarter_mm_s']:.2f}), {r['wall_s']:.0f} s wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
