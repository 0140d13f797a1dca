"""Convergence of the bed's transport velocity: time step, collision time, window, initial packing.

The peer's bed (bench/peers/bed.py: N = 1 000 spheres, periodic trough 0.1 m x 50 mm,
f = 50 Hz, beta = 30 deg, mu = 0.5, e = 0.5) in the hopping (Gamma = 2) and the sliding
(Gamma = 0.8) regime, at the settings of scenes/trough_kinematic.xml (1 ms collisions,
0.25 ms Euler steps). For each regime: the step halved with the collision held at 1 ms (a
doubled step would leave the contact's time constant under two steps, which vibro refuses);
3 and 6 steps per collision (a step of 1/3000 s and its half);
the collision time halved and doubled at 4 steps per collision; the last half and the last
quarter of the run; two more pour seeds. These are the vibro numbers of
docs/validation/mujoco_contacts.md, "A bed on the kinematic trough: convergence".

    python -m bench run transport_convergence [--seconds 1.0] [--cases hopping sliding]
                                              [--out bench/results/transport_convergence.json]
"""

from __future__ import annotations

import argparse

from bench.peers.bed import CASES, SCENE, bed, run
from bench import suite
from bench.suite import write_results
from vibro.core.machine import bulk_load
from vibro.core.scene import load


def plan(step: float, contact: float) -> list[tuple[str, dict]]:
    """(what is varied, run arguments) around the scene's step and collision time."""
    return [("scene", {}),
            ("step halved", {"timestep": step / 2, "contact_time": contact}),
            ("3 steps per collision", {"timestep": step * 4 / 3, "contact_time": contact}),
            ("6 steps per collision", {"timestep": step * 2 / 3, "contact_time": contact}),
            ("collision halved", {"timestep": step / 2, "contact_time": contact / 2}),
            ("collision doubled", {"timestep": step * 2, "contact_time": contact * 2}),
            ("seed 2", {"seed": 2}), ("seed 3", {"seed": 3})]


@suite.case(results=("transport_convergence.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    parser.add_argument("--out", help="the results file (default bench/results/transport_convergence.json)")
    args = parser.parse_args(argv)
    scene = load(SCENE, bed(1000))
    step, contact = scene.model.opt.timestep, bulk_load(scene).p["contact_time_s"]
    runs = []
    for case in args.cases:
        for varied, kwargs in plan(step, contact):
            print(f"{case}: {varied}", flush=True)
            runs.append(dict(run(CASES[case], args.seconds, **kwargs), case=case, varied=varied))
    for r in runs:
        print(f"{r['case']:8s} {r['varied']:18s} dt={r['timestep_s'] * 1e3:.3f} ms tc={r['contact_time_s'] * 1e3:.2f} ms "
              f"seed={r['seed']}: {r['transport_velocity_mm_s']:.2f} mm/s (last half {r['last_half_mm_s']:.2f}, "
              f"last quarter {r['last_quarter_mm_s']:.2f}), {r['wall_s']:.0f} s wall")
    write_results("transport_convergence", {"runs": runs}, args.out)
    return 0
