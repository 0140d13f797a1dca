"""Manufacturing and installation errors of the exciting force (seed 000 Part I §1.4, Fig. I.2, I.11).

``configure`` moves the line of the exciting force of an actuator with a site transmission
(the electromagnet's armature site on the working member and its stator refsite):

- eccentricities e_x, e_y, e_z [m]: the force's application point on the working member (WM)
  is shifted by e, given in the WM body's frame (the armature site moves, and the stator site
  with it, so the gap stays);
- angular errors theta0, psi0, phi0 [rad]: the WM's axes are turned against the ideal ones by
  the small rotation (theta0, psi0, phi0) about its x, y, z axes, so in the WM's frame the
  force's direction d becomes d - omega x d, omega = (theta0, psi0, phi0), turning about the
  application point.

- errors of the spring supports: the base sites of the main springs (``spring_sites``) shifted
  by spring_e and turned by spring_omega about their centroid, in the same frame; the springs'
  rest lengths are those of the moved geometry, so the error turns the elastic system's axes
  without preloading it.

The force then has components across the machine's axes and a moment about the WM's centre of
mass, M = r x Q (eq. I.39-I.40 to first order), which excite the parasitic transverse, rocking
and torsional vibrations. Both sites move together, so the gap along the (turned) force line
stays what it was. No force of its own.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param


def _errors(prefix: str, what: str) -> tuple[Param, ...]:
    """The six error parameters of ``what``: shifts along and turns about the WM's axes."""
    shifts = tuple(Param(f"{prefix}e{a}_m", "m", f"{what} shifted along the WM's {a}", 0.0) for a in "xyz")
    turns = tuple(Param(f"{prefix}{angle}_rad", "rad", f"{what} turned about the WM's {a}", 0.0)
                  for angle, a in (("theta0", "x"), ("psi0", "y"), ("phi0", "z")))
    return shifts + turns


class DesignErrors(ForceModel):
    PARAMS = (
        Param("actuator", "-", "actuator whose force line is in error (site = on the working member)", "magnet",
              text=True),
        *_errors("", "the force's line"),
        Param("spring_sites", "-", "base sites of the main springs (space-separated), for the errors below", "",
              text=True),
        *_errors("spring_", "the spring supports"),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        where = f"{self.source}: {self.name!r}"
        actuator = spec.actuator(p["actuator"])
        if actuator is None or not actuator.target or not actuator.refsite:
            raise SceneError(f"{where}: needs an <actuator name=\"{p['actuator']}\"> with site= and refsite=")
        force = (np.array([p["ex_m"], p["ey_m"], p["ez_m"]]), np.array([p["theta0_rad"], p["psi0_rad"], p["phi0_rad"]]))
        springs = (np.array([p["spring_ex_m"], p["spring_ey_m"], p["spring_ez_m"]]),
                   np.array([p["spring_theta0_rad"], p["spring_psi0_rad"], p["spring_phi0_rad"]]))
        bases = p["spring_sites"].split()
        if (springs[0].any() or springs[1].any()) and not bases:
            raise SceneError(f"{where}: spring-support errors need spring_sites (the springs' base sites)")
        if not any(v.any() for v in force + springs):
            return
        model = spec.compile()
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        armature = model.site(actuator.target)
        frame = data.xmat[int(model.site_bodyid[armature.id])].reshape(3, 3)      # the WM's axes
        moves = [((actuator.target, actuator.refsite), data.site_xpos[armature.id], force)]
        if bases:
            ids = []
            for name in bases:
                sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
                if sid < 0:
                    raise SceneError(f"{where}: spring_sites names {name!r}, which is not a <site>")
                ids.append(sid)
            moves.append((bases, data.site_xpos[ids].mean(axis=0), springs))
        for names, pivot, (eccentricity, omega) in moves:
            shift = frame @ eccentricity
            turn = np.zeros(4)
            mujoco.mju_axisAngle2Quat(turn, -frame @ omega / max(np.linalg.norm(omega), 1e-300),
                                      float(np.linalg.norm(omega)))     # d -> d - omega x d (small)
            for name in names:
                _move_site(spec, model, data, model.site(name).id, shift, turn, pivot + shift)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Nothing to bind: the errors are geometry."""

    def apply(self, data: mujoco.MjData) -> None:
        """No force of its own."""


def _move_site(spec, model, data, site: int, shift: np.ndarray, turn: np.ndarray, pivot: np.ndarray) -> None:
    """Shift a site by ``shift`` and turn it by ``turn`` about ``pivot`` (all world), in the spec."""
    position = pivot + _rotate(turn, data.site_xpos[site] + shift - pivot)
    orientation, new, inverse, local = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4)
    mujoco.mju_mat2Quat(orientation, data.site_xmat[site])
    mujoco.mju_mulQuat(new, turn, orientation)
    body = int(model.site_bodyid[site])
    mujoco.mju_negQuat(inverse, data.xquat[body])
    mujoco.mju_mulQuat(local, inverse, new)
    target = spec.site(model.site(site).name)
    target.pos = data.xmat[body].reshape(3, 3).T @ (position - data.xpos[body])
    target.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT   # the quat, not an euler of the file
    target.quat = local


def _rotate(quat: np.ndarray, vector: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, vector, quat)
    return out
