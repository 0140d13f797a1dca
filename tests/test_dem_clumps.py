"""Clumps of spheres in the native engine: their mass properties, their rotation, a flat grain's
restitution, a grain that cannot turn against the material-point theory, and a bed of them on
the trough."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vibro.core.scene import load
from vibro.experiments.flat_grain import engine_scene, flat_drop, grain_on_trough, point_on_trough
from vibro.experiments.run import simulate
from vibro.plugins.load import dem

from conftest import ROOT

SPHERE = 4.0 / 3.0 * math.pi
#: a flat grain: four overlapping spheres in a square (it cannot roll, and lies on four points)
TABLET = np.array([[sx * 0.5, sy * 0.5, 0.0, 0.6] for sx in (-1, 1) for sy in (-1, 1)])
#: a flat grain of 7 spheres: one at the centre, six on a ring of radius r
HEXAGON = np.array([[0.0, 0.0, 0.0, 0.6]] + [[math.cos(a), math.sin(a), 0.0, 0.6] for a in np.arange(6) * math.pi / 3])


def test_union_of_spheres_has_the_closed_form_mass_and_inertia():
    # reference: a solid sphere (V = 4/3 pi r^3, I = 2/5 m r^2) and two disjoint ones 4 r
    # apart (parallel axes: I = 2 (2/5 m r^2 + m (2 r)^2) across); grid integration, 0.5 %
    volume, centre, inertia = dem.union_properties(np.array([[0.0, 0.0, 0.0, 1.0]]))
    assert volume == pytest.approx(SPHERE, rel=0.005)
    assert np.allclose(centre, 0.0, atol=1e-9)
    assert np.diag(inertia) == pytest.approx([0.4 * SPHERE] * 3, rel=0.005)
    volume, _, inertia = dem.union_properties(np.array([[-2.0, 0.0, 0.0, 1.0], [2.0, 0.0, 0.0, 1.0]]))
    assert volume == pytest.approx(2 * SPHERE, rel=0.005)
    assert np.diag(inertia) == pytest.approx([0.8 * SPHERE, 2 * (0.4 + 4) * SPHERE, 2 * (0.4 + 4) * SPHERE], rel=0.005)


def test_a_tumbling_dumbbell_keeps_its_angular_momentum_and_energy():
    # reference: Euler's equations of a free rigid body conserve the angular momentum (world
    # frame) and the kinetic energy; the dumbbell's inertia is far from isotropic, so its spin
    # axis wanders. 1e-3 over 0.2 s at 10 us steps.
    members = np.array([[-0.6, 0.0, 0.0, 0.7], [0.6, 0.0, 0.0, 0.7]])
    model, data, bed, _ = engine_scene(members, gravity="0 0 0", walls='<geom type="plane" size="1 1 1" pos="0 0 -1"/>',
                                       timestep=1e-5)
    inertia = np.array([float(v) for v in dem.config(model, 0)["clump_inertia"].split()]) * 2500 * 0.005**5
    bed.omega[0] = [40.0, 25.0, -10.0]

    def momentum_energy():
        rotation = np.empty(9)
        mujoco.mju_quat2Mat(rotation, bed.quat[0])
        rotation = rotation.reshape(3, 3)
        body = rotation.T @ bed.omega[0]
        return rotation @ (inertia * body), 0.5 * float(body @ (inertia * body))

    momentum, energy = momentum_energy()
    start = bed.quat[0].copy()
    mujoco.mj_step(model, data, nstep=20000)
    later_momentum, later_energy = momentum_energy()
    assert np.abs(bed.quat[0] - start).max() > 0.5                     # it turned a lot
    assert np.linalg.norm(later_momentum - momentum) < 1e-3 * np.linalg.norm(momentum)
    assert later_energy == pytest.approx(energy, rel=1e-3)


@pytest.mark.parametrize("members, e", [(TABLET, 0.5), (TABLET, 0.3), (HEXAGON, 0.5)])
def test_a_grain_landing_flat_rebounds_as_one_contact_with_sqrt_n_times_the_damping(members, e):
    # reference: each of the n spheres' contacts takes the grain's mass for m* (as LIGGGHTS's fix
    # multisphere), so n at once are one contact of mass m/n with sqrt(n) times the damping:
    # beta_n = sqrt(n) beta(e), e_n = exp(pi beta_n / sqrt(1 - beta_n^2))
    # (dem.flat_landing_restitution: 0.223 for the tablet at e = 0.5; LIGGGHTS 3.8 rebounds at
    # 0.2226, bench/peers/flat_grain_peer.py). 1 % (one sphere's own rebound is 0.4 % off this mapping).
    expected = dem.flat_landing_restitution(e, len(members))
    assert expected < 0.8 * e
    assert flat_drop(members, e) == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize("members, e", [(TABLET, 0.1), (TABLET, 0.5), (HEXAGON, 0.5)])
def test_a_grain_whose_normal_force_cannot_pull_rebounds_as_its_equation_of_motion_says(members, e):
    # reference: with limit_force=on the n contacts at once are still one contact of sqrt(n)
    # times the damping, which lets go where its force would pull: dem.hertz_rebound
    # (0.1075 for the tablet at e = 0.1, where it does not rebound without the limit). LIGGGHTS
    # 3.8 with limitForce on: 0.1069, 0.3410, 0.2619 (bench/peers/flat_grain_peer.py). 1 %.
    expected = dem.flat_landing_restitution(e, len(members), limit_force=True)
    assert expected > dem.flat_landing_restitution(e, len(members)) + 0.1
    assert flat_drop(members, e, limit_force="on") == pytest.approx(expected, rel=0.01)


def test_a_grain_whose_normal_force_cannot_pull_moves_as_in_liggghts():
    # reference: LIGGGHTS 3.8, the same locked tablet (contacts' e = 0.1) at Gamma 2 with
    # limitForce on and its Coulomb cap (tangential_cap=spring): 82.14 mm/s
    # (bench/peers/flat_grain_peer.py; 77.47 with limitForce off, where vibro gives 77.47). 0.5 %.
    ours, _ = grain_on_trough(TABLET, 2.0, 0.1, rotation="locked", limit_force="on", tangential_cap="spring")
    assert 1e3 * ours == pytest.approx(82.14, rel=0.005)


@pytest.mark.parametrize("gamma", [0.5, 0.8, 1.2, 2.0, 3.0])
def test_a_grain_that_cannot_turn_follows_the_material_point_theory(gamma):
    # reference: vibro.references.point_theory.simulate_point (mu = 0.5, beta = 30 deg, f = 50 Hz,
    # Coulomb impulse at landing) with the grain's own restitution 0.1: the tablet lands on its
    # 4 spheres at once, so its contacts get e = dem.restitution_for_flat_landing(0.1, 4) = 0.378.
    # The theory's point neither rolls nor tips: rotation=locked (LIGGGHTS's tflag off off off:
    # LIGGGHTS 3.8 gives the same grain 77.47 mm/s at Gamma 2 against our 77.47 with its
    # Coulomb cap, bench/peers/flat_grain_peer.py). E = 1e9 Pa, where the flights no longer start
    # and end in the contact springs (near lift-off the gap is -15 % at 1e7 Pa). 5 % (the issue's).
    e = dem.restitution_for_flat_landing(0.1, len(TABLET))
    ours, tilts = grain_on_trough(TABLET, gamma, e, rotation="locked")
    assert max(tilts) == 0.0
    assert ours == pytest.approx(point_on_trough(gamma, 0.1), rel=0.05)


def test_a_bed_of_clumps_runs_on_the_engine(tmp_path, monkeypatch):
    monkeypatch.setenv("VIBRO_CACHE", str(tmp_path))
    scene = load(ROOT / "scenes" / "trough_dem.xml", ["load.shape=clump", "sim.timestep_s=5e-5", "load.count=120",
                                                      "load.fill_length_m=0.06", "trough.length_m=0.08",
                                                      "load.settle_s=0.2"])
    summary, _ = simulate(scene, 0.4)
    figures = summary["load"]
    assert figures["load_engine"] == "dem"
    # reference: the clump has the volume of the sphere of its radius (two overlapping spheres
    # sized so), mass = density x 4/3 pi r^3 within the grid integration's 0.5 %
    radii = scene.force("load").radii
    assert figures["load_mass_kg"] == pytest.approx(float(np.sum(2500 * SPHERE * radii**3)), rel=0.005)
    assert figures["normal_force_n"] == pytest.approx(figures["load_weight_normal_n"], rel=0.05)
    assert figures["transport_velocity_mm_s"] > 20.0
