"""A prescribed harmonic force F(t) = offset + amplitude sin(2 pi f t + phase) on an actuator.

The reference exciter for linear checks (forced response of a two-mass system)
and the smallest example of a force model. Like the electromagnet's, a positive
force pulls the armature towards the stator (closes the gap): ``ctrl = -F``.
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.core.params import Param


class HarmonicForce(ForceModel):
    PARAMS = (
        Param("amplitude_n", "N", "force amplitude", minimum=0.0),
        Param("frequency_hz", "Hz", "force frequency", minimum=0.0, exclusive=True),
        Param("phase_deg", "deg", "phase at t = 0", 0.0),
        Param("offset_n", "N", "constant force component", 0.0),
        Param("actuator", "-", "actuator that carries the force", "magnet", text=True),
    )
    SIGNALS = (("gap_m", "m"), ("force_n", "N"))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        self.omega = 2.0 * math.pi * self.p["frequency_hz"]
        self.phase = math.radians(self.p["phase_deg"])
        self._ctrl = data.ctrl
        self._length = data.actuator_length
        self.force = 0.0

    def apply(self, data: mujoco.MjData) -> None:
        p = self.p
        self.force = p["offset_n"] + p["amplitude_n"] * math.sin(self.omega * data.time + self.phase)
        self._ctrl[self.aid] = -self.force

    def retune(self, model: mujoco.MjModel, data: mujoco.MjData, params: dict) -> None:
        """New parameters mid-run; the supply (forcing) phase w t + phase stays continuous."""
        angle = self.omega * data.time + self.phase
        super().retune(model, data, params)
        self.phase = angle - self.omega * data.time

    def sample(self) -> tuple[float, ...]:
        return (self._length[self.aid], self.force)
