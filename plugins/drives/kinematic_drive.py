"""A prescribed harmonic trough motion: amplitude A, frequency f, vibration angle beta, tilt alpha.

The trough is a rigid body moving in translation, s(t) = A E(t / T) sin(w t) along the
direction at beta to its bottom (in its x-z plane), E the run-up of length T = ``ramp_s`` (the
engine schema's formula ``run_up``, a quintic smoothstep from 0 to 1: displacement, velocity and
acceleration continuous, the trough at rest at t = 0; E = 1 from T on). Without it (ramp_s = 0)
the trough would start at its full velocity A w while the load rests on it: a load that nothing
slows keeps that start for ever (a free-rolling sphere's K = x' + 2/5 r w_y drifts at
5/7 A w cos beta). The scene keeps the trough fixed and the load is simulated in the trough's
frame: each free body gets the inertial force -m a(t), with a(t) = -A w^2 W(t) (cos beta, 0,
sin beta) in trough axes, W = sin(w t) once the run-up is over (the formula ``ramped_wave``
during it; the particles of the native engine vibro.dem get it as the engine's frame
acceleration, inside its step). For a translating rigid trough
this is exact (the frame is uniformly accelerated), velocities are relative to the trough,
and contacts with the fixed trough cost less than with a moving body. Parts of the trough that
move relative to it on their own joints (the tiles of an elastic bottom, a hinged plate) get the
same inertial field: generalized force -m J_c^T a, J_c the Jacobian of the trough subtree's
centre of mass (exact for any joints, as MuJoCo's gravity is). The tilt rotates the trough body about its y axis so that
+x runs downhill for alpha > 0.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param
from vibro.plugins.load import engine_schema

#: The default run-up [s]: 5 periods at 50 Hz. Any run-up from rest takes away the start's velocity
#: A w (what a load that nothing slows would keep); 0.1 s keeps the run-up's extra acceleration
#: (at most 3.75 / (w T) of A w^2: 12 % at 50 Hz, 24 % at 25 Hz) small, and is short beside the
#: 1 s and longer runs, whose transport figures come from the steady window after it.
RAMP_S = 0.1
_run_up = engine_schema.formula("run_up")
_ramped_wave = engine_schema.formula("ramped_wave")


class KinematicDrive(ForceModel):
    PARAMS = (
        Param("amplitude_m", "m", "amplitude A of the trough's harmonic motion", 0.0004, minimum=0.0),
        Param("frequency_hz", "Hz", "vibration frequency f", 50.0, minimum=0.0, exclusive=True),
        Param("angle_deg", "deg", "vibration angle beta between the motion and the trough bottom", 30.0),
        Param("tilt_deg", "deg", "trough tilt alpha; > 0: the discharge end lower", 0.0),
        Param("ramp_s", "s", "run-up: the amplitude rises smoothly from 0 to A over this time from t = 0 (the "
              "trough starts from rest; 0: at its full velocity A w)", RAMP_S, minimum=0.0),
        Param("trough", "-", "the static body of the trough", "trough", text=True),
    )
    ADDS_APPLIED_FORCES = True
    SIGNALS = (("displacement_along_m", "m"), ("displacement_normal_m", "m"))

    def configure(self, spec: mujoco.MjSpec) -> None:
        body = spec.body(self.p["trough"])
        if body is None:
            raise SceneError(f"{self.source}: {self.name!r}: no <body name=\"{self.p['trough']}\"> to drive")
        half = math.radians(self.p["tilt_deg"]) / 2.0  # rotation about +y by alpha tips +x down
        body.quat = [math.cos(half), 0.0, math.sin(half), 0.0]

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, self.p["trough"])
        if model.body_weldid[tid] != 0:  # moves with some joint
            raise SceneError(f"{self.source}: {self.name!r}: body {self.p['trough']!r} must be fixed "
                             "(no joints) for a kinematic drive")
        free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
        first = int(model.jnt_dofadr[free[0]]) if free.size else 0
        self.masses = model.body_mass[model.jnt_bodyid[free]][:, None]
        if free.size and np.all(np.diff(model.jnt_dofadr[free]) == 6):  # one block of free bodies: a view
            self.translations = data.qfrc_applied[first:first + 6 * free.size].reshape(free.size, 6)[:, :3]
        else:
            self.translations = None
            self.dofs = model.jnt_dofadr[free][:, None] + np.arange(3)      # translational dofs
        self.attached = any(_descends_from(model, int(model.jnt_bodyid[j]), tid) for j in range(model.njnt)
                            if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE)
        # nothing to push (a bed on the native engine takes the field inside its step): the step
        # loop then clears no applied forces for this model
        self.pushes = bool(free.size) or self.attached
        self.ADDS_APPLIED_FORCES = self.pushes
        self.attached_mass = float(model.body_subtreemass[tid])
        self._jac = np.zeros((3, model.nv))
        self.model = model
        self.omega = 2.0 * math.pi * self.p["frequency_hz"]
        beta = math.radians(self.p["angle_deg"])
        self.cos_beta, self.sin_beta = math.cos(beta), math.sin(beta)
        self.trough_id = tid
        self._qfrc = data.qfrc_applied
        self.ramp_s = float(self.p["ramp_s"])
        self.s = 0.0

    def reset(self, data: mujoco.MjData) -> None:
        frame = data.xmat[self.trough_id].reshape(3, 3)                      # trough axes in world
        self.direction = frame @ np.array([self.cos_beta, 0.0, self.sin_beta])
        self.s = 0.0
        # particles of the native engine get the same field, A w^2 sin(w t) d, inside its step
        from vibro.plugins.load import dem

        for instance in dem.instances(self.model):
            engine = dem.engine(self.model, data, instance)
            engine.frame_acceleration(amplitude=self.p["amplitude_m"] * self.omega**2 * self.direction,
                                      omega=self.omega, ramp_s=self.ramp_s)

    def wave(self, t: float) -> float:
        """W(t): the trough's acceleration along the motion direction is -A w^2 W(t)."""
        sine = math.sin(self.omega * t)
        if t >= self.ramp_s:           # past the run-up (the formula's guard, without its cost)
            return sine
        return _ramped_wave(sine, math.cos(self.omega * t), self._run_up_share(t), self.omega * self.ramp_s)

    def acceleration(self, t: float) -> float:
        """Trough acceleration along the motion direction at time t [m/s^2]."""
        return -self.p["amplitude_m"] * self.omega**2 * self.wave(t)

    def displacement(self, t: float) -> float:
        """Trough displacement along the motion direction at time t [m]: A E(t / T) sin(w t)."""
        sine = self.p["amplitude_m"] * math.sin(self.omega * t)
        return sine if t >= self.ramp_s else sine * _run_up(self._run_up_share(t))

    def _run_up_share(self, t: float) -> float:
        """u = t / T of the run-up, from 0 (before it) (used only while t < T)."""
        return max(t, 0.0) / self.ramp_s

    def apply(self, data: mujoco.MjData) -> None:
        self.s = self.displacement(data.time)
        if not self.pushes:
            return
        inertial = -self.acceleration(data.time) * self.direction           # -a(t) per unit mass
        if self.translations is not None:
            self.translations += self.masses * inertial
        else:
            self._qfrc[self.dofs] += self.masses * inertial
        if self.attached:          # parts moving on the trough: -m J_c^T a
            mujoco.mj_jacSubtreeCom(self.model, data, self._jac, self.trough_id)
            self._qfrc += (self.attached_mass * inertial) @ self._jac

    def sample(self) -> tuple[float, ...]:
        return (self.s * self.cos_beta, self.s * self.sin_beta)

    def lab_displacement(self) -> np.ndarray:
        """The trough's displacement in the lab at the current step [m] (world axes)."""
        return self.s * self.direction

    def summary(self) -> dict:
        return {"drive_amplitude_mm": self.p["amplitude_m"] * 1e3, "drive_frequency_hz": self.p["frequency_hz"],
                "vibration_angle_deg": self.p["angle_deg"], "tilt_deg": self.p["tilt_deg"], "drive_ramp_s": self.ramp_s}


def _descends_from(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    """True if ``body`` is ``ancestor``'s descendant (not ``ancestor`` itself)."""
    while body > 0:
        body = int(model.body_parentid[body])
        if body == ancestor:
            return True
    return False
