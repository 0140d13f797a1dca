"""``vibro modes``: natural frequencies and mode shapes about the static equilibrium."""

from __future__ import annotations

import sys

import mujoco
import numpy as np

from vibro.core.scene import Scene, load
from vibro.ui.checks import output_file
from vibro.ui.commands.shared import scene_args, write_json


def add_parser(sub) -> None:
    modes = sub.add_parser("modes", help="natural frequencies and mode shapes about the static equilibrium")
    scene_args(modes)
    modes.add_argument("--json", metavar="PATH", help="write the modes as JSON")
    modes.set_defaults(command=cmd_modes)


def cmd_modes(args) -> int:
    from vibro.core.modes import modes_table, natural_modes

    output_file(args.json, "--json")
    scene = load(args.scene, args.assignments)
    axis = _axis_at_rest(scene)
    passive = tuple(f for f in scene.forces if getattr(f, "PASSIVE", False))
    modes, found = natural_modes(spec=scene.spec, axis_names={"exciter axis": axis} if axis is not None else None,
                                 passive=passive)
    if not found:
        print("vibro: no static equilibrium found; linearised about qpos0", file=sys.stderr)
    table = modes_table(modes)
    if args.json:
        write_json(args.json, {"scene": str(scene.path), "equilibrium_found": found, "modes": table})
    print(f"{len(modes)} modes of {scene.path} (actuators off, contacts off, bulk material excluded):")
    for i, mode in enumerate(modes, 1):
        print(f"  {i:2d}. {mode.describe()}")
    return 0


def _axis_at_rest(scene: Scene) -> np.ndarray | None:
    from vibro.core.machine import exciter_axis

    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    for force in scene.forces:
        force.bind(scene.model, data)
    return exciter_axis(scene, scene.model, data)
