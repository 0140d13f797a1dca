"""The exciting magnet read as current-driven (seed 000 Part III §7, eq. III.23-III.24, inductance form).

Part III writes the pull as F1 = L01 delta i1^2 / (2 (delta - x)^2) with L1 = L01 / (1 - x / delta)
and gives the machine's "maximum tractive force" F1 rather than a consistent winding (the printed
U1 = 380 V, r1 = 0.45 ohm, L01 = 0.09 H drive the flux, not the current, and give 3.4 times that
force: docs/validation/half_kilowatt_machine.md). This reading takes the current as given, a rectified sine whose peak
makes the pull at rest (x = 0) equal ``peak_force_n``:

    i1(t) = I max(sin w t, 0) (halfwave), I |sin w t| (fullwave), I sin w t (ac);
    I = sqrt(2 delta F1 / L01),

so the pull grows as the gap closes (F1 ~ 1 / (delta - x)^2 at a given current): a negative
magnetic stiffness and a parametric drive, which the voltage-driven winding (electromagnet)
lacks; the pull stops growing where the iron saturates (poles B_s^2 S / (2 mu0), 24.4 kN for
1.6 T on 2 x 120 cm^2). The force goes through the actuator (site = armature, refsite = stator, negative =
attraction), x = length at rest - length. ``start_impulse_n_s``: a knock along the gap in the
first step (the seed's machines need a disturbance to enter a subharmonic mode).
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.plugins.exciters.electromagnet import MU0, count_impact, inductance_force
from vibro.errors import SceneError
from vibro.core.params import Param


class CurrentMagnet(ForceModel):
    PARAMS = (
        Param("supply", "-", "current waveform: halfwave (diode) | fullwave | ac", "halfwave",
              choices=("halfwave", "fullwave", "ac")),
        Param("peak_force_n", "N", "F1: the pull at rest at the current's peak", minimum=0.0),
        Param("frequency_hz", "Hz", "supply frequency", 50.0, minimum=0.0, exclusive=True),
        Param("inductance_h", "H", "L01, the winding's inductance with the lifter at rest", 0.09, minimum=0.0,
              exclusive=True),
        Param("gap_m", "m", "delta, the air gap at rest", 0.004, minimum=0.0, exclusive=True),
        Param("saturation_t", "T", "flux density at which the iron saturates: the pull stays below "
              "poles B_s^2 S / (2 mu0)", 1.6, minimum=0.0, exclusive=True),
        Param("pole_area_m2", "m^2", "area S of one pole face (for the saturated pull)", 0.012, minimum=0.0, exclusive=True),
        Param("poles", "-", "pole faces in series", 2.0, minimum=1.0),
        Param("start_impulse_n_s", "N s", "impulse along the gap in the first step (> 0 closes it)", 0.0),
        Param("actuator", "-", "actuator (site = armature, refsite = stator)", "magnet", text=True),
    )
    SIGNALS = (("gap_m", "m"), ("current_a", "A"), ("force_n", "N"))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        if model.actuator_trntype[self.aid] != mujoco.mjtTrn.mjTRN_SITE or model.actuator_trnid[self.aid, 1] < 0:
            raise SceneError(f"{self.source}: <actuator name=\"{self.p['actuator']}\">: the magnet needs a site "
                             "transmission with a refsite (stator)")
        p = self.p
        self.dt = float(model.opt.timestep)
        self.omega = 2.0 * math.pi * p["frequency_hz"]
        self.peak_current_a = math.sqrt(2.0 * p["gap_m"] * p["peak_force_n"] / p["inductance_h"])
        self.saturated_force_n = p["poles"] * p["saturation_t"] ** 2 * p["pole_area_m2"] / (2.0 * MU0)
        self._length, self._ctrl = data.actuator_length, data.ctrl

    def reset(self, data: mujoco.MjData) -> None:
        self.length0 = float(self._length[self.aid])
        self.current = self.force = 0.0
        self.gap = self.p["gap_m"]
        self.impacts, self._armed = 0, True
        self._first = True

    def current_at(self, t: float) -> float:
        """i1(t) [A] for the supply's waveform."""
        s = math.sin(self.omega * t)
        shape = self.p["supply"]
        return self.peak_current_a * (max(s, 0.0) if shape == "halfwave" else abs(s) if shape == "fullwave" else s)

    def apply(self, data: mujoco.MjData) -> None:
        p = self.p
        self.gap = p["gap_m"] - (self.length0 - float(self._length[self.aid]))
        count_impact(self, self.gap)
        self.current = self.current_at(data.time + 0.5 * self.dt)
        closing = min(p["gap_m"] - self.gap, p["gap_m"] - 1e-6)
        self.force = min(inductance_force(self.current, p["inductance_h"], p["gap_m"], closing),   # III.23
                         self.saturated_force_n)
        self._ctrl[self.aid] = -self.force
        if self._first:
            self._ctrl[self.aid] -= p["start_impulse_n_s"] / self.dt
            self._first = False

    def sample(self) -> tuple[float, ...]:
        return (self.gap, self.current, self.force)

    def summary(self) -> dict:
        return {"impacts": self.impacts, "peak_current_a": self.peak_current_a,
                "saturated_force_n": self.saturated_force_n}
