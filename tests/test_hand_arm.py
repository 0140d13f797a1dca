"""Hand-arm vibration of a hand-held tool (seed 002, ISO 10068 structure): model checks."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest

from conftest import ROOT
from vibro.errors import SceneError
from vibro.references.hand_arm_model import (AXES, ISO10068_FREQUENCIES_HZ, ISO10068_IMPEDANCE_N_S_M, driving_point_impedance,
                            handle_jacobian, natural_frequencies_hz, read_parameters, receptance, scene_matrices)
from vibro.core.modes import linearize
from vibro.core.harmonics import harmonic
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "impact_drill_hand_arm.xml"
PARAMETERS = ROOT / "mjcf" / "hand_arm_parameters.toml"
HANDS = (("rear", "rear_handle"), ("front", "front_handle"))


def reference(scene):
    """[M], [C], [K] assembled directly from the parameter file and the tool's data (numpy), the
    generalized force of a unit force along the spindle at the chuck, and the rear handle's map."""
    mass, damping, stiffness, joints = scene_matrices(scene)
    assert joints == ["tool_x", "tool_y", "tool_z", "tool_rx", "tool_ry", "tool_rz"]
    force = np.zeros(len(mass))
    force[:6] = handle_jacobian(scene.model.site("chuck").pos)[2]
    return mass, damping, stiffness, force, handle_jacobian(scene.model.site("rear_handle").pos)


def mujoco_linear(scene):
    """MuJoCo's M, C, K of the compiled scene, in the same coordinates as ``reference``: the tool's
    6 dofs, then per hand and axis the arm masses' absolute displacements (MuJoCo's are relative)."""
    m = scene.model
    mass, stiffness, damping = linearize(m, m.qpos0.copy())
    to_mujoco = np.zeros((m.nv, m.nv))            # MuJoCo dofs = T @ absolute coordinates
    to_mujoco[:6, :6] = np.eye(6)
    column = 6
    for hand, _ in HANDS:
        for axis in AXES:
            previous = None
            for j in (0, 1, 2):
                jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{hand}_{axis}_m{j}")
                if jid < 0:
                    continue
                dof = m.jnt_dofadr[jid]
                to_mujoco[dof, column] = 1.0
                if previous is not None:
                    to_mujoco[dof, column - 1] = -1.0      # relative = own absolute - parent's
                previous, column = dof, column + 1
    t = to_mujoco
    return t.T @ mass @ t, t.T @ damping @ t, t.T @ stiffness @ t


@functools.lru_cache(maxsize=None)
def scene():
    return load(SCENE)


def test_the_mujoco_model_equals_the_matrix_model():
    # Reference: the model assembled directly from seed 002's structure (eq. A-C, 9-14 with the
    # handle's rigid-body displacement of eq. 2-7) and the same parameter file, numpy. The
    # undamped natural frequencies and the rear handle's receptance to a harmonic force along the
    # spindle over 5-500 Hz agree within 1e-3 relative (seen: 1e-7, the finite differences of
    # vibro.core.modes.linearize).
    s = scene()
    mass, damping, stiffness, force, rear = reference(s)
    m_mj, c_mj, k_mj = mujoco_linear(s)
    ours, theirs = natural_frequencies_hz(m_mj, k_mj), natural_frequencies_hz(mass, stiffness)
    assert len(ours) == len(theirs) == s.model.nv == 22
    assert ours == pytest.approx(theirs, rel=1e-3, abs=1e-3)
    assert theirs[0] > 2.0            # no free rigid-body mode: the grip holds the tool in all six dofs
    freqs = np.geomspace(5.0, 500.0, 60)
    ref = receptance(mass, damping, stiffness, force, freqs)[:, :6] @ rear.T
    got = receptance(m_mj, c_mj, k_mj, force, freqs)[:, :6] @ rear.T
    assert np.max(np.abs(got - ref) / np.abs(ref).max(axis=1, keepdims=True)) < 1e-3


@pytest.mark.parametrize("frequency_hz", [23.3, 200.0])
def test_time_stepping_gives_the_frequency_response(frequency_hz):
    # Reference: the steady amplitude of the rear handle along the spindle under a 1 N harmonic
    # force at the chuck, from the matrix model's receptance. Time stepping (implicitfast,
    # dt = 1e-5 s) gives it within 1 % (seen: -0.25 % at 23.3 Hz, -0.4 % at 200 Hz, growing
    # linearly with dt: the integrator's first-order error).
    s = load(SCENE, ["drill.pulse_amplitude_n=0", "drill.amplitude_n=1", f"drill.frequency_hz={frequency_hz}"])
    mass, damping, stiffness, force, rear = reference(s)
    expected = abs((rear @ receptance(mass, damping, stiffness, force, [frequency_hz])[0, :6])[2])
    record = Simulation(s, frame_rate_hz=0).run(2.0)
    part = record.time > 1.2
    amplitude = abs(harmonic(record["rear.handle_z_m"][part], s.model.opt.timestep, frequency_hz))
    assert amplitude == pytest.approx(expected, rel=0.01)


def test_handle_displacement_is_the_rigid_body_motion():
    # Reference: seed 002 eq. 4-6 in their linear form, W_RY = y - d phi_x + f phi_z,
    # W_LZ = z + e phi_x + a phi_y, W_LX = x - c phi_y - e phi_z, which hold with the handle
    # offsets r_R = (f, -b, d), r_L = (-a, e, -c) (eq. 10 uses the same lever arms); and MuJoCo's
    # own kinematics: for a small tool motion the handle site moves by the contact tendon's
    # length within O(phi^2) (1e-8 m at 1e-4 rad).
    f, b, d, a, e, c = 0.13, 0.09, 0.07, 0.11, 0.05, 0.10
    px, py, pz = 0.3, -0.7, 0.5
    x, y, z = 1.0, 2.0, 3.0
    motion = np.array([x, y, z, px, py, pz])
    rear, left = handle_jacobian(np.array([f, -b, d])), handle_jacobian(np.array([-a, e, -c]))
    assert rear[1] @ motion == pytest.approx(y - d * px + f * pz, rel=1e-12)
    assert left[2] @ motion == pytest.approx(z + e * px + a * py, rel=1e-12)
    assert left[0] @ motion == pytest.approx(x - c * py - e * pz, rel=1e-12)

    m = scene().model
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    rest = {site: data.site_xpos[m.site(site).id].copy() for _, site in HANDS}
    tool = [m.joint(n).qposadr[0] for n in ("tool_x", "tool_y", "tool_z", "tool_rx", "tool_ry", "tool_rz")]
    data.qpos[tool] = [2e-4, -1e-4, 3e-4, 1e-4, -2e-4, 1.5e-4]
    mujoco.mj_forward(m, data)
    for hand, site in HANDS:
        moved = data.site_xpos[m.site(site).id] - rest[site]
        lengths = [data.ten_length[m.tendon(f"{hand}_{axis}_contact").id] for axis in AXES]
        assert np.max(np.abs(moved - lengths)) < 1e-7


def test_parameter_sets_give_a_hand_arm_impedance():
    # Reference: ISO 10068:2012 Annex A, the driving-point impedance of the hand-arm (mean and
    # lower/upper limits at the one-third-octave frequencies 10-500 Hz; vibro.references.hand_arm_model holds
    # the table). x (Dong et al. 2013, the 5-dof model proposed for ISO 10068) follows the x_h
    # mean within 20 % and lies inside the band everywhere; y (the placeholder, fitted to the
    # y_h mean) within 15 % and inside the band; z (Dong et al. 2007, grip + push: its own
    # subjects, not ISO's) within 40 % of the mean, up to 20 % above the upper limit at
    # 31.5-50 Hz and 25 % below the lower one at 10 Hz.
    freqs = np.array(ISO10068_FREQUENCIES_HZ, dtype=float)
    sets = read_parameters(PARAMETERS)
    for axis, (tol, over, under) in {"x": (0.20, 0.0, 0.0), "y": (0.15, 0.0, 0.0), "z": (0.40, 0.20, 0.25)}.items():
        iso = {k: np.array(v, dtype=float) for k, v in ISO10068_IMPEDANCE_N_S_M[axis].items()}
        z = np.abs(driving_point_impedance(sets[axis], freqs))
        assert np.max(np.abs(z / iso["mean"] - 1.0)) < tol, axis
        assert np.all(z <= iso["upper"] * (1.0 + over)) and np.all(z >= iso["lower"] * (1.0 - under)), axis
    assert sets["y"].status == "placeholder" and sets["x"].status == "published"


def test_a_bad_parameter_file_names_file_set_key_and_value(tmp_path):
    text = PARAMETERS.read_text()
    cases = {
        "k3_n_m = 4000.0": ("k3_n_m = -4000.0", "[x] k3_n_m = -4000.0 must be a number >= 0"),
        'status = "placeholder"': ('status = "guess"', "[y] status = 'guess'"),
        "m2_kg = 0.0820": ("", "[z] lacks m2_kg"),
    }
    for old, (new, message) in cases.items():
        bad = tmp_path / "bad.toml"
        bad.write_text(text.replace(old, new, 1))
        with pytest.raises(SceneError) as err:
            read_parameters(bad)
        assert str(bad) in str(err.value) and message in str(err.value)
    with pytest.raises(SceneError, match="no such hand-arm parameter file"):
        load(SCENE, ["rear.parameters=missing.toml"])


@functools.lru_cache(maxsize=None)
def run() -> tuple[dict, object]:
    return simulate(scene(), 1.0)


def test_the_impulses_fade_along_the_arm():
    # Reference: seed 002 section 5 (Fig. 12-15): the handle's acceleration is "sinusoidal with a
    # few impulse events", peaks above 120 m/s^2, and "following the path of reference points
    # from the device ... the vibration load decreases. At the same time, the phenomena related to
    # the impulse nature of the device's operation disappear". Checked along the spindle (z) for
    # both hands: peak acceleration falls from the handle to m2 and m1 (each by > 25 %), the crest
    # factor (peak / RMS) too, and the handle's RMS acceleration is the largest of its arm.
    summary, record = run()
    part = record.time >= summary["evaluated_from_s"]
    for hand, _ in HANDS:
        peak = [np.max(np.abs(record[f"{hand}.{p}_z_m_s2"][part])) for p in ("handle", "m2", "m1")]
        rms = [summary["rms"][f"{hand}.{p}"]["acceleration_m_s2"]["z"] for p in ("handle", "m2", "m1")]
        crest = [p / r for p, r in zip(peak, rms)]
        assert peak[0] > 1.33 * peak[1] > 1.33 ** 2 * peak[2]
        assert crest[0] > crest[1] > crest[2]
        assert rms[0] == max(rms)
    assert max(np.max(np.abs(record[f"{h}.handle_z_m_s2"])) for h, _ in HANDS) > 100.0


def test_summary_keys_and_daily_exposure():
    # Reference: ISO 5349-1 / 2002/44/EC: a_hv = sqrt(sum of a_hw^2), A(8) = a_hv sqrt(T / 8 h)
    # with T = exposure.hours (2 h in the scene); A(8) reaches 2.5 m/s^2 after 8 h (2.5 / a_hv)^2.
    summary, _ = run()
    assert list(summary["rms"]) == ["rear.handle", "rear.m2", "rear.m1", "rear.m0",
                                    "front.handle", "front.m2", "front.m1", "front.m0"]
    for hand, _ in HANDS:
        weighted = summary["weighted_acceleration_m_s2"][hand]
        total = math.sqrt(sum(weighted[a] ** 2 for a in AXES))
        assert summary["vibration_total_value_m_s2"][hand] == pytest.approx(total, rel=1e-12)
        assert summary["a8_m_s2"][hand] == pytest.approx(total * math.sqrt(2.0 / 8.0), rel=1e-12)
    verdict = summary["exposure_assessment"]
    worst = summary["vibration_total_value_m_s2"][verdict["hand"]]
    assert verdict["hours_to_action_value"] == pytest.approx(8.0 * (2.5 / worst) ** 2, rel=1e-12)
    assert verdict["a8_m_s2"] == max(summary["a8_m_s2"].values())


def test_impact_forcing_is_a_sine_plus_a_pulse_train():
    # Reference: seed 002 section 5 as we read it: 90 N sin(2 pi 23.3 t) plus 270 N pulses,
    # period 0.01 s, 1 % of it long. Over 1 s (100 periods of the pulses; the sine's 23.3
    # periods leave a remainder of at most 90 N / (pi 23.3 Hz) / 1 s = 1.2 N s): the pulses'
    # impulse is 270 N x 0.1 ms x 100 = 2.7 N s, and every pulse lasts 10 steps of 1e-5 s.
    summary, record = run()
    force = record["drill.force_n"]
    t = record.time
    pulses = force - 90.0 * np.sin(2 * math.pi * 23.3 * t)
    assert np.all((np.abs(pulses) < 1e-9) | (np.abs(pulses - 270.0) < 1e-9))
    on = np.abs(pulses - 270.0) < 1e-9
    starts = np.flatnonzero(on[1:] & ~on[:-1]) + 1
    assert len(starts) + int(on[0]) == 100
    assert np.sum(on) * 1e-5 * 270.0 == pytest.approx(2.7, rel=1e-9)
