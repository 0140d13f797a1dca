"""Variants of the inertial conveyor scene (seed 001) for its parameter studies.

``conveyor_variant`` turns the body's principal axes against the vibrators' working plane
(Table 2); ``stiffen_diagonal`` stiffens two diagonally opposite isolators (the paper's model
of an oblique-angular resonance).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core import params


def conveyor_variant(path, gamma_deg: float, nu_deg: float, xi10_m: float, eta10_m: float) -> mujoco.MjSpec:
    """The inertial conveyor scene with its principal axes at gamma above the horizontal, the
    vibrators' working direction at nu from them and their mounting point at (xi10, eta10) in the
    principal frame (seed 001 Table 2); isolators, trough and floor stay where they are.
    Starts from the new static equilibrium (keyframe ``rest``)."""
    from vibro.core.modes import static_equilibrium
    from vibro.core.scene import from_spec, read_spec

    spec = read_spec(path)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    trough = spec.body("trough")
    origin = np.array(trough.pos)
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, np.array([0.0, 1.0, 0.0]), -math.radians(gamma_deg))
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, quat)
    rotation = rotation.reshape(3, 3)
    for site in spec.sites:
        if site.name.startswith("iso") and not site.name.endswith("_base"):
            site.pos = rotation.T @ (data.site(site.name).xpos - origin)
    _orient(trough, quat)
    back = np.zeros(4)
    mujoco.mju_axisAngle2Quat(back, np.array([0.0, 1.0, 0.0]), math.radians(gamma_deg))
    for frame in spec.frames:
        _orient(frame, back)
    nu = math.radians(nu_deg)
    shaft = np.zeros(4)
    mujoco.mju_quatZ2Vec(shaft, np.array([-math.sin(nu), 0.0, math.cos(nu)]))
    for name in ("vibrator1", "vibrator2"):
        body = spec.body(name)
        body.pos = [xi10_m, math.copysign(abs(body.pos[1]), body.pos[1]), eta10_m]
        _orient(body, shaft)
    for key in list(spec.keys):
        spec.delete(key)
    machine = spec.copy()
    _drop_instances(machine, "bulk_load")   # the machine's own equilibrium, as the scene's "rest"
    scene = from_spec(machine, f"{path} (gamma {gamma_deg:g}, nu {nu_deg:g})")
    start = np.array(scene.model.qpos0)
    start[7:] = math.pi  # unbalances at their lowest point
    passive = tuple(f for f in scene.forces if getattr(f, "PASSIVE", False))
    qpos, _ = static_equilibrium(scene.model, start, tol=1e-11, max_iter=80, passive=passive)
    spec.add_key(name="rest", qpos=qpos.tolist())
    return spec


def _drop_instances(spec: mujoco.MjSpec, model_type: str) -> None:
    """Remove the custom entries of every force-model instance of ``model_type``."""
    for instance, kind in params.instances(spec).items():
        if kind == model_type:
            prefix = params.custom_name(instance, "")
            for element in [*spec.numerics, *spec.texts]:
                if element.name.startswith(prefix):
                    spec.delete(element)


def _orient(element, quat: np.ndarray) -> None:
    """Give a spec element the orientation ``quat`` (wxyz), replacing an euler/zaxis one."""
    element.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    element.quat = quat


def stiffen_diagonal(spec: mujoco.MjSpec, factor: float, instance: str = "isolators",
                     diagonal: tuple[str, str] = ("iso1", "iso4")) -> mujoco.MjSpec:
    """The conveyor with two diagonally opposite isolators ``factor`` times stiffer: seed 001's
    artificial model of an oblique-angular resonance of the body (section 4). Those two move
    from the bushing instance ``instance`` to a new one, ``<instance>_diagonal``."""
    entries = params.scene_entries(spec)
    pairs = str(entries[params.custom_name(instance, "sites")][1]).split()
    moved = [p for p in pairs if p.split(":")[0] in diagonal]
    kept = [p for p in pairs if p not in moved]
    for text in spec.texts:
        if text.name == params.custom_name(instance, "sites"):
            text.data = " ".join(kept)
    new = f"{instance}_diagonal"
    spec.add_text(name=params.custom_name(new, "plugin"), data="bushing")
    spec.add_text(name=params.custom_name(new, "sites"), data=" ".join(moved))
    for name in ("stiffness", "damping"):
        key = params.custom_name(instance, name)
        if key in entries:
            values = np.atleast_1d(np.asarray(entries[key][1], dtype=float))
            spec.add_numeric(name=params.custom_name(new, name), data=(factor * values).tolist())
    for name in ("beta_s", "linear"):
        key = params.custom_name(instance, name)
        if key in entries:
            spec.add_numeric(name=params.custom_name(new, name), data=[float(entries[key][1])])
    return spec
