"""Material on the inertial conveyor of seed 001: the trough's motion and the transport along it."""

from __future__ import annotations

import functools

import pytest

from vibro.builders.conveyor_variants import conveyor_variant
from vibro.core.scene import from_spec, load
from vibro.experiments.run import simulate

from conftest import ROOT

SCENE = ROOT / "scenes" / "inertial_conveyor_loaded.xml"
SMALL = ["load.count=150", "load.settle_s=0.3"]


@functools.lru_cache(maxsize=None)
def run(through_com: bool) -> dict:
    if through_com:   # seed 001 Table 2 row 1: gamma 30 deg, nu 0, eta10 = 0
        scene = from_spec(conveyor_variant(SCENE, 30.0, 0.0, 0.151, 0.0), SCENE, SMALL)
    else:
        scene = load(SCENE, SMALL)
    summary, _ = simulate(scene, 1.5)
    return summary


def test_the_lab_bench_throws_harder_at_one_end():
    # Reference: seed 001 section 3 (Fig. 10): with the resultant 0.0625 m from the centre of
    # mass the body rocks, and amplitude and vibration angle change along the trough (our
    # reading: the end away from the vibrators throws at 41 deg, the other at 20 deg). The
    # rocking is in phase with the vertical motion, so the rigid body's normal amplitude is
    # linear along the trough: the middle section's throw number is the mean of the end
    # sections' (2 %); the angle passes the work direction's 30 deg in the middle (3 deg).
    summary = run(False)
    assert summary["synchronized"]
    feed, middle, discharge = summary["load"]["section_profile"]
    assert feed["throw_number"] > middle["throw_number"] > discharge["throw_number"]
    assert middle["throw_number"] == pytest.approx((feed["throw_number"] + discharge["throw_number"]) / 2, rel=0.02)
    assert feed["bed_point_vibration_angle_deg"] > 35.0 > 25.0 > discharge["bed_point_vibration_angle_deg"]
    assert middle["bed_point_vibration_angle_deg"] == pytest.approx(30.0, abs=3.0)
    assert all(s["velocity_mm_s"] > 0.0 for s in (feed, middle, discharge))
    # seed 001 Fig. 12 (its LIGGGHTS run): towards the strongly vibrating end "its average vertical
    # component grows, and the velocities of individual particles in this direction
    # differentiate": vertical RMS and its spread at least twice the drive side's (ours: 2.9 x)
    assert feed["vertical_velocity_rms_mm_s"] > 2.0 * discharge["vertical_velocity_rms_mm_s"]
    assert feed["vertical_velocity_iqr_mm_s"] > 2.0 * discharge["vertical_velocity_iqr_mm_s"]
    # the load presses on the bottom with its weight (mean over whole periods; 10 %)
    figures = summary["load"]
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.10)


def test_the_resultant_through_the_centre_of_mass_moves_every_section_alike():
    # Reference: seed 001 section 3 (Fig. 9): with the resultant through the centre of mass
    # every point of the trough moves on the same line; the sections' throw numbers agree
    # within 3 % and their vibration angles within 1 deg of 30 deg.
    sections = run(True)["load"]["section_profile"]
    gammas = [s["throw_number"] for s in sections]
    assert max(gammas) == pytest.approx(min(gammas), rel=0.03)
    for section in sections:
        assert section["bed_point_vibration_angle_deg"] == pytest.approx(30.0, abs=1.0)
    # and the load's vertical velocity is alike along the trough (10 %): the lab bench's
    # difference is the machine's, not the bed's
    vertical = [s["vertical_velocity_rms_mm_s"] for s in sections]
    assert max(vertical) == pytest.approx(min(vertical), rel=0.10)
