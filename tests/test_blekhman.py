"""Synchronizing torque by Blekhman's first approximation (vibro.references.blekhman), no time stepping."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.experiments.sync_torque import scene_machine, scene_vibrational_torque
from vibro.references.blekhman import vibrational_torque
from vibro.builders.conveyor_variants import conveyor_variant
from vibro.experiments.sync_torque import eq44_sync_torque

SCENE = ROOT / "scenes" / "inertial_conveyor.xml"

# planar test body: mass M0, moment Jz about its centre of mass; rotors m at eccentricity e,
# own moments js about the shaft and jt across it
M0, JZ, M_W, E, JS, JT, SPEED_HZ = 10.0, 0.2, 1.0, 0.05, 0.002, 0.001, 25.0


def _planar(r1, r2) -> mujoco.MjModel:
    """A free body with two rotors whose shafts (z) are normal to its plane of motion at r1, r2."""
    rotor = (f'<inertial pos="{E} 0 0" mass="{M_W}" diaginertia="{JT} {JT} {JS}"/>'
             '<geom type="sphere" size="0.01" contype="0" conaffinity="0" density="0"/>')
    return mujoco.MjModel.from_xml_string(f"""
<mujoco><option gravity="0 0 0"/><worldbody>
  <body name="body"><freejoint/>
    <inertial pos="0 0 0" mass="{M0}" diaginertia="0.3 0.4 {JZ}"/>
    <body name="rotor1" pos="{r1[0]} {r1[1]} 0"><joint name="r1" type="hinge" axis="0 0 1"/>{rotor}</body>
    <body name="rotor2" pos="{r2[0]} {r2[1]} 0"><joint name="r2" type="hinge" axis="0 0 1"/>{rotor}</body>
  </body></worldbody></mujoco>""")


def test_counter_rotating_rotors_on_a_free_plane_body():
    # Reference (closed form, first approximation; Blekhman, "Synchronization in Science and
    # Technology", 1988, ch. 10, two exciters on a free body in plane motion): unbalance forces
    # m e w^2 n_i at r_i; a = sum F / M, eps = sum r_i x F_i / J; rotor i needs
    # T_i = m e <a_Pi . t_i> (t_i its crank's direction of motion). With phi_1 = wt,
    # phi_2 = alpha - wt the translation term averages to zero (<sin(phi_2 - phi_1)> = 0) and
    # the rotation term gives M_sync = (T_1 - T_2)/2 = (m e w)^2/(2J) Im-/Re-parts of z_1 z_2
    # (z = x + iy), so M_sync,max = (m e w)^2 r_1 r_2 / (2 J), J = Jz + 2 (js + m (r^2 + e^2)).
    # Seed 001 eq. 44 is this formula with the centre-of-mass shift. Same linear theory as the
    # module: tolerance 1e-9 relative.
    a, d = 0.3, 0.1
    model = _planar((a, d), (-a, -d))
    out = vibrational_torque(model, SPEED_HZ, rotors=[("r1", 1), ("r2", -1)])
    w = 2.0 * math.pi * SPEED_HZ
    r2 = a * a + d * d
    j = JZ + 2.0 * (JS + M_W * (r2 + E * E))
    expected = (M_W * E * w) ** 2 * r2 / (2.0 * j)
    assert out["synchronizing_torque_nm"] == pytest.approx(expected, rel=1e-9)
    assert out["translation_nm"] == pytest.approx(0.0, abs=1e-9 * expected)
    # the whole curve: M_sync(alpha) = (m e w)^2 / (2 J) [(x1 x2 - y1 y2) sin(alpha) - (x1 y2 + x2 y1) cos(alpha)]
    alpha = np.radians(out["curve"]["alpha_deg"])
    x1, y1, x2, y2 = a, d, -a, -d
    curve = (M_W * E * w) ** 2 / (2.0 * j) * ((x1 * x2 - y1 * y2) * np.sin(alpha) - (x1 * y2 + x2 * y1) * np.cos(alpha))
    assert out["curve"]["half_difference_nm"] == pytest.approx(curve, rel=1e-9, abs=1e-9 * expected)


def test_co_rotating_rotors_on_a_free_plane_body():
    # Reference (closed form as above, both rotors turning with +w, rotor 2 lagging by alpha,
    # r_2 = -r_1 = (-a, 0)): the translation term no longer averages out,
    # M_sync = -(m e w)^2 sin(alpha) (1/M - a^2 / (2 J)), M = M0 + 2 m (rotors carried),
    # J = Jz + 2 (js + m (a^2 + e^2)): the "(1/M -+ r^2/J)" form. Tolerance 1e-9 relative.
    a = 0.15
    model = _planar((a, 0.0), (-a, 0.0))
    out = vibrational_torque(model, SPEED_HZ, rotors=[("r1", 1), ("r2", 1)])
    w = 2.0 * math.pi * SPEED_HZ
    mass = M0 + 2.0 * M_W
    j = JZ + 2.0 * (JS + M_W * (a * a + E * E))
    expected = (M_W * E * w) ** 2 * abs(1.0 / mass - a * a / (2.0 * j))
    assert out["synchronizing_torque_nm"] == pytest.approx(expected, rel=1e-9)
    assert out["translation_nm"] + out["rotation_nm"] == pytest.approx(expected, rel=1e-9)
    assert out["translation_nm"] == pytest.approx((M_W * E * w) ** 2 / mass, rel=1e-9)


def test_rotor_torque_has_no_term_bilinear_in_body_and_rotor_speed():
    # Reference: the Coriolis force 2 m Omega x v_rel on the unbalance lies along the crank and has
    # no moment about the shaft, so the rotor's bias torque has no part linear in the body's
    # velocity (what lets eq. (2) of vibro.references.blekhman drop it). Checked at a generic state of the
    # conveyor: |d tau_rotor / d v_body| < 1e-9 N m s relative to m e w ~ 13 N m s.
    scene_model = scene_machine(SCENE, suspension=False)
    m = scene_model.model
    d = mujoco.MjData(m)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    qpos = scene_model.qpos.copy()
    qpos[[r.qadr for r in scene_model.rotors]] = (0.3, 1.1)
    rotor_dofs = [r.dof for r in scene_model.rotors]

    def bias(v):
        d.qpos[:], d.qvel[:] = qpos, v
        mujoco.mj_forward(m, d)
        return d.qfrc_bias[rotor_dofs].copy()

    w = 2.0 * math.pi * 24.9
    for j in scene_model.body_dofs:
        v = np.zeros(m.nv)
        v[rotor_dofs] = (w, -w)
        v[j] = 1e-2
        up = bias(v)
        v[j] = -1e-2
        assert np.max(np.abs(up - bias(v)) / 2e-2) < 1e-9


def test_lab_bench_agrees_with_the_simulated_synchronizing_torque():
    # Reference: vibro.experiments.sync_torque.synchronizing_torque (prescribed rotors at 24.9 Hz, body on the
    # isolators, time-stepped) gave M_sync,max = 0.974 N m for scenes/inertial_conveyor.xml. The
    # first approximation with the isolators' K_q, B_q gives 0.9714 N m (-0.27 %); tolerance 1 %.
    # The free body gives 0.933 N m, and the body's rotation carries 98 % of the torque.
    out = scene_vibrational_torque(SCENE, 24.9, suspension=True)
    assert out["synchronizing_torque_nm"] == pytest.approx(0.974, rel=0.01)
    assert 0.9 < out["rotation_nm"] / out["synchronizing_torque_nm"] < 1.0
    assert abs(out["alpha_at_max_deg"] - 90.0) < 1.0


def test_free_body_row_1_is_seed_001_eq_44():
    # Reference: seed 001 eq. 44-48 (sync_torque.eq44_sync_torque: 0.3899 N m for Table 1 at
    # 24.9 Hz) is the free, plane case of the first approximation: Table 2 row 1 (gamma 30,
    # nu 0, xi10 0.151, eta10 0) puts the rotors' plane through the centre of mass, normal to eta.
    # The module carries the rotors' own J_w, J_wxy too, which eq. 46 leaves out (0.2 % of J):
    # tolerance 0.3 %.
    spec = conveyor_variant(SCENE, 30.0, 0.0, 0.151, 0.0)
    out = scene_vibrational_torque(spec, 24.9, suspension=False)
    expected = eq44_sync_torque(50.92, 4.0, 0.0211, 0.151, 0.099, 5.76, 24.9)
    assert out["synchronizing_torque_nm"] == pytest.approx(expected, rel=3e-3)
