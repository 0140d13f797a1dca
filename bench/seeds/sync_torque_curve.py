"""The synchronizing torque M_sync(alpha) of the inertial conveyor's two vibrators (seed 001
section 3, Table 2) against Blekhman's first approximation.

1. The lab bench (scenes/inertial_conveyor.xml, eta10 = 0.132 m): M_sync(alpha) = (T_1 - T_2)/2
   time-stepped at 8 phase differences with both rotors on a prescribed motion at 24.9 Hz
   (vibro.experiments.sync_torque.synchronizing_torque), and the first approximation's curve every
   5 deg (vibro.references.blekhman.vibrational_torque: linear steady response of the body on
   its isolators, no time stepping). Seed 001 gives only the maximum, 1.2 N m.
2. Table 2 (resultant through the centre of mass, the principal axes turned by nu): M_sync,max
   time-stepped (4 alphas a row, as `vibro validate --case table2_sync_torque`), the first
   approximation with the rotors carried by the body and without them (`carry_rotors=False`),
   beside the paper's values (vibro.validation.TABLE2).

    python -m bench run sync_torque_curve

Writes bench/results/sync_torque_curve.json; about 45 s on one core.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.builders.conveyor_variants import conveyor_variant
from vibro.experiments.sync_torque import synchronizing_torque
from vibro.experiments.sync_torque import scene_vibrational_torque
from vibro.validation import TABLE2

SCENE = ROOT / "scenes" / "inertial_conveyor.xml"
SPEED_HZ = 24.9
PAPER_LAB_NM = 1.2      # seed 001 section 3: "centre of mass 0.132 m above the line of action"


@suite.case(results=("sync_torque_curve.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="the results file (default bench/results/sync_torque_curve.json)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    stepped = synchronizing_torque(SCENE, [], SPEED_HZ, count=8)
    theory = scene_vibrational_torque(SCENE, SPEED_HZ, alphas_deg=np.arange(0.0, 360.0 + 1e-9, 5.0))
    print(f"lab bench: time-stepped {stepped['synchronizing_torque_nm']:.3f} N m, first approximation "
          f"{theory['synchronizing_torque_nm']:.3f} N m", flush=True)
    rows = []
    for gamma, nu, xi10, eta10, paper in TABLE2:
        spec = conveyor_variant(SCENE, gamma, nu, xi10, eta10)
        ours = synchronizing_torque(spec, [], SPEED_HZ, count=4)["synchronizing_torque_nm"]
        carried = scene_vibrational_torque(spec, SPEED_HZ)["synchronizing_torque_nm"]
        alone = scene_vibrational_torque(spec, SPEED_HZ, carry_rotors=False)["synchronizing_torque_nm"]
        rows.append({"gamma_deg": gamma, "nu_deg": nu, "xi10_m": xi10, "eta10_m": eta10, "paper_nm": paper,
                     "time_stepped_nm": ours, "first_approximation_nm": carried,
                     "first_approximation_body_alone_nm": alone})
        print(f"gamma {gamma:4.1f} nu {nu:4.1f}: paper {paper:.2f}, ours {ours:.3f}, first approximation "
              f"{carried:.3f}, body alone {alone:.3f} N m", flush=True)
    result = {
        "scene": str(SCENE.relative_to(ROOT)), "speed_hz": SPEED_HZ,
        "lab_bench": {
            "time_stepped": {"alpha_deg": stepped["curve"]["alpha_deg"],
                             "half_difference_nm": stepped["curve"]["half_difference_nm"],
                             "synchronizing_torque_nm": stepped["synchronizing_torque_nm"],
                             "fit_residual_nm": stepped["fit_residual_nm"]},
            "first_approximation": {"alpha_deg": theory["curve"]["alpha_deg"],
                                    "half_difference_nm": theory["curve"]["half_difference_nm"],
                                    "synchronizing_torque_nm": theory["synchronizing_torque_nm"]},
            "paper_synchronizing_torque_nm": PAPER_LAB_NM,
        },
        "table2": rows,
        "wall_s": time.perf_counter() - started,
    }
    write_results("sync_torque_curve", result, args.out)
    return 0

