"""MJCF numbers settable like scene parameters: ``--set mjcf.joint.spring_rx.stiffness=8000``.

A few element attributes that a design study varies (stiffness, damping, masses) are reachable
from the command line and from ``vibro sweep`` without editing the file: ``mjcf.<element>.<name>.
<attribute>``. When the scene is loaded the value goes into the spec; in a sweep with
continuation it is written into the compiled model between points (these fields are read by
MuJoCo at every step). SI units, as in MJCF.
"""

from __future__ import annotations

import math

import mujoco

from vibro.errors import SceneError

NAMESPACE = "mjcf"
#: element -> attribute -> (spec attribute, model field, index into the spec's vector or None)
ATTRIBUTES = {
    "joint": {"stiffness": ("stiffness", "jnt_stiffness", 0), "damping": ("damping", "dof_damping", 0),
              "armature": ("armature", "dof_armature", None), "springref": ("springref", "qpos_spring", None)},
    "tendon": {"stiffness": ("stiffness", "tendon_stiffness", 0), "damping": ("damping", "tendon_damping", 0)},
    "body": {"mass": ("mass", "body_mass", None)},
}
_OBJECTS = {"joint": mujoco.mjtObj.mjOBJ_JOINT, "tendon": mujoco.mjtObj.mjOBJ_TENDON, "body": mujoco.mjtObj.mjOBJ_BODY}


def split(name: str, where: str) -> tuple[str, str, str]:
    """``"joint.spring_rx.stiffness"`` -> ("joint", "spring_rx", "stiffness"), checked."""
    element, _, rest = name.partition(".")
    target, _, attribute = rest.rpartition(".")
    if element not in ATTRIBUTES or not target or attribute not in ATTRIBUTES[element]:
        known = "; ".join(f"{e}.<name>.{'|'.join(a)}" for e, a in ATTRIBUTES.items())
        raise SceneError(f"{where}: mjcf.{name} is not settable; settable: mjcf.{known}")
    return element, target, attribute


def _number(value, where: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number):
        raise SceneError(f"{where}: {value!r} is not a number")
    return number


def set_in_spec(spec: mujoco.MjSpec, name: str, value, where: str) -> None:
    """Write mjcf.<name> = value into the spec before it is compiled."""
    element, target, attribute = split(name, where)
    found = getattr(spec, element)(target)
    if found is None:
        raise SceneError(f"{where}: the scene has no <{element} name=\"{target}\">")
    number = _number(value, where)
    spec_attribute, _, index = ATTRIBUTES[element][attribute]
    if index is None:
        setattr(found, spec_attribute, number)
    else:
        current = list(getattr(found, spec_attribute))
        current[index] = number
        setattr(found, spec_attribute, current)


def get_from_spec(spec: mujoco.MjSpec, name: str, where: str) -> float:
    """The value of mjcf.<name> in the spec."""
    element, target, attribute = split(name, where)
    found = getattr(spec, element)(target)
    if found is None:
        raise SceneError(f"{where}: the scene has no <{element} name=\"{target}\">")
    spec_attribute, _, index = ATTRIBUTES[element][attribute]
    value = getattr(found, spec_attribute)
    return float(value if index is None else list(value)[index])


def set_in_model(model: mujoco.MjModel, name: str, value, where: str) -> None:
    """Write mjcf.<name> = value into a compiled model (between steps)."""
    element, target, attribute = split(name, where)
    index = mujoco.mj_name2id(model, _OBJECTS[element], target)
    if index < 0:
        raise SceneError(f"{where}: the model has no {element} {target!r}")
    number = _number(value, where)
    field = ATTRIBUTES[element][attribute][1]
    if field in ("dof_damping", "dof_armature"):
        index = int(model.jnt_dofadr[index])
    elif field == "qpos_spring":
        index = int(model.jnt_qposadr[index])
    getattr(model, field)[index] = number
