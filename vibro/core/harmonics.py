"""The first harmonic of a sampled signal by least squares (a constant, a cosine and a sine)."""

from __future__ import annotations

import numpy as np


def fit_harmonic(alphas_deg, values) -> np.ndarray:
    """(a, b, c) of values ~ a + b cos(alpha) + c sin(alpha) by least squares."""
    alpha = np.radians(np.asarray(alphas_deg, dtype=float))
    basis = np.column_stack([np.ones_like(alpha), np.cos(alpha), np.sin(alpha)])
    return np.linalg.lstsq(basis, np.asarray(values, dtype=float), rcond=None)[0]


def harmonic(signal: np.ndarray, dt: float, frequency_hz: float, t0: float = 0.0) -> complex:
    """Complex amplitude X of the component X e^{i w t} (real part) at ``frequency_hz`` of a
    signal sampled every dt from t0 (least squares with a constant, by :func:`fit_harmonic`)."""
    t = t0 + np.arange(len(signal)) * dt
    _, b, c = fit_harmonic(360.0 * frequency_hz * t, signal)
    return complex(b, -c)
