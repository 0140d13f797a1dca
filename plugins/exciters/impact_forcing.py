"""The exciting force of a percussive tool: a harmonic force plus the impact mechanism's pulses.

    F(t) = F_a sin(2 pi f t) + F_p  while (t - t_p) mod T_p < fill T_p  (t >= t_p), else 0

seed 002 section 5: "a sinusoidal signal with an amplitude of 90 N and a frequency of 23.3 Hz"
(1400 rpm, the spindle's speed) and "impulses with an amplitude of 270 ..., duration of 0.01 s
and 1 % signal fill time". We read the pulses as a rectangular pulse train with the settings of
a pulse generator: amplitude 270 N, period 0.01 s (100 pulses per second, near the tool's
5600 impacts per minute = 93.3 Hz), each pulse 1 % of the period (0.1 ms) long. The force acts
on the actuator's transmission (a site on the spindle: force along the site's z axis at it).
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param


class ImpactForcing(ForceModel):
    PARAMS = (
        Param("amplitude_n", "N", "amplitude of the harmonic force", 90.0, minimum=0.0),
        Param("frequency_hz", "Hz", "frequency of the harmonic force", 23.3, minimum=0.0),
        Param("pulse_amplitude_n", "N", "force during a pulse", 270.0),
        Param("pulse_period_s", "s", "time from one pulse to the next", 0.01, minimum=0.0, exclusive=True),
        Param("pulse_fill", "-", "pulse length as a fraction of the period", 0.01, minimum=0.0),
        Param("pulse_start_s", "s", "time of the first pulse", 0.0, minimum=0.0),
        Param("actuator", "-", "actuator that carries the force", "spindle", text=True),
    )
    SIGNALS = (("force_n", "N"),)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        if self.p["pulse_fill"] > 1.0:
            raise SceneError(f"{self.source}: {self.name!r}: pulse_fill = {self.p['pulse_fill']:g} must be <= 1")
        self.omega = 2.0 * math.pi * self.p["frequency_hz"]
        self.half_step = 0.5 * float(model.opt.timestep)   # steps are counted by their centre
        self._ctrl = data.ctrl
        self.force = 0.0

    def pulse(self, t: float) -> float:
        """The pulse train's force at time t [N]. A step belongs to a pulse when its time, shifted
        by half a step, does: every pulse is round(fill T / dt) steps long whatever the round-off
        in the clock."""
        p = self.p
        since = t - p["pulse_start_s"] + self.half_step
        if since < 0.0:
            return 0.0
        phase = since / p["pulse_period_s"] % 1.0
        return p["pulse_amplitude_n"] if phase < p["pulse_fill"] - 1e-9 else 0.0

    def apply(self, data: mujoco.MjData) -> None:
        self.force = self.p["amplitude_n"] * math.sin(self.omega * data.time) + self.pulse(data.time)
        self._ctrl[self.aid] = self.force

    def sample(self) -> tuple[float, ...]:
        return (self.force,)
