"""Speed and memory of the native particle engine (vibro.dem) on the peer's vibrating bed.

The case of bench/peers/README.md: spheres r = 2 mm +-10 %, 2500 kg/m^3, E = 1e7 Pa, nu = 0.3,
mu = 0.5, e = 0.5, a trough 50 mm wide and 0.1 m long per 1000 particles (the same bed depth for
every N; closed by end walls here, periodic in LIGGGHTS), moved at 50 Hz, beta = 30 deg,
throw number 2 (hopping), in the trough's frame (the drive as an inertial field, as the peer's
deck does). Both codes run at 48 % of the Rayleigh time of the smallest sphere, LIGGGHTS's
largest converged step (docs/validation/liggghts.md).

Each N runs in its own process (its peak memory is its own): pour on a lattice, settle 0.2 s
undriven (not timed), then `seconds` of driven bed (the same window for every N: the bed's first
hop after settling has about an eighth of its contacts, so a shorter window for the large beds
would time a lighter step), in mj_step(nstep) calls of a period each, timed; the contacts a
particle are averaged over the timed window (sampled after every period). LIGGGHTS
runs the same bed in the same invocation where it is installed (skipped with a message where
not). For N <= 5000 the two codes run in turn `--repeats` times and the best of each counts:
this machine's slow spells (up to 1.6 times the time) then hit both. Also written: the median of
the tries' ratios in turn (each vibro try over the LIGGGHTS try right after it) and the ratio of
the two codes' median tries, and the same for the thread comparison at --thread-count. The
MuJoCo-contact engine's figures on the same case come from bench/results/transport_speed.json
(bench/speed/transport_speed.py), for the ratio.

    python -m bench run dem_speed [--counts 1000 5000 20000 100000] [--seconds 0.2] [--no-peer]

Writes bench/results/dem_speed.json.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time

from bench.peers import liggghts_peer
from bench.peers.bed import (BETA_DEG, DENSITY, FREQUENCY, FRICTION, GAMMA, POISSON, RADIUS, RAYLEIGH_FRACTION,
                             RESTITUTION, SPREAD, WIDTH, YOUNGS, timestep)
from bench import suite
from bench.suite import ROOT, RESULTS, write_results

SETTLE_S = 0.2


def scene_xml(count: int, dt: float, threads: int = 1) -> str:
    length = 0.1 * max(1.0, count / 1000.0)
    wall = 0.005
    depth = count / 1000.0 * 0.03 + 0.05          # room for the hopping bed
    config = {"count": count, "radius": RADIUS, "radius_spread": SPREAD, "density": DENSITY,
              "youngs_modulus": YOUNGS, "poisson": POISSON, "friction": FRICTION, "restitution": RESTITUTION,
              "fill": f"0 {-WIDTH / 2} 0 {length} {WIDTH / 2} {depth}", "seed": 1, "threads": threads}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
    boxes = [(f"{length / 2} {WIDTH / 2} {wall}", f"{length / 2} 0 {-wall}"),
             (f"{length / 2} {wall} {depth}", f"{length / 2} {WIDTH / 2 + wall} {depth}"),
             (f"{length / 2} {wall} {depth}", f"{length / 2} {-WIDTH / 2 - wall} {depth}"),
             (f"{wall} {WIDTH / 2} {depth}", f"{-wall} 0 {depth}"),
             (f"{wall} {WIDTH / 2} {depth}", f"{length + wall} 0 {depth}")]
    geoms = "".join(f'<geom type="box" size="{s}" pos="{p}"/>' for s, p in boxes)
    return f"""<mujoco model="dem_speed"><option timestep="{dt}" integrator="Euler"/>
      <extension><plugin plugin="vibro.dem"><instance name="load">{entries}</instance></plugin></extension>
      <worldbody><body name="trough"><plugin instance="load"/>{geoms}</body></worldbody></mujoco>"""


def run_one(count: int, seconds: float, threads: int = 1) -> dict:
    """One N in this process: settle, drive, time."""
    import mujoco
    import numpy as np

    from vibro.plugins.load import dem

    dt = timestep()
    model = mujoco.MjModel.from_xml_string(scene_xml(count, dt, threads))
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    start = time.perf_counter()
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / dt))
    settle_wall = time.perf_counter() - start
    omega = 2 * math.pi * FREQUENCY
    beta = math.radians(BETA_DEG)
    amplitude = GAMMA * 9.81 / (omega**2 * math.sin(beta))
    direction = np.array([math.cos(beta), 0.0, math.sin(beta)])
    # the trough's frame: inertial field +A w^2 sin(w (t - t0)) d
    bed.frame_acceleration(amplitude=amplitude * omega**2 * direction, omega=omega, phase=-omega * data.time)
    steps = round(seconds / dt)
    period = max(1, round(1.0 / (FREQUENCY * dt)))
    rebuilds0 = bed.value("rebuilds")
    contacts, wall, cpu, done = [], 0.0, 0.0, 0
    while done < steps:   # a period a call: the contacts sampled between calls, outside the timing
        chunk = min(period, steps - done)
        start_cpu, start = time.process_time(), time.perf_counter()
        mujoco.mj_step(model, data, nstep=chunk)
        wall += time.perf_counter() - start
        cpu += time.process_time() - start_cpu
        done += chunk
        contacts.append(float(bed.value("contacts")) / count)
    return {
        "n": count, "threads": threads, "timestep_s": dt, "timestep_over_rayleigh": dt / dem.rayleigh_time(RADIUS * (1 - SPREAD), DENSITY,
                                                                                      YOUNGS, POISSON),
        "steps": steps, "simulated_s": steps * dt, "wall_s": wall, "cpu_s": cpu,
        "sim_s_per_wall_s": steps * dt / wall, "particle_steps_per_s": count * steps / wall,
        "us_per_step": wall / steps * 1e6, "settle_wall_s": settle_wall,
        "neighbour_rebuilds_per_step": (bed.value("rebuilds") - rebuilds0) / steps,
        "contacts_per_particle": float(np.mean(contacts)),    # over the timed window
        "contacts_per_particle_at_end": contacts[-1],
        "history_overflows": float(bed.value("overflow")), "largest_overlap_over_radius": float(bed.value("max_overlap")),
        "plugin_state_mb": model.npluginstate * 8 / 1e6,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def run_peer(count: int, seconds: float) -> dict | None:
    if not liggghts_peer.available():
        print("LIGGGHTS not installed (apt-get install liggghts): peer skipped", file=sys.stderr)
        return None
    out = liggghts_peer.run_case(n=count, case="hopping", duration_s=seconds, average_s=seconds / 2,
                                 radius_spread=SPREAD, rayleigh_fraction=RAYLEIGH_FRACTION)
    return {key: out.get(key) for key in ("n", "timestep_s", "steps", "simulated_s", "wall_s", "sim_s_per_wall_s",
                                          "particle_steps_per_s", "transport_velocity_mm_s", "liggghts_version")}


def mujoco_contacts_before() -> dict:
    """The MuJoCo-contact engine on the same bed (bench/results/transport_speed.json), by N."""
    path = RESULTS / "transport_speed.json"
    if not path.is_file():
        return {}
    saved = json.loads(path.read_text())
    rows = {}
    for row in saved.get("vibro", saved.get("runs", [])) if isinstance(saved, dict) else []:
        if isinstance(row, dict) and "n" in row and "sim_s_per_wall_s" in row:
            rows.setdefault(str(row["n"]), row["sim_s_per_wall_s"])
    return rows


@suite.case(results=("dem_speed.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--counts", type=int, nargs="+", default=[1000, 5000, 20000, 100000])
    parser.add_argument("--seconds", type=float, default=0.2, help="driven time timed, the same for every N [s]")
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--repeats", type=int, default=9, help="runs of each code in turn for N <= 5000 (best taken)")
    parser.add_argument("--threads", type=int, default=2, help="also time this many threads at --thread-count")
    parser.add_argument("--thread-count", type=int, default=20000, help="N of the thread comparison")
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--one-threads", type=int, default=1, help=argparse.SUPPRESS)
    parser.add_argument("--out", help="the results file (default bench/results/dem_speed.json)")
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(run_one(args.one, args.seconds, args.one_threads)))
        return 0
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")

    def measure(count: int, seconds: float, threads: int = 1) -> dict:
        done = subprocess.run([sys.executable, "-m", "bench", "run", "dem_speed", "--one", str(count), "--seconds",
                               str(seconds), "--one-threads", str(threads)], capture_output=True, text=True, env=env,
                              check=True, cwd=ROOT)
        return json.loads(done.stdout.strip().splitlines()[-1])

    rows, peers = time_counts(args, measure)
    threaded = time_threads(args, measure) if args.threads > 1 else []
    out = {
        "case": {"radius_m": RADIUS, "radius_spread": SPREAD, "density": DENSITY, "youngs_modulus": YOUNGS,
                 "poisson": POISSON, "friction": FRICTION, "restitution": RESTITUTION, "width_m": WIDTH,
                 "frequency_hz": FREQUENCY, "beta_deg": BETA_DEG, "throw_number": GAMMA,
                 "rayleigh_fraction": RAYLEIGH_FRACTION, "threads": 1},
        "vibro_dem": rows,
        "liggghts": peers,
        "threads": threaded,
        "ratios": ratios(rows, peers, threaded),
        "mujoco_contacts_sim_s_per_wall_s": mujoco_contacts_before(),
    }
    write_results("dem_speed", out, args.out)
    return 0


def best(tries: list[dict]) -> dict:
    """The fastest of the tries, with every try's speed beside it."""
    return dict(max(tries, key=lambda r: r["sim_s_per_wall_s"]), tries_sim_s_per_wall_s=[r["sim_s_per_wall_s"] for r in tries])


def time_counts(args, measure) -> tuple[list[dict], list[dict]]:
    """vibro.dem at each N, and LIGGGHTS beside it for N <= 5000: (rows, peers)."""
    rows, peers = [], []
    for count in args.counts:
        seconds = args.seconds
        # the two codes in turn, `repeats` times each: the machine's slow spells hit both, and the
        # best of each is the figure (the run's own speed, less what the machine took from it)
        tries, peer_tries = [], []
        for _ in range(args.repeats if count <= 5000 else 1):
            tries.append(measure(count, seconds))
            if not args.no_peer and count <= 5000:
                peer = run_peer(count, max(seconds, 0.3))
                if peer:
                    peer_tries.append(peer)
        row = best(tries)
        rows.append(row)
        print(f"vibro.dem n={count}: {row['sim_s_per_wall_s']:.3f} sim s / wall s, {row['particle_steps_per_s']:.3g} "
              f"particle-steps/s, {row['us_per_step']:.0f} us/step, {row['contacts_per_particle']:.2f} contacts a "
              f"particle, peak {row['peak_rss_mb']:.0f} MB "
              f"(best of {row['tries_sim_s_per_wall_s']})", flush=True)
        if peer_tries:
            peer = best(peer_tries)
            peers.append(peer)
            pairs = [a / b for a, b in zip(row["tries_sim_s_per_wall_s"], peer["tries_sim_s_per_wall_s"])]
            row["pair_ratios"] = pairs
            print(f"LIGGGHTS  n={count}: {peer['sim_s_per_wall_s']:.3f} sim s / wall s "
                  f"(best of {peer['tries_sim_s_per_wall_s']}; ratio {row['sim_s_per_wall_s'] / peer['sim_s_per_wall_s']:.2f}, "
                  f"median of the tries in turn {statistics.median(pairs):.2f})", flush=True)
    return rows, peers


def time_threads(args, measure) -> list[dict]:
    """One thread against ``args.threads`` at ``args.thread_count``, in turn: [one, many]."""
    seconds = args.seconds
    ones, manys = [], []
    for _ in range(args.repeats):   # in turn, the best of each
        ones.append(measure(args.thread_count, seconds))
        manys.append(measure(args.thread_count, seconds, args.threads))
    one, many = best(ones), best(manys)
    many["pair_ratios"] = [b / a for a, b in zip(one["tries_sim_s_per_wall_s"], many["tries_sim_s_per_wall_s"])]
    print(f"vibro.dem n={args.thread_count}: {args.threads} threads {many['sim_s_per_wall_s'] / one['sim_s_per_wall_s']:.2f}"
          f" times one thread (median of the tries in turn {statistics.median(many['pair_ratios']):.2f})", flush=True)
    return [one, many]


def ratios(rows: list[dict], peers: list[dict], threaded: list[dict]) -> dict:
    """vibro.dem against LIGGGHTS (best tries, the median of the tries in turn, the medians), cost
    against N, threads against one."""
    base = rows[0]["particle_steps_per_s"]
    return {
        "vs_liggghts": {str(p["n"]): r["sim_s_per_wall_s"] / p["sim_s_per_wall_s"]
                        for p in peers for r in rows if r["n"] == p["n"]},
        # each vibro try over the LIGGGHTS try run right after it: a slow spell that hits both
        # cancels; their median
        "vs_liggghts_median_of_pairs": {str(r["n"]): statistics.median(r["pair_ratios"])
                                        for r in rows if r.get("pair_ratios")},
        "vs_liggghts_medians": {str(p["n"]): statistics.median(r["tries_sim_s_per_wall_s"])
                                / statistics.median(p["tries_sim_s_per_wall_s"])
                                for p in peers for r in rows if r["n"] == p["n"]},
        "particle_steps_vs_first_n": {str(r["n"]): r["particle_steps_per_s"] / base for r in rows},
        "threads_vs_one": (threaded[1]["sim_s_per_wall_s"] / threaded[0]["sim_s_per_wall_s"]) if threaded else None,
        # each threaded try over the one-thread try right before it; the ratio of the medians
        "threads_vs_one_median_of_pairs": statistics.median(threaded[1]["pair_ratios"]) if threaded else None,
        "threads_vs_one_medians": (statistics.median(threaded[1]["tries_sim_s_per_wall_s"])
                                   / statistics.median(threaded[0]["tries_sim_s_per_wall_s"])) if threaded else None,
    }
