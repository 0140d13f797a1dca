"""The bench is one suite (bench/suite.py): every script in bench/ is a registered case or a module
the cases share, each case names the results it writes, every results file has a case (or is a
record made by hand), one entry point (``python -m bench``), no ``sys.path`` edits, and the tests
keep out of the bench. The suite is read through ``python -m bench --list --json`` in a process
of its own: it imports every case (nothing is run) and this module imports nothing of bench."""

from __future__ import annotations

import ast
import fnmatch
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT

BENCH = ROOT / "bench"
RESULTS = BENCH / "results"
#: the bench's package files: the package itself, its entry point
PACKAGE_FILES = {BENCH / "__init__.py", BENCH / "__main__.py"}


def _bench(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bench", *args], capture_output=True, text=True, timeout=300,
                          cwd=ROOT)


@pytest.fixture(scope="module")
def listed() -> dict:
    start = time.perf_counter()
    done = _bench("--list", "--json")
    wall = time.perf_counter() - start
    assert done.returncode == 0, done.stderr
    assert wall < 120.0, f"listing the suite (importing every case) took {wall:.0f} s"
    return json.loads(done.stdout)


def _module(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imported(path: Path) -> set[str]:
    """The bench modules a file imports (absolute and relative, anywhere in it)."""
    package = _module(path) if path.name == "__init__.py" else _module(path).rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}
    return {m for m in found if m == "bench" or m.startswith("bench.")}


def _edits_sys_path(path: Path) -> bool:
    """Whether a file calls sys.path.insert / append / extend anywhere."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in ("insert", "append", "extend") and isinstance(node.func.value, ast.Attribute) \
                and node.func.value.attr == "path" and isinstance(node.func.value.value, ast.Name) \
                and node.func.value.value.id == "sys":
            return True
    return False


def _sources() -> list[Path]:
    return sorted(p for p in BENCH.rglob("*.py") if RESULTS not in p.parents)


def test_every_script_in_bench_is_a_case_or_a_module_the_cases_share(listed):
    cases = {c["path"] for c in listed["cases"]}
    assert all((ROOT / path).is_file() for path in cases)
    imported = set().union(*(_imported(p) for p in _sources()))
    loose = []
    for path in _sources():
        if path in PACKAGE_FILES or str(path.relative_to(ROOT)) in cases:
            continue
        if _module(path) not in imported:
            loose.append(str(path.relative_to(ROOT)))
    assert not loose, f"neither a registered case (@suite.case) nor imported by one: {loose}"


def test_one_entry_point_and_no_sys_path_edits():
    for path in sorted(p for p in BENCH.rglob("*") if p.is_file() and RESULTS not in p.parents):
        if path.suffix not in (".py", ".md", ".in", ".txt", ".toml"):
            continue
        text = path.read_text()
        assert "sys.path" not in text, f"{path.relative_to(ROOT)} edits or names sys.path"
        if path.suffix == ".py" and path != BENCH / "__main__.py":
            assert '__name__ == "__main__"' not in text, \
                f"{path.relative_to(ROOT)} runs on its own: python -m bench run NAME is the entry point"


def test_no_test_imports_the_bench():
    for path in sorted((ROOT / "tests").glob("*.py")):
        assert not _imported(path), f"{path.name} imports {sorted(_imported(path))}"
        assert not _edits_sys_path(path), f"{path.name} edits sys.path (to reach bench/ as a folder of scripts?)"


def test_every_case_names_what_it_writes_and_every_result_has_a_case(listed):
    kinds = listed["kinds"]
    patterns = []
    for case in listed["cases"]:
        assert case["kind"] in kinds and case["path"].startswith(kinds[case["kind"]]["folder"] + "/"), case["name"]
        assert case["description"], case["name"]
        if case["kind"] == "figures":
            assert case["results"] or case["pictures"], case["name"]
        else:
            assert case["results"], f"{case['name']} names no results file"
        assert all(r.startswith("bench/results/") for r in case["results"]), case["name"]
        patterns += case["results"]
    assert len({c["name"] for c in listed["cases"]}) == len(listed["cases"])
    on_disk = sorted(str(p.relative_to(ROOT)) for p in RESULTS.iterdir() if p.is_file())
    orphans = [f for f in on_disk if f not in listed["records"] and not any(fnmatch.fnmatchcase(f, p) for p in patterns)]
    assert not orphans, f"results no case writes (and no record explains): {orphans}"
    assert all((ROOT / record).is_file() for record in listed["records"])


def test_every_figure_reads_results_a_case_writes(listed):
    patterns = [r for c in listed["cases"] for r in c["results"]]
    for name, reads in listed["figures"].items():
        assert reads, name
        for path in reads:
            assert path in listed["records"] or any(fnmatch.fnmatchcase(path, p) for p in patterns), (name, path)
    readers = {f for c in listed["cases"] for f in c["figures"]}
    assert readers == set(listed["figures"]), "a figure whose results no case lists"


def test_an_unknown_case_is_refused_with_the_names_there_are():
    done = _bench("run", "no_such_case")
    assert done.returncode == 2
    assert "no_such_case" in done.stderr and "rectified_resonances" in done.stderr
    assert "Traceback" not in done.stderr
    done = _bench("run", "point_theory_curve", "--help")
    assert done.returncode == 0 and "python -m bench run point_theory_curve" in done.stdout
