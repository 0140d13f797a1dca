"""The bulk load on the native engine (load.engine=dem): the same fill, feeds and probes as on
MuJoCo's contacts, and its errors."""

from __future__ import annotations

import numpy as np
import pytest

from vibro.errors import SceneError
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate
from vibro.plugins.load import dem

from conftest import ROOT

KINEMATIC = ROOT / "scenes" / "trough_kinematic.xml"
DEM = ["load.engine=dem", "sim.timestep_s=7.4074074e-5", "load.count=150", "load.fill_length_m=0.06",
       "trough.length_m=0.08", "load.settle_s=0.2"]


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("VIBRO_CACHE", str(tmp_path))


def test_hopping_bed_moves_forward_and_presses_with_its_weight():
    scene = load(KINEMATIC, DEM)
    summary, _ = simulate(scene, 0.5)
    figures = summary["load"]
    # reference: the mass is density x volume of the spheres drawn
    radii = scene.force("load").radii
    assert figures["load_mass_kg"] == pytest.approx(float(np.sum(2500 * 4 / 3 * np.pi * radii**3)), rel=1e-9)
    assert figures["load_engine"] == "dem"
    # reference: over whole periods the bottom carries the load's weight (Newton; the side walls
    # carry no vertical force without friction... they have some: 5 %)
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.05)
    assert figures["transport_velocity_mm_s"] > 20.0          # Gamma 2: hopping forward
    assert figures["airborne_fraction"] > 0.1


@pytest.mark.parametrize("scene_file, extra", [("trough_kinematic.xml", DEM), ("trough_dem.xml", ["load.count=50"])])
def test_a_periodic_trough_with_a_back_wall_is_refused_naming_the_wall(scene_file, extra):
    # the engine's period wraps a grain from the discharge end to x = 0, the back wall's face: it
    # would start inside the wall (open_trough's back wall is a plane, trough_dem.xml's a box)
    with pytest.raises(SceneError, match=r"trough_back_wall.*trough.back_wall=0"):
        load(ROOT / "scenes" / scene_file, extra + ["load.feed=periodic"])


def test_a_periodic_trough_with_a_lid_along_it_is_taken(tmp_path):
    # a box over the whole length (a lid) touches both ends of the period but stands across
    # neither: trough_dem.xml without its back wall (its open_trough's back_wall=0), with a lid
    text = (ROOT / "scenes" / "trough_dem.xml").read_text().replace("../mjcf/", f"{ROOT}/mjcf/")
    back = '<geom name="trough_back_wall" class="surface" type="box" size="0.0025 0.025 0.025" pos="-0.0025 0 0.025"/>'
    assert back in text
    lid = '<geom name="lid" class="surface" type="box" size="0.15 0.03 0.002" pos="0.15 0 0.06"/>'
    (tmp_path / "lidded.xml").write_text(text.replace(back, lid))
    scene = load(tmp_path / "lidded.xml", ["load.count=50", "load.feed=periodic", "trough.back_wall=0"])
    assert "lid" in [scene.model.geom(g).name for g in range(scene.model.ngeom)]
    assert scene.force("load").bed.periodic


def test_periodic_trough_wraps_and_keeps_the_travel():
    scene = load(KINEMATIC, DEM + ["load.feed=periodic", "trough.back_wall=0", "load.fill_length_m=0"])
    model = scene.force("load")
    assert model.bed.periodic
    assert dem.config(scene.model, dem.instance_of(scene.model))["periodic"]
    sim = Simulation(scene)
    record = sim.run(0.6)
    assert model.summary()["particles_reentered"] > 0         # particles crossed the seam
    assert model.reentered == 0                               # the engine wrapped them, not Python
    # two estimators of the bed's mean velocity: the travel of every particle (its position
    # plus what the wraps added) over the time, and the mean of the velocity signal; they agree
    # only if no wrap lost or added a trough length
    t = np.array(model.snap_time)
    travel = (model.snap_x[-1] - model.snap_x[0]).astype(float).mean() / (t[-1] - t[0])
    steps = (record.time >= t[0]) & (record.time < t[-1])
    assert travel == pytest.approx(float(record["load.velocity_m_s"][steps].mean()), rel=0.02)
    assert travel > 0.02


def test_batch_feed_parks_what_leaves_out_of_the_engine():
    scene = load(KINEMATIC, DEM + ["load.feed=batch", "trough.length_m=0.05", "load.fill_length_m=0.04"])
    summary, record = simulate(scene, 0.6)
    model = scene.force("load")
    parked = model.parked
    assert parked.any()
    assert np.all(model.bed.dem.flag[parked] == 0)                # out of the engine: no contacts, no motion
    # mass balance: the net mass through the section is the mass downstream of it (past it,
    # or gone) at the end less that at the start, within one particle (one on the section)
    x, _, _ = model.relative(model.data)
    after = parked | (x[:, 0] > model.section)
    before = np.asarray(model.snap_local[0]) > model.section
    assert record["load.passed_mass_kg"][-1] == pytest.approx(model.mass[after].sum() - model.mass[before].sum(),
                                                              abs=float(model.mass.max()))


def test_settled_start_is_the_same_cached_or_not(tmp_path):
    first = Simulation(load(KINEMATIC, DEM))
    assert any(p.name.startswith("settled-dem-") for p in tmp_path.iterdir())
    second = Simulation(load(KINEMATIC, DEM))
    np.testing.assert_array_equal(first.data.plugin_state, second.data.plugin_state)


@pytest.mark.parametrize("assignments, words", [
    (["load.shape=box"], ["trough_kinematic.xml", "'load'", "engine=dem takes shape=sphere", "'box'"]),
    (["sim.timestep_s=2e-4"], ["trough_kinematic.xml", "'load'", "needs a time step <=", "not 0.0002 s",
                               "sim.timestep_s"]),
    (["load.poisson_ratio=0.5"], ["load.poisson_ratio=0.5", "must be < 0.5"]),
    (["load.tangential_cap=both"], ["load.tangential_cap", "both"]),
    (["load.limit_force=yes"], ["load.limit_force", "yes"]),
])
def test_bad_engine_input_names_the_file_the_element_and_the_value(assignments, words):
    with pytest.raises(SceneError) as error:
        load(KINEMATIC, DEM + assignments)
    for word in words:
        assert word in str(error.value)


def test_the_contact_law_options_reach_the_engine():
    scene = load(KINEMATIC, DEM + ["load.limit_force=on", "load.tangential_cap=spring"])
    config = dem.config(scene.model, dem.instance_of(scene.model))
    assert (config["limit_force"], config["tangential_cap"]) == ("on", "spring")
    plain = load(KINEMATIC, DEM).model
    assert dem.config(plain, dem.instance_of(plain))["limit_force"] == "off"


def test_moving_bottom_parts_need_mujoco_contacts():
    with pytest.raises(SceneError, match="engine=dem sees the walls of one body only"):
        load(ROOT / "scenes" / "elastic_bottom.xml", ["load.engine=dem", "sim.timestep_s=5e-5"])


def test_loaded_feeder_trough_carries_the_bed():
    # the engine's reaction wrench goes onto the moving trough: over whole periods the bottom
    # takes the bed's weight (Newton), and the machine still runs at its supply frequency (0.6 s:
    # 30 periods, enough for the frequency to 1 % past the mounts' start-up swing at 2-5 Hz)
    scene = load(ROOT / "scenes" / "em_feeder_50hz_loaded.xml", ["load.engine=dem", "sim.timestep_s=1e-4",
                                                                  "load.count=150", "load.settle_s=0.2"])
    summary, _ = simulate(scene, 0.6)
    figures = summary["load"]
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.03)
    assert summary["dominant_frequency_hz"] == pytest.approx(50.0, rel=0.01)


def test_an_inflow_brings_its_particles_in_at_its_rate_and_weighs_on_the_bottom():
    # Reference: the inflow's definition: 60 more spheres, 600 a second from 0.1 s on, so all
    # are in by 0.2 s; then the bottom carries the weight of all 210 (Newton, 5 % as above).
    scene = load(KINEMATIC, DEM + ["load.inflow_count=60", "load.inflow_per_s=600", "load.inflow_from_s=0.1"])
    sim = Simulation(scene, frame_rate_hz=0)
    bulk = scene.force("load")
    sim.run(0.0995)
    assert bulk.released == 0 and np.all(bulk.bed.dem.flag[150:] == 0)
    sim.run(0.05)
    assert bulk.released == pytest.approx(30, abs=1)
    summary, _ = simulate(scene, 0.5)
    figures = summary["load"]
    assert figures["load_count"] == 210 and figures["inflow_released"] == 60
    assert figures["load_mass_kg"] == pytest.approx(float(bulk.mass.sum()), rel=1e-12)
    assert figures["load_mass_at_start_kg"] == pytest.approx(float(bulk.mass[:150].sum()), rel=1e-12)
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.05)


def test_an_inflow_on_mujoco_contacts_is_refused():
    with pytest.raises(SceneError, match=r"inflow_count=10 needs engine=dem"):
        load(KINEMATIC, ["load.engine=mujoco", "load.count=20", "load.inflow_count=10"])


def test_the_run_starts_with_every_particle_in_the_trough():
    # trough_dem.xml's shipped pour: one sphere bounces off the heap while it settles and rolls
    # off the discharge end (nothing stops a free sphere on a flat bottom); the run starts with it
    # back in the trough as the feed puts it (recirculate: at the inlet, on the bed), not hanging
    # past the end, and nothing counted as re-entered
    scene = load(ROOT / "scenes" / "trough_dem.xml")
    sim = Simulation(scene, frame_rate_hz=0)
    bulk = scene.force("load")
    x, _, _ = bulk.relative(sim.data)
    assert not bulk.outside(x).any()
    assert x[:, 0].max() <= bulk.length and x[:, 0].min() >= 0.0
    assert bulk.reentered == 0 and not bulk.offset.any()


def test_threads_default_to_the_cores_this_process_may_use_at_most_one_a_500_particles():
    # the rule of native/cores.c (engine_schema THREAD_PARTICLES), asked through ctypes: the
    # count asked is kept; 0 takes the CPU affinity's cores, at most one a 500 particles
    import os

    from vibro.plugins.load import engine_schema

    cores = len(os.sched_getaffinity(0))
    share = engine_schema.THREAD_PARTICLES
    assert dem.threads_for(3, 10) == 3
    assert dem.threads_for(0, 10) == 1
    assert dem.threads_for(0, 100 * share) == min(cores, 100, engine_schema.MAX_THREADS)
    scene = load(KINEMATIC, DEM)          # 150 spheres: one thread on any machine
    assert scene.force("load").bed.threads == 1
    summary, _ = simulate(scene, 0.05)
    assert summary["load"]["load_threads"] == 1
