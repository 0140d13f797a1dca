"""Calibrations of two shipped machines against measurements (``vibro calibrate``'s library).

- **seed 001**: the inertial conveyor's isolators (a factor on the whole 6x6 stiffness matrix and
  beta of B = beta K) fitted to the paper's measured vertical free vibration, 3.59 Hz and
  logarithmic decrement 0.286 (scenes/measured/seed001_vertical_decay.csv), from a vertical kick
  of 0.05 m/s with the motors off. Then what the fitted isolators change in the working machine:
  the work-direction amplitude (2.87 mm measured) and the synchronizing torque (Blekhman's first
  approximation and the time-stepped servo measurement).
- **seed 000**: the 50 Hz feeder's spring rate (one factor on its four springs) fitted to a
  measured resonance curve. The curve is made here with vibro from a machine whose springs are 6 %
  stiffer, 2 % noise added (bench/results/feeder_measured_resonance.csv); the fit starts from the
  shipped scene. Then the working point at 50 Hz: nominal, fitted and the "real" machine.

    python -m bench run calibrate_seeds [--only seed001 seed000]

Writes bench/results/calibrate_seeds.json (about 2 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from bench import suite
from bench.suite import BLOCK, ROOT, results_path, write_results
from vibro.core.scene import load
from vibro.experiments import sweep, sync_torque
from vibro.experiments.calibration.calibrate import calibrate
from vibro.experiments.run import simulate
from vibro.validation import SEED001_DECAY

OUT = results_path("calibrate_seeds")
CONVEYOR = ROOT / "scenes" / "inertial_conveyor.xml"
FEEDER = ROOT / "scenes" / "em_feeder_50hz.xml"
RESONANCE_DATA = results_path("feeder_measured_resonance.csv")
REAL_SPRINGS = 1.06        # the "real" feeder of seed 000's study: springs 6 % stiffer than the scene's
SWEEP_HZ = np.arange(46.0, 58.01, 1.0)


def seed001() -> dict:
    c = SEED001_DECAY   # the same calibration as `vibro validate --case isolator_calibration`
    fitted, _ = calibrate(CONVEYOR, c["data"], c["fits"], c["signals"], c["fixed"], duration_s=c["duration_s"],
                          progress=print)
    report = fitted.as_dict()
    report["simulated_before"] = {k: float(v[0]) for k, v in fitted.simulated_before.items()}
    report["simulated_after"] = {k: float(v[0]) for k, v in fitted.simulated_after.items()}
    scale, beta = (float(v) for v in fitted.fitted)
    # the linear theory of one vertical mode: f ~ sqrt(K), and for B = beta K, zeta = beta w0 / 2,
    # delta = 2 pi zeta / sqrt(1 - zeta^2)
    f0 = report["simulated_before"]["frequency_hz"]
    zeta = 0.286 / math.sqrt(4 * math.pi**2 + 0.286**2)
    report["linear_theory"] = {"scale": (3.59 / f0) ** 2, "beta_s": 2 * zeta / (2 * math.pi * 3.59),
                               "source": "one vertical mode: f ~ sqrt(K); B = beta K: zeta = beta w0 / 2"}
    machines = {}
    for label, extra in (("nominal", []), ("fitted", fitted.assignments())):
        start = time.perf_counter()
        summary, _ = simulate(load(CONVEYOR, extra), 20.0)
        speed = float(np.mean(np.abs(summary["rotor_speed_hz"])))
        first = sync_torque.scene_vibrational_torque(load(CONVEYOR, extra), speed)["synchronizing_torque_nm"]
        stepped = sync_torque.synchronizing_torque(CONVEYOR, extra, speed)["synchronizing_torque_nm"]
        machines[label] = {"work_direction_double_amplitude_mm": summary["work_direction_double_amplitude_mm"],
                           "work_direction_angle_deg": summary["work_direction_angle_deg"],
                           "rotor_speed_hz": speed, "sync_torque_first_approximation_nm": first,
                           "sync_torque_time_stepped_nm": stepped, "wall_s": time.perf_counter() - start}
        print(label, machines[label], flush=True)
    report["machine"] = machines
    report["fitted_values"] = {"scale": scale, "beta_s": beta}
    return report


def measured_resonance(seed: int = 11, noise: float = 0.02) -> None:
    """The 'measured' up-sweep of a feeder with springs REAL_SPRINGS x the scene's, with noise."""
    springs = [f"mjcf.tendon.spring{i}.stiffness={280000.0 * REAL_SPRINGS!r}" for i in range(1, 5)]
    curve = sweep.Curve(str(FEEDER), tuple(springs), "magnet", "frequency_hz", tuple(SWEEP_HZ), "up")
    rows = sweep.run_curve(curve)
    rng = np.random.default_rng(seed)
    for row in rows:
        row["double_amplitude_mm"] *= 1.0 + noise * rng.standard_normal()
    sweep.write_csv(str(RESONANCE_DATA), rows, "magnet.frequency_hz")


def seed000() -> dict:
    measured_resonance()
    fitted, run = calibrate(FEEDER, RESONANCE_DATA, ["scale:mjcf.tendon.spring?.stiffness=0.8:1.25"],
                          ["double_amplitude_mm=double_amplitude_mm"], progress=print)
    report = fitted.as_dict()
    report["true_scale"] = REAL_SPRINGS
    report["swept_hz"] = SWEEP_HZ.tolist()
    report["measured_mm"] = run.signals[0].measured.tolist()
    report["simulated_before_mm"] = fitted.simulated_before["double_amplitude_mm"].tolist()
    report["simulated_after_mm"] = fitted.simulated_after["double_amplitude_mm"].tolist()
    working = {}
    scale = float(fitted.fitted[0])
    for label, factor in (("nominal", 1.0), ("fitted", scale), ("real", REAL_SPRINGS)):
        springs = [f"mjcf.tendon.spring{i}.stiffness={280000.0 * factor!r}" for i in range(1, 5)]
        summary, _ = simulate(load(FEEDER, springs), 2.0)
        working[label] = {k: summary.get(k) for k in ("double_amplitude_mm", "trough_double_amplitude_mm",
                                                       "dominant_frequency_hz", "phase_deg", "current_rms_a",
                                                       "throw_number", "gap_min_mm")}
        print(label, working[label], flush=True)
    report["working_point_50hz"] = working
    return report


@suite.case(results=("calibrate_seeds.json", "feeder_measured_resonance.csv"))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=("seed001", "seed000"), default=("seed001", "seed000"))
    args = parser.parse_args(argv)
    # the other seed's calibration stays as it was (--only); its block is written anew
    out = {k: v for k, v in json.loads(OUT.read_text()).items() if k not in BLOCK} if OUT.exists() else {}
    started = time.perf_counter()
    for name in args.only:
        out[name] = {"seed001": seed001, "seed000": seed000}[name]()
    out["wall_s"] = time.perf_counter() - started
    write_results("calibrate_seeds", out)
    return 0
