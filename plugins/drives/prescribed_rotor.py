"""A rotor driven at a prescribed speed and phase by a stiff speed-and-angle servo.

For measurements that hold the rotors' motion fixed, e.g. the vibrational torques behind
the synchronizing torque of two vibrators (seed 001 section 3, ref. [27]): the servo torque
needed to keep angle = direction * (2 pi f t + phase) is the torque the machine's motion
exerts on the rotor, with the sign reversed. Gains from the servo bandwidth and the rotor's
inertia about its joint: k_p = J w_b^2, k_d = 2 J w_b (critically damped).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param


class PrescribedRotor(ForceModel):
    PARAMS = (
        Param("actuator", "-", "the <motor> on the rotor's hinge", text=True),
        Param("speed_hz", "Hz", "prescribed rotor speed", minimum=0.0, exclusive=True),
        Param("phase_deg", "deg", "rotor angle at t = 0", 0.0),
        Param("direction", "-", "sense of rotation about the joint axis (+1 or -1)", 1.0),
        Param("bandwidth_hz", "Hz", "servo bandwidth (keep well below 1 / (2 pi timestep))", 100.0,
              minimum=0.0, exclusive=True),
    )
    SIGNALS = (("speed_hz", "Hz"), ("angle_rad", "rad"), ("torque_nm", "N m"))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.aid = self.actuator_id(model, self.p["actuator"])
        if int(model.actuator_trntype[self.aid]) != int(mujoco.mjtTrn.mjTRN_JOINT):
            raise SceneError(f"{self.source}: <actuator name=\"{self.p['actuator']}\">: prescribed_rotor "
                             "needs a joint actuator on the rotor's hinge")
        if self.p["direction"] not in (1.0, -1.0):
            raise SceneError(f"{self.source}: {self.name}.direction={self.p['direction']:g} must be +1 or -1")
        joint = int(model.actuator_trnid[self.aid, 0])
        self.qadr, self.vadr = int(model.jnt_qposadr[joint]), int(model.jnt_dofadr[joint])
        inertia = _joint_inertia(model, self.vadr)
        wb = 2.0 * math.pi * self.p["bandwidth_hz"]
        self.kp, self.kd = inertia * wb * wb, 2.0 * inertia * wb
        self.omega = self.p["direction"] * 2.0 * math.pi * self.p["speed_hz"]
        self.phase = self.p["direction"] * math.radians(self.p["phase_deg"])
        self._qpos, self._qvel, self._ctrl = data.qpos, data.qvel, data.ctrl
        self.torque = 0.0

    def reset(self, data: mujoco.MjData) -> None:
        """Start on the prescribed motion (the loop's next mj_step1 recomputes the kinematics)."""
        data.qpos[self.qadr] = self.phase
        data.qvel[self.vadr] = self.omega
        self.angle, self.speed, self.torque = self.phase, self.omega, 0.0

    def apply(self, data: mujoco.MjData) -> None:
        t = data.time
        angle = self._qpos[self.qadr]
        speed = self._qvel[self.vadr]
        self.angle, self.speed = float(angle), float(speed)
        self.torque = self.kp * (self.phase + self.omega * t - self.angle) + self.kd * (self.omega - self.speed)
        self._ctrl[self.aid] = self.torque

    def sample(self) -> tuple[float, ...]:
        direction = self.p["direction"]
        return (direction * self.speed / (2.0 * math.pi), self.angle, direction * self.torque)


def _joint_inertia(model: mujoco.MjModel, dof: int) -> float:
    """Inertia seen by one dof at qpos0 (diagonal of the joint-space inertia) [kg m^2]."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    return float(full[dof, dof])
