"""Figures over whole vibration periods: steady-state detection, spectra, phase.

Steady state is detected, not assumed: the record is cut into windows of whole
periods and the run is steady from the first window after which every window's
peak-to-peak, and its mean (no slow drift), stay within ``tol`` of the last window's
peak-to-peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vibro.core.harmonics import fit_harmonic, harmonic  # noqa: F401  (periodic.harmonic, periodic.fit_harmonic)

#: The steady figures are taken over the steady part's last whole windows within this span [s]:
#: a run's figures then do not depend on its length (the first windows the detector admits may
#: still hold up to its tolerance of the start-up), and a long run's summary is bounded.
SUMMARY_WINDOW_S = 5.0

#: The steady-state tolerance of a machine driven by unbalanced vibrators carrying a bulk load: the particles' impacts and their
#: redistribution move the body's mean position from window to window by up to 2 % of its
#: swing in steady operation (measured on scenes/inertial_conveyor_loaded.xml, 0.2 s windows:
#: peak-to-peak within 0.5 %, means within 2.1 %), where an unloaded machine's stay within 1 %.
LOADED_TOL = 0.03


@dataclass(frozen=True)
class Steady:
    """Where the steady part of a record starts and how it was found."""

    start: int            # first sample of the steady segment
    stop: int             # one past the last sample (a whole number of windows)
    window: int           # samples per window
    steady: bool          # True when at least `min_windows` windows agree
    spread: float         # max relative deviation of window peak-to-peak in the segment [-]

    @property
    def slice(self) -> slice:
        return slice(self.start, self.stop)

    def last(self, samples: int) -> slice:
        """The steady segment's last whole windows within ``samples`` (all of it when shorter)."""
        windows = max(1, samples // self.window)
        return slice(max(self.start, self.stop - windows * self.window), self.stop)


def window_p2p(x: np.ndarray, window: int) -> np.ndarray:
    """Peak-to-peak of ``x`` over consecutive windows of ``window`` samples."""
    count = len(x) // window
    blocks = x[len(x) - count * window:].reshape(count, window)
    return blocks.max(axis=1) - blocks.min(axis=1)


def window_mean(x: np.ndarray, window: int) -> np.ndarray:
    """Mean of ``x`` over consecutive windows of ``window`` samples (aligned to the end)."""
    count = len(x) // window
    return x[len(x) - count * window:].reshape(count, window).mean(axis=1)


def detect_steady(x: np.ndarray, window: int, tol: float = 0.01, min_windows: int = 5) -> Steady:
    """Find the steady segment of ``x`` (aligned to the end of the record).

    window: samples per window, a whole number of periods of the motion [-].
    tol: allowed relative deviation of a window's peak-to-peak from the last window's [-].
    """
    count = len(x) // window
    stop = len(x)
    if count < 2:
        return Steady(0, stop, max(window, 1), False, float("nan"))
    p2p = window_p2p(x, window)
    means = window_mean(x, window)
    last = p2p[-1]
    scale = max(last, 1e-300)
    # a window is off when its peak-to-peak or its mean (a slow drift) differs from the last one's
    off = np.flatnonzero((np.abs(p2p - last) > tol * scale) | (np.abs(means - means[-1]) > tol * scale))
    first = int(off[-1]) + 1 if off.size else 0
    first = min(first, count - 1)
    start = stop - (count - first) * window
    segment = p2p[first:]
    spread = float(np.max(np.abs(segment - last)) / scale)
    return Steady(start, stop, window, bool(count - first >= min_windows and last > 0), spread)


def steady_all(signals: list[np.ndarray], window: int, tol: float = 0.01) -> Steady:
    """Steady when every signal is: from the latest of their starts; the largest spread."""
    each = [detect_steady(x, window, tol) for x in signals]
    return Steady(max(s.start for s in each), each[0].stop, window, all(s.steady for s in each),
                  max(s.spread for s in each))


def spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided complex amplitude spectrum: x(t) ~ sum |X_k| cos(2 pi f_k t + arg X_k)."""
    n = len(x)
    coeffs = np.fft.rfft(x - x.mean()) * (2.0 / n)
    return np.fft.rfftfreq(n, dt), coeffs


def dominant(freqs: np.ndarray, coeffs: np.ndarray) -> int:
    """Index of the strongest non-zero frequency bin."""
    mags = np.abs(coeffs)
    mags[0] = 0.0
    return int(np.argmax(mags))


def refine_frequency(freqs: np.ndarray, coeffs: np.ndarray, k: int) -> float:
    """Peak frequency by a parabola through the log magnitudes around bin ``k`` [Hz]."""
    if k <= 0 or k >= len(coeffs) - 1:
        return float(freqs[k])
    a, b, c = np.log(np.abs(coeffs[k - 1: k + 2]) + 1e-300)
    denom = a - 2 * b + c
    shift = 0.5 * (a - c) / denom if denom != 0 else 0.0
    return float(freqs[k] + np.clip(shift, -0.5, 0.5) * (freqs[1] - freqs[0]))


def lag_deg(cause: complex, effect: complex) -> float:
    """Phase by which ``effect`` lags ``cause``, wrapped to (-180, 180] [deg]."""
    wrapped = float((np.degrees(np.angle(cause) - np.angle(effect)) + 180.0) % 360.0 - 180.0)
    return 180.0 if wrapped == -180.0 else wrapped


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def free_decay(x: np.ndarray, dt: float, cycles: int = 10, floor: float = 0.05) -> dict | None:
    """Damping from a free decay (seed 000 eq. II.23; seed 001 eq. 35): peaks of x about its final
    value over up to ``cycles`` periods, stopping where they fall below ``floor`` of the first.

    Returns the logarithmic decrement delta = ln(A_s / A_s+n) / n, the damping ratio
    delta / sqrt(4 pi^2 + delta^2), the energy absorption coefficient psi = 2 delta of small damping
    (seed 000 eq. II.23 is its per-period form 2 (A_s - A_s+1) / A_s) and the frequency [Hz].
    """
    y = x - x[-max(1, len(x) // 10):].mean()
    peaks = [i for i in range(1, len(y) - 1) if y[i - 1] < y[i] >= y[i + 1] and y[i] > 0]
    if len(peaks) < 2:
        return None
    first = y[peaks[0]]
    used = [i for i in peaks[: cycles + 1] if y[i] >= floor * first]
    n = len(used) - 1
    if n < 1:
        return None
    ratio = y[used[0]] / y[used[-1]]
    delta = math.log(ratio) / n
    return {"logarithmic_decrement": delta,
            "damping_ratio": delta / math.sqrt(4 * math.pi**2 + delta**2),
            "psi": 2.0 * delta,
            "frequency_hz": n / ((used[-1] - used[0]) * dt),
            "cycles": n}


