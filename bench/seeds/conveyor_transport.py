"""Material on the inertial conveyor of seed 001: transport along the trough, section by section.

The loaded conveyor (scenes/inertial_conveyor_loaded.xml: 1000 spheres r = 7 mm on the
1.5 m trough, fed periodically) in two configurations of seed 001:

- ``lab``: the laboratory bench, resultant 0.0625 m from the centre of mass (gamma 7 deg,
  nu 23 deg, eta10 = 0.132 m): the body rocks and the trough's motion changes along it;
- ``through_com``: the resultant through the centre of mass (Table 2 row 1: gamma 30 deg,
  nu 0, eta10 = 0): every point moves alike.

For each of three sections the trough's local motion under it (amplitude, vibration angle,
throw number) and the load's transport velocity and vertical velocity; beside the velocity,
the material-point theory (vibro.references.point_theory) at that local motion, with the load's
particle-wall friction and restitution. Seed 001 section 3 (Fig. 10-13) states that the
feed and discharge sections move differently when the resultant misses the centre of mass.

    python -m bench run conveyor_transport [--seconds 6] [--configs lab through_com]

Writes bench/results/conveyor_transport.json (about 2 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import math

from bench import suite
from bench.suite import ROOT, write_results
from vibro.builders.conveyor_variants import conveyor_variant
from vibro.core.scene import from_spec, load
from vibro.experiments.run import simulate
from vibro.references import point_theory

SCENE = ROOT / "scenes" / "inertial_conveyor_loaded.xml"
# the load on MuJoCo's contacts at 0.4 ms, as in the tables of docs/validation/conveyor_material.md (the scene runs
# the native engine; bench/checks/dem_machines.py compares the two)
MUJOCO_CONTACTS = ["load.engine=mujoco", "sim.timestep_s=0.0004"]
CONFIGS = {"lab": None, "through_com": (30.0, 0.0, 0.151, 0.0)}   # (gamma, nu, xi10, eta10)


def scene_of(config: str, settings: list[str]):
    variant = CONFIGS[config]
    if variant is None:
        return load(SCENE, settings)
    return from_spec(conveyor_variant(SCENE, *variant), SCENE, settings)


def point_velocity(section: dict, frequency_hz: float, tilt_deg: float, mu: float, e: float) -> float:
    """Material-point transport velocity [mm/s] at a section's local trough motion."""
    result = point_theory.simulate_point(section["bed_point_amplitude_mm"] * 1e-3, frequency_hz,
                                         math.radians(section["bed_point_vibration_angle_deg"]),
                                         math.radians(-tilt_deg), mu, e, periods=40, settle_periods=20)
    return result.mean_velocity * 1e3


def run(config: str, seconds: float, settings: list[str]) -> dict:
    scene = scene_of(config, settings)
    summary, _ = simulate(scene, seconds)
    figures = summary["load"]
    wall = scene.force("load").p
    frequency = float(sum(summary["rotor_speed_hz"]) / len(summary["rotor_speed_hz"]))
    sections = []
    for section in figures["section_profile"]:
        theory = point_velocity(section, frequency, figures["trough_tilt_deg"], wall["wall_friction"],
                                wall["wall_restitution"])
        sections.append({**section, "point_theory_velocity_mm_s": theory})
    machine = {k: summary.get(k) for k in ("rotor_speed_hz", "phase_difference_deg", "synchronized",
                                           "work_direction_double_amplitude_mm", "rocking_amplitude_rad",
                                           "steady_state")}
    return {"config": config, "seconds": seconds, "wall_time_s": summary["wall_time_s"], "machine": machine,
            "load": {k: v for k, v in figures.items() if k != "section_profile"}, "sections": sections}


@suite.case(results=("conveyor_transport*.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--configs", nargs="+", default=list(CONFIGS), choices=list(CONFIGS))
    parser.add_argument("--set", dest="settings", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--out", help="the results file (default bench/results/conveyor_transport.json)")
    args = parser.parse_args(argv)
    rows = []
    for config in args.configs:
        row = run(config, args.seconds, MUJOCO_CONTACTS + args.settings)
        rows.append(row)
        print(f"{config}: rocking {row['machine']['rocking_amplitude_rad']:.2e} rad, "
              f"transport {row['load']['transport_velocity_mm_s']:.1f} mm/s, wall {row['wall_time_s']:.0f} s")
        for s in row["sections"]:
            print(f"  {s['from_mm']:6.0f}-{s['to_mm']:4.0f} mm: Gamma {s['throw_number']:.2f} at "
                  f"{s['bed_point_vibration_angle_deg']:.1f} deg, {s['velocity_mm_s']:.1f} mm/s "
                  f"(point theory {s['point_theory_velocity_mm_s']:.1f}), vertical rms "
                  f"{s['vertical_velocity_rms_mm_s']:.0f}, iqr {s['vertical_velocity_iqr_mm_s']:.0f} mm/s", flush=True)
    write_results("conveyor_transport", {"settings": args.settings, "runs": rows}, args.out)
    return 0
