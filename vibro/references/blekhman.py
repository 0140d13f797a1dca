"""Synchronizing torque of unbalanced rotors by Blekhman's first approximation (no time stepping).

An independent check of ``vibro.experiments.sync_torque`` (which measures the torque by simulation): the
method of direct separation of motions / vibrational moments (I. I. Blekhman, *Synchronization
in Science and Technology*, ASME Press 1988, ch. 8-10; *Vibrational Mechanics*, 2000). To first
order in the body's small vibration the rotors turn uniformly, q_i(t) = s_i (w t + p_i) with
s_i = +1/-1 their sense about the hinge axis and p_i their phase (rotor 2 lags by alpha:
p_1 = 0, p_2 = -alpha, exactly as ``sync_torque.prescribed_scene`` and ``prescribed_rotor``
set them), and the body carries out the linear steady response to their unbalance forces.

Body (the dofs that are not rotor hinges, n_b of them, MuJoCo's generalized coordinates):

    (K - w^2 M_bb + i w B) X = F,      a_b(t) = Re(-w^2 X e^{iwt})                       (1)

    M_bb  the joint-space inertia of the body with the rotors carried at their shafts: mj_fullM
          averaged over a revolution of the rotors (each rotor's mass m_w at its axis plus its
          inertia, J_w + m_w e^2 about the axis, (J_wxy + m_w e^2 / 2) across it) [kg, kg m^2]
    K, B  the suspension's generalized stiffness and damping, sum_j J_j^T K_j J_j, from the
          caller's (a vibro scene's: its force models that provide ``generalized_stiffness_damping``,
          the isolators, collected by ``vibro.experiments.sync_torque.scene_machine``); K = B = 0
          for the free body [N/m, N m/rad; N s/m, N m s/rad]
    F     complex amplitude of the unbalance forces: rotor i puts the centrifugal force
          m_w e w^2 n_i(t) (n_i the crank direction) on the body at its axis; taken from MuJoCo's
          bias force with the rotor spinning at w, body at rest, gravity off:
          f_i(q) = -qfrc_bias[body](q, v_i = w) = Re(f_i^ e^{iq}) [N, N m]

Rotor: with its speed held, the torque it needs (servo or motor) is, to first order,

    tau_i(t) = M_ib(q_i) a_b(t) = m_w e t_i . a_P(t) + (J_w + m_w e^2) s . eps(t)        (2)

    M_ib(q) = M[i, body](q) the rotor's row of mj_fullM, c_i + Re(g_i^ e^{iq}); t_i the unit
    vector along the crank's motion (perpendicular to the crank and to the shaft s), a_P the
    acceleration of the shaft point, eps the body's angular acceleration. The terms of the
    rotor's equation bilinear in body and rotor velocity cancel (Coriolis force along the crank
    has no moment about the shaft; checked numerically in tests/test_blekhman.py); gravity
    terms (g / (w^2 r) ~ 3e-3 relative) and the rotors' own speed ripple are second order.

Averaged over a revolution (<Re(A e^{iwt}) Re(B e^{iwt})> = Re(A conj(B)) / 2) the constant part
c_i (the J_w s . eps term) drops out and

    T_i = s_i <tau_i> = s_i Re(G_i . conj(A)) / 2,                                        (3)

    A = -w^2 X, and G_i, F_i the time amplitudes of g_i^, f_i^: G = g^ e^{i p} for s = +1,
    conj(g^) e^{i p} for s = -1. T_i is rotor i's torque in its own sense of rotation, as
    ``prescribed_rotor`` reports it.

    M_sync(alpha) = (T_1 - T_2) / 2 = a + b cos(alpha) + c sin(alpha),
    M_sync,max = |a| + sqrt(b^2 + c^2)                                                    (4)

(the same definition as ``sync_torque.synchronizing_torque``). Split: A = A_tr + A_rot, A_tr the
pure translation with the acceleration of a reference point C (default: the centre of mass of
body and carried rotors), A_rot the rotation about C; (3) is linear in A, so M_sync = M_tr + M_rot.

Closed form for a check (derived in tests/test_blekhman.py): a free body in plane motion, rotors
with axes normal to the plane at r_1, r_2 from the centre of mass,
counter-rotating:  M_sync,max = (m_w e w)^2 r_1 r_2 / (2 J)  (translation contributes nothing),
co-rotating, r_2 = -r_1: M_sync,max = (m_w e w)^2 |1/M - r_1 r_2 / (2 J)|,
M, J the mass and the moment of inertia about the centre of mass with the rotors carried.
Seed 001's eq. 44-48 (``sync_torque.eq44_sync_torque``) is the counter-rotating case.

SI units throughout: N m, rad/s, kg, m.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from vibro.errors import VibroError

SAMPLES = 8          # rotor angles per revolution for the harmonics (>= 3; the terms are of order <= 2)
_FIT_ALPHAS = np.arange(0.0, 360.0, 45.0)               # alphas [deg] for the exact harmonic (4)


@dataclass(frozen=True)
class Rotor:
    """One unbalanced rotor: its hinge joint and sense of rotation."""

    joint: str
    dof: int              # its dof index (qvel) [-]
    qadr: int             # its qpos index [-]
    body: int             # the rotor's body id [-]
    direction: float      # +1 / -1: sense of rotation about the joint axis [-]


@dataclass
class LinearMachine:
    """What the first approximation needs: the model at the state analysed, rotors, K and B."""

    model: mujoco.MjModel
    qpos: np.ndarray                 # configuration analysed (keyframe 0, else qpos0) [m, rad]
    rotors: tuple[Rotor, ...]
    body_dofs: np.ndarray            # dofs that are not rotor hinges [-]
    stiffness: np.ndarray            # K on body_dofs [N/m, N m/rad]
    damping: np.ndarray              # B on body_dofs [N s/m, N m s/rad]
    name: str = "model"
    notes: list[str] = field(default_factory=list)


def _fourier_coefficients(alphas_deg, values) -> tuple[float, float, float]:
    """(a, b, c) of values = a + b cos(alpha) + c sin(alpha), from samples evenly spaced over one
    turn (discrete Fourier sums; exact for a first harmonic plus a constant)."""
    alpha = np.radians(np.asarray(alphas_deg, dtype=float))
    values = np.asarray(values, dtype=float)
    n = len(values)
    return float(values.mean()), 2.0 / n * float(values @ np.cos(alpha)), 2.0 / n * float(values @ np.sin(alpha))


# ----------------------------------------------------------------------------------------------
# the machine


def _rotor(model: mujoco.MjModel, joint: int, direction: float) -> Rotor:
    if int(model.jnt_type[joint]) != int(mujoco.mjtJoint.mjJNT_HINGE):
        raise VibroError(f"joint {joint} is not a hinge: not a rotor")
    if direction not in (1.0, -1.0):
        raise VibroError(f"rotor direction {direction:g} must be +1 or -1")
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint) or f"joint{joint}"
    return Rotor(name, int(model.jnt_dofadr[joint]), int(model.jnt_qposadr[joint]),
                 int(model.jnt_bodyid[joint]), float(direction))


def linear_machine(model: mujoco.MjModel, rotors, suspension=None, name: str = "model",
                   notes: list[str] | None = None) -> LinearMachine:
    """Collect the model, the rotors and the suspension's K, B.

    rotors: [(joint name, direction +1/-1), ...], two unbalanced rotors on hinges. suspension:
    None for a free body (K = B = 0), or (K, B) full nv x nv generalized stiffness and damping
    [N/m, N m/rad; N s/m, N m s/rad] at the state analysed. The state analysed is keyframe 0
    (the conveyor's static equilibrium ``rest``), else qpos0. A vibro scene's machine (its motors'
    rotors, its bushings' K and B): :func:`vibro.experiments.sync_torque.scene_machine`.
    """
    found = []
    for joint_name, direction in rotors:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint_name)
        if jid < 0:
            raise VibroError(f"no joint named {joint_name!r}")
        found.append(_rotor(model, jid, float(direction)))
    if len(found) < 2:
        raise VibroError(f"needs two rotors, found {[r.joint for r in found]}")
    bodies = [r.body for r in found]
    for r in found:                     # each rotor's row of M must depend on its own angle only
        p = int(model.body_parentid[r.body])
        while p > 0:
            if p in bodies:
                raise VibroError(f"rotor {r.joint} is carried by another rotor")
            p = int(model.body_parentid[p])
    qpos = np.array(model.key_qpos[0] if model.nkey else model.qpos0, dtype=float)
    rotor_dofs = {r.dof for r in found}
    body_dofs = np.array([i for i in range(model.nv) if i not in rotor_dofs])
    n = len(body_dofs)
    k, b = np.zeros((n, n)), np.zeros((n, n))
    if suspension is not None:
        k, b = (np.asarray(m, dtype=float)[np.ix_(body_dofs, body_dofs)] for m in suspension)
    return LinearMachine(model, qpos, tuple(found), body_dofs, k, b, name, list(notes or ["free body"]))


# ----------------------------------------------------------------------------------------------
# harmonics in the rotor angle


@dataclass
class Harmonics:
    """Rotor-angle harmonics of the first approximation (all on the body dofs)."""

    mass: np.ndarray                 # M_bb, averaged over a revolution [kg, kg m^2]
    force: list[np.ndarray]          # f_i^: f_i(q) = Re(f_i^ e^{iq}) at speed w [N, N m]
    coupling: list[np.ndarray]       # g_i^: M[i, body](q) = c_i + Re(g_i^ e^{iq}) [kg m, kg m^2]
    coupling_mean: list[np.ndarray]  # c_i [kg m, kg m^2]
    force_mean: list[np.ndarray]     # mean of f_i(q) (0 to round-off) [N, N m]
    com: np.ndarray                  # centre of mass of body + carried rotors (world) [m]
    root: int                        # the body that the body dofs move [-]


def _first_harmonic(values: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """z^ with values(q) ~ c + Re(z^ e^{iq}) from equally spaced samples (N, ...)."""
    phase = np.exp(-1j * angles).reshape((-1,) + (1,) * (values.ndim - 1))
    return (2.0 / len(angles)) * np.sum(values * phase, axis=0)


def harmonics(machine: LinearMachine, speed_hz: float, samples: int = SAMPLES,
              carry_rotors: bool = True) -> Harmonics:
    """mj_fullM and the rotors' bias forces over one revolution of the rotors (1), (2).

    carry_rotors=False: M_bb of the body alone (the rotors' masses and inertias not carried), an
    alternative reading; the forces and couplings are those of the full model either way.
    """
    if samples < 3:
        raise VibroError("samples must be >= 3")
    m = copy.deepcopy(machine.model)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    d = mujoco.MjData(m)
    w = 2.0 * math.pi * speed_hz
    bd = machine.body_dofs
    nv = m.nv
    angles = 2.0 * math.pi * np.arange(samples) / samples
    root = int(m.body_rootid[int(m.dof_bodyid[bd[0]])]) if len(bd) else 0
    full = np.zeros((samples, nv, nv))
    bias = np.zeros((len(machine.rotors), samples, len(bd)))
    com = np.zeros((samples, 3))
    for k, q in enumerate(angles):
        qpos = machine.qpos.copy()
        for r in machine.rotors:
            qpos[r.qadr] = q
        d.qpos[:] = qpos
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, full[k])
        com[k] = d.subtree_com[root]
        for i, r in enumerate(machine.rotors):
            d.qvel[:] = 0.0
            d.qvel[r.dof] = w
            mujoco.mj_forward(m, d)
            bias[i, k] = -d.qfrc_bias[bd]
    mass = full[:, bd][:, :, bd].mean(axis=0)
    if not carry_rotors:
        body_only = copy.deepcopy(m)
        for r in machine.rotors:
            body_only.body_mass[r.body] = 0.0
            body_only.body_inertia[r.body] = 0.0
            body_only.dof_armature[r.dof] = 1.0   # keeps M regular; touches the rotor's diagonal only
        db = mujoco.MjData(body_only)
        db.qpos[:] = machine.qpos
        mujoco.mj_forward(body_only, db)
        mb = np.zeros((nv, nv))
        mujoco.mj_fullM(body_only, db, mb)
        mass = mb[np.ix_(bd, bd)]
    rows = [full[:, r.dof][:, bd] for r in machine.rotors]
    return Harmonics(mass=mass,
                     force=[_first_harmonic(bias[i], angles) for i in range(len(machine.rotors))],
                     coupling=[_first_harmonic(row, angles) for row in rows],
                     coupling_mean=[row.mean(axis=0) for row in rows],
                     force_mean=[bias[i].mean(axis=0) for i in range(len(machine.rotors))],
                     com=com.mean(axis=0), root=root)


def _in_time(z: np.ndarray, direction: float, phase: float) -> np.ndarray:
    """Time amplitude Z (Re(Z e^{iwt})) of Re(z e^{iq}) with q = direction (w t + phase)."""
    return (z if direction > 0 else np.conj(z)) * np.exp(1j * phase)


def response(machine: LinearMachine, h: Harmonics, speed_hz: float, phases_rad) -> np.ndarray:
    """A, the complex amplitude of the body's generalized acceleration, eq. (1) [m/s^2, rad/s^2]."""
    w = 2.0 * math.pi * speed_hz
    force = sum(_in_time(h.force[i], r.direction, p) for i, (r, p) in enumerate(zip(machine.rotors, phases_rad)))
    dynamic = machine.stiffness - w * w * h.mass + 1j * w * machine.damping
    return -w * w * np.linalg.solve(dynamic, force)


def rotor_torques(machine: LinearMachine, h: Harmonics, phases_rad, accel: np.ndarray) -> np.ndarray:
    """Mean torques T_i each rotor needs, in its own sense, for body acceleration A, eq. (3) [N m]."""
    return np.array([r.direction * 0.5 * float(np.real(_in_time(h.coupling[i], r.direction, p) @ np.conj(accel)))
                     for i, (r, p) in enumerate(zip(machine.rotors, phases_rad))])


def translation_part(machine: LinearMachine, accel: np.ndarray, point: np.ndarray, root: int) -> np.ndarray:
    """The pure translation of the body dofs with the acceleration of ``point`` (world) [-]."""
    m = machine.model
    d = mujoco.MjData(m)
    d.qpos[:] = machine.qpos
    mujoco.mj_forward(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jac(m, d, jacp, jacr, np.asarray(point, dtype=float), root)
    jac = np.vstack((jacp, jacr))[:, machine.body_dofs]
    if jac.shape[0] != jac.shape[1]:
        raise VibroError("the translation/rotation split needs a single free body (6 body dofs)")
    target = np.concatenate((jac[:3] @ accel, np.zeros(3)))
    return np.linalg.solve(jac, target)


# ----------------------------------------------------------------------------------------------
# entry point


def vibrational_torque(source, speed_hz: float, alphas_deg=None, *, rotors=None, carry_rotors: bool = True,
                       samples: int = SAMPLES, split_point=None) -> dict:
    """M_sync(alpha) = (T_1 - T_2)/2 by the first approximation, eq. (1)-(4), and its maximum.

    source: a LinearMachine (:func:`linear_machine`; a vibro scene's by
    :func:`vibro.experiments.sync_torque.scene_machine`; or one whose ``model`` was edited for
    another reading) or a compiled MjModel (a free body; give ``rotors``). alphas_deg: phase
    lags of rotor 2 [deg] at which the curve is reported (default 0, 15, .. 345). split_point:
    world point about which the body's motion is split into translation and rotation (default:
    the centre of mass of body and carried rotors).
    Returns synchronizing_torque_nm (= |a| + hypot(b, c)), its amplitude and offset a [N m],
    alpha_at_max_deg (where b cos + c sin is largest), the curve (alpha_deg, half_difference_nm,
    servo_torques_nm), and at alpha_at_max the parts from translation and rotation of the body (translation_nm,
    rotation_nm, translation_share).
    """
    machine = source if isinstance(source, LinearMachine) else linear_machine(source, rotors)
    if len(machine.rotors) != 2:
        raise VibroError(f"needs exactly two rotors, got {len(machine.rotors)}")
    h = harmonics(machine, speed_hz, samples, carry_rotors)
    point = h.com if split_point is None else np.asarray(split_point, dtype=float)

    def curve(alphas, part=None):
        torques = []
        for alpha in alphas:
            phases = (0.0, -math.radians(alpha))
            accel = response(machine, h, speed_hz, phases)
            if part is not None:
                trans = translation_part(machine, accel, point, h.root)
                accel = trans if part == "translation" else accel - trans
            torques.append(rotor_torques(machine, h, phases, accel))
        torques = np.array(torques)
        return torques, 0.5 * (torques[:, 0] - torques[:, 1])

    _, fit_values = curve(_FIT_ALPHAS)
    a, b, c = _fourier_coefficients(_FIT_ALPHAS, fit_values)
    alpha_max = math.degrees(math.atan2(c, b))       # where M_sync is largest (as sync_torque)
    alphas = np.arange(0.0, 360.0, 15.0) if alphas_deg is None else np.asarray(alphas_deg, dtype=float)
    torques, half = curve(alphas)
    at_max = [alpha_max]
    total = curve(at_max)[1][0]
    trans = curve(at_max, "translation")[1][0]
    rot = curve(at_max, "rotation")[1][0]
    return {
        "synchronizing_torque_nm": float(abs(a) + math.hypot(b, c)),
        "synchronizing_torque_amplitude_nm": float(math.hypot(b, c)),
        "synchronizing_torque_offset_nm": float(a),
        "alpha_at_max_deg": float(alpha_max),
        "speed_hz": float(speed_hz),
        "suspension": bool(np.any(machine.stiffness)),
        "carry_rotors": bool(carry_rotors),
        "curve": {"alpha_deg": alphas.tolist(), "half_difference_nm": half.tolist(),
                  "servo_torques_nm": torques.tolist()},
        "translation_nm": float(trans),
        "rotation_nm": float(rot),
        "translation_share": float(trans / total) if total else 0.0,
        "split_point_m": point.tolist(),
        "machine": machine.name,
        "notes": list(machine.notes),
    }


__all__ = ["Rotor", "LinearMachine", "Harmonics", "linear_machine", "harmonics", "response",
           "rotor_torques", "translation_part", "vibrational_torque"]

