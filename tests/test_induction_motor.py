"""The induction motor (Kloss characteristic) against closed-form operating points and mechanics.

All runs: MuJoCo's default Euler integrator, timestep 1e-3 s, rotor axis vertical (gravity
gives no torque about it). Rotor inertia J = 0.0035 kg m^2 and M_load = 0.0087 N m are seed
001 Table 1 (J_w, M_load); the motor data M_k = 1 N m, s_k = 0.2 are illustrative (the seed
gives none).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

# Importing the module registers "induction_motor".
from vibro.plugins.drives.induction_motor import InductionMotor, kloss_torque, operating_slip
from vibro.core.registry import REGISTRY
from vibro.errors import SceneError
from vibro.core.scene import from_spec
from vibro.core.simulation import Simulation

J = 0.0035  # rotor inertia about its axis [kg m^2] (seed 001 Table 1, J_w)
M_LOAD = 0.0087  # resistance torque [N m] (seed 001 Table 1)
M_K, S_K = 1.0, 0.2  # breakdown torque [N m] and slip [-]
MOTOR = {"breakdown_torque_nm": M_K, "breakdown_slip": S_K}

ROTOR = """<body name="rotor"><joint name="shaft" type="hinge" axis="0 0 1" damping="{damping}"/>
  <inertial pos="0 0 0" mass="4" diaginertia="0.002 0.002 {J}"/></body>"""
J_HOUSING = 0.4  # housing inertia about the common axis [kg m^2]
HOUSED = f"""<body name="housing"><joint name="turn" type="hinge" axis="0 0 1"/>
  <inertial pos="0 0 0" mass="20" diaginertia="0.5 0.5 {J_HOUSING}"/>
  <body name="rotor"><joint name="shaft" type="hinge" axis="0 0 1"/>
    <inertial pos="0.0211 0 0" mass="4" diaginertia="0.002 0.002 0.0019"/></body></body>"""
DRIVE = '<motor name="drive" joint="shaft"/>'


def motor_xml(params: dict, body: str | None = None, actuator: str = DRIVE, damping: float = 0.0) -> str:
    body = body if body is not None else ROTOR.format(damping=damping, J=J)
    custom = "".join(
        f'<{"text" if isinstance(v, str) else "numeric"} name="vibro.motor.{k}" data="{v}"/>'
        for k, v in {"actuator": "drive", **params}.items()
    )
    return f"""<mujoco><option timestep="0.001" gravity="0 0 -9.81"/>
<worldbody><site name="base"/>{body}</worldbody>
<actuator>{actuator}</actuator>
<custom><text name="vibro.motor.plugin" data="induction_motor"/>{custom}</custom></mujoco>"""


def simulation(params: dict, **kw) -> Simulation:
    return Simulation(from_spec(mujoco.MjSpec.from_string(motor_xml(params, **kw)), "motor.xml"))


def slip_of_load(load: float, breakdown_torque: float, breakdown_slip: float) -> float:
    """Stable-branch root of M_el(s) = M_load, in the form the model description gives."""
    return breakdown_slip * (breakdown_torque - math.sqrt(breakdown_torque**2 - load**2)) / load


def test_registered():
    assert REGISTRY["induction_motor"] is InductionMotor


@pytest.mark.parametrize("supply_hz, pole_pairs", [(50.0, 1), (60.0, 2)])
def test_steady_speed_is_the_kloss_operating_point(supply_hz, pole_pairs):
    # Reference: M_el(s) = M_load on the stable branch, s = s_k (M_k - sqrt(M_k^2 - M_load^2)) / M_load
    # (Kloss, seed 001 section 3 / eq. 38: Q_phi = 0 at steady speed), speed (f/p)(1 - s).
    # Tolerance: mean speed over the last 20 % rel 1e-4; the slip itself rel 1e-6 (a steady
    # state is an exact fixed point of the integrator; 6 s is > 30 mechanical time constants).
    sim = simulation({**MOTOR, "load_torque_nm": M_LOAD, "supply_frequency_hz": supply_hz, "pole_pairs": pole_pairs})
    record = sim.run(6.0)
    s = slip_of_load(M_LOAD, M_K, S_K)
    speed = record["motor.speed_hz"]
    tail = speed[int(0.8 * len(speed)):]
    assert tail.mean() == pytest.approx(supply_hz / pole_pairs * (1.0 - s), rel=1e-4)
    assert record["motor.slip"][-1] == pytest.approx(s, rel=1e-6)
    summary = sim.scene.force("motor").summary()
    assert summary["synchronous_speed_hz"] == pytest.approx(supply_hz / pole_pairs, rel=1e-15)
    assert summary["kloss_operating_slip"] == pytest.approx(s, rel=1e-9)


def test_operating_slip_helpers():
    # Reference: M_el at the operating slip equals M_load (definition), rel 1e-12; no
    # operating point when M_load > M_k (the motor stalls).
    s = operating_slip(M_LOAD, M_K, S_K)
    assert kloss_torque(s, M_K, S_K) == pytest.approx(M_LOAD, rel=1e-12)
    assert kloss_torque(S_K, M_K, S_K) == pytest.approx(M_K, rel=1e-15)
    assert operating_slip(0.0, M_K, S_K) == 0.0
    assert operating_slip(1.5 * M_K, M_K, S_K) is None


def test_steady_speed_with_viscous_damping():
    # Reference: 2 M_k s s_k / (s^2 + s_k^2) = M_load + c w_s (1 - s), i.e. the cubic
    # -B s^3 + A s^2 - (B s_k^2 + 2 M_k s_k) s + A s_k^2 = 0 with A = M_load + c w_s, B = c w_s,
    # solved by numpy.roots (smallest root in (0, s_k) = stable branch). Joint damping
    # c = 1e-4 N m s/rad (c w_s = 0.031 N m, more than M_load). Tolerances: speed rel 1e-4,
    # slip rel 1e-6 (exact fixed point, 6 s > 30 time constants).
    c = 1e-4
    w_s = 2 * math.pi * 50.0
    a, b = M_LOAD + c * w_s, c * w_s
    roots = np.roots([-b, a, -(b * S_K**2 + 2 * M_K * S_K), a * S_K**2])
    s = min(r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < S_K)
    record = simulation({**MOTOR, "load_torque_nm": M_LOAD}, damping=c).run(6.0)
    assert record["motor.speed_hz"][-1] == pytest.approx(50.0 * (1.0 - s), rel=1e-4)
    assert record["motor.slip"][-1] == pytest.approx(s, rel=1e-6)


def test_coast_down_after_switch_off():
    # Reference: with M_el = 0 and no damping, J dw/dt = -M_load (constant torque; tanh(w/w_eps)
    # = 1 away from rest), so the rotor stops after w0 J / M_load. M_load = 0.2 N m here to keep
    # the run short (5.4 s). Tolerances: stop time (speed < 1e-3 w0) within 1 %; deceleration
    # rel 1e-6; at rest afterwards (|speed| < 1e-9 Hz, no chatter).
    load, t_off = 0.2, 3.0
    record = simulation({**MOTOR, "load_torque_nm": load, "switch_off_s": t_off}).run(9.5)
    t, speed, torque = record.time, record["motor.speed_hz"], record["motor.torque_nm"]
    off = np.flatnonzero(t >= t_off - 1e-9)
    assert np.all(torque[off] == 0.0) and torque[off[0] - 1] > 0.0
    w0 = 2 * math.pi * speed[off[0]]
    stopped = off[np.flatnonzero(speed[off] < 1e-3 * speed[off[0]])[0]]
    assert t[stopped] - t[off[0]] == pytest.approx(w0 * J / load, rel=0.01)
    middle = off[(speed[off] < 0.8 * speed[off[0]]) & (speed[off] > 0.2 * speed[off[0]])]
    slope = np.polyfit(t[middle], 2 * math.pi * speed[middle], 1)[0]
    assert slope == pytest.approx(-load / J, rel=1e-6)
    assert np.max(np.abs(speed[t > t[stopped] + 0.5])) < 1e-9


def test_start_up_passes_through_the_breakdown_torque():
    # Reference: Kloss M_el(s) peaks at M_k for s = s_k; from rest the slip sweeps 1 -> s_op
    # through s_k, so the largest torque of the run is M_k (within 1 %; never above it, 1e-12).
    # Before switch-on (0.5 s) no torque and no motion (exact); at switch-on the starting
    # torque 2 M_k s_k / (1 + s_k^2) (rel 1e-12); the speed only rises (to rounding).
    record = simulation({**MOTOR, "load_torque_nm": M_LOAD, "switch_on_s": 0.5}).run(3.0)
    t, speed, torque, slip = record.time, record["motor.speed_hz"], record["motor.torque_nm"], record["motor.slip"]
    before = t < 0.5 - 1e-9
    assert np.all(torque[before] == 0.0) and np.all(speed[before] == 0.0)
    start = np.flatnonzero(~before)[0]
    assert torque[start] == pytest.approx(2 * M_K * S_K / (1 + S_K**2), rel=1e-12)
    assert np.all(np.diff(speed[start:]) >= -1e-12)
    assert torque.max() == pytest.approx(M_K, rel=0.01)
    assert torque.max() <= M_K * (1 + 1e-12)
    assert slip[np.argmax(torque)] == pytest.approx(S_K, abs=0.01)
    assert speed[-1] > 0.99 * 50.0


def test_counter_rotation_mirrors_the_motion():
    # Reference: direction = -1 is the mirror image: the same speed, slip and torque in the
    # motor's own sense, the opposite joint velocity and angle (rel 1e-12). The angle is
    # unwrapped: it equals the time integral of the joint velocity (Euler: q += h v_new), rel 1e-9.
    runs = {}
    for direction in (1.0, -1.0):
        sim = simulation({**MOTOR, "load_torque_nm": M_LOAD, "direction": direction})
        runs[direction] = (sim.run(2.0), float(sim.data.qvel[0]))
    (fwd, v_fwd), (rev, v_rev) = runs[1.0], runs[-1.0]
    for signal in ("speed_hz", "slip", "torque_nm"):
        np.testing.assert_allclose(rev[f"motor.{signal}"], fwd[f"motor.{signal}"], rtol=1e-12, atol=1e-15)
    assert v_rev == pytest.approx(-v_fwd, rel=1e-12) and v_fwd > 0.0
    np.testing.assert_allclose(rev["motor.angle_rad"], -fwd["motor.angle_rad"], rtol=1e-12, atol=1e-15)
    angle = fwd["motor.angle_rad"]
    integral = 1e-3 * 2 * math.pi * np.sum(fwd["motor.speed_hz"][1:])
    assert angle[-1] > 10 * 2 * math.pi
    assert angle[-1] == pytest.approx(integral, rel=1e-9)


def test_reaction_acts_on_the_housing():
    # Reference: a hinge actuator's generalized force is, by virtual work, a torque pair
    # (+M on the rotor, -M on the parent). Unbalanced rotor (e = 0.0211 m, seed 001 Table 1)
    # in a housing free to turn about the same vertical axis, no load, no external torque:
    # (1) first step: housing acceleration -M / J_housing (solving the 2x2 mass matrix; rel 1e-12);
    # (2) total angular momentum about the axis, from MuJoCo's subtree momenta, stays zero within
    # 1e-9 of the rotor's own while the rotor spins up.
    sim = simulation(MOTOR, body=HOUSED)
    m, d = sim.model, sim.data
    sim.run(0.001)
    assert d.qacc[0] == pytest.approx(-d.actuator_force[0] / J_HOUSING, rel=1e-12)
    j_rotor = 0.0019 + 4 * 0.0211**2  # about the common axis [kg m^2]
    for _ in range(5):
        sim.run(0.5)
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        total = d.subtree_angmom[1] + m.body_subtreemass[1] * np.cross(d.subtree_com[1], d.subtree_linvel[1])
        rotor = j_rotor * (d.qvel[0] + d.qvel[1])
        assert abs(rotor) > 0.1
        assert abs(total[2]) < 1e-9 * abs(rotor)
    assert d.qvel[0] < 0.0 < d.qvel[1]  # the housing turns against the rotor


SLIDE = '<body name="slider"><joint name="shaft" type="slide"/><geom size="0.05" mass="1"/></body>'
SITED = '<body name="rotor"><joint name="shaft" type="hinge"/><geom size="0.05" mass="1"/><site name="s"/></body>'


@pytest.mark.parametrize("params, kw, match", [
    ({}, {"body": SLIDE}, r'<actuator name="drive">.*slide joint.*needs a hinge'),
    ({}, {"body": SITED, "actuator": '<motor name="drive" site="s"/>'}, r'"drive".*joint transmission'),
    ({"actuator": "nope"}, {}, r"no <actuator> named 'nope'; actuators: drive"),
    ({}, {"actuator": '<motor name="drive" joint="shaft" gear="2"/>'}, r'"drive".*gear=2'),
    ({}, {"actuator": '<motor name="drive" joint="shaft" ctrlrange="-0.5 0.5"/>'}, r'"drive".*ctrlrange \[-0.5, 0.5\]'),
    ({}, {"actuator": '<position name="drive" joint="shaft" kp="10"/>'}, r'"drive".*needs a <motor>'),
    ({"breakdown_slip": 1.5}, {}, r"breakdown_slip=1.5 must be in \(0, 1\]"),
    ({"breakdown_slip": 0.0}, {}, r"breakdown_slip=0 must be > 0"),
    ({"direction": 0.5}, {}, r"direction=0.5 must be \+1 or -1"),
    ({"pole_pairs": 1.5}, {}, r"pole_pairs=1.5 must be a whole number"),
])
def test_bad_input_is_a_clear_error(params, kw, match):
    # Reference: the error names the actuator or the parameter and its value (DESIGN: bad input).
    with pytest.raises(SceneError, match=match):
        simulation({**MOTOR, **params}, **kw)


def test_missing_breakdown_torque_is_named():
    params = {"breakdown_slip": S_K}
    with pytest.raises(SceneError, match=r"vibro.motor.breakdown_torque_nm.*needs breakdown_torque_nm \[N m\]"):
        simulation(params)
