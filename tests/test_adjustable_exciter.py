"""The exciter with an adjustable vibration direction (seed 000 Part I §1.4.6, plugin elastic_axis)."""

from __future__ import annotations

import functools

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.core.modes import linearize, natural_modes
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.analysis.summary import summarize
from vibro.core.harmonics import harmonic
from vibro.analysis.trajectory import planar_shape

SCENE = ROOT / "scenes" / "adjustable_exciter.xml"


@functools.lru_cache(maxsize=None)
def run(*settings):
    scene = load(SCENE, list(settings))
    record = Simulation(scene).run(1.5)
    return scene, record, summarize(scene, record, np.array([1.0, 0.0, 0.0]))


def test_the_springs_frequencies_are_the_ones_asked_for():
    # Reference: two masses on a spring, f = sqrt(k / m_r) / (2 pi), m_r = 10 * 30 / 40 kg; the
    # plugin sets k from f. `vibro modes` within 0.5 % (the housing's soft mounts).
    modes, _ = natural_modes(spec=load(SCENE).spec)
    upper = sorted(m.frequency_hz for m in modes)[-2:]
    assert upper == pytest.approx([48.0, 52.0], rel=0.005)


@pytest.mark.parametrize("settings, shape", [
    (("axis.angle_deg=0",), "rectilinear"),
    ((), "elliptical"),
    (("axis.longitudinal_hz=100", "axis.transverse_hz=50", "axis.angle_deg=10"), "eight-shaped"),
])
def test_the_vibration_takes_the_books_forms(settings, shape):
    # Reference: seed 000 Part I §1.4.6: "rectilinear ones, when alpha = 0, elliptical, when
    # alpha != 0, ... eight-shaped vibrations, when omega_tr / omega_l = 1/2".
    _, _, summary = run(*settings)
    assert summary["trajectory"]["shape"] == shape


def test_the_ellipse_is_the_linear_response_to_the_measured_force():
    # Reference: linear vibration theory: the steady first harmonic of the working member's path
    # is the receptance (K + i w C - w^2 M)^-1 of the linearised machine (vibro.core.modes.linearize)
    # times the magnet force's first harmonic (measured from the run) on its line. Amplitudes
    # along and across the force within 3 %, the ellipse's minor / major ratio within 0.02.
    scene, record, summary = run()
    m = scene.model
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    mass, stiffness, damping = linearize(m, m.qpos0.copy())
    moment = np.zeros(m.nv)
    mujoco.mju_sparse2dense(moment.reshape(1, -1), data.actuator_moment, data.moment_rownnz,
                            data.moment_rowadr, data.moment_colind)
    part = record.time >= record.time[-1] - 1.0
    dt = float(m.opt.timestep)
    f1 = harmonic(record["magnet.force_n"][part], dt, 50.0)
    w = 2 * np.pi * 50.0
    q = np.linalg.solve(stiffness + 1j * w * damping - w * w * mass, -moment * f1)   # ctrl = -F
    jac = np.zeros((3, m.nv))
    trough = m.body("trough").id
    mujoco.mj_jacBodyCom(m, data, jac, None, trough)
    expected = jac @ q
    pos = np.column_stack([record[f"trough.pos_{c}_m"][part] for c in "xyz"])
    got = planar_shape(pos, np.array([1.0, 0.0, 0.0]), dt, 50.0)
    assert got["along_force_mm"][0] == pytest.approx(2e3 * abs(expected[0]), rel=0.03)
    assert got["across_force_mm"][0] == pytest.approx(2e3 * abs(expected[1]), rel=0.03)
    first = np.array([[expected[0].real, expected[0].imag], [expected[1].real, expected[1].imag]])
    sv = np.linalg.svd(first, compute_uv=False)
    assert got["ellipse_ratio"] == pytest.approx(sv[1] / sv[0], abs=0.02)


def test_turning_the_springs_turns_the_ellipse():
    # Reference: seed 000 Part I §1.4.6: the exciter "makes it possible ... to adjust the axes of
    # the ellipse": with alpha 10, 20, 40 deg the major axis turns further from the force and
    # the ellipse gets rounder (52 / 48 Hz springs).
    angles, ratios = [], []
    for alpha in (10, 20, 40):
        _, _, summary = run(f"axis.angle_deg={alpha}")
        angles.append(summary["trajectory"]["major_axis_angle_deg"])
        ratios.append(summary["trajectory"]["ellipse_ratio"])
    assert 0 < angles[0] < angles[1] < angles[2] and ratios[0] < ratios[1] < ratios[2]
