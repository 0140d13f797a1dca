"""The mapping of physical contact values to MuJoCo: restitution and friction angle.

References: the definition of the coefficient of restitution (rebound speed / impact speed,
so a dropped ball's successive apex heights fall by e^2), and Coulomb's law (a block on a
plate tilted by alpha slides once tan(alpha) > mu, then accelerates at g (sin a - mu cos a)).
Tolerances are the ones asked of the mapping: e within 10 %, the friction angle within 1 deg.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vibro.plugins.load import contact_law
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.validation import KINEMATIC_MUJOCO

from conftest import ROOT

DT = 2e-4
CONTACT_TIME = 10 * DT


def drop_apexes(restitution: float, height: float = 0.02, bounces: int = 2) -> list[float]:
    """Apex heights (above the resting height) of a 2 mm sphere dropped on a plane under gravity."""
    law = contact_law.ContactLaw(restitution, 0.5, CONTACT_TIME, DT)
    spec = mujoco.MjSpec()
    spec.option.timestep = DT
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC  # as the particle scenes (pyramidal: see contact_map)
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 1], priority=1, **law.geom_kwargs())
    ball = spec.worldbody.add_body(pos=[0, 0, 0.002 + height])
    ball.add_freejoint()
    ball.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.002, 0, 0], density=2500, **law.geom_kwargs())
    model = spec.compile()
    data = mujoco.MjData(model)
    apexes, rising = [], False
    for _ in range(int(2.0 / DT)):
        mujoco.mj_step(model, data)
        if data.qvel[2] > 0:
            rising = True
        elif rising and data.qvel[2] <= 0:
            apexes.append(float(data.qpos[2] - 0.002))
            rising = False
            if len(apexes) == bounces:
                break
    return apexes


@pytest.mark.parametrize("restitution", [0.3, 0.5, 0.8])
def test_dropped_ball_rebounds_with_the_restitution_asked(restitution):
    first, second = drop_apexes(restitution)
    # apex ratio = e^2 (definition of e); tolerance 10 % on e. Impact at 0.63 m/s from 20 mm.
    assert math.sqrt(first / 0.02) == pytest.approx(restitution, rel=0.10)
    if restitution >= 0.5:  # second impact at 0.3-0.5 m/s; for e = 0.3 it is at 0.18 m/s, where
        # gravity during the 2 ms collision takes a visible share of the rebound (e = 0.25)
        assert math.sqrt(second / first) == pytest.approx(restitution, rel=0.10)


@pytest.mark.parametrize("speed", [0.15, 1.0])
@pytest.mark.parametrize("pair", ["wall", "sphere"])
def test_restitution_holds_away_from_the_calibrating_collision(speed, pair):
    """The damping ratio is found at 0.3 m/s against a wall; other speeds and a sphere-sphere
    collision (reduced mass) must give the same e within 10 % (below ~0.1 m/s gravity acting
    during the collision lowers a wall rebound: a real effect of a finite contact time)."""
    for restitution in (0.3, 0.5, 0.9):
        zeta = contact_law.damping_ratio(restitution, CONTACT_TIME, DT)
        assert contact_law.rebound(zeta, CONTACT_TIME, DT, speed=speed, pair=pair) == pytest.approx(restitution, rel=0.10)


def test_plastic_contact_does_not_bounce():
    zeta = contact_law.damping_ratio(0.0, CONTACT_TIME, DT)
    assert contact_law.rebound(zeta, CONTACT_TIME, DT) < 0.02  # e = 0 asked: at most 0.01 aimed at


def slide_on_tilted_plate(tilt_deg: float, friction: float = 0.5, seconds: float = 0.5) -> float:
    """Travel [m] of one cube (cannot roll) along the kinematic trough tilted by tilt_deg, no vibration."""
    scene = load(ROOT / "scenes" / "trough_kinematic.xml", [
        *KINEMATIC_MUJOCO, "load.count=1", "load.shape=box", "load.radius_spread=0", f"load.wall_friction={friction}",
        "load.restitution=0", "load.wall_restitution=0", "load.settle_s=0.1", "load.feed=batch",
        "load.fill_start_m=0.05", "load.fill_length_m=0.02", "drive.amplitude_m=0", f"drive.tilt_deg={tilt_deg}",
        # e = 0 needs 10 steps per collision (the contact's time constant must span two steps)
        f"sim.timestep_s={DT}", f"load.contact_time_s={CONTACT_TIME}", "sim.integrator=implicitfast"])
    sim = Simulation(scene)
    rec = sim.run(seconds)
    x = np.asarray(scene.force("load").snap_x)[:, 0]
    assert rec.has("load.velocity_m_s")
    return float(x[-1] - x[0])


def test_block_sticks_below_and_slides_above_the_friction_angle():
    angle = math.degrees(math.atan(0.5))  # friction angle of mu = 0.5: 26.57 deg
    below = slide_on_tilted_plate(angle - 1.0)
    above = slide_on_tilted_plate(angle + 1.0)
    assert abs(below) < 0.002   # holds (at most slow creep of the soft contact) 1 deg below
    assert above > 0.01         # slides 1 deg above
    # the sliding friction: mu from the acceleration, s = a t^2 / 2, a = g (sin a - mu cos a);
    # within 10 % (1 deg above the friction angle a is only 0.19 m/s^2, so this is sensitive)
    tilt = math.radians(angle + 1)
    mu = (math.sin(tilt) - 2 * above / (9.81 * 0.5**2)) / math.cos(tilt)
    assert mu == pytest.approx(0.5, rel=0.10)
