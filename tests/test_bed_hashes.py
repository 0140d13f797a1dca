"""Bit-for-bit guard of the bulk load on both engines: each case pours and settles a small bed
on a shipped scene, runs it a few periods and hashes MuJoCo's whole integration state (the
native engine's plugin state included) after the settling and after the run.

The hashes were taken before the bulk load and the native engine were split into modules
(issue "One path for the bulk material"); a change that moves code must leave them as they are.
A change that means to alter the physics updates them in the same commit and says why.

Changed since, and why: when the engine's own start became vibro's pour (native/pour.c), the
states of ``inertial_conveyor_loaded`` and ``trough_dem_clump`` changed in history slots no
contact uses (the engine's old lattice overlapped there, and its contacts' histories stayed in
the state beyond each particle's count); their records and summaries, the third hash, did not.
The plain-MuJoCo hashes of trough_dem.xml and trough_dem_mesh.xml changed with that start.
When the engine came to keep its contact histories slot by slot (native/contact.h), the hashes
stayed: they are taken with the histories put back in particle order (``state_hash``).
Regenerate with ``python tests/test_bed_hashes.py``.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.validation import KINEMATIC_MUJOCO

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["load.count=120", "load.settle_s=0.05"]
AT_END = ["load.fill_start_m=0.2"]
MUJOCO = list(KINEMATIC_MUJOCO)      # the kinematic trough's MuJoCo-contact reference   # the bed at the discharge end: the feed acts within the run

# name: (scene, --set assignments, simulated seconds after the settling)
CASES = {
    "trough_dem": ("trough_dem.xml", SMALL, 0.04),
    "trough_dem_recirculate": ("trough_dem.xml", SMALL + AT_END, 0.1),
    "trough_dem_threads": ("trough_dem.xml", SMALL + ["load.threads=2"], 0.04),
    "trough_dem_periodic": ("trough_dem.xml", SMALL + AT_END + ["load.feed=periodic"], 0.1),
    "trough_dem_batch": ("trough_dem.xml", SMALL + AT_END + ["load.feed=batch"], 0.1),
    "trough_dem_clump": ("trough_dem.xml", SMALL + ["load.shape=clump", "sim.timestep_s=5e-05"], 0.04),
    "trough_dem_inflow": ("trough_dem.xml", SMALL + ["load.inflow_count=40", "load.inflow_per_s=2000"], 0.04),
    "trough_dem_mesh": ("trough_dem_mesh.xml", SMALL, 0.04),
    "trough_kinematic_mujoco": ("trough_kinematic.xml", MUJOCO + SMALL, 0.04),
    "trough_kinematic_periodic": ("trough_kinematic.xml", MUJOCO + SMALL + AT_END + ["load.feed=periodic"], 0.1),
    "trough_kinematic_box": ("trough_kinematic.xml", MUJOCO + SMALL + ["load.shape=box"], 0.04),
    "em_feeder_50hz_loaded": ("em_feeder_50hz_loaded.xml", ["load.count=60", "load.settle_s=0.05"], 0.04),
    "inertial_conveyor_loaded": ("inertial_conveyor_loaded.xml", ["load.count=60", "load.settle_s=0.05"], 0.04),
}

EXPECTED = {
    "em_feeder_50hz_loaded": ("d95b673c18e5f0d9", "30557bc64e6980e2", "5ca411d87b7ca65f"),
    "inertial_conveyor_loaded": ("2077c52e757f34ac", "1ce1c2a60e89cdc1", "11e7b6de471c31a1"),
    "trough_dem": ("85c855b3bd081925", "ea8c3fce6a6cae51", "b2b4ae965879acb3"),
    "trough_dem_batch": ("04281ab552bc3c12", "957cb9e7646039cc", "fdc373150354a0f4"),
    "trough_dem_clump": ("b4109f89e2eb7d66", "ab9922f858711455", "59af1bb20f1fa2de"),
    "trough_dem_inflow": ("96053dc5aa7bb586", "f0a8b87b9484a0bb", "c57067225e659c49"),
    "trough_dem_mesh": ("7b0bf8b547f76736", "db2ef7a90915bb80", "714ac3e7108fd264"),
    "trough_dem_periodic": ("04281ab552bc3c12", "3a927601cc445ed8", "0553f24cf9f92635"),
    "trough_dem_recirculate": ("04281ab552bc3c12", "1b21b13c2a273850", "61fbb77ed8997330"),
    "trough_dem_threads": ("fe4ab2ffe925a73d", "ea8c3fce6a6cae51", "9b18fc39101b720e"),
    "trough_kinematic_box": ("b8f9df6c01919b46", "cd7d46ec5621aada", "0f81b0954b595e15"),
    "trough_kinematic_mujoco": ("880aa5deeb7a44c2", "07216cd8cc418454", "2d00043886b21110"),
    "trough_kinematic_periodic": ("4cccfa644560d3e0", "b73ab5fce95dc4a5", "bca62a8a12be2837"),
}


def state_hash(model: mujoco.MjModel, data: mujoco.MjData) -> str:
    """MuJoCo's integration state, the engine's contact histories in particle order: the layout
    these hashes were taken in (the engine keeps them slot by slot since, native/contact.h), so
    that a change of layout alone leaves them as they are."""
    from vibro.plugins.load import dem

    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.empty(mujoco.mj_stateSize(model, kind))
    mujoco.mj_getState(model, data, state, kind)
    plugin = state[len(state) - model.npluginstate:]     # the plugin state comes last (mjSTATE_PLUGIN)
    assert np.array_equal(plugin, data.plugin_state)
    for instance in dem.instances(model):
        engine = dem.engine(model, data, instance)
        for start, stop in engine.history_banks:
            slots = plugin[start:stop].reshape(-1, engine.n, 4)       # (slot, particle, key and spring)
            plugin[start:stop] = slots.transpose(1, 0, 2).ravel()
    return hashlib.sha256(state.tobytes()).hexdigest()[:16]


def hashes(name: str) -> tuple[str, str, str]:
    """Hashes of case ``name``: the settled start, the state after the run, and the run's record
    with the bulk load's own figures (its probes in Python: feeds, snapshots)."""
    scene_file, assignments, seconds = CASES[name]
    sim = Simulation(load(ROOT / "scenes" / scene_file, list(assignments)))
    settled = state_hash(sim.model, sim.data)
    record = sim.run(seconds)
    figures = json.dumps(sim.scene.force("load").summary(), sort_keys=True, default=repr)
    measured = hashlib.sha256(record.values.tobytes() + figures.encode()).hexdigest()[:16]
    return settled, state_hash(sim.model, sim.data), measured


def viewer_hash(scene_file: str, steps: int = 400) -> str:
    """The scene as plain MuJoCo opens it (python -m mujoco.viewer): the engine's own start, no vibro."""
    from vibro.plugins.load import dem

    dem.register_engine()
    cores = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(cores)})   # one core: the engine's default (threads 0) takes one thread,
    try:                                     # as these hashes were taken; on any machine the same
        model = mujoco.MjModel.from_xml_path(str(ROOT / "scenes" / scene_file))
        data = mujoco.MjData(model)          # the engine's init (its configure) runs here
    finally:
        os.sched_setaffinity(0, cores)
    mujoco.mj_step(model, data, steps)
    return state_hash(model, data)


VIEWER_EXPECTED = {
    "em_feeder_50hz_loaded.xml": "3d727d5bd9d5232d",
    "inertial_conveyor_loaded.xml": "47cf40fc18323974",
    "trough_dem.xml": "1d9f8a382061bb92",
    "trough_dem_mesh.xml": "281ed3dc13bc0851",
}


@pytest.mark.parametrize("scene_file", sorted(VIEWER_EXPECTED))
def test_scene_in_plain_mujoco_repeats_bit_for_bit(scene_file):
    # reference: the same scene before the split (VIEWER_EXPECTED); tolerance: none, bit for bit
    assert viewer_hash(scene_file) == VIEWER_EXPECTED[scene_file]


@pytest.mark.parametrize("name", sorted(CASES))
def test_bed_repeats_bit_for_bit(name):
    # reference: the same case before the bulk load was split (EXPECTED); tolerance: none, bit for bit
    assert hashes(name) == EXPECTED[name]


if __name__ == "__main__":
    for case in sorted(CASES) if len(sys.argv) < 2 else sys.argv[1:]:
        print(f"    {case!r}: {hashes(case)!r},", flush=True)
    for scene in ("em_feeder_50hz_loaded.xml", "inertial_conveyor_loaded.xml", "trough_dem.xml", "trough_dem_mesh.xml"):
        print(f"    {scene!r}: {viewer_hash(scene)!r},", flush=True)
