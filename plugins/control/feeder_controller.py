"""Closed-loop control of an electromagnetic feeder: resonance tracking and amplitude regulation.

The controller drives the electromagnet's supply (a frequency converter: frequency and voltage,
the supply's angle continuous) from what a feeder controller measures: an accelerometer on the
trough (a MuJoCo ``<accelerometer>`` sensor) and the magnet's current and pull. Once per supply
period T it takes the fundamentals over that period (at the supply's angle theta),

    A = (2/N) sum a_axis e^{-i theta},  F = (2/N) sum F e^{-i theta},
    X = -A / w^2 (the trough's displacement along the exciter axis),  D = 2 |X|,
    phase = arg F - arg X (the displacement behind the pull: 90 deg at resonance),

and then sets the next period's supply:

- **search** (start-up, a phase-based resonance search): from ``start_frequency_hz`` at
  ``start_voltage_v`` the frequency moves against the phase error, at most ``search_step_hz``
  a period, until the phase has been within ``lock_tolerance_deg`` for three periods;
- **phase-locked loop**: f <- f - K_f (phase - phase_setpoint), K_f = ``frequency_gain_hz_deg``
  (an integrating loop; its gain margin is 1 / (K_f S), S = dphase/df of the plant,
  vibro.experiments.control);
- **amplitude loop**: a PI controller on the relative error e = (D_set - D) / D_set,
  U = U_i + K_p e, U_i <- U_i + K_i e T, within 0..``voltage_max_v``, the integral held while
  the voltage is limited;
- **limits**: the voltage; the coil current (RMS over a period) above ``current_max_a`` scales
  the voltage down in proportion; an air gap below ``gap_min_m`` in a period cuts the voltage by
  ``gap_cut`` at once, before the armature can strike. ``limited`` names what acted.

With ``enabled`` = 0 the controller only measures: the machine on its fixed supply.
"""

from __future__ import annotations

import cmath
import math

import mujoco
import numpy as np

from vibro.core.params import Param
from vibro.errors import SceneError
from vibro.core.force_model import ForceModel

LOCK_PERIODS = 3          # periods within the lock tolerance that end the search
SETTLE_BAND = 0.02        # amplitude within +-2 % of the setpoint counts as settled
AVERAGE_S = 0.5           # the summary's final figures: mean over this last part


class FeederController(ForceModel):
    OBSERVES = True
    PARAMS = (
        Param("exciter", "-", "the electromagnet force model it drives", "magnet", text=True),
        Param("accelerometer", "-", "the trough's <accelerometer> sensor", "trough_accelerometer", text=True),
        Param("enabled", "-", "1: control; 0: measure only (the fixed supply of the scene)", 1.0, integer=True,
              minimum=0.0, maximum=1.0),
        Param("setpoint_double_amplitude_mm", "mm", "the trough's double amplitude along the exciter axis to hold",
              1.0, minimum=0.0, exclusive=True),
        Param("phase_setpoint_deg", "deg", "the displacement's lag behind the pull to hold (90: resonance)", 90.0,
              minimum=0.0, maximum=180.0),
        Param("start_frequency_hz", "Hz", "where the resonance search starts", 50.0, minimum=0.0, exclusive=True),
        Param("start_voltage_v", "V", "RMS voltage during the search", 60.0, minimum=0.0, exclusive=True),
        Param("frequency_min_hz", "Hz", "lowest supply frequency", 30.0, minimum=0.0, exclusive=True),
        Param("frequency_max_hz", "Hz", "highest supply frequency", 80.0, minimum=0.0, exclusive=True),
        Param("search_step_hz", "Hz", "largest frequency change in one period", 0.5, minimum=0.0, exclusive=True),
        Param("search_gain_hz_deg", "Hz/deg", "search: frequency change per period per degree of phase error",
              0.01, minimum=0.0, exclusive=True),
        Param("lock_tolerance_deg", "deg", "phase error under which the search locks", 5.0, minimum=0.0,
              exclusive=True),
        Param("frequency_gain_hz_deg", "Hz/deg", "phase-locked loop: frequency change per period per degree",
              0.01, minimum=0.0),
        Param("amplitude_kp_v", "V", "amplitude loop: volts per relative amplitude error", 60.0, minimum=0.0),
        Param("amplitude_ki_v_s", "V/s", "amplitude loop: volts per second per relative amplitude error", 1500.0,
              minimum=0.0),
        Param("voltage_max_v", "V", "largest RMS supply voltage", 230.0, minimum=0.0, exclusive=True),
        Param("current_max_a", "A", "largest coil current, RMS over a period", 1e6, minimum=0.0, exclusive=True),
        Param("gap_min_m", "m", "smallest air gap allowed: below it the voltage is cut", 0.0, minimum=0.0),
        Param("gap_cut", "-", "share of the voltage taken off when the gap limit acts", 0.15, minimum=0.0,
              maximum=1.0),
        Param("steady_after_s", "s", "the summary's steady state begins this long after the lock and after each "
              "load change", 0.5, minimum=0.0),
    )
    SIGNALS = (("setpoint_double_amplitude_mm", "mm"), ("double_amplitude_mm", "mm"), ("frequency_hz", "Hz"),
               ("voltage_v", "V"), ("phase_deg", "deg"))

    # -- set-up -------------------------------------------------------------------------------
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        where = f"{self.source}: controller {self.name!r}"
        sensor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, self.p["accelerometer"])
        if sensor < 0 or model.sensor_type[sensor] != mujoco.mjtSensor.mjSENS_ACCELEROMETER:
            found = [model.sensor(i).name for i in range(model.nsensor)
                     if model.sensor_type[i] == mujoco.mjtSensor.mjSENS_ACCELEROMETER]
            raise SceneError(f"{where}: no <accelerometer name=\"{self.p['accelerometer']}\">; "
                             f"accelerometers: {', '.join(found) or 'none'}")
        if not self.p["frequency_min_hz"] < self.p["start_frequency_hz"] < self.p["frequency_max_hz"]:
            raise SceneError(f"{where}: start_frequency_hz={self.p['start_frequency_hz']:g} must lie between "
                             f"frequency_min_hz={self.p['frequency_min_hz']:g} and "
                             f"frequency_max_hz={self.p['frequency_max_hz']:g}")
        self._model, self._data = model, data
        self._adr = int(model.sensor_adr[sensor])
        self._site = int(model.sensor_objid[sensor])
        self._gravity = np.array(model.opt.gravity)
        self.dt = float(model.opt.timestep)

    def link(self, scene) -> None:
        magnet = scene.force(self.p["exciter"])
        if magnet is None or not hasattr(magnet, "set_supply"):
            raise SceneError(f"{self.source}: controller {self.name!r}: exciter={self.p['exciter']!r} is not an "
                             "electromagnet of this scene")
        if magnet.p["supply"] != "halfwave":   # ac and a bridge pull at twice the supply frequency, dc not at all
            raise SceneError(f"{self.source}: controller {self.name!r}: the magnet {magnet.name!r} has "
                             f"supply={magnet.p['supply']!r}; the controller drives a magnet fed through a diode "
                             "(supply=halfwave), whose pull and motion are at the supply frequency")
        from vibro.core.machine import exciter_axis

        self.magnet = magnet
        rest = mujoco.MjData(self._model)
        mujoco.mj_forward(self._model, rest)
        self.axis = exciter_axis(scene, self._model, rest)
        # the pull draws the armature (on the trough) towards the stator: its sign along the axis
        armature, stator = self._model.actuator_trnid[magnet.aid]
        self._pull_sign = 1.0 if (rest.site_xpos[stator] - rest.site_xpos[armature]) @ self.axis >= 0 else -1.0
        self._passive = [f for f in scene.forces if f.PASSIVE]
        self.load_changes_s = sorted(f.load_change_s for f in scene.forces if hasattr(f, "load_change_s"))

    def reset(self, data: mujoco.MjData) -> None:
        p = self.p
        self.mode = "search" if p["enabled"] else "open loop"
        self.frequency = p["start_frequency_hz"] if p["enabled"] else self.magnet.p["frequency_hz"]
        self.voltage = p["start_voltage_v"] if p["enabled"] else self.magnet.p["voltage_v"]
        if p["enabled"]:
            self.magnet.set_supply(float(data.time), self.frequency, self.voltage)
        self.integral = self.voltage
        self.double_amplitude = self.phase = 0.0
        self.current_rms = 0.0
        self.locked_at_s = None
        self.in_tolerance = 0
        self.limits: list[str] = []
        self.history: list[tuple[float, ...]] = []   # per period: t, D, f, U, phase, I_rms, gap_min
        self._period_start = self.magnet.supply_angle(float(data.time))
        self._clear_sums()

    def _clear_sums(self) -> None:
        self._acc = self._pull = 0j
        self._count, self._current2, self._gap_min = 0, 0.0, math.inf

    # -- each step: sums over the period, the update at its end -------------------------------
    def apply(self, data: mujoco.MjData) -> None:
        """Nothing before the step: the controller reads and acts after it (observe)."""

    def observe(self, data: mujoco.MjData) -> None:
        start = float(data.time) - self.dt                          # the step just taken began here
        theta = self.magnet.supply_angle(start)
        rotation = self._data.site_xmat[self._site].reshape(3, 3)
        acceleration = rotation @ self._data.sensordata[self._adr:self._adr + 3] + self._gravity
        along, pull = float(acceleration @ self.axis), self._pull_sign * self.magnet.force
        self._current2 += self.magnet.current ** 2
        self._gap_min = min(self._gap_min, self.magnet.gap)
        self._count += 1
        end, boundary = self.magnet.supply_angle(float(data.time)), self._period_start + 2 * math.pi
        if end < boundary:
            self._add(along, pull, theta, end)
            return
        self._add(along, pull, theta, boundary)   # the step's part in this period, the rest in the next
        self._period_end(float(data.time))
        self._add(along, pull, boundary, end)

    def _add(self, along: float, pull: float, theta_a: float, theta_b: float) -> None:
        """Values held from angle theta_a to theta_b: their share of int x e^{-i theta} dtheta."""
        weight = 1j * (cmath.exp(-1j * theta_b) - cmath.exp(-1j * theta_a))
        self._acc += along * weight
        self._pull += pull * weight

    def _period_end(self, t: float) -> None:
        n, omega = self._count, 2 * math.pi * self.frequency
        # the fundamentals over exactly one period in angle: (1/pi) int x e^{-i theta} dtheta
        acceleration, pull = self._acc / math.pi, self._pull / math.pi
        displacement = -acceleration / omega ** 2
        self.double_amplitude = 2 * abs(displacement)
        self.phase = math.degrees(cmath.phase(pull) - cmath.phase(displacement)) % 360.0
        self.current_rms = math.sqrt(self._current2 / n)
        gap_min = self._gap_min
        self._clear_sums()
        if self.mode != "open loop":
            self._control(t, gap_min)
        self.history.append((t, self.double_amplitude, self.frequency, self.voltage, self.phase, self.current_rms,
                             gap_min))
        self._period_start += 2 * math.pi

    def _control(self, t: float, gap_min: float) -> None:
        p = self.p
        error = self.phase - p["phase_setpoint_deg"]
        period = 1.0 / self.frequency
        if self.mode == "search":
            change = p["search_gain_hz_deg"] * error
            self.in_tolerance = self.in_tolerance + 1 if abs(error) < p["lock_tolerance_deg"] else 0
            if self.in_tolerance >= LOCK_PERIODS:
                self.mode, self.locked_at_s, self.integral = "locked", t, self.voltage
        else:
            change = p["frequency_gain_hz_deg"] * error
            relative = (p["setpoint_double_amplitude_mm"] * 1e-3 - self.double_amplitude) / (
                p["setpoint_double_amplitude_mm"] * 1e-3)
            integral = self.integral + p["amplitude_ki_v_s"] * relative * period
            voltage = integral + p["amplitude_kp_v"] * relative
            limit = None
            if voltage > p["voltage_max_v"]:
                voltage, limit = p["voltage_max_v"], "voltage"
            if self.current_rms > p["current_max_a"] and voltage > self.voltage * p["current_max_a"] / self.current_rms:
                voltage, limit = self.voltage * p["current_max_a"] / self.current_rms, "current"
            if gap_min < p["gap_min_m"]:
                voltage, limit = min(voltage, self.voltage * (1.0 - p["gap_cut"])), "gap"
            voltage = max(voltage, 0.0)
            if limit is None:
                self.integral = integral
            elif limit != "voltage":   # cut by the current or the gap: the integral follows the cut voltage
                self.integral = voltage - p["amplitude_kp_v"] * relative
            # (at the voltage limit the integral holds: no wind-up)
            if limit is not None and limit not in self.limits:
                self.limits.append(limit)
            self.voltage = voltage
        step = max(-p["search_step_hz"], min(p["search_step_hz"], -change))
        self.frequency = max(p["frequency_min_hz"], min(p["frequency_max_hz"], self.frequency + step))
        self.magnet.set_supply(t, self.frequency, self.voltage)

    def hold(self, t: float, frequency_hz: float, voltage_v: float) -> None:
        """Stop acting and hold the supply at these values from t on (a step test), a new
        measuring period starting at t."""
        self.mode, self.frequency, self.voltage = "open loop", frequency_hz, voltage_v
        self.magnet.set_supply(t, frequency_hz, voltage_v)
        self._period_start = self.magnet.supply_angle(t)
        self._clear_sums()

    def sample(self) -> tuple[float, ...]:
        return (self.p["setpoint_double_amplitude_mm"] if self.mode != "open loop" else 0.0,
                self.double_amplitude * 1e3, self.frequency, self.voltage, self.phase)

    # -- the run's figures --------------------------------------------------------------------
    def report(self, rec, seg, dt, frequency_hz, frame_normal) -> dict:
        """The summary's ``controller`` figures (from the controller's own per-period history)."""
        rows = np.array(self.history) if self.history else np.empty((0, 7))
        setpoint = self.p["setpoint_double_amplitude_mm"] * 1e-3
        out = {"mode": self.mode, "setpoint_double_amplitude_mm": self.p["setpoint_double_amplitude_mm"],
               "locked_at_s": self.locked_at_s, "limited": ", ".join(self.limits) or "none"}
        if len(rows):
            last = rows[rows[:, 0] >= rows[-1, 0] - AVERAGE_S]
            out.update(double_amplitude_mm=float(last[:, 1].mean() * 1e3), frequency_hz=float(rows[-1, 2]),
                       voltage_v=float(rows[-1, 3]), phase_deg=float(last[:, 4].mean()),
                       current_rms_a=float(last[:, 5].mean()), gap_min_mm=float(rows[:, 6].min() * 1e3))
        out["after_changes"] = [settling(rows, start, end, setpoint, self.p["phase_setpoint_deg"],
                                         self.p["steady_after_s"]) for start, end in self._intervals(rows)]
        if out["after_changes"]:
            last_change = out["after_changes"][-1]
            out["settling_time_s"] = last_change["settling_time_s"]
            out["amplitude_error_pct"] = max((c["amplitude_error_pct"] for c in out["after_changes"]
                                              if c["amplitude_error_pct"] is not None), default=None)
            # the phase held after the lock: else the phase-locked loop is unstable (or limited)
            out["phase_held"] = bool(self.mode == "locked" and all(
                c["phase_error_rms_deg"] < self.p["lock_tolerance_deg"] for c in out["after_changes"]))
        out["resonance_hz"] = self.resonance_hz()
        return out

    def _intervals(self, rows: np.ndarray) -> list[tuple[float, float]]:
        """From the lock (or switch-on) to the first load change, from each change to the next."""
        if not len(rows):
            return []
        end = float(rows[-1, 0])
        starts = [self.locked_at_s if self.locked_at_s is not None else float(rows[0, 0])]
        starts += [t for t in self.load_changes_s if starts[0] < t < end]
        return list(zip(starts, starts[1:] + [end]))

    def resonance_hz(self) -> float | None:
        """The working mode along the exciter axis of the machine as loaded now (vibro modes)."""
        from vibro.core.modes import natural_modes

        modes, _ = natural_modes(self._model, axis_names={"exciter axis": self.axis}, passive=tuple(self._passive))
        working = [m.frequency_hz for m in modes if m.motion == "along exciter axis" and m.frequency_hz > 10.0]
        if not working:
            return None
        return min(working, key=lambda f: abs(f - self.frequency))


def settling(rows: np.ndarray, start: float, end: float, setpoint: float, phase_setpoint: float,
             steady_after_s: float, band: float = SETTLE_BAND) -> dict:
    """After a change at ``start`` (up to ``end``): the time until the amplitude stays within
    +-band of the setpoint (None: it does not), and the worst deviation over the steady part,
    from ``steady_after_s`` after the change on [%]."""
    part = rows[(rows[:, 0] > start) & (rows[:, 0] <= end)]
    if not len(part):
        return {"from_s": start, "settling_time_s": None, "amplitude_error_pct": None}
    outside = np.flatnonzero(np.abs(part[:, 1] - setpoint) > band * setpoint)
    settled_at = None if len(outside) and outside[-1] == len(part) - 1 else (
        float(part[outside[-1] + 1, 0] - start) if len(outside) else 0.0)
    steady = part[part[:, 0] >= min(start + steady_after_s, part[-1, 0])]
    return {"from_s": start, "settling_time_s": settled_at,
            "amplitude_error_pct": float(np.max(np.abs(steady[:, 1] - setpoint)) / setpoint * 100),
            "double_amplitude_mm": float(steady[:, 1].mean() * 1e3), "frequency_hz": float(steady[-1, 2]),
            "phase_error_rms_deg": float(np.sqrt(np.mean((steady[:, 4] - phase_setpoint) ** 2)))}
