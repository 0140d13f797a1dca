"""One operator's hand and arm holding a tool's handle: the lumped ISO 10068 model in MuJoCo.

``configure`` writes, for each direction x, y, z of the tool's frame, the arm of
``vibro.references.hand_arm_model`` into the scene (values from the parameter file, one set per direction):

- m0, m1, m2 as nested bodies on slide joints along that direction: m0 on the ground through
  k0, c0 (joint stiffness and damping), m1 on m0 through k1, c1, m2 on m1 through k2, c2
  (a child's slide coordinate is its displacement relative to its parent);
- the palm and finger contacts k3, c3 (m1 - handle) and k4, c4 (m2 - handle) as fixed tendons
  whose length is the handle's displacement minus the arm mass's, W_i - x_j, with
  W = x + phi x r (seed 002 eq. 2-7, linear in the tool's joints: exact for small motion);
- the contact masses m3 + m4 as the armature of a fixed tendon of length W_i: kinetic energy
  (m3 + m4) W_i'^2 / 2, the exact contribution of a mass riding on the handle in direction i
  (seed 002 eq. 9-10 are its diagonal terms).

The tool body must be a child of the world, unrotated, with its centre of mass at its origin,
and carry three slide joints along x, y, z and three hinge joints about x, y, z (the model is
linear about that pose). No force is applied by this model: MuJoCo's passive forces are the arm.
Signals: displacement, velocity and acceleration of each reference point (handle, m2, m1, m0 as
in seed 002 Table 1) in each direction; the acceleration is that of the previous step's state
(MuJoCo computes it in mj_step2), one time step behind the other two.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.references.hand_arm_model import AXES, handle_jacobian, read_parameters
from vibro.core.params import Param

SLIDE, HINGE = mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE
POINTS = ("handle", "m2", "m1", "m0")       # reference points, handle -> shoulder
DEFAULT_PARAMETERS = "../mjcf/hand_arm_parameters.toml"


class HandArm(ForceModel):
    PARAMS = (
        Param("tool", "-", "body of the hand-held tool", "tool", text=True),
        Param("handle", "-", "site on the tool where the hand grips", "handle", text=True),
        Param("parameters", "-", "parameter file (TOML, relative to the scene's folder)", DEFAULT_PARAMETERS,
              text=True),
        Param("arm_direction", "-", "direction from the handle towards the shoulder (drawing only)",
              "0 0 -1", text=True),
        Param("segment_m", "m", "spacing of the drawn arm masses", 0.1, minimum=0.0, exclusive=True),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        where = f"{self.source}: {self.name!r}"
        path = Path(self.source).parent / self.p["parameters"]
        self.sets = read_parameters(path)
        tool = spec.body(self.p["tool"])
        if tool is None:
            raise SceneError(f"{where}: no <body name=\"{self.p['tool']}\"> for the tool")
        site = spec.site(self.p["handle"])
        if site is None:
            raise SceneError(f"{where}: no <site name=\"{self.p['handle']}\"> for the handle")
        joints = self._tool_joints(tool, where)
        self.offset = np.array(site.pos, dtype=float)          # r: handle from the centre of mass [m]
        jac = handle_jacobian(self.offset)
        direction = np.array(self._vector(self.p["arm_direction"], "arm_direction", where))
        direction /= np.linalg.norm(direction)
        handle_world = np.array(tool.pos, dtype=float) + self.offset
        self.points = {}
        for i, axis in enumerate(AXES):
            p = self.sets[axis]
            parent, parent_pos, chain = spec.worldbody, np.zeros(3), []
            for j in (0, 1, 2):
                if j == 0 and not p.has_m0:
                    continue
                pos = handle_world + (3 - j) * self.p["segment_m"] * direction
                body = parent.add_body(name=f"{self.name}_{axis}_m{j}", pos=pos - parent_pos)
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.012 - 0.002 * j, 0, 0],
                              contype=0, conaffinity=0, density=0, group=1, rgba=[0.85, 0.65, 0.55, 1])
                body.mass, body.inertia, body.explicitinertial = p.m[j], [1e-8] * 3, True
                joint = body.add_joint(name=f"{self.name}_{axis}_m{j}", type=SLIDE, axis=np.eye(3)[i])
                joint.stiffness = [p.k[j], 0.0, 0.0]
                joint.damping = [p.c[j], 0.0, 0.0]
                chain.append(joint.name)
                parent, parent_pos = body, pos
            coefficients = dict(zip(joints, jac[i]))
            self._tendon(spec, f"{self.name}_{axis}_contact", coefficients, {}).armature = p.contact_mass_kg
            palm = {name: -1.0 for name in chain[:-1]}                 # m1's absolute displacement
            fingers = {name: -1.0 for name in chain}                   # m2's
            self._tendon(spec, f"{self.name}_{axis}_palm", coefficients, palm, p.k[3], p.c[3])
            self._tendon(spec, f"{self.name}_{axis}_fingers", coefficients, fingers, p.k[4], p.c[4])
            self.points[axis] = {"handle": coefficients, "m2": fingers, "m1": palm}
            if p.has_m0:
                self.points[axis]["m0"] = {chain[0]: -1.0}
        self.SIGNALS = tuple((f"{point}_{axis}_{kind}", unit) for axis in AXES for point in POINTS
                             if point in self.points[axis]
                             for kind, unit in (("m", "m"), ("m_s", "m/s"), ("m_s2", "m/s^2")))

    def _tool_joints(self, tool, where: str) -> list[str]:
        """The tool's joint names in the order x, y, z, phi_x, phi_y, phi_z, or a clear error."""
        if tool.parent.name != "world":
            raise SceneError(f"{where}: the tool body {tool.name!r} must be a child of <worldbody>")
        if not np.allclose(tool.quat, [1, 0, 0, 0]):
            raise SceneError(f"{where}: the tool body {tool.name!r} must not be rotated (quat {list(tool.quat)})")
        if tool.explicitinertial and not np.allclose(tool.ipos, 0.0):
            raise SceneError(f"{where}: the tool body's centre of mass must be at its origin, got {list(tool.ipos)}")
        joints = list(tool.joints)
        expected = [(SLIDE, a) for a in range(3)] + [(HINGE, a) for a in range(3)]
        found = [(j.type, int(np.argmax(np.abs(j.axis)))) for j in joints]
        if len(joints) != 6 or found != expected or any(not np.allclose(j.pos, 0.0) for j in joints):
            raise SceneError(f"{where}: the tool body {tool.name!r} needs slide joints along x, y, z and then "
                             f"hinge joints about x, y, z at its origin; it has "
                             f"{[(j.name, 'slide' if j.type == SLIDE else 'hinge', list(j.axis)) for j in joints]}")
        for j in joints:
            if not j.name:
                raise SceneError(f"{where}: every joint of the tool body {tool.name!r} needs a name")
        return [j.name for j in joints]

    @staticmethod
    def _tendon(spec, name: str, tool: dict, arm: dict, stiffness: float = 0.0, damping: float = 0.0):
        tendon = spec.add_tendon(name=name)
        for joint, coef in list(tool.items()) + list(arm.items()):
            if coef != 0.0:
                tendon.wrap_joint(joint, float(coef))
        tendon.stiffness = [stiffness, 0.0, 0.0]
        tendon.damping = [damping, 0.0, 0.0]
        tendon.springlength = [0.0, 0.0]
        return tendon

    @staticmethod
    def _vector(text: str, name: str, where: str) -> list[float]:
        try:
            values = [float(v) for v in text.split()]
        except ValueError:
            values = []
        if len(values) != 3 or not any(values):
            raise SceneError(f"{where}: {name} = {text!r} must be three numbers, not all 0")
        return values

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        rows_q, rows_v = [], []
        for axis in AXES:
            for point in POINTS:
                if point not in self.points[axis]:
                    continue
                row_q, row_v = np.zeros(model.nq), np.zeros(model.nv)
                for joint, coef in self.points[axis][point].items():
                    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint)
                    row_q[model.jnt_qposadr[jid]] += coef
                    row_v[model.jnt_dofadr[jid]] += coef
                sign = 1.0 if point == "handle" else -1.0     # the arm rows hold -x_j
                rows_q.append(sign * row_q)
                rows_v.append(sign * row_v)
        self._pos, self._vel = np.array(rows_q), np.array(rows_v)
        self._qpos, self._qvel, self._qacc = data.qpos, data.qvel, data.qacc

    def apply(self, data: mujoco.MjData) -> None:
        """No force: the arm is MuJoCo's joints and tendons."""

    def sample(self) -> np.ndarray:
        pos, vel, acc = self._pos @ self._qpos, self._vel @ self._qvel, self._vel @ self._qacc
        return np.column_stack((pos, vel, acc)).ravel()

    def reference_points(self) -> dict[str, list[str]]:
        """Reference point -> the directions it is recorded in, handle -> shoulder."""
        return {point: [a for a in AXES if point in self.points[a]] for point in POINTS
                if any(point in self.points[a] for a in AXES)}
