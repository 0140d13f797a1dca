"""The purely frictional clamp of a torsion bar (seed 000 Part II §11, eq. II.70-II.74, II.53).

A torsion bar held in its bushing by a clamping force P_o slips in the clamp where the torque it
carries exceeds the limiting friction moment per unit length q = f P_o R / l_I. Along the
clamp the twist obeys phi'' = +-q / (G I_p) (II.70); under a torque alpha M_k at the clamp's
entrance the slip reaches a = alpha M_k / q into it and the entrance turns by (II.72)

    loading from rest:         phi_k1 = alpha^2 M_k^2 / (2 q G I_p)
    unloading from +M_k:       phi_k2 = (1 + 2 alpha - alpha^2) M_k^2 / (4 q G I_p)
    reloading from -M_k:       phi_k3 = (-1 + 2 alpha + alpha^2) M_k^2 / (4 q G I_p)   (r = -1)

so that one symmetric cycle dissipates S_k M_k = 2 M_k^3 / (3 q G I_p) (II.73; the book
integrates over alpha, i.e. per unit of M_k) and the clamped part stores S_uk M_k =
M_k^3 / (3 q G I_p) (II.74). The structural damping coefficient is psi = S_k / (U_k + S_uk)
(II.53), U_k the elastic energy of the free part of the bar (per unit of M_k, as the book's).

``clamp_model`` builds the clamp as MuJoCo elements, independently of these formulas: the clamped
length cut into segments on hinges about the bar's axis, each with the dry friction q dx of its
length (joint ``frictionloss``) and joined to the next by the torsional stiffness G I_p / dx of a
fixed tendon; ``clamp_loop`` turns its entrance through torque cycles quasi-statically.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np


def slip_length(alpha: float, torque_nm: float, q_n: float) -> float:
    """a_k1 = alpha M_k / q: how far the slip reaches into the clamp (II.72) [m]."""
    return alpha * torque_nm / q_n


def loading_twist(alpha, torque_nm: float, q_n: float, gip_nm2: float):
    """phi_k1: the entrance's twist loading from rest to alpha M_k (II.72) [rad]."""
    return np.asarray(alpha) ** 2 * torque_nm ** 2 / (2.0 * q_n * gip_nm2)


def unloading_twist(alpha, torque_nm: float, q_n: float, gip_nm2: float):
    """phi_k2: unloading from +M_k down to alpha M_k (II.72) [rad]."""
    a = np.asarray(alpha)
    return (1.0 + 2.0 * a - a * a) * torque_nm ** 2 / (4.0 * q_n * gip_nm2)


def reloading_twist(alpha, torque_nm: float, q_n: float, gip_nm2: float, r: float = -1.0):
    """phi_k3: reloading from r M_k up to alpha M_k (II.72; the symmetric cycle r = -1) [rad]."""
    a = np.asarray(alpha)
    return (1.0 - 2.0 * a * r + 2.0 * r + a * a) * torque_nm ** 2 / (4.0 * q_n * gip_nm2)


def loop_area(torque_nm: float, q_n: float, gip_nm2: float) -> float:
    """Energy dissipated in one symmetric cycle +-M_k: S_k M_k = 2 M_k^3 / (3 q G I_p) (II.73) [J]."""
    return 2.0 * torque_nm ** 3 / (3.0 * q_n * gip_nm2)


def clamped_energy(torque_nm: float, q_n: float, gip_nm2: float) -> float:
    """Potential energy of the clamped part at M_k: S_uk M_k = M_k^3 / (3 q G I_p) (II.74) [J]."""
    return torque_nm ** 3 / (3.0 * q_n * gip_nm2)


def damping_coefficient(torque_nm: float, q_n: float, gip_nm2: float, free_length_m: float) -> float:
    """psi = S_k / (U_k + S_uk) (II.53) with U_k = M_k^2 l / (2 G I_p) the free bar's energy [-]."""
    free = torque_nm ** 2 * free_length_m / (2.0 * gip_nm2)
    return loop_area(torque_nm, q_n, gip_nm2) / (free + clamped_energy(torque_nm, q_n, gip_nm2))


def clamp_model(q_n: float, gip_nm2: float, clamp_length_m: float, segments: int = 120,
                timestep_s: float = 1e-4) -> mujoco.MjModel:
    """The clamped length as ``segments`` hinged segments with dry friction q dx each, joined by
    tendons of stiffness G I_p / dx; segment 0 is the clamp's entrance. The segments' inertia
    (joint armature) only regularises the quasi-static problem: it puts the chain's highest mode
    at 0.5 / timestep_s rad/s; a light damping between neighbours (tendon ``damping``) settles it."""
    if q_n <= 0 or gip_nm2 <= 0 or clamp_length_m <= 0 or segments < 2:
        raise ValueError("need q > 0, G I_p > 0, clamp length > 0 and at least 2 segments")
    dx = clamp_length_m / segments
    k = gip_nm2 / dx
    armature = 4.0 * k * (2.0 * timestep_s) ** 2          # highest mode 2 sqrt(k / J) = 0.5 / dt
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep_s
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    names = []
    for i in range(segments):
        body = spec.worldbody.add_body(name=f"segment_{i}", pos=[i * dx, 0.0, 0.0])
        body.mass, body.inertia, body.explicitinertial = 1e-3, [1e-6] * 3, True
        joint = body.add_joint(name=f"twist_{i}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0])
        joint.armature = armature
        joint.frictionloss = q_n * dx
        joint.solref_friction = [2.0 * timestep_s, 1.0]                  # stiff and nearly hard:
        joint.solimp_friction = [0.9999, 0.9999, 0.001, 0.5, 2.0]        # no creep below the limit
        names.append(joint.name)
    for i in range(segments - 1):
        tendon = spec.add_tendon(name=f"bar_{i}")
        tendon.wrap_joint(names[i], 1.0)
        tendon.wrap_joint(names[i + 1], -1.0)
        tendon.stiffness = [k, 0.0, 0.0]
        tendon.damping = [0.2 * math.sqrt(k * armature), 0.0, 0.0]      # between segments: no drag on the slip
        tendon.springlength = [0.0, 0.0]
    return spec.compile()


def clamp_loop(model: mujoco.MjModel, torque_nm: float, cycles: int = 2, period_s: float = 2.0,
               samples: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """(torque [N m], entrance twist [rad]) over the last of ``cycles`` torque cycles
    M(t) = M_k sin(2 pi t / period_s) applied at the clamp's entrance, from rest."""
    data = mujoco.MjData(model)
    steps = int(round(period_s / model.opt.timestep))
    keep = max(1, steps // samples)
    torque, twist = [], []
    for n in range(cycles * steps):
        moment = torque_nm * math.sin(2.0 * math.pi * data.time / period_s)
        data.qfrc_applied[0] = moment
        mujoco.mj_step(model, data)
        if n >= (cycles - 1) * steps and n % keep == 0:
            torque.append(moment)
            twist.append(data.qpos[0])
    return np.array(torque), np.array(twist)


def loop_energy(torque: np.ndarray, twist: np.ndarray) -> float:
    """Area of a closed loop in the (twist, torque) plane, sum of M d phi over it [J]."""
    closed_t, closed_p = np.append(torque, torque[0]), np.append(twist, twist[0])
    return float(abs(np.sum(0.5 * (closed_t[1:] + closed_t[:-1]) * np.diff(closed_p))))
