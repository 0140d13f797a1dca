"""The shipped loaded feeder conveys: scenes/em_feeder_50hz_loaded.xml as a newcomer runs it."""

from __future__ import annotations

import math

import pytest

from conftest import ROOT
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.references.point_theory import simulate_point


@pytest.fixture(scope="module")
def loaded():
    scene = load(ROOT / "scenes" / "em_feeder_50hz_loaded.xml")
    summary, _ = simulate(scene, 1.5)      # the transport is steady from 0.3 s (the default 3 s: the machine too)
    return scene, summary


def test_the_loaded_feeder_conveys_steadily_near_the_point_theory_at_its_bed(loaded):
    # Reference: the material-point theory (vibro.references.point_theory, Blekhman; Goncharevich)
    # at the motion of the bottom under the bed (the summary's amplitude and vibration angle),
    # the bed's mu and e. docs/validation/loaded_machines.md: the bed runs 23 % faster than the
    # theory there (a bed is not a point; one sphere of its material is +7 %). Tolerance: the
    # bed between the theory and 1.35 times it, steady, and its weight on the bottom (Newton, 1 %).
    scene, summary = loaded
    figures = summary["load"]
    p = scene.force("load").p
    point = simulate_point(figures["bed_point_amplitude_mm"] * 1e-3, 50.0,
                           math.radians(figures["bed_point_vibration_angle_deg"]), 0.0, p["friction"],
                           e=p["restitution"], periods=40, settle_periods=20)
    assert figures["transport_steady"], figures["transport_unsteady_reason"]
    assert 1.0 < figures["transport_velocity_mm_s"] / (point.mean_velocity * 1e3) < 1.35
    assert figures["mass_flow_kg_h"] > 300.0
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.01)


def test_the_loaded_feeder_moves_its_bed_as_designed(loaded):
    # Reference: the design (mjcf/em_feeder_50hz.xml): the line of force through the trough's
    # centre of mass with its load, so the bottom under the bed moves near the machine's 20 deg
    # (the bed's friction turns it by about 2 deg, docs/validation/loaded_machines.md) with no
    # pitching to cancel it; the bed lowers the amplitude (the machine is tuned above its supply).
    _, summary = loaded
    figures = summary["load"]
    assert 16.0 < figures["bed_point_vibration_angle_deg"] < 20.5
    assert figures["throw_number"] > 1.0
    assert summary["trough_double_amplitude_mm"] < 0.80
