"""The bed's transport velocity over its height: vibro (MuJoCo contacts and vibro.dem) against
LIGGGHTS 3.8 on the peer's case (bench/peers/README.md).

1 000 spheres r = 2 mm +-10 %, mu = 0.5, e = 0.5, trough 0.1 m x 50 mm periodic along its
length, 50 Hz, beta = 30 deg, sliding (Gamma 0.8) and hopping (Gamma 2), 1 s of drive:

- vibro, MuJoCo contacts at the settings of scenes/trough_kinematic.xml (1 ms collisions in
  0.25 ms steps), as bench/checks/transport_convergence.py runs it;
- vibro, the native engine (load.engine=dem, E = 1e7 Pa, nu = 0.3) at 48 % of the Rayleigh
  time, as bench/peers/dem_peer.py runs it;
- LIGGGHTS, the peer's deck (bench/peers/liggghts/bed.in) at the same step as vibro.dem, with
  its particle dump on (10 dumps a drive period).

vibro's profile is its summary's `velocity_profile` (vibro.analysis.transport): each particle's
travel along the trough over the steady window, binned by its mean height into `load.layers`
equal layers up to the bed height (the mean 95th percentile of the particle tops). LIGGGHTS's
is the same reading of its dump over the last half second: each particle's mean x velocity
(10 samples a period, evenly spaced in phase) binned by its mean height up to the mean 95th
percentile of z + r.

    python -m bench run velocity_profile [--seconds 1.0] [--layers 8] [--no-peer]

Writes bench/results/velocity_profile.json; about 80 s on one core.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from bench.peers import liggghts_peer
from bench.peers.bed import CASES, DEM, SCENE, bed
from bench.peers.bed import timestep as dem_timestep
from bench import suite
from bench.suite import write_results
from vibro.analysis.summary import summarize_load
from vibro.core.machine import bulk_load
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.plugins.drives.kinematic_drive import RAMP_S
from vibro.references import point_theory

DUMPS_PER_PERIOD = 10


def run_vibro(gamma: float, seconds: float, layers: int, assignments: list[str]) -> dict:
    amplitude = point_theory.amplitude_for_throw_number(gamma, 50.0, np.radians(30.0))
    scene = load(SCENE, bed(1000, [f"drive.amplitude_m={amplitude}", "load.seed=1", f"load.layers={layers}"]
                            + assignments))
    sim = Simulation(scene, frame_rate_hz=0)
    start = time.perf_counter()
    record = sim.run(seconds)
    wall = time.perf_counter() - start
    figures = summarize_load(scene, bulk_load(scene), record)
    return {"timestep_s": float(scene.model.opt.timestep), "wall_s": wall,
            "transport_velocity_mm_s": figures["transport_velocity_mm_s"],
            "window_s": figures["transport_window_s"], "bed_height_mm": figures["bed_height_mm"],
            "velocity_profile": figures["velocity_profile"]}


def _read_dump(path: Path):
    """(steps, [array (n, 8): id radius x y z vx vy vz]) of a LIGGGHTS custom dump."""
    steps, frames = [], []
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            steps.append(int(lines[i + 1]))
            count = int(lines[i + 3])
            frames.append(np.array([row.split() for row in lines[i + 9:i + 9 + count]], dtype=float))
            i += 9 + count
        else:
            i += 1
    return np.array(steps), frames


def run_liggghts(case: str, seconds: float, layers: int, dt: float) -> dict:
    """The peer's deck with its particle dump on; the profile over the last half second."""
    gamma = liggghts_peer.CASES[case]
    steps_per_period = round(0.02 / dt)
    every = steps_per_period // DUMPS_PER_PERIOD
    variables = {"N": 1000, "L": 0.1, "W": 0.05, "r": 0.002, "spread": 0.1, "rho": 2500.0, "E": 1e7, "nu": 0.3,
                 "e": 0.5, "mu": 0.5, "beta": 30.0, "f": 50.0,
                 "A": liggghts_peer.amplitude_from_gamma(gamma, 50.0, 30.0), "dt": dt, "settle": 0.3,
                 "vib": round(seconds * 50) / 50.0, "nevery": 10, "out": "vx.dat",
                 "thermoN": steps_per_period * 5, "dumpN": every, "ramp": RAMP_S}   # vibro's run-up
    variables.update({f"s{i + 1}": s for i, s in enumerate(liggghts_peer.prime_seeds(1))})
    with tempfile.TemporaryDirectory(prefix="liggghts_profile_") as wd:
        log, wall = liggghts_peer.run_deck(variables, Path(wd), timeout_s=1800)
        drive = liggghts_peer.marker(log, "PEER_DRIVE_START")
        steps, frames = _read_dump(Path(wd) / "dump.bed")
    end = int(drive["step"]) + int(round(variables["vib"] / dt))
    window = (steps > end - round(0.5 / dt)) & (steps <= end)
    frames = [f[np.argsort(f[:, 0])] for f, w in zip(frames, window) if w]
    z = np.array([f[:, 4] for f in frames])
    vx = np.array([f[:, 5] for f in frames])
    radius = frames[0][:, 1]
    height, velocity = z.mean(axis=0), vx.mean(axis=0)
    top = float(np.mean(np.percentile(z + radius, 95, axis=1)))
    edges = np.linspace(0.0, top, layers + 1)
    profile = []
    for k in range(layers):
        members = (height >= edges[k]) & ((height < edges[k + 1]) if k < layers - 1 else True)
        profile.append({"height_mm": float((edges[k] + edges[k + 1]) / 2 * 1e3),
                        "velocity_mm_s": float(velocity[members].mean() * 1e3) if members.any() else None,
                        "particles": int(members.sum())})
    return {"timestep_s": dt, "wall_s": wall, "liggghts_version": liggghts_peer.version(),
            "transport_velocity_mm_s": float(velocity.mean() * 1e3), "dumps_in_window": len(frames),
            "bed_height_mm": top * 1e3, "velocity_profile": profile}


@suite.case(results=("velocity_profile.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--layers", type=int, default=8)
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--out", help="the results file (default bench/results/velocity_profile.json)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    dt = dem_timestep()
    out = {"seconds": args.seconds, "layers": args.layers,
           "cases": {}}
    for case, gamma in CASES.items():
        entry = {"gamma": gamma,
                 "vibro, MuJoCo contacts": run_vibro(gamma, args.seconds, args.layers, []),
                 "vibro.dem": run_vibro(gamma, args.seconds, args.layers, DEM + [f"sim.timestep_s={dt}"])}
        if not args.no_peer and liggghts_peer.available():
            entry["LIGGGHTS"] = run_liggghts(case, args.seconds, args.layers, dt)
        out["cases"][case] = entry
        for name, r in entry.items():
            if isinstance(r, dict):
                print(f"{case:8} {name:24} {r['transport_velocity_mm_s']:7.2f} mm/s, bed {r['bed_height_mm']:.1f} mm: "
                      + ", ".join(f"{p['velocity_mm_s']:.1f}" if p["velocity_mm_s"] is not None else "-"
                                  for p in r["velocity_profile"]), flush=True)
    out["wall_s"] = time.perf_counter() - started
    write_results("velocity_profile", out, args.out)
    return 0
