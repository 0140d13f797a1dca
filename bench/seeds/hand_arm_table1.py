"""Seed 002 Table 1: RMS acceleration, velocity and displacement along the hand-arm chain.

Two runs of scenes/impact_drill_hand_arm.xml (3 s each, RMS over t >= exposure.from_s = 0.5 s
and over the whole run, since the seed does not say which it used):

- ``z_only``: seed 002's "simplified simulation concerning only translation in the Z axis":
  both handles placed symmetrically about the centre of mass and the spindle force through it,
  so the tool only translates along the spindle and both arms respond alike;
- ``scene``: the scene as shipped (handles and spindle off the centre of mass: the tool also
  rotates and the handles move in all three directions).

Beside each figure the seed's value. The seed's arm parameters are "in accordance with ISO
10068" but not printed; ours are those of mjcf/hand_arm_parameters.toml (z: Dong et al. 2007,
a 4-dof model without m0), so the comparison is of magnitudes, not a reproduction.

    python -m bench run hand_arm_table1 [--seconds 3]

Writes bench/results/hand_arm_table1.json (about 30 s).
"""

from __future__ import annotations

import argparse

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import from_spec, read_spec
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "impact_drill_hand_arm.xml"
#: seed 002 Table 1 (Z direction): point -> (RMS acceleration [m/s^2], velocity [m/s], displacement [m])
SEED_TABLE1 = {"handle": (12.61, 0.09426, 0.004019), "m2": (4.67, 0.08931, 0.003808),
               "m1": (2.342, 0.09609, 0.004099), "m0": (0.9721, 0.04104, 0.001747)}
KINDS = (("acceleration_m_s2", "m_s2"), ("velocity_m_s", "m_s"), ("displacement_m", "m"))


def scene_of(config: str):
    spec = read_spec(SCENE)
    if config == "z_only":
        spec.site("rear_handle").pos = [0.1, 0.0, 0.0]
        spec.site("front_handle").pos = [-0.1, 0.0, 0.0]
        spec.site("chuck").pos = [0.0, 0.0, 0.2]
    return from_spec(spec, SCENE)


def run(config: str, seconds: float) -> dict:
    summary, record = simulate(scene_of(config), seconds)
    rows = {}
    for point, seed in SEED_TABLE1.items():
        if f"rear.{point}" not in summary["rms"] or "z" not in summary["rms"][f"rear.{point}"]["acceleration_m_s2"]:
            rows[point] = {"seed": seed, "ours": None, "whole_run": None, "peak": None}
            continue
        channels = [record[f"rear.{point}_z_{suffix}"] for _, suffix in KINDS]
        rows[point] = {"seed": seed,
                       "ours": [summary["rms"][f"rear.{point}"][key]["z"] for key, _ in KINDS],
                       "whole_run": [float(np.sqrt(np.mean(x ** 2))) for x in channels],
                       "peak": [float(np.max(np.abs(x))) for x in channels]}
    keep = ("weighted_acceleration_m_s2", "vibration_total_value_m_s2", "a8_m_s2", "exposure_hours", "startup_s",
            "evaluated_from_s", "wall_time_s")
    return {"config": config, "seconds": seconds, "rear_z": rows, **{k: summary[k] for k in keep}}


@suite.case(results=("hand_arm_table1.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--out", help="the results file (default bench/results/hand_arm_table1.json)")
    args = parser.parse_args(argv)
    runs = [run(config, args.seconds) for config in ("z_only", "scene")]
    for r in runs:
        print(f"{r['config']}: rear hand along the spindle, RMS from {r['evaluated_from_s']:.2f} s "
              f"(seed 002 Table 1 in brackets); start-up {r['startup_s']['rear']:.2f} s")
        for point, row in r["rear_z"].items():
            if row["ours"] is None:
                print(f"  {point:6s}  (no such mass in this parameter set)  [{row['seed'][0]:.4g}, {row['seed'][1]:.4g}, "
                      f"{row['seed'][2]:.4g}]")
                continue
            a, v, x = row["ours"]
            print(f"  {point:6s}  {a:7.3f} m/s^2 [{row['seed'][0]:.4g}]  {v:.4f} m/s [{row['seed'][1]:.4g}]  "
                  f"{x * 1e3:.3f} mm [{row['seed'][2] * 1e3:.4g}]  peak {row['peak'][0]:.0f} m/s^2")
        print(f"  a_hv {r['vibration_total_value_m_s2']}, A(8) {r['a8_m_s2']} for {r['exposure_hours']} h")
    write_results("hand_arm_table1", {"seed_table1": SEED_TABLE1, "runs": runs}, args.out)
    return 0

