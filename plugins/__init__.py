"""Force models plugged into vibro's step loop (installed as ``vibro.plugins``).

One model per module, registered by name, grouped by what it is:

- ``exciters``  -- what drives the machine: electromagnets (single gap, two gaps, current-driven,
  regulating), the magnetic core, prescribed and impact forces, design errors of the force line;
- ``elastic``   -- the elastic system: 6x6 bushings, cubic springs, torsion-bar frames, springs
  turned against the force, elastic and counterweighted trough bottoms;
- ``drives``    -- motors and prescribed motions: induction motors, servo-held rotors, the
  kinematic trough drive;
- ``load``      -- the bulk material and its trough: particles, their contact law, open troughs;
- ``human``     -- the operator: hand-arm chains holding a tool;
- ``control``   -- controllers that drive an exciter from sensors: resonance tracking and
  amplitude regulation.
"""

import importlib

# The built-in models register themselves when their modules are imported; that happens on
# first use of the registry (PEP 562), so that `import vibro.plugins.load.dem` alone (the
# particle engine's entry point, run by `import mujoco`) stays light.
BUILTIN = (
    "control.feeder_controller",
    "drives.induction_motor", "drives.kinematic_drive", "drives.prescribed_rotor",
    "elastic.bushing", "elastic.counterweighted_plates", "elastic.cubic_spring", "elastic.elastic_axis",
    "elastic.elastic_bottom", "elastic.torsion_frames",
    "exciters.current_magnet", "exciters.design_errors", "exciters.electromagnet", "exciters.harmonic_force",
    "exciters.impact_forcing", "exciters.regulating_magnet", "exciters.two_gap_electromagnet",
    "human.hand_arm",
    "load.added_mass", "load.bulk_load", "load.open_trough",
)

__all__ = ["ForceModel", "Param", "REGISTRY", "lookup", "register"]


def __getattr__(name: str):
    if name == "ForceModel":
        from vibro.plugins.base import ForceModel
        return ForceModel
    if name == "Param":
        from vibro.core.params import Param
        return Param
    if name in ("REGISTRY", "lookup", "register"):
        from vibro.plugins import registry
        if name != "register":
            for module in BUILTIN:
                importlib.import_module(f"vibro.plugins.{module}")
        return getattr(registry, name)
    raise AttributeError(f"module 'vibro.plugins' has no attribute {name!r}")
