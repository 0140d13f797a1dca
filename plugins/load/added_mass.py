"""A lumped load put on a body at a given time: the feeder's load changing in the middle of a run.

At ``at_s`` the body's mass grows by ``mass_kg`` and its inertia about its centre of mass in
proportion (the load spread like the body itself), so its centre of mass stays where it is.
The weight comes with the mass (gravity acts on MuJoCo's body mass). ``load_change_s`` tells a
controller when its load changed.
"""

from __future__ import annotations

import mujoco

from vibro.core.params import Param
from vibro.errors import SceneError
from vibro.core.force_model import ForceModel


class AddedMass(ForceModel):
    PARAMS = (
        Param("body", "-", "the body that takes the load", "trough", text=True),
        Param("mass_kg", "kg", "the lumped mass put on it", minimum=0.0),
        Param("at_s", "s", "when it is put on", 0.0, minimum=0.0),
    )
    SIGNALS = (("added_mass_kg", "kg"),)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, self.p["body"])
        if body < 0:
            raise SceneError(f"{self.source}: added mass {self.name!r}: no body named {self.p['body']!r}")
        if getattr(self, "_model", None) is not model or getattr(self, "_body", None) != body:
            self._base = (float(model.body_mass[body]), model.body_inertia[body].copy())
        self._model, self._body, self.dt = model, body, float(model.opt.timestep)
        self.load_change_s = float(self.p["at_s"])

    def reset(self, data: mujoco.MjData) -> None:
        self.added = 0.0
        self._write()

    def apply(self, data: mujoco.MjData) -> None:
        if not self.added and data.time >= self.p["at_s"] - 0.5 * self.dt:
            self.added = float(self.p["mass_kg"])
            self._write()

    def _write(self) -> None:
        mass, inertia = self._base
        self._model.body_mass[self._body] = mass + self.added
        self._model.body_inertia[self._body] = inertia * ((mass + self.added) / mass if mass > 0 else 1.0)

    def set_state(self, state: dict) -> None:
        super().set_state(state)
        self._write()

    def sample(self) -> tuple[float, ...]:
        return (self.added,)

    def summary(self) -> dict:
        return {"added_mass_kg": self.added, "body_mass_kg": float(self._model.body_mass[self._body]),
                "load_change_s": self.load_change_s}

    def get_state(self) -> dict:
        return {"added": self.added}

