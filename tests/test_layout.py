"""The layout is the architecture: references stand apart from the step loop, the force models
install inside vibro's namespace, no two modules share a name."""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

import vibro
import vibro.plugins

ROOT = Path(__file__).resolve().parents[1]

#: What a reference must never reach, directly or through what it imports: the step loop, the
#: validation that compares the two, the user interfaces.
UNREACHABLE_FROM_REFERENCES = ("vibro.core.simulation", "vibro.validation", "vibro.ui")
#: What a reference must not import itself: the analysis of records and the builders.
NOT_IMPORTED_BY_REFERENCES = ("vibro.analysis", "vibro.builders")


def _module_file(name: str) -> Path | None:
    spec = importlib.util.find_spec(name) if _is_module(name) else None
    return Path(spec.origin) if spec is not None and spec.origin and spec.origin.endswith(".py") else None


def _imports(name: str) -> set[str]:
    """vibro modules that module ``name`` imports anywhere in its source (lazy imports included)."""
    path = _module_file(name)
    if path is None:
        return set()
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{a.name}" for a in node.names)
    return {m for m in found if m.split(".")[0] == "vibro" and _is_module(m)}


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:  # ``from package.module import function``: not a module
        return False


def _closure(name: str) -> dict[str, str]:
    """Every vibro module reachable from ``name`` -> the module that imports it first."""
    seen, todo = {name: ""}, [name]
    while todo:
        current = todo.pop()
        for dep in _imports(current):
            # importing a.b.c runs a and a.b too
            parts = dep.split(".")
            for k in range(2, len(parts) + 1):
                step = ".".join(parts[:k])
                if step not in seen:
                    seen[step] = current
                    todo.append(step)
    return seen


def _reference_modules() -> list[str]:
    folder = ROOT / "vibro" / "references"
    return sorted(f"vibro.references.{p.stem}" for p in folder.glob("*.py") if p.stem != "__init__")


def test_references_never_reach_the_step_loop():
    modules = _reference_modules()
    assert "vibro.references.point_theory" in modules and "vibro.references.blekhman" in modules
    for module in modules:
        reached = _closure(module)
        bad = {m: by for m, by in reached.items() if m.startswith(UNREACHABLE_FROM_REFERENCES)}
        assert not bad, f"{module} reaches {bad} (module: imported by)"
        direct = {m for m in _imports(module) if m.startswith(NOT_IMPORTED_BY_REFERENCES)}
        assert not direct, f"{module} imports {direct}"


def test_the_check_sees_a_forbidden_import():
    # the closure follows lazy imports inside functions: the summary reaches the step loop
    assert "vibro.core.simulation" in _closure("vibro.analysis.summary")
    assert "vibro.core.simulation" in _closure("vibro.analysis.sweep")


def test_force_models_install_inside_vibro():
    assert Path(vibro.plugins.__file__).resolve().parent == ROOT / "plugins"
    assert importlib.util.find_spec("plugins") is None or "plugins" not in sys.modules
    from vibro.plugins import REGISTRY
    assert {"electromagnet", "bushing", "bulk_load", "induction_motor", "hand_arm"} <= set(REGISTRY)


def test_no_two_modules_share_a_name():
    names: dict[str, Path] = {}
    for folder in ("vibro", "plugins"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path.stem == "__init__":
                continue
            assert path.stem not in names, f"{path} and {names[path.stem]} share a name"
            names[path.stem] = path
