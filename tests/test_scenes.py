"""Every shipped scene: loads in plain MuJoCo, steps without NaN, repeats itself exactly."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from conftest import ROOT, SCENES, run_file
from vibro.core.modes import natural_modes
from vibro.core.scene import load

assert SCENES, "no scenes shipped"


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_scene_is_plain_mjcf(path):
    # Reference: MuJoCo's own loader (the file must open in any MuJoCo tool).
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, 10)
    assert np.isfinite(data.qpos).all()


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_scene_steps_finite_and_deterministic(path):
    # Reference: determinism (same inputs, same numbers, bit for bit) and finiteness.
    first, record = run_file(path, 0.3)
    second, _ = run_file(path, 0.3)
    assert np.isfinite(record.values).all()
    for summary in (first, second):
        summary.pop("wall_time_s")
    assert first == second


def test_feeder_50hz_is_tuned_near_50hz(feeder_path):
    # Reference: issue 2's design target: relative natural frequency along the exciter axis
    # near 50 Hz (sub-resonant, within +-6 %) and no other mode within 5 % of 25, 50, 100 Hz.
    scene = load(feeder_path)
    axis = np.array([np.cos(np.radians(20)), 0.0, np.sin(np.radians(20))])
    modes, found = natural_modes(spec=scene.spec, axis_names={"exciter axis": axis})
    assert found
    working = [m for m in modes if m.motion == "along exciter axis" and m.frequency_hz > 10]
    assert len(working) == 1 and 50.0 < working[0].frequency_hz < 53.0
    assert working[0].body == "trough"
    others = [m.frequency_hz for m in modes if m is not working[0]]
    for f in (25.0, 50.0, 100.0):
        assert all(abs(o - f) > 0.05 * f for o in others), (f, others)


def test_feeder_50hz_nominal_run(feeder_path):
    # Regression of the shipped design (rtol 2 %, values of docs/validation/feeder_50hz.md) and the
    # physical expectations: response at the supply frequency, steady, no impacts,
    # displacement lagging the force by less than 90 deg (tuned above 50 Hz).
    summary, _ = run_file(feeder_path, 2.0)
    assert summary["steady_state"] and summary["impacts"] == 0
    assert summary["dominant_frequency_hz"] == pytest.approx(50.0, rel=1e-3)
    assert 0.0 < summary["phase_deg"] < 90.0
    assert summary["double_amplitude_mm"] == pytest.approx(1.128, rel=0.02)
    assert summary["energy_balance_error"] < 0.01


def test_run_settings_override_the_scenes_options():
    scene = ROOT / "scenes" / "trough_kinematic.xml"
    small = ["load.count=5", "load.settle_s=0.05"]
    shipped = load(scene, small).model.opt
    assert shipped.integrator == mujoco.mjtIntegrator.mjINT_EULER
    assert shipped.disableflags & mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    changed = load(scene, small + ["sim.integrator=implicitfast", "sim.midphase=enable", "sim.solver=Newton",
                                   "sim.iterations=20", "sim.cone=pyramidal"]).model.opt
    assert changed.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert not changed.disableflags & mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    assert (changed.solver, changed.iterations, changed.cone) == (mujoco.mjtSolver.mjSOL_NEWTON, 20,
                                                                 mujoco.mjtCone.mjCONE_PYRAMIDAL)


def test_unknown_integrator_names_the_assignment_and_the_choices():
    from vibro.errors import SceneError
    with pytest.raises(SceneError) as error:
        load(ROOT / "scenes" / "trough_kinematic.xml", ["load.count=5", "sim.integrator=leapfrog"])
    for word in ("--set sim.integrator=leapfrog", "implicitfast", "Euler"):
        assert word in str(error.value)
