"""Amplitude control by a constant force component (seed 000 Part III §7, Table III.2)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from conftest import ROOT
from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate

CURRENT = ROOT / "scenes" / "amplitude_control_f2.xml"
VOLTAGE = ROOT / "scenes" / "amplitude_control_f2_voltage.xml"


def working_mode(settings):
    modes, _ = natural_modes(spec=load(CURRENT, settings).spec)
    return next(m for m in modes if 20.0 < m.frequency_hz < 30.0)


def test_machine_psi_sets_the_working_modes_damping():
    # Reference: the readings of psi: zeta = psi / (4 pi) (absorption), psi / (2 pi) (decrement),
    # psi (zeta). The springs' share of the working mode's damping ratio (`vibro modes`), i.e.
    # zeta(psi = 0.3) - zeta(psi = 0.1) (the mounts' share cancels), within 2 %; the mode stays at
    # the section's 24.8 Hz within 0.5 %.
    for reading, per_psi in (("absorption", 1 / (4 * math.pi)), ("decrement", 1 / (2 * math.pi)), ("zeta", 1.0)):
        low, high = (working_mode([f"machine.psi={psi}", f"machine.psi_reading={reading}"]) for psi in (0.1, 0.3))
        assert high.damping_ratio - low.damping_ratio == pytest.approx(0.2 * per_psi, rel=0.02)
        assert low.frequency_hz == pytest.approx(24.8, rel=0.005)


def test_the_regulating_winding_carries_the_rectified_mean_current():
    # Reference: DC circuit analysis of III.25 with the lifter at rest: the mean of U2 |sin w t|
    # is 2 U2 / pi, so i2 -> 2 U2 / (pi (r2 + R1)) = 2.369 A (the printed U2 = 24 V, r2 = 0.45,
    # R1 = 6 ohm), and F2 = L02 delta i2^2 / (2 (delta + x)^2) = 58-63 N (x: the gap's change,
    # 0.2 mm as the trough settles under its weight): the printed circuit gives a fortieth of the
    # table's F2 range. Means over whole periods after 10 time constants, 1 % and 2 %.
    scene = load(CURRENT, ["regulator.mode=circuit", "magnet.peak_force_n=0", "magnet.start_impulse_n_s=0"])
    record = Simulation(scene, frame_rate_hz=0).run(0.3)
    late = record.time >= 0.2
    current = float(np.mean(record["regulator.current_a"][late]))
    assert current == pytest.approx(2 * 24 / (math.pi * 6.45), rel=0.01)
    regulating_gap = 2 * 0.004 - record["magnet.gap_m"][late]          # delta + x, x = delta - exciting gap
    expected = np.mean(0.5 * 0.09 * 0.004 * record["regulator.current_a"][late] ** 2 / regulating_gap ** 2)
    assert float(np.mean(record["regulator.force_n"][late])) == pytest.approx(float(expected), rel=0.02)


def test_the_constant_force_opens_the_gap_by_f2_over_k():
    # Reference: statics of the two-mass system: a constant internal force F2 moves the masses
    # apart by F2 / k, k = 3.6 MN/m (the mounts carry no internal force); with the voltage-driven
    # winding (its pull hardly depends on the gap) the mean gap grows by 2290 / 3.6e6 = 0.636 mm
    # between F2 = 0 and 2290 N, within 3 %.
    gaps = []
    for f2 in (0, 2290):
        scene = load(VOLTAGE, ["magnet.voltage_v=146", f"regulator.force_n={f2}"])
        record = Simulation(scene, frame_rate_hz=0).run(3.0)
        gaps.append(float(np.mean(record["magnet.gap_m"][record.time >= 2.0])))
    assert gaps[1] - gaps[0] == pytest.approx(2290 / 3.6e6, rel=0.03)


@functools.lru_cache(maxsize=None)
def ratio(psi, f2):
    summary, _ = simulate(load(CURRENT, [f"machine.psi={psi}", f"regulator.force_n={f2}"]), 8.0)
    return summary["frequency_ratio"]


def test_f2_acts_as_additional_damping_of_the_subharmonic_mode():
    # Reference: seed 000 Part III §7: "the tractive force F2 plays the role of certain conditional
    # additional damping"; "with increasing the damping coefficient, the traction force F2
    # decreases" at which the subharmonic mode exists (Table III.2). With the current-driven
    # reading: at psi = 0.06 the 25/50 mode (frequency ratio 0.5 within 0.01) survives F2 = F1 =
    # 2290 N; at psi = 0.3 it exists at F2 = 1040 N and is gone at 1660 N (ratio 1).
    assert ratio(0.06, 2290) == pytest.approx(0.5, abs=0.01)
    assert ratio(0.3, 1040) == pytest.approx(0.5, abs=0.01)
    assert ratio(0.3, 1660) == pytest.approx(1.0, abs=0.01)
