"""Cost per step of vibro's loop (electromagnet in Python) against a bare MuJoCo step.

Writes bench/results/step_cost.json: machine, versions and, for each shipped feeder
scene, microseconds per step of
  - vibro: Simulation.run (mj_step1, electromagnet, recording, mj_step2),
  - bare_python: mujoco.mj_step called once per step from Python, constant ctrl,
  - bare_c: mujoco.mj_step(model, data, nstep) -- the loop in C, constant ctrl,
and their ratios (same process, same model); the 50 Hz scene's loop part by part (Python loops
that add vibro's parts one at a time: the two halves of the step, the force models, the record);
and the wall time of `vibro run` on 2 s of the 50 Hz scene with a rerun recording.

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
from vibro.core.simulation import Simulation, _sampler

SCENES = ["scenes/em_feeder_50hz.xml", "scenes/em_feeder_25_50.xml", "scenes/inertial_conveyor.xml"]


def best_of(repeat: int, fn) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def best_in_turn(repeat: int, loops: dict, reset) -> dict:
    """The best time of each loop over ``repeat`` rounds that run every loop in turn, ``reset()``
    before each (a slow spell of the machine then hits all of them) [s]."""
    best = dict.fromkeys(loops, float("inf"))
    for _ in range(repeat):
        for name, loop in loops.items():
            reset()
            start = time.perf_counter()
            loop()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def measure(path: str, steps: int, repeat: int) -> dict:
    scene = load(ROOT / path)
    sim = Simulation(scene)
    duration = steps * sim.dt

    model, data = scene.model, mujoco.MjData(scene.model)

    def reset():
        sim.reset()
        mujoco.mj_resetData(model, data)
        data.ctrl[:] = -100.0  # a constant ctrl (attraction [N] on a magnet; the cost is what is measured)

    def bare_python():
        for _ in range(steps):
            mujoco.mj_step(model, data)

    loops = {"vibro": lambda: sim.run(duration), "bare_python": bare_python,
             "bare_c": lambda: mujoco.mj_step(model, data, steps)}
    us = {name: t / steps * 1e6 for name, t in best_in_turn(repeat, loops, reset).items()}
    return {
        "scene": path, "steps": steps, "timestep_s": sim.dt, "nv": model.nv,
        "us_per_step": us,
        "ratio_vs_bare_python": us["vibro"] / us["bare_python"],
        "ratio_vs_bare_c": us["vibro"] / us["bare_c"],
    }


def loop_parts(path: str, steps: int, repeat: int) -> dict:
    """Microseconds a step of Python step loops that add the parts of vibro's loop one at a time,
    on one scene (its Simulation's model and data), the loops run in turn ``repeat`` times and the
    best of each kept: where the loop's time goes beside MuJoCo's step."""
    import numpy as np

    sim = Simulation(load(ROOT / path))
    m, d, forces = sim.model, sim.data, sim.scene.forces
    step, step1, step2 = mujoco.mj_step, mujoco.mj_step1, mujoco.mj_step2
    applies, sample = [f.apply for f in forces], _sampler(forces)   # as the loop samples
    signals = np.empty((steps, sum(len(f.SIGNALS) for f in forces)))
    ids = [m.body(b).id for b in sim.bodies]
    lo, hi = min(ids), max(ids) + 1
    pos, quat, times = np.empty((steps, hi - lo, 3)), np.empty((steps, hi - lo, 4)), np.empty(steps)
    body_pos, body_quat = d.xpos[lo:hi], d.xquat[lo:hi]

    def mj_step_alone():
        for _ in range(steps):
            step(m, d)

    def parts(forces_too: bool, signals_too: bool, poses_too: bool):
        def loop():
            for r in range(steps):
                step1(m, d)
                if forces_too:
                    for apply in applies:
                        apply(d)
                if signals_too:
                    signals[r] = sample()
                if poses_too:
                    pos[r] = body_pos
                    quat[r] = body_quat
                    times[r] = d.time
                step2(m, d)
        return loop

    def simulation_run():
        sim.run(steps * sim.dt)

    loops = {"mj_step": mj_step_alone, "mj_step1 + mj_step2": parts(False, False, False),
             "+ the force models' apply": parts(True, False, False), "+ the record's signals": parts(True, True, False),
             "+ the recorded bodies' poses and the time": parts(True, True, True),
             "Simulation.run (the whole loop)": simulation_run}
    best = best_in_turn(repeat, loops, sim.reset)
    return {"scene": path, "steps": steps, "us_per_step": {name: t / steps * 1e6 for name, t in best.items()}}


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
        "loop_parts": loop_parts(SCENES[0], args.steps, args.repeat),
        "cli_run_2s": cli_wall_time(max(1, args.repeat // 2)),
    }
    for s in result["scenes"]:
        us = s["us_per_step"]
        print(f"{s['scene']}: vibro {us['vibro']:.2f} us/step, bare mj_step {us['bare_python']:.2f} (Python loop) / "
              f"{us['bare_c']:.2f} (C loop); ratio {s['ratio_vs_bare_python']:.2f} / {s['ratio_vs_bare_c']:.2f}")
    parts = result["loop_parts"]
    print(f"{parts['scene']}, the loop part by part [us/step]: " +
          ", ".join(f"{name} {us:.2f}" for name, us in parts["us_per_step"].items()))
    run = result["cli_run_2s"]
    print(f"vibro run 2 s with --save: {run['wall_time_s']:.2f} s wall ({run['simulation_wall_time_s']:.2f} s simulating), "
          f".rrd {run['rrd_bytes'] / 1e6:.2f} MB")
    write_results("step_cost", result, args.out)
    return 0
