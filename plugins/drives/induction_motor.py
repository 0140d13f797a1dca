"""Induction motor of an inertial vibrator: static (Kloss) torque characteristic on a hinge.

Ref: seed 001 (Cieplok 2024), eq. 38-39: the generalized force on a vibrator's rotor
angle is Q_phi = M_el - M_load, with M_el from the motor's static mechanical
characteristic (Kloss', section 3) and M_load the resistance torque (Table 1: 0.0087 N m).

Kloss' formula M_el = 2 M_k / (s/s_k + s_k/s), written so that it is defined at s = 0:

    M_el(s) = 2 M_k s s_k / (s^2 + s_k^2)                                    [N m]
    s = (w_s - w) / w_s,   w_s = 2 pi f_supply / pole_pairs,   w = direction * dq/dt

w [rad/s] is the rotor's speed relative to the body the motor is mounted on (the
housing): the velocity of the rotor's hinge, counted in the sense of the rotating field
(``direction`` = -1 for the counter-rotating vibrator). The resistance torque opposes the
rotation, -M_load tanh(w / w_eps): M_load sign(w) except within a few w_eps of standstill,
so the rotor can start from rest and comes to rest without chattering (for that, keep
w_eps > h M_load / J with timestep h and rotor inertia J; the default 0.1 rad/s is far above
it for the seed's vibrator, 2.5e-3 rad/s at h = 1e-3 s). The supply is on over the steps
whose mid-time lies in [switch_on_s, switch_off_s); off, M_el = 0 and the rotor coasts.

The torque direction * (M_el - M_load tanh(w / w_eps)) [N m] is written to the ``ctrl`` of
a ``<motor>`` on the hinge (gear 1), so it shows in ``actuator_force``. MuJoCo applies it
as a generalized force on that one dof (``qfrc_actuator``); for a hinge that is, by virtual
work, +torque on the rotor and -torque on the parent body about the axis, so the housing
gets the reaction through the joint and rotor plus housing keep their angular momentum.
Give the rotor's inertia to its body, not to the joint's ``armature``: armature inertia
is driven by the relative acceleration only and takes its share of the torque without a
reaction on the housing.
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param

NEVER_S = 1e9  # switch_off_s default: the motor is never switched off [s]
_JOINT_TRANSMISSIONS = (int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT))


def kloss_torque(slip: float, breakdown_torque_nm: float, breakdown_slip: float) -> float:
    """Electromagnetic torque M_el(s) = 2 M_k s s_k / (s^2 + s_k^2) [N m] (Kloss)."""
    return 2.0 * breakdown_torque_nm * slip * breakdown_slip / (slip * slip + breakdown_slip * breakdown_slip)


def operating_slip(load_torque_nm: float, breakdown_torque_nm: float, breakdown_slip: float) -> float | None:
    """Slip [-] where M_el(s) = M_load on the stable branch s < s_k; None if M_load > M_k.

    s = s_k (M_k - sqrt(M_k^2 - M_load^2)) / M_load, evaluated as
    s_k M_load / (M_k + sqrt(M_k^2 - M_load^2)) (same value, no cancellation).
    """
    if load_torque_nm > breakdown_torque_nm:
        return None
    root = math.sqrt(breakdown_torque_nm**2 - load_torque_nm**2)
    return breakdown_slip * load_torque_nm / (breakdown_torque_nm + root)


class InductionMotor(ForceModel):
    """Kloss torque minus a resistance torque on the hinge of an unbalanced rotor."""

    PARAMS = (
        Param("actuator", "-", "<motor> actuator (gear 1) on the rotor's hinge joint", text=True),
        Param("supply_frequency_hz", "Hz", "supply frequency f", 50.0, minimum=0.0, exclusive=True),
        Param("pole_pairs", "-", "pole pairs p (an integer): w_s = 2 pi f / p", 1.0, minimum=1.0),
        Param("breakdown_torque_nm", "N m", "breakdown (pull-out) torque M_k", minimum=0.0, exclusive=True),
        Param("breakdown_slip", "-", "breakdown slip s_k, in (0, 1]", minimum=0.0, exclusive=True),
        Param("direction", "-", "+1 or -1: sense of the rotating field about the joint axis", 1.0),
        Param("load_torque_nm", "N m", "resistance torque M_load opposing the rotation", 0.0, minimum=0.0),
        Param("extra_torque_nm", "N m", "constant torque added to the drive while it is on, in its sense "
              "(a mismatch between two motors; may be negative)", 0.0),
        Param("extra_torque_from_s", "s", "time from which extra_torque_nm acts", 0.0),
        Param("load_smoothing_rad_s", "rad/s", "w_eps of the resistance torque M_load tanh(w / w_eps)", 0.1,
              minimum=0.0, exclusive=True),
        Param("initial_speed_hz", "Hz", "rotor speed at t = 0, in the field's sense (0: the rotor starts at "
              "rest); the body carrying it starts where the running machine is on average", 0.0, minimum=0.0),
        Param("switch_on_s", "s", "time the supply is switched on", 0.0),
        Param("switch_off_s", "s", f"time the supply is switched off ({NEVER_S:g} = never)", NEVER_S),
    )
    SIGNALS = (("speed_hz", "Hz"), ("angle_rad", "rad"), ("torque_nm", "N m"), ("slip", "-"))

    def __init__(self, name: str, params: dict, source: str = "<scene>"):
        super().__init__(name, params, source)
        self._require(0.0 < params["breakdown_slip"] <= 1.0, "breakdown_slip", "must be in (0, 1]")
        self._require(params["direction"] in (1.0, -1.0), "direction", "must be +1 or -1")
        self._require(float(params["pole_pairs"]).is_integer(), "pole_pairs", "must be a whole number")

    def _require(self, ok: bool, field: str, rule: str) -> None:
        if not ok:
            value = self.p[field]
            raise SceneError(f"{self.source}: <numeric name=\"vibro.{self.name}.{field}\" data=\"{value:g}\">: "
                             f"{field}={value:g} {rule}")

    # -- scene set-up -------------------------------------------------------------------
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        p = self.p
        self.aid = self.actuator_id(model, p["actuator"])
        self._check_actuator(model, self.aid)
        joint = int(model.actuator_trnid[self.aid, 0])
        self.model, self._joint = model, joint
        self._dof = int(model.jnt_dofadr[joint])
        self._qposadr = int(model.jnt_qposadr[joint])
        self._qvel, self._qpos, self._ctrl = data.qvel, data.qpos, data.ctrl
        self.omega_s = 2.0 * math.pi * p["supply_frequency_hz"] / p["pole_pairs"]  # w_s [rad/s]
        self._inv_omega_s = 1.0 / self.omega_s
        self._sign = float(p["direction"])
        self._two_mk_sk = 2.0 * p["breakdown_torque_nm"] * p["breakdown_slip"]  # [N m]
        self._sk2 = p["breakdown_slip"] ** 2
        self._load = float(p["load_torque_nm"])
        self._inv_eps = 1.0 / p["load_smoothing_rad_s"]  # [s/rad]
        # Supply on over a step whose mid-time lies in [on, off): switching at the nearest step
        # boundary, whatever the rounding of the accumulated data.time.
        half_dt = 0.5 * float(model.opt.timestep)
        self._on, self._off = float(p["switch_on_s"]) - half_dt, float(p["switch_off_s"]) - half_dt
        self._extra_from = float(p["extra_torque_from_s"]) - half_dt
        self._extra = float(p["extra_torque_nm"])

    def _check_actuator(self, model: mujoco.MjModel, aid: int) -> None:
        """A force-controlled actuator with gear 1 on a hinge, able to pass the largest torque."""
        problem = _actuator_problem(model, aid, self.p["breakdown_torque_nm"] + self.p["load_torque_nm"])
        if problem:
            raise SceneError(f"{self.source}: induction_motor {self.name!r}: <actuator name=\"{self.p['actuator']}\">: "
                             f"{problem}")

    def reset(self, data: mujoco.MjData) -> None:
        if self.p["initial_speed_hz"]:
            self._running_start(data)
        self.speed = self._sign * self._qvel.item(self._dof)  # w [rad/s]
        self.slip = (self.omega_s - self.speed) * self._inv_omega_s
        self.torque = 0.0

    def _running_start(self, data: mujoco.MjData) -> None:
        """Start at speed, skipping the run-up: the rotor turns at ``initial_speed_hz`` and the
        free body carrying it is moved by -m_w e / M (its unbalance m_w e, the mass M of the
        machine), so that the machine's centre of mass is where it is on average over a
        revolution: the free-body motion of the steady state (amplitude 2 m_w e / (m_k + 2 m_w)
        for two vibrators), not a jump of the centre of mass at full speed."""
        model = self.model
        self._qvel[self._dof] = self._sign * 2.0 * math.pi * self.p["initial_speed_hz"]
        rotor = int(model.jnt_bodyid[self._joint])
        root = int(model.body_rootid[rotor])
        free = [j for j in range(model.body_jntadr[root], model.body_jntadr[root] + model.body_jntnum[root])
                if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE] if root else []
        if not free:
            return   # a rotor on a fixed base: nothing moves
        arm = data.xipos[rotor] - data.xanchor[self._joint]
        axis = data.xaxis[self._joint]
        eccentricity = arm - (arm @ axis) * axis          # [m], from the shaft to the unbalance
        adr = int(model.jnt_qposadr[free[0]])
        data.qpos[adr:adr + 3] -= model.body_mass[rotor] * eccentricity / model.body_subtreemass[root]
        mujoco.mj_forward(model, data)

    # -- one step -----------------------------------------------------------------------
    def apply(self, data: mujoco.MjData) -> None:
        """Torque over the step from the rotor speed at its start (seed 001 eq. 38-39)."""
        sign = self._sign
        w = sign * self._qvel.item(self._dof)
        s = (self.omega_s - w) * self._inv_omega_s
        t = data.time
        on = self._on <= t < self._off
        m_el = self._two_mk_sk * s / (s * s + self._sk2) if on else 0.0
        extra = self._extra if on and t >= self._extra_from else 0.0
        self._ctrl[self.aid] = sign * (m_el + extra - self._load * math.tanh(w * self._inv_eps))
        self.speed, self.slip, self.torque = w, s, m_el

    def sample(self) -> tuple[float, ...]:
        """speed w / 2 pi [Hz], joint angle [rad], M_el [N m], slip [-] at the start of the step."""
        return (self.speed * (0.5 / math.pi), self._qpos.item(self._qposadr), self.torque, self.slip)

    def summary(self) -> dict:
        """Synchronous speed and the Kloss operating point for M_load alone (no joint damping)."""
        p = self.p
        s = operating_slip(p["load_torque_nm"], p["breakdown_torque_nm"], p["breakdown_slip"])
        sync_hz = p["supply_frequency_hz"] / p["pole_pairs"]
        return {
            "synchronous_speed_hz": sync_hz,
            "kloss_operating_slip": s,
            "kloss_operating_speed_hz": None if s is None else sync_hz * (1.0 - s),
            "kloss_starting_torque_nm": kloss_torque(1.0, p["breakdown_torque_nm"], p["breakdown_slip"]),
        }


def _actuator_problem(model: mujoco.MjModel, aid: int, torque_nm: float) -> str:
    """Why the actuator cannot carry the motor torque as ctrl = torque, or '' if it can."""
    if int(model.actuator_trntype[aid]) not in _JOINT_TRANSMISSIONS:
        return "the induction motor needs a joint transmission (joint=\"...\") on the rotor's hinge"
    joint = int(model.actuator_trnid[aid, 0])
    if model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_HINGE:
        kind = mujoco.mjtJoint(model.jnt_type[joint]).name.removeprefix("mjJNT_").lower()
        return f"joint {model.joint(joint).name!r} is a {kind} joint; the induction motor needs a hinge"
    if model.actuator_gear[aid, 0] != 1.0:
        return f"gear={model.actuator_gear[aid, 0]:g}; the induction motor needs gear=\"1\""
    plain = (model.actuator_dyntype[aid] == mujoco.mjtDyn.mjDYN_NONE
             and model.actuator_gaintype[aid] == mujoco.mjtGain.mjGAIN_FIXED
             and model.actuator_gainprm[aid, 0] == 1.0
             and model.actuator_biastype[aid] == mujoco.mjtBias.mjBIAS_NONE)
    if not plain:
        return "the induction motor needs a <motor> (force = ctrl: no dynamics, gain 1, no bias)"
    limits = (("ctrlrange", model.actuator_ctrllimited[aid], model.actuator_ctrlrange[aid]),
              ("forcerange", model.actuator_forcelimited[aid], model.actuator_forcerange[aid]),
              (f"actuatorfrcrange of joint {model.joint(joint).name!r}", model.jnt_actfrclimited[joint],
               model.jnt_actfrcrange[joint]))
    for what, limited, (lo, hi) in limits:
        if limited and (lo > -torque_nm or hi < torque_nm):
            return f"{what} [{lo:g}, {hi:g}] clips the motor torque (up to +-{torque_nm:g} N m = M_k + M_load)"
    return ""
