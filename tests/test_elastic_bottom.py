"""The elastic trough bottom as a modal plate (seed 000 Part I ch. 2, plugin elastic_bottom)."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.plugins.elastic.elastic_bottom import plate_frequencies_hz
from vibro.core.modes import linearize, natural_modes
from vibro.core.harmonics import harmonic
from vibro.core.scene import load
from vibro.core.simulation import Simulation

SCENE = ROOT / "scenes" / "elastic_bottom.xml"
A, B, T, E, NU, RHO = 1.0, 0.3, 0.0017, 2.1e11, 0.3, 7850.0
ONE_GRAIN = ["load.count=1", "load.fill_length_m=0.02", "load.settle_s=0.05"]   # the bed out of the way


@functools.lru_cache(maxsize=None)
def scene(*settings):
    return load(SCENE, list(ONE_GRAIN) + list(settings))


def test_plate_frequencies_are_the_books():
    # Reference: seed 000 eq. I.48 and the simply supported plate, p_ij = pi^2 ((i/a)^2 + (j/b)^2)
    # sqrt(D / (rho t)), D = E t^3 / (12 (1 - nu^2)): the six lowest modes of the tiled bottom
    # (`vibro modes`, frame held) within 3 % (the tolerance; seen: 1e-6).
    modes, _ = natural_modes(spec=scene().spec)
    ours = sorted(m.frequency_hz for m in modes if m.frequency_hz > 1.0)[:6]
    theirs = np.sort(plate_frequencies_hz(A, B, T, E, NU, RHO, 20, 4).ravel())[:6]
    assert ours == pytest.approx(theirs, rel=0.03)
    assert theirs[0] == pytest.approx(50.6, abs=0.1)


def test_static_sag_is_navier():
    # Reference: Navier's series for a simply supported plate under its own weight q = rho t g:
    # w(x, y) = 16 q / (pi^6 D) sum_{m, n odd} sin(m pi x/a) sin(n pi y/b) / (m n ((m/a)^2 + (n/b)^2)^2).
    # The tiles' static deflection K^-1 (m_tile g), K the bottom's stiffness as MuJoCo has it
    # (vibro.core.modes.linearize), at the two middle tiles within 3 % (the modes' sampling of the load).
    s = scene()
    model = s.model
    _, stiffness, _ = linearize(model, model.qpos0.copy())
    dofs = [model.joint(f"bottom_w_{i}_{j}").dofadr[0] for i in range(20) for j in range(4)]
    tile_mass = RHO * T * (A / 20) * (B / 4)
    w = np.linalg.solve(stiffness[np.ix_(dofs, dofs)], -tile_mass * 9.81 * np.ones(len(dofs))).reshape(20, 4)
    rigidity = E * T ** 3 / (12 * (1 - NU ** 2))
    q = RHO * T * 9.81

    def navier(x, y):
        return sum(16 * q / (math.pi ** 6 * rigidity) * math.sin(m * math.pi * x / A) * math.sin(n * math.pi * y / B)
                   / (m * n * ((m / A) ** 2 + (n / B) ** 2) ** 2) for m in range(1, 80, 2) for n in range(1, 80, 2))

    for i, j in ((9, 1), (10, 2)):
        x, y = (i + 0.5) * A / 20, (j + 0.5) * B / 4
        assert -w[i, j] == pytest.approx(navier(x, y), rel=0.03)


@pytest.mark.parametrize("frequency_hz", [35.0])
def test_bottom_on_the_moving_frame_follows_modal_theory(frequency_hz):
    # Reference: linear theory of a plate on a frame with normal acceleration a_n(t) =
    # -A w^2 sin(beta) sin(w t): each mode responds as eta_k = -Gamma_k a_n / (p_k^2 - w^2 +
    # 2 i zeta p_k w), Gamma_k = sum(m phi_k) / sum(m phi_k^2) (modes above 1000 Hz at 1000 Hz,
    # as the scene caps them). The middle tile's steady amplitude with the frame at 35 Hz (first
    # mode 50.6 Hz, zeta 0.02) from time stepping (the kinematic drive's inertial force on the
    # tiles) at dt = 0.05 ms within 3 % (seen +0.8 %; +3.3 % at the scene's 0.2 ms, first order
    # in dt). In resonance (50 Hz) the lightly damped mode magnifies that error: +16 % at 0.2 ms,
    # +8.7 % at 0.05 ms, +4.5 % at 0.025 ms (docs/validation/elastic_bottoms.md); not asserted here.
    s = scene(f"drive.frequency_hz={frequency_hz}", "sim.timestep_s=0.00005")
    model = s.model
    sim = Simulation(s, frame_rate_hz=0)
    data = sim.data
    qadr = model.joint("bottom_w_9_1").qposadr[0]
    samples = []
    for _ in range(int(1.2 / model.opt.timestep)):
        mujoco.mj_step1(model, data)
        data.qfrc_applied[:] = 0.0
        for force in s.forces:
            force.apply(data)
        mujoco.mj_step2(model, data)
        samples.append((data.time, data.qpos[qadr]))
    t, w = np.array(samples).T
    part = t > 0.8
    omega = 2 * math.pi * frequency_hz
    ours = abs(harmonic(w[part], model.opt.timestep, frequency_hz))
    x = (np.arange(20) + 0.5) / 20 * A
    y = (np.arange(4) + 0.5) / 4 * B
    freqs = plate_frequencies_hz(A, B, T, E, NU, RHO, 20, 4)
    a_n = 0.0002 * omega ** 2 * math.sin(math.radians(30.0))
    response = 0j
    for i in range(20):
        for j in range(4):
            phi = np.outer(np.sin((i + 1) * math.pi * x / A), np.sin((j + 1) * math.pi * y / B))
            gamma = phi.sum() / (phi ** 2).sum()
            p = 2 * math.pi * min(freqs[i, j], 1000.0)
            response += gamma * phi[9, 1] * a_n / (p * p - omega * omega + 2j * 0.02 * p * omega)
    assert ours == pytest.approx(abs(response), rel=0.03)
