"""Force models plugged into vibro's step loop: one model per module, registered by name."""

from plugins.base import ForceModel
from plugins.registry import REGISTRY, lookup, register

# Built-in models register themselves on import.
from plugins import (  # noqa: E402,F401
    bulk_load, bushing, counterweighted_plates, cubic_spring, current_magnet, design_errors, elastic_axis, elastic_bottom, electromagnet, hand_arm,
    harmonic_force, impact_forcing, induction_motor, kinematic_drive, open_trough, prescribed_rotor,
    regulating_magnet, torsion_frames, two_gap_electromagnet,
)

__all__ = ["ForceModel", "REGISTRY", "lookup", "register"]
