"""Material-point theory of vibratory transport: thresholds, hopping closed form, exact limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibro.references.point_theory import (
    HOPPING_LIMIT,
    amplitude_for_throw_number,
    backward_slip_onset,
    forward_slip_onset,
    hopping_flight,
    hopping_velocity_closed_form,
    liftoff_onset,
    simulate_point,
)

G = 9.81
F = 50.0                       # vibration frequency [Hz]
OMEGA = 2.0 * math.pi * F
DEG = math.radians

# (mu, beta, alpha): horizontal, downhill and uphill plates
CASES = [(0.5, DEG(30.0), 0.0), (0.3, DEG(20.0), 0.05), (0.8, DEG(25.0), -0.1)]


def amplitude(ratio: float) -> float:
    """Amplitude [m] for the vibration acceleration ratio w = A omega^2 / g."""
    return ratio * G / OMEGA**2


def run(ratio, beta, alpha, mu, **kw):
    kw.setdefault("periods", 4)
    kw.setdefault("settle_periods", 2)
    return simulate_point(amplitude(ratio), F, beta, alpha, mu, **kw)


def world_frame_loads(ratio, mu, beta, alpha, phases):
    """Normal load and needed friction per unit mass for a point stuck to the plate.

    Built independently of the plate-frame algebra: world x horizontal, y up; the surface
    tangent points downhill for alpha > 0; m a_plate = m g_vec + N n + F t.
    """
    t = np.array([math.cos(alpha), -math.sin(alpha)])
    n = np.array([math.sin(alpha), math.cos(alpha)])
    vib = math.cos(beta) * t + math.sin(beta) * n
    gravity = np.array([0.0, -G])
    a_plate = -ratio * G * np.sin(phases)[:, None] * vib
    contact = a_plate - gravity
    return contact @ n, contact @ t


@pytest.mark.parametrize("mu, beta, alpha", CASES)
def test_threshold_signs_against_world_frame_force_balance(mu, beta, alpha):
    # Reference: the stick condition |F| <= mu N evaluated from world-frame vectors on a grid of
    # phases (independent sign check of the closed forms); 1 % on either side of each threshold.
    phases = np.linspace(0.0, 2.0 * math.pi, 20001)
    w_f, w_b, w_l = (forward_slip_onset(mu, beta, alpha), backward_slip_onset(mu, beta, alpha),
                     liftoff_onset(beta, alpha))
    for ratio, slides in ((0.99 * w_f, False), (1.01 * w_f, True)):
        N, F_need = world_frame_loads(ratio, mu, beta, alpha, phases)
        assert bool(np.any(-F_need > mu * N)) == slides      # friction must pull back: forward slip
    for ratio, slides in ((0.99 * w_b, False), (1.01 * w_b, True)):
        N, F_need = world_frame_loads(ratio, mu, beta, alpha, phases)
        assert bool(np.any(F_need > mu * N)) == slides       # friction must push on: backward slip
    for ratio, flies in ((0.99 * w_l, False), (1.01 * w_l, True)):
        N, _ = world_frame_loads(ratio, mu, beta, alpha, phases)
        assert bool(np.any(N < 0.0)) == flies


def test_threshold_closed_forms_in_friction_angles():
    # Reference: w_f = sin(rho - alpha)/cos(beta - rho), w_b = sin(rho + alpha)/|cos(beta + rho)|,
    # w_l = cos(alpha)/sin(beta) (Blekhman, friction-angle form); tolerance 1e-12.
    mu, beta, alpha = 0.5, DEG(30.0), 0.1
    rho = math.atan(mu)
    assert forward_slip_onset(mu, beta, alpha) == pytest.approx(
        (mu * math.cos(alpha) - math.sin(alpha)) / (math.cos(beta) + mu * math.sin(beta)), rel=1e-12)
    assert backward_slip_onset(mu, beta, alpha) == pytest.approx(
        math.sin(rho + alpha) / abs(math.cos(beta + rho)), rel=1e-12)
    assert liftoff_onset(beta, alpha) == pytest.approx(math.cos(alpha) / math.sin(beta), rel=1e-12)
    # Exact limits: tan(alpha) >= mu slides at rest; the forward limit lies below lift-off.
    assert forward_slip_onset(0.3, beta, math.atan(0.4)) == 0.0
    assert forward_slip_onset(mu, beta, alpha) < liftoff_onset(beta, alpha)


@pytest.mark.parametrize("mu, beta, alpha", CASES)
def test_forward_slip_starts_at_the_closed_form_threshold(mu, beta, alpha):
    # Reference: closed-form forward_slip_onset; simulated at 0.98 and 1.02 times it.
    w_f = forward_slip_onset(mu, beta, alpha)
    assert 1.02 * w_f < liftoff_onset(beta, alpha)           # still in contact above the threshold
    assert run(0.98 * w_f, beta, alpha, mu).forward_slide_fraction == 0.0
    assert run(1.02 * w_f, beta, alpha, mu).forward_slide_fraction > 0.0


@pytest.mark.parametrize("mu, beta, alpha", CASES)
def test_backward_slip_starts_at_the_closed_form_threshold(mu, beta, alpha):
    # Reference: closed-form backward_slip_onset; simulated at 0.98 and 1.02 times it.
    w_b = backward_slip_onset(mu, beta, alpha)
    assert 1.02 * w_b < liftoff_onset(beta, alpha)           # reachable in contact
    assert run(0.98 * w_b, beta, alpha, mu).backward_slide_fraction == 0.0
    assert run(1.02 * w_b, beta, alpha, mu).backward_slide_fraction > 0.0


def test_liftoff_at_throw_number_one():
    # Reference: closed form N = 0 first at Gamma = 1; simulated at Gamma = 0.98 and 1.02.
    beta = DEG(30.0)
    below = simulate_point(amplitude_for_throw_number(0.98, F, beta), F, beta, 0.0, 0.5,
                           periods=4, settle_periods=2)
    above = simulate_point(amplitude_for_throw_number(1.02, F, beta), F, beta, 0.0, 0.5,
                           periods=4, settle_periods=2)
    assert below.flight_fraction == 0.0
    assert above.flight_fraction > 0.0


@pytest.mark.parametrize("gamma, alpha", [(1.2, 0.0), (2.0, 0.0), (3.0, 0.0), (1.6, 0.1), (2.5, -0.05)])
def test_plastic_hopping_matches_closed_form(gamma, alpha):
    # Reference: hopping_velocity_closed_form (stick in contact, plastic landing at rest,
    # one flight per period, 1 < Gamma < sqrt(1 + pi^2)); tolerance 1 %. mu = 1000 keeps the
    # sliding just before lift-off (it scales as 1/mu) negligible: mu = 5 is 15 % off at Gamma 1.2.
    beta = DEG(30.0)
    A = amplitude_for_throw_number(gamma, F, beta, alpha)
    sim = simulate_point(A, F, beta, alpha, 1000.0, periods=5, settle_periods=2)
    assert sim.mean_velocity == pytest.approx(hopping_velocity_closed_form(A, F, beta, alpha), rel=0.01)
    # Reference: flight angle theta of hopping_flight; tolerance 1e-6 of the period.
    assert sim.flight_fraction == pytest.approx(hopping_flight(gamma)[1] / (2.0 * math.pi), abs=1e-6)


def test_hopping_flight_lasts_one_period_at_the_limit():
    # Reference: the flight angle reaches 2 pi at Gamma = sqrt(1 + pi^2) (Gamma cos(phi0) = pi);
    # tolerance 1e-6 rad; outside 1 < Gamma < sqrt(1 + pi^2) there is no period-one hop.
    assert hopping_flight(HOPPING_LIMIT - 1e-9)[1] == pytest.approx(2.0 * math.pi, abs=1e-6)
    with pytest.raises(ValueError):
        hopping_flight(HOPPING_LIMIT + 1e-6)
    with pytest.raises(ValueError):
        hopping_flight(0.99)


def test_tangential_vibration_on_a_level_plate_transports_nothing():
    # Reference: symmetry x -> -x, t -> t + T/2 for beta = 0, alpha = 0 (slides both ways:
    # w = 2 mu); tolerance 1e-6 of A omega.
    mu, ratio = 0.3, 0.6
    sim = run(ratio, 0.0, 0.0, mu, periods=10, settle_periods=10)
    assert sim.forward_slide_fraction > 0.0 and sim.backward_slide_fraction > 0.0
    assert abs(sim.mean_velocity) < 1e-6 * amplitude(ratio) * OMEGA


def test_normal_vibration_with_bounces_transports_nothing():
    # Reference: symmetry x -> -x for beta = 90 deg, alpha = 0, with restitution e = 0.5
    # (bouncing and chattering); tolerance 1e-9 of A omega.
    A = amplitude_for_throw_number(2.0, F, DEG(90.0))
    sim = simulate_point(A, F, DEG(90.0), 0.0, 0.5, e=0.5, periods=5, settle_periods=2)
    assert sim.flight_fraction > 0.5
    assert abs(sim.mean_velocity) < 1e-9 * A * OMEGA
    # Reference: the phase fractions partition the averaging time; tolerance 1e-9.
    total = (sim.flight_fraction + sim.forward_slide_fraction + sim.backward_slide_fraction
             + sim.stick_fraction)
    assert total == pytest.approx(1.0, abs=1e-9)


def test_point_slides_down_a_still_plate_steeper_than_the_friction_angle():
    # Reference: closed form x = g (sin(alpha) - mu cos(alpha)) t^2 / 2 for tan(alpha) > mu on a
    # plate that does not vibrate (A = 1 nm); tolerance 1 % over the first period, and the second
    # period covers 3 times the first (uniform acceleration: velocity grows without bound).
    mu, alpha, f = 0.3, 0.5, 1.0
    period = 1.0 / f
    first = simulate_point(1e-9, f, DEG(30.0), alpha, mu, periods=1, settle_periods=0).mean_velocity
    second = simulate_point(1e-9, f, DEG(30.0), alpha, mu, periods=1, settle_periods=1).mean_velocity
    slope = G * (math.sin(alpha) - mu * math.cos(alpha))
    assert first * period == pytest.approx(slope * period**2 / 2.0, rel=0.01)
    assert second == pytest.approx(3.0 * first, rel=0.01)
