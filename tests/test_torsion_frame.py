"""The torsional elastic frame's design relations (seed 000 Part II, vibro.references.torsion_frame_design)."""

from __future__ import annotations

import json
import math

import pytest

from vibro.references import torsion_frame_design as tf
from vibro.ui.cli import main


def frame(**changes) -> tf.TorsionFrame:
    base = dict(frame_length_m=0.1, lever_arm_m=0.16, bar_diameter_m=0.016, lever_width_m=0.04, lever_height_m=0.02)
    base.update(changes)
    return tf.round_bar(**base)


def test_redesign_for_the_25_hz_mode_gives_the_books_proportions():
    # Reference: seed 000 Part II §5 after II.22: "we obtain d_o = 1.5 d; l_o = 1.74 l; r_o = i l_o"
    # and, with L / L_o = 1 instead of II.22, "do = 2d; r_o = 4r". Tolerance: the book's rounding
    # (1.5 is 1.516 to two figures; 1.74 to 0.005).
    ratio = tf.redesign_for_half_frequency("ratio")
    assert ratio["bar_diameter"] == pytest.approx(1.5, abs=0.05)
    assert ratio["bar_length"] == pytest.approx(1.74, abs=0.005)
    assert ratio["lever_arm"] == ratio["bar_length"]          # r_o / l_o = r / l
    length = tf.redesign_for_half_frequency("length")
    assert (length["bar_diameter"], length["bar_length"], length["lever_arm"]) == (2.0, 1.0, 4.0)
    # the conditions behind them: per frame the same k_t ~ d^4/(r^2 l), and the same stress at
    # twice the amplitude, tau ~ k_t lambda r / d^3 (exact, 1e-12)
    for s in (ratio, length):
        stiffness = s["bar_diameter"] ** 4 / (s["lever_arm"] ** 2 * s["bar_length"])
        assert stiffness == pytest.approx(1.0, rel=1e-12)
        assert 2.0 * s["lever_arm"] / s["bar_diameter"] ** 3 * stiffness == pytest.approx(1.0, rel=1e-12)


def test_stiffness_reduces_to_two_torsion_bars_sharing_the_moment():
    # Reference: elementary torsion, twist = T l / (G J): with bending of the bars and the lever and
    # the lever's torsion made negligible (moduli and lever section x 1e6), each bar carries
    # T = K1 P r = P r / 2 and k_t = G I_k / (K1 r^2 l). Tolerance 1e-5.
    stiff = tf.TorsionFrame(0.1, 0.16, 1e6 * math.pi * 0.016 ** 4 / 64, math.pi * 0.016 ** 4 / 32, 1.0, 1.0)
    expected = stiff.shear_modulus_pa * stiff.bar_torsion_m4 / (0.5 * 0.16 ** 2 * 0.1)
    assert tf.stiffness(stiff) == pytest.approx(expected, rel=1e-5)
    # the real frame is softer by (1 + z1 + z2 + z3) (II.6)
    real = frame()
    z = sum(tf.z_coefficients(real))
    assert tf.stiffness(real) == pytest.approx(real.shear_modulus_pa * real.bar_torsion_m4
                                               / (0.5 * 0.16 ** 2 * 0.1 * (1 + z)), rel=1e-12)


def test_k2_spans_the_books_range():
    # Reference: seed 000 Part II after II.7: "with an increase in the displacement ... K2 varies in
    # the range of 0.5 - 0.95" (as the lever's torsional rigidity goes down with slip); II.4 gives
    # K2 -> 1 for a torsionally soft lever (m -> 0) and 0.5 for a rigid one.
    soft = tf.moment_coefficients(tf.TorsionFrame(0.1, 0.16, 1e-9, 2e-9, 1e-8, 1e-14))[1]
    rigid = tf.moment_coefficients(tf.TorsionFrame(0.1, 0.16, 1e-9, 2e-9, 1e-8, 1e-4))[1]
    assert 0.95 < soft <= 1.0 and 0.5 <= rigid < 0.5001


def test_lateral_force_small_angle_form():
    # Reference: II.9 and its series 1/cos(phi) - 1 = phi^2/2 + 5 phi^4/24 + ...: II.10 at the
    # book's example phi = 0.002 rad (1 kW exciter, lambda = 5e-4 m) differs by 5 phi^2 / 12 (1e-12).
    f = frame()
    exact, small = tf.lateral_force(f, 0.002), tf.lateral_force(f, 0.002, small_angle=True)
    assert exact / small - 1.0 == pytest.approx(5.0 * 0.002 ** 2 / 12.0, rel=1e-3)


def test_rectangle_torsion_constant():
    # Reference: Timoshenko & Goodier, Theory of Elasticity, §109, table: J = k1 b t^3 with
    # k1 = 0.141 (b/t = 1), 0.229 (2), 0.312 (10), 1/3 (infinity). Tolerance: the table's 3 figures.
    for ratio, k1 in ((1, 0.141), (2, 0.229), (10, 0.312), (1000, 1 / 3)):
        assert tf.rectangle_torsion_constant(ratio * 0.01, 0.01) / (ratio * 0.01 * 0.01 ** 3) == pytest.approx(k1, abs=6e-4)


def test_stresses_and_safety_factors():
    # Reference: II.18-II.19: sigma_eq = sqrt(4 tau^2 + sigma^2), n = n_t n_s / sqrt(n_t^2 + n_s^2).
    tau, sigma, eq = tf.stresses(30.0, 40.0, 1e-6, 1e-6)
    assert (tau, sigma, eq) == pytest.approx((30e6, 40e6, math.sqrt(4 * 900 + 1600) * 1e6), rel=1e-12)
    n_t, n_s, n = tf.safety_factors(tau, sigma, 90e6, 160e6)
    assert (n_t, n_s, n) == pytest.approx((3.0, 4.0, 2.4), rel=1e-12)
    m_k, m_u = tf.moments(frame(), 100.0)
    assert m_k == pytest.approx(0.5 * 100.0 * 0.16, rel=1e-12)


def test_design_diameter_gives_the_required_frequency(tmp_path):
    # Reference: II.14-II.17 closed by iteration: the frame returned carries 50 kg on 8 frames at
    # exactly the frequency asked for (1e-9); the CLI prints and writes the same.
    designed = tf.bar_diameter_for(frame(), 8, 50.0, 25.0)
    assert tf.natural_frequency_hz(designed, 8, 50.0) == pytest.approx(25.0, rel=1e-9)
    out = tmp_path / "frame.json"
    assert main(["frame", "--bar-length", "0.1", "--lever-arm", "0.16", "--bar-diameter", "0.016",
                 "--lever-width", "0.04", "--lever-height", "0.02", "--reduced-mass", "50", "--frequency", "25",
                 "--json", str(out)]) == 0
    figures = json.loads(out.read_text())
    d = (designed.bar_torsion_m4 * 32.0 / math.pi) ** 0.25
    assert figures["bar_diameter_for_frequency_m"] == pytest.approx(d, rel=1e-12)
    with pytest.raises(SystemExit) as refused:   # argparse: the option, the value, what is accepted
        main(["frame", "--bar-length", "-1", "--lever-arm", "0.16", "--bar-diameter", "0.016",
              "--lever-width", "0.04", "--lever-height", "0.02"])
    assert refused.value.code == 2
