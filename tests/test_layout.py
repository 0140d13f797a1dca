"""The layout is the architecture: vibro's layers as a contract, force models inside vibro's
namespace, no two modules sharing a name.

The layers, lowest first (README, "Architecture"): a module may import its own layer and those
below, never one above, and no modules import each other in a circle. The check reads every
module's source: top-level and function-level imports, relative imports and
``importlib.import_module("...")`` / ``__import__("...")`` with a literal name.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import sys
from pathlib import Path

import vibro
import vibro.plugins

ROOT = Path(__file__).resolve().parents[1]

#: (layer, the packages and modules in it), lowest first.
LAYERS = (
    ("errors", ("vibro.errors",)),
    ("core", ("vibro.core",)),
    ("references", ("vibro.references",)),
    ("force models", ("vibro.plugins",)),
    ("builders", ("vibro.builders",)),
    ("analysis", ("vibro.analysis",)),
    ("experiments", ("vibro.experiments",)),
    ("validation", ("vibro.validation",)),
    ("ui", ("vibro.ui",)),
)
#: The package root is the public facade (``from vibro import load, Simulation``): its names
#: resolve on first use, and every layer may read ``vibro.__version__`` from it.
FACADE = "vibro"
#: What a reference must never reach, through anything it imports: the step loop, and the scene
#: loader and registry through which a scene's force models (the code under test) are loaded.
UNREACHABLE_FROM_REFERENCES = ("vibro.core.simulation", "vibro.core.scene", "vibro.core.registry")


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[0] == "plugins":             # the repository's plugins/ installs as vibro.plugins
        parts.insert(0, "vibro")
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def sources(root: Path = ROOT) -> dict[str, Path]:
    """Every module of vibro (plugins/ as vibro.plugins) -> its file."""
    return {module_name(p, root): p for folder in ("vibro", "plugins") for p in sorted((root / folder).rglob("*.py"))}


def layer_of(module: str) -> int | None:
    for index, (_, members) in enumerate(LAYERS):
        if any(module == m or module.startswith(m + ".") for m in members):
            return index
    return None


def imports_of(module: str, source: str, known: set[str]) -> set[str]:
    """The vibro modules that ``source`` (module ``module``) imports anywhere, lazily included."""
    package = module if source_is_package(module, known) else module.rpartition(".")[0]
    found: set[str] = set()

    def add(name: str, names=()):
        for sub in names:
            if f"{name}.{sub}" in known:
                found.add(f"{name}.{sub}")
                continue
            found.add(name)
        if not names:
            found.add(name)

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            add(base, [a.name for a in node.names])
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in ("import_module", "__import__"):
                add(node.args[0].value)
    return {m for m in found if m.split(".")[0] == "vibro" and m != module}


def source_is_package(module: str, known: set[str]) -> bool:
    return any(other.startswith(module + ".") for other in known)


def graph(root: Path = ROOT) -> dict[str, set[str]]:
    files = sources(root)
    known = set(files)
    return {m: {d for d in imports_of(m, p.read_text(), known) if d in known} for m, p in files.items()}


def upward_imports(edges: dict[str, set[str]]) -> list[str]:
    bad = []
    for module, deps in sorted(edges.items()):
        if module == FACADE:
            continue
        own = layer_of(module)
        for dep in sorted(deps):
            if dep == FACADE:
                continue
            theirs = layer_of(dep)
            if own is None or theirs is None:
                bad.append(f"{module} -> {dep}: not in the layer table")
            elif theirs > own:
                bad.append(f"{module} ({LAYERS[own][0]}) imports {dep} ({LAYERS[theirs][0]})")
    return bad


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Groups of modules that import each other in a circle (strongly connected, Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w == FACADE:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def reached(edges: dict[str, set[str]], start: str) -> set[str]:
    seen, todo = {start}, [start]
    while todo:
        for dep in edges.get(todo.pop(), ()):
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def test_no_import_runs_up_the_layers():
    edges = graph()
    assert len(edges) > 80 and all(layer_of(m) is not None for m in edges if m != FACADE)
    assert upward_imports(edges) == []


def test_no_modules_import_each_other_in_a_circle():
    assert circles(graph()) == []


def test_references_never_reach_the_step_loop():
    edges = graph()
    for module in (m for m in edges if m.startswith("vibro.references.")):
        assert not reached(edges, module) & set(UNREACHABLE_FROM_REFERENCES), module


def test_the_check_catches_an_upward_import_and_a_circle(tmp_path):
    # a made-up tree: the core imports the analysis inside a function, the analysis imports a
    # force model through importlib, and two analysis modules import each other
    files = {
        "vibro/__init__.py": "",
        "vibro/core/__init__.py": "",
        "vibro/core/scene.py": "def f():\n    from vibro.analysis import summary\n",
        "vibro/analysis/__init__.py": "",
        "vibro/analysis/summary.py": "import importlib\nimportlib.import_module('vibro.plugins.magnet')\n"
                                     "from . import periodic\n",
        "vibro/analysis/periodic.py": "from vibro.analysis.summary import x\n",
        "plugins/__init__.py": "",
        "plugins/magnet.py": "from vibro.core import scene\n",
    }
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    edges = graph(tmp_path)
    assert upward_imports(edges) == ["vibro.core.scene (core) imports vibro.analysis.summary (analysis)"]
    assert circles(edges) == [["vibro.analysis.periodic", "vibro.analysis.summary", "vibro.core.scene",
                               "vibro.plugins.magnet"]]
    del edges["vibro.analysis.periodic"]
    assert circles(edges) == [["vibro.analysis.summary", "vibro.core.scene", "vibro.plugins.magnet"]]


def test_force_models_install_inside_vibro():
    assert Path(vibro.plugins.__file__).resolve().parent == ROOT / "plugins"
    assert importlib.util.find_spec("plugins") is None or "plugins" not in sys.modules
    from vibro.core.registry import registered
    assert {"electromagnet", "bushing", "bulk_load", "induction_motor", "hand_arm"} <= set(registered())


def test_every_force_model_module_is_registered_once():
    # adding a force model is one file plus one line under [project.entry-points."vibro.force_models"]
    from vibro.core.force_model import ForceModel
    from vibro.core.registry import registered

    classes = registered()
    modules = {cls.__module__ for cls in classes.values()}
    for module, path in sources().items():
        if not module.startswith("vibro.plugins.") or path.stem == "__init__":
            continue
        spec = importlib.import_module(module)
        defined = [v for v in vars(spec).values() if isinstance(v, type) and issubclass(v, ForceModel)
                   and v.__module__ == module and v is not ForceModel and not v.__name__.startswith("_")]
        if defined:
            assert module in modules, f"{module} defines {defined[0].__name__} but registers none"
    assert len(set(classes.values())) == len(classes)


def test_no_two_modules_share_a_name():
    names: dict[str, Path] = {}
    for folder in ("vibro", "plugins"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path.stem == "__init__":
                continue
            assert path.stem not in names, f"{path} and {names[path.stem]} share a name"
            names[path.stem] = path
