"""Amplitude control by a constant force component (seed 000 Part III §7, Fig. III.10, eq. III.23-III.28).

A regulating magnet between the same two masses as the exciting one pulls the other way: its
lifter is joined to the exciting magnet's, so its gap delta + x opens as the exciting gap
delta - x closes. Its winding W2 is fed with rectified voltage through a rheostat R1, so its
force F2 is (nearly) constant and F = F1 - F2 acts on the masses (III.23, III.26). Two readings:

- ``mode = force``: F2 = ``force_n``, constant, as the section's tables give it (Table III.2);
- ``mode = circuit``: the winding's circuit as printed, d/dt(L2 i2) + (r2 + R1) i2 = U2 |sin w t|
  (III.25, III.28) with L2 = L02 / (1 + x / delta) and F2 = L02 delta i2^2 / (2 (delta + x)^2),
  i.e. the flux linkage psi2 = L2 i2 as the state, integrated with the trapezoidal rule.

The force goes through its own actuator (site = armature, refsite = stator, like the exciting
magnet's), whose length gives x = length at rest - length.
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.plugins.exciters.electromagnet import inductance_force
from vibro.errors import SceneError
from vibro.core.params import Param


class RegulatingMagnet(ForceModel):
    PARAMS = (
        Param("mode", "-", "force: F2 = force_n constant | circuit: the winding W2 through the rheostat (III.25)",
              "force", choices=("force", "circuit")),
        Param("force_n", "N", "F2 in mode = force", 0.0, minimum=0.0),
        Param("voltage_v", "V", "amplitude U2 of the rectified supply |U2 sin w t| (mode = circuit)", 24.0, minimum=0.0),
        Param("frequency_hz", "Hz", "supply frequency", 50.0, minimum=0.0, exclusive=True),
        Param("inductance_h", "H", "L02, the winding's inductance with the lifter at rest", 0.09, minimum=0.0,
              exclusive=True),
        Param("resistance_ohm", "ohm", "r2, the winding's resistance", 0.45, minimum=0.0),
        Param("rheostat_ohm", "ohm", "R1, the rheostat in the winding's circuit", 6.0, minimum=0.0),
        Param("gap_m", "m", "delta, the regulating magnet's gap at rest", 0.004, minimum=0.0, exclusive=True),
        Param("actuator", "-", "actuator (site = armature, refsite = stator) carrying F2", "regulator", text=True),
    )
    SIGNALS = (("force_n", "N"), ("current_a", "A"))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        if model.actuator_trntype[self.aid] != mujoco.mjtTrn.mjTRN_SITE or model.actuator_trnid[self.aid, 1] < 0:
            raise SceneError(f"{self.source}: <actuator name=\"{self.p['actuator']}\">: the regulating magnet "
                             "needs a site transmission with a refsite (stator)")
        if self.p["mode"] == "circuit" and self.p["resistance_ohm"] + self.p["rheostat_ohm"] <= 0.0:
            raise SceneError(f"{self.source}: {self.name!r}: resistance_ohm + rheostat_ohm must be > 0 in mode = circuit")
        self.dt = float(model.opt.timestep)
        self.omega = 2.0 * math.pi * self.p["frequency_hz"]
        self._length, self._ctrl = data.actuator_length, data.ctrl

    def reset(self, data: mujoco.MjData) -> None:
        self.length0 = float(self._length[self.aid])     # the scene starts at rest (mj_forward done)
        self.linkage = 0.0                                # psi2 = L2 i2 [Wb]
        self.current = 0.0
        self.force = 0.0

    def _inductance(self, x: float) -> float:
        """L2 = L02 / (1 + x / delta) (Part III §7)."""
        return self.p["inductance_h"] / (1.0 + x / self.p["gap_m"])

    def apply(self, data: mujoco.MjData) -> None:
        if self.p["mode"] == "force":
            self.force = self.p["force_n"]
        else:
            p, dt = self.p, self.dt
            x = self.length0 - float(self._length[self.aid])          # the exciting gap's closing
            r = p["resistance_ohm"] + p["rheostat_ohm"]
            u_mid = p["voltage_v"] * abs(math.sin(self.omega * (data.time + 0.5 * dt)))
            # trapezoidal step of d psi2/dt = U2 |sin w t| - r psi2 / L2(x)   (III.25, III.28)
            a = 0.5 * dt * r / self._inductance(x)
            self.linkage = (self.linkage * (1.0 - a) + dt * u_mid) / (1.0 + a)
            self.current = self.linkage / self._inductance(x)
            self.force = inductance_force(self.current, p["inductance_h"], p["gap_m"], -x)   # its gap delta + x
        self._ctrl[self.aid] = self.force            # pushes the masses apart: against F1

    def sample(self) -> tuple[float, ...]:
        return (self.force, self.current)

    def summary(self) -> dict:
        return {"regulating_force_n": float(self.force), "regulating_current_a": float(self.current)}
