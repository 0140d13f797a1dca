"""Scene parameters that MuJoCo has no place for, stored in MJCF ``<custom>``.

A parameter ``voltage_v`` of the force model instance ``magnet`` lives in the
scene as ``<numeric name="vibro.magnet.voltage_v" data="230"/>`` (numbers) or
``<text name="vibro.magnet.supply" data="halfwave"/>`` (choices). The instance's
model type is ``<text name="vibro.magnet.plugin" data="electromagnet"/>``.
On the command line the same parameter is ``magnet.voltage_v``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from vibro.errors import SceneError

PREFIX = "vibro."


@dataclass(frozen=True)
class Param:
    """Declaration of one parameter of a force model or of the run.

    name: field name, SI unit in its suffix (``gap_m``) [-].
    unit: unit shown to the user, ``-`` for none.
    doc: one line saying what it is.
    default: value used when the scene does not give one; ``None`` = required.
    choices: allowed words for a text parameter.
    text: a free-text parameter (an element name), when there are no choices.
    minimum: smallest allowed number (inclusive unless ``exclusive``).
    size: number of values of a numeric parameter (a vector when > 1).
    integer: a count or an index: whole numbers only.
    maximum: largest allowed number (inclusive unless ``exclusive_maximum``).
    """

    name: str
    unit: str
    doc: str
    default: float | str | None = None
    choices: tuple[str, ...] | None = None
    minimum: float | None = None
    exclusive: bool = False
    text: bool = False
    size: int = 1
    integer: bool = False
    maximum: float | None = None
    exclusive_maximum: bool = False

    @property
    def is_text(self) -> bool:
        return self.text or self.choices is not None

    def check(self, value, where: str):
        """Return ``value`` converted and validated, or raise naming ``where``."""
        if self.is_text:
            text = str(value).strip()
            if not text:
                raise SceneError(f"{where}: {self.name} is empty")
            if self.choices is not None and text not in self.choices:
                raise SceneError(
                    f"{where}: {self.name}={text!r} is not one of {', '.join(self.choices)}"
                )
            return text
        if self.size > 1:
            return self._check_vector(value, where)
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise SceneError(f"{where}: {self.name}={value!r} is not a number [{self.unit}]") from None
        return self._check_number(number, where)

    def _check_vector(self, value, where: str) -> np.ndarray:
        """``size`` numbers from a list or a text of numbers separated by spaces or commas."""
        items = value.replace(",", " ").split() if isinstance(value, str) else list(np.atleast_1d(value))
        try:
            numbers = np.array([float(v) for v in items])
        except (TypeError, ValueError):
            raise SceneError(f"{where}: {self.name}={value!r} is not a list of numbers [{self.unit}]") from None
        if numbers.size != self.size:
            raise SceneError(f"{where}: {self.name} needs {self.size} numbers, got {numbers.size}")
        for number in numbers:
            self._check_number(float(number), where)
        return numbers

    def _check_number(self, number: float, where: str) -> float:
        if not math.isfinite(number):
            raise SceneError(f"{where}: {self.name}={number!r} is not finite [{self.unit}]")
        if self.integer and not number.is_integer():
            raise SceneError(f"{where}: {self.name}={number:g} is not a whole number")
        if self.maximum is not None and (number >= self.maximum if self.exclusive_maximum else number > self.maximum):
            op = "<" if self.exclusive_maximum else "<="
            raise SceneError(f"{where}: {self.name}={number:g} must be {op} {self.maximum:g} [{self.unit}]")
        if self.minimum is not None:
            bad = number <= self.minimum if self.exclusive else number < self.minimum
            if bad:
                op = ">" if self.exclusive else ">="
                raise SceneError(
                    f"{where}: {self.name}={number:g} must be {op} {self.minimum:g} [{self.unit}]"
                )
        return number


def custom_name(instance: str, field: str) -> str:
    return f"{PREFIX}{instance}.{field}"


def scene_entries(spec: mujoco.MjSpec) -> dict[str, tuple[str, object]]:
    """All ``vibro.*`` custom entries: full name -> (element kind, value)."""
    entries: dict[str, tuple[str, object]] = {}
    for numeric in spec.numerics:
        if numeric.name.startswith(PREFIX):
            data = list(numeric.data)
            entries[numeric.name] = ("numeric", data[0] if len(data) == 1 else data)
    for text in spec.texts:
        if text.name.startswith(PREFIX):
            entries[text.name] = ("text", text.data)
    return entries


def instances(spec: mujoco.MjSpec) -> dict[str, str]:
    """Force-model instances declared in the scene: instance name -> model type."""
    found = {}
    for name, (_, value) in scene_entries(spec).items():
        parts = name[len(PREFIX):].split(".")
        if len(parts) == 2 and parts[1] == "plugin":
            found[parts[0]] = str(value)
    return found


def resolve(spec: mujoco.MjSpec, instance: str, params: tuple[Param, ...], source: str) -> dict:
    """Values of ``params`` for ``instance``: scene value or default, validated.

    source: scene file name used in messages.
    """
    entries = scene_entries(spec)
    known = {p.name for p in params} | {"plugin"}
    for full in entries:
        parts = full[len(PREFIX):].split(".")
        if parts[0] == instance and len(parts) == 2 and parts[1] not in known:
            raise SceneError(
                f"{source}: <custom> element {full!r}: {instance!r} has no parameter "
                f"{parts[1]!r}; known: {', '.join(sorted(known - {'plugin'}))}"
            )
    values = {}
    for p in params:
        full = custom_name(instance, p.name)
        if full in entries:
            kind, value = entries[full]
            where = f"{source}: <{kind} name=\"{full}\" data=\"{_show(value)}\">"
            values[p.name] = p.check(value, where)
        elif p.default is None:
            kind = "text" if p.is_text else "numeric"
            raise SceneError(
                f"{source}: missing <{kind} name=\"{full}\"> in <custom>: "
                f"{instance!r} needs {p.name} [{p.unit}] ({p.doc})"
            )
        else:
            values[p.name] = p.default
    return values


def _show(value) -> str:
    if isinstance(value, list):
        return " ".join(f"{v:g}" for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def parse_assignment(text: str) -> tuple[str, str, str]:
    """``"magnet.voltage_v=200"`` -> ("magnet", "voltage_v", "200")."""
    name, sep, value = text.partition("=")
    instance, dot, field = name.strip().partition(".")
    if not sep or not dot or not instance or not field or not value.strip():
        raise SceneError(f"--set {text!r}: expected NAME=VALUE with NAME like magnet.voltage_v")
    return instance, field.strip(), value.strip()


def number_range(text: str, where: str, form: str = "START:STOP:STEP") -> np.ndarray:
    """``"40:60:0.5"`` -> [40, 40.5, ..., 60] (the stop included), or a SceneError naming ``where``."""
    try:
        start, stop, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise SceneError(f"{where}: expected {form}") from None
    if step <= 0 or stop < start:
        raise SceneError(f"{where}: needs START <= STOP and STEP > 0")
    count = int(np.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(count)


def write(spec: mujoco.MjSpec, instance: str, param: Param, value) -> None:
    """Store a validated value in the spec's ``<custom>`` (add the element if absent)."""
    full = custom_name(instance, param.name)
    if param.is_text:
        for text in spec.texts:
            if text.name == full:
                text.data = value
                return
        spec.add_text(name=full, data=value)
    else:
        data = [float(v) for v in np.atleast_1d(value)]
        for numeric in spec.numerics:
            if numeric.name == full:
                numeric.data = data
                return
        spec.add_numeric(name=full, data=data)
