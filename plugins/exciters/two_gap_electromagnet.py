"""Exciter with frequency separation of operating vibrations: a middle core between two
U-cores, flux through gap A (delta - x) or gap B (delta + x), seed 000 Part III section 4.

Ref: seed 000 eq. III.8 and Fig. III.3. The printed equations are garbled; three readings:

``switching`` (eq. III.8 as printed): one flux Phi, W dPhi/dt = U - r R(g) Phi / W with the
    reluctance of the gap that attracts, F = +-Phi^2 / (2 mu0 S) ("+" from side A, "-" from B);
    each flux pulse (Phi rising from zero) closes through the smaller gap at its start.
``parallel``: the middle core's flux splits between both gaps as between parallel reluctances,
    Phi_A = Phi g_B / (g_A + g_B), Phi_B = Phi g_A / (g_A + g_B), the coil sees their parallel
    reluctance, and the net pull is (Phi_A^2 - Phi_B^2) / (2 mu0 S) towards A.
``relay``: the flux closes through the smaller of the two gaps at every instant, so the circuit's
    gap is delta - |x| and the "+-" of III.8 is sign(x): F = sign(x) Phi^2 / (2 mu0 S). Fed by a
    voltage, the flux hardly depends on the gap, so the pull is a relay of the pulse train: its
    mean acts as a negative stiffness that falls with the amplitude (the soft characteristic of
    section 4) and its ripple feeds the half-frequency motion.

All three: W dPhi/dt = U - r R(g) Phi / W with R(g) = g / (mu0 S); the diode keeps Phi >= 0
(sign Phi of III.8). The supply's phase is a state: U = U0 sin(w t + phase), with the phase
set anew whenever the frequency changes in a run (a sweep with continuation) so that the angle
goes on from where it was, and on a run-up (a frequency converter's soft start, w rising
linearly from w_a over T) the angle is the integral of w, w_a s + (w - w_a) s^2 / (2 T). The
voltage stays continuous through every change.

x is the armature's displacement from its reference position along the actuator (towards
side A); at rest the gaps are delta -+ offset (the "initial structural difference").
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.plugins.exciters.electromagnet import MU0, count_impact
from vibro.core.params import Param
from vibro.errors import SceneError


class TwoGapElectromagnet(ForceModel):
    PARAMS = (
        Param("model", "-", "switching (eq. III.8 as printed) | parallel (flux split) | relay (the smaller gap, "
              "instant by instant)", "switching", choices=("switching", "parallel", "relay")),
        Param("supply", "-", "halfwave (diode 8 of Fig. III.3) | ac (no diode)", "halfwave", choices=("halfwave", "ac")),
        Param("voltage_v", "V", "RMS supply voltage", minimum=0.0),
        Param("frequency_hz", "Hz", "supply frequency", 50.0, minimum=0.0, exclusive=True),
        Param("phase_deg", "deg", "supply phase at t = 0", 0.0),
        Param("run_up_from_hz", "Hz", "a run-up: the supply starts at this frequency and rises linearly to "
              "frequency_hz over run_up_s", 0.0, minimum=0.0),
        Param("run_up_s", "s", "duration of the run-up from run_up_from_hz (0: no run-up)", 0.0, minimum=0.0),
        Param("turns", "-", "coil turns W", minimum=0.0, exclusive=True),
        Param("resistance_ohm", "ohm", "coil resistance r", minimum=0.0, exclusive=True),
        Param("gap_m", "m", "each gap delta with the armature centred", minimum=0.0, exclusive=True),
        Param("offset_m", "m", "armature off centre towards A at rest (gaps delta - offset, delta + offset)", 1e-4),
        Param("pole_area_m2", "m^2", "pole area S", minimum=0.0, exclusive=True),
        Param("actuator", "-", "actuator between armature (site) and middle core (refsite)", "magnet", text=True),
    )
    SIGNALS = (("gap_m", "m"), ("flux_wb", "Wb"), ("current_a", "A"), ("force_n", "N"), ("supply_voltage_v", "V"))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        p = self.p
        self.aid = self.actuator_id(model, p["actuator"])
        rest = mujoco.MjData(model)
        mujoco.mj_forward(model, rest)
        self.length0 = float(rest.actuator_length[self.aid])
        self.dt = float(model.opt.timestep)
        self.omega = 2.0 * math.pi * p["frequency_hz"]
        self.phase = math.radians(p["phase_deg"])
        self.amplitude = math.sqrt(2.0) * p["voltage_v"]
        self.diode = p["supply"] == "halfwave"
        self.per_gap = 1.0 / (MU0 * p["pole_area_m2"])           # R = g / (mu0 S) [A/Wb per m]
        self.pull = 1.0 / (2.0 * MU0 * p["pole_area_m2"])        # F = Phi^2 / (2 mu0 S) [N/Wb^2]
        self._switching = p["model"] == "switching"
        self._relay = p["model"] == "relay"
        self._delta, self._offset, self._turns, self._r = p["gap_m"], p["offset_m"], p["turns"], p["resistance_ohm"]
        self._length, self._velocity, self._ctrl = data.actuator_length, data.actuator_velocity, data.ctrl
        if p["run_up_s"] > 0 and p["run_up_from_hz"] == 0:
            raise SceneError(f"{self.source}: magnet {self.name!r}: a run-up over run_up_s = {p['run_up_s']:g} s needs "
                             f"the frequency it starts from, run_up_from_hz (given 0 Hz)")
        self._run_up = p["run_up_s"] > 0
        self._omega_from = 2.0 * math.pi * p["run_up_from_hz"]

    def reset(self, data: mujoco.MjData) -> None:
        self.flux, self.side, self.force, self.current, self.voltage = 0.0, 1.0, 0.0, 0.0, 0.0
        self.gap = self._delta - self._offset
        self.smaller_gap_min = self.gap
        self.impacts, self._armed = 0, True   # closings of the smaller gap (a pole struck), once each
        self._last_sign = 1.0
        self.start_s = float(data.time)                    # switch-on, where a run-up starts
        self.phase = math.radians(self.p["phase_deg"])
        if self._run_up:   # the phase after the run-up, continuing the angle at its end
            end = self.start_s + self.p["run_up_s"]
            self.phase = self._run_up_angle(self.p["run_up_s"]) - self.omega * end

    def retune(self, model: mujoco.MjModel, data: mujoco.MjData, params: dict) -> None:
        """New parameters mid-run; the supply's angle goes on from where it is (a retune ends a
        run-up: the new frequency holds from now)."""
        angle = self.supply_angle(data.time)
        super().retune(model, data, params)
        self._run_up = False
        self.phase = angle - self.omega * data.time

    def supply_angle(self, t: float) -> float:
        """The supply's angle at time t [rad]: w t + phase, or its integral on the run-up."""
        since = t - self.start_s
        if self._run_up and since < self.p["run_up_s"]:
            return self._run_up_angle(since)
        return self.omega * t + self.phase

    def _run_up_angle(self, since: float) -> float:
        """The angle `since` seconds into the run-up: w_a t0 + phase + w_a s + (w - w_a) s^2 / (2 T)."""
        start = math.radians(self.p["phase_deg"]) + self._omega_from * self.start_s
        rise = (self.omega - self._omega_from) / (2.0 * self.p["run_up_s"])
        return start + self._omega_from * since + rise * since * since

    def _gaps(self, x: float) -> tuple[float, float]:
        shift = x + self._offset
        return max(self._delta - shift, 0.0), max(self._delta + shift, 0.0)

    def _reluctance(self, x: float) -> float:
        gap_a, gap_b = self._gaps(x)
        if self._relay:
            return self.per_gap * min(gap_a, gap_b)
        if self._switching:
            return self.per_gap * (gap_a if self.side > 0 else gap_b)
        return self.per_gap * gap_a * gap_b / max(gap_a + gap_b, 1e-12)

    def _net_pull(self, flux: float, x: float) -> float:
        if self._relay:   # towards the smaller gap: A (+) when the armature is on A's side
            return (1.0 if x + self._offset >= 0.0 else -1.0) * self.pull * flux * flux
        if self._switching:
            return self.side * self.pull * flux * flux
        gap_a, gap_b = self._gaps(x)
        total = max(gap_a + gap_b, 1e-12)
        return self.pull * flux * flux * (gap_b * gap_b - gap_a * gap_a) / (total * total)

    def apply(self, data: mujoco.MjData) -> None:
        dt, turns = self.dt, self._turns
        x = float(self._length[self.aid]) - self.length0
        x_mid = x + 0.5 * dt * float(self._velocity[self.aid])
        if self.flux == 0.0 or (not self.diode and self.flux * self._last_sign <= 0.0):
            self.side = 1.0 if x + self._offset >= 0.0 else -1.0  # a new pulse: the smaller gap
        gap_a, gap_b = self._gaps(x)
        self.gap = gap_a
        self._count_impact(min(gap_a, gap_b))
        self.voltage = self.amplitude * math.sin(self.supply_angle(data.time))
        u_mid = self.amplitude * math.sin(self.supply_angle(data.time + 0.5 * dt))
        r_mid = self._reluctance(x_mid)
        a = 0.5 * dt * self._r * r_mid / (turns * turns)
        flux, flux_next = self.flux, (self.flux * (1.0 - a) + dt * u_mid / turns) / (1.0 + a)
        if self.diode and flux_next < 0.0:
            flux_next = 0.0  # the diode blocks (eq. III.8: sign Phi)
        self.current = self._reluctance(x) * flux / turns
        flux_mid = 0.5 * (flux + flux_next)
        self.force = self._net_pull(flux_mid, x_mid)
        self._ctrl[self.aid] = self.force
        self._last_sign = 1.0 if flux >= 0.0 else -1.0
        self.flux = flux_next

    def _count_impact(self, smaller: float) -> None:
        """An impact when the smaller gap closes (either pole struck), as the single-gap magnet's."""
        self.smaller_gap_min = min(self.smaller_gap_min, smaller)
        count_impact(self, smaller)

    def sample(self) -> tuple[float, ...]:
        return (self.gap, self.flux, self.current, self.force, self.voltage)

    def summary(self) -> dict:
        """Pole strikes on either side and the smaller gap's least value (``gap_min_mm`` is gap A's)."""
        return {"impacts": self.impacts, "smaller_gap_min_mm": self.smaller_gap_min * 1e3}
