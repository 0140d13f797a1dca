"""Transport on the three-mass machine against the design errors (seed 000 Part I §1.4.5, Fig. I.12-I.20)."""

from __future__ import annotations

import functools
import math

import pytest

from conftest import ROOT
from vibro.references import point_theory
from vibro.analysis.load_trajectory import load_trajectory
from vibro.core.scene import load
from vibro.core.machine import bulk_load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "em_feeder_spatial_loaded.xml"
TUNED = "mjcf.joint.spring_transverse.stiffness=700000"   # transverse-torsion mode at 49.8 Hz


@functools.lru_cache(maxsize=None)
def run(*settings):
    scene = load(SCENE, list(settings))
    summary, record = simulate(scene, 1.0)
    summary["load"].update(load_trajectory(bulk_load(scene), record, "trough", summary["load"]["transport_window_s"],
                                           50.0))
    return summary


def test_without_errors_trough_and_load_stay_in_the_vibration_plane():
    # Reference: mirror symmetry about the vertical plane through the exciter axis (both centres
    # of mass on the force line, springs symmetric): no transverse, torsion or yaw motion of the
    # trough and no transverse motion of the load. A block of negligible weight (its pour puts it
    # up to 2.4 mm off the centre line); tolerance 1e-5 mm and 1e-8 rad for the trough, against
    # 40-80 um and 3e-4 rad that phi0 = 0.1 rad gives; for the load 5 um (its corners' contacts
    # chatter) and 0.5 mm/s drift, against ten times that with the error.
    clean, error = run("load.density_kg_m3=1"), run("load.density_kg_m3=1", "errors.phi0_rad=0.1")
    assert clean["transverse_double_amplitude_mm"] < 1e-5 < 1e-2 < error["transverse_double_amplitude_mm"]
    assert clean["torsion_amplitude_rad"] < 1e-8 and clean["yaw_amplitude_rad"] < 1e-8
    assert error["torsion_amplitude_rad"] > 1e-4
    assert clean["load"]["transverse_double_amplitude_mm"] < 5e-3
    assert 10.0 * clean["load"]["transverse_double_amplitude_mm"] < error["load"]["transverse_double_amplitude_mm"]
    assert abs(clean["load"]["transverse_velocity_mm_s"]) < 0.5


def test_the_block_slides_as_the_material_point_theory_says():
    # Reference: the material-point theory (Blekhman; Goncharevich; vibro.references.point_theory, mu = 0.5,
    # e = 0.1) on the bottom's measured motion under the block (amplitude and angle of its first
    # harmonic). At 170 V the throw number is 0.59 (sliding, no flight): within 15 % (the diode's
    # second force harmonic in the trough's motion and MuJoCo's soft contact; at Gamma 0.8 the
    # block is 32 % faster, at 1.8 70 %, docs/validation/design_errors.md).
    summary = run("magnet.voltage_v=170")["load"]
    amplitude, angle = summary["bed_point_amplitude_mm"] * 1e-3, math.radians(summary["bed_point_vibration_angle_deg"])
    theory = point_theory.simulate_point(amplitude, 50.0, angle, 0.0, 0.5, e=0.1)
    assert summary["throw_number"] < 1.0
    assert summary["transport_velocity_mm_s"] == pytest.approx(theory.mean_velocity * 1e3, rel=0.15)


def test_a_parasitic_mode_tuned_to_50_hz_amplifies_the_error_but_keeps_the_transport():
    # Reference: linear vibration theory (a mode at the forcing frequency amplifies the motion it
    # is excited in) and seed 000 Part I §1.4.5: with the parasitic vibration tuned into
    # resonance "there are cases when the transport speed remains constant". phi0 = 0.1 rad:
    # tuned to 49.8 Hz the trough's torsion is over twice and its transverse motion over 1.4
    # times the detuned (43.8 Hz) one; the block's transport stays within 10 % of the error-free
    # machine's (block-to-block spread of the velocity about 5 %).
    tuned, detuned, clean = run(TUNED, "errors.phi0_rad=0.1"), run("errors.phi0_rad=0.1"), run()
    assert tuned["torsion_amplitude_rad"] > 2.0 * detuned["torsion_amplitude_rad"]
    assert tuned["transverse_double_amplitude_mm"] > 1.4 * detuned["transverse_double_amplitude_mm"]
    assert tuned["load"]["transverse_double_amplitude_mm"] > detuned["load"]["transverse_double_amplitude_mm"]
    assert tuned["load"]["transport_velocity_mm_s"] == pytest.approx(clean["load"]["transport_velocity_mm_s"], rel=0.10)


def test_turning_the_force_up_flattens_the_vibration_and_lowers_the_throw():
    # Reference: linear two-mass theory: the trough's modes normal to the exciter axis lie below
    # 50 Hz (27-42 Hz, `vibro modes`), so it answers the normal force component that psi0 adds
    # in antiphase; turning the force 0.15 rad (8.6 deg) steeper turns the bottom's vibration
    # down (by more than 1.5 deg), lowers the throw number (by more than 8 %) and the block's
    # hop (seed 000 Fig. I.12-I.20: an error changes the load's vertical trajectory z3).
    clean, turned = run()["load"], run("errors.psi0_rad=0.15")["load"]
    assert turned["bed_point_vibration_angle_deg"] < clean["bed_point_vibration_angle_deg"] - 1.5
    assert turned["throw_number"] < 0.92 * clean["throw_number"]
    assert turned["hop_height_mm"] < clean["hop_height_mm"]
