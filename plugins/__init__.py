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

Each is registered by one line in pyproject.toml (entry points ``vibro.force_models``) and
loaded when a scene names it, so ``import vibro.plugins.load.dem`` alone (the particle engine's
entry point, run by ``import mujoco``) stays light. What a model needs from vibro it takes from
the core: the base class, parameters, the registry (named here for a user's own model, on
first use: PEP 562).
"""

import importlib

_FROM_CORE = {"ForceModel": "vibro.core.force_model", "Param": "vibro.core.params", "lookup": "vibro.core.registry",
              "register": "vibro.core.registry", "registered": "vibro.core.registry"}
__all__ = list(_FROM_CORE)


def __getattr__(name: str):
    if name in _FROM_CORE:
        return getattr(importlib.import_module(_FROM_CORE[name]), name)
    raise AttributeError(f"module 'vibro.plugins' has no attribute {name!r}")
