"""The bulk load's set-up: shapes, feeds, errors, and the settled start."""

from __future__ import annotations

import numpy as np
import pytest

from vibro.errors import SceneError
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate

from conftest import ROOT

KINEMATIC = ROOT / "scenes" / "trough_kinematic.xml"
SMALL = ["load.count=40", "load.fill_length_m=0.04", "trough.length_m=0.1", "load.settle_s=0.2"]


@pytest.mark.parametrize("shape", ["clump", "grain", "box"])
def test_other_shapes_have_the_mass_asked_and_move_forward(shape):
    scene = load(KINEMATIC, SMALL + [f"load.shape={shape}", "load.radius_spread=0"])
    summary, _ = simulate(scene, 0.3)
    figures = summary["load"]
    # Reference: mass = density x volume of the equal-volume sphere (clumps: the two spheres'
    # union, their lens counted once; grains: the hull scaled to that volume); 2 % for the
    # clump, whose inertia MuJoCo sums over overlapping geoms.
    sphere = 2500 * 4 / 3 * np.pi * 0.002**3
    assert figures["load_mass_kg"] == pytest.approx(40 * sphere, rel=0.02)
    assert figures["transport_velocity_mm_s"] > 10.0  # hopping at Gamma 2: forward


def test_batch_feed_removes_what_leaves_the_discharge_end():
    scene = load(KINEMATIC, SMALL + ["load.feed=batch", "trough.length_m=0.05", "load.fill_length_m=0.04"])
    summary, record = simulate(scene, 0.6)
    load_model = scene.force("load")
    parked = int(load_model.parked.sum())
    assert parked > 0
    # what left passed the mass-flow section: mass balance within one particle
    assert record["load.passed_mass_kg"][-1] == pytest.approx(load_model.mass[load_model.parked].sum(),
                                                              abs=float(load_model.mass.max()))


def test_recirculated_particles_land_on_the_bed_not_in_it():
    scene = load(KINEMATIC, SMALL + ["trough.length_m=0.06", "load.hopper_length_m=0.02"])
    sim = Simulation(scene)
    sim.run(0.5)
    load_model = scene.force("load")
    assert load_model.reentered > 0
    x, _, _ = load_model.relative(sim.data)
    gaps = np.linalg.norm(x[:, None] - x[None], axis=-1) - (load_model.top[:, None] + load_model.top[None])
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() > -0.05 * load_model.top.min()  # no deep overlap anywhere (soft contacts: a little)


def test_settled_start_is_the_same_cached_or_not(tmp_path, monkeypatch):
    monkeypatch.setenv("VIBRO_CACHE", str(tmp_path))
    first = Simulation(load(KINEMATIC, SMALL)).data.qpos.copy()
    assert list(tmp_path.iterdir())
    second = Simulation(load(KINEMATIC, SMALL)).data.qpos.copy()
    np.testing.assert_array_equal(first, second)


@pytest.mark.parametrize("assignment, words", [
    ("load.bottom=trough_wall_left", ["trough_kinematic.xml", "bottom", "trough_wall_left", "box"]),
    ("load.restitution=1.2", ["trough_kinematic.xml", "restitution", "1.2"]),
    ("load.fill_length_m=2", ["trough_kinematic.xml", "fill region", "does not fit"]),
    ("load.shape=cylinder", ["shape", "cylinder", "sphere"]),
    # e = 0.1 in 1 ms collisions: solref timeconst 0.33 ms < 2 steps of 0.25 ms (MuJoCo's refsafe)
    ("load.wall_restitution=0.1", ["trough_kinematic.xml", "wall_restitution=0.1", "time step", "0.00025"]),
])
def test_bad_load_input_names_the_file_the_element_and_the_value(assignment, words):
    with pytest.raises(SceneError) as error:
        load(KINEMATIC, SMALL + [assignment])
    for word in words:
        assert word in str(error.value)
