"""The feeder controller (plugins/control/feeder_controller.py) on scenes/em_feeder_controlled.xml:
the 50 Hz feeder, a 3 kg load (20 % of the trough) put on at 1 s."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT, run_file
from vibro.experiments import control
from vibro.experiments.run import simulate
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.errors import SceneError

SCENE = ROOT / "scenes" / "em_feeder_controlled.xml"
SETPOINT_MM = 0.8
CHANGE_S = 1.0
NO_LOAD_STEP = "load_step.at_s=100"


def run(assignments=(), seconds=3.0):
    """(summary, record, scene) of a run of the scene."""
    scene = load(SCENE, list(assignments))
    return simulate(scene, seconds) + (scene,)


@pytest.fixture(scope="module")
def controlled():
    return run()


def test_controller_tracks_the_working_mode_before_and_after_the_load_step(controlled):
    # Reference: vibro modes of the machine as loaded (the issue: the tracked frequency within
    # 1 % of the loaded working mode), and the unloaded working mode 52.0 Hz of the scene's
    # design (docs/validation/validate.md, vibro validate's feeder_tuning row). Tolerance 1 %.
    summary, _, _ = controlled
    c = summary["controller"]
    assert c["mode"] == "locked" and c["phase_held"]
    before, after = c["after_changes"]
    assert before["frequency_hz"] == pytest.approx(52.0, rel=0.01)
    assert after["frequency_hz"] == pytest.approx(c["resonance_hz"], rel=0.01)
    assert c["resonance_hz"] < 50.0 < 52.0        # the 3 kg load lowers the mode below the mains
    assert c["phase_deg"] == pytest.approx(90.0, abs=2.0)


def test_controller_holds_the_amplitude_within_2_percent_and_settles_in_half_a_second(controlled):
    # Reference: the figures: +-2 % of the setpoint after settling, settling under 0.5 s
    # after the load step. The amplitude is measured from the recorded trough motion (a fitted
    # sine at the final frequency from the reported settling to the change and over the last
    # second), not from the controller. Tolerance: as stated.
    summary, record, scene = controlled
    c = summary["controller"]
    axis = scene.force("controller").axis
    first = c["after_changes"][0]          # from the lock until the load step
    settled = first["from_s"] + first["settling_time_s"]
    assert settled < CHANGE_S - 0.08       # at least four periods to measure before the step
    before = control.trough_double_amplitude_mm(scene, record, axis, (settled, CHANGE_S), first["frequency_hz"])
    after = control.trough_double_amplitude_mm(scene, record, axis, (2.0, 3.0), c["frequency_hz"])
    assert before == pytest.approx(SETPOINT_MM, rel=0.02)
    assert after == pytest.approx(SETPOINT_MM, rel=0.02)
    assert c["after_changes"][1]["settling_time_s"] < 0.5
    assert c["amplitude_error_pct"] < 2.0
    assert summary["impacts"] == 0


def test_on_fixed_mains_the_same_load_step_changes_the_amplitude(controlled):
    # Reference: the open-loop machine (controller.enabled=0: 50 Hz, 230 V as the scene's
    # magnet). This machine is tuned above 50 Hz, so the load brings its mode to the mains and
    # the amplitude grows (+10 % here); the controlled machine keeps it within 2 %.
    # Tolerance: the open-loop change beyond 5 %, the closed-loop one under 2 %.
    open_loop, record, scene = run(["controller.enabled=0"])
    axis = scene.force("controller").axis
    before = control.trough_double_amplitude_mm(scene, record, axis, (0.7, CHANGE_S), 50.0)
    after = control.trough_double_amplitude_mm(scene, record, axis, (2.0, 3.0), 50.0)
    assert open_loop["supply_frequency_hz"] == 50.0
    assert abs(after / before - 1.0) > 0.05
    closed = controlled[0]["controller"]["after_changes"]
    assert abs(closed[1]["double_amplitude_mm"] / closed[0]["double_amplitude_mm"] - 1.0) < 0.02


def test_a_setpoint_too_large_for_the_gap_is_limited_without_an_impact():
    # Reference: the issue: with a setpoint the gap cannot give, the controller limits and the
    # armature never strikes (impacts = 0), naming the limit. 3 mm asked with 800 V allowed:
    # the gap limit (0.4 mm) acts. Tolerance: exact (counts and names).
    summary, _ = run_file(SCENE, 3.0, ["controller.setpoint_double_amplitude_mm=3", "controller.voltage_max_v=800",
                                       "controller.current_max_a=5"])
    assert "gap" in summary["controller"]["limited"]
    assert summary["impacts"] == 0
    assert summary["controller"]["double_amplitude_mm"] < 3.0


def test_a_current_limit_holds_the_coil_current_and_is_named():
    # Reference: the limit's definition: the RMS coil current over a period no higher than
    # current_max_a (0.15 A, where 0.8 mm needs about 0.18 A); the amplitude falls short of the
    # setpoint. Tolerance: the summary's RMS current (over whole periods) within 3 % of the limit.
    summary, _ = run_file(SCENE, 3.0, ["controller.current_max_a=0.15"])
    assert "current" in summary["controller"]["limited"]
    assert summary["current_rms_a"] == pytest.approx(0.15, rel=0.03)
    assert summary["controller"]["double_amplitude_mm"] < 0.95 * SETPOINT_MM


def test_the_stability_margin_from_a_step_test_predicts_the_unstable_gain():
    # Reference: SDOF theory for the plant's phase slope at resonance, dphi/df = 180 / (pi zeta
    # f0) deg/Hz with zeta 0.034 and f0 = 52.0 Hz (the scene's design, vibro modes): 32.4 deg/Hz
    # (tolerance 5 %); then the step test's closed-loop roots: the scene's gains stable with a
    # margin above 2 for both loops, and the simulation agrees with the prediction on either side
    # of the critical phase-loop gain (0.8 and 1.3 times it: held, not held).
    test = control.step_tests(str(SCENE), [NO_LOAD_STEP])
    found = control.margins(test, 0.01, 60.0, 1500.0)
    assert found["phase_slope_deg_hz"] == pytest.approx(180 / (math.pi * 0.034 * 52.0), rel=0.05)
    assert found["frequency_loop_gain_margin"] > 2.0
    assert found["amplitude_loop_gain_margin"] > 2.0
    critical = found["frequency_gain_critical_hz_deg"]
    for factor, held in ((0.8, True), (1.3, False)):
        summary, _ = run_file(SCENE, 3.0, [NO_LOAD_STEP, f"controller.frequency_gain_hz_deg={factor * critical}"])
        predicted = control.margins(test, factor * critical, 60.0, 1500.0)["frequency_loop_gain_margin"]
        assert summary["controller"]["phase_held"] is held, factor
        assert (predicted > 1.0) is held, factor


def test_the_added_mass_goes_on_at_its_time_and_comes_off_at_reset():
    # Reference: the model's definition: mass + 3 kg and the inertia in proportion from at_s on.
    scene = load(SCENE, ["controller.enabled=0", "load_step.at_s=0.01"])
    trough = scene.model.body("trough").id
    mass, inertia = float(scene.model.body_mass[trough]), scene.model.body_inertia[trough].copy()
    sim = Simulation(scene, frame_rate_hz=0)
    sim.run(0.005)
    assert scene.model.body_mass[trough] == mass
    sim.run(0.01)
    assert scene.model.body_mass[trough] == pytest.approx(mass + 3.0)
    np.testing.assert_allclose(scene.model.body_inertia[trough], inertia * (mass + 3.0) / mass)
    sim.reset()
    assert scene.model.body_mass[trough] == mass


def test_a_missing_accelerometer_is_named():
    with pytest.raises(SceneError, match=r"em_feeder_controlled.xml: controller 'controller': no "
                                         r"<accelerometer name=\"nothing\">; accelerometers: trough_accelerometer"):
        Simulation(load(SCENE, ["controller.accelerometer=nothing"]), frame_rate_hz=0)


def test_an_exciter_that_is_not_an_electromagnet_is_refused():
    with pytest.raises(SceneError, match=r"controller 'controller': exciter='load_step' is not an electromagnet"):
        Simulation(load(SCENE, ["controller.exciter=load_step"]), frame_rate_hz=0)


def test_a_magnet_without_its_diode_is_refused():
    with pytest.raises(SceneError, match=r"controller 'controller': the magnet 'magnet' has supply='ac'; .*halfwave"):
        Simulation(load(SCENE, ["magnet.supply=ac"]), frame_rate_hz=0)


def test_the_controller_streams_its_series_to_rerun(tmp_path):
    from rerun.chunk import RrdReader

    from vibro.core import rerun_log

    scene = load(SCENE, [NO_LOAD_STEP])
    record = Simulation(scene, frame_rate_hz=50).run(0.3)
    path = tmp_path / "controlled.rrd"
    stream = rerun_log.open_stream(save=str(path), recording_id="test-controller", channels=record.channels)
    rerun_log.log_record(stream, scene.model, record, axis=scene.force("controller").axis)
    rerun_log.close(stream)
    paths = {c.entity_path for c in RrdReader(path).store().stream()}
    assert {"/signals/controller_amplitude_mm/controller/setpoint", "/signals/controller_amplitude_mm/controller/measured",
            "/signals/controller_frequency_hz/controller", "/signals/controller_voltage_v/controller",
            "/signals/controller_phase_deg/controller"} <= paths
