"""Shared fixtures: paths and small helpers for running scenes."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import: the render tests draw offscreen (EGL) without a display

from vibro.core.scene import from_spec, load  # noqa: E402
from vibro.experiments.run import simulate  # noqa: E402

# the settled beds of the tests go to a cache of this session, never the user's ~/.cache/vibro
_CACHE = tempfile.mkdtemp(prefix="vibro-test-cache-")
os.environ["VIBRO_CACHE"] = _CACHE


def pytest_unconfigure(config):
    shutil.rmtree(_CACHE, ignore_errors=True)


ROOT = Path(__file__).resolve().parents[1]
SCENES = sorted((ROOT / "scenes").glob("*.xml"))


run_scene = simulate  # (scene, duration_s) -> (summary, record)


def run_spec(spec, duration_s: float, assignments=None):
    return run_scene(from_spec(spec, "built", assignments), duration_s)


def run_file(path, duration_s: float, assignments=None):
    return run_scene(load(path, assignments), duration_s)


@pytest.fixture
def feeder_path() -> Path:
    return ROOT / "scenes" / "em_feeder_50hz.xml"
