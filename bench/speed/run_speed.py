"""The user's path against LIGGGHTS: `vibro run` of the peer's bed on vibro.dem at LIGGGHTS's step,
one thread, against LIGGGHTS 3.8 on the same bed, the two in turn.

The bed of bench/peers/README.md (1000 spheres r = 2 mm +-10 %, E = 1e7 Pa, hopping at Gamma 2,
periodic along 0.1 m) at the peer's step (48 % of the Rayleigh time). Each try runs, as fresh
processes: `vibro run` with an empty bed cache (cold: the pour and its settling included), the
same again with the cache warm, and LIGGGHTS (its pour, 0.3 s of settling, the run). Figures:
the loop's simulated seconds per wall second (vibro: the summary's ``stages_s.loop``; LIGGGHTS:
its run's own timer), the whole command's wall time (process start to exit), vibro's stages
(``stages_s``), and, in this process, the loop's time a step against the engine's alone
(``mj_step(nstep)`` from a copy of the same state) on the same bed. The best try of each is the
figure (the machine's slow spells hit both codes in turn); every try is kept beside it.

    python -m bench run run_speed [--seconds 1] [--repeats 3] [--count 1000]

Writes bench/results/run_speed.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench import suite
from bench.peers import liggghts_peer
from bench.peers.bed import DEM, RAYLEIGH_FRACTION, SCENE, SPREAD, bed, timestep
from bench.suite import ROOT, write_results


def assignments(count: int) -> list[str]:
    return bed(count, DEM + [f"sim.timestep_s={timestep()!r}"])


def vibro_command(count: int, seconds: float, cache: Path) -> dict:
    """`vibro run` as the user runs it, in a fresh process: its wall time and its summary's stages."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "summary.json"
        sets = [item for a in assignments(count) for item in ("--set", a)]
        command = [sys.executable, "-m", "vibro.ui.cli", "run", str(SCENE), "--duration", repr(seconds), *sets,
                   "--json", str(out)]
        env = dict(os.environ, VIBRO_CACHE=str(cache), OMP_NUM_THREADS="1")
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, cwd=ROOT, env=env)
        wall = time.perf_counter() - start
        summary = json.loads(out.read_text())
    stages = summary["stages_s"]
    return {"command_s": wall, "stages_s": stages, "after_summary_s": wall - sum(stages.values()),
            "loop_sim_s_per_wall_s": summary["duration_s"] / stages["loop"],
            "transport_velocity_mm_s": summary.get("transport_velocity_mm_s")}


def liggghts_command(count: int, seconds: float) -> dict:
    out = liggghts_peer.run_case(n=count, case="hopping", duration_s=seconds, average_s=seconds / 2,
                                 radius_spread=SPREAD, rayleigh_fraction=RAYLEIGH_FRACTION)
    return {"command_s": out["process_wall_s"], "settle_s": out["settle_wall_s"], "loop_s": out["wall_s"],
            "loop_sim_s_per_wall_s": out["sim_s_per_wall_s"], "transport_velocity_mm_s": out["transport_velocity_mm_s"],
            "liggghts_version": out.get("liggghts_version")}


def loop_against_engine(count: int, seconds: float, repeats: int) -> dict:
    """vibro's step loop (Simulation.run) against the engine alone (mj_step(nstep)) on the same
    settled bed from the same state, one thread, best of ``repeats`` each, in turn."""
    import mujoco

    from vibro.core.scene import load
    from vibro.core.simulation import Simulation

    os.environ["OMP_NUM_THREADS"] = "1"
    sim = Simulation(load(SCENE, assignments(count)), frame_rate_hz=0)
    model, steps = sim.model, round(seconds / sim.dt)
    start_state = mujoco.MjData(model)
    mujoco.mj_copyData(start_state, model, sim.data)
    alone = mujoco.MjData(model)
    loops, engines = [], []
    for _ in range(repeats):
        mujoco.mj_copyData(sim.data, model, start_state)
        begin = time.perf_counter()
        sim.run(steps * sim.dt)
        loops.append((time.perf_counter() - begin) / steps)
        mujoco.mj_copyData(alone, model, start_state)
        begin = time.perf_counter()
        mujoco.mj_step(model, alone, nstep=steps)
        engines.append((time.perf_counter() - begin) / steps)
    return {"steps": steps, "loop_us_per_step": min(loops) * 1e6, "engine_us_per_step": min(engines) * 1e6,
            "loop_over_engine": min(loops) / min(engines),
            "loop_over_engine_median_of_pairs": statistics.median(a / b for a, b in zip(loops, engines)),
            "tries_loop_us": [t * 1e6 for t in loops], "tries_engine_us": [t * 1e6 for t in engines]}


def best(tries: list[dict], key: str = "command_s") -> dict:
    return dict(min(tries, key=lambda t: t[key]), tries=[t[key] for t in tries])


@suite.case(results=("run_speed.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=1.0, help="driven time of each run [s]")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", help="the results file (default bench/results/run_speed.json)")
    args = parser.parse_args(argv)
    if not liggghts_peer.available():
        print("LIGGGHTS not installed (apt-get install liggghts): nothing to compare with", file=sys.stderr)
        return 1
    cold, warm, peer = [], [], []
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as cache:
            cold.append(vibro_command(args.count, args.seconds, Path(cache)))
            warm.append(vibro_command(args.count, args.seconds, Path(cache)))
        peer.append(liggghts_command(args.count, args.seconds))
    cold_best, warm_best, peer_best = best(cold), best(warm), best(peer)
    loop_best = max(t["loop_sim_s_per_wall_s"] for t in cold + warm)
    peer_loop = max(t["loop_sim_s_per_wall_s"] for t in peer)
    loop = loop_against_engine(args.count, min(args.seconds, 0.5), args.repeats)
    out = {
        "case": {"count": args.count, "seconds": args.seconds, "scene": str(SCENE.relative_to(ROOT)),
                 "assignments": assignments(args.count), "threads": 1, "rayleigh_fraction": RAYLEIGH_FRACTION},
        "vibro_cold": cold_best, "vibro_warm": warm_best, "liggghts": peer_best,
        "ratios": {
            "loop_vs_liggghts": loop_best / peer_loop,
            "command_cold_vs_liggghts": peer_best["command_s"] / cold_best["command_s"],
            "command_warm_vs_liggghts": peer_best["command_s"] / warm_best["command_s"],
            "loop_over_engine": loop["loop_over_engine"],
        },
        "loop_against_engine": loop,
    }
    ratios = out["ratios"]
    print(f"vibro run, {args.count} spheres, {args.seconds:g} s: cold {cold_best['command_s']:.2f} s "
          f"({', '.join(f'{k} {v:.2f}' for k, v in cold_best['stages_s'].items())}), warm {warm_best['command_s']:.2f} s; "
          f"LIGGGHTS {peer_best['command_s']:.2f} s (loop {peer_best['loop_s']:.2f} s)")
    print(f"loop {ratios['loop_vs_liggghts']:.2f} x LIGGGHTS's, whole command cold {ratios['command_cold_vs_liggghts']:.2f} x, "
          f"warm {ratios['command_warm_vs_liggghts']:.2f} x; loop / engine alone {ratios['loop_over_engine']:.3f} "
          f"({loop['loop_us_per_step']:.1f} against {loop['engine_us_per_step']:.1f} us a step)")
    write_results("run_speed", out, args.out)
    return 0
