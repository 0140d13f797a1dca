"""A scene declares its bed once: the engine instance's config that MuJoCo's own tools read is
the bed vibro runs (count, radii, materials), a second declaration with another value is refused."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from vibro.core.scene import load
from vibro.errors import SceneError
from vibro.plugins.load import dem
from vibro.plugins.load.engine_schema import SETTINGS

ROOT = Path(__file__).resolve().parents[1]
DECLARING = [p for p in sorted((ROOT / "scenes").glob("*.xml")) if '<plugin plugin="vibro.dem"' in p.read_text()]
BED_KEYS = [s for s in SETTINGS if s.param is not None]


def engine_config(spec: mujoco.MjSpec) -> dict[str, str]:
    (instance,) = [i for i in spec.plugins if i.plugin_name == dem.PLUGIN]
    return dict(instance.config)


def test_the_shipped_scenes_that_declare_the_engine_are_found():
    assert {p.name for p in DECLARING} >= {"trough_dem.xml", "trough_dem_mesh.xml"}


@pytest.mark.parametrize("path", DECLARING, ids=lambda p: p.name)
def test_mujocos_viewer_and_vibro_run_the_same_bed(path):
    # reference: the file itself, read by plain MuJoCo (python -m mujoco.viewer); tolerance: equal
    dem.register_engine()
    viewer = engine_config(mujoco.MjSpec.from_file(str(path)))
    scene = load(path, ["load.settle_s=0"])
    ours = engine_config(scene.spec)
    compared = [s.key for s in BED_KEYS if s.key in viewer]
    assert {"count", "radius", "radius_spread", "density", "friction", "restitution"} <= set(compared)
    for key in compared:
        assert _value(ours[key]) == _value(viewer[key]), key
    # the radii: one pour (native/pour.c) draws them for the viewer's engine and for vibro
    model = mujoco.MjModel.from_xml_path(str(path))
    plain = dem.engine(model, mujoco.MjData(model))
    assert len(plain.radius) == int(viewer["count"])
    assert np.array_equal(plain.radius, scene.force("load").radii)


def _value(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _variant(tmp_path: Path, extra: str) -> Path:
    text = (ROOT / "scenes" / "trough_dem.xml").read_text().replace("../mjcf/", f"{ROOT}/mjcf/")
    text = text.replace('<text name="vibro.load.plugin" data="bulk_load"/>',
                        f'<text name="vibro.load.plugin" data="bulk_load"/>{extra}')
    path = tmp_path / "declared_twice.xml"
    path.write_text(text)
    return path


def test_a_setting_declared_twice_with_two_values_is_refused_naming_both(tmp_path):
    path = _variant(tmp_path, '<numeric name="vibro.load.radius_m" data="0.003"/>')
    with pytest.raises(SceneError) as error:
        load(path)
    message = str(error.value)
    assert str(path) in message and "radius" in message
    assert 'value="0.002"' in message and "vibro.load.radius_m=0.003" in message


def test_the_same_value_twice_is_taken_and_the_command_line_overrides_the_config(tmp_path):
    path = _variant(tmp_path, '<numeric name="vibro.load.radius_m" data="0.002"/>')
    assert load(path, ["load.settle_s=0"]).force("load").p["radius_m"] == 0.002
    scene = load(ROOT / "scenes" / "trough_dem.xml", ["load.radius_m=0.0025", "load.count=50", "load.settle_s=0"])
    config = engine_config(scene.spec)
    assert float(config["radius"]) == 0.0025 and int(config["count"]) == 50
    assert np.all(np.abs(scene.force("load").radii / 0.0025 - 1) <= 0.1 + 1e-12)


def test_a_bad_value_in_the_config_names_the_file_the_instance_and_the_key(tmp_path):
    text = (ROOT / "scenes" / "trough_dem.xml").read_text().replace("../mjcf/", f"{ROOT}/mjcf/")
    path = tmp_path / "bad.xml"
    path.write_text(re.sub(r'<config key="radius" value="[^"]*"/>', '<config key="radius" value="-1"/>', text))
    with pytest.raises(SceneError) as error:
        load(path)
    assert str(path) in str(error.value) and "radius" in str(error.value) and "load_engine" in str(error.value)
