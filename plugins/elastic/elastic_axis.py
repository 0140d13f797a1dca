"""An elastic system turned against the exciting force (seed 000 Part I §1.4.6, Fig. I.21).

The working member sits on its exciter through two slide joints: one along the springs' axis
a-a (longitudinal) and one across it in the vibration plane (transverse). ``configure`` turns
both joints by ``angle_deg`` (alpha, about the plane's normal) against their axes as written in
the scene (there, the longitudinal one lies along the force b-b) and gives them the stiffness
and damping that put the longitudinal and transverse vibrations of the two-mass system at
``longitudinal_hz`` and ``transverse_hz``: k = m_r (2 pi f)^2, c = 2 zeta sqrt(k m_r), with the
reduced mass m_r = m1 m2 / (m1 + m2) of the working member and the body carrying it.

alpha = 0 gives rectilinear vibration along the force; alpha != 0 elliptical; a transverse
frequency half the longitudinal one, under a force with a second harmonic (the half-wave
electromagnet), the eight-shaped path. No force of its own.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param


class ElasticAxis(ForceModel):
    PARAMS = (
        Param("longitudinal_joint", "-", "slide joint along the springs' axis", "spring_longitudinal", text=True),
        Param("transverse_joint", "-", "slide joint across it, in the vibration plane", "spring_transverse", text=True),
        Param("angle_deg", "deg", "alpha: the springs' axis turned against the force", 0.0),
        Param("longitudinal_hz", "Hz", "natural frequency of the longitudinal vibration", minimum=0.0, exclusive=True),
        Param("transverse_hz", "Hz", "natural frequency of the transverse vibration", minimum=0.0, exclusive=True),
        Param("damping_ratio", "-", "damping ratio of both", 0.03, minimum=0.0),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        where = f"{self.source}: {self.name!r}"
        joints = [spec.joint(p[k]) for k in ("longitudinal_joint", "transverse_joint")]
        for key, joint in zip(("longitudinal_joint", "transverse_joint"), joints):
            if joint is None or joint.type != mujoco.mjtJoint.mjJNT_SLIDE:
                raise SceneError(f"{where}: no slide <joint name=\"{p[key]}\"> ({key})")
        body = joints[0].parent
        if joints[1].parent.name != body.name:
            raise SceneError(f"{where}: both joints must belong to one body, got {body.name!r} and "
                             f"{joints[1].parent.name!r}")
        longitudinal, transverse = (np.array(j.axis, dtype=float) / np.linalg.norm(j.axis) for j in joints)
        normal = np.cross(longitudinal, transverse)
        if abs(longitudinal @ transverse) > 1e-9 or np.linalg.norm(normal) < 1e-9:
            raise SceneError(f"{where}: the two joints' axes must be perpendicular")
        normal /= np.linalg.norm(normal)
        alpha = math.radians(p["angle_deg"])
        from scipy.spatial.transform import Rotation   # (0.4 s to import: only where a scene has this model)

        rotate = Rotation.from_rotvec(alpha * normal).as_matrix()
        joints[0].axis, joints[1].axis = rotate @ longitudinal, rotate @ transverse
        m1, m2 = body.mass, body.parent.mass
        if not (m1 > 0 and m2 > 0):
            raise SceneError(f"{where}: the bodies {body.name!r} and {body.parent.name!r} need explicit masses")
        self.reduced_mass_kg = m1 * m2 / (m1 + m2)
        for joint, key in zip(joints, ("longitudinal_hz", "transverse_hz")):
            k = self.reduced_mass_kg * (2.0 * math.pi * p[key]) ** 2
            joint.stiffness = [k, 0.0, 0.0]
            joint.damping = [2.0 * p["damping_ratio"] * math.sqrt(k * self.reduced_mass_kg), 0.0, 0.0]

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Nothing to bind: the springs are the joints' own."""

    def apply(self, data: mujoco.MjData) -> None:
        """No force of its own."""

