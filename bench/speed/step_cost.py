"""Cost per step of vibro's loop (electromagnet in Python) against a bare MuJoCo step.

Writes bench/results/step_cost.json: machine, versions and, for each shipped feeder
scene, microseconds per step of
  - vibro: Simulation.run (mj_step1, electromagnet, recording, mj_step2),
  - bare_python: mujoco.mj_step called once per step from Python, constant ctrl,
  - bare_c: mujoco.mj_step(model, data, nstep) -- the loop in C, constant ctrl,
and their ratios (same process, same model), plus the wall time of `vibro run` on
2 s of the 50 Hz scene with a rerun recording.

    python -m bench run step_cost [--steps 20000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.core.simulation import Simulation

SCENES = ["scenes/em_feeder_50hz.xml", "scenes/em_feeder_25_50.xml", "scenes/inertial_conveyor.xml"]


def best_of(repeat: int, fn) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def measure(path: str, steps: int, repeat: int) -> dict:
    scene = load(ROOT / path)
    sim = Simulation(scene)
    duration = steps * sim.dt

    def vibro_run():
        sim.reset()
        sim.run(duration)

    model, data = scene.model, mujoco.MjData(scene.model)
    data.ctrl[:] = -100.0  # a constant ctrl (attraction [N] on a magnet; the cost is what is measured)

    def bare_python():
        mujoco.mj_resetData(model, data)
        for _ in range(steps):
            mujoco.mj_step(model, data)

    def bare_c():
        mujoco.mj_resetData(model, data)
        mujoco.mj_step(model, data, steps)

    us = {name: best_of(repeat, fn) / steps * 1e6
          for name, fn in (("vibro", vibro_run), ("bare_python", bare_python), ("bare_c", bare_c))}
    return {
        "scene": path, "steps": steps, "timestep_s": sim.dt, "nv": model.nv,
        "us_per_step": us,
        "ratio_vs_bare_python": us["vibro"] / us["bare_python"],
        "ratio_vs_bare_c": us["vibro"] / us["bare_c"],
    }


def cli_wall_time(repeat: int) -> dict:
    """Wall time of the README's command, process start and rerun recording included."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "vibro.ui.cli", "run", str(ROOT / SCENES[0]), "--duration", "2",
               "--json", os.path.join(tmp, "out.json"), "--save", os.path.join(tmp, "run.rrd")]
        wall = best_of(repeat, lambda: subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT))
        summary = json.loads(Path(tmp, "out.json").read_text())
        size = os.path.getsize(os.path.join(tmp, "run.rrd"))
    return {"command": "vibro run scenes/em_feeder_50hz.xml --duration 2 --json out.json --save run.rrd",
            "wall_time_s": wall, "simulation_wall_time_s": summary["wall_time_s"], "rrd_bytes": size}


@suite.case(results=("step_cost.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--out", help="the results file (default bench/results/step_cost.json)")
    args = parser.parse_args(argv)
    result = {
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "scenes": [measure(path, args.steps, args.repeat) for path in SCENES],
        "cli_run_2s": cli_wall_time(max(1, args.repeat // 2)),
    }
    for s in result["scenes"]:
        us = s["us_per_step"]
        print(f"{s['scene']}: vibro {us['vibro']:.2f} us/step, bare mj_step {us['bare_python']:.2f} (Python loop) / "
              f"{us['bare_c']:.2f} (C loop); ratio {s['ratio_vs_bare_python']:.2f} / {s['ratio_vs_bare_c']:.2f}")
    run = result["cli_run_2s"]
    print(f"vibro run 2 s with --save: {run['wall_time_s']:.2f} s wall ({run['simulation_wall_time_s']:.2f} s simulating), "
          f".rrd {run['rrd_bytes'] / 1e6:.2f} MB")
    write_results("step_cost", result, args.out)
    return 0
