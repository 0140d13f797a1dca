"""The pour (native/pour.c) is the one starting bed: it draws what numpy's generator draws from
the same seed, vibro's bulk load pours with it, and the engine opened by MuJoCo's own tools
(python -m mujoco.viewer) starts from the same bed; the fill box declares the pour's region."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from vibro.core.scene import load
from vibro.errors import SceneError
from vibro.plugins.load import dem
from vibro.plugins.load import engine_schema as schema

ROOT = Path(__file__).resolve().parents[1]
C = {c.name: c.value for c in schema.CONSTANTS}


def numpy_pour(n: int, seed: int, bound: float, start: float, span: float, width: float) -> np.ndarray:
    """The pour as numpy draws it: a lattice of POUR_PITCH bounding radii, POUR_SITES_FILLED of its
    sites taken by Generator.choice(replace=False), sorted, each centre jittered by uniform draws."""
    rng = np.random.default_rng(seed + int(C["POUR_SEED_OFFSET"]))
    pitch = C["POUR_PITCH"] * bound
    nx, ny = int(span // pitch), int(width // pitch)
    nz = math.ceil(math.ceil(n / C["POUR_SITES_FILLED"]) / (nx * ny))
    ix, iy, iz = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    sites = np.column_stack([start + (ix.ravel() + 0.5) * pitch + (span - nx * pitch) / 2,
                             -width / 2 + (iy.ravel() + 0.5) * pitch + (width - ny * pitch) / 2,
                             bound * C["POUR_LIFT"] + iz.ravel() * pitch])
    chosen = sites[np.sort(rng.choice(len(sites), n, replace=False))]
    return chosen + rng.uniform(-C["POUR_JITTER"], C["POUR_JITTER"], chosen.shape) * bound


# seeds of one and of two 32-bit words; beds small (Floyd's sampling) and over 10 000 sites
# (numpy's tail shuffle); a 1600-sphere bed of 5 mm spheres over a 400 x 100 mm bottom
CASES = [(1, 100, 0.0022, 0.0, 0.3, 0.05), (0, 1000, 0.0022, 0.0, 0.1, 0.05), (7, 1600, 0.0055, 0.01, 0.4, 0.1),
         (123, 9000, 0.0022, 0.0, 0.3, 0.05), (4294967296, 1000, 0.0022, 0.0, 0.3, 0.05), (10**9, 5, 0.003, 0.0, 0.1, 0.05)]


@pytest.mark.parametrize("seed, n, bound, start, span, width", CASES)
def test_the_pour_draws_what_numpy_draws(seed, n, bound, start, span, width):
    # reference: numpy's own Generator (default_rng, uniform, choice) on the same seed; tolerance: none
    radii = 0.002 * (1.0 + np.random.default_rng(seed).uniform(-0.1, 0.1, n))
    assert np.array_equal(dem.pour_radii(n, seed, 0.002, 0.1), radii)
    assert np.array_equal(dem.pour_centres(n, seed, bound, start, span, width),
                          numpy_pour(n, seed, bound, start, span, width))


def test_the_pour_keeps_its_particles_apart_and_reports_its_height():
    # reference: geometry; the lattice's pitch is 2.2 bounding radii and a jitter moves a centre
    # at most 0.05 of one along each axis: no two particles closer than 2.2 - 2 sqrt(3) 0.05 = 2.03
    n, bound = 1000, 0.0022
    centres = dem.pour_centres(n, 1, bound, 0.0, 0.1, 0.05)
    gaps = np.linalg.norm(centres[:, None] - centres[None], axis=2) + np.eye(n)
    assert gaps.min() >= (2.2 - 2 * math.sqrt(3) * 0.05) * bound
    assert centres[:, 2].max() + bound <= dem.pour_height(n, bound, 0.1, 0.05) + 0.05 * bound
    assert dem.pour_centres(n, 1, bound, 0.0, 0.004, 0.05) is None          # shorter than one site
    assert dem.pour_height(n, bound, 0.004, 0.05) == -1


@pytest.mark.parametrize("name", ["trough_dem.xml", "trough_dem_mesh.xml"])
def test_mujocos_viewer_starts_from_vibros_pour(name):
    # reference: vibro's pour of the same file (before its settling); tolerance: the radii equal,
    # the centres to 1e-12 m (the frame's rotation rounds differently in C and numpy)
    dem.register_engine()
    model = mujoco.MjModel.from_xml_path(str(ROOT / "scenes" / name))
    plain = dem.engine(model, mujoco.MjData(model))
    bed = load(ROOT / "scenes" / name, ["load.settle_s=0"]).force("load")
    assert np.array_equal(plain.radius, bed.radii)
    assert np.abs(plain.pos - bed.bed.poured).max() < 1e-12


def _with(tmp_path: Path, old: str, new: str) -> Path:
    text = (ROOT / "scenes" / "trough_dem.xml").read_text().replace("../mjcf/", f"{ROOT}/mjcf/")
    assert old in text
    path = tmp_path / "variant.xml"
    path.write_text(text.replace(old, new))
    return path


FILL = '<config key="fill" value="0 -0.025 0 0.1 0.025 0.05"/>'
LOAD = '<text name="vibro.load.plugin" data="bulk_load"/>'


def test_the_fill_box_is_the_bulk_loads_region(tmp_path):
    # reference: the file's fill box, x0..x1 = 0..0.1 m of the bottom; tolerance: equal
    p = load(ROOT / "scenes" / "trough_dem.xml", ["load.settle_s=0"]).force("load").p
    assert (p["fill_start_m"], p["fill_length_m"]) == (0.0, 0.1)
    moved = load(_with(tmp_path, FILL, '<config key="fill" value="0.05 -0.025 0 0.2 0.025 0.05"/>'),
                 ["load.settle_s=0"]).force("load").p
    assert (moved["fill_start_m"], moved["fill_length_m"]) == pytest.approx((0.05, 0.15), abs=1e-15)
    # the command line overrides the file's box
    assert load(ROOT / "scenes" / "trough_dem.xml", ["load.settle_s=0", "load.fill_length_m=0.2"]).force(
        "load").p["fill_length_m"] == 0.2


def test_a_fill_region_declared_twice_with_two_values_is_refused(tmp_path):
    path = _with(tmp_path, LOAD, LOAD + '<numeric name="vibro.load.fill_length_m" data="0.05"/>')
    with pytest.raises(SceneError) as error:
        load(path)
    assert str(path) in str(error.value) and 'value="0 -0.025 0 0.1 0.025 0.05"' in str(error.value)
    assert "vibro.load.fill_length_m=0.05" in str(error.value)


def test_a_fill_box_before_the_inlet_is_refused_naming_the_value(tmp_path):
    path = _with(tmp_path, FILL, '<config key="fill" value="-0.01 -0.025 0 0.1 0.025 0.05"/>')
    with pytest.raises(SceneError, match=r'<config key="fill" value="-0.01 .*fill_start_m=-0.01 must be >= 0'):
        load(path)


def test_the_engine_refuses_a_fill_box_that_does_not_hold_its_count(tmp_path):
    # MuJoCo's own tools: the box given holds 1000 spheres up to 43 mm, not 2000 (85 mm)
    path = _with(tmp_path, '<config key="count" value="1000"/>', '<config key="count" value="2000"/>')
    dem.register_engine()
    with pytest.raises(ValueError, match=r"fill box 0 -0.025 0 0.1 0.025 0.05: the pour of count=2000 particles "
                                         r"rises to z = 0.08\d* m, above its top 0.05 m"):
        mujoco.MjModel.from_xml_path(str(path))
    # vibro pours the same file with its own box for the count (the bulk load's region, as high as needed)
    assert load(path, ["load.settle_s=0"]).force("load").n == 2000
