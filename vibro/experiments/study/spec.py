"""The study file: TOML naming the scene, the duration, fixed --set values, a grid and/or explicit
points, seeds, and the summary keys to collect.

    scene = "../scenes/trough_dem.xml"      # relative to the study file
    duration_s = 1.0
    set = ["load.count=500"]
    seeds = 3                               # each point with load.seed = 1, 2, 3 (seed_param)
    collect = ["load.transport_velocity_mm_s", "throw_number"]
    save_summary = true                     # DIR/points/KEY.json, the whole summary
    save_rrd = false                        # DIR/points/KEY.rrd, the rerun recording

    [grid]                                  # every combination
    "drive.amplitude_m" = [0.0002, 0.0004]
    "drive.frequency_hz" = "40:60:10"       # start:stop:step, stop included

    [[points]]                              # and these, as given
    "drive.amplitude_m" = 0.0005
    "drive.frequency_hz" = 50
"""

from __future__ import annotations

import hashlib
import itertools
import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vibro.core.params import number_range
from vibro.errors import VibroError

KNOWN = {"scene", "duration_s", "set", "seeds", "seed_param", "collect", "save_summary", "save_rrd", "grid", "points"}


@dataclass
class Study:
    path: Path
    text: str
    scene: Path
    duration_s: float
    fixed: list[str]
    grid: dict[str, list[float]]
    points: list[dict[str, float]]
    seeds: int = 0
    seed_param: str = "load.seed"
    collect: list[str] = field(default_factory=list)
    save_summary: bool = False
    save_rrd: bool = False

    def tasks(self) -> list[tuple[str, dict, int | None]]:
        """(key, parameters, seed) of every run: the grid's combinations, then the points, each
        repeated over the seeds."""
        names = list(self.grid)
        combos = [dict(zip(names, values)) for values in itertools.product(*self.grid.values())] if names else []
        out = []
        for params in combos + self.points:
            for seed in (range(1, self.seeds + 1) if self.seeds else [None]):
                out.append((self.key(params, seed), params, seed))
        return out

    def key(self, params: dict, seed: int | None) -> str:
        """A hash of everything that makes the run: the same study point gives the same key."""
        made = {"scene": str(self.scene), "duration_s": self.duration_s, "set": self.fixed,
                "params": {k: params[k] for k in sorted(params)}, "seed": seed}
        return hashlib.sha1(json.dumps(made, sort_keys=True).encode()).hexdigest()[:16]

    def assignments(self, params: dict, seed: int | None) -> list[str]:
        extra = [f"{k}={v!r}" for k, v in params.items()]
        return self.fixed + extra + ([f"{self.seed_param}={seed}"] if seed is not None else [])

    @property
    def parameters(self) -> list[str]:
        names = list(self.grid)
        for point in self.points:
            names += [n for n in point if n not in names]
        return names


def read(path: str | Path) -> Study:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise VibroError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    return parse(text, path)


def parse(text: str, path: Path) -> Study:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VibroError(f"{path}: not valid TOML: {exc}") from None
    unknown = set(data) - KNOWN
    if unknown:
        raise VibroError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}; known: {', '.join(sorted(KNOWN))}")
    if "scene" not in data:
        raise VibroError(f"{path}: needs scene = \"path/to/scene.xml\" (relative to the study file)")
    if not isinstance(data["scene"], str) or not data["scene"].strip():
        raise VibroError(f"{path}: scene = {data['scene']!r}: expected the scene file's path as a string")
    scene = (path.parent / data["scene"]).resolve()
    if not scene.is_file():
        raise VibroError(f"{path}: scene = {data['scene']!r}: no such file ({scene})")
    duration = _number(path, "duration_s", data.get("duration_s", 2.0), positive=True)
    fixed = data.get("set", [])
    if not isinstance(fixed, list) or not all(isinstance(s, str) and "=" in s for s in fixed):
        raise VibroError(f"{path}: set = {fixed!r}: expected a list of \"NAME=VALUE\" strings")
    for assignment in fixed:
        _name(path, "set", assignment.partition("=")[0].strip())
    grid = data.get("grid", {})
    if not isinstance(grid, dict):
        raise VibroError(f"{path}: grid = {grid!r}: expected a [grid] table of NAME = [numbers] or \"start:stop:step\"")
    grid = {_name(path, "grid", name): _values(path, name, spec) for name, spec in grid.items()}
    points = data.get("points", [])
    if not isinstance(points, list) or not all(isinstance(p, dict) and p for p in points):
        raise VibroError(f"{path}: points: expected [[points]] tables of NAME = number")
    points = [{_name(path, f"points[{i}]", name): _number(path, f"points[{i}].{name}", value)
               for name, value in p.items()} for i, p in enumerate(points)]
    if not grid and not points:
        raise VibroError(f"{path}: nothing to run: give a [grid] and/or [[points]]")
    seeds = data.get("seeds", 0)
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 0:
        raise VibroError(f"{path}: seeds = {seeds!r}: expected a whole number >= 0")
    seed_param = _name(path, "seed_param", data.get("seed_param", "load.seed"))
    collect = data.get("collect", [])
    if not isinstance(collect, list) or not all(isinstance(c, str) and c for c in collect):
        raise VibroError(f"{path}: collect = {collect!r}: expected a list of summary keys such as "
                         "\"load.transport_velocity_mm_s\"")
    twice = sorted({c for c in collect if collect.count(c) > 1})
    if twice:
        raise VibroError(f"{path}: collect = {collect!r}: {', '.join(twice)} given twice")
    flags = {}
    for flag in ("save_summary", "save_rrd"):
        flags[flag] = data.get(flag, False)
        if not isinstance(flags[flag], bool):
            raise VibroError(f"{path}: {flag} = {flags[flag]!r}: expected true or false")
    study = Study(path, text, scene, duration, list(fixed), grid, points, seeds, seed_param, list(collect),
                  flags["save_summary"], flags["save_rrd"])
    seen = set()
    for key, params, _ in study.tasks():
        if key in seen:
            point = ", ".join(f"{n}={v:g}" for n, v in params.items())
            raise VibroError(f"{path}: the point {point} is given twice (in [grid] or [[points]]); each runs once")
        seen.add(key)
    return study


def check_parameters(study: Study) -> None:
    """Refuse, before any run, a fixed value, a grid or point value or the seed parameter that the
    scene does not have or takes out of its declared range: each is checked as ``--set`` checks it
    (``vibro.core.scene.apply_overrides``), the message naming the study file, the key and the value."""
    from vibro.core.scene import apply_overrides, declared, read_spec

    spec = read_spec(study.scene)
    classes = declared(spec, study.scene)

    def check(source: str, names_values) -> None:
        apply_overrides(spec, study.scene, classes, [f"{n}={v!r}" for n, v in names_values], f"{study.path}: {source}")

    apply_overrides(spec, study.scene, classes, study.fixed, f"{study.path}: set")
    for name, values in study.grid.items():
        check("[grid]", [(name, v) for v in values])
    for i, point in enumerate(study.points):
        check(f"[[points]] {i + 1}:", point.items())
    if study.seeds:
        check(f"seeds = {study.seeds} (seed_param):", [(study.seed_param, s) for s in (1, study.seeds)])


def _name(path: Path, where: str, name) -> str:
    """A parameter's name, INSTANCE.FIELD as --set takes it (magnet.voltage_v, mjcf.joint.x.stiffness)."""
    instance, dot, field = name.partition(".") if isinstance(name, str) else ("", "", "")
    if not dot or not instance.strip() or not field.strip() or "=" in name or name != name.strip():
        raise VibroError(f"{path}: {where}: {name!r} is not a parameter name; expected INSTANCE.FIELD as --set "
                         "takes it, e.g. \"magnet.voltage_v\"")
    return name


def _number(path: Path, key: str, value, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or \
            (positive and value <= 0):
        raise VibroError(f"{path}: {key} = {value!r}: expected a {'positive ' if positive else ''}number")
    return float(value)


def _values(path: Path, name: str, spec) -> list[float]:
    if isinstance(spec, str):
        values = number_range(spec, f"{path}: grid.{name} = {spec!r}", "\"START:STOP:STEP\" or a list of numbers")
        return [float(v) for v in values]
    if not isinstance(spec, list) or not spec:
        raise VibroError(f"{path}: grid.{name} = {spec!r}: expected a list of numbers or \"start:stop:step\"")
    return [_number(path, f"grid.{name}", v) for v in spec]
