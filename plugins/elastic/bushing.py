"""Linear 6-dof bushing: metal-elastomer vibration isolators with full 6x6 stiffness and damping.

Ref: seed 001 (Cieplok 2024): eq. 21 (V = 1/2 d^T K d), eq. 22-27 (deformation of the
isolator's connection plane), eq. 31-35 (damping matrix B = beta K).

Each isolator joins a *moving* site (on the machine body, at the fastening point) to a *base*
site (on the world or on another body); the base site's axes are the x, y, z of K. With site
positions p [m] and orientations R (world frame), the deformation d = (u, phi) is

    u   = R_b^T (p_m - p_b) - u0                  translation in the base frame [m]
    phi = log(R_b^T R_m R0^T)                      rotation vector in the base frame [rad]

where u0 = R_b^T (p_m - p_b) and R0 = R_b^T R_m are taken in the model's reference
configuration qpos0 (the isolator is unstressed there; a keyframe can start the machine
preloaded, e.g. at its static equilibrium). ``phi`` is the exact rotation vector of
the moving site's rotation since rest, seen from the base site (valid for |phi| well below pi);
for small angles it is eq. 25-27. The rates d_dot = (u_dot, omega) are

    u_dot = R_b^T (v_m - v_b(p_m))   v_b(p_m): velocity of the base body's point at p_m [m/s]
    omega = R_b^T (w_m - w_b)        relative angular velocity [rad/s] (= dphi/dt to O(|phi|))

The wrench w = -(K d + B d_dot) (base frame) acts on the moving body at p_m as the world force
R_b w[:3] and torque R_b w[3:], and the opposite wrench acts on the base body at the same point.
The force is exactly -dV/dp_m; the torque equals -dV/dphi to first order in |phi| (relative
difference below |phi|/2), i.e. the linear isolator of eq. 21.

Damping B = beta K + B_explicit (eq. 33). For a mode of angular frequency omega0 carried by the
isolators, B = beta K gives the damping ratio zeta = beta omega0 / 2, hence the logarithmic
decrement (eq. 35) delta = 2 pi zeta / sqrt(1 - zeta^2) ~ pi beta omega0. Eq. 34 of the seed,
beta = 2 delta / (pi omega0), gives twice the beta of this linear viscous relation.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param

_UPPER = np.triu_indices(6)       # row-major upper triangle: k11 k12 .. k16 k22 .. k66
_PSD_RTOL = 1e-12                 # eigenvalues above -rtol * max|k_ij| count as zero [-]
_TINY = 1e-300                    # keeps angle / sin(angle) finite at zero rotation [-]
# Column orders that give a vector with its rolled copies (x y z, y z x, z x y), so that a
# cross product is a x b = a_yzx * b_zxy - a_zxy * b_yzx without per-step index shuffles.
_XYZ_ROLLED = (0, 1, 2, 1, 2, 0, 2, 0, 1)
_VEL_COLUMNS = (1, 2, 0, 2, 0, 1, 3, 4, 5, 0, 1, 2)    # cvel -> w_yzx, w_zxy, v, w
_MAT_ROWS_ROLLED = tuple(3 * r + c for r in (0, 1, 2, 1, 2, 0, 2, 0, 1) for c in range(3))
# vec(R) (row-major 3x3) -> (2 sin(a) axis, trace): R - R^T and the diagonal.
_SKEW_TRACE = np.zeros((9, 4))
for _col, (_plus, _minus) in enumerate(((7, 5), (2, 6), (3, 1))):
    _SKEW_TRACE[_plus, _col], _SKEW_TRACE[_minus, _col] = 1.0, -1.0
_SKEW_TRACE[(0, 4, 8), 3] = 1.0
_FORCE_TORQUE = np.kron(np.eye(2), np.ones((3, 1)))   # squared wrench -> (|F|^2, |T|^2)


def symmetric(upper) -> np.ndarray:
    """6x6 symmetric matrix from its 21 upper-triangle entries, row by row."""
    m = np.zeros((6, 6))
    m[_UPPER] = np.asarray(upper, dtype=float)
    return m + np.triu(m, 1).T


def rotation_vectors(skew_trace: np.ndarray) -> np.ndarray:
    """Rotation vectors [rad] (n, 3) of rotations R given as (2 sin(a) axis, trace(R)) (n, 4).

    a = atan2(2 sin(a), trace - 1), exact for 0 <= a < pi (ill-conditioned near pi).
    """
    sin2 = np.hypot(np.hypot(skew_trace[:, 0], skew_trace[:, 1]), skew_trace[:, 2])
    angle = np.arctan2(sin2, skew_trace[:, 3] - 1.0)
    return skew_trace[:, :3] * (angle / (sin2 + _TINY))[:, None]


def _flat_index(rows: np.ndarray, width: int, columns) -> np.ndarray:
    """Indices into a flattened (rows x width) array: (len(rows), len(columns))."""
    return rows[:, None] * width + np.asarray(columns)


def parse_pairs(text: str, where: str) -> list[tuple[str, str]]:
    """``"iso1:iso1_base iso2:iso2_base"`` -> [("iso1", "iso1_base"), ...]."""
    pairs = []
    for item in text.replace(",", " ").split():
        moving, colon, base = item.partition(":")
        if not colon or not moving or not base or ":" in base:
            raise SceneError(f"{where}: sites entry {item!r} is not moving_site:base_site")
        pairs.append((moving, base))
    if not pairs:
        raise SceneError(f"{where}: sites lists no moving_site:base_site pair")
    return pairs


class Bushing(ForceModel):
    """Linear 6-dof isolators sharing one K and B (seed 001 eq. 21, 33)."""

    PARAMS = (
        Param("sites", "-", "isolators as moving_site:base_site pairs separated by spaces "
              "(base site axes = axes of K)", text=True),
        Param("stiffness", "N/m, N/rad, N m/rad", "upper triangle of K row by row: "
              "k11 k12 .. k16 k22 .. k66 (translation x y z, rotation x y z)", size=21),
        Param("beta_s", "s", "stiffness-proportional damping B = beta K (seed 001 eq. 33)",
              0.0, minimum=0.0),
        Param("damping", "N s/m, N s/rad, N m s/rad", "upper triangle of an explicit damping "
              "matrix added to beta K, row by row", (0.0,) * 21, size=21),
        Param("linear", "-", "1: small-motion form -K_q dq - B_q v with K_q, B_q taken at qpos0 "
              "(first-order exact, much faster; force/torque signals then 0); 0: exact", 0.0,
              minimum=0.0),
    )
    ADDS_APPLIED_FORCES = True
    PASSIVE = True
    SIGNALS = (("energy_j", "J"), ("force_max_n", "N"), ("torque_max_n_m", "N m"))

    # -- scene set-up -------------------------------------------------------------
    def _where(self) -> str:
        return f"{self.source}: bushing {self.name!r}"

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(K, B): stiffness [N/m, N/rad, N m/rad] and damping [N s/m, ...], checked PSD."""
        k = symmetric(self.p["stiffness"])
        b = self.p["beta_s"] * k + symmetric(self.p["damping"])
        for label, m in (("stiffness K", k), ("damping B", b)):
            low = float(np.linalg.eigvalsh(m)[0])
            if low < -_PSD_RTOL * max(np.abs(m).max(), _TINY):
                raise SceneError(f"{self._where()}: {label} is not positive semi-definite "
                                 f"(smallest eigenvalue {low:.6g})")
        return k, b

    def _pairs(self, known: list[str]) -> list[tuple[str, str]]:
        pairs = parse_pairs(self.p["sites"], self._where())
        missing = sorted({s for pair in pairs for s in pair} - set(known))
        if missing:
            raise SceneError(f"{self._where()}: no <site> named {', '.join(map(repr, missing))}; "
                             f"sites: {', '.join(known) or 'none'}")
        return pairs

    def configure(self, spec: mujoco.MjSpec) -> None:
        """Check K, B and the site names when the scene is loaded; the scene is not changed."""
        self.matrices()
        self._pairs([s.name for s in spec.sites])

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.model = model
        self.K, self.B = self.matrices()
        known = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, i) or "" for i in range(model.nsite)]
        pairs = self._pairs(known)
        self.moving = np.array([known.index(m) for m, _ in pairs])
        self.base = np.array([known.index(b) for _, b in pairs])
        self.body_m = model.site_bodyid[self.moving].copy()
        self.body_b = model.site_bodyid[self.base].copy()
        same = [f"{m}:{b}" for (m, b), bm, bb in zip(pairs, self.body_m, self.body_b) if bm == bb]
        if same:
            raise SceneError(f"{self._where()}: moving and base site on the same body: {', '.join(same)}")
        self._bind_indices(model)
        self._bind_bodies(model)
        # rows of [u, u_dot, omega, phi] -> -(K d + B d_dot) (K, B symmetric)
        self._gain = -np.vstack((self.K[:3], self.B, self.K[3:]))
        self._energy = np.zeros((12, 12))                   # [u, u_dot, omega, phi] -> K d
        keep = np.r_[0:3, 9:12]
        self._energy[np.ix_(keep, keep)] = self.K
        self._origin = np.zeros(3)
        self._rest_from(mujoco.MjData(model))  # unstressed in the reference configuration qpos0
        self._energy_linear = 0.0
        self._bind_linear(model)

    def _bind_indices(self, model: mujoco.MjModel) -> None:
        """Flat indices into data arrays: one ``take`` per array and step gathers all isolators."""
        sites = np.concatenate((self.moving, self.base))
        bodies = np.concatenate((self.body_m, self.body_b))
        self._pos_index = _flat_index(sites, 3, _XYZ_ROLLED)
        self._vel_index = _flat_index(bodies, 6, _VEL_COLUMNS)
        self._com_index = _flat_index(model.body_rootid[bodies], 3, _XYZ_ROLLED[3:])
        self._base_index = _flat_index(self.base, 9, _MAT_ROWS_ROLLED)
        self._moving_index = _flat_index(self.moving, 9, range(9)).reshape(-1, 3, 3)

    def _bind_bodies(self, model: mujoco.MjModel) -> None:
        """Bodies that receive wrenches (not fixed to the world) and the +1/-1 map to them."""
        weld = model.body_weldid
        self.bodies = sorted({int(b) for b in np.concatenate((self.body_m, self.body_b)) if weld[b]})
        self._incidence = np.zeros((len(self.bodies), len(self.moving)))
        for i, (bm, bb) in enumerate(zip(self.body_m, self.body_b)):
            if weld[bm]:
                self._incidence[self.bodies.index(int(bm)), i] += 1.0
            if weld[bb]:
                self._incidence[self.bodies.index(int(bb)), i] -= 1.0

    def reset(self, data: mujoco.MjData) -> None:
        """Clear the sampled state; the unstressed state stays the reference configuration qpos0,
        so a run may start preloaded (e.g. from a keyframe at the static equilibrium)."""
        self._set_rest(self.u0, self._rest_map)

    def _rest_from(self, data: mujoco.MjData) -> None:
        """Take the site poses of ``data``'s configuration as the unstressed state."""
        mujoco.mj_kinematics(self.model, data)
        pm, pb = data.site_xpos[self.moving], data.site_xpos[self.base]
        rm = data.site_xmat[self.moving].reshape(-1, 3, 3)
        rb = data.site_xmat[self.base].reshape(-1, 3, 3)
        r0 = np.matmul(rb.transpose(0, 2, 1), rm)
        # vec(R_rel) -> vec(R_rel R0^T) -> (2 sin(a) axis, trace) in one (9, 4) map per isolator
        right = np.einsum("nlk,ij->nikjl", r0, np.eye(3)).reshape(-1, 9, 9)
        self._set_rest(np.einsum("nji,nj->ni", rb, pm - pb), right @ _SKEW_TRACE)

    def _set_rest(self, u0: np.ndarray, rest_map: np.ndarray) -> None:
        """Rest translations u0 (n, 3) [m] and rotation maps (n, 9, 4); clears the sampled state."""
        n = len(u0)
        self.u0, self._rest_map = u0, rest_map
        self._preload = u0 @ self.K[:3]                      # K (u + u0) - K u0 [N, N m]
        self._rest = np.hstack((u0, np.zeros((n, 9))))
        self._dd, self._wrench = self._rest.copy(), np.zeros((n, 6))

    # -- one step ---------------------------------------------------------------------
    def _deform(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """dd (n, 12) = (u + u0 [m], u_dot [m/s], omega [rad/s], phi [rad]) in the base frames, and
        the gathered site positions (2n, 9: p, p_yzx, p_zxy) and base rotations (n, 27: rows, rolled)."""
        n = len(self.moving)
        pos = data.site_xpos.take(self._pos_index)
        vel = data.cvel.take(self._vel_index)                 # w_yzx, w_zxy, v, w of each body
        lever = (pos[:n, 3:] - data.subtree_com.take(self._com_index).reshape(2, n, 6)).reshape(2 * n, 6)
        v_point = vel[:, 0:3] * lever[:, 3:6] - vel[:, 3:6] * lever[:, 0:3] + vel[:, 6:9]   # at p_m
        world = np.concatenate((pos[:, :3], v_point, vel[:, 9:]), axis=1)
        rel = (world[:n] - world[n:]).reshape(n, 3, 3)         # p_m - p_b, v_m - v_b(p_m), w_m - w_b
        base = data.site_xmat.take(self._base_index)
        r_b = base[:, :9].reshape(n, 3, 3)
        local = rel @ r_b                                      # rows R_b^T x
        r_rel = r_b.transpose(0, 2, 1) @ data.site_xmat.take(self._moving_index)
        phi = rotation_vectors((r_rel.reshape(n, 1, 9) @ self._rest_map).reshape(n, 4))
        return np.concatenate((local.reshape(n, 9), phi), axis=1), pos, base

    def _evaluate(self, model: mujoco.MjModel, data: mujoco.MjData, target: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
        """(dd, w): see ``_deform``; wrench w = -(K d + B d_dot) (n, 6); J^T w added into ``target``."""
        dd, pos, base = self._deform(data)
        wrench = dd @ self._gain + self._preload
        n = len(self.moving)
        world = wrench.reshape(n, 2, 3) @ base.reshape(n, 9, 3).transpose(0, 2, 1)
        force = world[:, 0]                                    # F, F_yzx, F_zxy [N]
        moment = world[:, 1, :3] + pos[:n, 3:6] * force[:, 6:9] - pos[:n, 6:9] * force[:, 3:6]
        per_body = self._incidence @ np.concatenate((force[:, :3], moment), axis=1)
        origin = self._origin                                 # moments are about the world origin
        for j, body in enumerate(self.bodies):
            mujoco.mj_applyFT(model, data, per_body[j, :3], per_body[j, 3:], origin, body, target)
        return dd, wrench

    def apply(self, data: mujoco.MjData) -> None:
        """Add the isolators' wrenches w = -(K d + B d_dot) into ``qfrc_applied`` (eq. 21, 33).

        Needs current positions and velocities (``cvel``), as after mj_step1 or mj_forward.
        """
        if self._linear is not None:
            self._apply_linear(data)
            return
        self._dd, self._wrench = self._evaluate(self.model, data, data.qfrc_applied)

    def _bind_linear(self, model: mujoco.MjModel) -> None:
        """K_q, B_q about qpos0 for the small-motion form (``linear`` = 1)."""
        self._linear = None
        if not self.p["linear"]:
            return
        rest = mujoco.MjData(model)
        mujoco.mj_forward(model, rest)
        dofs, k_q, b_q = self.stiffness_damping_block(model, rest)
        self._linear = (np.array(model.qpos0), dofs, -k_q, -b_q, np.zeros(model.nv))

    def _apply_linear(self, data: mujoco.MjData) -> None:
        """qfrc_applied += -K_q dq - B_q v, dq the tangent displacement from qpos0."""
        qpos0, dofs, minus_k, minus_b, dq = self._linear
        mujoco.mj_differentiatePos(self.model, dq, 1.0, qpos0, data.qpos)
        d = dq[dofs]
        data.qfrc_applied[dofs] += minus_k @ d + minus_b @ data.qvel[dofs]
        self._energy_linear = -0.5 * float(d @ minus_k @ d)

    def deformation(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(d, d_dot) (n, 6) at ``data``'s state: (u [m], phi [rad]), (u_dot [m/s], omega [rad/s])."""
        dd = self._deform(data)[0]
        return np.hstack((dd[:, :3] - self.u0, dd[:, 9:])), dd[:, 3:9].copy()

    def generalized_force(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The bushings' generalized force (nv) [N, N m] at ``data``'s state; nothing is stored."""
        out = np.zeros(model.nv)
        self._evaluate(model, data, out)
        return out

    def sample(self) -> tuple[float, ...]:
        """Elastic energy of all isolators [J], largest force [N] and torque [N m] of one."""
        if self._linear is not None:
            return (self._energy_linear, 0.0, 0.0)
        d, w = self._dd - self._rest, self._wrench
        energy = 0.5 * float(np.vdot(d, d @ self._energy))
        largest = np.sqrt(((w * w) @ _FORCE_TORQUE).max(axis=0))
        return (energy, float(largest[0]), float(largest[1]))

    # -- linearisation ------------------------------------------------------------------
    def deformation_jacobian(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """J (n, 6, nv) with d_dot = J qvel, from ``data``'s current kinematics."""
        n, nv = len(self.moving), model.nv
        jac = np.zeros((n, 6, nv))
        jp_m, jr_m, jp_b, jr_b = (np.zeros((3, nv)) for _ in range(4))
        for i in range(n):
            point = data.site_xpos[self.moving[i]]
            mujoco.mj_jac(model, data, jp_m, jr_m, point, int(self.body_m[i]))
            mujoco.mj_jac(model, data, jp_b, jr_b, point, int(self.body_b[i]))
            rb_t = data.site_xmat[self.base[i]].reshape(3, 3).T
            jac[i, :3] = rb_t @ (jp_m - jp_b)
            jac[i, 3:] = rb_t @ (jr_m - jr_b)
        return jac

    def generalized_stiffness_damping(self, model: mujoco.MjModel, data: mujoco.MjData
                                      ) -> tuple[np.ndarray, np.ndarray]:
        """(K_q, B_q) = sum_i (J_i^T K J_i, J_i^T B J_i) (nv, nv) [N/m, N m/rad; N s/m, ...].

        The bushings' generalized force is ~ -K_q dq - B_q dqvel about the current state; K_q is
        exact at the rest state (d = 0), elsewhere it leaves out the load-dependent (geometric)
        terms of order |K d|. B_q is exact at any state. Needs ``data``'s kinematics current.
        """
        dofs, k_block, b_block = self.stiffness_damping_block(model, data)
        k_q, b_q = np.zeros((model.nv, model.nv)), np.zeros((model.nv, model.nv))
        k_q[np.ix_(dofs, dofs)], b_q[np.ix_(dofs, dofs)] = k_block, b_block
        return k_q, b_q

    def stiffness_damping_block(self, model: mujoco.MjModel, data: mujoco.MjData
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dofs, K_q, B_q) restricted to the dofs the isolators' deformation depends on (the
        bodies they hold): K_q, B_q (len(dofs), len(dofs)), as ``generalized_stiffness_damping``."""
        jac = self.deformation_jacobian(model, data)
        dofs = np.flatnonzero(np.any(jac != 0.0, axis=(0, 1)))
        jac = jac[:, :, dofs]
        return (dofs, np.einsum("nai,ab,nbj->ij", jac, self.K, jac),
                np.einsum("nai,ab,nbj->ij", jac, self.B, jac))
