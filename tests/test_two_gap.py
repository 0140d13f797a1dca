"""The two-gap exciter with frequency separation (seed 000 Part III section 4, Fig. III.4-III.5).

The statements of the seed checked here (section 4):
  S1 "at a natural frequency of 25 Hz there is an abrupt failure of oscillations at the excitation
     frequency > 46 Hz"; Fig. III.5: the half-frequency mode at 41 and 46 Hz, at 47 Hz "these
     impulses become of the same sign ... the attraction occurs only from one side".
  S2 the system "has a softer characteristic": the mode exists while half the pulse frequency
     lies below the natural frequency, its amplitude growing towards it.
  S3 retuned to 27.5 Hz the machine runs at 50 Hz, with a smaller amplitude ("an increase in
     the rigidity of the elastic system").
  S4 without the diode: "the same characteristic shifted by 1 Hz downward".
"""

from __future__ import annotations

import math

import pytest

from conftest import ROOT, run_file
from vibro.experiments.sweep import Curve, run_curve
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.core.machine import exciter_axis
from vibro.analysis.summary import summarize
from vibro.errors import SceneError

SCENE = ROOT / "scenes" / "two_gap_25hz.xml"
SCENE_27 = ROOT / "scenes" / "two_gap_27p5hz.xml"
SEED_VOLTAGE = "magnet.voltage_v=212.1"   # U0 = 300 V amplitude of the seed's normalized equations
HALF, FOLLOWS = 0.5, 1.0                  # response / supply frequency: the mode, the forced motion


def pulls_both_ways(summary) -> bool:
    """The pull changes sides within a period (the seed's "symmetrical" force impulses)."""
    return summary["force_min_n"] < -0.2 * summary["force_peak_n"] < 0


# -- the relay reading (the scenes' default) ----------------------------------------------------

@pytest.mark.parametrize("phase_deg", [0, 90, 180, 270])
def test_switched_on_at_41_hz_the_half_frequency_mode_forms_from_any_phase(phase_deg):
    # Reference S1 (Fig. III.5a): switched on at 41 Hz the machine tuned to 25 Hz runs at half
    # the pulse frequency, pulled alternately from both gaps. Tolerance: ratio within 0.01 of
    # 1/2 at every switch-on phase; the pull of two signs, the lesser side at least 20 %.
    summary, _ = run_file(SCENE, 6.0, ["magnet.frequency_hz=41", f"magnet.phase_deg={phase_deg}"])
    assert summary["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert pulls_both_ways(summary)
    assert 1.0 < summary["double_amplitude_mm"] < 7.0      # a working amplitude, clear of the stops


@pytest.mark.parametrize("phase_deg", [0, 90, 180, 270])
def test_switched_on_at_47_hz_it_falls_into_one_sided_forced_motion(phase_deg):
    # Reference S1 (Fig. III.5c): at 47 Hz the impulses are of one sign, the machine in a forced
    # mode at the pulse frequency. Tolerance: ratio within 0.01 of 1; the pull of one sign
    # (its other side under 1 % of the peak); the motion a fraction of the mode's.
    summary, _ = run_file(SCENE, 6.0, ["magnet.frequency_hz=47", f"magnet.phase_deg={phase_deg}"])
    assert summary["frequency_ratio"] == pytest.approx(FOLLOWS, abs=0.01)
    peak, least = summary["force_peak_n"], summary["force_min_n"]
    assert min(abs(peak), abs(least)) < 0.01 * max(abs(peak), abs(least))
    assert summary["double_amplitude_mm"] < 0.5


def test_switched_on_at_45_hz_the_mode_still_forms():
    # Reference S1: the mode is reached from rest up to about 46 Hz. Ours: up to 45-46.5 Hz
    # depending on the switch-on phase and the voltage (docs/validation/two_gap_exciter.md); at 45 Hz, phase 0,
    # it forms. Tolerance: ratio within 0.01 of 1/2.
    summary, _ = run_file(SCENE, 6.0, ["magnet.frequency_hz=45"])
    assert summary["frequency_ratio"] == pytest.approx(HALF, abs=0.01)


def _curve(direction, values, scene=SCENE, assignments=()):
    curve = Curve(str(scene), tuple(assignments), "magnet", "frequency_hz", tuple(values), direction)
    return {row["value"]: row for row in run_curve(curve)}


def test_run_up_and_down_soft_characteristic_and_hysteresis():
    # Reference S2: on a run-up the mode holds while f/2 < f0 = 25 Hz with its amplitude growing
    # towards f0, and fails abruptly when f/2 reaches f0; coming down from the forced motion it
    # is not found again in the band (the jump phenomenon of a soft system).
    # Tolerance: ratios within 0.01; each step up at least 10 % more amplitude.
    up = _curve("up", (40.0, 44.0, 47.0, 49.0, 50.0))
    down = _curve("down", (50.0, 47.0, 44.0))
    amplitudes = [up[f]["double_amplitude_mm"] for f in (40.0, 44.0, 47.0, 49.0)]
    assert all(up[f]["frequency_ratio"] == pytest.approx(HALF, abs=0.01) for f in (40.0, 44.0, 47.0, 49.0))
    assert all(b > 1.1 * a for a, b in zip(amplitudes, amplitudes[1:]))
    assert up[50.0]["frequency_ratio"] == pytest.approx(FOLLOWS, abs=0.01)
    assert all(row["frequency_ratio"] == pytest.approx(FOLLOWS, abs=0.01) for row in down.values())
    assert all(row["double_amplitude_mm"] < 0.3 for row in down.values())
    assert all(row["impacts"] == 0 for row in list(up.values()) + list(down.values()))


def test_retuned_to_27p5_hz_it_runs_at_50_hz_after_a_run_up_but_not_from_a_switch_on():
    # Reference S3: tuned to 27.5 Hz the exciter works at the industrial 50 Hz. Ours: after the
    # scene's run-up (44 -> 50 Hz in 2 s) the mode runs at 25 Hz; switched on at 50 Hz it does
    # not form. Tolerance: ratios within 0.01.
    summary, _ = run_file(SCENE_27, 6.0)
    assert summary["supply_frequency_hz"] == 50.0
    assert summary["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert summary["dominant_frequency_hz"] == pytest.approx(25.0, abs=0.05)
    switched_on, _ = run_file(SCENE_27, 6.0, ["magnet.run_up_s=0"])
    assert switched_on["frequency_ratio"] == pytest.approx(FOLLOWS, abs=0.01)


def test_the_stiffer_machine_vibrates_less_at_the_same_supply():
    # Reference S3: "a decrease in the vibration amplitude for a system with 27.5 Hz is
    # associated with an increase in the rigidity". Tolerance: both in the mode at 44 Hz, the
    # 27.5 Hz machine's amplitude below 0.8 times the 25 Hz machine's.
    soft, _ = run_file(SCENE, 6.0, ["magnet.frequency_hz=44"])
    stiff, _ = run_file(SCENE_27, 6.0, ["magnet.frequency_hz=44", "magnet.run_up_s=0"])
    assert soft["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert stiff["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert stiff["double_amplitude_mm"] < 0.8 * soft["double_amplitude_mm"]


def test_a_run_up_keeps_the_supply_voltage_continuous():
    # Reference: the supply's angle is integrated, so its frequency can change in a run without a
    # jump of the voltage (seed 000 Fig. II.28, "correction"). Tolerance: between two steps the
    # voltage changes by at most U0 w dt (its largest slope) with 1 % margin.
    scene = load(SCENE_27)
    sim = Simulation(scene, frame_rate_hz=0)
    record = sim.run(2.5)
    voltage = record["magnet.supply_voltage_v"]
    dt = scene.model.opt.timestep
    u0, omega = math.sqrt(2.0) * 120.0, 2 * math.pi * 50.0
    assert max(abs(b - a) for a, b in zip(voltage, voltage[1:])) <= 1.01 * u0 * omega * dt


# -- without the diode ------------------------------------------------------------------------

def test_without_the_diode_the_mode_forms_when_switched_on_at_a_voltage_zero():
    # Reference S4: without the diode the half-frequency regime still exists. Ours (relay reading,
    # the seed's voltage): switched on at a zero of the voltage, the flux starts with an offset
    # (1 - cos) that kicks the mode; switched on at a peak, it starts symmetric and the machine
    # only follows the doubled pulses. Tolerance: ratios within 0.01 of 1/2 and of 2.
    kicked, _ = run_file(SCENE, 6.0, [SEED_VOLTAGE, "magnet.supply=ac", "magnet.frequency_hz=40", "magnet.phase_deg=0"])
    assert kicked["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert pulls_both_ways(kicked)
    symmetric, _ = run_file(SCENE, 6.0, [SEED_VOLTAGE, "magnet.supply=ac", "magnet.frequency_hz=40", "magnet.phase_deg=90"])
    assert symmetric["frequency_ratio"] == pytest.approx(2.0, abs=0.01)


def test_without_the_diode_the_mode_holds_when_the_diode_is_taken_out():
    # Reference S4: the no-diode regime at the seed's voltage, reached from the diode's mode at
    # 40 Hz. Tolerance: ratio within 0.01 of 1/2 after 8 s without the diode.
    scene = load(SCENE, [SEED_VOLTAGE, "magnet.frequency_hz=40"])
    sim = Simulation(scene, frame_rate_hz=0)
    axis = exciter_axis(scene, sim.model, sim.data)
    sim.run(4.0)
    force = scene.force("magnet")
    force.retune(sim.model, sim.data, dict(force.p, supply="ac"))
    summary = summarize(scene, sim.run(8.0), axis)
    assert summary["frequency_ratio"] == pytest.approx(HALF, abs=0.01)
    assert summary["steady_state"]


# -- the other readings -------------------------------------------------------------------------

@pytest.mark.parametrize("supply_hz, ratio", [(40.0, 1.0), (46.0, 0.5), (54.0, 1.0)])
def test_parallel_reading_vibrates_at_half_the_pulse_frequency_inside_its_band(supply_hz, ratio):
    # Reference: seed 000 Part III section 4: with the diode the exciter "excites vibrations
    # with a frequency equal to half the frequency of the traction force" when the elastic system
    # is tuned to half of it. The `parallel` reading's band at this voltage (vibro sweep):
    # 44-51 Hz up, 44-48 Hz down, 5 Hz above the seed's. Tolerance: ratio within 0.01.
    summary, _ = run_file(SCENE, 6.0, [SEED_VOLTAGE, "magnet.model=parallel", f"magnet.frequency_hz={supply_hz}"])
    assert summary["frequency_ratio"] == pytest.approx(ratio, abs=0.01)


def test_parallel_reading_without_the_diode_forms_no_half_frequency_mode():
    # Reference: seed 000 Fig. III.4b reports the half-frequency regime without the diode; the
    # `parallel` reading stays at a few micrometres at 46 Hz, where with the diode it gives the
    # 7.7 mm mode (docs/validation/two_gap_exciter.md). Tolerance: below 0.01 mm.
    summary, _ = run_file(SCENE, 6.0, [SEED_VOLTAGE, "magnet.model=parallel", "magnet.frequency_hz=46",
                                       "magnet.supply=ac"])
    assert summary["double_amplitude_mm"] < 0.01


def test_a_run_up_without_its_starting_frequency_is_refused():
    with pytest.raises(SceneError, match=r"two_gap_25hz.xml.*run_up_s = 1 s needs .*run_up_from_hz \(given 0 Hz\)"):
        run_file(SCENE, 0.1, ["magnet.run_up_s=1"])
