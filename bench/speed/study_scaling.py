"""vibro study's scaling on this machine: a 16-point bed study on 2 workers against 1 worker,
and the cost per task against running the same points by hand in one process.

The study: the 1000-sphere bed on the kinematic trough (scenes/trough_dem.xml, native engine,
one thread), 4 drive amplitudes x 4 pour seeds, 2 s each (studies/bed_transport_seeds.toml's
grid with one more seed). By hand: the same 16 runs one after another with
``vibro.experiments.run.simulate`` in this process, no engine. The three are timed in this one
process, one after another, so that they compare as ratios on a noisy machine.

    python -m bench run study_scaling [--seconds 2]

Writes bench/results/study_scaling.json (about 3 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate
from vibro.experiments.study import runner, spec

STUDY = """scene = "{scene}"
duration_s = {seconds}
seeds = 4
collect = ["load.transport_velocity_mm_s", "load.throw_number"]

[grid]
"drive.amplitude_m" = [0.00016, 0.0002, 0.0003, 0.0004]
"""


@suite.case(results=("study_scaling.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args(argv)
    folder = Path(tempfile.mkdtemp(prefix="vibro-study-scaling-"))
    path = folder / "study.toml"
    path.write_text(STUDY.format(scene=ROOT / "scenes" / "trough_dem.xml", seconds=args.seconds))
    study = spec.read(path)
    tasks = study.tasks()
    for _, params, seed in tasks:   # the settled beds into the cache before timing
        Simulation(load(study.scene, study.assignments(params, seed)), frame_rate_hz=0)

    start = time.perf_counter()
    by_hand = [simulate(load(study.scene, study.assignments(p, s)), study.duration_s)[0]["load"]
               ["transport_velocity_mm_s"] for _, p, s in tasks]
    hand_s = time.perf_counter() - start
    walls = {}
    results = {}
    for workers in (1, 2):
        out = folder / f"out{workers}"
        start = time.perf_counter()
        store = runner.run(study, out, workers=workers, progress=False)
        walls[workers] = time.perf_counter() - start
        results[workers] = [store.rows[k]["load.transport_velocity_mm_s"] for k, _, _ in tasks]
        print(f"{workers} worker(s): {walls[workers]:.1f} s", flush=True)
    shutil.rmtree(folder, ignore_errors=True)
    report = {
        "runs": len(tasks), "seconds_each": study.duration_s,
        "by_hand_s": hand_s, "one_worker_s": walls[1], "two_workers_s": walls[2],
        "speedup_two_over_one": walls[1] / walls[2],
        "overhead_per_task_s": (walls[1] - hand_s) / len(tasks),
        "overhead_per_task_share": (walls[1] - hand_s) / hand_s,
        "same_numbers": results[1] == results[2] == by_hand,
    }
    print(json.dumps(report, indent=1))
    write_results("study_scaling", report)
    return 0
