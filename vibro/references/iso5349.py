"""Hand-transmitted vibration: the W_h frequency weighting and the daily exposure A(8).

W_h (ISO 5349-1:2001 Annex A; parameters as ISO 8041:2005 Table 3 gives them exactly):

    band limiting   H_b(s) = s^2 / (s^2 + w1 s / Q1 + w1^2) * w2^2 / (s^2 + w2 s / Q2 + w2^2)
    a-v transition  H_t(s) = (1 + s / w3) / (1 + s / (Q4 w4) + (s / w4)^2)
    W_h(f) = K H_b H_t,  s = i 2 pi f,

f1 = 10^0.8 Hz, f2 = 10^3.1 Hz, Q1 = Q2 = 1/sqrt(2), f3 = f4 = 100/(2 pi) Hz, Q4 = 0.64, K = 1.
The weighted RMS acceleration a_hw is taken in the frequency domain: the signal's spectrum times
|W_h| at each bin, Parseval (exact for the analogue weighting, no bilinear warping). Then

    a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2)     (vibration total value, ISO 5349-1)
    A(8) = a_hv sqrt(T / T0),  T0 = 8 h          (daily vibration exposure, ISO 5349-1)

against the EU Directive 2002/44/EC Art. 3 values for hand-arm vibration: exposure action value
2.5 m/s^2 and exposure limit value 5 m/s^2, both as A(8).
"""

from __future__ import annotations

import math

import numpy as np

F1_HZ = 10.0 ** 0.8            # band-limiting high pass [Hz]
F2_HZ = 10.0 ** 3.1            # band-limiting low pass [Hz]
Q_BAND = 1.0 / math.sqrt(2.0)
F3_HZ = F4_HZ = 100.0 / (2.0 * math.pi)   # acceleration-velocity transition [Hz]
Q4 = 0.64
GAIN = 1.0
REFERENCE_HOURS = 8.0          # T0 [h]
EU_ACTION_M_S2 = 2.5           # 2002/44/EC Art. 3(1)(b), A(8) [m/s^2]
EU_LIMIT_M_S2 = 5.0            # 2002/44/EC Art. 3(1)(a), A(8) [m/s^2]


def weighting(frequency_hz) -> np.ndarray:
    """Complex W_h(f), band limiting included [-]."""
    f = np.asarray(frequency_hz, dtype=float)
    s = 2j * math.pi * f
    w1, w2, w3, w4 = (2.0 * math.pi * x for x in (F1_HZ, F2_HZ, F3_HZ, F4_HZ))
    with np.errstate(divide="ignore", invalid="ignore"):
        high = s * s / (s * s + w1 * s / Q_BAND + w1 * w1)
        low = w2 * w2 / (s * s + w2 * s / Q_BAND + w2 * w2)
        transition = (1.0 + s / w3) / (1.0 + s / (Q4 * w4) + (s / w4) ** 2)
    return GAIN * high * low * transition


def weighted_rms(acceleration: np.ndarray, dt: float) -> float:
    """a_hw: RMS of the W_h-weighted acceleration of a signal sampled every dt [m/s^2].

    The signal's mean (0 Hz) is removed by the weighting itself (W_h(0) = 0)."""
    a = np.asarray(acceleration, dtype=float)
    n = len(a)
    if n < 2:
        raise ValueError("weighted_rms needs at least two samples")
    spectrum = np.fft.rfft(a)
    gain = np.abs(weighting(np.fft.rfftfreq(n, dt)))
    power = np.abs(spectrum * gain) ** 2
    power[1:] *= 2.0                        # one-sided spectrum: every bin but 0 and Nyquist twice
    if n % 2 == 0:
        power[-1] /= 2.0
    return float(math.sqrt(power.sum()) / n)


def total_value(a_hwx: float, a_hwy: float, a_hwz: float) -> float:
    """a_hv, the root sum of squares of the three weighted axes [m/s^2]."""
    return float(math.sqrt(a_hwx * a_hwx + a_hwy * a_hwy + a_hwz * a_hwz))


def daily_exposure(a_hv: float, hours: float) -> float:
    """A(8) for an exposure of ``hours`` per day at a_hv [m/s^2]."""
    if hours < 0:
        raise ValueError(f"exposure time {hours} h must be >= 0")
    return float(a_hv * math.sqrt(hours / REFERENCE_HOURS))


def assessment(a8: float) -> str:
    """Where A(8) stands against the EU action and limit values."""
    if a8 > EU_LIMIT_M_S2:
        return "above the exposure limit value (5 m/s^2)"
    if a8 > EU_ACTION_M_S2:
        return "above the exposure action value (2.5 m/s^2)"
    return "below the exposure action value (2.5 m/s^2)"


def hours_to_reach(a_hv: float, a8: float) -> float:
    """Daily exposure time [h] at which A(8) reaches ``a8`` (inf for a_hv = 0)."""
    return math.inf if a_hv <= 0 else float(REFERENCE_HOURS * (a8 / a_hv) ** 2)
