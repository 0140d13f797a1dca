"""Tests of vibro.core.modes against closed-form natural frequencies of small spring-mass models."""

import json

import mujoco
import numpy as np
import pytest

from vibro.core.modes import Mode, linearize, modes_table, natural_modes, static_equilibrium

G = 9.81  # gravity used by the fixtures [m/s^2]

# m1 on a soft slide (suspension ks) to the world, m2 on a slide (k) on m1, both along x, no gravity
TWO_MASS = """<mujoco><option gravity="0 0 0"/><worldbody>
  <body name="m1"><joint type="slide" axis="1 0 0" stiffness="{ks}"/>
    <inertial pos="0 0 0" mass="{m1}" diaginertia=".1 .1 .1"/>
    <body name="m2" pos="0.5 0 0"><joint type="slide" axis="1 0 0" stiffness="{k}"/>
      <inertial pos="0 0 0" mass="{m2}" diaginertia=".01 .01 .01"/></body></body>
</worldbody></mujoco>"""

# same system, m2 a free body tied to m1 by an x tendon (k) and hung from a hook by a vertical tendon (kv);
# site a sits at m2's equilibrium height, so the x tendon is horizontal and slack-free at equilibrium
TENDON_TWO_MASS = """<mujoco><option gravity="0 0 -{g}"/><worldbody><site name="hook" pos="0.5 0 1"/>
  <body name="m1"><joint type="slide" axis="1 0 0" stiffness="{ks}"/>
    <inertial pos="0 0 0" mass="{m1}" diaginertia=".1 .1 .1"/><site name="a" pos="0 0 {za}"/></body>
  <body name="m2" pos="0.5 0 0"><freejoint/><inertial pos="0 0 0" mass="{m2}" diaginertia=".01 .02 .03"/>
    <site name="b"/></body></worldbody>
<tendon><spatial stiffness="{k}" springlength="0.5"><site site="a"/><site site="b"/></spatial>
  <spatial stiffness="{kv}" springlength="1"><site site="hook"/><site site="b"/></spatial></tendon>
</mujoco>"""

# rigid body on a hinge about y with its COM on the axis (gravity gives no stiffness)
HINGE = """<mujoco><worldbody>
  <body name="rotor" pos="0 0 1"><joint type="hinge" axis="0 1 0" stiffness="{k}"/>
    <inertial pos="0 0 0" mass="3" diaginertia="0.02 {iy} 0.03"/></body>
</worldbody></mujoco>"""

# damped slide along an inclined "exciter axis", body resting on a floor (the contact must not enter)
DAMPED_SLIDE = """<mujoco><worldbody><geom name="floor" type="plane" size="1 1 .1"/>
  <body name="trough" pos="0 0 0.05"><joint type="slide" axis="{ax} 0 {az}" stiffness="{k}" damping="{c}"/>
    <geom type="box" size=".2 .1 .05" mass="{m}"/></body>
</worldbody></mujoco>"""

FREE_BODY = """<mujoco><option gravity="0 0 -{g}"/><worldbody>
  <body name="puck"><freejoint/><inertial pos="0 0 0" mass="1" diaginertia=".1 .2 .3"/></body>
</worldbody></mujoco>"""

NO_JOINTS = """<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
  <body name="fixed"><geom type="box" size=".1 .1 .1"/></body></worldbody></mujoco>"""

# spring-mounted trough with two bulk-material particles (one nested) that must be excluded
TROUGH_WITH_LOAD = """<mujoco><worldbody>
  <body name="trough"><joint type="slide" axis="0 0 1" stiffness="4000"/>
    <geom type="box" size=".3 .1 .02" mass="10"/>
    <body name="load/p1" pos="0 0 .05"><joint type="slide" axis="1 0 0"/><geom size=".01" mass=".01"/></body>
  </body>
  <body name="load/p0" pos="0 0 .04"><freejoint/><geom size=".01" mass=".01"/></body>
</worldbody></mujoco>"""


def two_dof_hz(m1, m2, k11, k12, k22):
    """Closed-form frequencies [Hz] of det(K - w^2 diag(m1, m2)) = 0 (characteristic quadratic in w^2)."""
    a, b, c = m1 * m2, -(m1 * k22 + m2 * k11), k11 * k22 - k12 ** 2
    disc = np.sqrt(b * b - 4 * a * c)
    return np.sqrt([(-b - disc) / (2 * a), (-b + disc) / (2 * a)]) / (2 * np.pi)


def load(xml, **kw):
    return mujoco.MjModel.from_xml_string(xml.format(**kw))


def test_two_mass_slides_match_closed_form():
    m1, m2, ks, k = 10.0, 2.0, 1000.0, 50000.0
    modes, found = natural_modes(load(TWO_MASS, m1=m1, m2=m2, ks=ks, k=k))
    assert found
    ref = two_dof_hz(m1, m2, ks + k, -k, k)   # analytic, K = [[ks+k, -k], [-k, k]], M = diag(m1, m2)
    got = [md.frequency_hz for md in modes]
    np.testing.assert_allclose(got, ref, rtol=1e-3)   # brief: < 0.1 %
    assert [md.body for md in modes] == ["m1", "m2"]  # suspension mode carries m1, the high one m2
    assert all(md.motion == "along x" for md in modes)
    for md in modes:
        assert sum(md.energy_share.values()) == pytest.approx(1.0, abs=1e-12)  # shares sum to 1 (definition)
        assert list(md.energy_share.values()) == sorted(md.energy_share.values(), reverse=True)
        assert np.max(np.abs(md.shape)) == pytest.approx(1.0)                   # max-abs normalisation
        assert md.damping_ratio == pytest.approx(0.0, abs=1e-6)                 # no dampers in the model
    for md, f in zip(modes, ref):
        # shape: generalized coords are (x1, x2 - x1); first row of (K - w^2 M) x = 0 gives
        # x2/x1 = (ks + k - w^2 m1)/k (analytic), 0.1 %; energy share of m1 = m1 x1^2/(m1 x1^2 + m2 x2^2)
        w2 = (2 * np.pi * f) ** 2
        ratio = (ks + k - w2 * m1) / k
        x1, x2 = md.shape[0], md.shape[0] + md.shape[1]
        assert x2 / x1 == pytest.approx(ratio, rel=1e-3)
        assert md.energy_share["m1"] == pytest.approx(m1 / (m1 + m2 * ratio ** 2), rel=1e-3)


def test_two_mass_stiff_coupling_limit():
    m1, m2, ks, k = 10.0, 2.0, 10.0, 1e5
    modes, _ = natural_modes(load(TWO_MASS, m1=m1, m2=m2, ks=ks, k=k))
    f_high = np.sqrt(k * (1 / m1 + 1 / m2)) / (2 * np.pi)   # two masses on a spring, ks -> 0 (analytic)
    assert modes[-1].frequency_hz == pytest.approx(f_high, rel=5e-3)   # brief: 0.5 %
    f_low = np.sqrt(ks / (m1 + m2)) / (2 * np.pi)           # rigid pair on the suspension (analytic, k -> inf)
    assert modes[0].frequency_hz == pytest.approx(f_low, rel=5e-3)


def test_tendon_free_body_equilibrium_and_x_modes():
    m1, m2, ks, k, kv = 10.0, 2.0, 1000.0, 20000.0, 2000.0
    sag = m2 * G / kv                                        # static sag of m2 on the vertical tendon (analytic)
    model = load(TENDON_TWO_MASS, g=G, m1=m1, m2=m2, ks=ks, k=k, kv=kv, za=f"{-sag:.12f}")
    qpos, converged = static_equilibrium(model)
    assert converged
    assert model.qpos0[3] - qpos[3] == pytest.approx(sag, rel=1e-2)   # brief: m g / k_vertical within 1 %
    modes, found = natural_modes(model)
    assert found and len(modes) == model.nv == 7
    # x: K = [[ks+k, -k], [-k, k + T/L]]; T/L = pendulum stiffness of the hanging tendon, T = m2 g, L = 1 + sag
    ref = two_dof_hz(m1, m2, ks + k, -k, k + m2 * G / (1 + sag))
    along_x = [md.frequency_hz for md in modes if md.motion == "along x"]
    np.testing.assert_allclose(along_x, ref, rtol=5e-3)     # brief: 0.5 %
    (bounce,) = [md for md in modes if md.motion == "along z"]
    assert bounce.frequency_hz == pytest.approx(np.sqrt(kv / m2) / (2 * np.pi), rel=5e-3)  # m2 on kv (analytic)
    (swing,) = [md for md in modes if md.motion == "along y"]
    assert swing.frequency_hz == pytest.approx(np.sqrt(G / (1 + sag)) / (2 * np.pi), rel=5e-3)  # pendulum
    rigid = [md for md in modes if md.motion == "rigid-body"]
    assert len(rigid) == 3 and all(md.body == "m2" for md in rigid)   # tendons act at m2's COM: free rotations


def test_linearisation_matches_mujoco_transition_derivatives():
    m1, m2, ks, k, kv = 10.0, 2.0, 1000.0, 20000.0, 2000.0
    model = load(TENDON_TWO_MASS, g=G, m1=m1, m2=m2, ks=ks, k=k, kv=kv, za=f"{-m2 * G / kv:.12f}")
    model.tendon_damping[:] = [30.0, 5.0]             # non-proportional damping [N s/m]
    qpos, _ = static_equilibrium(model)
    M, K, C = linearize(model, qpos)
    nv, h = model.nv, 1e-5
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    # reference: MuJoCo's own finite-difference transition matrix of one Euler step, lambda = log(mu) / h
    model.opt.timestep, model.opt.integrator = h, mujoco.mjtIntegrator.mjINT_EULER
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    Ad = np.zeros((2 * nv, 2 * nv))
    mujoco.mjd_transitionFD(model, data, 1e-7, True, Ad, None, None, None)
    ref = np.log(np.linalg.eigvals(Ad).astype(complex)) / h
    for x in lam[np.abs(lam) > 1e-2]:                  # every non-zero eigenvalue has its twin, 0.1 %
        assert np.min(np.abs(ref - x)) < 1e-3 * abs(x)


def test_hinge_rotation_mode():
    k, iy = 50.0, 0.05
    modes, found = natural_modes(load(HINGE, k=k, iy=iy))
    assert found and len(modes) == 1
    assert modes[0].frequency_hz == pytest.approx(np.sqrt(k / iy) / (2 * np.pi), rel=5e-3)  # sqrt(k/I)/2pi, 0.5 %
    assert modes[0].motion == "rotation about y"
    assert modes[0].body == "rotor"


def test_damping_ratio_and_named_axis_and_contact_ignored():
    m, k, c, beta = 5.0, 8000.0, 12.0, np.radians(20.0)
    axis = np.array([np.cos(beta), 0.0, np.sin(beta)])
    model = load(DAMPED_SLIDE, m=m, k=k, c=c, ax=axis[0], az=axis[2])
    modes, found = natural_modes(model, axis_names={"exciter axis": axis})
    assert found and len(modes) == 1
    (md,) = modes
    assert md.damping_ratio == pytest.approx(c / (2 * np.sqrt(k * m)), rel=1e-2)        # c/(2 sqrt(km)), 1 %
    assert md.frequency_hz == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=5e-3)    # floor contact left out
    assert md.motion == "along exciter axis"
    assert md.describe().startswith("trough, along exciter axis, 6.4 Hz (zeta 0.030; trough 100%")
    M, K, C = linearize(model, model.qpos0)
    np.testing.assert_allclose([M[0, 0], K[0, 0], C[0, 0]], [m, k, c], rtol=1e-6)      # joint parameters
    json.dumps(modes_table(modes))                                                      # JSON-ready


@pytest.mark.parametrize("g", [0.0, G])
def test_free_body_gives_six_rigid_modes(g):
    modes, found = natural_modes(load(FREE_BODY, g=g))
    assert found == (g == 0.0)               # a falling body has no static equilibrium
    assert len(modes) == 6
    assert all(md.frequency_hz == 0.0 and md.motion == "rigid-body" and md.body == "puck" for md in modes)
    shapes = np.array([md.shape for md in modes])
    np.testing.assert_allclose(np.abs(shapes), np.eye(6), atol=1e-9)   # one coordinate axis each


def test_model_without_joints():
    model = load(NO_JOINTS)
    assert natural_modes(model) == ([], True)
    qpos, converged = static_equilibrium(model)
    assert qpos.shape == (0,) and converged
    assert modes_table([]) == []


def test_exclude_prefixes_with_spec():
    spec = mujoco.MjSpec.from_string(TROUGH_WITH_LOAD)
    modes, found = natural_modes(spec)
    assert found and len(modes) == 1
    assert set(modes[0].energy_share) == {"trough"}
    assert modes[0].frequency_hz == pytest.approx(np.sqrt(4000 / 10) / (2 * np.pi), rel=5e-3)  # sqrt(k/m)/2pi
    assert spec.body("load/p0") is not None             # the caller's spec is left untouched
    kept, _ = natural_modes(spec=spec, exclude_prefixes=())
    assert len(kept) == 1 + 1 + 6                        # trough, nested particle slide, free particle
    as_is, found_as_is = natural_modes(spec.compile())   # a compiled model is analysed as is
    assert not found_as_is and len(as_is) == 8
    assert isinstance(modes[0], Mode)
