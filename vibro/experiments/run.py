"""One run of a scene from its initial state to its summary."""

from __future__ import annotations

from vibro.analysis.summary import summarize
from vibro.core.machine import exciter_axis
from vibro.core.scene import Scene
from vibro.core.simulation import Record, Simulation


def simulate(scene: Scene, duration_s: float, watch=None) -> tuple[dict, Record]:
    """Run a loaded scene from its initial state and return (summary, record). ``watch``:
    (steps, function), the function called with the MjData every that many steps."""
    sim = Simulation(scene)
    axis = exciter_axis(scene, sim.model, sim.data)
    record = sim.run(duration_s, watch=watch)
    return summarize(scene, record, axis), record
