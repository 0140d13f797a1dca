"""Transport on the exciter with an adjustable vibration direction (seed 000 Part I §1.4.6, Fig. I.21)."""

from __future__ import annotations

import functools
import math

import pytest

from conftest import ROOT
from vibro.references import point_theory
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "adjustable_exciter_loaded.xml"


@functools.lru_cache(maxsize=None)
def run(*settings):
    return simulate(load(SCENE, list(settings)), 1.5)[0]


def test_alpha_shapes_the_path_and_has_an_optimum_for_transport():
    # Reference: seed 000 Part I §1.4.6: "rectilinear ones, when alpha = 0, elliptical, when
    # alpha != 0", the ellipse adjustable by alpha, and "change in the angle allows for adjusting
    # the machine to the optimal operating mode": the ellipse rounds as alpha grows (minor /
    # major), and the block's transport at alpha = 10 deg exceeds that at alpha = 0 (114 against
    # 102 mm/s, block-to-block spread 7-12 mm/s) and is over twice that at 30 deg (35 mm/s).
    paths = {a: run(f"axis.angle_deg={a}") for a in (0, 10, 30)}
    assert paths[0]["trajectory"]["shape"] == "rectilinear"
    assert paths[10]["trajectory"]["shape"] == paths[30]["trajectory"]["shape"] == "elliptical"
    assert paths[0]["trajectory"]["ellipse_ratio"] < paths[10]["trajectory"]["ellipse_ratio"] < \
        paths[30]["trajectory"]["ellipse_ratio"]
    v = {a: s["load"]["transport_velocity_mm_s"] for a, s in paths.items()}
    assert v[10] > v[0] and v[10] > 2.0 * v[30]


def test_the_eight_shaped_setting():
    # Reference: seed 000 Part I §1.4.6: "eight-shaped vibrations, when omega_tr / omega_l = 1/2"
    # (100 / 50 Hz): the path is an eight; its first harmonic along the force is far off
    # resonance, so the bottom's throw number is near 1 and the block moves at under 20 % of its
    # rectilinear (alpha = 0, 52 / 48 Hz) speed.
    eight = run("axis.angle_deg=10", "axis.longitudinal_hz=100", "axis.transverse_hz=50")
    assert eight["trajectory"]["shape"] == "eight-shaped"
    assert abs(eight["load"]["transport_velocity_mm_s"]) < 0.2 * run("axis.angle_deg=0")["load"]["transport_velocity_mm_s"]


def test_rectilinear_sliding_transport_against_the_material_point_theory():
    # Reference: the material-point theory (vibro.references.point_theory, mu = 0.5, e = 0.1) on the bottom's
    # measured motion under the block, alpha = 0 at 120 V (throw number 0.48, sliding): within
    # 20 % (ours +18 %; +6 % at 100 V: in sliding MuJoCo's soft contact lets the block creep
    # while it should stick, docs/validation/mujoco_contacts.md).
    summary = run("axis.angle_deg=0", "magnet.voltage_v=120")["load"]
    amplitude, angle = summary["bed_point_amplitude_mm"] * 1e-3, math.radians(summary["bed_point_vibration_angle_deg"])
    theory = point_theory.simulate_point(amplitude, 50.0, angle, 0.0, 0.5, e=0.1)
    assert summary["throw_number"] < 1.0
    assert summary["transport_velocity_mm_s"] == pytest.approx(theory.mean_velocity * 1e3, rel=0.20)
