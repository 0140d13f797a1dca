"""The validation report's figures (bench/figlib, ``python -m bench run figures``): every registered
figure drawn from bench/results with its provenance, its house style (the command's own
``--check``), the report's references to the PNGs, and the errors for a missing or malformed
results file. Everything through the command, in its own process: no test imports the bench."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from PIL import Image

import vibro
from conftest import ROOT

DOCS = ROOT / "docs"
IMAGE = re.compile(r"!\[[^\]]*\]\((?:\.\./)?figures/([^)\s]+\.png)\)")   # docs/x.md or docs/validation/x.md


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bench", "run", "figures", *args], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)


@pytest.fixture(scope="module")
def registered() -> dict[str, list[str]]:
    """Every registered figure -> the results files it reads (python -m bench --list --json)."""
    listing = subprocess.run([sys.executable, "-m", "bench", "--list", "--json"], capture_output=True, text=True,
                             timeout=300, cwd=ROOT, check=True)
    return json.loads(listing.stdout)["figures"]


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    result = _run("--out", str(out))
    assert result.returncode == 0, result.stderr
    return out


def test_every_registered_figure_is_written_as_a_png_with_its_provenance(written, registered):
    assert len(registered) >= 15
    assert sorted(p.stem for p in written.glob("*.png")) == sorted(registered)
    for name, reads in registered.items():
        with Image.open(written / f"{name}.png") as image:
            assert image.format == "PNG"
            text = dict(image.text)
            pixels = np.asarray(image.convert("L"), dtype=float)
            width, height = image.size
        assert pixels.std() > 25.0, f"{name}: nearly blank (pixel std {pixels.std():.1f})"
        assert 900 <= width <= 1100 and 450 <= height <= 900, f"{name}: {width} x {height} px"
        assert text["Software"] == f"vibro {vibro.__version__}, mujoco {mujoco.__version__}", name
        sources = text["Source"].split(", ")
        assert sorted(sources) == sorted(reads), name    # a drawing opens exactly the files its source names
        assert all(s.startswith("bench/results/") and (ROOT / s).is_file() for s in sources), (name, sources)


def test_the_committed_figures_are_drawn_from_the_committed_results(registered):
    # each PNG in docs/figures names the SHA-256 of every results file it was drawn from (its
    # "Data" text); a results file re-measured without redrawing its figures fails here
    import hashlib

    stale = []
    for name, reads in registered.items():
        with Image.open(DOCS / "figures" / f"{name}.png") as image:
            data = dict(image.text).get("Data", "")
        drawn = dict(entry.rsplit(" ", 1) for entry in data.split(", ") if entry)
        assert sorted(drawn) == sorted(reads), f"{name}.png: drawn from {sorted(drawn)}, its source reads {reads}"
        for label, sha in drawn.items():
            if hashlib.sha256((ROOT / label).read_bytes()).hexdigest() != sha:
                stale.append(f"{name}.png is older than {label}")
    assert not stale, "; ".join(stale) + " (redraw: python -m bench run figures)"


def test_the_written_figures_name_the_digest_of_their_data(written, registered):
    import hashlib

    for name, reads in registered.items():
        with Image.open(written / f"{name}.png") as image:
            drawn = dict(entry.rsplit(" ", 1) for entry in dict(image.text)["Data"].split(", "))
        assert drawn == {label: hashlib.sha256((ROOT / label).read_bytes()).hexdigest() for label in reads}, name


def test_every_figure_keeps_the_house_style():
    # units on every axis, no offset notation, a legend naming a reference's source beside vibro's
    # line, exactly the results files declared; the check first shows that it catches a made-up
    # figure breaking each rule (bench/figlib/check.py)
    result = _run("--check")
    assert result.returncode == 0, result.stderr
    assert "figures keep the house style" in result.stdout


def test_the_report_embeds_every_figure_and_docs_figures_holds_only_those(registered):
    pages = sorted((DOCS / "validation").glob("*.md"))
    report = "\n".join(p.read_text() for p in pages)
    referenced = set()
    for md in DOCS.rglob("*.md"):
        referenced |= set(IMAGE.findall(md.read_text()))
    on_disk = {p.name for p in (DOCS / "figures").glob("*.png")}        # docs/figures/scenes/ is not ours
    assert {f"{name}.png" for name in registered} <= set(IMAGE.findall(report))   # every figure on a page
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
