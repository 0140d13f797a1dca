"""Force models plugged into vibro's step loop (installed as ``vibro.plugins``).

One model per module, registered by name, grouped by what it is:

- ``exciters``  -- what drives the machine: electromagnets (single gap, two gaps, current-driven,
  regulating), the magnetic core, prescribed and impact forces, design errors of the force line;
- ``elastic``   -- the elastic system: 6x6 bushings, cubic springs, torsion-bar frames, springs
  turned against the force, elastic and counterweighted trough bottoms;
- ``drives``    -- motors and prescribed motions: induction motors, servo-held rotors, the
  kinematic trough drive;
- ``load``      -- the bulk material and its trough: particles, their contact law, open troughs;
- ``human``     -- the operator: hand-arm chains holding a tool.
"""

from vibro.plugins.base import ForceModel
from vibro.plugins.registry import REGISTRY, lookup, register

# Built-in models register themselves on import.
from vibro.plugins.drives import induction_motor, kinematic_drive, prescribed_rotor  # noqa: E402,F401
from vibro.plugins.elastic import (  # noqa: E402,F401
    bushing, counterweighted_plates, cubic_spring, elastic_axis, elastic_bottom, torsion_frames,
)
from vibro.plugins.exciters import (  # noqa: E402,F401
    current_magnet, design_errors, electromagnet, harmonic_force, impact_forcing, regulating_magnet,
    two_gap_electromagnet,
)
from vibro.plugins.human import hand_arm  # noqa: E402,F401
from vibro.plugins.load import bulk_load, open_trough  # noqa: E402,F401

__all__ = ["ForceModel", "REGISTRY", "lookup", "register"]
