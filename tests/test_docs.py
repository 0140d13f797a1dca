"""The documents' names are alive: every file a page of docs/ or the README names (tests/...,
bench/..., scenes/..., vibro/..., plugins/..., docs/..., mjcf/..., studies/..., .ci/...; a bare
``test_x.py``, a test's ``::name``, a bare scene file, a bench case run by name) exists in the
repository, and every relative Markdown link (figures included) resolves, down to its
``#anchor`` on a page."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import ROOT

DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").rglob("*.md")])

#: a repository path: one of the top folders, not inside a longer path or a URL (``~/.cache/vibro``)
PATH = re.compile(r"(?<![\w./~:@-])((?:tests|bench|scenes|vibro|plugins|docs|mjcf|studies|\.ci)/[\w./*?-]*[\w*?/])")
#: a test file named bare, or with its test: ``test_x.py``, ``tests/test_x.py::test_y``
TEST_FILE = re.compile(r"(?<![\w./-])(?:tests/)?(test_\w+\.py)(?:::(\w+))?")
#: a test function in backticks, named without its file: ``test_force_law_three_ways``
TEST_NAME = re.compile(r"`(test_\w+)`")
#: a scene or model file named bare: ``two_gap_27p5hz.xml`` (not one an option writes: ``--write FITTED.xml``)
XML_FILE = re.compile(r"(?<![\w./-])([\w-]+\.xml)\b")
OUTPUT_OPTION = re.compile(r"--(write|out|save|json|csv|plot)[ =]$")
#: a bench case run by name, ``python -m bench run dem_speed``: a module bench/<kind>/NAME.py
#: (an upper-case NAME is a placeholder)
BENCH_RUN = re.compile(r"python -m bench run\s+([a-z_]\w*)")
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(([^()\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def _outside_fences(text: str) -> str:
    """The text with fenced code blocks blanked (line numbers kept): links there are not links."""
    out, fenced = [], False
    for line in text.splitlines():
        if FENCE.match(line):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else line)
    return "\n".join(out)


def slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading's text."""
    text = re.sub(r"[`*_]|<[^>]+>", "", heading.strip()).lower()
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(text: str) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for line in _outside_fences(text).splitlines():
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        s = slug(m.group(1))
        n = seen.get(s, 0)
        seen[s] = n + 1
        out.add(s if n == 0 else f"{s}-{n}")
    return out


def _python_attribute(root: Path, name: str) -> bool:
    """``bench/rectified_resonances.linear_p2p``: a module file with that name defined in it."""
    stem, _, attr = name.rpartition(".")
    module = root / f"{stem}.py"
    if not stem or not module.is_file():
        return False
    return re.search(rf"^\s*(def|class)\s+{re.escape(attr)}\b|^{re.escape(attr)}\s*[:=]", module.read_text(),
                     re.M) is not None


def _exists(root: Path, name: str) -> bool:
    if any(c in name for c in "*?"):
        return any(root.glob(name.rstrip("/")))
    return (root / name).exists() or _python_attribute(root, name)


def dead_names(text: str, doc: Path, root: Path = ROOT) -> list[str]:
    """Every name in ``text`` (the page ``doc`` of the repository at ``root``) that points at nothing."""
    dead: list[str] = []
    tests = root / "tests"
    for m in PATH.finditer(text):
        name = m.group(1)
        if not _exists(root, name):
            dead.append(name)
    defined: str | None = None
    for m in TEST_FILE.finditer(text):
        path = tests / m.group(1)
        if not path.is_file():
            dead.append(f"tests/{m.group(1)}")
        elif m.group(2) and not re.search(rf"^\s*def {m.group(2)}\b", path.read_text(), re.M):
            dead.append(f"tests/{m.group(1)}::{m.group(2)}")
    for m in TEST_NAME.finditer(text):
        if defined is None:
            defined = "\n".join(p.read_text() for p in sorted(tests.rglob("test_*.py")))
        if not re.search(rf"^\s*def {m.group(1)}\b", defined, re.M):
            dead.append(m.group(1))
    for m in BENCH_RUN.finditer(text):
        if not any((root / "bench").glob(f"*/{m.group(1)}.py")):
            dead.append(f"python -m bench run {m.group(1)}")
    models = {p.name for folder in ("scenes", "mjcf") for p in (root / folder).rglob("*.xml")}
    for m in XML_FILE.finditer(text):
        if m.group(1) not in models and not OUTPUT_OPTION.search(text[max(0, m.start() - 10):m.start()]):
            dead.append(m.group(1))
    prose = _outside_fences(text)
    for m in LINK.finditer(prose):
        target = m.group(1)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):          # http:, https:, mailto: ...
            continue
        file, _, anchor = target.partition("#")
        path = (doc.parent / file).resolve() if file else doc
        if not path.exists():
            dead.append(target)
        elif anchor and path.suffix == ".md" and anchor not in anchors(path.read_text()):
            dead.append(target)
    return list(dict.fromkeys(dead))


@pytest.mark.parametrize("doc", DOCS, ids=[str(d.relative_to(ROOT)) for d in DOCS])
def test_every_name_a_document_gives_exists(doc):
    assert dead_names(doc.read_text(), doc) == []


def test_the_checker_finds_dead_names_and_passes_live_ones(tmp_path):
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "test_contact_law.py").write_text("def test_restitution():\n    pass\n")
    (tmp_path / "bench" / "results").mkdir(parents=True)
    (tmp_path / "bench" / "sweep.py").write_text("def linear_p2p(x):\n    return x\n")
    (tmp_path / "bench" / "results" / "sweep.json").write_text("{}")
    (tmp_path / "bench" / "seeds").mkdir()
    (tmp_path / "bench" / "seeds" / "duffing_sweep.py").write_text("")
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "feeder.xml").write_text("<mujoco/>")
    (tmp_path / "docs" / "figures").mkdir(parents=True)
    (tmp_path / "docs" / "figures" / "speed.png").write_bytes(b"")
    (tmp_path / "docs" / "validation").mkdir()
    (tmp_path / "docs" / "validation" / "speed.md").write_text("# Speed\n\n## The bed, one core\n")
    doc = tmp_path / "docs" / "validation" / "README.md"
    live = ("`tests/test_contact_law.py`, test_contact_law.py::test_restitution, `test_restitution`, "
            "`python bench/sweep.py` (bench/results/sweep.json, bench/results/sweep*.json), "
            "`python -m bench run duffing_sweep`, `python -m bench run NAME`, `python -m bench run\nduffing_sweep --only x`, "
            "`bench/sweep.linear_p2p`, `scenes/feeder.xml` and `feeder.xml`, `--write fitted.xml`, ~/.cache/vibro, "
            "https://example.org/vibro/x, [speed](speed.md), [the bed](speed.md#the-bed-one-core), "
            "![speed](../figures/speed.png), docs/figures/speed.png\n"
            "```\n[not a link](nowhere.md)\n```\n")
    assert dead_names(live, doc, tmp_path) == []
    dead = ("Contact parameters (tests/test_contact_map.py); `test_contact_law.py::test_gone`; `test_gone`; "
            "`python bench/moved.py`, `bench/sweep.nothing`, bench/results/gone*.json; `python -m bench run gone`; "
            "`old.xml`; "
            "see docs/validation.md; [speed](spead.md), [the bed](speed.md#the-beds), "
            "![speed](figures/speed.png)")
    assert dead_names(dead, doc, tmp_path) == [
        "tests/test_contact_map.py", "bench/moved.py", "bench/sweep.nothing", "bench/results/gone*.json",
        "docs/validation.md", "tests/test_contact_law.py::test_gone", "test_gone", "python -m bench run gone",
        "old.xml", "spead.md", "speed.md#the-beds", "figures/speed.png"]
