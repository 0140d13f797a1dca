"""A trough bottom of counterweighted elastic plates (seed 000 Part I §2.5, Fig. I.33, eq. I.65).

``configure`` replaces the trough's bottom box (``trough_bottom``, kept as the trough's reference
frame without colliding) by ``count`` plates ``trough_bottom_tile_i`` in a row along the trough,
``gap_m`` apart. Each plate is a body on a hinge about the trough's transverse axis (y) at
``hinge_fraction`` of its length from its upstream edge (1: its downstream edge, where it is
clamped to the frame), and carries a counterweight (a point mass ``counterweight_kg`` on an arm
``counterweight_arm_m`` downstream of the hinge and ``counterweight_drop_m`` below it, which does
not touch the load). The hinge's torsional stiffness puts the plate's natural rotational
frequency at a multiple of the exciting one (I.65),

    omega_plate = omega_exciter / n,   K = I omega_plate^2 - k_g,

I the plate's and counterweight's moment of inertia about the hinge and k_g = -M g z_c the
gravitational stiffness of their centre of mass z_c below it; ``springref`` levels the plates
under their own weight. On a frame vibrating with acceleration a(t) (trough axes) the plate's
rotation obeys the base-excited oscillator

    I theta'' + c theta' + (K + k_g) theta = -M (z_c a_x - x_c a_z),

so above its natural frequency (n > 1) the counterweight stays nearly still in space and the
plate swings about it: a counterweight moment M x_c > 0 (the counterweight outweighing the plate
on its arm) makes the plate's upstream part move in phase with the frame, adding to its normal
amplitude (the book's A = A_frame + A_plate); without one, the plate's own inertia makes it move
against the frame (the book's objection to a plain elastic working member).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.plugins.elastic.elastic_bottom import bottom_part, take_over_bottom
from vibro.errors import SceneError
from vibro.core.params import Param
from vibro.core.harmonics import harmonic

SPHERE = mujoco.mjtGeom.mjGEOM_SPHERE


def plate_hinge_inertia(length: float, width: float, thickness: float, density: float, hinge: float,
                        counterweight_kg: float, arm: float, drop: float) -> tuple[float, float, float, float]:
    """(mass M, moment of inertia I about the hinge, centre of mass x_c, z_c from the hinge) of
    one plate with its counterweight [kg, kg m^2, m, m]; ``hinge`` = fraction of the plate's
    length from its upstream edge, the plate's mid-plane through the hinge."""
    plate = density * length * width * thickness
    x_plate = (0.5 - hinge) * length                       # plate centre from the hinge (+x downstream)
    inertia = plate * ((length ** 2 + thickness ** 2) / 12.0 + x_plate ** 2) + counterweight_kg * (arm ** 2 + drop ** 2)
    mass = plate + counterweight_kg
    return mass, inertia, (plate * x_plate + counterweight_kg * arm) / mass, -counterweight_kg * drop / mass


class CounterweightedPlates(ForceModel):
    PARAMS = (
        Param("body", "-", "body of the trough (frame) that carries the plates", "trough", text=True),
        Param("count", "-", "plates in a row along the bottom", 10.0, minimum=1.0, integer=True),
        Param("gap_m", "m", "gap between neighbouring plates", 0.002, minimum=0.0),
        Param("thickness_m", "m", "plate thickness", 0.003, minimum=0.0, exclusive=True),
        Param("density_kg_m3", "kg/m^3", "plate density", 7850.0, minimum=0.0, exclusive=True),
        Param("hinge_fraction", "-", "hinge (clamp) line from the plate's upstream edge, in plate lengths", 1.0,
              minimum=0.0),
        Param("counterweight_kg", "kg", "counterweight of one plate", 2.0, minimum=0.0),
        Param("counterweight_arm_m", "m", "counterweight's distance downstream of the hinge (< 0: upstream)", 0.05),
        Param("counterweight_drop_m", "m", "counterweight's depth below the hinge", 0.015, minimum=0.0),
        Param("exciter_hz", "Hz", "frequency of the exciting force the plates are tuned to", 50.0,
              minimum=0.0, exclusive=True),
        Param("multiple", "-", "n of eq. I.65: plate frequency = exciter frequency / n", 2.0,
              minimum=0.0, exclusive=True),
        Param("damping_ratio", "-", "damping ratio of the plate's rotation", 0.05, minimum=0.0),
        Param("watch", "-", "plate whose rotation is sampled (0 = the first)", -1.0, integer=True),
    )
    SIGNALS = (("rotation_rad", "rad"), ("upstream_edge_normal_m", "m"))

    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        where = f"{self.source}: {self.name!r}"
        if not 0.0 <= p["hinge_fraction"] <= 1.0:
            raise SceneError(f"{where}: hinge_fraction = {p['hinge_fraction']:g} must be in [0, 1]")
        trough, old = take_over_bottom(spec, where, p["body"])
        half = np.array(old.size, dtype=float)
        count = int(round(p["count"]))
        length = (2 * half[0] - (count - 1) * p["gap_m"]) / count
        if length <= 0.0:
            raise SceneError(f"{where}: {count} plates with gap_m = {p['gap_m']:g} do not fit the "
                             f"{2 * half[0]:g} m bottom")
        self.length_m, self.width_m = length, 2 * half[1]
        t = p["thickness_m"]
        self.mass_kg, self.inertia_kgm2, self.x_c, self.z_c = plate_hinge_inertia(
            length, self.width_m, t, p["density_kg_m3"], p["hinge_fraction"], p["counterweight_kg"],
            p["counterweight_arm_m"], p["counterweight_drop_m"])
        self.plate_hz = p["exciter_hz"] / p["multiple"]
        omega = 2.0 * math.pi * self.plate_hz
        self.gravity_stiffness = -self.mass_kg * 9.81 * self.z_c      # k_g = -M g z_c (level trough)
        stiffness = self.inertia_kgm2 * omega ** 2 - self.gravity_stiffness
        if stiffness <= 0.0:
            raise SceneError(f"{where}: multiple = {p['multiple']:g} asks for {self.plate_hz:g} Hz, below the "
                             "counterweight's own pendulum frequency")
        self.stiffness_nm_rad = stiffness
        machine = spec.find_default("machine") or spec.default
        top = np.array(old.pos, dtype=float) + np.array([-half[0], 0.0, half[2]])   # upstream end, top face
        hinge = p["hinge_fraction"] * length
        self.joints = []
        for i in range(count):
            upstream = i * (length + p["gap_m"])
            body, geom = bottom_part(spec, trough, old, f"{self.name}_{i}", top + np.array([upstream + hinge, 0.0, -t / 2]))
            geom.name, geom.pos, geom.size = f"trough_bottom_tile_{i}", [length / 2 - hinge, 0.0, 0.0], [length / 2, half[1], t / 2]
            body.mass, body.explicitinertial = self.mass_kg, True
            body.ipos = [self.x_c, 0.0, self.z_c]
            body.fullinertia = self._inertia_about_centre(t, p)
            joint = body.add_joint(name=f"{self.name}_hinge_{i}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
            joint.stiffness = [stiffness, 0.0, 0.0]
            joint.damping = [2.0 * p["damping_ratio"] * self.inertia_kgm2 * omega, 0.0, 0.0]
            if p["counterweight_kg"] > 0:
                body.add_geom(name=f"{self.name}_counterweight_{i}", type=SPHERE, size=[0.01, 0, 0],
                              pos=[p["counterweight_arm_m"], 0.0, -p["counterweight_drop_m"]], default=machine,
                              rgba=[0.3, 0.3, 0.32, 1])
            self.joints.append(joint.name)
        self.hinge_to_upstream_m = hinge

    def _inertia_about_centre(self, t: float, p: dict) -> list[float]:
        """Full inertia (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the body's centre of mass, trough axes:
        the plate's box and the counterweight's point mass by the parallel-axis theorem. I_yy (the
        hinge axis) is the one the plate's rotation feels."""
        plate = p["density_kg_m3"] * self.length_m * self.width_m * t
        masses = np.array([plate, p["counterweight_kg"]])
        xs = np.array([(0.5 - p["hinge_fraction"]) * self.length_m, p["counterweight_arm_m"]]) - self.x_c
        zs = np.array([0.0, -p["counterweight_drop_m"]]) - self.z_c
        a, b = self.length_m, self.width_m
        own = plate / 12.0 * np.array([b * b + t * t, a * a + t * t, a * a + b * b])
        return [own[0] + float(masses @ zs ** 2), own[1] + float(masses @ (xs ** 2 + zs ** 2)),
                own[2] + float(masses @ xs ** 2), 0.0, -float(masses @ (xs * zs)), 0.0]

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        ids = [model.joint(name).id for name in self.joints]
        self._qadr = np.array([model.jnt_qposadr[j] for j in ids])
        # level the plates under gravity in the (possibly tilted) trough: springref = tau_g / K
        trough = model.body(self.p["body"]).id
        scratch = mujoco.MjData(model)
        mujoco.mj_kinematics(model, scratch)
        g = scratch.xmat[trough].reshape(3, 3).T @ model.opt.gravity
        torque = self.mass_kg * (self.z_c * g[0] - self.x_c * g[2])       # (r_c x M g)_y
        for j in ids:
            model.qpos_spring[model.jnt_qposadr[j]] = -torque / model.jnt_stiffness[j]
        watch = int(round(self.p["watch"]))
        self._watch = self._qadr[watch if watch >= 0 else len(ids) // 2]
        self._qpos = data.qpos

    def apply(self, data: mujoco.MjData) -> None:
        """No force of its own: the plates are MuJoCo's hinges."""

    def sample(self) -> tuple[float, ...]:
        theta = float(self._qpos[self._watch])
        return (theta, self.hinge_to_upstream_m * math.sin(theta))   # z of the upstream edge: -x theta, x < 0

    def summary(self) -> dict:
        return {"plate_frequency_hz": float(self.plate_hz), "plate_mass_kg": float(self.mass_kg),
                "plate_inertia_kgm2": float(self.inertia_kgm2), "hinge_stiffness_nm_rad": float(self.stiffness_nm_rad),
                "counterweight_moment_kgm": float(self.mass_kg * self.x_c)}

    def report(self, rec, seg: slice, dt: float, frequency_hz: float, frame_normal: np.ndarray | None) -> dict:
        """The watched plate's first harmonics over ``seg``: rotation, and the normal motion of its
        upstream edge relative to the frame and in space (with the frame's ``frame_normal``)."""
        theta = harmonic(rec[f"{self.name}.rotation_rad"][seg], dt, frequency_hz)
        edge = harmonic(rec[f"{self.name}.upstream_edge_normal_m"][seg], dt, frequency_hz)
        out = dict(self.summary(), rotation_amplitude_rad=abs(theta),
                   edge_relative_amplitude_mm=abs(edge) * 1e3)
        if frame_normal is not None:
            frame = harmonic(frame_normal[seg], dt, frequency_hz)
            out["frame_normal_amplitude_mm"] = abs(frame) * 1e3
            out["edge_total_amplitude_mm"] = abs(frame + edge) * 1e3
            out["edge_phase_to_frame_deg"] = math.degrees(np.angle(edge / frame)) if abs(frame) > 0 else None
        return out
