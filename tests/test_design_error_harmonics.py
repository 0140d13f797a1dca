"""Design errors near the superharmonic (100 Hz) and subharmonic (25 Hz) parasitic modes
(seed 000 Part I §1.4.5, Fig. I.14, I.17, I.19-I.20; bench/seeds/design_error_harmonics.py)."""

from __future__ import annotations

import functools

import pytest

from conftest import ROOT
from vibro.errors import SceneError
from vibro.analysis.load_trajectory import load_trajectory
from vibro.analysis.parasitic_harmonics import parasitic_harmonics
from vibro.core.scene import load
from vibro.core.machine import bulk_load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "em_feeder_spatial_loaded.xml"
K_Y, K_RX = "mjcf.joint.spring_transverse.stiffness", "mjcf.joint.spring_rx.stiffness"
TUNED_100 = (f"{K_Y}=3000000", f"{K_RX}=25000")      # transverse-torsion mode 100.4 Hz, zeta 0.030
DETUNED_100 = (f"{K_Y}=5500000", f"{K_RX}=45500")    # the same mode at 135.3 Hz
TUNED_25 = (f"{K_Y}=190000",)                        # the same mode at 25.1 Hz (`vibro modes`)


@functools.lru_cache(maxsize=None)
def run(*settings):
    scene = load(SCENE, list(settings))
    summary, record = simulate(scene, 1.0)
    window = summary["load"]["transport_window_s"]
    summary["harmonics"] = parasitic_harmonics(scene, record, window, (25.0, 50.0, 100.0))
    summary["load"].update(load_trajectory(bulk_load(scene), record, "trough", window, 50.0))
    return summary


def test_a_mode_tuned_to_100_hz_amplifies_the_error_through_the_second_force_harmonic():
    # Reference: linear theory, one mode driven by the half-wave pull's 100 Hz harmonic: the
    # receptance at 100 Hz of the mode at 100.4 Hz (zeta 0.030) over that of the mode at 135.3 Hz
    # is k_d (1 - (100/135.3)^2) / (k_t 2 zeta) = 1.82 x 0.454 / 0.060 = 13.7 (modal stiffness
    # k ~ f^2, the modal mass unchanged). Tolerance a factor of 1.5 either way (the mode couples
    # with the reactive mass's 141 / 190 Hz rotation; bench, 1.5 s runs: 17.5 transverse,
    # 15.4 torsion). The force's 100 Hz harmonic is the same in both (0.31 of the 50 Hz one).
    tuned, detuned = run(*TUNED_100, "errors.phi0_rad=0.1")["harmonics"], run(*DETUNED_100, "errors.phi0_rad=0.1")["harmonics"]
    for key in ("transverse_100hz_double_amplitude_mm", "torsion_100hz_amplitude_rad"):
        assert 13.7 / 1.5 < tuned[key] / detuned[key] < 13.7 * 1.5, key
    assert tuned["force_100hz_n"] == pytest.approx(0.31 * tuned["force_50hz_n"], rel=0.05)
    assert tuned["force_100hz_n"] == pytest.approx(detuned["force_100hz_n"], rel=0.01)


def test_the_100_hz_parasitic_vibration_leaves_the_transport_and_the_vertical_path():
    # Reference: seed 000 Part I §1.4.5, "there are cases when the transport speed remains
    # constant", and the throw: the 100 Hz parasitic vibration is transverse and torsional
    # (12 um, 1.2e-4 rad at phi0 = 0.1 rad), the vertical 100 Hz motion stays 4 um. The block's
    # velocity within 10 % (block-to-block spread about 5 %), its vertical double amplitude z3
    # and hop within 10 % of the error-free tuned machine's.
    clean, error = run(*TUNED_100)["load"], run(*TUNED_100, "errors.phi0_rad=0.1")["load"]
    assert error["transport_velocity_mm_s"] == pytest.approx(clean["transport_velocity_mm_s"], rel=0.10)
    assert error["vertical_double_amplitude_mm"] == pytest.approx(clean["vertical_double_amplitude_mm"], rel=0.10)
    assert error["hop_height_mm"] == pytest.approx(clean["hop_height_mm"], rel=0.10)


def test_a_mode_tuned_to_25_hz_gets_no_subharmonic_from_the_half_wave_force():
    # Reference: linear theory: the diode-fed pull is periodic at 50 Hz (harmonics 50, 100 ...
    # Hz, none at 25 Hz), so a parasitic mode at 25.1 Hz answers at 50 Hz only. A parametric
    # (half-frequency) answer would need the 50 Hz stiffness modulation of the springs (their
    # tension swings about +-160 N each, geometric stiffness +-6 kN/m against 190 kN/m, depth
    # 0.03) to exceed 4 zeta = 0.22; it does not, and a parametric answer would grow past the
    # 50 Hz one. With phi0 = 0.15 rad (50 Hz: 30 um, 7.4e-5 rad) the 25 Hz content of the
    # trough's transverse motion and torsion stays below a fifth of the 50 Hz one: what is there
    # is the start's free vibration decaying (1.9e-5 rad at 0.2-0.6 s) and the block's impacts
    # ringing the lightly damped mode (1-7e-6 rad in 0.4 s windows, 6e-6 rad without an error;
    # in this 1 s run 0.10 of the 50 Hz torsion, 0.03 of the transverse motion).
    h = run(*TUNED_25, "errors.phi0_rad=0.15")["harmonics"]
    assert h["force_25hz_n"] < 1e-3 * h["force_50hz_n"]
    assert h["transverse_25hz_double_amplitude_mm"] < 0.2 * h["transverse_50hz_double_amplitude_mm"]
    assert h["torsion_25hz_amplitude_rad"] < 0.2 * h["torsion_50hz_amplitude_rad"]
    with pytest.raises(SceneError):
        scene = load(SCENE)
        parasitic_harmonics(scene, simulate(scene, 0.01)[1], [0.0, 0.01], (25.0,))
