"""Synchronizing torque of the conveyor's vibrators: its curve and what it predicts."""

from __future__ import annotations

import math

import pytest

from conftest import ROOT
from vibro.core.harmonics import fit_harmonic
from vibro.experiments.sync_torque import holds_synchronism, servo_torques

SCENE = ROOT / "scenes" / "inertial_conveyor.xml"


def test_fit_harmonic_recovers_a_known_curve():
    # Reference: exact data a + b cos(alpha) + c sin(alpha); tolerance 1e-12.
    alphas = [0.0, 90.0, 180.0, 270.0, 45.0]
    values = [0.1 + 0.3 * math.cos(math.radians(a)) - 0.7 * math.sin(math.radians(a)) for a in alphas]
    assert fit_harmonic(alphas, values) == pytest.approx([0.1, 0.3, -0.7], abs=1e-12)


def test_synchronizing_torque_predicts_the_phase_under_a_mismatch():
    # Reference: in synchronism the half-difference of the rotors' vibrational torques balances
    # a torque mismatch delta: M_sync(alpha*) = delta (seed 001 ref. [27]; Blekhman). The curve
    # M_sync(alpha) = b cos(alpha) + c sin(alpha) + a is measured with the rotors held on a
    # prescribed motion (4 phases, the body's linear response makes 3 enough); the free machine
    # with motor torques +-0.4 N m must settle at the alpha* it predicts. Tolerance 3 deg.
    alphas = [0.0, 90.0, 180.0, 270.0]
    torques = servo_torques(SCENE, [], 24.9, alphas, settle_s=6.0, average_s=1.0)
    a, b, c = fit_harmonic(alphas, 0.5 * (torques[:, 0] - torques[:, 1]))
    delta = 0.4
    free = holds_synchronism(SCENE, [], delta, from_s=8.0, duration_s=20.0)
    assert free["synchronized"]
    # solve a + R cos(alpha - phi) = delta on the stable branch nearest the free run's alpha
    radius, phi = math.hypot(b, c), math.atan2(c, b)
    base = math.acos((delta - a) / radius)
    candidates = [math.degrees(phi + base), math.degrees(phi - base)]
    measured = free["phase_difference_deg"]
    error = min(abs((x - measured + 180.0) % 360.0 - 180.0) for x in candidates)
    assert error < 3.0
