"""LIGGGHTS peer: a granular bed on a kinematically vibrating trough.

Runs bench/peers/liggghts/bed.in with the Debian `liggghts` binary (serial, one
core) and reports the bed's transport velocity and the cost of the vibrating part,
for side-by-side comparison with vibro. See bench/peers/README.md for the case.

    python -m bench run liggghts_peer --cases sliding hopping [--convergence] [--check-drive]

writes bench/results/liggghts_cases.json (``--out`` another file). Library use:

    from bench.peers import liggghts_peer
    if liggghts_peer.available():
        res = liggghts_peer.run_case(n=1000, case="hopping")
        res["transport_velocity_mm_s"]
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from bench import suite
from bench.suite import write_results
from vibro.plugins.drives.kinematic_drive import RAMP_S

HERE = Path(__file__).resolve().parent
DECK = HERE / "liggghts" / "bed.in"
FREEFLIGHT_DECK = HERE / "liggghts" / "freeflight.in"
EXECUTABLE = "liggghts"
G = 9.81

# throw number Gamma = A w^2 sin(beta) / (g cos(alpha)) of the two named cases
CASES = {"sliding": 0.8, "hopping": 2.0}


# --------------------------------------------------------------------------- tools
def executable() -> str | None:
    return shutil.which(EXECUTABLE)


def available() -> bool:
    """True when the liggghts binary and the deck are present and the binary runs."""
    return executable() is not None and DECK.exists() and version() is not None


_VERSION: list = []


def version() -> str | None:
    """First line of `liggghts -h`, e.g. 'LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, ...)'."""
    if _VERSION:
        return _VERSION[0]
    exe = executable()
    if exe is None:
        return None
    try:  # in a scratch folder with no log: `liggghts -h` would write ./log.liggghts
        with tempfile.TemporaryDirectory(prefix="liggghts_v_") as wd:
            proc = subprocess.run([exe, "-log", "none", "-h"], cwd=wd, stdin=subprocess.DEVNULL,
                                  capture_output=True, text=True, timeout=30, env=environment(), check=False)
    except (OSError, subprocess.TimeoutExpired):
        return None
    for line in proc.stdout.splitlines():
        if line.startswith("LIGGGHTS"):
            _VERSION.append(line.strip())
            return _VERSION[0]
    return None


def environment() -> dict:
    """The environment LIGGGHTS runs in: serial, on one core, no mpirun."""
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = "1"
    return env


def rayleigh_time(radius: float, youngs_modulus: float, poisson: float = 0.3,
                  density: float = 2500.0) -> float:
    """Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))."""
    shear = youngs_modulus / (2.0 * (1.0 + poisson))
    return math.pi * radius * math.sqrt(density / shear) / (0.1631 * poisson + 0.8766)


def choose_timestep(radius_min: float, youngs_modulus: float, frequency: float,
                    poisson: float = 0.3, density: float = 2500.0,
                    fraction: float = 0.12, nevery: int = 10) -> tuple[float, int]:
    """Timestep near `fraction` of the Rayleigh time (never above it) that divides the
    drive period into a whole number of steps, itself a multiple of `nevery`.
    Returns (dt, steps per period)."""
    period = 1.0 / frequency
    target = fraction * rayleigh_time(radius_min, youngs_modulus, poisson, density)
    steps = math.ceil(period / target / nevery) * nevery
    return period / steps, steps


def amplitude_from_gamma(gamma: float, frequency: float, beta_deg: float,
                         alpha_deg: float = 0.0) -> float:
    """A such that Gamma = A w^2 sin(beta) / (g cos(alpha))."""
    w = 2.0 * math.pi * frequency
    return gamma * G * math.cos(math.radians(alpha_deg)) / (w * w * math.sin(math.radians(beta_deg)))


def _is_prime(k: int) -> bool:
    if k < 2:
        return False
    i = 2
    while i * i <= k:
        if k % i == 0:
            return False
        i += 1
    return True


def prime_seeds(seed: int, count: int = 7) -> list[int]:
    """`count` distinct primes > 10000 derived from an integer seed (LIGGGHTS wants
    prime seeds)."""
    out, k = [], 10000 + 1000 * int(seed)
    while len(out) < count:
        k += 1
        if _is_prime(k):
            out.append(k)
    return out


LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def _parse_kv(line: str) -> dict:
    words = line.split()[1:]
    return {words[i]: float(words[i + 1]) for i in range(0, len(words) - 1, 2)}


def marker(log: str, tag: str) -> dict:
    """The key-value pairs the deck prints on its ``tag`` line (PEER_SETTLED, PEER_DRIVE_START, ...)."""
    return _parse_kv(next(line for line in log.splitlines() if line.startswith(tag)))


def run_deck(variables: dict, workdir: Path, timeout_s: float = 3600.0, deck: Path = DECK) -> tuple[str, float]:
    """Run ``deck`` (the bed's by default) with these ``-var`` values in ``workdir``; its log and
    the process's wall time [s]. A run that fails or does not reach PEER_DONE raises RuntimeError
    with the log's tail."""
    cmd = [executable(), "-in", str(deck), "-echo", "none", "-log", "log.liggghts", "-nocite"]
    for k, v in variables.items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    start = time.perf_counter()
    with open(workdir / "screen.txt", "w") as screen:
        proc = subprocess.run(cmd, cwd=workdir, stdin=subprocess.DEVNULL, stdout=screen,
                              stderr=subprocess.STDOUT, env=environment(), timeout=timeout_s, check=False)
    wall = time.perf_counter() - start
    log = (workdir / "log.liggghts").read_text(errors="replace") if (workdir / "log.liggghts").exists() else ""
    if proc.returncode != 0 or "PEER_DONE" not in log:
        tail = "\n".join((log or (workdir / "screen.txt").read_text(errors="replace")).splitlines()[-30:])
        raise RuntimeError(f"liggghts failed (rc {proc.returncode}) in {workdir}:\n{tail}")
    return log, wall


# --------------------------------------------------------------------------- case
def run_case(n: int = 1000, case: str = "hopping", gamma: float | None = None,
             duration_s: float = 1.0, average_s: float = 0.5,
             youngs_modulus: float = 1e7, timestep_s: float | None = None, seed: int = 1,
             workdir: str | os.PathLike | None = None, *, frequency_hz: float = 50.0,
             beta_deg: float = 30.0, alpha_deg: float = 0.0, length_m: float | None = None,
             width_m: float = 0.05, radius_m: float = 0.002, radius_spread: float = 0.0,
             density: float = 2500.0, poisson: float = 0.3, restitution: float = 0.5,
             friction: float = 0.5, rolling_friction: str | None = None,
             rolling_coefficient: float = 0.0, settle_s: float = 0.3,
             rayleigh_fraction: float = 0.12, nevery: int = 10, block_periods: int = 5,
             timeout_s: float = 3600.0, keep_files: bool = False, amplitude_m: float | None = None,
             ramp_s: float = RAMP_S) -> dict:
    """Run one bed case in LIGGGHTS and return its transport velocity and cost.

    case: "sliding" (Gamma 0.8) or "hopping" (Gamma 2.0); `gamma` overrides it, and
    `amplitude_m` (the drive's amplitude A itself, for any beta, 0 included) overrides both.
    The bed vibrates `duration_s` (rounded to whole periods), its amplitude rising from 0 over
    `ramp_s` as vibro's kinematic drive does (its default run-up); the mean x velocity
    (trough frame) is averaged over the last `average_s` (whole periods), and its
    spread is the std of the means of `block_periods`-period blocks in that window.
    timestep_s=None: about `rayleigh_fraction` of the Rayleigh time of the smallest
    sphere, rounded so a period is a whole number of steps (multiple of nevery).
    length_m=None: 0.10 m, scaled with n above 1000 (0.5 m for 5000) so the bed
    depth stays the same.
    """
    if executable() is None:
        raise RuntimeError("liggghts not found (apt-get install -y liggghts)")
    gamma, amplitude = _drive(case, gamma, amplitude_m, frequency_hz, beta_deg, alpha_deg)
    if rolling_friction not in (None, "off", "epsd2", "cdt"):
        raise ValueError("rolling_friction: None, 'epsd2' or 'cdt'")
    rf = rolling_friction or "off"
    if length_m is None:
        length_m = 0.10 * max(1.0, n / 1000.0)

    period = 1.0 / frequency_hz
    r_min = radius_m * (1.0 - 0.8 * radius_spread)  # smallest of the 5 radius bins
    t_rayleigh = rayleigh_time(r_min, youngs_modulus, poisson, density)
    dt, steps_per_period = _timestep(timestep_s, r_min, youngs_modulus, frequency_hz, poisson, density,
                                     rayleigh_fraction, nevery)
    n_periods = max(1, round(duration_s * frequency_hz))
    if not 0.0 <= ramp_s <= n_periods * period:
        raise ValueError(f"ramp_s={ramp_s} must lie between 0 and the drive's {n_periods * period} s")
    n_avg = min(n_periods, max(1, round(average_s * frequency_hz)))
    seeds = prime_seeds(seed)

    variables = {
        "N": n, "L": length_m, "W": width_m, "r": radius_m, "spread": radius_spread,
        "rho": density, "E": youngs_modulus, "nu": poisson, "e": restitution, "mu": friction,
        "rf": rf, "murf": rolling_coefficient, "alpha": alpha_deg, "beta": beta_deg,
        "f": frequency_hz, "A": amplitude, "dt": dt, "settle": settle_s,
        "vib": n_periods * period, "ramp": ramp_s, "nevery": nevery, "out": "vx.dat",
        "thermoN": steps_per_period * 5,
    }
    variables.update({f"s{i + 1}": s for i, s in enumerate(seeds)})

    own_tmp = workdir is None
    wd = Path(tempfile.mkdtemp(prefix="liggghts_bed_") if own_tmp else workdir)
    wd.mkdir(parents=True, exist_ok=True)
    log, process_wall = run_deck(variables, wd, timeout_s)
    run = _read_run(log, wd, n, n_periods, steps_per_period // nevery, n_avg, block_periods)

    mass = density * 4.0 / 3.0 * math.pi * radius_m ** 3
    simulated, wall = run["steps"] * dt, run["wall"]
    settled = run["settled"]
    result = {
        "peer": "liggghts",
        "liggghts_version": version(),
        "case": case if gamma == CASES.get(case) else f"gamma={gamma:g}",
        "n": n,
        **run["velocities"],
        "block_periods": block_periods,
        "mean_height_settled_mm": 1e3 * settled["z_mean"],
        "settled_ke_per_particle_J": settled["ke_per_particle"],
        "settled_rms_speed_mm_s": 1e3 * math.sqrt(2.0 * max(settled["ke_per_particle"], 0.0) / mass),
        "final_ke_per_particle_J": run["done"]["ke_per_particle"],
        "timestep_s": dt,
        "timestep_over_rayleigh": dt / t_rayleigh,
        "rayleigh_time_s": t_rayleigh,
        "steps_per_period": steps_per_period,
        "steps": run["steps"],
        "simulated_s": simulated,
        "average_s": n_avg * period,
        "settle_s": math.ceil(settle_s / dt / nevery - 1e-6) * nevery * dt,  # as the deck rounds it
        "settle_wall_s": run["settle_wall"],
        "wall_s": wall,
        "process_wall_s": process_wall,
        "sim_s_per_wall_s": simulated / wall,
        "particle_steps_per_s": n * run["steps"] / wall,
        "params": {
            "gamma": gamma, "amplitude_m": amplitude, "frequency_hz": frequency_hz,
            "beta_deg": beta_deg, "alpha_deg": alpha_deg, "length_m": length_m,
            "width_m": width_m, "radius_m": radius_m, "radius_spread": radius_spread,
            "density": density, "youngs_modulus": youngs_modulus, "poisson": poisson,
            "restitution": restitution, "friction": friction,
            "rolling_friction": rf, "rolling_coefficient": rolling_coefficient,
            "seed": seed, "liggghts_seeds": seeds, "duration_s": n_periods * period, "ramp_s": ramp_s,
            "nevery": nevery,
        },
    }
    if own_tmp and not keep_files:
        shutil.rmtree(wd, ignore_errors=True)
    else:
        result["workdir"] = str(wd)
    return result


def _drive(case: str, gamma: float | None, amplitude_m: float | None, frequency_hz: float, beta_deg: float,
           alpha_deg: float) -> tuple[float, float]:
    """(Gamma, A) of a case: the amplitude given, else Gamma given, else the named case's Gamma."""
    if amplitude_m is not None:
        gamma = amplitude_m * (2.0 * math.pi * frequency_hz) ** 2 * math.sin(math.radians(beta_deg)) / (
            G * math.cos(math.radians(alpha_deg)))
        return gamma, amplitude_m
    if gamma is None:
        if case not in CASES:
            raise ValueError(f"unknown case {case!r}; give gamma or one of {sorted(CASES)}")
        gamma = CASES[case]
    return gamma, amplitude_from_gamma(gamma, frequency_hz, beta_deg, alpha_deg)


def _timestep(timestep_s: float | None, r_min: float, youngs_modulus: float, frequency_hz: float, poisson: float,
              density: float, rayleigh_fraction: float, nevery: int) -> tuple[float, int]:
    """(dt, steps a period): the one given (checked), else about ``rayleigh_fraction`` of the Rayleigh time."""
    if timestep_s is None:
        return choose_timestep(r_min, youngs_modulus, frequency_hz, poisson, density, rayleigh_fraction, nevery)
    period = 1.0 / frequency_hz
    steps_per_period = round(period / timestep_s)
    if abs(steps_per_period * timestep_s - period) > 1e-9 * period or steps_per_period % nevery:
        raise ValueError("timestep_s must divide the period into a multiple of nevery steps")
    return timestep_s, steps_per_period


def _read_run(log: str, wd: Path, n: int, n_periods: int, per: int, n_avg: int, block_periods: int) -> dict:
    """The run's markers, loop timings and its velocity figures from the log and vx.dat (``per``
    samples a period)."""
    loops = [m.groups() for m in LOOP_RE.finditer(log)]
    settle_loop, vib_loops = loops[0], loops[1:]   # the drive: its run-up's run, then the rest
    settled, drive, done = (marker(log, tag) for tag in ("PEER_SETTLED", "PEER_DRIVE_START", "PEER_DONE"))
    if int(settled["atoms"]) != n:
        raise RuntimeError(f"only {int(settled['atoms'])} of {n} spheres were inserted")
    data = np.loadtxt(wd / "vx.dat", comments="#", ndmin=2)
    data = data[data[:, 0] > int(drive["step"])]
    if len(data) != n_periods * per:
        raise RuntimeError(f"expected {n_periods * per} samples, got {len(data)}")
    period_vx = data[:, 1].reshape(n_periods, per).mean(axis=1)  # m/s, one per period
    period_vz = data[:, 2].reshape(n_periods, per).mean(axis=1)
    period_z = data[:, 3].reshape(n_periods, per).mean(axis=1)
    window = period_vx[-n_avg:]
    nblocks = n_avg // block_periods
    blocks = window[len(window) - nblocks * block_periods:].reshape(nblocks, block_periods).mean(axis=1) \
        if nblocks else np.array([window.mean()])
    first = period_vx[: n_periods - n_avg]
    velocities = {
        "transport_velocity_mm_s": 1e3 * float(window.mean()),
        "velocity_block_spread_mm_s": 1e3 * float(blocks.std(ddof=1)) if len(blocks) > 1 else float("nan"),
        "velocity_block_means_mm_s": [1e3 * float(b) for b in blocks],
        "velocity_before_window_mm_s": 1e3 * float(first.mean()) if len(first) else None,
        "velocity_per_period_mm_s": [round(1e3 * float(v), 3) for v in period_vx],
        "mean_vz_window_mm_s": 1e3 * float(period_vz[-n_avg:].mean()),
        "mean_height_window_mm": 1e3 * float(period_z[-n_avg:].mean()),
    }
    return {"settled": settled, "done": done, "steps": sum(int(loop[2]) for loop in vib_loops),
            "wall": sum(float(loop[0]) for loop in vib_loops),
            "settle_wall": float(settle_loop[0]), "velocities": velocities}


# --------------------------------------------------------------------------- check
def check_drive(amplitude: float = 3.976e-4, frequency_hz: float = 50.0, beta_deg: float = 30.0,
                alpha_deg: float = 0.0, timestep_s: float = 2e-5, t0: float = 0.01,
                t_end: float = 0.09) -> dict:
    """Free flight of two spheres (different masses) under the deck's gravity and drive
    fixes, against the analytic velocity. Returns max errors (m/s) and the scale."""
    exe = executable()
    if exe is None:
        raise RuntimeError("liggghts not found")
    with tempfile.TemporaryDirectory(prefix="liggghts_ff_") as wd:
        cmd = [exe, "-in", str(FREEFLIGHT_DECK), "-echo", "none", "-log", "log.ff", "-nocite",
               "-screen", "none"]
        for k, v in {"A": amplitude, "f": frequency_hz, "beta": beta_deg, "alpha": alpha_deg,
                     "dt": timestep_s, "t0": t0, "tend": t_end, "out": "ff.txt"}.items():
            cmd += ["-var", k, repr(float(v)) if k != "out" else v]
        subprocess.run(cmd, cwd=wd, stdin=subprocess.DEVNULL, env=environment(), check=True, timeout=300)
        d = np.loadtxt(Path(wd) / "ff.txt", comments="#", ndmin=2)
    t = d[:, 0]
    w = 2.0 * math.pi * frequency_hz
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    drive = amplitude * w * (1.0 - np.cos(w * (t - t0)))
    vx = G * math.sin(a) * t + drive * math.cos(b)
    vz = -G * math.cos(a) * t + drive * math.sin(b)
    err_x = max(np.abs(d[:, 1] - vx).max(), np.abs(d[:, 3] - vx).max())
    err_z = max(np.abs(d[:, 2] - vz).max(), np.abs(d[:, 4] - vz).max())
    return {"max_err_vx_m_s": float(err_x), "max_err_vz_m_s": float(err_z),
            "drive_velocity_amplitude_m_s": amplitude * w, "samples": len(t),
            "timestep_s": timestep_s, "passed": bool(max(err_x, err_z) < 1e-3 * amplitude * w)}


# --------------------------------------------------------------------------- main
def _summary(r: dict) -> str:
    return (f"{r['case']:>8} n={r['n']} E={r['params']['youngs_modulus']:.0e} dt={r['timestep_s']:.3e}: "
            f"v = {r['transport_velocity_mm_s']:.2f} +- {r['velocity_block_spread_mm_s']:.2f} mm/s, "
            f"wall {r['wall_s']:.1f} s for {r['steps']} steps, {r['sim_s_per_wall_s']:.3f} sim s/s, "
            f"{r['particle_steps_per_s']:.3g} particle-steps/s")


@suite.case(results=("liggghts_cases*.json",))
def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", nargs="+", default=["sliding", "hopping"], choices=sorted(CASES))
    p.add_argument("--n", type=int, default=1000)
    p.add_argument("--youngs-modulus", type=float, default=1e7)
    p.add_argument("--duration", type=float, default=1.0, help="vibration time [s]")
    p.add_argument("--average", type=float, default=0.5, help="averaging window at the end [s]")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--radius-spread", type=float, default=0.0, help="relative half-width of the radii (5 bins)")
    p.add_argument("--convergence", action="store_true",
                   help="also run hopping with the timestep halved and with E = 5e7")
    p.add_argument("--rayleigh-fractions", type=float, nargs="*", default=[],
                   help="also run every case at these fractions of the Rayleigh time as step (e.g. 0.24 0.48)")
    p.add_argument("--check-drive", action="store_true", help="run the free-flight drive check first")
    p.add_argument("--out", help="the results file (default bench/results/liggghts_cases.json)")
    args = p.parse_args(argv)
    if not available():
        print("liggghts is not available (apt-get install -y liggghts)", file=sys.stderr)
        return 2

    out: dict = {"date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%S%z"),
                 "liggghts_version": version(), "cases": []}
    if args.check_drive:
        out["drive_check"] = check_drive()
        print("drive check:", out["drive_check"], flush=True)
    common = {"n": args.n, "duration_s": args.duration, "average_s": args.average, "seed": args.seed,
              "radius_spread": args.radius_spread}
    for case in args.cases:
        r = run_case(case=case, youngs_modulus=args.youngs_modulus, **common)
        out["cases"].append(r)
        print(_summary(r), flush=True)
    for fraction in args.rayleigh_fractions:
        for case in args.cases:
            r = run_case(case=case, youngs_modulus=args.youngs_modulus, rayleigh_fraction=fraction, **common)
            out.setdefault("step_series", []).append(dict(r, rayleigh_fraction=fraction))
            print(f"{fraction:.0%} of t_R:", _summary(r), flush=True)
    if args.convergence:
        base = next((c for c in out["cases"] if c["case"] == "hopping"), None)
        if base is None:
            base = run_case(case="hopping", youngs_modulus=args.youngs_modulus, **common)
            out["cases"].append(base)
        half = run_case(case="hopping", youngs_modulus=args.youngs_modulus,
                        timestep_s=base["timestep_s"] / 2, **common)
        print("dt/2:", _summary(half), flush=True)
        stiff = run_case(case="hopping", youngs_modulus=5e7, **common)
        print("E=5e7:", _summary(stiff), flush=True)
        out["convergence"] = {"hopping_timestep_half": half, "hopping_E_5e7": stiff}
    write_results("liggghts_cases", out, args.out)
    return 0
