"""Scenes generated from a few design numbers (MjSpec), for studies and checks.

``two_mass`` builds the textbook two-mass resonant machine: a trough and a
reactive mass on slide joints along the exciter axis, joined by a spring (a
spatial tendon) and driven by a force model between an armature site on the
trough and a stator site on the reactive mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from vibro.core import params


@dataclass(kw_only=True)
class TwoMassDesign:
    """Design numbers of a two-mass machine (SI units)."""

    trough_mass_kg: float = 15.0
    reactive_mass_kg: float = 35.0
    stiffness_n_m: float = 1.0e6
    damping_n_s_m: float = 0.0
    suspension_stiffness_n_m: float = 0.0   # reactive mass to ground; 0 = free along the axis
    angle_deg: float = 20.0                 # exciter axis to horizontal (beta)
    gap_m: float = 0.0025                   # armature-stator distance at rest
    gravity: bool = False
    stop_m: float = 0.0                     # travel of the armature either way before it hits (0: no stop)
    timestep_s: float = 1e-4
    exciter: str = "harmonic_force"
    exciter_params: dict = field(default_factory=dict)

    @property
    def reduced_mass_kg(self) -> float:
        return self.trough_mass_kg * self.reactive_mass_kg / (self.trough_mass_kg + self.reactive_mass_kg)

    def natural_frequency_hz(self) -> float:
        """sqrt(k (1/m1 + 1/m2)) / (2 pi) for a free reactive mass [Hz]."""
        return math.sqrt(self.stiffness_n_m / self.reduced_mass_kg) / (2 * math.pi)

    def validate(self) -> None:
        for name in ("trough_mass_kg", "reactive_mass_kg", "stiffness_n_m", "gap_m", "timestep_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"TwoMassDesign.{name}={getattr(self, name)!r} must be > 0")


def stiffness_for(frequency_hz: float, trough_mass_kg: float, reactive_mass_kg: float) -> float:
    """Spring stiffness that tunes the two-mass machine to ``frequency_hz`` [N/m]."""
    mu = trough_mass_kg * reactive_mass_kg / (trough_mass_kg + reactive_mass_kg)
    return mu * (2 * math.pi * frequency_hz) ** 2


def two_mass(design: TwoMassDesign) -> mujoco.MjSpec:
    """MjSpec of the two-mass machine; the exciter is the force-model instance ``magnet``."""
    design.validate()
    beta = math.radians(design.angle_deg)
    axis = np.array([math.cos(beta), 0.0, math.sin(beta)])
    spec = mujoco.MjSpec()
    spec.modelname = "two_mass"
    spec.option.timestep = design.timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0, 0, -9.81 if design.gravity else 0.0]
    frame_quat = _quat_z_to(axis)
    reactive = _slider(spec, "reactive_mass", design.reactive_mass_kg, [0, 0, 0.3], axis,
                       design.suspension_stiffness_n_m)
    trough = _slider(spec, "trough", design.trough_mass_kg, [0, 0, 0.3] + 0.1 * axis, axis, 0.0)
    reactive.add_site(name="stator", pos=0.05 * axis, quat=frame_quat)
    trough.add_site(name="armature", pos=(design.gap_m - 0.05) * axis, quat=frame_quat)
    reactive.add_site(name="spring_base", pos=[0, 0, 0])
    trough.add_site(name="spring_top", pos=[0, 0, 0])
    spring = spec.add_tendon(name="spring", stiffness=[design.stiffness_n_m, 0, 0], damping=[design.damping_n_s_m, 0, 0])
    spring.wrap_site("spring_base")
    spring.wrap_site("spring_top")
    if design.stop_m > 0:
        _add_stop(spec, design.stop_m)
    spec.add_actuator(name="magnet", target="armature", refsite="stator",
                      trntype=mujoco.mjtTrn.mjTRN_SITE, gear=[0, 0, 1, 0, 0, 0])
    spec.add_text(name=params.custom_name("magnet", "plugin"), data=design.exciter)
    for name, value in design.exciter_params.items():
        if isinstance(value, str):
            spec.add_text(name=params.custom_name("magnet", name), data=value)
        else:
            spec.add_numeric(name=params.custom_name("magnet", name), data=[float(value)])
    return spec


def _add_stop(spec: mujoco.MjSpec, travel: float) -> None:
    """A limited tendon between the two masses: a mechanical stop at +-travel of relative motion."""
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    length = float(data.ten_length[model.tendon("spring").id])
    stop = spec.add_tendon(name="stop", limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                           range=[length - travel, length + travel], solref_limit=[0.001, 1.0])
    stop.wrap_site("spring_base")
    stop.wrap_site("spring_top")


def _slider(spec: mujoco.MjSpec, name: str, mass: float, pos, axis, stiffness: float):
    body = spec.worldbody.add_body(name=name, pos=list(pos))
    body.add_joint(name=f"{name}_slide", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis), stiffness=[stiffness, 0, 0])
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.05, 0.05], contype=0, conaffinity=0, mass=mass)
    return body


def _quat_z_to(axis: np.ndarray) -> list[float]:
    """Quaternion (wxyz) turning the z axis onto ``axis``."""
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, np.asarray(axis, dtype=float))
    return quat.tolist()

