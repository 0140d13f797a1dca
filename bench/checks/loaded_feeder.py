"""The 50 Hz electromagnetic feeder under a growing particle load: detuning, amplitude, transport.

For load counts 0, 400, 800, 1600 (the shipped bed), 3200 (spheres r = 5 mm, 2500 kg/m^3:
0.13 kg each 100, over the whole bottom, rolling resistance 0.5, recirculated), the machine of
scenes/em_feeder_50hz_loaded.xml is run for ``--seconds`` on the native engine (the scene's
own) and the trough's double amplitude along the exciter axis, the response frequency and the
transport figures are read, over ``--seeds`` pours for the shipped count. Beside each: the
natural frequency of the working mode with the load's mass lumped rigidly onto the trough
(``vibro modes`` of the machine with that mass added), the amplitude of the machine carrying
that rigid mass instead of particles (the lumped load of seed 000), and the material-point
theory's transport velocity (vibro.references.point_theory, the scene's mu and e) at the
motion of the bottom under the bed (its amplitude and vibration angle, from the summary), and
one sphere of the bed's material on the kinematic trough of scenes/trough_dem.xml moved with
that motion (the same engine, no bed around it: what the bed adds to one particle).

    python -m bench run loaded_feeder [--seconds 3] [--counts 0 400 800 1600 3200] [--seeds 3]

Writes bench/results/loaded_feeder.json.
"""

from __future__ import annotations

import argparse
import json
import math

import mujoco
import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.modes import natural_modes
from vibro.core.scene import from_spec, load, read_spec
from vibro.experiments.run import simulate
from vibro.references.point_theory import simulate_point

LOADED = ROOT / "scenes" / "em_feeder_50hz_loaded.xml"
KINEMATIC = ROOT / "scenes" / "trough_dem.xml"
BARE = ROOT / "scenes" / "em_feeder_50hz.xml"
SHIPPED = 1600
AXIS = np.array([np.cos(np.radians(20.0)), 0.0, np.sin(np.radians(20.0))])


def with_rigid_mass(mass: float) -> mujoco.MjSpec:
    """The bare machine with ``mass`` added to the trough body (its inertia scaled alike)."""
    spec = read_spec(BARE)
    trough = spec.body("trough")
    scale = (trough.mass + mass) / trough.mass
    trough.mass += mass
    trough.inertia = [v * scale for v in trough.inertia]
    return spec


def working_mode_hz(spec: mujoco.MjSpec) -> float:
    modes, _ = natural_modes(spec=spec, axis_names={"exciter axis": AXIS})
    along = [m for m in modes if m.describe().startswith("trough, along exciter axis")]
    return float(along[0].frequency_hz if along else np.nan)


def point_theory_mm_s(figures: dict, frequency_hz: float, mu: float, e: float) -> dict:
    """The material point's transport at the bed point's motion (amplitude, vibration angle)."""
    amplitude = figures["bed_point_amplitude_mm"] * 1e-3
    beta = math.radians(figures["bed_point_vibration_angle_deg"])
    point = simulate_point(amplitude, frequency_hz, beta, 0.0, mu, e=e, periods=40, settle_periods=20)
    return {"point_theory_velocity_mm_s": point.mean_velocity * 1e3, "point_theory_flight": point.flight_fraction,
            "point_theory_throw_number": point.throw_number}


def one_sphere_mm_s(figures: dict, p: dict, seconds: float) -> float:
    """Transport of one sphere of the bed's material on the kinematic trough at the bed point's
    motion (native engine)."""
    material = [f"load.{k}={p[k]}" for k in ("radius_m", "density_kg_m3", "friction", "wall_friction",
                                                "restitution", "wall_restitution", "rolling_friction",
                                                "youngs_modulus_pa", "poisson_ratio")]
    scene = load(KINEMATIC, material + ["load.count=1", "load.radius_spread=0", "drive.frequency_hz=50",
                                        f"drive.amplitude_m={figures['bed_point_amplitude_mm'] * 1e-3}",
                                        f"drive.angle_deg={figures['bed_point_vibration_angle_deg']}"])
    summary, _ = simulate(scene, seconds)
    return summary["load"]["transport_velocity_mm_s"]


def loaded_row(count: int, seed: int, seconds: float) -> dict:
    scene = load(LOADED, [f"load.count={count}", f"load.seed={seed}"])
    p = scene.force("load").p
    summary, _ = simulate(scene, seconds)
    figures = summary["load"]
    row = {"count": count, "seed": seed, "load_mass_kg": figures["load_mass_kg"],
           "trough_double_amplitude_mm": summary["trough_double_amplitude_mm"],
           "double_amplitude_mm": summary["double_amplitude_mm"], "current_rms_a": summary["current_rms_a"],
           "dominant_frequency_hz": summary["dominant_frequency_hz"], "steady_state": summary["steady_state"],
           "steady_from_s": summary["steady_from_s"], "wall_time_s": summary["wall_time_s"]}
    row.update({k: figures.get(k) for k in ("transport_velocity_mm_s", "transport_velocity_block_spread_mm_s",
                                            "transport_steady", "throw_number", "airborne_fraction",
                                            "mass_flow_kg_h", "bed_height_mm", "bed_point_amplitude_mm",
                                            "bed_point_vibration_angle_deg")})
    row.update(point_theory_mm_s(figures, 50.0, p["friction"], p["restitution"]))
    row["one_sphere_velocity_mm_s"] = one_sphere_mm_s(figures, p, seconds)
    return row


@suite.case(results=("loaded_feeder.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--counts", type=int, nargs="+", default=[0, 400, 800, SHIPPED, 3200])
    parser.add_argument("--seeds", type=int, default=3, help="pours of the shipped count")
    parser.add_argument("--out", help="the results file (default bench/results/loaded_feeder.json)")
    args = parser.parse_args(argv)
    rows = []
    for count in args.counts:
        if count == 0:
            summary, _ = simulate(load(BARE), args.seconds)
            runs = [{"count": 0, "seed": None, "load_mass_kg": 0.0,
                     **{k: summary[k] for k in ("trough_double_amplitude_mm", "double_amplitude_mm", "current_rms_a",
                                                "dominant_frequency_hz", "steady_state", "steady_from_s")}}]
        else:
            runs = [loaded_row(count, seed, args.seconds) for seed in range(1, 1 + (args.seeds if count == SHIPPED else 1))]
        mass = runs[0]["load_mass_kg"]
        rigid, _ = simulate(from_spec(with_rigid_mass(mass), BARE, []), args.seconds)
        for row in runs:
            row.update({"working_mode_lumped_hz": working_mode_hz(with_rigid_mass(mass)),
                        "rigid_mass_trough_double_amplitude_mm": rigid["trough_double_amplitude_mm"]})
            rows.append(row)
            print(json.dumps(row), flush=True)
    write_results("loaded_feeder", {"seconds": args.seconds, "engine": "dem", "rows": rows}, args.out)
    return 0
