"""Electromagnetic vibrator: coil, magnetic circuit through the air gap, Maxwell force.

Ref: seed 000, Part II eq. II.86-II.97 (diode), Part III eq. III.1-III.2 (flux and
voltage balance), III.8 (F = Phi^2 / (2 mu0 S)), III.23-III.28 (inductance form).

State: the magnetic flux ``Phi`` [Wb] through one pole face. With ``poles`` pole
faces of area ``S`` in series and an iron path, the circuit reluctance is

    R(g) = poles * g / (mu0 S) + l_fe / (mu0 mu_r S)            [A/Wb]

and Ampere's law gives the current ``i = R(g) Phi / W``. The coil equation
(III.2 / II.95) ``U(t) = r i + W dPhi/dt`` is integrated with the trapezoidal
rule at the gap predicted for mid-step. The force on the armature, towards the
stator, is ``poles * Phi^2 / (2 mu0 S)`` (III.1 per pole face), equal and
opposite on stator and armature through an actuator with a site/refsite
transmission, so it appears in ``actuator_force`` (negative = attraction).

Iron (``iron``): ``linear`` is the reluctance above. ``saturating`` and ``hysteretic`` take
the field in the iron from ``vibro.plugins.exciters.iron`` (skeleton H_md, elliptic loop H_n, III.10-III.11)
and Ampere's law of III.17 with a bias winding's constant ampere-turns I2 W2 (III.16):

    i W + I2 W2 = (l - k_l (gap_m - g)) H(Phi) + poles g Phi / (mu0 S)     (k_l = 2 in III.17)

so the coil equation is implicit in Phi; each trapezoidal step is solved by Newton on the
scalar flux. The branch of the loop follows the sign of dPhi/dt; where neither branch gives a
flux change of its own sign (the voltage is inside the loop's current jump) the flux holds.

Diode (``halfwave``, ``fullwave``): the current cannot reverse. While it
conducts the coil equation holds (the inductive current goes on after the
supply voltage turns negative, II.95-II.96); when the current reaches zero the
diode blocks and flux and current stay zero (II.97) until the supply voltage is
positive again. The supply voltage is *not* simply zeroed in the flux equation,
which the seed shows accumulates a false flux (Fig. II.23a).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.plugins.exciters import iron as core
from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param

MU0 = 4e-7 * math.pi  # vacuum permeability [H/m]

SUPPLIES = ("ac", "halfwave", "fullwave", "dc")


def reluctance(gap_m: float, poles: float, pole_area_m2: float, iron_path_m: float, mu_r: float) -> float:
    """Magnetic circuit reluctance R(g) [A/Wb]; a closed or negative gap counts as 0."""
    gap = gap_m if gap_m > 0.0 else 0.0
    return (poles * gap + iron_path_m / mu_r) / (MU0 * pole_area_m2)


def maxwell_force(flux_wb: float, poles: float, pole_area_m2: float) -> float:
    """Attraction F = poles * Phi^2 / (2 mu0 S) [N] (seed 000 eq. III.1, III.8)."""
    return poles * flux_wb * flux_wb / (2.0 * MU0 * pole_area_m2)


def constant_mmf_pull(ampere_turns: float, gap_m: float, poles: float, area_m2: float,
                      iron_term_m: float = 0.0) -> float:
    """Pull of a constant magnetising force NI, Phi = NI / R(g), linear iron [N] (III.1, III.17);
    ``iron_term_m`` = l_fe / mu_r."""
    flux = ampere_turns / reluctance(gap_m, poles, area_m2, iron_term_m, 1.0)
    return maxwell_force(flux, poles, area_m2)


def constant_mmf_stiffness(ampere_turns: float, gap_m: float, poles: float, area_m2: float,
                           iron_term_m: float = 0.0) -> float:
    """Magnetic stiffness dF/dg = -2 poles F / (poles g + l_fe/mu_r) [N/m] at constant NI.

    Negative: the pull grows as the gap closes, so it subtracts from the springs' stiffness,
    k_eff = k + dF/dg (the bias current of §8 lowers the natural frequency)."""
    force = constant_mmf_pull(ampere_turns, gap_m, poles, area_m2, iron_term_m)
    return -2.0 * poles * force / (poles * gap_m + iron_term_m)


def inductance_force(current_a: float, l0_h: float, gap0_m: float, x_m: float) -> float:
    """Attraction in the inductance form F = L0 delta i^2 / (2 (delta - x)^2) [N] (eq. III.28)."""
    return 0.5 * l0_h * gap0_m * current_a**2 / (gap0_m - x_m) ** 2


REARM_SHARE = 0.05   # an impact is counted again once the gap has opened to this share of gap_m


def count_impact(magnet, gap: float) -> None:
    """One impact each time ``gap`` closes, counted again once it has opened to REARM_SHARE of
    the magnet's ``gap_m`` (``magnet.impacts``, ``magnet._armed``)."""
    if gap <= 0.0 and magnet._armed:
        magnet.impacts += 1
        magnet._armed = False
    elif gap > REARM_SHARE * magnet.p["gap_m"]:
        magnet._armed = True


class Electromagnet(ForceModel):
    """Single-gap electromagnetic exciter fed by AC, through a diode, a bridge, or DC."""

    PARAMS = (
        Param("supply", "-", "ac | halfwave (diode) | fullwave (bridge) | dc", "halfwave", choices=SUPPLIES),
        Param("voltage_v", "V", "RMS supply voltage before rectification (dc: the DC voltage)", minimum=0.0),
        Param("frequency_hz", "Hz", "supply frequency", 50.0, minimum=0.0, exclusive=True),
        Param("phase_deg", "deg", "supply phase at t = 0", 0.0),
        Param("turns", "-", "coil turns W", minimum=0.0, exclusive=True),
        Param("resistance_ohm", "ohm", "coil resistance r", minimum=0.0, exclusive=True),
        Param("diode_resistance_ohm", "ohm", "forward resistance of the diode/bridge while it conducts", 0.0, minimum=0.0),
        Param("gap_m", "m", "air gap delta at the reference configuration (qpos0)", minimum=0.0, exclusive=True),
        Param("pole_area_m2", "m^2", "area S of one pole face", minimum=0.0, exclusive=True),
        Param("poles", "-", "pole faces in series in the magnetic circuit (U/E core: 2)", 2.0, minimum=1.0),
        Param("iron_path_m", "m", "mean length of the flux path in iron (0 = ideal iron)", 0.0, minimum=0.0),
        Param("iron_permeability", "-", "relative permeability mu_r of the iron", 1000.0, minimum=0.0, exclusive=True),
        Param("iron", "-", "iron model: linear (mu_r) | saturating (skeleton H_md, III.10) | hysteretic "
              "(H_md +- H_n, III.11)", "linear", choices=core.IRON_MODELS),
        Param("skeleton_a_a_m", "A/m", "constant a of the skeleton H_md = a Phi/(c - |Phi|) (III.10)", 480.0,
              minimum=0.0, exclusive=True),
        Param("skeleton_c_wb", "Wb", "constant c of the skeleton: the saturation flux (III.10)", 0.034,
              minimum=0.0, exclusive=True),
        Param("loop_h_max_a_m", "A/m", "H_max of the elliptic loop H_n (III.10): its half-width at Phi = 0", 60.0,
              minimum=0.0),
        Param("loop_flux_max_wb", "Wb", "Phi_max of the elliptic loop H_n (III.10): its tip", 0.0038,
              minimum=0.0, exclusive=True),
        Param("iron_path_change", "-", "k_l: the iron path is l - k_l x with the armature's travel x "
              "(III.17: 2); nonlinear iron only", 2.0),
        Param("bias_ampere_turns", "A", "constant magnetising force I2 W2 of a DC (bias) winding "
              "(III.16-III.17, Part III section 8)", 0.0),
        Param("actuator", "-", "actuator (site=armature, refsite=stator, gear along the stator's z)", "magnet", text=True),
        Param("switch_off_s", "s", "time the coil is disconnected (flux and current drop to zero; free "
              "decay follows)", 1e9),
    )
    SIGNALS = (
        ("gap_m", "m"),
        ("flux_wb", "Wb"),
        ("current_a", "A"),
        ("force_n", "N"),
        ("supply_voltage_v", "V"),
        ("energy_in_j", "J"),
        ("energy_resistive_j", "J"),
        ("energy_mechanical_j", "J"),
        ("magnetic_energy_j", "J"),
    )

    # -- scene set-up -------------------------------------------------------------
    def configure(self, spec: mujoco.MjSpec) -> None:
        """Move the stator so the gap at qpos0 equals ``gap_m`` (the stop moves with it)."""
        actuator = spec.actuator(self.p["actuator"])
        if actuator is None:
            names = ", ".join(a.name for a in spec.actuators) or "none"
            raise SceneError(f"{self.source}: electromagnet {self.name!r}: no <actuator> named "
                             f"{self.p['actuator']!r}; actuators: {names}")
        if not actuator.refsite:
            raise SceneError(f"{self.source}: <actuator name=\"{actuator.name}\">: the electromagnet needs "
                             "site=(armature) and refsite=(stator)")
        model = spec.compile()
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        aid = model.actuator(actuator.name).id
        gap_now = float(data.actuator_length[aid])
        shift = gap_now - self.p["gap_m"]
        if abs(shift) < 1e-12:
            return
        stator_site = model.site(actuator.refsite)
        body_id = int(model.site_bodyid[stator_site.id])
        if model.body_jntnum[body_id] != 0 or body_id == 0:
            raise SceneError(f"{self.source}: electromagnet {self.name!r}: to set gap_m the stator site "
                             f"{actuator.refsite!r} must sit in a jointless body fixed to its parent "
                             f"(found {model.body(body_id).name!r}, gap at qpos0 {gap_now*1e3:.3f} mm)")
        axis_world = data.site_xmat[stator_site.id].reshape(3, 3)[:, 2] * shift
        parent = int(model.body_parentid[body_id])
        axis_parent = data.xmat[parent].reshape(3, 3).T @ axis_world
        body = spec.body(model.body(body_id).name)
        body.pos = np.asarray(body.pos) + axis_parent

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        if model.actuator_trntype[self.aid] != mujoco.mjtTrn.mjTRN_SITE or model.actuator_trnid[self.aid, 1] < 0:
            raise SceneError(f"{self.source}: <actuator name=\"{self.p['actuator']}\">: the electromagnet needs "
                             "a site transmission with a refsite (stator)")
        self.dt = float(model.opt.timestep)
        self._length = data.actuator_length
        self._velocity = data.actuator_velocity
        self._ctrl = data.ctrl
        p = self.p
        self.omega = 2.0 * math.pi * p["frequency_hz"]
        self.phase = math.radians(p["phase_deg"])
        self.amplitude = p["voltage_v"] * (1.0 if p["supply"] == "dc" else math.sqrt(2.0))
        self.diode = p["supply"] in ("halfwave", "fullwave")
        self._dc, self._fullwave = p["supply"] == "dc", p["supply"] == "fullwave"
        self._off = float(p["switch_off_s"]) - 0.5 * self.dt
        self.r_total = p["resistance_ohm"] + (p["diode_resistance_ohm"] if self.diode else 0.0)
        self.force_per_flux2 = maxwell_force(1.0, p["poles"], p["pole_area_m2"])
        self.l0_h = p["turns"] ** 2 / self._reluctance(p["gap_m"])
        # Per-step constants: R(g) = gap_coeff * max(g, 0) + iron [A/Wb].
        self._turns = float(p["turns"])
        self._iron = reluctance(0.0, p["poles"], p["pole_area_m2"], p["iron_path_m"], p["iron_permeability"])
        self._gap_coeff = reluctance(1.0, p["poles"], p["pole_area_m2"], 0.0, 1.0)
        self._rearm_gap = REARM_SHARE * p["gap_m"]  # count_impact's, for the linear step
        self._bind_core()

    def _bind_core(self) -> None:
        """Constants of the nonlinear iron and the bias winding (III.10-III.17)."""
        p = self.p
        self._bias = float(p["bias_ampere_turns"])
        self._nonlinear = p["iron"] != "linear"
        self._simple = not self._nonlinear and self._bias == 0.0  # the original linear step
        self._loop = p["iron"] == "hysteretic"
        self._a, self._c = float(p["skeleton_a_a_m"]), float(p["skeleton_c_wb"])
        self._hmax = float(p["loop_h_max_a_m"]) if self._loop else 0.0
        self._phimax = float(p["loop_flux_max_wb"])
        self._l_fe, self._k_l = float(p["iron_path_m"]), float(p["iron_path_change"])
        self._cap = self._c * (1.0 - 1e-9)
        if not self._nonlinear:
            return
        where = f"{self.source}: electromagnet {self.name!r}"
        if self._l_fe <= 0.0:
            raise SceneError(f"{where}: iron={p['iron']} needs iron_path_m > 0 (the l of III.17), got "
                             f"{self._l_fe:g} m")
        shortest = min(self._l_fe - self._k_l * p["gap_m"], self._l_fe)
        if shortest <= 0.0:
            raise SceneError(f"{where}: iron path l - k_l x = {shortest:g} m at a closed gap "
                             f"(iron_path_m={self._l_fe:g} m, iron_path_change={self._k_l:g}, "
                             f"gap_m={p['gap_m']:g} m): must stay > 0")
        if self._loop and self._phimax >= self._c:
            raise SceneError(f"{where}: loop_flux_max_wb={self._phimax:g} Wb must be below skeleton_c_wb="
                             f"{self._c:g} Wb (H_md = a Phi/(c - Phi) is infinite at Phi = c, III.10)")
        self._iron = 0.0  # the iron's reluctance is now the term l H(Phi)

    # -- the nonlinear magnetic circuit (III.17) -----------------------------------------
    def _path(self, gap: float) -> float:
        """Iron path l - k_l x [m], x = gap_m - g the armature's travel (III.17); 0 for linear iron."""
        return self._l_fe - self._k_l * (self.p["gap_m"] - gap) if self._nonlinear else 0.0

    def _field(self, flux: float, branch: float) -> float:
        """H(Phi) on the branch [A/m] (III.11); 0 for linear iron (its mu_r is in the reluctance)."""
        if not self._nonlinear:
            return 0.0
        return core.branch_field(flux, branch, self._a, self._c, self._hmax, self._phimax)   # H_n = 0 without a loop

    def _solve(self, alpha: float, beta: float, gamma: float, branch: float, guess: float) -> float:
        """Flux with alpha Phi + beta H(Phi) + gamma = 0 (Newton; |Phi| kept below c)."""
        if not self._nonlinear:
            if alpha <= 0.0:
                raise SceneError(f"{self.source}: electromagnet {self.name!r}: the gap closed with ideal iron "
                                 f"(iron_path_m=0) and bias_ampere_turns={self._bias:g} A: the flux is "
                                 "unbounded; give the iron path")
            return -gamma / alpha
        a, c, hmax, phimax, cap = self._a, self._c, self._hmax, self._phimax, self._cap
        flux = guess
        for _ in range(30):
            slope = core.skeleton_slope(flux, a, c)
            if self._loop:
                slope += branch * core.loop_half_width_slope(flux, hmax, phimax)
            derivative = alpha + beta * slope
            if derivative < 0.5 * alpha:  # near the loop's tips H_n' is unbounded
                derivative = alpha + beta * core.skeleton_slope(flux, a, c)
            step = (alpha * flux + beta * self._field(flux, branch) + gamma) / derivative
            new = flux - step
            if new > cap or new < -cap:
                new = 0.5 * (flux + (cap if new > 0.0 else -cap))
            flux, done = new, abs(step) <= 1e-14 + 1e-12 * abs(new)
            if done:
                break
        return flux

    def _reluctance(self, gap: float) -> float:
        p = self.p
        return reluctance(gap, p["poles"], p["pole_area_m2"], p["iron_path_m"], p["iron_permeability"])

    def supply_angle(self, t: float) -> float:
        """The supply's angle w t + phase at time t [rad]."""
        return self.omega * t + self.phase

    def set_supply(self, t: float, frequency_hz: float, voltage_v: float) -> None:
        """A new supply frequency and voltage from time t on (a controller's frequency converter),
        the angle continuous at t."""
        angle = self.supply_angle(t)
        self.omega = 2.0 * math.pi * frequency_hz
        self.phase = angle - self.omega * t
        self.amplitude = voltage_v * (1.0 if self._dc else math.sqrt(2.0))
        self.p = dict(self.p, frequency_hz=frequency_hz, voltage_v=voltage_v)

    def supply_voltage(self, t: float) -> float:
        """Source voltage U(t) [V] after the rectifier, before the coil."""
        if self._dc:
            return self.amplitude
        u = self.amplitude * math.sin(self.supply_angle(t))
        return abs(u) if self._fullwave else u

    def reset(self, data: mujoco.MjData) -> None:
        self.flux = 0.0
        self.branch = -1.0  # falling: the state left by the bias winding switched on (zero coil current)
        self.iron_loss = self.bias_energy = 0.0
        if not self._simple:  # no coil current: the flux of the bias alone, I2 W2 = NI(Phi) (III.17)
            g = self.p["gap_m"]
            self.flux = self._solve(self._gap_coeff * g + self._iron, self._path(g), -self._bias, -1.0, 0.0)
        self.current = 0.0
        self.force = 0.0
        self.voltage = self.supply_voltage(float(data.time))
        self.energy_in = self.energy_resistive = self.energy_mechanical = 0.0
        self.magnetic_energy = 0.0
        self.impacts = 0
        self._armed = True  # an impact counts once per closing of the gap
        self._gap_prev = None
        self.gap = self.p["gap_m"]
        self._row = (self.gap, self.flux, 0.0, 0.0, self.voltage, 0.0, 0.0, 0.0, 0.0)  # sample() before a step

    # -- one step ---------------------------------------------------------------------
    def apply(self, data: mujoco.MjData) -> None:
        if self._simple:
            self._apply_linear(data)
            return
        gap = self._length.item(self.aid)
        if self._gap_prev is not None:
            self.energy_mechanical += self.force * (self._gap_prev - gap)  # work on the masses [J]
        self._gap_prev = gap
        self.gap = gap
        self._count_impact(gap)
        self._apply_general(data, gap)

    def _apply_linear(self, data: mujoco.MjData) -> None:
        """The step with linear iron and no bias winding: the trapezoidal rule on the coil
        equation (III.2) at the gap predicted for mid-step, the pull of the mid-step flux (III.8).
        Every step of a run: its values are locals, each attribute read once."""
        dt, turns, aid = self.dt, self._turns, self.aid
        gap = self._length.item(aid)
        gap_prev, force = self._gap_prev, self.force
        energy_mechanical = self.energy_mechanical
        if gap_prev is not None:
            energy_mechanical += force * (gap_prev - gap)  # work on the masses [J]
            self.energy_mechanical = energy_mechanical
        self._gap_prev = self.gap = gap
        if gap <= 0.0 and self._armed:  # count_impact
            self.impacts += 1
            self._armed = False
        elif gap > self._rearm_gap:
            self._armed = True
        gap_mid = gap + 0.5 * dt * self._velocity.item(aid)
        gap_coeff, iron = self._gap_coeff, self._iron
        r_now = gap_coeff * (gap if gap > 0.0 else 0.0) + iron
        r_mid = gap_coeff * (gap_mid if gap_mid > 0.0 else 0.0) + iron
        t = data.time
        amplitude = self.amplitude
        if self._dc:  # supply_voltage
            u_mid = voltage = amplitude
        else:
            omega, phase = self.omega, self.phase
            u_mid = amplitude * math.sin(omega * (t + 0.5 * dt) + phase)
            voltage = amplitude * math.sin(omega * t + phase)
            if self._fullwave:
                u_mid, voltage = abs(u_mid), abs(voltage)
        flux = flux_start = self.flux
        current = r_now * flux / turns
        magnetic_energy = 0.5 * r_now * flux * flux
        energy_in, energy_resistive, r_total = self.energy_in, self.energy_resistive, self.r_total
        self.current, self.voltage, self.magnetic_energy = current, voltage, magnetic_energy

        # Trapezoidal step of W dPhi/dt = U - r R(g) Phi / W (eq. III.2).
        a = 0.5 * dt * r_total * r_mid / (turns * turns)
        flux_next = (flux * (1.0 - a) + dt * u_mid / turns) / (1.0 + a)
        if self.diode and flux_next < 0.0:
            flux_next = 0.0  # the diode blocks: no reverse current (eq. II.97)
        if t >= self._off:
            flux = flux_next = 0.0  # coil disconnected
        flux_mid = 0.5 * (flux + flux_next)
        i_mid = r_mid * flux_mid / turns
        self.energy_in = energy_in + u_mid * i_mid * dt
        self.energy_resistive = energy_resistive + r_total * i_mid * i_mid * dt

        # Force held over the step: the pull of the mid-step flux (consistent with the energy terms).
        self.force = force = self.force_per_flux2 * flux_mid * flux_mid
        self._ctrl[aid] = -force  # attraction shortens the armature-stator distance
        self.flux = flux_next
        self._row = (gap, flux_start, current, force, voltage, energy_in, energy_resistive, energy_mechanical,
                     magnetic_energy)

    def _apply_general(self, data: mujoco.MjData, gap: float) -> None:
        """The step with nonlinear iron and/or a bias winding: i W = NI(Phi, g) - I2 W2 (III.17)."""
        dt, turns, aid, bias = self.dt, self._turns, self.aid, self._bias
        gap_mid = gap + 0.5 * dt * float(self._velocity[aid])
        r_now = self._gap_coeff * (gap if gap > 0.0 else 0.0) + self._iron
        r_mid = self._gap_coeff * (gap_mid if gap_mid > 0.0 else 0.0) + self._iron
        l_now, l_mid = self._path(gap), self._path(gap_mid)
        t = data.time
        u_mid = self.supply_voltage(t + 0.5 * dt)
        flux, branch = self.flux, self.branch
        self.current = (r_now * flux + l_now * self._field(flux, branch) - bias) / turns
        if self.diode and self.current < 0.0:
            self.current = 0.0  # blocked: the flux is that of the bias alone at the mid-step gap
        self.voltage = self.supply_voltage(t)
        self.magnetic_energy = 0.5 * r_now * flux * flux + l_now * self._skeleton_energy(flux)
        start = (gap, flux, self.current, self.voltage, self.energy_in, self.energy_resistive,
                 self.energy_mechanical, self.magnetic_energy)   # the values at the step's start

        # Trapezoidal step of W dPhi/dt = U - r i, i = (R Phi + l H(Phi) - I2 W2) / W (III.15, III.17):
        # W (Phi1 - Phi0) + k (NI(Phi0) + NI(Phi1) - 2 I2 W2) - dt U = 0, k = dt r / (2 W), on one branch.
        k = 0.5 * dt * self.r_total / turns
        stuck = False
        ni0 = r_mid * flux + l_mid * self._field(flux, branch)
        flux_next = self._solve(turns + k * r_mid, k * l_mid, k * (ni0 - 2.0 * bias) - turns * flux - dt * u_mid,
                                branch, flux)
        if self._loop and (flux_next - flux) * branch < 0.0:  # the flux turns: the other branch
            ni0_other = r_mid * flux + l_mid * self._field(flux, -branch)
            other = self._solve(turns + k * r_mid, k * l_mid,
                                k * (ni0_other - 2.0 * bias) - turns * flux - dt * u_mid, -branch, flux)
            if (other - flux) * branch <= 0.0:
                branch, flux_next, ni0 = -branch, other, ni0_other
            else:  # U / r lies inside the current jump between the branches: the flux holds
                flux_next, stuck = flux, True
        ni1 = r_mid * flux_next + l_mid * self._field(flux_next, branch)
        if self.diode and ni1 - bias < 0.0:  # the diode blocks: no coil current (II.97), the bias's flux
            flux_next = self._solve(r_mid, l_mid, -bias, branch, flux_next)
            ni1 = bias
        if data.time >= self._off:  # coil disconnected: the flux of the bias winding alone
            flux = flux_next = self._solve(r_mid, l_mid, -bias, branch, flux)
            ni0 = ni1 = bias
        i_mid = self._u_over_r(u_mid) if stuck else (0.5 * (ni0 + ni1) - bias) / turns
        flux_mid = 0.5 * (flux + flux_next)
        self.energy_in += u_mid * i_mid * dt
        self.bias_energy += bias * (flux_next - flux)  # the DC source's work I2 W2 dPhi
        self.energy_in += bias * (flux_next - flux)
        self.energy_resistive += self.r_total * i_mid * i_mid * dt
        if self._loop:  # hysteresis loss l H_n |dPhi| (III.21)
            loss = l_mid * core.loop_half_width(flux_mid, self._hmax, self._phimax) * abs(flux_next - flux)
            self.iron_loss += loss
            self.energy_resistive += loss
        self.force = self.force_per_flux2 * flux_mid * flux_mid
        self._ctrl[aid] = -self.force
        self.flux, self.branch = flux_next, branch
        g, flux0, current, voltage, e_in, e_r, e_mech, e_mag = start
        self._row = (g, flux0, current, self.force, voltage, e_in, e_r, e_mech, e_mag)

    def _u_over_r(self, u: float) -> float:
        """Coil current while the flux holds: U = r i (III.15 with dPhi/dt = 0)."""
        return u / self.r_total

    def _skeleton_energy(self, flux: float) -> float:
        """int_0^Phi H_md dPhi = a (-|Phi| - c ln(1 - |Phi|/c)) [J/m] (III.10); 0 for linear iron."""
        if not self._nonlinear:
            return 0.0
        q = abs(flux)
        return self._a * (-q - self._c * math.log1p(-q / self._c))

    def _count_impact(self, gap: float) -> None:
        count_impact(self, gap)

    def retune(self, model: mujoco.MjModel, data: mujoco.MjData, params: dict) -> None:
        """New parameters mid-run; the supply (forcing) phase w t + phase stays continuous."""
        angle = self.supply_angle(data.time)
        super().retune(model, data, params)
        self.phase = angle - self.omega * data.time

    def sample(self) -> tuple[float, ...]:
        """Values at the start of the step (time ``data.time``); force = the one applied over it."""
        return self._row

    def summary(self) -> dict:
        out = {"impacts": self.impacts, "inductance_at_gap_h": self.l0_h}
        if not self._simple:
            out.update(iron_loss_j=self.iron_loss, bias_energy_j=self.bias_energy)
        return out
