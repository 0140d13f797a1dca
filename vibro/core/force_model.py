"""The one protocol every force model follows.

A force model is one module in ``plugins/`` (or a user's own file) holding a
subclass of :class:`ForceModel` registered by name. The step loop owns time:

1. ``configure(spec)`` -- optional edits of the scene before it is compiled.
2. ``bind(model, data)`` -- resolve names to ids once; then ``link(scene)`` -- optional: find
   the other force models this one works with (a controller's exciter).
3. ``reset(data)`` -- set the model's own state (flux, currents) to its initial value.
4. ``apply(data)`` -- once per step, between ``mj_step1`` and ``mj_step2``:
   ``data.time`` is the current time and positions/velocities are current.
   Write the model's actuator ``ctrl`` (visible in ``actuator_force``) or *add*
   into ``qfrc_applied``/``xfrc_applied``: a model that does sets
   ``ADDS_APPLIED_FORCES = True`` and the loop then clears those arrays each step.
   Contact forces of this step are not solved yet (``efc_force`` is stale here).
5. ``observe(data)`` -- optional, after ``mj_step2``: contacts and their solved forces
   (``efc_force``) belong together. A model that defines it sets ``OBSERVES = True``.
6. ``sample()`` -- the current values of ``SIGNALS``, a tuple in that order.
7. ``summary()`` -- figures of the whole run (e.g. impacts) for the JSON summary.
8. ``report(rec, seg, dt, frequency_hz, frame_normal)`` -- optional: figures of the part's own
   motion from the record (steps ``seg``, at the exciter's frequency; ``frame_normal`` the
   kinematic frame's normal displacement or None), entered in the summary under the model's name.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from vibro.errors import SceneError
from vibro.core.params import Param


class ForceModel:
    """Base class of force models. ``PARAMS`` and ``SIGNALS`` are declared per model."""

    PARAMS: tuple[Param, ...] = ()
    #: True if ``apply`` adds into ``qfrc_applied``/``xfrc_applied`` (the loop zeroes them first).
    ADDS_APPLIED_FORCES = False
    #: True for elements whose force depends on the state only (springs, bushings): such a model
    #: provides ``generalized_force(model, data) -> (nv,)`` and enters ``vibro modes``.
    PASSIVE = False
    #: True for models that place bodies and set the initial state (a bulk load): they are
    #: configured after the others and reset after them, keeping the state those set.
    SETS_INITIAL_STATE = False
    #: True if the model defines :meth:`observe` (called after each ``mj_step2``).
    OBSERVES = False
    #: (name, unit) of each value returned by :meth:`sample`.
    SIGNALS: tuple[tuple[str, str], ...] = ()
    #: Names of the parameters the command line set (``--set name.param=...``), as opposed to the
    #: scene file or the defaults; the scene loader fills it before ``configure``.
    assigned: frozenset[str] = frozenset()
    #: The first of the bodies the model added to the scene (particles), None if it adds none: the
    #: step loop's 3D frames stop before it (such a model records its bodies itself).
    first_body: int | None = None

    def __init__(self, name: str, params: dict, source: str = "<scene>"):
        self.name = name
        self.p = params
        self.source = source

    def configure(self, spec: mujoco.MjSpec) -> None:
        """Edit the scene before compilation (default: nothing)."""

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        raise NotImplementedError

    def link(self, scene) -> None:
        """After every model of the scene is bound: find the models this one works with
        (``scene.force(name)``); default: none."""

    def reset(self, data: mujoco.MjData) -> None:
        """Reset internal state (default: stateless)."""

    def apply(self, data: mujoco.MjData) -> None:
        raise NotImplementedError

    def observe(self, data: mujoco.MjData) -> None:
        """Read the step's contacts and solved constraint forces (models with ``OBSERVES``)."""

    def sample(self) -> tuple[float, ...]:
        return ()

    def summary(self) -> dict:
        """Figures of the whole run for the JSON summary (default: none)."""
        return {}

    def get_state(self) -> dict:
        """The model's own state for a checkpoint (``vibro run --checkpoint``): a copy of its
        attributes that hold values -- numbers, text, arrays that own their memory, containers
        and random generators of those -- and not MuJoCo's objects, views into them, or other
        objects (bound again by ``bind``). A model whose state lives elsewhere overrides it."""
        return {key: copy.deepcopy(value) for key, value in vars(self).items() if _is_value(value)}

    def set_state(self, state: dict) -> None:
        """Take back what :meth:`get_state` gave, after ``bind``: arrays in place (other
        attributes may be views of them), everything else as a copy."""
        for key, value in state.items():
            current = getattr(self, key, None)
            if (isinstance(current, np.ndarray) and isinstance(value, np.ndarray) and current.base is None
                    and current.shape == value.shape and current.dtype == value.dtype):
                current[...] = value
            else:
                setattr(self, key, copy.deepcopy(value))

    def retune(self, model: mujoco.MjModel, data: mujoco.MjData, params: dict) -> None:
        """Take new parameter values in the middle of a run, keeping the model's state (flux,
        currents) -- a sweep with continuation does this from point to point. Default: bind again."""
        self.p = params
        self.bind(model, data)

    def actuator_id(self, model: mujoco.MjModel, name: str) -> int:
        """Id of actuator ``name``, or an error listing the actuators that exist."""
        index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if index < 0:
            known = _names(model, mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu)
            raise SceneError(
                f"{self.source}: {type(self).__name__} {self.name!r}: no <actuator> named {name!r}; "
                f"actuators: {', '.join(known) or 'none'}"
            )
        return index


def _is_value(value) -> bool:
    """A value a checkpoint keeps: plain data, not a MuJoCo object or a view into one."""
    if value is None or isinstance(value, (bool, int, float, complex, str, bytes, np.generic)):
        return True
    if isinstance(value, np.ndarray):
        return value.base is None
    if isinstance(value, (list, tuple, set, frozenset)):
        return all(_is_value(item) for item in value)
    if isinstance(value, dict):
        return all(_is_value(k) and _is_value(v) for k, v in value.items())
    if type(value).__name__ == "deque":
        return all(_is_value(item) for item in value)
    return isinstance(value, np.random.Generator)


def _names(model: mujoco.MjModel, kind: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, kind, i) or "" for i in range(count)]
