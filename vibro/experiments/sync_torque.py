"""Synchronizing torque of two unbalanced vibrators (seed 001 section 3, its ref. [27]).

The rotors are held on a prescribed motion, both at the same speed w with a phase difference
alpha (each angle in its own sense of rotation), and the body moves as it will. The servo
torque averaged over whole revolutions in steady state, T_i(alpha), is what rotor i needs
against the vibrational torque that the body's motion exerts on it. For small (linear) body
motion T_i(alpha) = a_i + b_i cos(alpha) + c_i sin(alpha); the synchronizing torque is the
largest half-difference the coupling can supply,

    M_sync(alpha) = (T_1(alpha) - T_2(alpha)) / 2,     M_sync,max = max over alpha of |M_sync|,

found from a least-squares fit of that form to a few alphas. The motors hold the rotors in step
as long as half the difference of their net torques stays below M_sync,max (cross-check:
``mismatch_limit``).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core import params
from vibro.core.harmonics import fit_harmonic
from vibro.errors import VibroError
from vibro.core.scene import from_spec, read_spec
from vibro.core.simulation import Simulation
from vibro.analysis.vibrators import MOTOR_TYPE
from vibro.core.scene import Scene
from vibro.references.blekhman import LinearMachine, linear_machine, vibrational_torque

ROTOR_TYPES = ("induction_motor", "prescribed_rotor")   # force models that drive a rotor's hinge


def _spec_of(source) -> mujoco.MjSpec:
    """A fresh spec from a scene file, or a copy of a given spec."""
    return source.copy() if isinstance(source, mujoco.MjSpec) else read_spec(source)


def prescribed_scene(path, assignments: list[str], speed_hz: float, alpha_deg: float):
    """The scene (file or MjSpec) with its two motors replaced by prescribed rotors, rotor 2
    lagging by alpha."""
    spec = _spec_of(path)
    motors = [name for name, kind in params.instances(spec).items() if kind == MOTOR_TYPE][:2]
    if len(motors) != 2:
        raise VibroError(f"{_name(path)}: needs two {MOTOR_TYPE} instances, found {motors}")
    directions = []
    for i, name in enumerate(motors):
        entries = params.scene_entries(spec)
        directions.append(float(entries.get(params.custom_name(name, "direction"), ("numeric", 1.0))[1]))
        for element in [*spec.numerics, *spec.texts]:
            if element.name.startswith(f"{params.PREFIX}{name}.") and not element.name.endswith((".plugin", ".actuator")):
                spec.delete(element)
        for element in spec.texts:
            if element.name == params.custom_name(name, "plugin"):
                element.data = "prescribed_rotor"
        spec.add_numeric(name=params.custom_name(name, "speed_hz"), data=[speed_hz])
        spec.add_numeric(name=params.custom_name(name, "direction"), data=[directions[-1]])
        spec.add_numeric(name=params.custom_name(name, "phase_deg"), data=[-alpha_deg if i else 0.0])
    kept = [a for a in assignments if a.split(".")[0] not in motors]
    return from_spec(spec, _name(path), kept), motors


def servo_torques(path, assignments: list[str], speed_hz: float, alphas_deg, settle_s: float = 8.0,
                  average_s: float = 2.0) -> np.ndarray:
    """Mean servo torques (len(alphas), 2) [N m] over whole revolutions after ``settle_s``."""
    out = []
    for alpha in alphas_deg:
        scene, motors = prescribed_scene(path, assignments, speed_hz, alpha)
        sim = Simulation(scene, frame_rate_hz=0)
        record = sim.run(settle_s + average_s)
        dt = float(scene.model.opt.timestep)
        turns = math.floor(average_s * speed_hz)
        count = int(round(turns / speed_hz / dt))
        out.append([float(np.mean(record[f"{m}.torque_nm"][-count:])) for m in motors])
    return np.array(out)


def _name(source) -> str:
    return source.modelname if isinstance(source, mujoco.MjSpec) else str(source)


def synchronizing_torque(path, assignments: list[str], speed_hz: float, count: int = 8, **kwargs) -> dict:
    """M_sync,max [N m], the curve M_sync(alpha) and the fit's residual, from ``count`` alphas."""
    alphas = np.arange(count) * 360.0 / count
    torques = servo_torques(path, assignments, speed_hz, alphas, **kwargs)
    half_difference = 0.5 * (torques[:, 0] - torques[:, 1])
    a, b, c = fit_harmonic(alphas, half_difference)
    fitted = a + b * np.cos(np.radians(alphas)) + c * np.sin(np.radians(alphas))
    return {
        "synchronizing_torque_nm": float(math.hypot(b, c) + abs(a)),
        "synchronizing_torque_amplitude_nm": float(math.hypot(b, c)),
        "synchronizing_torque_offset_nm": float(a),
        "alpha_at_max_deg": float(math.degrees(math.atan2(c, b))),
        "speed_hz": speed_hz,
        "curve": {"alpha_deg": alphas.tolist(), "half_difference_nm": half_difference.tolist(),
                  "servo_torques_nm": torques.tolist()},
        "fit_residual_nm": float(np.max(np.abs(fitted - half_difference))),
    }


def holds_synchronism(path, assignments: list[str], mismatch_nm: float, from_s: float = 12.0,
                      duration_s: float = 30.0) -> dict:
    """Run the free machine; from ``from_s`` motor 1 gets +mismatch and motor 2 -mismatch [N m]."""
    from vibro.analysis.summary import summarize

    names = [n for n, kind in params.instances(_spec_of(path)).items() if kind == MOTOR_TYPE][:2]
    extra = [f"{names[0]}.extra_torque_nm={mismatch_nm}", f"{names[1]}.extra_torque_nm={-mismatch_nm}",
             f"{names[0]}.extra_torque_from_s={from_s}", f"{names[1]}.extra_torque_from_s={from_s}"]
    scene = from_spec(_spec_of(path), _name(path), list(assignments) + extra)
    record = Simulation(scene, frame_rate_hz=0).run(duration_s)
    summary = summarize(scene, record, None)
    return {key: summary[key] for key in ("synchronized", "phase_difference_deg", "rotor_speed_hz")}


def mismatch_limit(path, assignments: list[str], low_nm: float, high_nm: float, iterations: int = 4) -> dict:
    """Bisection for the torque mismatch at which the vibrators fall out of step [N m].

    ``low_nm`` must hold synchronism and ``high_nm`` must not (both are checked).
    """
    if not holds_synchronism(path, assignments, low_nm)["synchronized"]:
        raise VibroError(f"mismatch {low_nm:.4g} N m already loses synchronism")
    if holds_synchronism(path, assignments, high_nm)["synchronized"]:
        raise VibroError(f"mismatch {high_nm:.4g} N m still holds synchronism")
    for _ in range(iterations):
        mid = 0.5 * (low_nm + high_nm)
        if holds_synchronism(path, assignments, mid)["synchronized"]:
            low_nm = mid
        else:
            high_nm = mid
    return {"holds_nm": low_nm, "loses_nm": high_nm}


def eq44_sync_torque(m_k: float, m_w: float, e: float, xi10: float, zeta10: float, j_eta: float,
                     speed_hz: float) -> float:
    """Seed 001 eq. 44-48 as we read them (the printed formula lost its operators) [N m]:

        M = m_w^2 e^2 L^2 w^2 (m*^2 + 4 m_w (m_w - m*) cos^2 b) / (2 m* (J* m* - 4 L^2 m_w^2 cos^2 b))

    with m* = m_k + 2 m_w (45), J* = J_eta + 2 m_w (zeta10^2 + xi10^2 + e^2) (46),
    xi10 = L cos b (47), zeta10 = L sin b (48).
    """
    w = 2.0 * math.pi * speed_hz
    length2 = xi10 * xi10 + zeta10 * zeta10
    cos2 = xi10 * xi10 / length2
    m_star = m_k + 2.0 * m_w
    j_star = j_eta + 2.0 * m_w * (zeta10 * zeta10 + xi10 * xi10 + e * e)
    numerator = m_w**2 * e**2 * length2 * w**2 * (m_star**2 + 4.0 * m_w * (m_w - m_star) * cos2)
    return numerator / (2.0 * m_star * (j_star * m_star - 4.0 * length2 * m_w**2 * cos2))


# ----------------------------------------------------------------------------------------------
# a scene's machine for Blekhman's first approximation (vibro.references.blekhman)


def scene_machine(source, suspension: bool = True, rotors=None) -> LinearMachine:
    """The linear machine of a vibro scene (a file, an MjSpec, copied, or a Scene): its rotors
    (``rotors`` [(joint, direction)], by default those its ``induction_motor`` /
    ``prescribed_rotor`` instances drive) and, with ``suspension``, the K and B of its force models
    that provide ``generalized_stiffness_damping`` (the bushings), at keyframe 0 (else qpos0)."""
    if isinstance(source, Scene):
        scene = source
    else:
        name = (source.modelname or "spec") if isinstance(source, mujoco.MjSpec) else str(source)
        scene = from_spec(_spec_of(source), name)
    model = scene.model
    if rotors is None:
        rotors = _scene_rotors(scene)
    springs, names = None, []
    if suspension:
        qpos = np.array(model.key_qpos[0] if model.nkey else model.qpos0, dtype=float)
        springs, names = _suspension(scene, qpos)
        if not names:
            raise VibroError("the scene has no force model with generalized_stiffness_damping")
    return linear_machine(model, rotors, springs, str(scene.path),
                          [f"suspension: {', '.join(names)}" if names else "free body"])


def scene_vibrational_torque(source, speed_hz: float, alphas_deg=None, suspension: bool = True, *,
                             rotors=None, **options) -> dict:
    """:func:`vibro.references.blekhman.vibrational_torque` of a vibro scene's machine."""
    return vibrational_torque(scene_machine(source, suspension, rotors), speed_hz, alphas_deg, **options)


def _scene_rotors(scene) -> list[tuple[str, float]]:
    """(joint, direction) of the rotors the scene's motor / prescribed-rotor force models drive, in scene order."""
    model = scene.model
    out = []
    for force in scene.forces:
        if getattr(type(force), "TYPE", "") in ROTOR_TYPES:
            aid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, force.p["actuator"])
            if aid < 0 or int(model.actuator_trntype[aid]) != int(mujoco.mjtTrn.mjTRN_JOINT):
                raise VibroError(f"{force.name}: actuator {force.p['actuator']!r} is not on a joint")
            joint = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, int(model.actuator_trnid[aid, 0]))
            out.append((joint, float(force.p["direction"])))
    return out


def _suspension(scene, qpos: np.ndarray) -> tuple[tuple[np.ndarray, np.ndarray], list[str]]:
    """Sum of (K_q, B_q) of the scene's force models that provide them (bushings), at qpos."""
    model = scene.model
    data = mujoco.MjData(model)
    k, b = np.zeros((model.nv, model.nv)), np.zeros((model.nv, model.nv))
    found = []
    for force in scene.forces:
        if not hasattr(force, "generalized_stiffness_damping"):
            continue
        bound = type(force)(force.name, force.p, force.source)   # a private, bound copy
        bound.bind(model, data)
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        kq, bq = bound.generalized_stiffness_damping(model, data)
        k += kq
        b += bq
        found.append(force.name)
    return (k, b), found

