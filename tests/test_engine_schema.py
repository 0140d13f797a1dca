"""The native engine's schema (plugins/load/engine_schema.py) is the one source of its settings
and state layout: the compiled library, dem.py and native/README.md agree with it."""

from __future__ import annotations

import ast
import math
import re
import sys
from pathlib import Path

import mujoco
import pytest

from vibro.plugins.load import dem
from vibro.plugins.load import engine_schema as schema

ROOT = Path(__file__).resolve().parents[1]
built = pytest.mark.skipif(dem.library_path() is None, reason="the native engine is not built")


def test_the_schema_imports_only_the_standard_library():
    # VIBRO_NO_NATIVE installs read the bulk load's parameters from it: nothing compiled, no numpy
    tree = ast.parse((ROOT / "plugins" / "load" / "engine_schema.py").read_text())
    imported = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
                for alias in node.names}
    imported |= {node.module.split(".")[0] for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom) and node.module}
    assert imported - {"__future__"} <= set(sys.stdlib_module_names)


def test_the_schema_is_consistent_and_dem_derives_from_it():
    schema.check()
    assert dem.ATTRIBUTES == tuple(s.key for s in schema.SETTINGS)
    assert dem.HEADER_FIELDS == schema.header_fields()
    assert dem.RAYLEIGH_SHARE == schema.RAYLEIGH_SHARE
    assert dem.HEADER_FIELDS["a1"] == slice(3, 6) and dem.HEADER_FIELDS["probe_wraps"] == 22
    assert max(f.stop if isinstance(f, slice) else f + 1 for f in dem.HEADER_FIELDS.values()) <= schema.HEADER_SIZE


def test_every_setting_has_what_the_bulk_load_reads():
    params = {s.param: s.key for s in schema.SETTINGS if s.param}
    assert params["radius_m"] == "radius" and params["youngs_modulus_pa"] == "youngs_modulus"
    assert params["wall_poisson_ratio"] == "wall_poisson" and params["count"] == "count"
    for s in schema.SETTINGS:
        assert s.kind in schema.KINDS and s.unit and s.doc
        if s.kind == "choice":
            assert s.default == s.choices[0]
    engine_only = {s.key for s in schema.SETTINGS if s.param is None}
    assert {"fill", "probe_geom", "clump", "skin", "max_contacts"} <= engine_only


def test_the_formulas_are_the_closed_forms():
    # reference: LIGGGHTS's beta(e) = ln e / sqrt(ln^2 e + pi^2) and the Rayleigh time
    # t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)); to rounding
    for e in (0.1, 0.5, 0.9, 1.0):
        assert dem.damping_beta(e) == pytest.approx(math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi**2),
                                                   rel=1e-15, abs=1e-300)
    assert dem.damping_beta(0.0) == -1.0
    shear = 1e7 / (2 * 1.3)
    assert dem.rayleigh_time(0.002, 2500.0, 1e7, 0.3) == pytest.approx(
        math.pi * 0.002 * math.sqrt(2500.0 / shear) / (0.1631 * 0.3 + 0.8766), rel=1e-15)


def test_the_readme_shows_the_schemas_settings():
    text = (ROOT / "plugins" / "load" / "native" / "README.md").read_text()
    begin, end = "<!-- engine_schema.markdown_settings begin -->\n", "<!-- engine_schema.markdown_settings end -->"
    assert text[text.index(begin) + len(begin):text.index(end)] == schema.markdown_settings()


def test_the_readme_shows_the_schemas_layout():
    text = (ROOT / "plugins" / "load" / "native" / "README.md").read_text()
    begin, end = "<!-- engine_schema.markdown_layout begin -->\n", "<!-- engine_schema.markdown_layout end -->"
    assert text[text.index(begin) + len(begin):text.index(end)] == schema.markdown_layout()


@built
def test_the_library_was_built_from_this_schema_and_lays_out_its_state_as_it_does():
    dem.require_engine("test")
    assert dem.built_schema_digest() == schema.digest()
    for n, k, nwall in [(1, 1, 0), (7, 16, 3), (1000, 5, 33)]:
        starts = {name: start for name, (start, _) in schema.state_offsets(n, k, nwall).items()}
        assert dem.built_layout(n, k, nwall) == starts


def model(config: dict, timestep: float = 1e-6) -> mujoco.MjModel:
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in {"count": 2, **config}.items())
    return mujoco.MjModel.from_xml_string(f"""<mujoco><option timestep="{timestep}" integrator="Euler"/>
      <extension><plugin plugin="vibro.dem"><instance name="load">{entries}</instance></plugin></extension>
      <worldbody><body name="trough"><plugin instance="load"/><geom name="floor" type="box" size="1 1 0.1"/>
      </body></worldbody></mujoco>""")


@built
def test_the_engine_stores_every_key_in_the_schemas_order():
    dem.require_engine("test")
    given = {"radius": "0.0021", "seed": "3", "skin": "0.0007", "tangential_cap": "spring", "probe_geom": "floor",
             "rotation": "locked", "limit_force": "on", "max_contacts": "5", "fill": "0 0 0 0.01 0.01 0.01"}
    m = model(given)
    mujoco.MjData(m)
    stored = dem.config(m, 0)
    assert {k: stored[k] for k in given} == given
    assert set(stored) == set(dem.ATTRIBUTES)
    bed = dem.engine(m, mujoco.MjData(m))
    assert len(bed.flag) == 2 and m.plugin_statenum[0] == schema.state_size(2, 5, 1)


def edges(setting: schema.Setting):
    """(value, accepted) at each end of a setting's range: the end itself and a step past it."""
    cases = []
    for end, exclusive, outward in ((setting.minimum, setting.exclusive, -1.0),
                                    (setting.maximum, setting.exclusive_maximum, 1.0)):
        if end is None:
            continue
        past = end + outward * (1.0 if setting.kind == "int" else max(abs(end), 1.0) * 1e-6)
        cases += [(end, not exclusive), (past, False)]
    return cases


RANGED = [s for s in schema.SETTINGS if s.kind in ("double", "int") and s.key not in ("count", "clump_mass")]


@built
@pytest.mark.parametrize("setting", RANGED, ids=[s.key for s in RANGED])
def test_the_engine_checks_each_range_of_the_schema_naming_the_key_and_value(setting):
    # the engine refuses a value out of the schema's range with a message that names the
    # instance, the key and the value; the ends themselves as the schema says (inclusive or not)
    dem.require_engine("test")
    for value, accepted in edges(setting):
        text = repr(float(value)) if setting.kind == "double" else str(int(value))
        if accepted:
            mujoco.MjData(model({setting.key: text}))
            continue
        with pytest.raises(ValueError, match=rf"instance load: config {setting.key}={re.escape(text)} must be"):
            mujoco.MjData(model({setting.key: text}))


@built
def test_a_choice_out_of_the_schema_is_refused_with_the_choices():
    dem.require_engine("test")
    with pytest.raises(ValueError, match=r"config rotation=tumbling must be free or locked"):
        mujoco.MjData(model({"rotation": "tumbling"}))
    with pytest.raises(ValueError, match=r"config fill=1 2 must be 6 numbers \[m\]"):
        mujoco.MjData(model({"fill": "1 2"}))


def test_the_readme_names_every_file_of_the_engine():
    native = ROOT / "plugins" / "load" / "native"
    text = (native / "README.md").read_text()
    files = sorted(p.name for p in [*native.glob("*.c"), *native.glob("*.h")])
    assert files and [f for f in files if f"| `{f}` |" not in text] == []
