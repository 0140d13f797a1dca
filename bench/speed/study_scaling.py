"""vibro study's scaling on this machine: a 16-point bed study on 2 workers against 1 worker,
and the cost per task against running the same points by hand in one process.

The study: the 1000-sphere bed on the kinematic trough (scenes/trough_dem.xml, native engine,
one thread), 4 drive amplitudes x 4 pour seeds, 2 s each (studies/bed_transport_seeds.toml's
grid with one more seed). By hand: the same 16 runs one after another with
``vibro.analysis.summary.simulate`` in this process, no engine. The three are timed in this one
process, one after another, so that they compare as ratios on a noisy machine.

    python bench/study_scaling.py [--seconds 2]

Writes bench/results/study_scaling.json (about 3 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vibro.experiments.run import simulate  # noqa: E402
from vibro.core.versions import versions  # noqa: E402
from vibro.core.scene import load  # noqa: E402
from vibro.core.simulation import Simulation  # noqa: E402
from vibro.experiments.study import runner, spec  # noqa: E402

OUT = ROOT / "bench" / "results" / "study_scaling.json"
STUDY = """scene = "{scene}"
duration_s = {seconds}
seeds = 4
collect = ["load.transport_velocity_mm_s", "throw_number"]

[grid]
"drive.amplitude_m" = [0.00016, 0.0002, 0.0003, 0.0004]
"""


def main(argv=None) -> int:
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
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine()},
        "versions": versions(), "runs": len(tasks), "seconds_each": study.duration_s,
        "by_hand_s": hand_s, "one_worker_s": walls[1], "two_workers_s": walls[2],
        "speedup_two_over_one": walls[1] / walls[2],
        "overhead_per_task_s": (walls[1] - hand_s) / len(tasks),
        "overhead_per_task_share": (walls[1] - hand_s) / hand_s,
        "same_numbers": results[1] == results[2] == by_hand,
    }
    OUT.write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
