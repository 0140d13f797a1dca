"""What the bed does to the machine (vibro.analysis.apparent_mass, bench/checks/dem_machines.py): the
load's force on the trough on both engines, and the bed's apparent mass from that force and the
trough's motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibro.analysis import apparent_mass
from vibro.core.machine import bulk_load
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.validation import KINEMATIC_MUJOCO

from conftest import ROOT

KINEMATIC = ROOT / "scenes" / "trough_kinematic.xml"
STILL = ["drive.amplitude_m=0", "load.count=60", "load.fill_length_m=0.05", "trough.length_m=0.08",
         "load.settle_s=0.2"]
ENGINES = {"mujoco": list(KINEMATIC_MUJOCO), "dem": ["load.engine=dem", "sim.timestep_s=7.4074074e-5"]}


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("VIBRO_CACHE", str(tmp_path))


@pytest.mark.parametrize("engine", list(ENGINES))
def test_a_bed_at_rest_presses_on_the_trough_with_its_weight(engine):
    # reference: statics, the bed's weight M g straight down (1 %): the engine's reaction on its
    # walls, or minus MuJoCo's constraint forces on the particles
    scene = load(KINEMATIC, STILL + ENGINES[engine])
    sim = Simulation(scene, frame_rate_hz=0)
    model_load = bulk_load(scene)
    forces = []
    sim.run(0.05, watch=(1, lambda d: forces.append(model_load.bed.force_on_trough(d))))
    force = np.mean(forces[-100:], axis=0)
    weight = model_load.total_mass * 9.81
    assert force[2] == pytest.approx(-weight, rel=0.01)
    assert abs(force[0]) < 0.01 * weight and abs(force[1]) < 0.01 * weight


@pytest.mark.parametrize("lag", [0.0, 2e-4])
def test_a_glued_bed_has_an_apparent_mass_of_one(lag):
    # reference: a bed glued to the trough takes F = -M (a - g) from it, so F1 = M w^2 X1:
    # apparent mass 1 + 0i along the drive (1e-9), with the force sampled `lag` earlier
    mass, frequency, amplitude = 0.5, 50.0, 4e-4
    w = 2 * math.pi * frequency
    drive = np.array([math.cos(0.4), 0.0, math.sin(0.4)])
    t = np.arange(0, 0.4, 1e-4)
    point = np.array([0.1, 0.0, 0.02]) + amplitude * np.sin(w * t)[:, None] * drive
    accel = -w**2 * amplitude * np.sin(w * (t - lag))[:, None] * drive
    force = -mass * (accel - np.array([0.0, 0.0, -9.81]))
    samples = np.column_stack([t, point, force])
    out = apparent_mass.apparent_mass(samples, lag, frequency, mass)
    assert out["drive"][0] == pytest.approx(1.0, abs=1e-9)
    assert out["drive"][1] == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(out["drive_direction"], drive, atol=1e-9)
    assert out["drive_double_amplitude_mm"] == pytest.approx(2e3 * amplitude, rel=1e-9)


def test_the_feeder_model_gives_the_shift_of_an_added_mass():
    # reference: a real added mass Ma on the trough lowers the two-mass working mode to
    # f0 sqrt((1/(m1 + Ma) + 1/m2) / (1/m1 + 1/m2)) (closed form, 1e-12); a bed that is not there
    # changes nothing
    def rows(ma: float) -> dict:
        run = {"apparent_mass_drive_re": ma, "apparent_mass_drive_im": 0.0, "trough_double_amplitude_mm": 1.0,
               "harmonic_double_amplitude_mm": 1.0,
               "apparent_mass": {"load_mass_kg": 1.0, "frequency_hz": 50.0, "exciter_force_harmonic_n": 10.0}}
        return {"mujoco": [dict(run, apparent_mass_drive_re=0.0)], "dem": [run]}

    out = apparent_mass.machine_model("feeder", rows(0.5))
    m1, m2, f0 = apparent_mass.FEEDER_TROUGH_KG, apparent_mass.FEEDER_REACTIVE_KG, apparent_mass.FEEDER_MODE_HZ
    expected = f0 * (math.sqrt((1 / (m1 + 0.5) + 1 / m2) / (1 / m1 + 1 / m2)) - 1)
    assert out["resonance_shift_hz"]["dem"] == pytest.approx(expected, rel=1e-12)
    assert out["resonance_shift_hz"]["mujoco"] == 0.0
    # below its working mode, a heavier trough comes nearer resonance: more amplitude
    assert out["amplitude_over_mujoco_model"]["dem"] > 1.0


def free_flight(engine: str, dt: float, field) -> tuple[np.ndarray, np.ndarray]:
    """One sphere that touches nothing, without gravity, in the inertial field ``field(t)`` of a
    trough frame, stepped by ``engine`` (vibro.dem, or a MuJoCo free body pushed by
    qfrc_applied): data.time and the velocity after each step, 0.4 s."""
    import mujoco

    from vibro.plugins.load import dem

    if engine == "dem":
        xml = f"""<mujoco><option timestep="{dt}" gravity="0 0 0"/>
          <extension><plugin plugin="vibro.dem"><instance name="load"><config key="count" value="1"/>
            <config key="radius" value="0.01"/><config key="fill" value="-0.02 -0.02 0.5 0.02 0.02 0.6"/>
          </instance></plugin></extension>
          <worldbody><body name="trough"><plugin instance="load"/><geom type="plane" size="1 1 1"/></body>
          </worldbody></mujoco>"""
    else:
        xml = f"""<mujoco><option timestep="{dt}" gravity="0 0 0" integrator="Euler"/><worldbody>
          <body pos="0 0 0.5"><freejoint/><geom type="sphere" size="0.002" mass="1e-4"/></body>
          </worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    bed = dem.engine(model, data) if engine == "dem" else None
    if bed is not None:
        bed.frame_acceleration(*field(None))
    times, velocity = [], []
    for _ in range(round(0.4 / dt)):
        if bed is None:
            data.qfrc_applied[:3] = model.body_mass[1] * field(data.time)
        mujoco.mj_step(model, data)
        times.append(data.time)
        velocity.append(np.array(bed.vel[0] if bed is not None else data.qvel[:3]))
    return np.array(times), np.array(velocity)


@pytest.mark.parametrize("engine,dt", [("dem", 1e-4), ("dem", 2.5e-4), ("mujoco", 2.5e-4)])
def test_a_bed_in_free_flight_has_no_apparent_mass_on_the_kinematic_trough(engine, dt):
    # reference: a bed that touches nothing takes no force from the trough: apparent mass 0 + 0i
    # (closed form). Both engines step the velocity first (v_n+1 = v_n + a(t_n) dt), so the
    # velocity after a step is the step's middle's: taken so (bench/peers/load_reaction.py), the
    # apparent mass is 0 to (w dt)^2 (1e-3); stamped at the step's end, its damping part comes
    # out w dt/2 too small (5 %)
    frequency = 50.0
    w, amplitude = 2 * math.pi * frequency, 4e-4
    drive = np.array([math.cos(0.5), 0.0, math.sin(0.5)])

    def field(t):   # the trough moves s = A sin(w t) d: the inertial field -s'' = A w^2 sin(w t) d
        if t is None:   # vibro.dem's form: a0, a1, omega, phase of a0 + a1 sin(omega t + phase)
            return (0.0, 0.0, 0.0), amplitude * w**2 * drive, w, 0.0
        return amplitude * w**2 * math.sin(w * t) * drive

    t, v = free_flight(engine, dt, field)
    s = amplitude * np.sin(w * t)
    stepped = apparent_mass.bed_reaction(t, v, s, dt, drive, frequency, velocity_lag=dt / 2)
    assert stepped["drive"] == pytest.approx([0.0, 0.0], abs=1e-3)
    stamped = apparent_mass.bed_reaction(t, v, s, dt, drive, frequency)
    assert stamped["drive"][1] == pytest.approx(w * dt / 2, rel=0.05)   # less damping than there is
