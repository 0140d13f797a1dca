"""What the bed does to the trough: the first harmonic of its mean motion, vibro.dem and MuJoCo's
contacts against LIGGGHTS.

A machine feels its load through the force of the bed on the trough. On the kinematic trough,
Newton for the bed gives that force from the bed's mass-weighted mean velocity relative to the
trough v(t) and the trough's motion s(t) d alone: F_on_trough = -M (dv/dt + s'' d - g). Its
first harmonic, per unit bed mass and over the trough's own acceleration amplitude,

    m_app = (i w V1 - w^2 S1 d) . d / (-w^2 S1)        (V1, S1: first harmonics of v and s)

is the bed's apparent mass (vibro.analysis.apparent_mass): 1 for a bed glued to the trough, 0 for one in free flight; its real
part is the mass that shifts the machine's resonance, its imaginary part the damping the bed
adds (negative: the bed takes energy from the trough, 1/2 M w^3 |S1|^2 |Im| a second). The same
for the normal direction (z) and along the trough (x) where the drive has a part there.

Beds (E = 1e7 Pa, nu = 0.3, mu = 0.5, 2500 kg/m^3, radii +-10 %, 50 Hz):
- sliding (Gamma 0.8) and hopping (Gamma 2): the peer's bed of bench/peers/README.md, 1000
  spheres r = 2 mm, e = 0.5, beta = 30 deg; vibro.dem and LIGGGHTS at 48 % of the Rayleigh
  time, MuJoCo's contacts at the scene's 1 ms collisions;
- feeder: the loaded feeder's bed (FEEDER_BED below) moved as the feeder moves it.
vibro.dem runs with its own Coulomb cap (the whole tangential force within mu |Fn|) and with
LIGGGHTS's (its spring only). vibro.dem and MuJoCo's contacts run the scene
trough_kinematic.xml, LIGGGHTS its deck; all three in the trough's frame (the drive as an
inertial force: plugins/drives/kinematic_drive.py). Both vibro engines step the velocity
first, so a velocity sample belongs to the middle of its step (taken into account: without it
the damping comes out w dt/2 |1 - m_app| too small, 0.03 for MuJoCo's contacts at 0.25 ms);
LIGGGHTS writes means of 10-step blocks, whose harmonic is corrected for the block (sinc) and
its centre time. Averaged over the last half of a 1 s run (25 periods), pour seeds 1 to 3.

    python -m bench run load_reaction [--seconds 1.0] [--seeds 1 2 3] [--cases ...] [--no-peer]

Writes bench/results/load_reaction.json.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench.peers import liggghts_peer
from bench.peers.bed import CASES, DEM, SCENE, bed, timestep
from vibro.validation import KINEMATIC_MUJOCO
from bench import suite
from bench.suite import write_results
from vibro.analysis.apparent_mass import bed_reaction

FREQUENCY = 50.0
# vibro.dem caps the whole tangential force at mu |Fn| (the default); LIGGGHTS only its spring
ENGINES = {"vibro.dem": DEM, "vibro.dem, LIGGGHTS's cap": DEM + ["load.tangential_cap=spring"],
           "MuJoCo contacts": []}

# The feeder's bed (scenes/em_feeder_50hz_loaded.xml: 400 spheres r = 5 mm +-10 %, e = 0.3,
# mu = 0.5, poured over 200 mm of the 200 mm wide trough) on a periodic 200 x 200 mm trough,
# moved as the loaded feeder moves it at the bed's centre: along the trough (beta = 0; the
# drive direction measured there is (1, 0, 0.001)) with the amplitude of the 50 Hz harmonic,
# 0.381 mm (half of 0.7675 and 0.7580 mm, the two engines' double amplitudes in
# bench/results/dem_machines.json). The steps are the machine runs' (bench/checks/dem_machines.py):
# vibro.dem and LIGGGHTS 0.1 ms (a quarter of the Rayleigh time), MuJoCo's contacts 0.2 ms
# with their collisions of 10 steps.
# These are the motion of the feeder before its redesign (the trough pitched, so the bed's
# centre moved along the bottom). The redesigned feeder moves it at 16.8 deg to the bottom,
# drive direction (0.957, 0, 0.289), with 0.392 mm (bench/results/dem_machines.json): the
# feeder case has not been re-run with that motion (it needs LIGGGHTS;
# docs/validation/loaded_machines.md says so).
FEEDER_AMPLITUDE_M = 0.381e-3
FEEDER_BED = ["load.count=400", "load.feed=periodic", "trough.back_wall=0", "trough.length_m=0.2",
              "trough.width_m=0.2", "load.fill_length_m=0", "load.radius_m=0.005", "load.restitution=0.3",
              "load.wall_restitution=0.3", f"drive.amplitude_m={FEEDER_AMPLITUDE_M}"]


@dataclass(frozen=True)
class Bed:
    """One bed on the kinematic trough: its scene assignments and the same bed as the peer's
    run_case arguments, the drive's angle beta [deg] (its direction d = (cos b, 0, sin b)) and
    the steps (vibro.dem's is LIGGGHTS's too)."""
    beta_deg: float
    vibro: tuple
    peer: dict
    dem_step: float
    mujoco_step: float | None  # None: the scene's

    @property
    def direction(self) -> np.ndarray:
        b = math.radians(self.beta_deg)
        return np.array([math.cos(b), 0.0, math.sin(b)])


def peer_bed(gamma: float) -> Bed:
    """The peer's bed (bench/peers/README.md) at throw number gamma, beta = 30 deg."""
    from vibro.references import point_theory

    amplitude = point_theory.amplitude_for_throw_number(gamma, FREQUENCY, math.radians(30.0))
    return Bed(30.0, tuple(bed(1000, [f"drive.amplitude_m={amplitude}"])),
               dict(n=1000, gamma=gamma, radius_spread=0.1), timestep(), None)


def beds() -> dict:
    out = {case: peer_bed(gamma) for case, gamma in CASES.items()}
    out["feeder"] = Bed(0.0, tuple(FEEDER_BED),
                        dict(n=400, amplitude_m=FEEDER_AMPLITUDE_M, length_m=0.2, width_m=0.2, radius_m=0.005,
                             radius_spread=0.1, restitution=0.3), 1e-4, 2e-4)
    return out


def run_vibro(case: Bed, seconds: float, seed: int, engine: str) -> dict:
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation
    from vibro.core.machine import bulk_load

    step = case.dem_step if engine.startswith("vibro.dem") else case.mujoco_step
    extra = [*KINEMATIC_MUJOCO, *case.vibro, f"drive.angle_deg={case.beta_deg}", f"load.seed={seed}"] + ENGINES[engine]
    extra += [f"sim.timestep_s={step}"] if step else []
    scene = load(SCENE, extra)
    sim = Simulation(scene, frame_rate_hz=0)
    load_model = bulk_load(scene)
    mass = load_model.mass / load_model.mass.sum()
    times, velocity = [], []

    def sample(data) -> None:
        times.append(data.time)
        velocity.append(mass @ load_model.relative(data)[1])

    sim.run(seconds, watch=(1, sample))
    t = np.array(times)   # the drive (plugins/drive/kinematic_drive.py): s = A sin(w t) along d, trough axes
    amplitude = float(scene.force("drive").p["amplitude_m"])
    # both engines step the velocity first (symplectic Euler: v_n+1 = v_n + a(t_n) dt): the velocity
    # after a step is that of the step's middle to second order, half a step before data.time
    dt = scene.model.opt.timestep
    return bed_reaction(t, np.array(velocity), amplitude * np.sin(2 * math.pi * FREQUENCY * t), dt, case.direction,
                        FREQUENCY, velocity_lag=dt / 2)


def run_peer(case: Bed, seconds: float, seed: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="liggghts_reaction_") as wd:
        out = liggghts_peer.run_case(duration_s=seconds, average_s=seconds / 2, seed=seed, workdir=wd,
                                     keep_files=True, beta_deg=case.beta_deg, timestep_s=case.dem_step,
                                     **case.peer)
        data = np.loadtxt(Path(wd) / "vx.dat", comments="#", ndmin=2)
    dt, nevery = out["timestep_s"], out["params"]["nevery"]
    step0 = round(out["settle_s"] / dt)
    data = data[data[:, 0] > step0]
    tau = (data[:, 0] - step0 - (nevery - 1) / 2) * dt      # block centres, from the drive's start
    v = np.column_stack([data[:, 4], np.zeros(len(data)), data[:, 5]])   # the mass-weighted means
    s = out["params"]["amplitude_m"] * np.sin(2 * math.pi * FREQUENCY * tau)
    return bed_reaction(tau, v, s, dt, case.direction, FREQUENCY, block=nevery)


@suite.case(results=("load_reaction.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--cases", nargs="+", default=[*CASES, "feeder"], choices=[*CASES, "feeder"])
    parser.add_argument("--out", help="the results file (default bench/results/load_reaction.json)")
    args = parser.parse_args(argv)
    out = {"seconds": args.seconds, "seeds": args.seeds, "cases": {}}
    codes = list(ENGINES) + ([] if args.no_peer or not liggghts_peer.available() else ["LIGGGHTS"])
    if "LIGGGHTS" not in codes:
        print("LIGGGHTS not installed or --no-peer: the peer is skipped", file=sys.stderr)
    all_beds = beds()
    for case in args.cases:
        bed_case = all_beds[case]
        out.setdefault("beds", {})[case] = {"assignments": list(bed_case.vibro), "peer": bed_case.peer,
                                            "dem_step_s": bed_case.dem_step, "mujoco_step_s": bed_case.mujoco_step}
        for code in codes:
            runs = [run_peer(bed_case, args.seconds, seed) if code == "LIGGGHTS" else
                    run_vibro(bed_case, args.seconds, seed, code) for seed in args.seeds]
            out["cases"].setdefault(case, {})[code] = runs
            for key in [k for k in ("drive", "x", "z") if k in runs[0]]:
                parts = np.array([r[key] for r in runs])
                print(f"{case:8} {code:26} apparent mass {key:5}: {parts[:, 0].mean():.3f} + "
                      f"{parts[:, 1].mean():.3f} i  (seeds {', '.join(f'{p[0]:.3f}{p[1]:+.3f}i' for p in parts)})",
                      flush=True)
            print(f"{case:8} {code:26} transport {np.mean([r['transport_velocity_mm_s'] for r in runs]):.2f} mm/s",
                  flush=True)
    write_results("load_reaction", out, args.out)
    return 0
