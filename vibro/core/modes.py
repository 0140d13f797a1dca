"""Natural frequencies and mode shapes of any MuJoCo model, linearised about its static equilibrium.

Force model. Everything except inertia is collected in one generalized force [N or N m]

    qfrc(q, v) = qfrc_smooth + qfrc_constraint  (= M qacc after mj_forward)

i.e. springs, dampers, gravity, gravity compensation, fluid forces, Coriolis/centrifugal terms and
the (soft) equality-constraint forces. It is evaluated on a private copy of the model in which
contacts, actuation, joint/tendon limits and friction loss are disabled: unilateral and dry-friction
terms have no meaningful linearisation, and the exciters are switched off (ctrl = 0). Equality
constraints stay on and enter as the stiff springs their solref makes of them.

Linearising M qacc = qfrc(q, v) about (q*, 0) with qfrc(q*, 0) = 0 gives M x'' + C x' + K x = 0 with
K = -dqfrc/dq and C = -dqfrc/dv (central differences, positions perturbed in the tangent space by
mj_integratePos, so free and ball joints are handled); its state-space eigenproblem gives the modes.
"""

from __future__ import annotations

import copy
from contextlib import contextmanager
from dataclasses import dataclass

import mujoco
import numpy as np

RIGID_HZ = 1e-3          # modes below this frequency are rigid-body modes [Hz]
AXIS_TOL_DEG = 25.0      # a translation this close to a named axis is "along <label>" [deg]
FD_EPS = 1e-6            # central-difference step [m, rad, m/s, rad/s]
_RCOND = 1e-9            # relative singular-value cut-off for the least-squares Newton step [-]
_XYZ = "xyz"


@dataclass(frozen=True, eq=False)
class Mode:
    """One natural mode of the linearised model."""

    frequency_hz: float            # undamped natural frequency |lambda|/(2 pi) [Hz]; 0 for rigid-body modes
    damping_ratio: float           # -Re(lambda)/|lambda| [-]; < 0 flags an unstable mode, 0 for rigid-body modes
    body: str                      # body with the largest share of the modal kinetic energy
    motion: str                    # "along exciter axis", "along x", "rotation about y", "rigid-body"
    energy_share: dict[str, float]  # body name -> share of modal kinetic energy [-], sums to 1, largest first
    shape: np.ndarray              # real mode shape in generalized velocity coordinates (nv,), max |.| = 1

    def describe(self) -> str:
        """One line, e.g. "trough, along exciter axis, 49.7 Hz (zeta 0.031; trough 70%, reactive_mass 30%)"."""
        f = self.frequency_hz
        freq = f"{f:.1f} Hz" if f >= 1.0 else f"{f:.3g} Hz"
        shares = ", ".join(f"{name} {100 * s:.0f}%" for name, s in list(self.energy_share.items())[:3]
                           if s >= 0.005)
        zeta = round(self.damping_ratio, 3) + 0.0          # no "-0.000"
        return f"{self.body}, {self.motion}, {freq} (zeta {zeta:.3f}" + (f"; {shares})" if shares else ")")


# ----------------------------------------------------------------------------------------------
# model preparation and force evaluation


def _analysis_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """Private copy with contacts, actuation, limits, friction loss, warm start and sleep off."""
    m = copy.deepcopy(model)
    dis = mujoco.mjtDisableBit
    m.opt.disableflags |= int(dis.mjDSBL_CONTACT | dis.mjDSBL_ACTUATION | dis.mjDSBL_LIMIT
                              | dis.mjDSBL_FRICTIONLOSS | dis.mjDSBL_WARMSTART)
    m.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    # equality constraints: solve the (convex, quadratic) problem to round-off, or differences are noise
    m.opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    m.opt.tolerance = 1e-15
    m.opt.iterations = max(int(m.opt.iterations), 100)
    return m


def _qfrc(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """Generalized force without inertia, qfrc_smooth + qfrc_constraint, at (qpos, qvel) [N, N m]."""
    d.qpos[:] = qpos
    d.qvel[:] = qvel
    d.ctrl[:] = 0.0
    d.act[:] = 0.0
    mujoco.mj_forward(m, d)
    return d.qfrc_smooth + d.qfrc_constraint


def _shifted(m: mujoco.MjModel, qpos: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """qpos moved by the tangent vector dq (nv) [m, rad]."""
    q = np.array(qpos, dtype=float)
    mujoco.mj_integratePos(m, q, np.asarray(dq, dtype=float), 1.0)
    return q


def _stiffness(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray, eps: float = FD_EPS) -> np.ndarray:
    """K = -dqfrc/dq at (qpos, qvel=0), central differences in the tangent space [N/m, N m/rad]."""
    K = np.empty((m.nv, m.nv))
    v0, dq = np.zeros(m.nv), np.zeros(m.nv)
    for i in range(m.nv):
        dq[i] = eps
        fp = _qfrc(m, d, _shifted(m, qpos, dq), v0)
        fm = _qfrc(m, d, _shifted(m, qpos, -dq), v0)
        dq[i] = 0.0
        K[:, i] = -(fp - fm) / (2.0 * eps)
    return K


def _damping(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray, eps: float = FD_EPS) -> np.ndarray:
    """C = -dqfrc/dqvel at (qpos, qvel=0), central differences [N s/m, N m s/rad]."""
    C = np.empty((m.nv, m.nv))
    dv = np.zeros(m.nv)
    for i in range(m.nv):
        dv[i] = eps
        fp = _qfrc(m, d, qpos, dv)
        fm = _qfrc(m, d, qpos, -dv)
        dv[i] = 0.0
        C[:, i] = -(fp - fm) / (2.0 * eps)
    return C


def _mass_matrix(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray) -> np.ndarray:
    """Dense joint-space inertia M (armature included) at qpos [kg, kg m^2]."""
    _qfrc(m, d, qpos, np.zeros(m.nv))
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    return M


# ----------------------------------------------------------------------------------------------
# equilibrium and linearisation


def _force_scale(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray) -> float:
    """Magnitude of the loads at qpos, to make the equilibrium tolerance relative [N, N m]."""
    _qfrc(m, d, qpos, np.zeros(m.nv))
    parts = (d.qfrc_bias, d.qfrc_passive, d.qfrc_constraint)
    return max(1.0, *(float(np.max(np.abs(p), initial=0.0)) for p in parts))


def _equilibrium(m: mujoco.MjModel, qpos0: np.ndarray, tol: float, max_iter: int) -> tuple[np.ndarray, bool]:
    """Damped Newton iteration on qfrc(q, 0) = 0 with least-squares steps (see static_equilibrium)."""
    d = mujoco.MjData(m)
    q = np.array(qpos0, dtype=float)
    v0 = np.zeros(m.nv)
    target = tol * _force_scale(m, d, q)
    f = _qfrc(m, d, q, v0)
    r = float(np.max(np.abs(f), initial=0.0))
    for _ in range(max_iter):
        if r <= target:
            return q, True
        # qfrc(q + dq) ~ f - K dq = 0; zero-stiffness directions (free bodies) get no step
        K = _stiffness(m, d, q)
        if not np.all(np.isfinite(K)):
            break
        dq = np.linalg.lstsq(K, f, rcond=_RCOND)[0]
        if not np.all(np.isfinite(dq)) or np.max(np.abs(dq), initial=0.0) < 1e-15:
            break
        for alpha in 0.5 ** np.arange(30):          # backtracking on the residual
            qn = _shifted(m, q, alpha * dq)
            fn = _qfrc(m, d, qn, v0)
            rn = float(np.max(np.abs(fn), initial=0.0))
            if rn < r:
                q, f, r = qn, fn, rn
                break
        else:
            break                                    # no descent: residual lies in a zero-stiffness direction
    return q, bool(r <= target)


def static_equilibrium(model: mujoco.MjModel, qpos0: np.ndarray | None = None, tol: float = 1e-9,
                       max_iter: int = 50, passive: tuple = ()) -> tuple[np.ndarray, bool]:
    """Static equilibrium qpos (nq) [m, rad, quaternions] with qvel = 0 and actuators off.

    Newton iteration on the generalized force balance qfrc(q, 0) = 0 (qfrc as in the module
    docstring, contacts/limits/friction loss off), steps taken in the tangent space with
    mj_integratePos, stiffness by central differences, step from least squares (singular and
    zero-stiffness directions such as free bodies get none) with backtracking. Converged when
    max|qfrc| <= tol * load scale (largest |gravity|, |passive| or |constraint| force at qpos0, >= 1).
    qpos0 defaults to model.qpos0. passive: vibro force models with PASSIVE = True (bushings) whose
    forces join the balance. Returns (qpos, converged); not converged -> best qpos and False.
    """
    start = model.qpos0 if qpos0 is None else qpos0
    if model.nv == 0:
        return np.array(start, dtype=float), True
    m = _analysis_model(model)
    with _passive_forces(m, passive):
        return _equilibrium(m, start, tol, max_iter)


def _linearize(m: mujoco.MjModel, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C) of an analysis model at qpos, qvel = 0."""
    d = mujoco.MjData(m)
    K = _stiffness(m, d, qpos)
    C = _damping(m, d, qpos)
    return _mass_matrix(m, d, qpos), K, C


def linearize(model: mujoco.MjModel, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C) at qpos, qvel = 0, all (nv, nv) in generalized velocity coordinates.

    M from mj_fullM [kg, kg m^2]; K = -dqfrc/dq [N/m, N m/rad]; C = -dqfrc/dqvel [N s/m, N m s/rad],
    by central differences, where qfrc = qfrc_smooth + qfrc_constraint (= M qacc): everything but
    inertia, including soft equality-constraint forces. Evaluated on a model copy with contacts
    (mjDSBL_CONTACT), actuation, limits and friction loss disabled, so a resting contact does not enter.
    K is not symmetrised (it need not be away from equilibrium or with constraints).
    """
    return _linearize(_analysis_model(model), np.asarray(qpos, dtype=float))


# ----------------------------------------------------------------------------------------------
# eigenproblem


@dataclass(frozen=True)
class _Eig:
    omega: float        # undamped natural angular frequency [rad/s]
    zeta: float         # damping ratio [-]
    x: np.ndarray       # complex or real shape (nv,)


def _aligned_basis(S: np.ndarray, M: np.ndarray) -> np.ndarray:
    """M-orthonormal basis of span(S) (nv, g), each vector as close to one coordinate axis as possible."""
    cols = S @ np.linalg.solve(S.conj().T @ M @ S, S.conj().T @ M)   # M-projections of the unit vectors
    basis: dict[int, np.ndarray] = {}
    for _ in range(S.shape[1]):                                       # pivoted Gram-Schmidt, M metric
        for b in basis.values():
            cols = cols - np.outer(b, b.conj() @ M @ cols)
        norms = np.sqrt(np.maximum(np.einsum("ij,ij->j", cols.conj(), M @ cols).real, 0.0))
        j = int(np.argmax(norms))
        basis[j] = cols[:, j] / norms[j]
    return np.column_stack([basis[j] for j in sorted(basis)])          # in dof order


def _rigid_basis(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """M-orthonormal basis (nv, r) of the zero-stiffness subspace (omega < 2 pi RIGID_HZ)."""
    L = np.linalg.cholesky(M)
    Kt = np.linalg.solve(L, np.linalg.solve(L, K.T).T)      # L^-1 K L^-T [1/s^2]
    _, s, vt = np.linalg.svd(Kt)
    null = vt[s < (2.0 * np.pi * RIGID_HZ) ** 2].T
    if null.shape[1] == 0:
        return np.zeros((M.shape[0], 0))
    return _aligned_basis(np.linalg.solve(L.T, null), M).real


def _clusters(lam: np.ndarray, rtol: float = 1e-6) -> list[np.ndarray]:
    """Groups of (numerically) repeated eigenvalues, as index arrays into lam."""
    order = np.argsort(np.abs(lam))
    groups: list[list[int]] = []
    for k in order:
        if groups and abs(lam[k] - lam[groups[-1][0]]) <= rtol * abs(lam[k]):
            groups[-1].append(int(k))
        else:
            groups.append([int(k)])
    return [np.array(g) for g in groups]


def _null_vectors(M: np.ndarray, K: np.ndarray, C: np.ndarray, lam: complex, g: int) -> np.ndarray:
    """The g right singular vectors of lam^2 M + lam C + K with the smallest singular values (nv, g)."""
    _, _, vh = np.linalg.svd(lam * lam * M + lam * C + K)
    return vh[-g:].conj().T


def _pair_real(lams: list[float], xs: list[np.ndarray], M: np.ndarray) -> list[_Eig]:
    """Pair real eigenvalues of the same (overdamped or unstable) mode by shape alignment."""
    unit = [x / np.sqrt(abs(x @ M @ x)) for x in xs]
    cand = sorted(((abs(unit[i] @ M @ unit[j]), i, j) for i in range(len(xs)) for j in range(i + 1, len(xs))),
                  reverse=True)
    out, used = [], set()
    for _, i, j in cand:
        if i in used or j in used:
            continue
        used |= {i, j}
        a, b = lams[i], lams[j]
        omega = np.sqrt(abs(a * b))
        zeta = -(a + b) / (2.0 * omega) if a * b > 0 else -1.0    # opposite signs: negative stiffness
        out.append(_Eig(omega, zeta, xs[i] if abs(a) <= abs(b) else xs[j]))
    for i in sorted(set(range(len(xs))) - used):
        out.append(_Eig(abs(lams[i]), -float(np.sign(lams[i])), xs[i]))
    return out


def _eigen(M: np.ndarray, K: np.ndarray, C: np.ndarray) -> list[_Eig]:
    """Modes of M x'' + C x' + K x = 0 from the state-space matrix A = [[0, I], [-M^-1 K, -M^-1 C]].

    Eigenvalues from eigvals(A); shapes from the null space of lam^2 M + lam C + K (a full basis for
    repeated eigenvalues, and immune to eig() returning poor vectors when a rigid dof is decoupled).
    """
    nv = M.shape[0]
    R = _rigid_basis(M, K)
    out = [_Eig(0.0, 0.0, R[:, j]) for j in range(R.shape[1])]
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    lam = lam[(lam.imag >= 0.0) & (np.abs(lam) >= 2.0 * np.pi * RIGID_HZ)]   # one of each pair; no zeros
    reals, real_x = [], []
    for group in _clusters(lam):
        lg = complex(np.mean(lam[group]))
        if abs(lg.imag) <= 1e-9 * abs(lg):
            lg = complex(lg.real, 0.0)
        vecs = _null_vectors(M, K, C, lg, len(group))
        for x in _aligned_basis(vecs, M).T:
            if R.shape[1] and np.linalg.norm(R.T @ (M @ x)) > 0.9:
                continue                 # decay of a damped rigid-body mode, not a mode of its own
            if lg.imag > 0.0:
                out.append(_Eig(abs(lg), -lg.real / abs(lg), x))
            else:
                reals.append(lg.real)
                real_x.append(x.real)
    return out + _pair_real(reals, real_x, M)


def _real_shape(x: np.ndarray) -> np.ndarray:
    """Most-real rotation of a complex shape, max |.| = 1 with a positive largest entry."""
    x = np.asarray(x, dtype=complex)
    phi = (x * np.exp(-0.5j * np.angle(np.sum(x * x)))).real
    k = int(np.argmax(np.abs(phi)))
    return phi / phi[k] if phi[k] != 0.0 else phi


# ----------------------------------------------------------------------------------------------
# kinetic energy and labelling


def _body_name(m: mujoco.MjModel, b: int) -> str:
    return mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}"


def _body_velocities(m: mujoco.MjModel, d: mujoco.MjData, shapes: np.ndarray):
    """COM linear [m/s] and angular [rad/s] world velocities (nbody, 3, nmode) and world inertias."""
    nb, nmode = m.nbody, shapes.shape[1]
    v, w, inertia = np.zeros((nb, 3, nmode)), np.zeros((nb, 3, nmode)), np.zeros((nb, 3, 3))
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for b in range(1, nb):
        mujoco.mj_jacBodyCom(m, d, jacp, jacr, b)
        v[b], w[b] = jacp @ shapes, jacr @ shapes
        R = d.ximat[b].reshape(3, 3)
        inertia[b] = R @ np.diag(m.body_inertia[b]) @ R.T
    return v, w, inertia


def _translation_label(u: np.ndarray, axis_names: dict[str, np.ndarray] | None) -> str:
    """"along <label>" for a named axis within AXIS_TOL_DEG of u, else "along x/y/z"."""
    best, best_cos = None, np.cos(np.radians(AXIS_TOL_DEG))
    for label, a in (axis_names or {}).items():
        a = np.asarray(a, dtype=float)
        c = abs(u @ a) / (np.linalg.norm(u) * np.linalg.norm(a))
        if c >= best_cos:
            best, best_cos = label, c
    return f"along {best}" if best is not None else f"along {_XYZ[int(np.argmax(np.abs(u)))]}"


def _make_modes(m: mujoco.MjModel, qpos: np.ndarray, eigs: list[_Eig],
                axis_names: dict[str, np.ndarray] | None) -> list[Mode]:
    """Mode objects with energy shares and labels, sorted by frequency."""
    d = mujoco.MjData(m)
    _qfrc(m, d, qpos, np.zeros(m.nv))
    eigs = sorted(eigs, key=lambda e: e.omega)
    shapes = np.column_stack([_real_shape(e.x) for e in eigs])
    v, w, inertia = _body_velocities(m, d, shapes)
    e_tra = 0.5 * m.body_mass[:, None] * np.einsum("bim,bim->bm", v, v)
    e_rot = 0.5 * np.einsum("bim,bij,bjm->bm", w, inertia, w)
    modes = []
    for k, e in enumerate(eigs):
        freq = e.omega / (2.0 * np.pi)
        energy = e_tra[:, k] + e_rot[:, k]
        total = energy.sum()
        if total > 0.0:
            b = int(np.argmax(energy))
            share = {_body_name(m, i): float(energy[i] / total) for i in np.argsort(-energy)
                     if energy[i] > 1e-9 * total}
            norm = sum(share.values())
            share = {name: s / norm for name, s in share.items()}
        else:                                            # no body moves (massless dof): name the dof's body
            b = int(m.dof_bodyid[int(np.argmax(np.abs(shapes[:, k])))])
            share = {}
        if freq < RIGID_HZ:
            motion = "rigid-body"
        elif e_rot[b, k] > e_tra[b, k]:
            motion = f"rotation about {_XYZ[int(np.argmax(np.abs(w[b, :, k])))]}"
        else:
            motion = _translation_label(v[b, :, k], axis_names)
        shape = shapes[:, k].copy()
        shape.setflags(write=False)
        modes.append(Mode(frequency_hz=0.0 if freq < RIGID_HZ else float(freq),
                          damping_ratio=0.0 if freq < RIGID_HZ else float(e.zeta),
                          body=_body_name(m, b), motion=motion, energy_share=share, shape=shape))
    return modes


# ----------------------------------------------------------------------------------------------
# public entry points


def _without_prefixes(spec: mujoco.MjSpec, prefixes: tuple[str, ...]) -> mujoco.MjModel:
    """Compile a copy of spec with every body whose name starts with one of prefixes deleted."""
    s = spec.copy()

    def hit(body) -> bool:
        return bool(body.name) and body.name.startswith(tuple(prefixes))

    def ancestor_hit(body) -> bool:
        p = body.parent
        while p is not None:
            if hit(p):
                return True
            p = p.parent
        return False

    for body in [b for b in s.bodies if hit(b) and not ancestor_hit(b)]:
        s.delete(body)                      # removes its subtree and the elements referencing it
    return s.compile()


def natural_modes(model: mujoco.MjModel | mujoco.MjSpec | None = None, *, spec: mujoco.MjSpec | None = None,
                  exclude_prefixes: tuple[str, ...] = ("load/",),
                  axis_names: dict[str, np.ndarray] | None = None,
                  passive: tuple = ()) -> tuple[list[Mode], bool]:
    """Natural modes about the static equilibrium, sorted by frequency; returns (modes, equilibrium_found).

    passive: vibro force models with ``PASSIVE = True`` (e.g. bushings) whose forces depend on
    the state only; their ``generalized_force(model, data)`` joins MuJoCo's passive forces.

    Pass a compiled model (analysed as is) or a spec (`spec=` or positionally): with a spec, bodies
    whose names start with one of exclude_prefixes (bulk-material particles) and their subtrees are
    deleted from a copy before compiling. Finds the equilibrium (static_equilibrium, starting from
    keyframe 0 if the model has one, else qpos0; if not found, linearises at that start and the
    caller should warn), linearises (linearize) and solves the
    state-space eigenproblem A = [[0, I], [-M^-1 K, -M^-1 C]] (non-proportional damping allowed),
    keeping one eigenvalue of each conjugate pair. Zero-stiffness directions give rigid-body modes
    (frequency 0, motion "rigid-body"); overdamped modes come from pairs of real eigenvalues.
    axis_names maps a label to a world direction, e.g. {"exciter axis": np.array([cos b, 0, sin b])}.
    """
    if isinstance(model, mujoco.MjSpec):
        model, spec = None, model
    if (model is None) == (spec is None):
        raise TypeError("natural_modes needs exactly one of a MjModel or a MjSpec")
    if spec is not None:
        prefixes = (exclude_prefixes,) if isinstance(exclude_prefixes, str) else tuple(exclude_prefixes)
        model = _without_prefixes(spec, prefixes)
    if model.nv == 0:
        return [], True
    m = _analysis_model(model)
    start = np.array(m.key_qpos[0] if m.nkey else m.qpos0, dtype=float)   # the scene's rest state
    with _passive_forces(m, passive):
        qpos, found = _equilibrium(m, start, tol=1e-9, max_iter=50)
        if not found:
            qpos = start
        M, K, C = _linearize(m, qpos)
    return _make_modes(m, qpos, _eigen(M, K, C), axis_names), found


@contextmanager
def _passive_forces(m: mujoco.MjModel, forces: tuple):
    """Add the forces of vibro's passive force models to MuJoCo's passive forces, for this block only.

    MuJoCo's mjcb_passive is process-global: it is set here and always restored.
    """
    if not forces:
        yield
        return
    data = mujoco.MjData(m)
    bound = []
    for force in forces:
        copy_ = type(force)(force.name, force.p, force.source)   # bound to the analysis model
        copy_.bind(m, data)
        bound.append(copy_)

    def add(model, d):
        for force in bound:
            d.qfrc_passive[:] += force.generalized_force(model, d)

    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(add)
    try:
        yield
    finally:
        mujoco.set_mjcb_passive(previous)


def modes_table(modes: list[Mode]) -> list[dict]:
    """JSON-ready rows: frequency_hz [Hz], damping_ratio [-], body, motion, energy_share, description."""
    return [{"frequency_hz": float(md.frequency_hz), "damping_ratio": float(md.damping_ratio),
             "body": md.body, "motion": md.motion,
             "energy_share": {k: float(v) for k, v in md.energy_share.items()},
             "description": md.describe()} for md in modes]
