"""The kinematic drive's run-up and a free sphere on the trough.

References: the run-up's acceleration is the second derivative of its displacement (finite
differences of formula run_up against formula ramped_wave); a free particle in the engine's
frame field moves at minus the trough's velocity (its integral); a solid sphere whose forces all
act at its contact point keeps K = x' + 2/5 r w_y changing only by the frame field's impulse; and
the rolling-sphere identity v = 2/7 v_point(7 mu / 2) + 5/7 K (vibro.references.point_theory,
an event-driven integration that uses no MuJoCo)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vibro.plugins.drives.kinematic_drive import RAMP_S
from vibro.plugins.load import dem, engine_schema
from vibro.references import point_theory
from vibro.validation import POINT_BETA, single_sphere

run_up = engine_schema.formula("run_up")
ramped_wave = engine_schema.formula("ramped_wave")
F, A = 50.0, 4e-4
OMEGA = 2 * math.pi * F


def sphere_on_a_plane(timestep: float, gravity: str = "0 0 -9.81", youngs: float = 1e7):
    """One solid sphere (r = 5 mm, 2500 kg/m^3, mu 0.5, e 0.1) in vibro.dem above a plane:
    (model, data, the engine)."""
    config = {"count": 1, "radius": 0.005, "density": 2500, "youngs_modulus": youngs, "poisson": 0.3,
              "restitution": 0.1, "friction": 0.5}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
    model = mujoco.MjModel.from_xml_string(f"""<mujoco><option timestep="{timestep}" integrator="Euler"
        gravity="{gravity}"/><extension><plugin plugin="vibro.dem"><instance name="sphere">{entries}</instance>
        </plugin></extension><worldbody><body name="trough"><plugin instance="sphere"/>
        <geom type="plane" size="1 1 1"/></body></worldbody></mujoco>""")
    data = mujoco.MjData(model)
    return model, data, dem.engine(model, data)


def displacement(t: float, length: float) -> float:
    return A * run_up(max(t, 0.0) / length) * math.sin(OMEGA * t)


def field(t: float, length: float) -> float:
    """The frame's acceleration along the motion, -s''(t) [m/s^2]."""
    u = max(t, 0.0) / length
    return A * OMEGA**2 * ramped_wave(math.sin(OMEGA * t), math.cos(OMEGA * t), u, OMEGA * length)


def test_the_run_up_starts_from_rest_and_its_field_is_minus_the_displacements_second_derivative():
    # Reference: central differences of s(t) = A E(t/T) sin(w t) (h = 1e-6 s: error ~ h^2 s''''
    # ~ 4e-8 of A w^2, rounding ~ 1e-16 A / h^2 ~ 1e-7 of it); tolerance 1e-5 of A w^2.
    length, h = RAMP_S, 1e-6
    for t in np.linspace(0.0, 1.5 * length, 61):
        second = (displacement(t + h, length) - 2 * displacement(t, length) + displacement(t - h, length)) / h**2
        assert field(t, length) == pytest.approx(-second, abs=1e-5 * A * OMEGA**2)
    velocity0 = (displacement(h, length) - displacement(-h, length)) / (2 * h)
    assert displacement(0.0, length) == 0.0 and abs(velocity0) < 1e-9 * A * OMEGA   # at rest at t = 0
    for t in (length, length + 0.0123):     # from T on, exactly the plain sine
        assert field(t, length) == A * OMEGA**2 * math.sin(OMEGA * t)
        assert displacement(t, length) == A * math.sin(OMEGA * t)


@pytest.mark.parametrize("length", [0.0, 0.05])
def test_a_free_particle_in_the_engines_field_moves_against_the_trough(length):
    # References: the field's impulse summed over the engine's steps, sum a(t_k) dt with the
    # formula in Python (the same arithmetic as the engine's C: to round-off); and in the trough's
    # frame v(t) = -(s'(t) - s'(0)) for a particle that touches nothing, s the run-up's displacement
    # (s'(0) = A w without a run-up, 0 with one), by central differences: tolerance w dt of A w
    # (the explicit step's error, a dt / 2).
    dt = 1e-5
    model, data, bed = sphere_on_a_plane(dt, gravity="0 0 0")
    bed.pos[0] = [0.0, 0.0, 0.5]           # far above the plane
    bed.flag[:] = 1.0
    bed.frame_acceleration(amplitude=(A * OMEGA**2, 0.0, 0.0), omega=OMEGA, ramp_s=length)
    h = 1e-7

    def trough_velocity(t):
        if length == 0.0:
            return A * OMEGA * math.cos(OMEGA * t)
        return (displacement(t + h, length) - displacement(t - h, length)) / (2 * h)

    impulse = 0.0
    for k in range(6000):
        impulse += (field(data.time, length) if length else A * OMEGA**2 * math.sin(OMEGA * data.time)) * dt
        mujoco.mj_step(model, data)
        if k % 500 == 499:
            assert bed.vel[0, 0] == pytest.approx(impulse, rel=1e-12, abs=1e-15)
            expected = -(trough_velocity(data.time) - trough_velocity(0.0))
            assert bed.vel[0, 0] == pytest.approx(expected, abs=OMEGA * dt * A * OMEGA)


def test_a_free_sphere_changes_k_only_by_the_frames_impulse():
    # Reference: m x'' = F_x + m g_x and I w_y' = -r F_x at the contact point (I = 2/5 m r^2, no
    # rolling resistance) give K' = g_x exactly, through sliding, rolling, flights and impacts:
    # K(t) - K(0) = sum of the field's g_x dt over the steps (the engine's own step), to round-off.
    dt, r = 2e-5, 0.005
    amplitude = point_theory.amplitude_for_throw_number(2.0, F, POINT_BETA)
    model, data, bed = sphere_on_a_plane(dt, youngs=1e8)
    bed.pos[0] = [0.0, 0.0, r]
    bed.flag[:] = 3.0
    mujoco.mj_step(model, data, nstep=5000)                  # settle 0.1 s
    start = data.time
    direction = np.array([math.cos(POINT_BETA), 0.0, math.sin(POINT_BETA)])
    bed.frame_acceleration(amplitude=amplitude * OMEGA**2 * direction, omega=OMEGA, phase=-OMEGA * start,
                           ramp_from=start, ramp_s=0.05)

    def k():
        return bed.vel[0, 0] + 0.4 * r * bed.omega[0, 1]

    k0, impulse, flights = k(), 0.0, 0
    for _ in range(10000):                                   # 0.2 s: run-up, then 7.5 periods
        t = data.time
        theta = OMEGA * t - OMEGA * start
        impulse += amplitude * OMEGA**2 * direction[0] * ramped_wave(math.sin(theta), math.cos(theta),
                                                                    max(t - start, 0.0) / 0.05, OMEGA * 0.05) * dt
        mujoco.mj_step(model, data)
        flights += bed.value("contacts") == 0
    assert flights > 1000                                      # it hops, and lands again
    assert abs(bed.omega[0, 1]) > 1.0                          # and it turns
    assert k() - k0 == pytest.approx(impulse, abs=1e-9 * amplitude * OMEGA)


@pytest.mark.parametrize("gamma", [0.8, 1.2, 2.0, 3.0])
def test_a_free_sphere_after_the_run_up_follows_the_rolling_identity(gamma):
    # Reference: v = 2/7 v_point(7 mu / 2) (point_theory.rolling_sphere_velocity, K = 0 after a
    # run-up from rest; e = 0.1, impact friction), from lift-off to strong hopping. Tolerance 3 %
    # (the Hertz contact of 1e8 Pa against the theory's instant impact: 1 % at Gamma 3); at
    # Gamma 0.8 the sphere slips in part of each period (the point with 7 mu / 2 slides from w = 1.005).
    amplitude = point_theory.amplitude_for_throw_number(gamma, F, POINT_BETA)
    expected = point_theory.rolling_sphere_velocity(amplitude, F, POINT_BETA, 0.5, e=0.1)
    ours = single_sphere(gamma)
    assert ours["transport_velocity_mm_s"] == pytest.approx(expected * 1e3, rel=0.03)


def test_a_sphere_that_rolls_without_slip_stays_where_it_was_and_a_sudden_start_keeps_its_velocity():
    # Reference: the identity where the slip never starts (Gamma 0.4, w = 0.8 below the point's
    # forward slip onset w = 1.005 at 7 mu / 2 = 1.75): v = 5/7 K = 0 after a run-up, against
    # 5/7 A w cos beta = 7.7 mm/s when the trough starts at full speed (ramp_s = 0); at Gamma 2
    # with that start the identity with K = A w cos beta (3 %).
    assert point_theory.forward_slip_onset(1.75, POINT_BETA) > 0.4 / math.sin(POINT_BETA)
    assert abs(single_sphere(0.4, seconds=1.5)["transport_velocity_mm_s"]) < 0.1
    amplitude = point_theory.amplitude_for_throw_number(2.0, F, POINT_BETA)
    start = amplitude * OMEGA * math.cos(POINT_BETA)
    expected = point_theory.rolling_sphere_velocity(amplitude, F, POINT_BETA, 0.5, e=0.1, start_velocity=start)
    assert single_sphere(2.0, ramp_s=0.0)["transport_velocity_mm_s"] == pytest.approx(expected * 1e3, rel=0.03)
