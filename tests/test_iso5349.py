"""Hand-transmitted vibration evaluation: the W_h weighting, a_hv and A(8) (vibro.references.iso5349)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibro.references import iso5349

# ISO 5349-1:2001 Table A.2, weighting factors W_hi of the one-third-octave bands 6.3-1250 Hz
# (the standard's table as it is commonly reproduced; the standard itself was not at hand).
TABLE_A2 = {6.3: 0.727, 8: 0.873, 10: 0.951, 12.5: 0.958, 16: 0.896, 20: 0.782, 25: 0.647, 31.5: 0.519,
            40: 0.411, 50: 0.324, 63: 0.256, 80: 0.202, 100: 0.160, 125: 0.127, 160: 0.101, 200: 0.0799,
            250: 0.0634, 315: 0.0503, 400: 0.0398, 500: 0.0314, 630: 0.0245, 800: 0.0186, 1000: 0.0135,
            1250: 0.00894}


def test_weighting_matches_the_tabulated_factors():
    # Reference: Table A.2 above, at the exact band frequencies 10^(n/10) Hz, n = 8..31. Tolerance:
    # the table's rounding (half a unit of its last digit, <= 0.6 % relative); ISO 8041's
    # instrument tolerances are far wider (about +-1 dB).
    exact = 10.0 ** (np.arange(8, 32) / 10.0)
    ours = np.abs(iso5349.weighting(exact))
    table = np.array(list(TABLE_A2.values()))
    assert len(table) == len(exact)
    assert np.max(np.abs(ours / table - 1.0)) < 0.006
    # far outside the band the weighting vanishes (band limiting): 0 at 0 Hz, < 1e-3 at 10 kHz
    assert abs(iso5349.weighting(0.0)) == 0.0 and abs(iso5349.weighting(1e4)) < 1e-3


def test_weighted_rms_of_a_sine_and_of_a_mix():
    # Reference: for a = A sin(2 pi f t) over whole periods, a_hw = |W_h(f)| A / sqrt(2); for a
    # sum of sines at different frequencies the squares add. 1e-9 relative (exact transform).
    dt = 1e-4
    t = np.arange(200000) * dt                       # 20 s: whole periods of both tones
    a = 3.0 * np.sin(2 * math.pi * 80.0 * t) + 1.5 * np.cos(2 * math.pi * 23.3 * t) + 4.0   # offset: weighted out
    expected = math.hypot(3.0 * abs(iso5349.weighting(80.0)), 1.5 * abs(iso5349.weighting(23.3))) / math.sqrt(2.0)
    assert iso5349.weighted_rms(a, dt) == pytest.approx(expected, rel=1e-9)


def test_total_value_and_daily_exposure():
    # Reference: ISO 5349-1: a_hv = sqrt(a_hwx^2 + a_hwy^2 + a_hwz^2), A(8) = a_hv sqrt(T / 8 h);
    # 2002/44/EC Art. 3: action value 2.5 m/s^2, limit value 5 m/s^2 (A(8)).
    a_hv = iso5349.total_value(3.0, 4.0, 12.0)
    assert a_hv == pytest.approx(13.0, rel=1e-15)
    assert iso5349.daily_exposure(a_hv, 2.0) == pytest.approx(6.5, rel=1e-15)
    assert iso5349.daily_exposure(5.0, 8.0) == pytest.approx(5.0, rel=1e-15)
    assert iso5349.hours_to_reach(5.0, 2.5) == pytest.approx(2.0, rel=1e-15)
    assert "limit" in iso5349.assessment(5.01) and "action" in iso5349.assessment(2.6)
    assert iso5349.assessment(2.4).startswith("below")
    with pytest.raises(ValueError):
        iso5349.daily_exposure(1.0, -1.0)
