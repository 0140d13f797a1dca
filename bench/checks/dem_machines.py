"""Loaded machines on both particle engines: the same figures from MuJoCo's contacts and vibro.dem.

The 50 Hz electromagnetic feeder carrying 400 spheres (scenes/em_feeder_50hz_loaded.xml, r = 5 mm,
the bed pinned below: FEEDER_BED) and the inertial conveyor of seed 001 carrying 1000 (scenes/inertial_conveyor_loaded.xml,
r = 7 mm, 10 s), each with ``load.engine=mujoco`` (the scene's settings) and ``load.engine=dem``
(E = 1e7 Pa, nu = 0.3, the same e and mu; a step under half the Rayleigh time), the latter with
its own Coulomb cap and with LIGGGHTS's (``load.tangential_cap=spring``, the law of the peer's
runs: bench/peers/load_reaction.py measures what the feeder's bed does on the kinematic trough on all
of them and on LIGGGHTS), three pour seeds each. Figures: the machine's response (trough double amplitude and response frequency, coil
current; the conveyor's work-direction amplitude and rotor speed) and the load's (transport
velocity, per section, normal force on the bottom against the load's weight), and what the load
does to the machine: the bed's apparent mass along the drive (from the load's force on the
trough and the trough's motion, vibro.analysis.apparent_mass) and, on a linear model of each machine, the resonance shift and
the amplitude that it gives. The engines agree where the difference of their seed means is
within the seeds' spread.

    python -m bench run dem_machines [--machines feeder conveyor] [--seeds 1 2 3]

Writes bench/results/dem_machines.json (about 11 minutes; the runs one after another). With
--machines naming some of them, the others' results stay as they were in the file.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import mujoco
import numpy as np

from bench import suite
from bench.suite import ROOT, results_path, write_results
from vibro.analysis.apparent_mass import apparent_mass, first_harmonic, machine_model
from vibro.core.machine import bulk_load
from vibro.core.scene import load
from vibro.experiments.run import simulate

# The feeder's bed, pinned to what both engines model alike: the loaded scene's default bed
# (1600 spheres over the whole bottom, rolling resistance 0.5) is not, because
# load.rolling_friction means different things on the two: vibro.dem's is LIGGGHTS's cdt torque
# mu_r |Fn| R* (R* = r/2 between two equal spheres, none about the normal), MuJoCo's contacts'
# a rolling and a torsional friction of length mu_r r inside the soft friction cone
# (plugins/load/contact_law.py). So: 400 spheres poured over the first 200 mm, no rolling
# resistance (the scene's bed before the feeder's redesign).
FEEDER_BED = ["load.count=400", "load.rolling_friction=0", "load.fill_length_m=0.2"]
# the scenes run on the native engine; MuJoCo's contacts at the settings of their own tables
# (the scenes' comments): 0.2 ms on the feeder, 0.4 ms on the conveyor
MACHINES = {
    "feeder": (ROOT / "scenes" / "em_feeder_50hz_loaded.xml", 1.5,
               {"mujoco": FEEDER_BED + ["load.engine=mujoco", "sim.timestep_s=2e-4"],
                "dem": FEEDER_BED + ["sim.timestep_s=1e-4"]}),
    # the conveyor's settled bed takes about 5 s to reach its transport velocity: 10 s, the
    # summary over the last 5
    "conveyor": (ROOT / "scenes" / "inertial_conveyor_loaded.xml", 10.0,
                 {"mujoco": ["load.engine=mujoco", "sim.timestep_s=4e-4"], "dem": ["sim.timestep_s=2.5e-4"]}),
}
DEM = ["load.engine=dem", "load.youngs_modulus_pa=1e7", "load.poisson_ratio=0.3"]
# the engines compared: MuJoCo's contacts, vibro.dem, and vibro.dem with LIGGGHTS's Coulomb cap
# (its tangential spring within mu |Fn|, the dashpot on top), the law of the peer's runs
ENGINES = {"mujoco": [], "dem": DEM, "dem_liggghts_cap": DEM + ["load.tangential_cap=spring"]}


def run(path: Path, seconds: float, assignments: list[str]) -> tuple[dict, object, dict]:
    """One run: the summary, the record, and the bed's apparent mass over the last half of the
    run (the trough's motion at the bed's centre, a point fixed to the trough)."""
    scene = load(path, assignments)
    load_model = bulk_load(scene)
    bottom = mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_GEOM, load_model.p["bottom"])
    trough = int(scene.model.geom_bodyid[bottom])
    lag = load_model.bed.force_lag_steps * float(scene.model.opt.timestep)
    samples, where = [], None   # where: the bed's centre at the start, in the trough's frame

    def sample(d) -> None:
        nonlocal where
        axes = d.xmat[trough].reshape(3, 3)
        if where is None:
            centre = (load_model.mass @ load_model.positions) / load_model.mass.sum()
            where = axes.T @ (centre - d.xpos[trough])
        samples.append((d.time, *(d.xpos[trough] + axes @ where), *load_model.bed.force_on_trough(d)))

    summary, record = simulate(scene, seconds, watch=(1, sample))
    samples = np.array(samples)
    steady = samples[samples[:, 0] >= samples[-1, 0] / 2]   # the last half of the run
    rotors = summary.get("rotor_speed_hz")
    out = {"load_mass_kg": load_model.total_mass}
    if rotors is not None:   # the vibrators' speed; else the electromagnet's supply (its pull's fundamental)
        frequency = float(np.mean(rotors))
    else:
        exciter = scene.machine["exciter"]
        frequency = float(scene.force(exciter).p["frequency_hz"])
        late = record.time >= record.time[-1] / 2
        out["exciter_force_harmonic_n"] = abs(complex(first_harmonic(record.time[late],
                                                                     record[f"{exciter}.force_n"][late], frequency)))
    return summary, record, dict(apparent_mass(steady, lag, frequency, load_model.total_mass), frequency_hz=frequency,
                                 **out)


def figures(summary: dict, record) -> dict:
    load = summary.get("load", {})
    out = {key: summary.get(key) for key in ("trough_double_amplitude_mm", "dominant_frequency_hz", "current_rms_a",
                                             "work_direction_double_amplitude_mm", "rotor_speed_hz",
                                             "phase_difference_deg")
           if summary.get(key) is not None}
    if isinstance(out.get("rotor_speed_hz"), list):
        out["rotor_speed_hz"] = float(np.mean(out["rotor_speed_hz"]))
    for key in ("transport_velocity_mm_s", "normal_force_n", "load_weight_normal_n", "airborne_fraction"):
        out[key] = load.get(key)
    out["section_velocity_mm_s"] = [s.get("velocity_mm_s") for s in load.get("section_profile", [])]
    out["steady_from_s"] = summary.get("steady_from_s")
    # the bed's mean velocity along the trough in each whole second of the run: the run-in
    t, v = record.time, record["load.velocity_m_s"] * 1e3
    out["velocity_by_second_mm_s"] = [float(v[(t >= a) & (t < a + 1)].mean()) for a in range(int(t[-1] + 1e-9))]
    return out


def compare(rows: dict) -> dict:
    """Per figure: each engine's seed mean and spread, and for each native engine its difference
    from MuJoCo's contacts and whether the two means agree within the larger spread (at least
    1 % of the mean)."""
    out = {}
    keys = [k for k, v in rows["mujoco"][0].items() if isinstance(v, (int, float)) and k != "steady_from_s"]
    for key in keys:
        stats = {}
        for engine, runs in rows.items():
            values = np.array([r[key] for r in runs if r.get(key) is not None], dtype=float)
            stats[engine] = {"mean": float(values.mean()), "spread": float(values.std(ddof=1)) if len(values) > 1 else 0.0}
        for engine in [e for e in rows if e != "mujoco"]:
            allowed = max(stats["mujoco"]["spread"], stats[engine]["spread"], 0.01 * abs(stats["mujoco"]["mean"]))
            difference = stats[engine]["mean"] - stats["mujoco"]["mean"]
            stats[engine].update(difference=difference, agree=bool(abs(difference) <= allowed))
        out[key] = stats
    return out


@suite.case(results=("dem_machines.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--machines", nargs="+", default=list(MACHINES), choices=list(MACHINES))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--out", help="the results file (default bench/results/dem_machines.json)")
    args = parser.parse_args(argv)
    path = Path(args.out) if args.out else results_path("dem_machines")
    kept = json.loads(path.read_text()).get("machines", {}) if path.exists() else {}
    out = {"machines": {k: v for k, v in kept.items() if k not in args.machines}}
    for machine in args.machines:
        scene, seconds, settings = MACHINES[machine]
        rows = {engine: [] for engine in ENGINES}
        for engine, law in ENGINES.items():
            for seed in args.seeds:
                assignments = [f"load.seed={seed}"] + settings["mujoco" if engine == "mujoco" else "dem"] + law
                start = time.perf_counter()
                summary, record, mass = run(scene, seconds, assignments)
                row = dict(figures(summary, record), seed=seed, wall_s=time.perf_counter() - start,
                           apparent_mass=mass, apparent_mass_drive_re=mass["drive"][0],
                           apparent_mass_drive_im=mass["drive"][1],
                           harmonic_double_amplitude_mm=mass["drive_double_amplitude_mm"])
                rows[engine].append(row)
                print(f"{machine} {engine:16} seed {seed}: {json.dumps({k: v for k, v in row.items() if k != 'seed'})}",
                      flush=True)
        out["machines"][machine] = {"scene": str(scene.relative_to(ROOT)), "seconds": seconds,
                                    "settings": settings, "runs": rows,
                                    "comparison": compare(rows), "model": machine_model(machine, rows)}
    write_results("dem_machines", out, args.out)
    return 0
