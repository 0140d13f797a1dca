"""Design errors on machines whose working vibration is at 100 Hz or in the 25/50 subharmonic
mode (seed 000 Part I §1.4.5, Fig. I.14, I.17, I.19-I.20; bench/seeds/design_error_working_modes.py)."""

from __future__ import annotations

import functools

import pytest

from conftest import ROOT
from vibro.analysis.parasitic_harmonics import parasitic_harmonics
from vibro.core.scene import load
from vibro.experiments.run import simulate

K_Y, K_RX = "mjcf.joint.spring_transverse.stiffness", "mjcf.joint.spring_rx.stiffness"
# 100 Hz machine: AC magnet, main springs 4 x 1078 kN/m -> working mode 102.0 Hz (`vibro modes`)
MACHINE_100 = ("scenes/em_feeder_spatial_loaded.xml", "magnet.supply=ac", "magnet.voltage_v=380",
               *(f"mjcf.tendon.spring{i}.{a}={v}" for i in range(1, 5) for a, v in (("stiffness", 1078000), ("damping", 95))))
TUNED_100 = (f"{K_Y}=3000000", f"{K_RX}=25000")      # transverse-torsion mode 101.1 Hz, zeta 0.028
DETUNED_100 = (f"{K_Y}=5500000", f"{K_RX}=45500")    # the same mode at 135.8 Hz
MACHINE_25 = ("scenes/two_gap_spatial_loaded.xml", f"{K_Y}=168000")   # transverse mode 25.2 Hz


@functools.lru_cache(maxsize=None)
def run(scene, *settings, seconds=1.0, window=None, frequencies=(50.0, 100.0)):
    sc = load(ROOT / scene, list(settings))
    summary, record = simulate(sc, seconds)
    summary["harmonics"] = parasitic_harmonics(sc, record, window or [seconds / 2, seconds], frequencies)
    return summary


def test_a_mode_tuned_to_the_100_hz_working_frequency_amplifies_the_error_as_one_mode_does():
    # Reference: linear theory, one mode driven at 100 Hz (the AC pull ~ Phi^2 has 100 Hz and
    # no 50 Hz): receptance of the mode at 101.1 Hz (zeta 0.028) over that of the mode at
    # 135.8 Hz, modal stiffness ~ f^2: 1.804 (1 - (100/135.8)^2) / sqrt((1 - (100/101.1)^2)^2 +
    # (2 0.028 100/101.1)^2) = 0.826 / 0.0595 = 13.9. Tolerance a factor of 1.5 either way (the
    # mode couples with the reactive mass's 145 / 193 Hz rotation; bench, 1.5 s runs: 19.3
    # transverse, 14.7 torsion at phi0 = 0.1 rad). The 50 Hz force below 1 % of the 100 Hz one.
    tuned = run(*MACHINE_100, *TUNED_100, "errors.phi0_rad=0.1")["harmonics"]
    detuned = run(*MACHINE_100, *DETUNED_100, "errors.phi0_rad=0.1")["harmonics"]
    for key in ("transverse_100hz_double_amplitude_mm", "torsion_100hz_amplitude_rad"):
        assert 13.9 / 1.5 < tuned[key] / detuned[key] < 13.9 * 1.5, key
    assert tuned["force_50hz_n"] < 0.01 * tuned["force_100hz_n"]


def test_the_two_gap_machine_works_at_25_hz_and_its_parasitic_vibration_is_linear_in_the_error():
    # Reference: seed 000 Part III §4 (the two-gap exciter vibrates at half the pulse frequency)
    # and linear theory: the working 25 Hz motion does not depend on a small error, and the
    # parasitic transverse motion at 25 Hz it drives through phi0 is first order in phi0, so
    # phi0 = 0.10 rad gives twice the 25 Hz transverse motion of 0.05 rad. Tolerance 10 %
    # (bench, 3.5 s runs: 299 / 587 um, ratio 1.97); the frequency ratio 0.5 within 0.005
    # (the subharmonic mode builds up by 2.2 s; figures over 2.5-3.5 s).
    runs = [run(*MACHINE_25, f"errors.phi0_rad={e}", seconds=3.5, window=(2.5, 3.5), frequencies=(25.0, 50.0))
            for e in (0.05, 0.10)]
    for r in runs:
        assert r["frequency_ratio"] == pytest.approx(0.5, abs=0.005)
    key = "transverse_25hz_double_amplitude_mm"
    assert runs[1]["harmonics"][key] / runs[0]["harmonics"][key] == pytest.approx(2.0, rel=0.10)
    assert runs[0]["harmonics"][key] > 10 * runs[0]["harmonics"]["transverse_50hz_double_amplitude_mm"]
