"""The protocol of a bulk load's bed: what the bulk load (parameters, pour, feeds, snapshots,
summary) asks of the engine that moves its particles, and the settings both engines share.

Two beds follow it: :class:`~vibro.plugins.load.mujoco_bed.MujocoBed` (MuJoCo's contacts) and
:class:`~vibro.plugins.load.dem_bed.DemBed` (the native engine ``vibro.dem``). A bed is made with
the bulk load it serves and reads the load's parameters and shared state from it.
"""

from __future__ import annotations

from typing import Protocol

import mujoco
import numpy as np

SETTLED_SPEED = 0.01      # [m/s] settling ends when no particle moves faster
SETTLE_VERSION = 5        # part of the settled-bed cache key: raise it when the settling or the engine's state layout changes
TOUCH_STEPS = 10          # a flight: a gap in contact longer than this many steps ...
FLIGHT_RISE = 0.01        # ... in which the particle rose more than this many radii (a soft contact chatters)
FELL_OFF = 0.05           # [m] below the bottom (or outside the walls): out of the trough
#: particle-steps of a settle that takes about 2 s or more on the 2-core VM (dem 0.15-0.4 us a
#: particle-step, MuJoCo's contacts 12 us): from there it shows a progress bar on a terminal
SETTLE_BAR_WORK = {"dem": 1e7, "mujoco": 2e5}


def settle_bar(engine: str, steps: int, count: int, dt: float):
    """A progress bar for a settle of at most ``steps`` steps of ``count`` particles expected to
    take some seconds, on a terminal; None otherwise."""
    if steps * count < SETTLE_BAR_WORK[engine]:
        return None
    from vibro.core.simulation import progress_bar

    return progress_bar(steps, f"settling {count} particles (at most {steps * dt:.3g} s)")


class Bed(Protocol):
    """The particles of a bulk load in one contact engine."""

    engine: str                 # "mujoco" or "dem", the summary's load_engine
    positions: np.ndarray       # (n, 3) [m] world, a view into the engine's state
    velocities: np.ndarray      # (n, 3) [m/s] world
    mass: np.ndarray            # (n,) [kg]
    first_body: int | None      # the first particle's body id, None where the particles are no bodies
    force_lag_steps: int        # steps by which force_on_trough lags the state it is read with
    threads: int                # threads of a step (the summary's load_threads)

    def configure(self, spec: mujoco.MjSpec, bottom, timestep: float) -> str:
        """Put the bed into the scene (the load's radii, length and width set); the settled
        bed's cache key."""

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Views on the compiled model's state."""

    def settle(self, data: mujoco.MjData) -> None:
        """The poured bed dropped onto the still machine until it rests (cached), at rest."""

    def start(self, x: np.ndarray) -> None:
        """The probes start from the positions ``x`` (trough frame)."""

    def apply(self, data: mujoco.MjData) -> None:
        """One step's probes and feeds (between ``mj_step1`` and ``mj_step2``)."""

    def observe(self, data: mujoco.MjData) -> tuple[float, ...]:
        """The load's signals after the step: velocity, flight particle-steps, force on the
        bottom, mass passed, re-entries."""

    def force_on_trough(self, data: mujoco.MjData) -> np.ndarray:
        """The load's force on the trough now, world axes [N]."""

    def park(self, i: int) -> None:
        """Particle i out of the simulation."""

    def enter(self, i: int, along: float) -> None:
        """Particle i placed anew at ``along`` [m] along the trough: its contacts are new ones."""

    def stop(self, i: int) -> None:
        """Particle i at rest, turning included."""

    def wraps(self) -> int:
        """Re-entries the engine made itself (a periodic boundary)."""
