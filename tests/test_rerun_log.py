"""Tests of vibro.core.rerun_log: a short feeder run saved to .rrd and read back with rerun's reader."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

from vibro.core import rerun_log  # noqa: E402
from vibro.core.scene import load  # noqa: E402
from vibro.core.simulation import Record, Simulation  # noqa: E402

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "em_feeder_50hz.xml"
DURATION_S = 0.2
SIGNAL_RATE_HZ = 2000.0
AXIS = np.array([math.cos(math.radians(20)), 0.0, math.sin(math.radians(20))])  # exciter axis of the scene


@pytest.fixture(scope="module")
def run():
    scene = load(SCENE)
    return scene, Simulation(scene, frame_rate_hz=250).run(DURATION_S)


@pytest.fixture(scope="module")
def saved(run, tmp_path_factory):
    scene, record = run
    path = tmp_path_factory.mktemp("rrd") / "feeder.rrd"
    stream = rerun_log.open_stream(save=str(path), recording_id="test-feeder", channels=record.channels)
    rerun_log.log_model(stream, scene.model)
    rerun_log.log_record(stream, scene.model, record, axis=AXIS, signal_rate_hz=SIGNAL_RATE_HZ, exaggerate=20.0)
    rerun_log.close(stream)
    return path


def temporal_chunks(path: Path, entity: str) -> list:
    return [c for c in RrdReader(path).store().stream() if c.entity_path == entity and not c.is_static]


def test_file_is_small_and_complete(saved):
    assert saved.is_file()
    assert 0 < saved.stat().st_size < 5e6
    reader = RrdReader(saved)
    assert [r.recording_id for r in reader.recordings()] == ["test-feeder"]
    assert reader.blueprints()


def test_entities_present(saved):
    paths = {c.entity_path for c in RrdReader(saved).store().stream()}
    expected = {"/world", "/world/trough", "/world/reactive_mass", "/world/trough/trough_bottom",
                "/world/world/floor", "/world/springs", "/world/display_scale"}
    expected |= {f"/signals/{g}/magnet" for g in ("gap_mm", "flux_mwb", "current_a", "force_n", "voltage_v")}
    expected |= {"/signals/trough_along_mm/trough", "/signals/trough_across_mm/trough"}
    assert expected <= paths
    assert not any("energy" in p for p in paths)


def test_gap_samples_follow_decimation(run, saved):
    scene, record = run
    steps = round(DURATION_S / scene.model.opt.timestep)
    every = round(1.0 / (SIGNAL_RATE_HZ * scene.model.opt.timestep))
    chunks = temporal_chunks(saved, "/signals/gap_mm/magnet")
    assert sum(c.num_rows for c in chunks) == math.ceil(steps / every)
    batch = chunks[0].to_record_batch()
    values = np.concatenate(batch.column("Scalars:scalars").to_pylist())
    times_ns = np.asarray(batch.column("sim_time").cast("int64"))
    np.testing.assert_array_equal(values, record["magnet.gap_m"][::every][: len(values)] * 1e3)
    np.testing.assert_array_equal(times_ns, np.round(record.time[::every][: len(values)] * 1e9))


def test_body_frames_and_springs_per_frame(run, saved):
    _, record = run
    # one rest pose from log_model at t = 0, then one row per recorded frame
    assert sum(c.num_rows for c in temporal_chunks(saved, "/world/trough")) == len(record.frame_time) + 1
    assert sum(c.num_rows for c in temporal_chunks(saved, "/world/springs")) == len(record.frame_time)


def test_layout_follows_channels(run):
    _, record = run
    assert rerun_log.signal_groups(record.channels) == [
        "gap_mm", "flux_mwb", "current_a", "force_n", "voltage_v", "trough_along_mm", "trough_across_mm"]
    assert rerun_log.signal_groups(["h.force_n", "h.energy_in_j"]) == ["force_n"]


def test_trough_components_project_on_axis_and_vertical_normal():
    normal = np.array([-AXIS[2], 0.0, AXIS[0]])  # in the x-z plane, pointing up
    start = np.array([0.1, 0.2, 0.3])
    along, across = np.array([0.0, 1e-3, -2e-3]), np.array([0.0, 5e-4, 1e-4])
    pos = start + along[:, None] * AXIS + across[:, None] * normal + [[0, 0, 0], [0, 7e-4, 0], [0, -1e-3, 0]]
    channels = [f"trough.pos_{c}_m" for c in "xyz"]
    record = Record(np.arange(3) * 1e-4, channels, ["m"] * 3, pos, np.empty(0),
                    np.empty((0, 1, 3)), np.empty((0, 1, 4)), np.empty((0, 0, 3)))
    got_along, got_across = rerun_log.trough_components(record, AXIS)
    np.testing.assert_allclose(got_along, along, atol=1e-15)
    np.testing.assert_allclose(got_across, across, atol=1e-15)


def test_exaggeration_scales_displacement_and_rotation():
    points = np.array([[[1.0, 2.0, 3.0]], [[1.1, 2.0, 2.9]]])
    np.testing.assert_allclose(rerun_log.exaggerated(points, 10.0)[1, 0], [2.0, 2.0, 2.0])
    half = 0.3
    q0 = np.array([math.cos(half), 0.0, math.sin(half), 0.0])          # 0.6 rad about y
    turn = np.array([math.cos(0.01), math.sin(0.01), 0.0, 0.0])       # 0.02 rad about world x
    q1 = np.zeros(4)
    mujoco.mju_mulQuat(q1, turn, q0)
    out = rerun_log.exaggerated_rotation(np.stack([q0, q1])[:, None], 3.0)
    np.testing.assert_allclose(out[0, 0], q0)
    expected = np.zeros(4)
    mujoco.mju_mulQuat(expected, np.array([math.cos(0.03), math.sin(0.03), 0.0, 0.0]), q0)
    np.testing.assert_allclose(out[1, 0], expected, atol=1e-12)
    np.testing.assert_array_equal(rerun_log.exaggerated_rotation(np.stack([q0, q1])[:, None], 1.0)[1, 0], q1)
