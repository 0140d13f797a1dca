"""The inertial conveyor (seed 001): self-synchronization, free-body amplitude, bushing forms."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest

from conftest import ROOT, run_file, run_scene
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.analysis.summary import summarize

SCENE = ROOT / "scenes" / "inertial_conveyor.xml"
M_BODY, M_W, E = 50.92, 4.0, 0.0211   # seed 001 Table 1 [kg, kg, m]


@functools.lru_cache(maxsize=None)
def run_from_phase(offset_deg: float, duration_s: float, assignments: tuple = ()):
    """Run the conveyor with rotor 2 turned by ``offset_deg`` from the keyframe at the start."""
    scene = load(SCENE, list(assignments))
    sim = Simulation(scene)
    qadr = scene.model.jnt_qposadr[scene.model.joint("rotor2").id]
    sim.data.qpos[qadr] += math.radians(offset_deg)
    mujoco.mj_forward(sim.model, sim.data)
    record = sim.run(duration_s)
    return summarize(scene, record, None)


@pytest.mark.parametrize("offset_deg", [0.0, 120.0, 240.0])
def test_vibrators_synchronize_from_any_initial_phase(offset_deg):
    # Reference: self-synchronization of two identical counter-rotating vibrators (Blekhman;
    # seed 001 section 3): whatever their initial phases, they end at the same speed with one
    # stable phase difference, and the body vibrates along a line (transverse motion nil).
    # Tolerances: phase difference within 3 deg of the run from 0 deg, spread < 1 deg over
    # the last windows; transverse double amplitude < 1 % of the work-direction one.
    summary = run_from_phase(offset_deg, 10.0, ("isolators.beta_s=0.02",))
    reference = run_from_phase(0.0, 10.0, ("isolators.beta_s=0.02",)) if offset_deg else summary
    assert summary["synchronized"]
    assert summary["phase_difference_spread_deg"] < 1.0
    gap = (summary["phase_difference_deg"] - reference["phase_difference_deg"] + 180.0) % 360.0 - 180.0
    assert abs(gap) < 3.0
    assert summary["transverse_double_amplitude_mm"] < 0.01 * summary["work_direction_double_amplitude_mm"]


def test_free_body_amplitude_on_soft_isolators():
    # Reference: far above the suspension's natural frequencies (1.7-6.2 Hz against 24.9 Hz)
    # the body moves like a free body: amplitude 2 m_w e / (m_k + 2 m_w) = 2.865 mm (issue 5;
    # seed 001 measured 2.87 mm). Tolerance 2 %: the suspension adds (f_n/f)^2 < 1 %, the
    # extra damping used here to settle faster (beta 0.02 s) about 0.1 %.
    summary = run_from_phase(0.0, 10.0, ("isolators.beta_s=0.02",))
    assert summary["steady_state"]
    expected_mm = 2 * M_W * E / (M_BODY + 2 * M_W) * 1e3
    assert summary["work_direction_double_amplitude_mm"] / 2 == pytest.approx(expected_mm, rel=0.02)
    # the resultant acts at gamma + nu = 30 deg to the horizontal (scene's reading of seed 001)
    assert summary["work_direction_angle_deg"] == pytest.approx(30.0, abs=2.0)


def test_small_motion_bushing_form_matches_the_exact_one():
    # Reference: the exact bushing (plugins/elastic/bushing.py, checked in test_bushing.py). The
    # small-motion form used by the scene must give the same body motion: trough position
    # within 1 % of the vibration amplitude after 2 s of start-up.
    records = []
    for linear in (0, 1):
        scene = load(SCENE, [f"isolators.linear={linear}"])
        _, record = run_scene(scene, 2.0)
        records.append(np.column_stack([record[f"trough.pos_{c}_m"] for c in "xyz"]))
    exact, linear = records
    amplitude = np.ptp(exact[-2500:], axis=0).max()
    assert np.abs(exact - linear).max() < 0.01 * amplitude


def test_conveyor_variant_moves_only_the_principal_axes_and_the_vibrators():
    # Reference: seed 001 Table 2 turns the principal axes against the vibrators' working plane
    # while the isolators stay put. The builder must (1) reproduce the shipped lab bench for its
    # own gamma/nu/xi10/eta10 (keyframe within 1e-6) and (2) keep the isolators' world positions
    # for another gamma (1e-12 m), with the body at rest on them (equilibrium, force < 1e-6 N).
    from vibro.builders.conveyor_variants import conveyor_variant
    from vibro.core.scene import from_spec

    same = from_spec(conveyor_variant(SCENE, 7.0, 23.0, 0.151, 0.132), "same").model
    shipped = load(SCENE).model
    assert np.abs(same.key_qpos[0] - shipped.key_qpos[0]).max() < 1e-6
    other = from_spec(conveyor_variant(SCENE, 30.0, 0.0, 0.151, 0.0), "other").model
    positions = []
    for model in (shipped, other):
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        positions.append(np.array([data.site(f"iso{i}").xpos for i in range(1, 5)]))
    assert np.abs(positions[0] - positions[1]).max() < 1e-12


def test_recording_shows_rotors_and_their_phase_difference(tmp_path):
    # Reference: issue 5 asks rerun to show the rotors turning, the trough's point trajectories
    # and the phase difference over time; read the recording back with rerun's own reader
    # (exact entity paths and counts).
    from rerun.chunk import RrdReader

    from vibro.ui.cli import main

    path = tmp_path / "conveyor.rrd"
    assert main(["run", str(SCENE), "--duration", "0.5", "--save", str(path)]) == 0
    chunks = list(RrdReader(str(path)).store().stream())
    paths = {c.entity_path for c in chunks}
    assert {"/world/vibrator1", "/world/vibrator2", "/signals/phase_difference_deg/phase_difference_deg",
            "/signals/rotor_speed_hz/motor1", "/world/trajectories/iso1", "/world/trajectories/iso4"} <= paths
    rows = sum(c.num_rows for c in chunks if c.entity_path == "/signals/phase_difference_deg/phase_difference_deg"
               and not c.is_static)
    assert rows in (834, 1250)  # 2500 steps at about 2 kHz: every 3rd or 2nd step (2.5 rounds either way)


def test_point_trajectories_split_when_the_resultant_misses_the_centre_of_mass():
    # Reference: seed 001 Fig. 9-10 and section 5: with the resultant through the centre of
    # mass (gamma 30, nu 0, eta10 0) every point of the body moves on the same straight line at
    # the 30 deg work angle; with the lab bench's 0.132 m offset (gamma 7, nu 23) the motion of
    # the feed and the discharge sections clearly differ. Tolerances: all four points within
    # 1.5 deg of 30 deg in the first case; feed and discharge ends more than 10 deg apart in
    # the second.
    from vibro.builders.conveyor_variants import conveyor_variant
    from vibro.core.scene import from_spec

    def angles(scene):
        record = Simulation(scene, frame_rate_hz=0).run(10.0)
        summary = summarize(scene, record, None)
        return {site: p["angle_deg"] for site, p in summary["point_trajectories"].items()}

    settle = ["isolators.beta_s=0.02"]
    through = angles(from_spec(conveyor_variant(SCENE, 30.0, 0.0, 0.151, 0.0), "through", settle))
    assert all(abs(a - 30.0) < 1.5 for a in through.values()), through
    bench = angles(load(SCENE, settle))
    discharge, feed = bench["iso1"], bench["iso3"]   # xi = +0.458 m and -0.351 m
    assert abs(feed - discharge) > 10.0, bench


def test_oblique_angular_resonance_breaks_synchronism_only_without_offset():
    # Reference: seed 001 section 4-5: the oblique-angular resonance, modelled as there by
    # stiffening two diagonally opposite isolators (here 30 x, which puts the body's roll mode
    # at 25 Hz, `vibro modes`): with the resultant through the centre of mass "the
    # synchronizing bond was broken, and beat phenomena of the body in all directions" appear;
    # with the centre of mass off the line the vibrators stay in step, disphased. Tolerances:
    # qualitative as the paper; transverse motion at least 100 times the nominal one.
    from vibro.builders.conveyor_variants import conveyor_variant, stiffen_diagonal
    from vibro.core.scene import from_spec, read_spec

    def run(spec):
        scene = from_spec(spec, "variant")
        return summarize(scene, Simulation(scene, frame_rate_hz=0).run(20.0), None)

    through = run(stiffen_diagonal(conveyor_variant(SCENE, 30.0, 0.0, 0.151, 0.0), 30.0))
    assert not through["synchronized"]
    assert through["transverse_double_amplitude_mm"] > 100 * 0.003   # nominal 0.002-0.003 mm
    bench = run(stiffen_diagonal(read_spec(SCENE), 30.0))
    assert bench["synchronized"]
    assert abs(bench["phase_difference_deg"]) > 1.0                    # nominal: 0.0 deg


RUNNING = ["motor1.initial_speed_hz=24.9", "motor2.initial_speed_hz=24.9"]


def test_running_start_puts_the_body_on_its_free_body_orbit():
    # Reference: the free body (issue 5): with both unbalances at their lowest point the
    # machine's centre of mass is at its mean over a revolution when the body sits
    # 2 m_w e / (m_k + 2 m_w) = 2.865 mm up along the work direction (30 deg to the horizontal,
    # the scene's reading of seed 001) from its rest; the rotors turn at the speed asked.
    # Tolerances: 1e-9 relative on the distance (geometry), 0.4 deg on the direction (at rest
    # the body is turned 0.25 deg beyond the scene's 7 deg by its weight on the isolators, and
    # the keyframe's rotor angle is pi - 0.002 rad).
    rest = Simulation(load(SCENE)).data
    running = Simulation(load(SCENE, RUNNING)).data
    shift = running.qpos[:3] - rest.qpos[:3]
    assert np.linalg.norm(shift) == pytest.approx(2 * M_W * E / (M_BODY + 2 * M_W), rel=1e-9)
    assert math.degrees(math.atan2(shift[2], shift[0])) == pytest.approx(30.0, abs=0.4)
    assert abs(shift[1]) < 1e-5   # the rest state rolls by 1e-3 rad (isolators not symmetric)
    assert running.qvel[6:8] == pytest.approx([2 * math.pi * 24.9, -2 * math.pi * 24.9])


def test_running_start_is_steady_within_seconds():
    # Reference: free-body amplitude 2 m_w e / (m_k + 2 m_w) = 2.865 mm (as above); from a
    # running start the steady state is found within 6 s (from rest the run-up alone takes
    # 13 s), with the amplitude within 2 % of the free body's.
    summary, _ = run_file(SCENE, 6.0, RUNNING)
    assert summary["steady_state"] and summary["synchronized"]
    expected_mm = 2 * M_W * E / (M_BODY + 2 * M_W) * 1e3
    assert summary["work_direction_double_amplitude_mm"] / 2 == pytest.approx(expected_mm, rel=0.02)
