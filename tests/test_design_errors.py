"""Manufacturing errors of the exciting force (seed 000 Part I §1.4, plugin design_errors)."""

from __future__ import annotations

import functools

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "em_feeder_spatial.xml"


def force_line(settings):
    """Unit force direction at the armature and its moment about the trough's centre of mass (world)."""
    scene = load(SCENE, settings)
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(m, d)
    stator, armature = m.site("stator").id, m.site("armature").id
    direction = d.site_xmat[stator].reshape(3, 3)[:, 2].copy()
    com = d.xipos[m.body("trough").id]
    return direction, np.cross(d.site_xpos[armature] - com, direction), d.xmat[m.body("trough").id].reshape(3, 3)


def test_errors_move_the_line_of_the_force():
    # Reference: rigid-body statics and seed 000 eq. I.39-I.40 to first order: shifting the
    # application point by e adds the moment e x Q (Q along the unchanged direction); turning
    # the trough's axes by omega = (theta0, psi0, phi0) turns the force to d - omega x d in the
    # trough's frame, with moment r x Q about the centre of mass. Tolerance: 1e-9 for the
    # eccentricity (exact), 1e-4 for 0.01 rad (the first-order expansion's omega^2 / 2).
    d0, m0, rot = force_line([])
    for e in ([0.0, 0.01, 0.0], [0.0, 0.0, 0.012], [0.015, 0.0, 0.0]):
        d1, m1, _ = force_line([f"errors.ex_m={e[0]}", f"errors.ey_m={e[1]}", f"errors.ez_m={e[2]}"])
        assert np.allclose(d1, d0, atol=1e-12)
        assert np.allclose(m1 - m0, np.cross(rot @ np.array(e), d0), atol=1e-9)
    for omega in ([0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]):
        d1, _, _ = force_line([f"errors.theta0_rad={omega[0]}", f"errors.psi0_rad={omega[1]}",
                               f"errors.phi0_rad={omega[2]}"])
        expected = d0 - np.cross(rot @ np.array(omega), d0)
        assert np.allclose(d1, expected, atol=1e-4)
    # the gap stays what the scene asks for
    scene = load(SCENE, ["errors.ey_m=0.01", "errors.psi0_rad=0.05"])
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    assert data.actuator_length[scene.model.actuator("magnet").id] == pytest.approx(0.0025, abs=1e-12)


@functools.lru_cache(maxsize=None)
def run(*settings):
    return simulate(load(SCENE, list(settings)), 1.5)[0]


def test_parasitic_vibrations_grow_linearly_with_the_error():
    # Reference: seed 000 Part I §1.4 (eq. I.41, linear in the errors for small errors): without
    # errors the symmetric machine has no transverse, torsion or yaw motion (1e-9); an
    # eccentricity e_y excites them in proportion: doubling e_y doubles each (2 %), while the
    # motion along the exciter axis does not change (0.1 %).
    clean, small, large = run(), run("errors.ey_m=0.01"), run("errors.ey_m=0.02")
    for key in ("transverse_double_amplitude_mm", "torsion_amplitude_rad", "yaw_amplitude_rad"):
        assert clean[key] < 1e-9
        assert large[key] == pytest.approx(2.0 * small[key], rel=0.02)
        assert small[key] > 0.0
    assert small["trough_double_amplitude_mm"] == pytest.approx(clean["trough_double_amplitude_mm"], rel=1e-3)


def test_spring_support_errors_move_the_spring_bases_rigidly():
    # Reference: rigid-body kinematics: each base site moves to c + R (p - c) + e, c the bases'
    # centroid, R the rotation by omega = (theta0, psi0, phi0) (to first order d - omega x d),
    # e the shift (1e-9 for the shift, 1e-5 m for 0.01 rad over the 0.25 m base spread).
    def bases(settings):
        scene = load(SCENE, settings)
        data = mujoco.MjData(scene.model)
        mujoco.mj_forward(scene.model, data)
        return np.array([data.site_xpos[scene.model.site(f"spring{i}_base").id] for i in range(1, 5)])

    _, _, rot = force_line([])
    rest = bases([])
    centre = rest.mean(axis=0)
    shifted = bases(["errors.spring_ey_m=0.01"])
    assert np.allclose(shifted - rest, rot @ np.array([0.0, 0.01, 0.0]), atol=1e-9)
    omega = rot @ np.array([0.0, 0.0, 0.01])
    turned = bases(["errors.spring_phi0_rad=0.01"])
    assert np.allclose(turned, centre + (rest - centre) - np.cross(omega, rest - centre), atol=1e-5)


def test_a_turned_elastic_system_excites_parasitic_motion_in_proportion():
    # Reference: as for the force errors (eq. I.41, linear): the spring supports turned by
    # phi0 = 0.02 and 0.04 rad about the vertical give transverse and yaw motion in proportion
    # (5 %; the springs' new directions also shift the working mode slightly).
    small, large = run("errors.spring_phi0_rad=0.02"), run("errors.spring_phi0_rad=0.04")
    for key in ("transverse_double_amplitude_mm", "yaw_amplitude_rad"):
        assert small[key] > 1e-6
        assert large[key] == pytest.approx(2.0 * small[key], rel=0.05)


def test_a_parasitic_mode_tuned_to_the_operating_frequency_amplifies_the_error():
    # Reference: linear vibration theory and seed 000 Part I §1.4's method (parasitic vibrations
    # "strengthened ... by resonating these vibrations with an exciting force"): with e_y = 10 mm,
    # the torsion of the trough is largest where its torsion mode (vibro modes) meets the 50 Hz
    # force: sweeping the torsional stiffness (mjcf.joint.spring_rx.stiffness, continuation) the
    # peak lies at a stiffness whose mode is within 2 Hz of 50 Hz and is over 3 times the
    # amplitude at 25 Hz and 66 Hz tuning.
    from vibro.core.modes import natural_modes
    from vibro.experiments.sweep import curves, sweep

    stiff = ["mjcf.joint.spring_transverse.stiffness=1600000", "errors.ey_m=0.01"]
    rows = sweep(curves(str(SCENE), stiff, "mjcf.joint.spring_rx.stiffness=1000:11000:1000", "up"), workers=1)
    torsion = {r["value"]: r["torsion_amplitude_rad"] for r in rows}
    peak = max(torsion, key=torsion.get)
    assert torsion[peak] > 3.0 * torsion[1000.0] and torsion[peak] > 3.0 * torsion[11000.0]
    modes, _ = natural_modes(spec=load(SCENE, stiff + [f"mjcf.joint.spring_rx.stiffness={peak}"]).spec)
    torsion_modes = [m.frequency_hz for m in modes if m.body == "trough" and m.motion == "rotation about x"]
    assert min(abs(f - 50.0) for f in torsion_modes) < 2.0


def test_mjcf_numbers_are_settable_and_named_in_errors():
    # The --set mjcf.<element>.<name>.<attribute> route writes MJCF numbers (here a joint's
    # stiffness) and names the element when it is wrong.
    from vibro.errors import SceneError

    scene = load(SCENE, ["mjcf.joint.spring_rx.stiffness=7000", "mjcf.body.trough.mass=16"])
    assert scene.model.jnt_stiffness[scene.model.joint("spring_rx").id] == 7000.0
    assert scene.model.body_mass[scene.model.body("trough").id] == 16.0
    with pytest.raises(SceneError, match="no <joint name=\"missing\">"):
        load(SCENE, ["mjcf.joint.missing.stiffness=1"])
    with pytest.raises(SceneError, match="not settable"):
        load(SCENE, ["mjcf.joint.spring_rx.colour=1"])
