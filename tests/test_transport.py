"""Transport of a bulk load on a vibrating trough against the material-point theory,
conservation of mass, and the load's reaction on the trough bottom.

References: vibro.references.point_theory (Blekhman / Goncharevich material-point theory, an independent
event-driven integration that does not use MuJoCo), mass conservation in a recirculating
loop, and the mean of the normal force over whole periods (= weight x cos(tilt), since the
trough's mean acceleration is zero).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibro.references import point_theory
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.validation import KINEMATIC_MUJOCO, single_particle

from conftest import ROOT

KINEMATIC = ROOT / "scenes" / "trough_kinematic.xml"
BETA = math.radians(30.0)
MU = 0.5


@pytest.mark.parametrize("gamma, tolerance", [(0.5, 0.10), (0.8, 0.10), (1.2, 0.10), (2.0, 0.10)])
def test_single_block_follows_the_material_point_theory(gamma, tolerance):
    # Reference: point_theory.simulate_point (mu = 0.5, beta = 30 deg, alpha = 0, f = 50 Hz,
    # plastic impact); MuJoCo's cube (cannot roll), e = 0.1. Tolerance 10 % from sliding
    # (Gamma 0.5, 0.8) through lift-off (1.2) to hopping (2.0).
    ours = single_particle(gamma)
    theory = point_theory.simulate_point(point_theory.amplitude_for_throw_number(gamma, 50.0, BETA), 50.0, BETA, 0.0, MU)
    assert ours["throw_number"] == pytest.approx(gamma, rel=1e-3)  # from the simulated trough motion
    assert ours["transport_velocity_mm_s"] == pytest.approx(theory.mean_velocity * 1e3, rel=tolerance)


def test_no_flight_below_and_flight_above_lift_off():
    # Reference: lift-off at Gamma = 1 (point theory); airborne share per the theory 0 at 0.5,
    # 0.74 at Gamma = 2 (point_theory table), here within 0.1.
    assert single_particle(0.5)["airborne_fraction"] < 0.02
    theory = point_theory.simulate_point(point_theory.amplitude_for_throw_number(2.0, 50.0, BETA), 50.0, BETA, 0.0, MU)
    assert single_particle(2.0)["airborne_fraction"] == pytest.approx(theory.flight_fraction, abs=0.1)


def test_a_free_sphere_is_not_a_material_point():
    # A free sphere on a plate vibrating in the sliding regime rolls: friction spins it
    # instead of only dragging it, and the point theory does not describe it (docs/validation/point_theory.md
    # gives the numbers). Reference: the block, which follows the theory; the difference
    # must be well outside that test's 10 %.
    block = single_particle(0.8)["transport_velocity_mm_s"]
    sphere = single_particle(0.8, shape="sphere")["transport_velocity_mm_s"]
    assert abs(sphere - block) > 0.25 * abs(block)


@pytest.fixture(scope="module")
def bed():
    scene = load(KINEMATIC, [*KINEMATIC_MUJOCO, "load.count=150", "load.fill_length_m=0.05", "trough.length_m=0.12",
                             "load.hopper_length_m=0.03"])
    summary, record = simulate(scene, 1.6)     # the run-up, then the bed spreading round the loop
    return scene, summary["load"], record


def test_bed_moves_forward_in_the_hopping_regime(bed):
    _, figures, _ = bed
    # Reference: at Gamma 2 a sphere that rolls freely moves at 2/7 v_point(7 mu / 2) = 28 mm/s
    # (point_theory.rolling_sphere_velocity, e = 0.1; docs/validation/point_theory.md) and a grain
    # that cannot roll at the point's 83.9 mm/s: a thin bed of spheres, whose neighbours hinder
    # their rolling, lies between the two.
    amplitude = point_theory.amplitude_for_throw_number(2.0, 50.0, BETA)
    rolling = point_theory.rolling_sphere_velocity(amplitude, 50.0, BETA, MU, e=0.1) * 1e3
    point = point_theory.simulate_point(amplitude, 50.0, BETA, 0.0, MU).mean_velocity * 1e3
    assert rolling < figures["transport_velocity_mm_s"] < point
    # the scene's drive: A = 0.4 mm, 50 Hz, beta = 30 deg: Gamma = A w^2 sin(beta) / g = 2.012
    assert figures["throw_number"] == pytest.approx(0.0004 * (2 * math.pi * 50) ** 2 * 0.5 / 9.81, rel=1e-3)
    # a bed flies less than the point (flight share 0.74 at Gamma 2, point_theory) but flies
    assert 0.3 < figures["airborne_fraction"] < 1.0
    assert figures["bed_height_mm"] > 4.0  # 150 spheres of 4 mm over 50 x 50 mm: at least one diameter


def test_bed_presses_on_the_bottom_with_its_weight(bed):
    _, figures, _ = bed
    # Reference: mean normal force over whole periods = weight x cos(alpha); the side walls
    # carry a little of it through friction: within 10 %.
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.10)


def test_recirculating_flow_conserves_mass(bed):
    scene, figures, record = bed
    # Reference: mass conservation in the loop: the flow through the section equals
    # M v / (length travelled per lap); a lap is the trough length less the re-entry point
    # (0..hopper), so that length lies between L - hopper and L.
    lap = (0.12 - 0.03, 0.12)
    mass, v = figures["load_mass_kg"], figures["transport_velocity_mm_s"] * 1e-3
    flow = figures["mass_flow_kg_h"] / 3600.0
    assert mass * v / lap[1] * 0.8 < flow < mass * v / lap[0] * 1.2
    assert figures["particles_reentered"] > 0
    assert np.isfinite(record["load.passed_mass_kg"]).all()


def test_profile_and_median_are_reported(bed):
    _, figures, _ = bed
    layers = [layer for layer in figures["velocity_profile"] if layer["velocity_mm_s"] is not None]
    assert sum(layer["particles"] for layer in figures["velocity_profile"]) > 100
    assert len(layers) >= 2
    assert figures["transport_velocity_median_mm_s"] == pytest.approx(figures["transport_velocity_mm_s"], rel=0.5)


class _SnapshotLoad:
    """The snapshot arrays of a bulk load, made up: particle i stays in section i % 3 (its
    position wraps inside the section) while its travel grows at that section's velocity."""

    def __init__(self, velocities=(0.1, 0.2, 0.4), n=300, rate=200.0, seconds=1.0):
        self.length, self.p, self.top = 0.6, {"sections": 3}, np.zeros(n)
        t = np.arange(int(rate * seconds) + 1) / rate
        section = np.arange(n) % 3
        v = np.array(velocities)[section]
        travel = t[:, None] * v[None, :]
        self.snap_time = list(t)
        self.snap_x = list(travel)
        self.snap_local = list(section * 0.2 + 0.01 + np.mod(travel, 0.18))
        self.snap_z = list(np.zeros((len(t), n)))
        # vertical velocity: a 25 Hz swing of 0.3 m/s, plus a spread across particles of
        # +-0.05 m/s (uniform: interquartile range 0.05 m/s)
        spread = np.linspace(-0.05, 0.05, n)
        self.snap_vz = list(0.3 * np.sin(2 * np.pi * 25 * t)[:, None] + spread[None, :])


def test_section_profile_bins_the_travel_by_where_it_happens():
    # Reference: the made-up load above; each section's velocity is its own (exact), its mean
    # count one third of the particles, the vertical velocity's RMS sqrt(0.3^2 / 2 + 0.05^2 / 3)
    # and its interquartile range across particles 0.05 m/s (both within 1 %: the grid).
    from vibro.analysis.transport import _section_profile
    fake = _SnapshotLoad()
    times = np.asarray(fake.snap_time)
    profile = _section_profile(fake, times, np.asarray(fake.snap_x), 0, len(times) - 1)
    assert [s["velocity_mm_s"] for s in profile] == pytest.approx([100.0, 200.0, 400.0], rel=1e-6)
    assert [s["particles"] for s in profile] == pytest.approx([100.0, 100.0, 100.0])
    assert [s["from_mm"] for s in profile] == pytest.approx([0.0, 200.0, 400.0])
    rms = math.sqrt(0.3**2 / 2 + 0.05**2 / 3) * 1e3
    for section in profile:
        assert section["vertical_velocity_rms_mm_s"] == pytest.approx(rms, rel=0.01)
        assert section["vertical_velocity_iqr_mm_s"] == pytest.approx(50.0, rel=0.01)


class _LoopLoad:
    """A made-up recirculating load for the steadiness test: no snapshots, its mass and geometry."""

    def __init__(self, count=1000, mass_kg=0.084, length_m=0.3, hopper_m=0.03):
        self.name, self.n, self.n_fill, self.total_mass, self.length = "load", count, count, mass_kg, length_m
        self.p = {"feed": "recirculate", "hopper_length_m": hopper_m, "layers": 4, "sections": 3}
        self.snap_time = []


def _loop_record(velocity, passed, dt):
    """A record of the load's channels from per-step velocity [m/s] and passed mass [kg]."""
    from vibro.core.simulation import Record
    n = len(velocity)
    values = np.column_stack([velocity, np.zeros(n), np.zeros(n), passed, np.zeros(n)])
    channels = ["load.velocity_m_s", "load.flight_particle_steps", "load.normal_force_n", "load.passed_mass_kg",
                "load.reentered"]
    return Record(np.arange(n) * dt, channels, ["m/s", "-", "N", "kg", "-"], values, np.empty(0),
                  np.empty((0, 1, 3)), np.empty((0, 1, 4)), np.empty((0, 0, 3)))


def _figures(velocity_of_t, flow_of_t, seconds=4.0, dt=1e-3, noise_m_s=0.002, run_up_s=0.0):
    """summarize_transport on a made-up record: the velocity and the mass flow through the section
    as functions of time (50 Hz, 20 steps a period), the velocity with a seeded white noise."""
    from vibro.analysis.transport import summarize_transport
    t = np.arange(int(round(seconds / dt))) * dt
    velocity = velocity_of_t(t) + np.random.default_rng(3).normal(0.0, noise_m_s, len(t))
    passed = np.cumsum(flow_of_t(t)) * dt
    return summarize_transport(_LoopLoad(), _loop_record(velocity, passed, dt), dt, 50.0, 0.0, None, run_up_s)


def _continuity(v_m_s):
    """The made-up load's steady flow at velocity v: M v / (L - hopper / 2) [kg/s]."""
    return 0.084 * v_m_s / (0.3 - 0.015)


def test_a_steady_record_reports_steady():
    # Reference: a constant velocity (70 mm/s, white noise of 2 mm/s a step: block means within
    # 0.1 mm/s) and the flow continuity gives for it: every test passes, the window is the whole
    # run from its first block on, and the figures are the made-up ones.
    figures = _figures(lambda t: np.full_like(t, 0.07), lambda t: np.full_like(t, _continuity(0.07)))
    assert figures["transport_steady"] is True and figures["transport_velocity_steady"] is True
    assert figures["transport_unsteady_reasons"] == [] and figures["transport_unsteady_reason"] is None
    assert figures["transport_velocity_mm_s"] == pytest.approx(70.0, abs=0.1)
    assert figures["mass_flow_kg_h"] == pytest.approx(_continuity(0.07) * 3600.0, rel=1e-3)
    assert figures["mass_flow_continuity_kg_h"] == pytest.approx(figures["mass_flow_kg_h"], rel=2e-3)
    assert figures["section_reached_s"] == 0.0
    assert figures["transport_periods"] >= 100


@pytest.mark.parametrize("run_up_s, start_s", [(0.0, 0.0), (0.1, 0.1), (0.15, 0.2)])
def test_the_window_starts_after_the_drives_run_up(run_up_s, start_s):
    # Reference: the steady record above, whose window starts at its first block of 5 periods
    # (0.1 s at 50 Hz); a run-up moves it to the first block that begins after the run-up ends.
    figures = _figures(lambda t: np.full_like(t, 0.07), lambda t: np.full_like(t, _continuity(0.07)),
                       run_up_s=run_up_s)
    assert figures["transport_window_s"][0] == pytest.approx(start_s, abs=1e-9)


def test_a_drifting_record_reports_drift():
    # Reference: a velocity that falls linearly by 10 % over the run, 70 to 63 mm/s, far beyond
    # the block scatter (0.1 mm/s) and the 1 % worth a longer run: no window of 6 blocks or more
    # is free of it, so the figures are not steady and the drift is about that of the window.
    figures = _figures(lambda t: 0.07 * (1.0 - 0.025 * t), lambda t: _continuity(0.07 * (1.0 - 0.025 * t)))
    assert figures["transport_steady"] is False and figures["transport_velocity_steady"] is False
    assert "velocity_drift" in figures["transport_unsteady_reasons"]
    window = figures["transport_window_s"]
    assert figures["transport_velocity_drift_mm_s"] == pytest.approx(-70.0 * 0.025 * (window[1] - window[0]), rel=0.1)
    assert "drifts" in figures["transport_unsteady_reason"]


def test_a_hump_of_material_passing_the_section_is_not_steady():
    # Reference: the flow of test_a_steady_record_reports_steady with the poured heap passing
    # the section (a Gaussian hump of twice the flow, 0.3 s wide, at 2 s): the flow varies
    # slowly, so the steady window starts after it.
    q = _continuity(0.07)
    figures = _figures(lambda t: np.full_like(t, 0.07), lambda t: q * (1.0 + 2.0 * np.exp(-((t - 2.0) / 0.3) ** 2)))
    assert figures["transport_window_s"][0] > 2.45        # the hump is 12 % of the flow at 2.5 s
    assert figures["transport_steady"] is True
    assert figures["mass_flow_kg_h"] == pytest.approx(q * 3600.0, rel=0.02)
    from vibro.analysis.transport import flow_varies
    blocks = q * (1.0 + 2.0 * np.exp(-((np.arange(40) * 0.1 - 2.0) / 0.3) ** 2))
    assert flow_varies(blocks) and not flow_varies(q + 0.05 * q * (-1.0) ** np.arange(40))


def test_a_bed_that_has_not_reached_the_section_is_not_steady():
    # Reference: nothing crosses the section (the made-up bed poured upstream of it): the mass
    # flow is 0, the reason names the section, and the velocity (of a bed still spreading) is
    # not taken as steady either. A flow that starts at 2.5 s of 4 s: the window starts after
    # the block it arrived in; at 3.5 s, too late for 10 blocks after it: the reason says so.
    figures = _figures(lambda t: np.full_like(t, 0.07), lambda t: np.zeros_like(t))
    assert figures["transport_steady"] is False and figures["transport_velocity_steady"] is False
    assert figures["transport_unsteady_reasons"] == ["section_not_reached"]
    assert figures["mass_flow_kg_h"] == 0.0 and figures["section_reached_s"] is None
    arriving = _figures(lambda t: np.full_like(t, 0.07), lambda t: np.where(t > 2.5, _continuity(0.07), 0.0))
    assert arriving["section_reached_s"] == pytest.approx(2.5)
    assert arriving["transport_window_s"][0] == pytest.approx(2.6)      # after the block it arrived in
    assert arriving["transport_steady"] is True
    late = _figures(lambda t: np.full_like(t, 0.07), lambda t: np.where(t > 3.5, _continuity(0.07), 0.0))
    assert late["transport_window_s"][0] < 3.5      # 10 blocks after it do not fit: the window keeps its start
    assert "section_reached_late" in late["transport_unsteady_reasons"] and late["transport_velocity_steady"] is False


def test_a_short_run_whose_bed_has_not_reached_the_section_warns():
    # Reference: 100 spheres poured over the first 50 mm of the 300 mm trough, 0.3 s at about
    # 80 mm/s: the bed moves 25 mm, so nothing reaches the section 10 mm before the discharge end;
    # vibro run's summary says so in a warning line.
    from vibro.ui.commands.run_summary import format_summary
    scene = load(ROOT / "scenes" / "trough_dem.xml", ["load.count=100", "load.fill_length_m=0.05",
                                                      "load.settle_s=0.2"])
    summary, _ = simulate(scene, 0.3)
    figures = summary["load"]
    assert figures["transport_steady"] is False
    assert "section_not_reached" in figures["transport_unsteady_reasons"]
    assert "window_too_short" in figures["transport_unsteady_reasons"]
    assert figures["mass_flow_kg_h"] == 0.0
    warning = [line for line in format_summary(summary).splitlines() if "WARNING" in line]
    assert len(warning) == 1 and "NOT steady" in warning[0] and "has not reached" in warning[0]


def test_throw_height_of_a_lifted_particle_and_the_warning_over_the_walls():
    # Reference: the point theory's lift-off (sin phi = 1/Gamma) at the bottom's normal velocity
    # (g/omega) sqrt(Gamma^2 - 1): h = g (Gamma^2 - 1) / (2 omega^2); Gamma = 50 at 50 Hz: 124.2 mm
    from vibro.analysis.transport import throw_height
    from vibro.ui.commands.run_summary import format_summary

    omega = 2 * math.pi * 50.0
    high = throw_height(50.0, 50.0, 0.05)
    assert high["throw_height_mm"] == pytest.approx(9.81 * (50.0**2 - 1) / (2 * omega**2) * 1e3, rel=1e-12)
    assert high["throw_height_mm"] == pytest.approx(124.2, abs=0.1) and high["wall_height_mm"] == pytest.approx(50.0)
    assert throw_height(0.8, 50.0, 0.05)["throw_height_mm"] == 0.0
    assert throw_height(None, 50.0, None) == {"wall_height_mm": None}
    base = {"load_count": 10, "throw_number": 50.0, "transport_window_s": [0.0, 1.0]}
    assert "flies about 124 mm high, above the trough's 50 mm walls" in format_summary({"scene": "s.xml", "load": {**base, **high}})
    low = {**base, "throw_number": 2.0, **throw_height(2.0, 50.0, 0.05)}
    assert "flies" not in format_summary({"scene": "s.xml", "load": low})
