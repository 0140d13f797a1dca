"""The parameters a calibration fits: any ``--set`` name with bounds, or a factor on one.

``--fit NAME[=LO:HI]`` fits the number ``NAME`` (``mjcf.joint.spring.stiffness``,
``isolators.beta_s``, ``magnet.gap_m``) between LO and HI in its own units.
``--fit scale:NAME[=LO:HI]`` fits a factor on every number of ``NAME``: a whole 6x6 isolator
matrix (``scale:isolators.stiffness``), or, with a pattern, several MJCF numbers together
(``scale:mjcf.tendon.spring?.stiffness``: the four springs of a feeder). Without bounds a
number may range over 0.2 to 5 times its nominal value. The fit works on value / nominal.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vibro.core import mjcf_values, params
from vibro.core.scene import BUILTIN, apply_overrides, declaration, declared, read_spec
from vibro.errors import VibroError

DEFAULT_RANGE = (0.2, 5.0)


@dataclass
class FitParameter:
    """One fitted quantity. targets: the --set names it writes, with their nominal values
    (numbers or vectors); scale: a factor on them, else the single number itself."""

    text: str
    label: str                 # NAME or scale:NAME as given, without the bounds
    targets: list[str]
    nominal: list[np.ndarray]
    scale: bool
    low: float
    high: float

    @property
    def name(self) -> str:
        return self.label

    @property
    def nominal_value(self) -> float:
        return 1.0 if self.scale else float(self.nominal[0][0])

    @property
    def reference(self) -> float:
        """The value x = 1 stands for (the nominal, or the larger bound for a nominal of 0)."""
        return self.nominal_value if self.nominal_value != 0 else max(abs(self.low), abs(self.high))

    @property
    def unit(self) -> str:
        return "factor" if self.scale else ""

    def assignments(self, value: float) -> list[str]:
        """--set assignments that put ``value`` (the number, or the factor) into the scene."""
        if not self.scale:
            return [f"{self.targets[0]}={value!r}"]
        return [f"{target}={' '.join(repr(float(v * value)) for v in nominal)}"
                for target, nominal in zip(self.targets, self.nominal)]


def parse(texts: list[str], scene_path: str | Path, fixed: list[str]) -> list[FitParameter]:
    """The --fit options, each checked against the scene (with the fixed --set values)."""
    if not texts:
        raise VibroError("vibro calibrate: give at least one --fit NAME[=LO:HI]")
    path = Path(scene_path)
    spec = read_spec(path)
    classes = declared(spec, path)
    apply_overrides(spec, path, classes, fixed)
    out = []
    for text in texts:
        name, _, bounds = text.partition("=")
        name = name.strip()
        scale = name.startswith("scale:")
        name = name[len("scale:"):] if scale else name
        targets = _expand(spec, name, text) if scale else [name]
        nominal = [_nominal(spec, classes, path, target, text) for target in targets]
        if not scale and nominal[0].size > 1:
            raise VibroError(f"--fit {text}: {name} holds {nominal[0].size} numbers; fit a factor on them "
                             f"with --fit scale:{name}")
        centre = 1.0 if scale else float(nominal[0][0])
        low, high = _bounds(text, bounds, centre)
        out.append(FitParameter(text, ("scale:" if scale else "") + name, targets, nominal, scale, low, high))
    names = [p.name for p in out]
    if len(set(names)) != len(names):
        raise VibroError(f"--fit: a parameter is fitted twice ({', '.join(names)})")
    return out


def _expand(spec, name: str, text: str) -> list[str]:
    """An MJCF pattern's matching names (mjcf.tendon.spring?.stiffness -> the four springs)."""
    if not name.startswith(mjcf_values.NAMESPACE + ".") or not any(c in name for c in "*?["):
        return [name]
    element, pattern, attribute = mjcf_values.split(name[len(mjcf_values.NAMESPACE) + 1:], f"--fit {text}")
    names = [e.name for e in getattr(spec, element + "s") if e.name and fnmatch.fnmatchcase(e.name, pattern)]
    if not names:
        raise VibroError(f"--fit {text}: no <{element}> name matches {pattern!r}")
    return [f"{mjcf_values.NAMESPACE}.{element}.{n}.{attribute}" for n in names]


def _nominal(spec, classes: dict, path: Path, name: str, text: str) -> np.ndarray:
    """The scene's value of a --set name, as an array."""
    instance, _, field = name.partition(".")
    if instance == mjcf_values.NAMESPACE:
        return np.atleast_1d(mjcf_values.get_from_spec(spec, field, f"--fit {text}: {path}"))
    param = declaration(classes, instance, field, f"--fit {text}", path)
    if param.is_text:
        raise VibroError(f"--fit {text}: {name} is a text parameter ({param.doc}); only numbers are fitted")
    table = BUILTIN.get(instance) or classes[instance].PARAMS
    value = params.resolve(spec, instance, table, str(path))[field]
    return np.atleast_1d(np.asarray(value, dtype=float))


def _bounds(text: str, bounds: str, centre: float) -> tuple[float, float]:
    if not bounds.strip():
        if centre <= 0:
            raise VibroError(f"--fit {text}: its nominal value is {centre:g}; give bounds, NAME=LO:HI")
        return centre * DEFAULT_RANGE[0], centre * DEFAULT_RANGE[1]
    try:
        low, high = (float(v) for v in bounds.split(":"))
    except ValueError:
        raise VibroError(f"--fit {text}: expected NAME=LO:HI with two numbers") from None
    if not (np.isfinite(low) and np.isfinite(high) and low < high):
        raise VibroError(f"--fit {text}: needs finite LO < HI")
    if not low <= centre <= high:
        what = "factor 1 (the nominal)" if "scale:" in text else f"the nominal value {centre:g}"
        raise VibroError(f"--fit {text}: the bounds {low:g}:{high:g} exclude {what}; the fit starts there")
    return low, high
