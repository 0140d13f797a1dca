"""vibro: simulation of vibratory conveying machines on MuJoCo.

The library computes; the caller owns the loop when it wants to::

    from vibro import load, Simulation, summarize
    scene = load("scenes/em_feeder_50hz.xml", ["magnet.voltage_v=200"])
    sim = Simulation(scene)
    record = sim.run(2.0)
"""

from vibro.errors import DivergenceError, SceneError, VibroError
from vibro.core.scene import Scene, load
from vibro.core.simulation import Record, Simulation
from vibro.analysis.summary import summarize

__all__ = ["DivergenceError", "Record", "Scene", "SceneError", "Simulation", "VibroError", "load", "summarize"]
__version__ = "0.1.0"
