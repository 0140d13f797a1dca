"""The linear oscillator under the half-wave pull of a magnet fed through a diode (seed 000 Part II
section 14, eq. II.103, Fig. II.31), and the harmonic balance of its hardening form (eq. II.104):
closed forms from the force's shape and linear mechanics, nothing stepped.

The oscillator is a dict of SI numbers, as vibro.experiments.rectified_resonances.oscillator reads
them from a scene: ``m_kg``, ``k_n_m``, ``c_n_s_m``, ``k3_n_m3`` and the pull's peak ``f0_peak_n``.
"""

from __future__ import annotations

import math

import numpy as np


def halfwave_coefficients(n_max: int = 12) -> np.ndarray:
    """Complex Fourier coefficients C_n / F0, n = 0..n_max, of F(t) = F0 sin^2(theta) on
    0 <= theta <= pi, 0 on pi..2 pi: F = Re sum C_n e^{i n theta} (C_0 the mean 1/4).
    C_2 = -1/4, C_n = 0 for even n >= 4, and for odd n C_n = -i b_n with
    b_n = (1/n - (1/(n+2) + 1/(n-2)) / 2) / pi (b_1 = 4/(3 pi), b_3 = -4/(15 pi), b_5 = -4/(105 pi))."""
    c = np.zeros(n_max + 1, dtype=complex)
    c[0] = 0.25
    if n_max >= 2:
        c[2] = -0.25
    for n in range(1, n_max + 1, 2):
        c[n] = -1j * (1.0 / n - 0.5 * (1.0 / (n + 2) + 1.0 / (n - 2))) / math.pi
    return c


def receptance(f_hz: np.ndarray | float, m: float, k: float, c: float) -> np.ndarray:
    """Linear receptance x / F [m/N] of the mass on its spring and damper."""
    w = 2 * math.pi * np.asarray(f_hz, dtype=float)
    return 1.0 / (k - m * w * w + 1j * c * w)


def linear_p2p(f_supply_hz: np.ndarray, osc: dict, n_max: int = 12) -> np.ndarray:
    """Double amplitude [m] of the linear oscillator under the half-wave pull at each supply
    frequency: sum over n of C_n F0 H(n f) e^{i n theta}, peak to peak over a period."""
    coeffs = halfwave_coefficients(n_max) * osc["f0_peak_n"]
    theta = np.linspace(0.0, 2 * math.pi, 720, endpoint=False)
    out = []
    for f in np.atleast_1d(f_supply_hz):
        x = sum(np.real(coeffs[n] * receptance(n * f, osc["m_kg"], osc["k_n_m"], osc["c_n_s_m"])
                        * np.exp(1j * n * theta)) for n in range(1, n_max + 1))
        out.append(float(np.ptp(x)))
    return np.array(out)


def harmonic_balance_band(osc: dict, force_n: float, lo_hz: float, hi_hz: float) -> tuple[float, float] | None:
    """Edges [Hz] of the band with three harmonic-balance amplitudes of the Duffing oscillator
    m x'' + c x' + k x + k3 x^3 = F cos w t (eq. II.104), None if there is none."""
    m, k, c, k3 = osc["m_kg"], osc["k_n_m"], osc["c_n_s_m"], osc["k3_n_m3"]
    inside = []
    for hz in np.arange(lo_hz, hi_hz, 0.01):
        w = 2 * math.pi * hz
        a, b = 0.75 * k3 / m, k / m - w * w
        roots = np.roots([a * a, 2 * a * b, b * b + (c / m * w) ** 2, -(force_n / m) ** 2])
        if sum(1 for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0) == 3:
            inside.append(hz)
    return (min(inside), max(inside)) if inside else None
