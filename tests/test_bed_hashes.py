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
When the kinematic drive came to run up from rest (``drive.ramp_s``, 0.1 s by default), every
case on a kinematic trough changed, its settled state too (the run-up's length is in the engine's
header); the machines' cases and the scenes in plain MuJoCo did not. ``trough_dem_periodic`` moved
to trough_kinematic.xml without its back wall: the engine's periodic seam now refuses a wall across
the trough's end (it had wrapped grains into the back wall of trough_dem.xml).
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
    "trough_dem_periodic": ("trough_kinematic.xml", SMALL + AT_END + ["load.engine=dem", "load.feed=periodic",
                                                                     "trough.back_wall=0"], 0.1),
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
    "trough_dem": ("d101617f62e1a9cf", "39a0916c353d008c", "9aee477d5fd594c5"),
    "trough_dem_batch": ("405b61750563316a", "6ab56bb7e9cc6d1b", "c749056a521cb215"),
    "trough_dem_clump": ("564a640c9ca042b8", "034abd526069d195", "703a551503b2615e"),
    "trough_dem_inflow": ("cf5f598d9251f9db", "30ad119f404eb0fe", "589c95997c237cc6"),
    "trough_dem_mesh": ("49f30ed90d12951f", "ef4731babe6258ca", "1d488bcbb6c1a00c"),
    "trough_dem_periodic": ("fadbd443b19888fb", "0f702b5eb3d13b42", "9208381036107ea4"),
    "trough_dem_recirculate": ("405b61750563316a", "6ab56bb7e9cc6d1b", "b278b032791aa22f"),
    "trough_dem_threads": ("54f03e45dfd0be78", "83827f0ec0f2ad36", "8fdfa5c169e9e921"),
    "trough_kinematic_box": ("b8f9df6c01919b46", "b308c7f341ba4f05", "08277f1dc8ff72b1"),
    "trough_kinematic_mujoco": ("880aa5deeb7a44c2", "4c1717242cc01133", "998b16d20b8bdcfa"),
    "trough_kinematic_periodic": ("4cccfa644560d3e0", "748efe7009f5fa65", "b9a8453a2edc8171"),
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
