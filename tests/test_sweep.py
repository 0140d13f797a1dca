"""Sweeps with continuation: the jump and the hysteresis band of a Duffing oscillator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT
from vibro.experiments.sweep import Curve, parse_range, run_curve

M, F0, ZETA, F, K3 = 1.0, 10.0, 0.02, 10.0, 1.1e6       # kg, Hz, -, N, N/m^3
K = M * (2 * math.pi * F0) ** 2

DUFFING = ROOT / "scenes" / "duffing_oscillator.xml"   # m, f0, zeta, F, k3 as above


def harmonic_balance_band() -> tuple[float, float]:
    """Frequencies [Hz] bounding the band with three harmonic-balance amplitudes of
    x'' + 2 zeta w0 x' + w0^2 x + (k3/m) x^3 = (F/m) cos(w t): with u = A^2,
    ((w0^2 - w^2) + 3/4 (k3/m) u)^2 u + (2 zeta w0 w)^2 u - (F/m)^2 = 0, a cubic in u."""
    w0, kappa, f = 2 * math.pi * F0, K3 / M, F / M
    inside = []
    for hz in np.arange(8.0, 25.0, 0.001):
        w = 2 * math.pi * hz
        a, b = 0.75 * kappa, w0 * w0 - w * w
        coeffs = [a * a, 2 * a * b, b * b + (2 * ZETA * w0 * w) ** 2, -f * f]
        roots = np.roots(coeffs)
        if sum(1 for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0) == 3:
            inside.append(hz)
    return min(inside), max(inside)


def test_parse_range_includes_the_stop():
    assert parse_range("magnet.frequency_hz=40:41:0.25")[2] == pytest.approx([40, 40.25, 40.5, 40.75, 41])


def test_duffing_sweeps_jump_at_the_harmonic_balance_band_edges():
    # Reference: harmonic balance of the hardening Duffing oscillator (seed 000 eq. II.104;
    # e.g. Nayfeh & Mook): an up sweep follows the upper branch to the band's upper edge and
    # drops; a down sweep follows the lower branch to the lower edge and jumps up; inside the
    # band the two directions differ (hysteresis). Tolerance: each jump within one sweep step
    # (0.25 Hz) of the band edge (10.96 and 12.42 Hz for these numbers).
    from vibro.core.scene import load

    scene = load(DUFFING)      # the shipped scene carries the constants the reference uses (1e-6)
    assert scene.model.jnt_stiffness[0] == pytest.approx(K, rel=1e-6)
    assert scene.model.dof_damping[0] == pytest.approx(2 * ZETA * math.sqrt(K * M), rel=1e-6)
    assert scene.force("hardening").p["stiffness_n_m3"] == K3 and scene.force("magnet").p["amplitude_n"] == F
    low, high = harmonic_balance_band()
    path = DUFFING
    values = tuple(np.arange(10.0, 14.0 + 1e-9, 0.25))
    up = run_curve(Curve(str(path), (), "magnet", "frequency_hz", values, "up", chunk_s=1.0, max_s=12.0))
    down = run_curve(Curve(str(path), (), "magnet", "frequency_hz", values[::-1], "down", chunk_s=1.0, max_s=12.0))
    amp_up = np.array([r["double_amplitude_mm"] for r in up])       # increasing frequency
    amp_down = np.array([r["double_amplitude_mm"] for r in down])   # decreasing frequency
    drop = int(np.argmin(np.diff(amp_up)))       # largest fall on the way up
    rise = int(np.argmax(np.diff(amp_down)))     # largest rise on the way down
    jump_down_hz = 0.5 * (values[drop] + values[drop + 1])
    jump_up_hz = 0.5 * (values[::-1][rise] + values[::-1][rise + 1])
    assert jump_down_hz == pytest.approx(high, abs=0.25 + 1e-9)
    assert jump_up_hz == pytest.approx(low, abs=0.25 + 1e-9)
    middle = int(np.argmin(np.abs(np.array(values) - 0.5 * (low + high))))
    assert amp_up[middle] > 2 * amp_down[::-1][middle]


def test_sweep_command_writes_csv_and_plot(tmp_path, feeder_path):
    # The README's sweep: both directions run in parallel processes; the CSV has one row per
    # point with the columns; the up and down curves of this (weakly nonlinear) feeder
    # agree point by point within 2 % (no hysteresis at 1 mm).
    from vibro.ui.cli import main

    out, png = tmp_path / "afc.csv", tmp_path / "afc.png"
    assert main(["sweep", str(feeder_path), "--param", "magnet.frequency_hz=49:51:1", "--out", str(out),
                 "--plot", str(png)]) == 0
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    for column in ("direction", "magnet.frequency_hz", "double_amplitude_mm", "dominant_frequency_hz",
                   "frequency_ratio", "impacts", "steady_state"):
        assert column in header
    rows = [dict(zip(header, line.split(","))) for line in lines[1:]]
    assert len(rows) == 6
    amplitude = {(r["direction"], float(r["magnet.frequency_hz"])): float(r["double_amplitude_mm"]) for r in rows}
    for hz in (49.0, 50.0, 51.0):
        assert amplitude[("up", hz)] == pytest.approx(amplitude[("down", hz)], rel=0.02)
    assert png.stat().st_size > 10_000
    from PIL import Image

    from vibro import __version__

    assert Image.open(png).info["Software"].startswith(f"vibro {__version__}, mujoco ")   # who made the figure
