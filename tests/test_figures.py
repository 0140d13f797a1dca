"""The validation report's figures (bench/figlib, ``python -m bench run figures``): every registered
figure drawn from bench/results, its style and provenance, the results files it reads, the report's
references to the PNGs, and the errors for a missing or malformed results file.

The one test module that imports the bench (bench.figlib): the figures are matplotlib objects it
looks into."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import time

import matplotlib.pyplot as plt
import mujoco
import numpy as np
import pytest
from matplotlib.ticker import ScalarFormatter
from PIL import Image

import vibro
from conftest import ROOT

from bench.figlib import figures

DOCS = ROOT / "docs"
UNIT = re.compile(r"\[[^\[\]]+\]")
#: a legend names where its reference comes from: a seed document, a bench file or peer, or vibro's own module
SOURCE = re.compile(r"seed 00\d|bench/|vibro\.(references|analysis|core|experiments)")
IMAGE = re.compile(r"!\[[^\]]*\]\((?:\.\./)?figures/([^)\s]+\.png)\)")   # docs/x.md or docs/validation/x.md


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    start = time.perf_counter()
    assert figures.main(["--out", str(out)]) == 0
    return out, time.perf_counter() - start


@pytest.fixture(scope="module")
def drawn():
    out = {}
    for name in figures.FIGURES:
        fig, sources = figures.draw(name)
        fig.canvas.draw()               # tick labels and offsets exist only after a draw
        out[name] = (fig, sources)
    yield out
    plt.close("all")


def test_every_registered_figure_is_written_as_a_png_with_its_provenance(written):
    out, wall = written
    assert len(figures.FIGURES) >= 15
    assert wall < 60.0, f"all figures took {wall:.0f} s"
    for name in figures.FIGURES:
        path = out / f"{name}.png"
        assert path.is_file(), name
        with Image.open(path) as image:
            assert image.format == "PNG"
            text = dict(image.text)
            pixels = np.asarray(image.convert("L"), dtype=float)
            width, height = image.size
        assert pixels.std() > 25.0, f"{name}: nearly blank (pixel std {pixels.std():.1f})"
        assert 900 <= width <= 1100 and 450 <= height <= 900, f"{name}: {width} x {height} px"
        assert text["Software"] == f"vibro {vibro.__version__}, mujoco {mujoco.__version__}", name
        sources = text["Source"].split(", ")
        assert sources, name
        assert all(s.startswith("bench/results/") and (ROOT / s).is_file() for s in sources), (name, sources)


def test_the_results_a_figure_reads_are_those_its_source_names(drawn):
    # the suite (python -m bench --list) tells which figures read a case's results from
    # Figure.reads, read off each figure's source: a drawing opens exactly those files
    for name, (_, sources) in drawn.items():
        assert sorted(sources) == sorted(f"bench/results/{r}" for r in figures.FIGURES[name].reads), name


def _shares_label(ax, which: str) -> bool:
    """True when an axes sharing this one's x (or y) axis carries the label."""
    group = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    return any((other.get_xlabel() if which == "x" else other.get_ylabel()) for other in group.get_siblings(ax))


def test_every_axis_label_carries_its_unit(drawn):
    for name, (fig, _) in drawn.items():
        plotted = [ax for ax in fig.axes if ax.has_data()]
        assert plotted, name
        for ax in plotted:
            for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
                assert label or _shares_label(ax, which), f"{name}: an unlabelled {which} axis"
                if label:
                    assert UNIT.search(label), f"{name}: {which} label {label!r} has no [unit]"


def test_no_axis_uses_offset_notation(drawn):
    assert plt.rcParams["axes.formatter.useoffset"] is False
    for name, (fig, _) in drawn.items():
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                formatter = axis.get_major_formatter()
                if isinstance(formatter, ScalarFormatter):
                    assert not formatter.get_useOffset(), name
                    assert formatter.get_offset() == "", f"{name}: offset {formatter.get_offset()!r}"


def test_every_legend_names_a_reference_with_its_source_and_vibro(drawn):
    for name, (fig, _) in drawn.items():
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        entries = [t.get_text().replace("\n", " ") for legend in legends for t in legend.get_texts()]
        assert entries, f"{name}: no legend"
        assert any(SOURCE.search(e) for e in entries), f"{name}: no entry names a source: {entries}"
        assert any(e.startswith("vibro") for e in entries), f"{name}: no entry is vibro's: {entries}"


def test_the_report_embeds_every_figure_and_docs_figures_holds_only_those():
    pages = sorted((DOCS / "validation").glob("*.md"))
    report = "\n".join(p.read_text() for p in pages)
    referenced = set()
    for md in DOCS.rglob("*.md"):
        referenced |= set(IMAGE.findall(md.read_text()))
    on_disk = {p.name for p in (DOCS / "figures").glob("*.png")}        # docs/figures/scenes/ is not ours
    assert {f"{name}.png" for name in figures.FIGURES} <= set(IMAGE.findall(report))   # every figure on a page
    assert referenced - on_disk == set(), "referenced but not in docs/figures"
    assert on_disk - referenced == set(), "in docs/figures but referenced from no page of docs/"
    for md in DOCS.rglob("*.md"):
        lines = md.read_text().splitlines()
        for i, line in enumerate(lines):   # every embedded figure has its italic caption on the next line
            if IMAGE.search(line):
                caption = lines[i + 1].strip()
                assert caption.startswith("*") and caption.endswith("*") and len(caption) > 40, f"{md.name}: {line}"
    index = (DOCS / "validation" / "README.md").read_text()
    assert "python -m bench run figures" in "\n".join(index.splitlines()[:30])


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bench", "run", "figures", *args], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)


def test_a_missing_results_file_stops_with_exit_code_2_naming_it(tmp_path):
    result = _run("--results", str(tmp_path), "--out", str(tmp_path / "out"), "--only", "duffing_sweep")
    assert result.returncode == 2
    assert "duffing_sweep.json" in result.stderr and "missing" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out" / "duffing_sweep.png").exists()


def test_a_results_file_without_a_key_stops_with_exit_code_2_naming_file_and_key(tmp_path):
    data = json.loads((ROOT / "bench" / "results" / "duffing_sweep.json").read_text())
    del data["harmonic_balance_band_hz"]
    (tmp_path / "duffing_sweep.json").write_text(json.dumps(data))
    (tmp_path / "sync_torque_curve.json").write_text("{not json")
    result = _run("--results", str(tmp_path), "--out", str(tmp_path / "out"), "--only", "duffing_sweep")
    assert result.returncode == 2
    assert "duffing_sweep.json" in result.stderr and "harmonic_balance_band_hz" in result.stderr
    assert "Traceback" not in result.stderr
    result = _run("--results", str(tmp_path), "--out", str(tmp_path / "out"), "--only", "sync_torque_alpha")
    assert result.returncode == 2
    assert "sync_torque_curve.json" in result.stderr and "not valid JSON" in result.stderr
    assert "Traceback" not in result.stderr


def test_only_draws_the_figures_named(tmp_path):
    shutil.copy(ROOT / "bench" / "results" / "dem_repose.json", tmp_path)
    result = _run("--results", str(tmp_path), "--out", str(tmp_path / "out"), "--only", "repose")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["repose.png"]
