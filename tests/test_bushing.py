"""The 6-dof bushing against -K d and -B d_dot computed here, linear vibration theory and
finite differences."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import vibro.plugins.elastic.bushing  # noqa: F401  (registers "bushing")
from vibro.plugins.elastic.bushing import symmetric
from vibro.errors import SceneError
from vibro.core.scene import from_spec
from vibro.core.simulation import Simulation

SCENE = """
<mujoco>
  <option timestep="{dt}" gravity="0 0 {gz}"/>
  <worldbody>
    <site name="iso_base" pos="0.30 -0.20 0.10" quat="{q_base}"/>
    {frame_open}
    <body name="trough" pos="{trough_pos}" quat="{q_body}">
      <freejoint/>
      <geom type="box" size="0.2 0.1 0.05" mass="{mass}"/>
      <site name="iso" pos="{site_pos}" quat="{q_site}"/>
    </body>
  </worldbody>
  <custom>
    <text name="vibro.iso.plugin" data="bushing"/>
    <text name="vibro.iso.sites" data="{sites}"/>
    <numeric name="vibro.iso.stiffness" data="{stiffness}"/>
    <numeric name="vibro.iso.beta_s" data="{beta}"/>
    <numeric name="vibro.iso.damping" data="{damping}"/>
  </custom>
</mujoco>
"""
# A second free body carrying the base site (the isolator joins two moving bodies).
FRAME_OPEN = """<body name="frame" pos="0.1 0.2 -0.3" quat="{q_frame}"><freejoint/>
      <geom type="sphere" size="0.1" mass="7"/>
      <site name="frame_base" pos="0.2 -0.1 0.25" quat="{q_base}"/></body>"""


def upper(matrix: np.ndarray) -> str:
    return " ".join(f"{v:.17g}" for v in matrix[np.triu_indices(6)])


def random_psd(rng, scale) -> np.ndarray:
    """Full symmetric PSD 6x6: S A A^T S, S = diag(scale) [N/m .. N m/rad]."""
    a = rng.normal(size=(6, 6))
    s = np.diag(scale)
    return s @ (a @ a.T + 0.1 * np.eye(6)) @ s


def quat(rng) -> str:
    return " ".join(f"{v:.17g}" for v in np.roll(Rotation.random(random_state=rng).as_quat(), 1))


def scene(k, b=None, beta=0.0, base="world", rng=None, mass=3.0, gz=0.0, dt=1e-3,
          site_pos="0.05 -0.05 -0.2", sites=None, centered=False):
    """Compile the fixture: a free body 'trough' on one bushing, base site on the world or on 'frame'."""
    rng = rng or np.random.default_rng(0)
    on_frame = base == "frame"
    text = SCENE.format(
        dt=dt, gz=gz, mass=mass, site_pos=site_pos,
        q_base="1 0 0 0" if centered else quat(rng), q_body="1 0 0 0" if centered else quat(rng),
        q_site="1 0 0 0" if centered else quat(rng),
        trough_pos="0.30 -0.20 0.10" if centered else "0.25 -0.15 0.30",
        frame_open=FRAME_OPEN.format(q_frame=quat(rng), q_base=quat(rng)) if on_frame else "",
        sites=sites or ("iso:frame_base" if on_frame else "iso:iso_base"),
        stiffness=upper(k), beta=beta, damping=upper(np.zeros((6, 6)) if b is None else b))
    sim = Simulation(from_spec(mujoco.MjSpec.from_string(text), "bushing_fixture"))
    return sim, sim.scene.force("iso")


def site_pose(m, d, name):
    sid = m.site(name).id
    return d.site_xpos[sid].copy(), d.site_xmat[sid].reshape(3, 3).copy()


def place_trough(m, d, p_site, r_site):
    """Set the trough's free joint so that its site 'iso' has world pose (p_site, r_site)."""
    sid = m.site("iso").id
    r_local = Rotation.from_quat(np.roll(m.site_quat[sid], -1)).as_matrix()
    r_body = r_site @ r_local.T
    adr = m.jnt_qposadr[m.body("trough").jntadr[0]]
    d.qpos[adr:adr + 3] = p_site - r_body @ m.site_pos[sid]
    d.qpos[adr + 3:adr + 7] = np.roll(Rotation.from_matrix(r_body).as_quat(), 1)


def deform(sim, rng, base, translation_m, rotation_rad):
    """Prescribe d = (u, phi) exactly (base frame) from the rest poses; returns (d, base site name)."""
    m, d = sim.model, sim.data
    base_site = "frame_base" if base == "frame" else "iso_base"
    p_m0, r_m0 = site_pose(m, d, "iso")                         # rest = qpos0 (reset)
    p_b0, r_b0 = site_pose(m, d, base_site)
    u0, r0 = r_b0.T @ (p_m0 - p_b0), r_b0.T @ r_m0
    if base == "frame":                                          # move the base body too
        adr = m.jnt_qposadr[m.body("frame").jntadr[0]]
        d.qpos[adr:adr + 3] += rng.normal(scale=0.05, size=3)
        turn = Rotation.from_rotvec(rng.normal(scale=0.3, size=3))
        frame = Rotation.from_quat(np.roll(d.qpos[adr + 3:adr + 7], -1))
        d.qpos[adr + 3:adr + 7] = np.roll((turn * frame).as_quat(), 1)
        mujoco.mj_kinematics(m, d)
    p_b, r_b = site_pose(m, d, base_site)
    u = rng.normal(scale=translation_m, size=3)
    phi = rng.normal(scale=rotation_rad, size=3)
    r_m = r_b @ Rotation.from_rotvec(phi).as_matrix() @ r0      # R_b^T R_m R0^T = exp(phi)
    place_trough(m, d, p_b + r_b @ (u0 + u), r_m)
    return np.concatenate((u, phi)), base_site


def jacobian_of_relative_motion(m, d, base_site, moving_site="iso"):
    """(6, nv): world linear velocity of the moving site relative to the base body's point there,
    and relative angular velocity, from mj_jacSite / mj_jac."""
    jp, jr, jpb, jrb = (np.zeros((3, m.nv)) for _ in range(4))
    mujoco.mj_jacSite(m, d, jp, jr, m.site(moving_site).id)
    point = d.site_xpos[m.site(moving_site).id]
    mujoco.mj_jac(m, d, jpb, jrb, point, int(m.site_bodyid[m.site(base_site).id]))
    return np.vstack((jp - jpb, jr - jrb))


def applied(sim, force):
    d = sim.data
    mujoco.mj_forward(sim.model, d)
    d.qfrc_applied[:] = 0.0
    force.apply(d)
    return d.qfrc_applied.copy()


SCALE = (100.0, 100.0, 100.0, 10.0, 10.0, 10.0)   # sqrt of N/m and N m/rad: k ~ 1e4 N/m, 1e2 N m/rad


@pytest.mark.parametrize("base", ["world", "frame"])
@pytest.mark.parametrize("size", [(1e-4, 1e-4), (1e-2, 0.3)])
def test_elastic_wrench_is_minus_k_d(base, size):
    # Reference: w = -K d (seed 001 eq. 21) with d = (u, phi) prescribed exactly in the base
    # frame (phi = rotation vector via scipy), mapped to generalized forces J^T w with J from
    # mj_jacSite (moving site) minus mj_jac of the base body at the same point. The reference
    # is not linearised, so there are no second-order terms: only rounding remains (~1e-12 of
    # |qfrc|); tolerance 1e-9 relative, for small (1e-4 m, 1e-4 rad) and finite (1 cm, 0.3 rad)
    # deformations alike.
    rng = np.random.default_rng(1)
    k = random_psd(rng, SCALE)
    sim, force = scene(k, base=base, rng=rng)
    m, d = sim.model, sim.data
    dvec, base_site = deform(sim, rng, base, *size)
    qfrc = applied(sim, force)
    np.testing.assert_allclose(force.deformation(d)[0][0], dvec, rtol=0, atol=1e-9 * np.abs(dvec).max())
    _, r_b = site_pose(m, d, base_site)
    w = -k @ dvec
    expected = jacobian_of_relative_motion(m, d, base_site).T @ np.concatenate((r_b @ w[:3], r_b @ w[3:]))
    assert np.abs(qfrc - expected).max() <= 1e-9 * np.abs(expected).max()


@pytest.mark.parametrize("base", ["world", "frame"])
def test_damping_wrench_is_minus_b_d_dot(base):
    # Reference: w = -(K d + B d_dot), B = beta K + B_explicit (seed 001 eq. 33), with
    # d_dot = blockdiag(R_b^T) J qvel from mj_jacSite / mj_jac (the plugin itself uses cvel),
    # at a prescribed deformed state and random velocities (~0.01 m/s, 0.1 rad/s of every dof).
    # Linear in qvel and exact: tolerance 1e-9 relative (rounding).
    rng = np.random.default_rng(2)
    k, b = random_psd(rng, SCALE), random_psd(rng, (3.0, 3.0, 3.0, 0.3, 0.3, 0.3))
    beta = 2e-3
    sim, force = scene(k, b, beta=beta, base=base, rng=rng)
    m, d = sim.model, sim.data
    dvec, base_site = deform(sim, rng, base, 1e-4, 1e-4)
    d.qvel[:] = rng.normal(scale=0.01, size=m.nv) * np.tile([1, 1, 1, 10, 10, 10], m.nv // 6)
    qfrc = applied(sim, force)
    _, r_b = site_pose(m, d, base_site)
    jac = jacobian_of_relative_motion(m, d, base_site)
    v = jac @ d.qvel
    d_dot = np.concatenate((r_b.T @ v[:3], r_b.T @ v[3:]))
    w = -(k @ dvec + (beta * k + b) @ d_dot)
    expected = jac.T @ np.concatenate((r_b @ w[:3], r_b @ w[3:]))
    np.testing.assert_allclose(force.deformation(d)[1][0], d_dot, rtol=0, atol=1e-9 * np.abs(d_dot).max())
    assert np.abs(qfrc - expected).max() <= 1e-9 * np.abs(expected).max()


def test_rates_are_the_time_derivative_of_the_deformation():
    # Reference: central difference (d(q + h v) - d(q - h v)) / 2h of the plugin's own deformation,
    # at the rest state where d phi/dt equals the relative angular velocity exactly. Truncation
    # O(h^2) with h = 1e-5 s: tolerance 1e-6 relative.
    rng = np.random.default_rng(3)
    sim, force = scene(random_psd(rng, SCALE), base="frame", rng=rng)
    m, d = sim.model, sim.data
    qvel = rng.normal(scale=0.1, size=m.nv)
    q0, h, ends = d.qpos.copy(), 1e-5, []
    for sign in (1.0, -1.0):
        d.qpos[:] = q0
        mujoco.mj_integratePos(m, d.qpos, qvel, sign * h)
        mujoco.mj_forward(m, d)
        ends.append(force.deformation(d)[0][0])
    d.qpos[:], d.qvel[:] = q0, qvel
    mujoco.mj_forward(m, d)
    rate = force.deformation(d)[1][0]
    np.testing.assert_allclose((ends[0] - ends[1]) / (2 * h), rate, rtol=0, atol=1e-6 * np.abs(rate).max())


def decay(beta: float, k33=2.0e4, mass=2.0, periods=10):
    """Free vertical decay of a mass released from the unstressed state under gravity."""
    k = np.diag([0.0, 0.0, k33, 10.0, 10.0, 10.0])   # rotational terms only to hold the body
    omega = math.sqrt(k33 / mass)
    sim, _ = scene(k, beta=beta, mass=mass, gz=-9.81, dt=2e-4, site_pos="0 0 0", centered=True)
    record = sim.run(periods * 2 * math.pi / omega)
    z = record["trough.pos_z_m"] - (0.10 - mass * 9.81 / k33)   # about the static equilibrium
    return record.time, z, omega


def test_vertical_natural_frequency():
    # Reference: f = sqrt(k33 / m) / (2 pi) for a mass on a vertical spring (site at the centre of
    # mass, K diagonal, so the vertical motion is uncoupled). Tolerance 0.5 % (brief); the
    # symplectic Euler step error (omega h)^2 / 24 is 2e-5.
    t, z, omega = decay(0.0)
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    t_cross = t[up] - z[up] * (t[up + 1] - t[up]) / (z[up + 1] - z[up])
    f = (len(t_cross) - 1) / (t_cross[-1] - t_cross[0])
    assert f == pytest.approx(omega / (2 * math.pi), rel=5e-3)


def test_log_decrement_of_beta_k_damping():
    # Reference: B = beta K (seed 001 eq. 33) is viscous damping c = beta k33, so zeta =
    # beta omega / 2 and the logarithmic decrement over n periods (eq. 35) is
    # delta = 2 pi zeta / sqrt(1 - zeta^2). Tolerance 2 % (brief); sampling the peaks at 300
    # points per period errs below 1e-4.
    zeta = 0.02
    beta = 2 * zeta / math.sqrt(2.0e4 / 2.0)
    _, z, _ = decay(beta)
    peaks = np.flatnonzero((z[1:-1] > z[:-2]) & (z[1:-1] >= z[2:])) + 1
    n = len(peaks) - 1
    delta = math.log(z[peaks[0]] / z[peaks[-1]]) / n
    assert delta == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=0.02)


def fd_jacobian(sim, force, wrt: str, eps=1e-6) -> np.ndarray:
    """-d qfrc_applied / d(qpos tangent or qvel), central differences at the current state."""
    m, d = sim.model, sim.data
    q0, v0 = d.qpos.copy(), d.qvel.copy()
    jac = np.empty((m.nv, m.nv))
    for i in range(m.nv):
        cols = []
        for sign in (1.0, -1.0):
            d.qpos[:], d.qvel[:] = q0, v0
            step = np.zeros(m.nv)
            step[i] = sign * eps
            if wrt == "qpos":
                mujoco.mj_integratePos(m, d.qpos, step, 1.0)
            else:
                d.qvel[:] += step
            cols.append(applied(sim, force))
        jac[:, i] = -(cols[0] - cols[1]) / (2 * eps)
    d.qpos[:], d.qvel[:] = q0, v0
    mujoco.mj_forward(m, d)
    return jac


@pytest.mark.parametrize("base", ["world", "frame"])
def test_generalized_stiffness_damping_is_the_jacobian(base):
    # Reference: central differences (step 1e-6) of the generalized force the plugin adds into
    # qfrc_applied, in qpos's tangent space (mj_integratePos) at the rest state, where K_q =
    # J^T K J is exact, and in qvel at a deformed, moving state (B_q = J^T B J is exact at any
    # state: the force is linear in qvel). Tolerance 1e-5 of max |entry| (brief); the
    # difference error is ~1e-9.
    rng = np.random.default_rng(4)
    k, b = random_psd(rng, SCALE), random_psd(rng, (3.0, 3.0, 3.0, 0.3, 0.3, 0.3))
    sim, force = scene(k, b, beta=1e-3, base=base, rng=rng)
    m, d = sim.model, sim.data
    mujoco.mj_forward(m, d)
    k_q, b_q = force.generalized_stiffness_damping(m, d)
    k_fd = fd_jacobian(sim, force, "qpos")
    assert np.abs(k_q - k_fd).max() <= 1e-5 * np.abs(k_fd).max()
    assert np.allclose(k_q, k_q.T, rtol=0, atol=1e-9 * np.abs(k_q).max())
    deform(sim, rng, base, 1e-3, 1e-2)
    d.qvel[:] = rng.normal(scale=0.1, size=m.nv)
    mujoco.mj_forward(m, d)
    _, b_q = force.generalized_stiffness_damping(m, d)
    b_fd = fd_jacobian(sim, force, "qvel")
    assert np.abs(b_q - b_fd).max() <= 1e-5 * np.abs(b_fd).max()


def test_generalized_force_equals_what_apply_adds():
    # Reference: the plugin's own qfrc_applied contribution; same code path, exact (1e-12).
    rng = np.random.default_rng(5)
    sim, force = scene(random_psd(rng, SCALE), base="frame", rng=rng)
    deform(sim, rng, "frame", 1e-3, 1e-2)
    sim.data.qvel[:] = rng.normal(scale=0.1, size=sim.model.nv)
    qfrc = applied(sim, force)
    np.testing.assert_allclose(force.generalized_force(sim.model, sim.data), qfrc, rtol=1e-12, atol=1e-12)


def test_energy_signal():
    # Reference: V = 1/2 d^T K d (seed 001 eq. 21) with the prescribed d; |force| = |(K d)[:3]|.
    # Tolerance 1e-9 relative (rounding).
    rng = np.random.default_rng(6)
    k = random_psd(rng, SCALE)
    sim, force = scene(k, rng=rng)
    dvec, _ = deform(sim, rng, "world", 1e-3, 1e-3)
    applied(sim, force)
    energy, fmax, tmax = force.sample()
    assert energy == pytest.approx(0.5 * dvec @ k @ dvec, rel=1e-9)
    assert fmax == pytest.approx(np.linalg.norm((k @ dvec)[:3]), rel=1e-9)
    assert tmax == pytest.approx(np.linalg.norm((k @ dvec)[3:]), rel=1e-9)


def test_symmetric_from_upper_triangle():
    # Reference: seed 001 eq. 21 layout, k_ij = k_ji, upper triangle read row by row.
    values = np.arange(1.0, 22.0)
    k = symmetric(values)
    assert k[0, 0] == 1 and k[0, 5] == 6 and k[1, 1] == 7 and k[5, 5] == 21 and k[3, 1] == k[1, 3] == 9
    assert np.array_equal(k, k.T)


def test_unknown_site_lists_the_sites():
    # Reference: the brief's error contract (unknown names -> SceneError listing the sites).
    with pytest.raises(SceneError, match=r"no <site> named 'nowhere'; sites: iso_base, iso"):
        scene(np.eye(6), sites="iso:nowhere")


@pytest.mark.parametrize("text", ["iso", "iso:", ":iso_base", "iso:a:b"])
def test_malformed_pair(text):
    # Reference: the sites syntax moving_site:base_site (brief).
    with pytest.raises(SceneError, match="is not moving_site:base_site"):
        scene(np.eye(6), sites=text)


def test_same_body_pair():
    # Reference: an isolator must join two bodies; both sites on one body is refused.
    with pytest.raises(SceneError, match="same body"):
        scene(np.eye(6), sites="iso:iso")


def test_indefinite_stiffness_names_instance_and_eigenvalue():
    # Reference: the brief's error contract; the eigenvalue is numpy's eigvalsh, printed to 6 digits.
    k = np.diag([1e4, 1e4, 1e4, 10.0, 10.0, 10.0])
    k[0, 3] = k[3, 0] = 1e3                          # eigenvalues of [[1e4, 1e3], [1e3, 10]]: one < 0
    low = np.linalg.eigvalsh(k)[0]
    with pytest.raises(SceneError, match=rf"bushing 'iso': stiffness K is not positive semi-definite "
                                         rf"\(smallest eigenvalue {low:.6g}\)"):
        scene(k)


def test_negative_damping_is_refused():
    # Reference: B must be PSD too, or the "damper" would feed energy into the machine.
    with pytest.raises(SceneError, match="damping B is not positive semi-definite"):
        scene(np.eye(6), b=-np.eye(6))


def test_seed_table_1_stiffness_is_accepted():
    # Reference: seed 001 Table 1 (ROSTA AB 15 isolator); K is positive definite (smallest
    # eigenvalue ~2.68, computed with numpy), so the scene loads.
    k = symmetric([9.97e3, 27.19, 91.10, 7.16, 833.02, 278.76, 1.88e3, 132.51, 164.23, 5.06, 6.63,
                   5.94e3, 172.65, 19.37, 1.71, 21.42, 1.05, 0.796, 120.50, 23.72, 120.50])
    _, force = scene(k)
    assert np.linalg.eigvalsh(force.K)[0] == pytest.approx(2.676, abs=1e-3)


FOUR = """
<mujoco>
  <option gravity="0 0 0"/>
  <worldbody>
    <site name="g1" pos="0.45 0.2 0" euler="0 0 15"/>
    <site name="g2" pos="0.45 -0.2 0" euler="0 5 -10"/>
    <body name="frame" pos="-0.4 0 0.05" euler="3 -4 20"><freejoint/>
      <geom type="box" size="0.1 0.3 0.05" mass="12"/>
      <site name="f1" pos="0 0.1 0.1" euler="10 0 0"/>
      <site name="f2" pos="0 -0.1 0.1" euler="0 -8 30"/>
    </body>
    <body name="trough" pos="0 0 0.3" euler="2 1 -3"><freejoint/>
      <geom type="box" size="0.5 0.25 0.1" mass="40"/>
      <site name="t1" pos="0.45 0.2 -0.2" euler="0 0 15"/>
      <site name="t2" pos="0.45 -0.2 -0.25" euler="5 0 0"/>
      <site name="t3" pos="-0.4 0.1 -0.1"/>
      <site name="t4" pos="-0.4 -0.1 -0.1" euler="0 20 0"/>
    </body>
  </worldbody>
  <custom>
    <text name="vibro.ground.plugin" data="bushing"/>
    <text name="vibro.ground.sites" data="t1:g1 t2:g2"/>
    <numeric name="vibro.ground.stiffness" data="{k1}"/>
    <numeric name="vibro.ground.damping" data="{b1}"/>
    <text name="vibro.mount.plugin" data="bushing"/>
    <text name="vibro.mount.sites" data="t3:f1, t4:f2"/>
    <numeric name="vibro.mount.stiffness" data="{k2}"/>
    <numeric name="vibro.mount.beta_s" data="0.003"/>
  </custom>
</mujoco>
"""


def reference_qfrc(m, d, pairs, rest, k, b) -> np.ndarray:
    """sum_i J_i^T w_i with d from the site poses (scipy rotation vectors) and d_dot from Jacobians."""
    total = np.zeros(m.nv)
    for (moving, base), (u0, r0) in zip(pairs, rest):
        p_m, r_m = site_pose(m, d, moving)
        p_b, r_b = site_pose(m, d, base)
        phi = Rotation.from_matrix(r_b.T @ r_m @ r0.T).as_rotvec()
        dvec = np.concatenate((r_b.T @ (p_m - p_b) - u0, phi))
        jac = jacobian_of_relative_motion(m, d, base, moving)
        v = jac @ d.qvel
        w = -(k @ dvec + b @ np.concatenate((r_b.T @ v[:3], r_b.T @ v[3:])))
        total += jac.T @ np.concatenate((r_b @ w[:3], r_b @ w[3:]))
    return total


def test_four_isolators_two_instances_and_reaction():
    # Reference: the sum over isolators of J_i^T w_i (seed 001 eq. 21, 33), each computed on its
    # own from the site poses (scipy), mj_jacSite / mj_jac, with rest poses read at qpos0; and
    # Newton's third law for the isolators between trough and frame: their forces on the two
    # free bodies have zero net force and zero net moment about the world origin. State: ~1 mm,
    # ~10 mrad from rest, random velocities. Tolerance 1e-9 relative (rounding).
    rng = np.random.default_rng(7)
    k1, k2 = random_psd(rng, SCALE), random_psd(rng, SCALE)
    b1 = random_psd(rng, (3.0, 3.0, 3.0, 0.3, 0.3, 0.3))
    text = FOUR.format(k1=upper(k1), b1=upper(b1), k2=upper(k2))
    sim = Simulation(from_spec(mujoco.MjSpec.from_string(text), "four"))
    m, d = sim.model, sim.data
    ground, mount = sim.scene.force("ground"), sim.scene.force("mount")
    pairs = {"ground": [("t1", "g1"), ("t2", "g2")], "mount": [("t3", "f1"), ("t4", "f2")]}
    rest = {}
    for name, items in pairs.items():
        rest[name] = []
        for moving, base in items:
            (p_m, r_m), (p_b, r_b) = site_pose(m, d, moving), site_pose(m, d, base)
            rest[name].append((r_b.T @ (p_m - p_b), r_b.T @ r_m))
    mujoco.mj_integratePos(m, d.qpos, rng.normal(scale=([1e-3] * 3 + [1e-2] * 3) * 2), 1.0)
    d.qvel[:] = rng.normal(scale=0.05, size=m.nv)
    mujoco.mj_forward(m, d)
    d.qfrc_applied[:] = 0.0
    ground.apply(d)
    mount.apply(d)
    expected = (reference_qfrc(m, d, pairs["ground"], rest["ground"], k1, b1)
                + reference_qfrc(m, d, pairs["mount"], rest["mount"], k2, 0.003 * k2))
    assert np.abs(d.qfrc_applied - expected).max() <= 1e-9 * np.abs(expected).max()
    net_force, net_moment = np.zeros(3), np.zeros(3)
    qfrc = mount.generalized_force(m, d)
    for body in ("frame", "trough"):
        dof = m.body(body).dofadr[0]
        force, torque_local = qfrc[dof:dof + 3], qfrc[dof + 3:dof + 6]   # free joint: world, local
        net_force += force
        bid = m.body(body).id
        net_moment += np.cross(d.xpos[bid], force) + d.xmat[bid].reshape(3, 3) @ torque_local
    assert np.abs(net_force).max() <= 1e-9 * np.abs(qfrc).max()
    assert np.abs(net_moment).max() <= 1e-9 * np.abs(qfrc).max()


def test_unstressed_at_qpos0_and_preloaded_elsewhere():
    # Reference: the rest state is the reference configuration qpos0, so a run may start
    # preloaded. At qpos0 and zero velocity the force vanishes (1e-9 of K times 1 mm); after
    # reset at another pose it does not (it equals -K d of that pose, checked elsewhere).
    rng = np.random.default_rng(8)
    k = random_psd(rng, SCALE)
    sim, force = scene(k, base="frame", rng=rng)
    m, d = sim.model, sim.data
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    force.reset(d)
    assert np.abs(applied(sim, force)).max() <= 1e-9 * np.abs(k).max() * 1e-3
    mujoco.mj_integratePos(m, d.qpos, rng.normal(scale=0.3, size=m.nv), 1.0)
    mujoco.mj_forward(m, d)
    force.reset(d)
    assert np.abs(applied(sim, force)).max() > 1e-3 * np.abs(k).max() * 1e-3
