"""Speed of a particle bed on a kinematic trough: vibro against LIGGGHTS in the same run.

The case of bench/peers/README.md: spheres r = 2 mm +-10 %, 2500 kg/m^3, mu = 0.5, e = 0.5,
trough 50 mm wide, periodic along x over L = 0.1 m per 1000 particles (same bed depth for
every N), f = 50 Hz, beta = 30 deg, throw number 2 (hopping). For N = 100, 1 000, 5 000:
simulated seconds per wall second and particle-steps per second on one core, the step's
profile from mjData.timer, and the transport velocity measured.

Both codes run at steps where the bed's transport velocity is converged (halving the step
changes it by < 5 %, hopping and sliding; bench/checks/transport_convergence.py,
bench/peers/liggghts_peer.py --rayleigh-fractions): vibro at the scene's 1 ms collisions in
0.25 ms steps (3 steps per collision are not converged for sliding beds), and
LIGGGHTS at 12 % of the Rayleigh time (the usual choice) and at 48 % (still converged). The settled bed is cached and not
timed (neither is LIGGGHTS's settling). The N = 1 000 bed with MuJoCo's default solver
settings (Newton, pyramidal cones, default impedance) and with the scene's earlier settings
(2 ms collisions in 0.2 ms implicitfast steps, midphase on) gives the "before" profiles.

    python -m bench run transport_speed [--seconds 0.3] [--counts 100 1000 5000] [--repeats 2] [--no-peer] [--threads 2]

Writes bench/results/transport_speed.json.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import mujoco

from bench.peers import liggghts_peer
from bench.peers.bed import GAMMA, SCENE, bed
from bench import suite
from bench.suite import write_results
from vibro.analysis.summary import summarize_load
from vibro.core.machine import bulk_load
from vibro.core.scene import load
from vibro.core.simulation import Simulation

TIMERS = ("POS_COLLISION", "POS_MAKE", "CONSTRAINT", "VELOCITY", "ADVANCE", "POS_KINEMATICS")


def run_vibro(count: int, seconds: float, naive: bool = False, threads: int = 0, extra: list[str] | None = None,
              label: str = "scene") -> dict:
    """Time ``seconds`` of the vibrating bed (after a short transient) and read the profile.

    threads > 0: MuJoCo's within-step thread pool (mju_threadpool: collision and island solve);
    extra: --set assignments on top of the scene's settings."""
    scene = load(SCENE, bed(count, extra))
    model = scene.model
    if naive:  # MuJoCo's defaults: Newton, 100 iterations, tolerance 1e-8, pyramidal cones, solimp
        model.geom_solimp[:] = [0.9, 0.95, 0.001, 0.5, 2.0]
        model.opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
        model.opt.iterations, model.opt.tolerance = 100, 1e-8
        model.opt.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL
        label = "mujoco defaults (Newton, pyramidal, solimp 0.9-0.95)"
    sim = Simulation(scene, frame_rate_hz=0)
    if threads:
        mujoco.mju_threadpool(sim.data, threads)
    sim.run(0.02 if naive else 0.1)   # transient after the settled state
    data = sim.data
    for timer in data.timer:
        timer.duration, timer.number = 0.0, 0
    start = time.perf_counter()
    record = sim.run(seconds)
    wall = time.perf_counter() - start
    steps = len(record.time)
    profile = {name.lower(): data.timer[getattr(mujoco.mjtTimer, f"mjTIMER_{name}")].duration / steps * 1e3
               for name in TIMERS}
    profile["step"] = data.timer[mujoco.mjtTimer.mjTIMER_STEP].duration / steps * 1e3
    profile["python_and_probes"] = wall / steps * 1e3 - profile["step"]
    load_figures = summarize_load(scene, bulk_load(scene), record) if not naive else {}
    return {"n": count, "settings": label, "assignments": extra or [], "threads": threads,
            "timestep_s": model.opt.timestep, "steps": steps, "simulated_s": steps * model.opt.timestep,
            "wall_s": wall, "sim_s_per_wall_s": steps * model.opt.timestep / wall,
            "particle_steps_per_s": count * steps / wall, "contacts_at_end": int(data.ncon),
            "profile_ms_per_step": profile,
            "transport_velocity_mm_s": load_figures.get("transport_velocity_mm_s")}


def run_floor(count: int, seconds: float) -> dict:
    """MuJoCo's step alone on the same bed: the drive as a time-varying gravity (the inertial
    field -a(t) of the translating trough frame is uniform per unit mass, as gravity is), no
    probes, no recording: what vibro could reach with nothing of its own in the loop."""
    scene = load(SCENE, bed(count))
    model = scene.model
    sim = Simulation(scene, frame_rate_hz=0)
    sim.run(0.1)
    data, drive = sim.data, scene.force("drive")
    gravity = model.opt.gravity.copy()
    steps = int(round(seconds / model.opt.timestep))
    start = time.perf_counter()
    for _ in range(steps):
        model.opt.gravity[:] = gravity - drive.acceleration(data.time) * drive.direction
        mujoco.mj_step(model, data)
    wall = time.perf_counter() - start
    model.opt.gravity[:] = gravity
    return {"n": count, "settings": "mj_step alone, drive as gravity", "timestep_s": model.opt.timestep,
            "steps": steps, "wall_s": wall, "sim_s_per_wall_s": steps * model.opt.timestep / wall,
            "particle_steps_per_s": count * steps / wall}


def run_peer(count: int, seconds: float, rayleigh_fraction: float) -> dict | None:
    if not liggghts_peer.available():
        print("LIGGGHTS not installed (apt-get install liggghts): peer skipped", file=sys.stderr)
        return None
    out = liggghts_peer.run_case(n=count, case="hopping", duration_s=seconds, average_s=seconds / 2,
                                 radius_spread=0.1, rayleigh_fraction=rayleigh_fraction)
    peer = {key: out.get(key) for key in ("n", "timestep_s", "steps", "simulated_s", "wall_s", "sim_s_per_wall_s",
                                          "particle_steps_per_s", "transport_velocity_mm_s", "liggghts_version")}
    return dict(peer, rayleigh_fraction=rayleigh_fraction)


def best_of(tries: list[dict]) -> dict:
    """The fastest of repeated runs (the machine's noise only slows a run down), with all speeds."""
    good = [t for t in tries if "error" not in t] or tries
    best = dict(max(good, key=lambda t: t.get("sim_s_per_wall_s", 0.0)))
    best["repeats_sim_s_per_wall_s"] = [t.get("sim_s_per_wall_s") for t in tries]
    return best


#: vibro's converged settings: the scene's
VIBRO_SETTINGS = (("scene: 1 ms collisions, 0.25 ms Euler steps", []),)
#: LIGGGHTS's: 12 % and 48 % of the Rayleigh time
PEER_FRACTIONS = (0.12, 0.48)
PREVIOUS = ["sim.timestep_s=0.0002", "load.contact_time_s=0.002", "sim.integrator=implicitfast", "sim.midphase=enable"]


@suite.case(results=("transport_speed.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=0.3, help="simulated seconds timed per case")
    parser.add_argument("--counts", type=int, nargs="+", default=[100, 1000, 5000])
    parser.add_argument("--no-peer", action="store_true", help="skip LIGGGHTS")
    parser.add_argument("--repeats", type=int, default=2, help="interleaved runs per case; the fastest is kept")
    parser.add_argument("--threads", type=int, default=0,
                        help="also time each N with MuJoCo's thread pool of this many workers")
    parser.add_argument("--out", help="the results file (default bench/results/transport_speed.json)")
    args = parser.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    results = {"case": {"gamma": GAMMA, "frequency_hz": 50.0, "beta_deg": 30.0,
                                                "radius_m": 0.002, "radius_spread": 0.1, "seconds": args.seconds},
               "vibro": [], "mujoco_floor": [], "liggghts": [], "threadpool": [], "before": [], "ratios": []}
    earlier = "earlier scene: 2 ms collisions, 0.2 ms implicitfast steps, midphase"
    for count in args.counts:
        runs: dict[str, list] = {}
        for repeat in range(args.repeats):   # interleaved, so that both codes see the same machine
            for label, extra in VIBRO_SETTINGS + (((earlier, PREVIOUS),) if count == 1000 else ()):
                print(f"vibro N={count}, {label} ({repeat + 1}/{args.repeats}) ...", flush=True)
                try:
                    runs.setdefault(label, []).append(run_vibro(count, args.seconds, extra=extra, label=label))
                except Exception as exc:  # keep the other sizes' figures
                    runs.setdefault(label, []).append({"n": count, "settings": label, "error": str(exc)})
            print(f"MuJoCo's step alone, N={count} ({repeat + 1}/{args.repeats}) ...", flush=True)
            runs.setdefault("floor", []).append(run_floor(count, args.seconds))
            for fraction in () if args.no_peer else PEER_FRACTIONS:
                print(f"LIGGGHTS N={count}, step {fraction:.0%} of the Rayleigh time ({repeat + 1}/{args.repeats}) ...",
                      flush=True)
                peer = run_peer(count, max(args.seconds, 0.2), fraction)
                if peer is not None:
                    runs.setdefault(fraction, []).append(peer)
        for key, tries in runs.items():
            bucket = {earlier: "before", "floor": "mujoco_floor"}.get(key, "liggghts" if isinstance(key, float) else "vibro")
            results[bucket].append(best_of(tries))
        scene_run = results["vibro"][-len(VIBRO_SETTINGS)]
        if args.threads and "error" not in scene_run:
            print(f"vibro N={count}, thread pool of {args.threads} ...", flush=True)
            pooled = run_vibro(count, args.seconds, threads=args.threads)
            pooled["speed_ratio_vs_one_thread"] = pooled["sim_s_per_wall_s"] / scene_run["sim_s_per_wall_s"]
            results["threadpool"].append(pooled)
    if 1000 in args.counts:
        print("vibro N=1000 with MuJoCo's default solver settings ...", flush=True)
        results["before"].append(run_vibro(1000, 0.004, naive=True))
    for ours in (r for r in results["vibro"] + results["mujoco_floor"] if "error" not in r):
        for peer in (p for p in results["liggghts"] if p["n"] == ours["n"]):
            results["ratios"].append({"n": ours["n"], "vibro": ours["settings"], "vibro_timestep_s": ours["timestep_s"],
                                      "liggghts_rayleigh_fraction": peer["rayleigh_fraction"],
                                      "liggghts_timestep_s": peer["timestep_s"],
                                      "speed_ratio": ours["sim_s_per_wall_s"] / peer["sim_s_per_wall_s"],
                                      "velocity_mm_s": [ours.get("transport_velocity_mm_s"), peer["transport_velocity_mm_s"]]})
    for ours in (r for r in results["vibro"] if "error" not in r):
        print(f"N={ours['n']:5d} {ours['settings']}: {ours['sim_s_per_wall_s']:.4f} sim s / wall s, "
              f"{ours['particle_steps_per_s']:.3g} particle-steps/s, v = {ours['transport_velocity_mm_s']:.1f} mm/s")
    for floor in results["mujoco_floor"]:
        print(f"N={floor['n']:5d} {floor['settings']}: {floor['sim_s_per_wall_s']:.4f} sim s / wall s")
    for peer in results["liggghts"]:
        print(f"N={peer['n']:5d} LIGGGHTS at {peer['rayleigh_fraction']:.0%} Rayleigh: {peer['sim_s_per_wall_s']:.4f} "
              f"sim s / wall s, v = {peer['transport_velocity_mm_s']:.1f} mm/s")
    for ratio in results["ratios"]:
        print(f"N={ratio['n']:5d} {ratio['vibro'].split(':')[0]} / LIGGGHTS at "
              f"{ratio['liggghts_rayleigh_fraction']:.0%} Rayleigh: x{ratio['speed_ratio']:.2f}")
    for pooled in results["threadpool"]:
        print(f"N={pooled['n']:5d}, {pooled['threads']} threads: x{pooled['speed_ratio_vs_one_thread']:.2f} one thread")
    write_results("transport_speed", results, args.out)
    return 0
