"""What the bed does to the trough: the first harmonic of its mean motion, vibro.dem and MuJoCo's
contacts against LIGGGHTS.

A machine feels its load through the force of the bed on the trough. On the kinematic trough
(the peer's bed of bench/peers/README.md: 1000 spheres r = 2 mm +-10 %, E = 1e7 Pa, nu = 0.3,
mu = 0.5, e = 0.5, 50 Hz, beta = 30 deg), Newton for the bed gives that force from the bed's
mean velocity relative to the trough v(t) and the trough's motion s(t) d alone:
F_on_trough = -M (dv/dt + s'' d - g). Its first harmonic, per unit bed mass and over the
trough's own acceleration amplitude,

    m_app = (i w V1 - w^2 S1 d) . d / (-w^2 S1)        (V1, S1: first harmonics of v and s)

is the bed's apparent mass: 1 for a bed glued to the trough; its real part is the mass that
shifts the machine's resonance, its imaginary part the damping the bed adds (negative: the bed
takes energy from the trough, 1/2 M w^3 |S1|^2 |Im| a second). The same for the normal
direction (z) and along the trough (x). vibro.dem and MuJoCo's contacts (load.engine=mujoco at
the scene's 1 ms collisions) run the scene trough_kinematic.xml, LIGGGHTS its deck; all three
in the trough's frame (the drive as an inertial force: plugins/drives/kinematic_drive.py),
vibro.dem and LIGGGHTS at 48 % of the Rayleigh time. The mean velocity is
the number mean in all three (LIGGGHTS's `compute reduce ave`); LIGGGHTS writes it as means
of 10-step blocks, whose harmonic is corrected for the block (sinc) and its centre time.
Averaged over the last half of a 1 s run (25 periods), pour seeds 1 and 2.

    python bench/load_reaction.py [--seconds 1.0] [--seeds 1 2] [--no-peer]

Writes bench/results/load_reaction.json.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "bench" / "peers"))

from transport_speed import SCENE, bed  # noqa: E402
from transport_convergence import CASES  # noqa: E402
from dem_speed import timestep  # noqa: E402

FREQUENCY, BETA = 50.0, math.radians(30.0)
DIRECTION = np.array([math.cos(BETA), 0.0, math.sin(BETA)])
ENGINES = {"vibro.dem": ["load.engine=dem", "load.youngs_modulus_pa=1e7", "load.poisson_ratio=0.3"],
           "MuJoCo contacts": []}


def harmonic(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """First harmonic (2/T) int x e^(-i w t) dt over the samples (whole periods, even spacing)."""
    phase = np.exp(-1j * 2 * math.pi * FREQUENCY * t)
    return 2.0 * (x * phase[:, None]).mean(axis=0)


def apparent_mass(v1: np.ndarray, s1: complex) -> dict:
    """The bed's apparent mass along the drive, normal to the bottom and along it (module doc)."""
    w = 2 * math.pi * FREQUENCY
    glued = -w**2 * s1                                 # a glued bed's (i w V1 - w^2 S1 d) . d
    total = 1j * w * v1 - w**2 * s1 * DIRECTION       # per component x, y, z
    ratios = {"drive": complex(total @ DIRECTION) / glued, "x": complex(total[0]) / (glued * DIRECTION[0]),
              "z": complex(total[2]) / (glued * DIRECTION[2])}
    out = {key: [value.real, value.imag] for key, value in ratios.items()}
    out["v1_mm_s"] = [1e3 * abs(v1[0]), 1e3 * abs(v1[2])]
    return out


def run_vibro(gamma: float, seconds: float, seed: int, engine: str) -> dict:
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation
    from vibro.analysis.summary import bulk_load
    from vibro.references import point_theory

    amplitude = point_theory.amplitude_for_throw_number(gamma, FREQUENCY, BETA)
    extra = [f"drive.amplitude_m={amplitude}", f"load.seed={seed}"] + ENGINES[engine]
    extra += [f"sim.timestep_s={timestep()}"] if engine == "vibro.dem" else []
    scene = load(SCENE, bed(1000, extra))
    sim = Simulation(scene, frame_rate_hz=0)
    load_model = bulk_load(scene)
    times, velocity = [], []

    def sample(data) -> None:
        times.append(data.time)
        velocity.append(load_model._relative(data)[1].mean(axis=0))

    sim.run(seconds, watch=(1, sample))
    t = np.array(times)   # the drive (plugins/drive/kinematic_drive.py): s = A sin(w t) along d, trough axes
    return reduce(t, np.array(velocity), amplitude * np.sin(2 * math.pi * FREQUENCY * t), scene.model.opt.timestep)


def reduce(t: np.ndarray, v: np.ndarray, s: np.ndarray, dt: float, block: int = 1) -> dict:
    """The last half of the run, whole periods: harmonics of v (3 components) and s, apparent mass."""
    per = round(1.0 / FREQUENCY / (dt * block))
    n = len(t) // per * per
    keep = slice(n - (n // per // 2) * per, n)
    v1 = harmonic(t[keep], v[keep])
    s1 = complex(harmonic(t[keep], s[keep, None])[0])
    if block > 1:   # block means: the harmonic shrinks by sinc(pi block / steps a period)
        v1 = v1 / (np.sinc(block / (per * block)))
    out = apparent_mass(v1, s1)
    out["transport_velocity_mm_s"] = 1e3 * float(v[keep, 0].mean())
    return out


def run_peer(gamma: float, seconds: float, seed: int) -> dict:
    import liggghts_peer

    with tempfile.TemporaryDirectory(prefix="liggghts_reaction_") as wd:
        out = liggghts_peer.run_case(n=1000, gamma=gamma, duration_s=seconds, average_s=seconds / 2,
                                     radius_spread=0.1, rayleigh_fraction=0.48, seed=seed, workdir=wd,
                                     keep_files=True)
        data = np.loadtxt(Path(wd) / "vx.dat", comments="#", ndmin=2)
    dt, nevery = out["timestep_s"], out["params"]["nevery"]
    step0 = round(out["settle_s"] / dt)
    data = data[data[:, 0] > step0]
    tau = (data[:, 0] - step0 - (nevery - 1) / 2) * dt      # block centres, from the drive's start
    v = np.column_stack([data[:, 1], np.zeros(len(data)), data[:, 2]])
    s = out["params"]["amplitude_m"] * np.sin(2 * math.pi * FREQUENCY * tau)
    return reduce(tau, v, s, dt, block=nevery)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "load_reaction.json"))
    args = parser.parse_args(argv)
    import liggghts_peer
    from vibro.analysis.summary import versions

    out = {"versions": versions(), "seconds": args.seconds, "seeds": args.seeds, "cases": {}}
    codes = list(ENGINES) + ([] if args.no_peer or not liggghts_peer.available() else ["LIGGGHTS"])
    if "LIGGGHTS" not in codes:
        print("LIGGGHTS not installed or --no-peer: the peer is skipped", file=sys.stderr)
    for case, gamma in CASES.items():
        for code in codes:
            runs = [run_peer(gamma, args.seconds, seed) if code == "LIGGGHTS" else
                    run_vibro(gamma, args.seconds, seed, code) for seed in args.seeds]
            out["cases"].setdefault(case, {})[code] = runs
            for key in ("drive", "x", "z"):
                parts = np.array([r[key] for r in runs])
                print(f"{case:8} {code:16} apparent mass {key:5}: {parts[:, 0].mean():.3f} + "
                      f"{parts[:, 1].mean():.3f} i  (seeds {', '.join(f'{p[0]:.3f}{p[1]:+.3f}i' for p in parts)})",
                      flush=True)
            print(f"{case:8} {code:16} transport {np.mean([r['transport_velocity_mm_s'] for r in runs]):.2f} mm/s",
                  flush=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
