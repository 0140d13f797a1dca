"""The bench as one suite: every case registered once, with the results it writes to bench/results
and (from bench/figlib's registry) the figures that read them, and the one block of machine and
versions that every results file carries.

A case is a module in one of the folders of KINDS whose ``main(argv) -> int`` is decorated with
``@case(results=[...])``; its name is the module's. ``python -m bench run NAME [ARGS]`` runs it
(ARGS go to the case), ``python -m bench --list`` lists them all. A case writes its results with
``write_results(name, figures)``, never by itself.
"""

from __future__ import annotations

import ast
import fnmatch
import importlib
import json
import os
import platform
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "bench"
RESULTS = BENCH / "results"

#: the folders of bench/ that hold cases, by kind: (folder, what its cases are)
KINDS = {
    "seeds": ("seeds", "reproductions of the seed documents' tables and figures"),
    "checks": ("checks", "vibro against closed forms and against itself: convergence, the two particle engines, "
               "a particle against the material-point theory, the controller"),
    "peers": ("peers", "the same case in another code (LIGGGHTS)"),
    "speed": ("speed", "speed and memory"),
    "figures": ("figlib", "figures and pictures drawn from the results (nothing simulated)"),
}
#: results files that no case writes: records made by hand, with where they come from
RECORDS = {
    "liggghts_spread01.json": "LIGGGHTS runs of the peer's bed with radii +-10 % at 12 % of the Rayleigh time, with "
                              "the kinematic drive's run-up (liggghts_peer.run_case as python -m bench run "
                              "liggghts_peer --cases sliding hopping --radius-spread 0.1 runs it; sliding_3s: 3 s, "
                              "the last 2.5 s), their figures copied by hand",
    "validate_before_split.json": "vibro validate --json before the bulk load and the engine were split (the rows "
                                  "the split was checked against)",
    "validate_split_comparison.json": "vibro validate --json after that split, row by row against "
                                      "validate_before_split.json",
    "dem_speed_million.json": "one dem_speed try at a million particles over the 0.2 s window of every N (python "
                              "-m bench run dem_speed --counts 1000000 --no-peer --threads 1): its printed line, "
                              "written with the machine block by hand",
    "run_million.json": "one `vibro run` of a million spheres, 0.02 s from a cold bed cache, under /usr/bin/time -v "
                        "(its command inside), its summary's stages and load figures, written with the machine block "
                        "by hand",
}
#: the keys of the block that write_results puts before a case's figures
BLOCK = ("command", "machine", "versions")


@dataclass(frozen=True)
class Case:
    """One registered case: ``main(argv) -> exit code``, the results files it writes (names or
    patterns in bench/results) and the pictures (paths under the repository, patterns)."""

    name: str
    kind: str
    module: str
    main: Callable[[list[str] | None], int | None]
    results: tuple[str, ...]
    pictures: tuple[str, ...]
    description: str

    @property
    def path(self) -> str:
        return self.module.replace(".", "/") + ".py"

    def writes(self, filename: str) -> bool:
        """Whether ``filename`` (in bench/results) is one of this case's results."""
        return any(fnmatch.fnmatchcase(filename, pattern) for pattern in self.results)

    def figures(self) -> list[str]:
        """The figures of bench/figlib that read one of this case's results."""
        from bench.figlib import FIGURES

        return [name for name, fig in FIGURES.items() if any(self.writes(f) for f in fig.reads)]


CASES: dict[str, Case] = {}


def _kind_of(module: str) -> str:
    parts = module.split(".")
    folders = {folder: kind for kind, (folder, _) in KINDS.items()}
    if len(parts) != 3 or parts[0] != "bench" or parts[1] not in folders:
        raise ValueError(f"a case lives in bench/<{'|'.join(folders)}>/NAME.py, not in {module}")
    return folders[parts[1]]


def _first_paragraph(text: str | None) -> str:
    lines = []
    for line in (text or "").strip().splitlines():
        if not line.strip():
            break
        lines.append(line.strip())
    return " ".join(lines)


def case(results: tuple[str, ...] | list[str] = (), pictures: tuple[str, ...] | list[str] = ()):
    """Register the decorated ``main(argv)`` as the case named after its module, writing
    ``results`` (file names or patterns in bench/results) and ``pictures`` (paths under the
    repository, patterns); its description is its module's first paragraph."""
    def register(main):
        module = main.__module__
        name = module.rsplit(".", 1)[-1]
        if name in CASES and CASES[name].module != module:
            raise ValueError(f"two cases named {name}: {CASES[name].module} and {module}")
        CASES[name] = Case(name, _kind_of(module), module, main, tuple(results), tuple(pictures),
                           _first_paragraph(sys.modules[module].__doc__))
        return main
    return register


# ------------------------------------------------------------------------------ finding cases

def modules() -> list[str]:
    """Every module in the folders of KINDS (cases and the modules they share), by file."""
    out = []
    for _, (folder, _) in KINDS.items():
        for path in sorted((BENCH / folder).glob("*.py")):
            if path.stem != "__init__":
                out.append(f"bench.{folder}.{path.stem}")
    return out


def _registers_a_case(path: Path) -> bool:
    """Whether a module's source decorates a function with ``@case(...)`` (read, not imported)."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.FunctionDef):
            for deco in node.decorator_list:
                target = deco.func if isinstance(deco, ast.Call) else deco
                if (isinstance(target, ast.Name) and target.id == "case") or \
                        (isinstance(target, ast.Attribute) and target.attr == "case"):
                    return True
    return False


def load_all() -> dict[str, Case]:
    """Import every module of the suite (nothing runs) and return the registry."""
    for module in modules():
        importlib.import_module(module)
    return CASES


def load_case(name: str) -> Case:
    """The case ``name``, importing only its own module; KeyError naming the cases there are."""
    found = [m for m in modules() if m.rsplit(".", 1)[-1] == name
             and _registers_a_case(ROOT / (m.replace(".", "/") + ".py"))]
    if len(found) > 1:
        raise ValueError(f"two cases named {name}: {', '.join(found)}")
    if found:
        importlib.import_module(found[0])
    if name not in CASES:
        names = sorted(m.rsplit(".", 1)[-1] for m in modules() if _registers_a_case(ROOT / (m.replace(".", "/") + ".py")))
        raise KeyError(f"no case named {name!r}; the cases: {', '.join(names)}")
    return CASES[name]


# ------------------------------------------------------------------------------------ running

@dataclass
class Run:
    """The case running now (``python -m bench run``): what write_results stamps on its results."""

    case: Case
    argv: list[str] = field(default_factory=list)
    started: float = field(default_factory=time.perf_counter)

    @property
    def command(self) -> str:
        return shlex.join(["python", "-m", "bench", "run", self.case.name, *self.argv])


_RUNNING: Run | None = None


def run(name: str, argv: list[str] | None = None) -> int:
    """Run the case ``name`` with ``argv`` (its own options); its exit code."""
    global _RUNNING
    found = load_case(name)
    argv = list(argv or [])
    saved = sys.argv
    sys.argv = [f"python -m bench run {name}", *argv]    # argparse's usage line names the command
    _RUNNING = Run(found, argv)
    try:
        code = found.main(argv)
    finally:
        _RUNNING, sys.argv = None, saved
    return 0 if code is None else int(code)


# ---------------------------------------------------------------------- the machine and results

def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith(("model name", "hardware", "cpu model")):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    if sys.platform == "darwin":
        import subprocess

        done = subprocess.run(["sysctl", "-n", "machdep.cpu.brand_string"], capture_output=True, text=True)
        if done.returncode == 0 and done.stdout.strip():
            return done.stdout.strip()
    return platform.processor() or platform.machine()


def _memory_gb() -> float | None:
    try:
        return round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        return None


def machine() -> dict:
    """The computer a result is made on: CPU model, cores (and those this process may use),
    memory [GB], operating system."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {"cpu": _cpu_model(), "cores": os.cpu_count(), "cores_usable": usable, "memory_gb": _memory_gb(),
            "os": platform.platform()}


def _plain(value):
    """JSON for the numpy scalars and arrays and the paths a case's figures may hold."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"{type(value).__name__} is not JSON: {value!r}")


def results_path(name: str) -> Path:
    """bench/results/NAME.json (NAME may carry its own suffix: .csv, .png)."""
    return RESULTS / (name if Path(name).suffix else f"{name}.json")


def write_results(name: str, figures: dict, out: str | Path | None = None) -> Path:
    """Write a case's ``figures`` to bench/results/NAME.json (or to ``out``) under the block
    every results file carries: the command that ran the case, the machine, the versions (vibro,
    mujoco, numpy, python: vibro.core.versions); ``wall_s``, the time since the case started,
    unless the figures have their own. Results in bench/results must be among the case's own."""
    from vibro.core.versions import versions

    path = Path(out) if out is not None else results_path(name)
    running = _RUNNING
    if running is not None and path.resolve().parent == RESULTS and not running.case.writes(path.name):
        raise ValueError(f"bench/results/{path.name} is not among the results of case {running.case.name} "
                         f"({', '.join(running.case.results) or 'none'}): name it in its @case(results=...)")
    clash = [k for k in BLOCK if k in figures]
    if clash:
        raise ValueError(f"the figures of {name} hold {', '.join(clash)}: write_results adds those")
    record = {"command": running.command if running else None, "machine": machine(), "versions": versions(),
              **figures}
    if running is not None and "wall_s" not in record:
        record["wall_s"] = time.perf_counter() - running.started
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(record, indent=1, default=_plain) + "\n")
    print(f"wrote {show(path)}", flush=True)
    return path


def show(path: str | Path) -> str:
    """A path relative to the repository where it is inside it."""
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def describe(cases: dict[str, Case] | None = None) -> dict:
    """The suite as data: its kinds, cases (what each writes, the figures that read it), the
    figures (what each reads) and the records no case writes (``python -m bench --list --json``)."""
    from bench.figlib import FIGURES

    cases = load_all() if cases is None else cases
    return {
        "kinds": {kind: {"folder": f"bench/{folder}", "description": text} for kind, (folder, text) in KINDS.items()},
        "cases": [{"name": c.name, "kind": c.kind, "module": c.module, "path": c.path,
                   "results": [f"bench/results/{r}" for r in c.results], "pictures": list(c.pictures),
                   "figures": c.figures(), "description": c.description}
                  for c in sorted(cases.values(), key=lambda c: (list(KINDS).index(c.kind), c.name))],
        "figures": {name: [f"bench/results/{r}" for r in fig.reads] for name, fig in FIGURES.items()},
        "records": {f"bench/results/{name}": text for name, text in RECORDS.items()},
    }
