"""The electromagnetic oscillator fed through a diode (seed 000 Part II section 14, eq. II.103,
Fig. II.31): multiple resonances at f0 / n from the half-wave pull's harmonics, the main
resonance's jump and hysteresis from the hardening spring, swept with continuation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.experiments.rectified_resonances import SCENE, oscillator
from vibro.experiments.sweep import Curve, sweep
from vibro.references.rectified_drive import halfwave_coefficients, harmonic_balance_band, linear_p2p

STEP = 0.5                                   # Hz, as the bench and the docs
LINEAR = ("hardening.stiffness_n_m3=0",)     # the same oscillator with a linear spring
WINDOWS = {1: (47.0, 53.0), 2: (23.0, 27.0), 3: (15.0, 18.5), 4: (11.5, 13.5), 5: (9.0, 11.0)}
MAIN = (50.0, 58.0)                          # Hz, the main resonance of the shipped (hardening) scene


def _values(lo: float, hi: float) -> tuple[float, ...]:
    return tuple(float(v) for v in np.arange(lo, hi + 1e-9, STEP))


@pytest.fixture(scope="module")
def curves() -> dict:
    """Up curves of the linear-spring oscillator around f0 / n, and up and down curves of the
    shipped scene around the main resonance; all in one process pool."""
    todo = {f"n{n}": Curve(str(SCENE), LINEAR, "magnet", "frequency_hz", _values(*w), "up", chunk_s=1.5, max_s=6.0)
            for n, w in WINDOWS.items()}
    main = _values(*MAIN)
    todo["up"] = Curve(str(SCENE), (), "magnet", "frequency_hz", main, "up", chunk_s=1.5, max_s=6.0)
    todo["down"] = Curve(str(SCENE), (), "magnet", "frequency_hz", main[::-1], "down", chunk_s=1.5, max_s=6.0)
    rows = sweep(list(todo.values()), workers=2)
    out, i = {}, 0
    for key, curve in todo.items():
        chunk = sorted(rows[i:i + len(curve.values)], key=lambda r: r["value"])
        i += len(curve.values)
        out[key] = (np.array([r["value"] for r in chunk]), np.array([r["double_amplitude_mm"] for r in chunk]), chunk)
    return out


@pytest.fixture(scope="module")
def f0_hz() -> float:
    modes, found = natural_modes(spec=load(SCENE).spec)
    assert found and len(modes) == 1
    return modes[0].frequency_hz


def test_scene_f0_and_resistive_pull(f0_hz):
    # Reference: the scene header (m = 2 kg, k = 197.39 kN/m: f0 = 50 Hz, zeta 0.03) and eq.
    # III.28 with L0 = W^2 mu0 S / (2 delta) = 33.9 mH, i = sqrt 2 220 / 100 = 3.11 A -> 27.4 N.
    # Tolerance: 0.1 % (vibro modes' eigenvalue), 1 % (rounded header numbers).
    assert f0_hz == pytest.approx(50.0, rel=1e-3)
    osc = oscillator()
    assert osc["f0_peak_n"] == pytest.approx(27.4, rel=0.01)
    assert 2 * math.pi * 61.0 * osc["l0_h"] < 0.15 * 100.0    # omega L0 / r < 0.15 up to 61 Hz


def test_halfwave_fourier_coefficients():
    # Reference: numpy FFT of F0 sin^2 on the positive half period, 0 elsewhere (the analytic
    # series of vibro.references.rectified_drive: 1/4, 4/(3 pi), 1/4, 4/(15 pi), 0, 4/(105 pi)).
    # Tolerance: 1e-9 (4096 samples of a smooth pulse).
    theta = np.linspace(0.0, 2 * math.pi, 4096, endpoint=False)
    fft = np.fft.rfft(np.where(theta < math.pi, np.sin(theta) ** 2, 0.0)) / 4096 * 2
    c = halfwave_coefficients(7)
    assert abs(c[0]) == pytest.approx(abs(fft[0]) / 2, abs=1e-9)
    assert np.abs(c[1:]) == pytest.approx(np.abs(fft[1:8]), abs=1e-9)


def test_multiple_resonances_at_f0_over_n(curves, f0_hz):
    # Reference: the half-wave pull has harmonics n = 1, 2, 3, 5 (Fourier series above), each
    # resonating where n f_supply = f0 (seed 000 Part II section 14, Fig. II.31: "low-frequency
    # multiple resonances"); with a linear spring the peaks sit at f0 / n. Tolerance: one sweep
    # step (0.5 Hz). At n = 2 and 3 the response is dominated by n times the supply
    # frequency (dominant / supply = n within 1 %).
    for n in (1, 2, 3, 5):
        values, amplitude, rows = curves[f"n{n}"]
        i = int(np.argmax(amplitude))
        assert 0 < i < len(values) - 1, (n, values[i])          # a maximum inside the window
        assert values[i] == pytest.approx(f0_hz / n, abs=STEP + 1e-9), n
        if n in (2, 3):
            assert rows[i]["frequency_ratio"] == pytest.approx(n, rel=0.01)


def test_no_resonance_at_f0_over_4(curves):
    # Reference: C_4 = 0 for the half-wave sin^2 pull (even harmonics vanish from n = 4 on), so
    # no peak at f0 / 4 = 12.5 Hz: the curve over 11.5-13.5 Hz rises monotonically towards the
    # n = 3 resonance (tolerance: no local maximum, each step up by more than 0.5 %).
    _, amplitude, _ = curves["n4"]
    assert np.all(np.diff(amplitude) > 0.005 * amplitude[:-1])


def test_peak_heights_against_fourier_times_receptance(curves, f0_hz):
    # Reference: linear superposition of the analytic Fourier series of the pull times the
    # linear receptance, peak to peak (vibro.references.rectified_drive.linear_p2p): the n = 2 and
    # n = 3 peaks relative to the n = 1 peak. Tolerance: 20 % (the pull's shape departs from
    # sin^2 by omega L0 / r and by the gap's change, (delta / (delta - x))^2, eq. III.28).
    osc = oscillator()
    height = {n: float(np.max(curves[f"n{n}"][1])) for n in (1, 2, 3)}
    predicted = {n: float(np.max(linear_p2p(np.arange(*WINDOWS[n], 0.01), osc))) * 1e3 for n in (1, 2, 3)}
    for n in (2, 3):
        assert height[n] / height[1] == pytest.approx(predicted[n] / predicted[1], rel=0.20), n


def test_main_resonance_jumps_and_hysteresis(curves):
    # Reference: harmonic balance of eq. II.104 with the pull's fundamental F1 = 4/(3 pi) F0 =
    # 11.6 N (vibro.references.rectified_drive.harmonic_balance_band: 54.55-56.74 Hz). The up sweep
    # follows the upper branch and drops near the upper edge, the down sweep jumps up near the
    # lower edge (seed 000 Fig. II.29, II.31). Tolerance: one sweep step (0.5 Hz) for each jump;
    # between the two jumps (at least two points) the up curve is more than twice the down curve.
    osc = oscillator()
    low, high = harmonic_balance_band(osc, abs(halfwave_coefficients(1)[1]) * osc["f0_peak_n"], 40.0, 61.0)
    values, up, _ = curves["up"]
    _, down, _ = curves["down"]
    drop, rise = int(np.argmin(np.diff(up))), int(np.argmin(np.diff(down)))
    drop_hz, rise_hz = 0.5 * (values[drop] + values[drop + 1]), 0.5 * (values[rise] + values[rise + 1])
    assert drop_hz == pytest.approx(high, abs=STEP + 1e-9)
    assert rise_hz == pytest.approx(low, abs=STEP + 1e-9)
    inside = (values > rise_hz) & (values < drop_hz)
    assert inside.sum() >= 2 and np.all(up[inside] > 2 * down[inside])


def test_up_and_down_coincide_outside_the_band(curves):
    # Reference: a single stable branch outside the harmonic-balance band (eq. II.104), so
    # continuation up and down must give the same steady state there. Tolerance: 2 % (the
    # sweep's 1 % steadiness criterion on each curve), away from the band by one step.
    values, up, rows_up = curves["up"]
    _, down, rows_down = curves["down"]
    outside = (values < 54.0) | (values > 57.0)
    assert outside.sum() >= 10
    assert up[outside] == pytest.approx(down[outside], rel=0.02)
    assert all(r["steady_state"] for r in rows_up + rows_down)
