"""A hardening (cubic) spring F = -k3 x^3 along an actuator, x the change of its length from qpos0.

With a linear joint or tendon spring beside it this makes a Duffing oscillator, the reference
system for sweeps of nonlinear machines (seed 000 eq. II.103-II.104).
"""

from __future__ import annotations

import mujoco

from vibro.core.force_model import ForceModel
from vibro.core.params import Param


class CubicSpring(ForceModel):
    PARAMS = (
        Param("actuator", "-", "actuator along which the spring acts", text=True),
        Param("stiffness_n_m3", "N/m^3", "cubic stiffness k3 (negative: softening)"),
    )
    SIGNALS = (("force_n", "N"),)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        rest = mujoco.MjData(model)
        mujoco.mj_forward(model, rest)
        self.length0 = float(rest.actuator_length[self.aid])
        self.k3 = float(self.p["stiffness_n_m3"])
        self._length, self._ctrl = data.actuator_length, data.ctrl
        self.force = 0.0

    def apply(self, data: mujoco.MjData) -> None:
        x = self._length[self.aid] - self.length0
        self.force = -self.k3 * x * x * x
        self._ctrl[self.aid] = self.force

    def sample(self) -> tuple[float, ...]:
        return (self.force,)
