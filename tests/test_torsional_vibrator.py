"""The torsional vibrator of seed 000 Part II: frames from geometry, slipping clamps, soft characteristic."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.references import torsion_frame_design as tf
from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.experiments.sweep import curves, sweep

SCENE = ROOT / "scenes" / "torsional_vibrator.xml"


def loop(scene, amplitude_m: float, points: int = 400):
    """Force-displacement loop of the frames joint under a quasi-static symmetric cycle (the
    reactive mass held), after one loading half-cycle: (x, F) of the last full cycle [m, N]."""
    m = scene.model
    d = mujoco.MjData(m)
    dof = m.joint("frames").dofadr[0]
    qadr = m.joint("frames").qposadr[0]
    up = np.linspace(-amplitude_m, amplitude_m, points)
    path = np.concatenate((np.linspace(0, amplitude_m, points // 2), up[::-1], up))
    xs, forces = [], []
    for x in path:
        d.qpos[:] = 0.0
        d.qpos[qadr] = x
        d.qvel[:] = 0.0
        mujoco.mj_step(m, d)           # MuJoCo moves the elasto-plastic references here
        d.qpos[:] = 0.0
        d.qpos[qadr] = x
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        xs.append(x)
        forces.append(-d.qfrc_passive[dof])
    n = points // 2
    return np.array(xs[n:]), np.array(forces[n:])


def iwan_dissipation(scene, amplitude_m: float) -> float:
    """Closed form: an ideal elasto-plastic element (k, slip y) cycled at amplitude A > y
    dissipates 4 k y (A - y) per cycle (a parallelogram loop); the bank is their sum."""
    clamps = scene.force("frames").clamps
    return sum(4.0 * k * y * (amplitude_m - y) for k, y in clamps if y < amplitude_m)


@functools.lru_cache(maxsize=None)
def scene(*settings):
    return load(SCENE, list(settings))


def test_frames_stiffness_is_the_design_formula():
    # Reference: seed 000 eq. II.6-II.7 for the scene's frames (vibro.references.torsion_frame_design) and the
    # two-mass formula f = sqrt(n k_t / m_b) / (2 pi), m_b = 20 * 60 / 80 = 15 kg; `vibro modes`
    # (small amplitude: every clamp sticks) within 0.5 % (the soft mounts of the reactive mass).
    s = scene()
    frame = tf.round_bar(0.1, 0.16, 0.0147, 0.04, 0.02)
    assert s.force("frames").stiffness_n_m == pytest.approx(8 * tf.stiffness(frame), rel=1e-12)
    modes, _ = natural_modes(spec=s.spec)
    working = max(mode.frequency_hz for mode in modes)
    assert working == pytest.approx(tf.natural_frequency_hz(frame, 8, 15.0), rel=0.005)


@pytest.mark.parametrize("amplitude_mm", [0.5, 1.0, 1.5])
def test_clamp_hysteresis_is_the_iwan_loop(amplitude_mm):
    # Reference: the closed form of a parallel bank of ideal elasto-plastic elements (Iwan 1966;
    # Masing): energy dissipated per cycle = sum over slipped elements of 4 k y (A - y). The
    # elastic part and the cubic hardening store energy only. Tolerance 2 % (MuJoCo moves an
    # element's reference when the step's stretch exceeds the slip, an overshoot of one step).
    s = scene()
    x, force = loop(s, amplitude_mm * 1e-3)
    area = -np.trapezoid(force, x)       # the cycle runs A -> -A -> A: clockwise area
    assert abs(area) == pytest.approx(iwan_dissipation(s, amplitude_mm * 1e-3), rel=0.02)


def test_absorption_rises_with_amplitude_and_loops_change_shape():
    # Reference: seed 000 Part II §8-§13 (Fig. II.10, II.12, II.15-II.20): hysteresis loops of the
    # clamped bars are polygonal when the whole clamp slips at once and curved when slip spreads
    # along it, and the absorption coefficient psi = (energy lost per cycle) / (potential energy at
    # the amplitude) grows with the amplitude. Checked: psi = 0 below the first slip (0.15 mm),
    # then strictly rising up to the last slip (1.2 mm); with one clamp element the loop is a
    # polygon (two slopes: k and (1 - share) k), with eight it has nine slopes.
    s = scene()
    psis = []
    for a in (0.1e-3, 0.3e-3, 0.6e-3, 0.9e-3, 1.2e-3):
        x, force = loop(s, a)
        dissipated = abs(np.trapezoid(force, x))
        potential = 0.5 * a * np.max(force)
        psis.append(dissipated / potential)
    assert psis[0] < 1e-3 and all(b > a for a, b in zip(psis[1:], psis[2:])) and psis[1] > 0.01
    for elements, slopes in ((1, 2), (8, 9)):
        x, force = loop(scene(f"frames.clamp_elements={elements}", "frames.lateral_hardening=0"), 1.5e-3, 1200)
        dx = np.diff(x)
        k = np.round(np.diff(force)[dx != 0] / dx[dx != 0], -3)
        values, counts = np.unique(k, return_counts=True)
        # slopes held over at least 1 % of the loop (the step where an element starts to slip
        # has one mixed slope)
        assert len(values[counts >= 0.01 * len(k)]) == slopes


def test_natural_frequency_drops_with_amplitude_as_the_book_says():
    # Reference: seed 000 Part II §10: "at a given vibration amplitude of 1e-3 m, the natural
    # frequency of the system is 5-7 Hz lower" than without slip in the clamps. The scene's clamps
    # are chosen for that; checked with the bank's secant stiffness at 1 mm (closed form).
    s = scene()
    frames = s.force("frames")
    a = 1e-3
    secant = (1 - frames.p["clamp_share"]) * frames.stiffness_n_m + sum(k * min(1.0, y / a) for k, y in frames.clamps)
    low = math.sqrt(frames.stiffness_n_m / 15.0) / (2 * math.pi)
    high = math.sqrt(secant / 15.0) / (2 * math.pi)
    assert 5.0 <= low - high <= 7.0


def test_resonance_moves_down_as_the_amplitude_grows():
    # Reference: seed 000 Part II §4: the torsional frame "has a soft characteristic at small
    # amplitudes": the resonance of the amplitude-frequency characteristic (vibro sweep, with
    # continuation) lies lower the harder the machine is driven. At 100 V the peak is within 2 Hz
    # of the small-amplitude 54.9 Hz; at 400 V (1.7 mm double amplitude) 4 Hz or more below it.
    peaks = {}
    for volts in (100, 400):
        rows = sweep(curves(str(SCENE), [f"magnet.voltage_v={volts}"], "magnet.frequency_hz=44:58:1", "up"),
                     workers=1)
        best = max(rows, key=lambda r: r["double_amplitude_mm"])
        peaks[volts] = best["value"]
    assert peaks[100] >= 53.0 and peaks[400] <= 51.0
