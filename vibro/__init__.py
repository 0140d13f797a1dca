"""vibro: simulation of vibratory conveying machines on MuJoCo.

The library computes; the caller owns the loop when it wants to::

    from vibro import load, Simulation, summarize
    scene = load("scenes/em_feeder_50hz.xml", ["magnet.voltage_v=200"])
    sim = Simulation(scene)
    record = sim.run(2.0)
"""

import importlib

# Names resolved on first use (PEP 562), so that importing one submodule -- as `import mujoco`
# does for the particle engine's entry point -- does not load the whole package.
_EXPORTS = {
    "DivergenceError": "vibro.errors", "SceneError": "vibro.errors", "VibroError": "vibro.errors",
    "Scene": "vibro.core.scene", "load": "vibro.core.scene",
    "Record": "vibro.core.simulation", "Simulation": "vibro.core.simulation",
    "summarize": "vibro.analysis.summary",
}

__all__ = sorted(_EXPORTS)
__version__ = "0.1.0"


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'vibro' has no attribute {name!r}")
