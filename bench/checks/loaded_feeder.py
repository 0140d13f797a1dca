"""The 50 Hz electromagnetic feeder under a growing particle load: detuning and amplitude.

For load counts 0, 200, 400, 800 (spheres r = 5 mm, 2500 kg/m^3: 0.13 kg each 100), the
machine of scenes/em_feeder_50hz_loaded.xml is run for ``--seconds`` and the trough's double
amplitude along the exciter axis, the response frequency and the transport figures are read.
Beside each: the natural frequency of the working mode with the load's mass lumped rigidly
onto the trough (``vibro modes`` of the machine with that mass added), and the amplitude of
the machine carrying that rigid mass instead of particles (the lumped load of seed 000). The load is on MuJoCo's contacts (load.engine=mujoco at 0.2 ms),
as in the tables of docs/validation/loaded_machines.md; bench/checks/dem_machines.py compares the native engine.

    python -m bench run loaded_feeder [--seconds 1.5] [--counts 0 200 400 800]

Writes bench/results/loaded_feeder.json.
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.modes import natural_modes
from vibro.core.scene import from_spec, load, read_spec
from vibro.experiments.run import simulate

LOADED = ROOT / "scenes" / "em_feeder_50hz_loaded.xml"
BARE = ROOT / "scenes" / "em_feeder_50hz.xml"
SETTINGS = ["sim.timestep_s=0.0002"]  # the step of MuJoCo's contacts, for the bare machine too
MUJOCO_CONTACTS = ["load.engine=mujoco"] + SETTINGS  # the tables of docs/validation/loaded_machines.md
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


@suite.case(results=("loaded_feeder.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.5)
    parser.add_argument("--counts", type=int, nargs="+", default=[0, 200, 400, 800])
    parser.add_argument("--out", help="the results file (default bench/results/loaded_feeder.json)")
    args = parser.parse_args(argv)
    rows = []
    for count in args.counts:
        if count == 0:
            summary, _ = simulate(load(BARE, SETTINGS), args.seconds)
            mass = 0.0
        else:
            summary, _ = simulate(load(LOADED, [f"load.count={count}"] + MUJOCO_CONTACTS), args.seconds)
            mass = summary["load"]["load_mass_kg"]
        rigid, _ = simulate(from_spec(with_rigid_mass(mass), BARE, SETTINGS), args.seconds)
        row = {"count": count, "load_mass_kg": mass,
               "working_mode_lumped_hz": working_mode_hz(with_rigid_mass(mass)),
               "trough_double_amplitude_mm": summary.get("trough_double_amplitude_mm"),
               "double_amplitude_mm": summary.get("double_amplitude_mm"),
               "current_rms_a": summary.get("current_rms_a"),
               "rigid_mass_trough_double_amplitude_mm": rigid.get("trough_double_amplitude_mm"),
               "steady_state": summary.get("steady_state")}
        if "load" in summary:
            row.update({k: summary["load"].get(k) for k in ("transport_velocity_mm_s", "throw_number",
                                                             "airborne_fraction", "mass_flow_kg_h", "bed_height_mm")})
        rows.append(row)
        print(json.dumps(row), flush=True)
    write_results("loaded_feeder", {"seconds": args.seconds, "rows": rows}, args.out)
    return 0
