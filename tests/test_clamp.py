"""The purely frictional clamp of a torsion bar (seed 000 Part II §11, eq. II.70-II.74, vibro.references.clamp)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from vibro.references import clamp

# Fig. II.11 / II.13 of the seed: G I_k = 33e3 N m^2, q = 1e4 N, M_k = 3.7e2 N m; a 60 mm clamp
# (the slip reaches M_k / q = 37 mm into it).
Q, GIP, M = 1e4, 33e3, 370.0


@functools.lru_cache(maxsize=None)
def loop():
    return clamp.clamp_loop(clamp.clamp_model(Q, GIP, 0.06, segments=120), M, cycles=2, period_s=2.0)


def test_the_books_loop_area_is_the_segmented_clamps():
    # Reference: II.73, S_k M_k = 2 M_k^3 / (3 q G I_p) = 0.1023 J a cycle, against the loop of the
    # MuJoCo clamp (120 segments with dry friction q dx joined by G I_p / dx; II.70 discretised)
    # within 3 % (seen +1.2 %, the segments' O(dx / a) error).
    torque, twist = loop()
    assert clamp.loop_area(M, Q, GIP) == pytest.approx(0.10233, rel=1e-4)
    assert clamp.loop_energy(torque, twist) == pytest.approx(clamp.loop_area(M, Q, GIP), rel=0.03)


def test_the_books_branches_are_the_segmented_clamps():
    # Reference: II.72, phi_k2 (unloading from +M_k) and phi_k3 (reloading from -M_k, r = -1), at
    # alpha = -0.5, 0, 0.5 and the peak phi_k1(1) = M_k^2 / (2 q G I_p): the MuJoCo clamp's twist
    # within 2 % of the peak twist (seen 1 %).
    torque, twist = loop()
    alpha = torque / M
    falling = np.gradient(torque) < 0
    peak = float(clamp.loading_twist(1.0, M, Q, GIP))
    assert twist.max() == pytest.approx(peak, rel=0.02)
    for a in (-0.5, 0.0, 0.5):
        down = np.flatnonzero(falling)[np.argmin(np.abs(alpha[falling] - a))]
        up = np.flatnonzero(~falling)[np.argmin(np.abs(alpha[~falling] - a))]
        assert twist[down] == pytest.approx(float(clamp.unloading_twist(alpha[down], M, Q, GIP)), abs=0.02 * peak)
        assert twist[up] == pytest.approx(float(clamp.reloading_twist(alpha[up], M, Q, GIP)), abs=0.02 * peak)


def test_the_branches_close_and_psi_behaves_as_fig_II16():
    # Reference: II.72 itself: unloading meets reloading at +-M_k (the loop closes) and the
    # loading curve from rest at +M_k; II.74 is half of II.73 (a Masing loop on a parabolic
    # skeleton dissipates twice the energy the skeleton stores); psi of II.53 rises with the
    # amplitude M_k and falls as the clamping q grows (Fig. II.16's trends).
    assert clamp.unloading_twist(1.0, M, Q, GIP) == pytest.approx(clamp.loading_twist(1.0, M, Q, GIP), rel=1e-12)
    assert clamp.reloading_twist(1.0, M, Q, GIP) == pytest.approx(clamp.unloading_twist(1.0, M, Q, GIP), rel=1e-12)
    assert clamp.reloading_twist(-1.0, M, Q, GIP) == pytest.approx(-clamp.loading_twist(1.0, M, Q, GIP), rel=1e-12)
    assert clamp.loop_area(M, Q, GIP) == pytest.approx(2 * clamp.clamped_energy(M, Q, GIP), rel=1e-12)
    psi = [clamp.damping_coefficient(m, Q, GIP, 0.2) for m in (100.0, 200.0, 370.0)]
    assert psi[0] < psi[1] < psi[2]
    assert clamp.damping_coefficient(M, 2 * Q, GIP, 0.2) < clamp.damping_coefficient(M, Q, GIP, 0.2)
