"""The peer's bed (bench/peers/README.md) as vibro runs it: the material, the trough, the drive
and the two regimes, shared by the cases that run it on MuJoCo's contacts, on vibro.dem and in
LIGGGHTS (bench/checks/transport_convergence.py, bench/speed/, bench/peers/).

Spheres r = 2 mm +-10 %, 2500 kg/m^3, E = 1e7 Pa, nu = 0.3, mu = 0.5, e = 0.5, a trough 50 mm wide
and 0.1 m long per 1000 particles (the same bed depth for every N), 50 Hz, beta = 30 deg; sliding
(Gamma 0.8) and hopping (Gamma 2).
"""

from __future__ import annotations

import time

import numpy as np

from bench.suite import ROOT
from vibro.validation import KINEMATIC_MUJOCO

SCENE = ROOT / "scenes" / "trough_kinematic.xml"
RADIUS, SPREAD, DENSITY, YOUNGS, POISSON = 0.002, 0.1, 2500.0, 1e7, 0.3
FRICTION, RESTITUTION = 0.5, 0.5
WIDTH, FREQUENCY, BETA_DEG, GAMMA = 0.05, 50.0, 30.0, 2.0      # GAMMA: the hopping bed's, the speed runs'
RAYLEIGH_FRACTION = 0.48      # LIGGGHTS's largest converged step, as a fraction of the Rayleigh time
#: the two regimes: throw number Gamma
CASES = {"hopping": 2.0, "sliding": 0.8}
#: the native engine on the peer's material (the scene's load otherwise)
DEM = ["load.engine=dem", "load.youngs_modulus_pa=1e7", "load.poisson_ratio=0.3",
       "load.threads=1"]   # one core, as LIGGGHTS runs beside it


def bed(count: int, extra: list[str] | None = None) -> list[str]:
    """scenes/trough_kinematic.xml's assignments for the peer's bed of ``count`` spheres, periodic
    along the trough, hopping, on MuJoCo's contacts at the scene's reference settings (``extra``
    after them: another drive amplitude, engine, step)."""
    length = 0.1 * max(1.0, count / 1000.0)
    amplitude = GAMMA * 9.81 / (0.5 * (2 * 3.141592653589793 * 50.0) ** 2)
    return [*KINEMATIC_MUJOCO, f"load.count={count}", "load.feed=periodic", "trough.back_wall=0", f"trough.length_m={length}",
            "load.fill_length_m=0", f"drive.amplitude_m={amplitude}", "load.restitution=0.5",
            "load.wall_restitution=0.5"] + (extra or [])


def timestep() -> float:
    """vibro.dem's and LIGGGHTS's step: the peer's own choice at RAYLEIGH_FRACTION of the
    Rayleigh time of the smallest of its five radius bins, a whole number of steps a period."""
    from bench.peers import liggghts_peer

    return liggghts_peer.choose_timestep(RADIUS * (1 - 0.8 * SPREAD), YOUNGS, FREQUENCY, POISSON, DENSITY,
                                         RAYLEIGH_FRACTION)[0]


def run(gamma: float, seconds: float, timestep: float | None = None, seed: int = 1,
        contact_time: float | None = None, assignments: list[str] | None = None) -> dict:
    """One run of the 1000-sphere bed at throw number ``gamma``; ``timestep`` / ``contact_time``
    None: the scene's; more ``--set`` assignments (the engine). The transport velocity over the
    summary's steady window and over the last half and quarter of the run."""
    from vibro.analysis.summary import summarize_load
    from vibro.core.machine import bulk_load
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation
    from vibro.references import point_theory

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
