"""One grain of spheres (a clump) on the native particle engine (vibro.dem): on the kinematic
trough, and dropped flat onto a plane; with the material-point theory's velocity on the same
trough (vibro.references.point_theory). The trough: mu 0.5, beta 30 deg, 50 Hz, the grain's
spheres of radius 5 mm in units of it (``members``: rows x, y, z, radius)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.plugins.load import dem
from vibro.references import point_theory

BETA, MU, F = math.radians(30.0), 0.5, 50.0


def engine_scene(members: np.ndarray, count: int = 1, timestep: float = 2e-5, gravity: str = "0 0 -9.81",
                 walls: str = '<geom type="plane" size="1 1 1"/>', **config):
    """``count`` grains of ``members`` in vibro.dem on the trough body's ``walls`` (E = 1e7 Pa,
    e = 0.1, mu 0.5 unless ``config`` says otherwise): (model, data, the engine, the spheres)."""
    shape = dem.clump_config(members)
    values = {"count": count, "radius": 0.005, "density": 2500, "youngs_modulus": 1e7, "poisson": 0.3,
              "restitution": 0.1, "wall_restitution": 0.1, "friction": MU, "wall_friction": MU, **shape, **config}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in values.items())
    model = mujoco.MjModel.from_xml_string(f"""<mujoco><option timestep="{timestep}" integrator="Euler"
        gravity="{gravity}"/><extension><plugin plugin="vibro.dem"><instance name="grains">{entries}</instance>
        </plugin></extension><worldbody><body name="trough"><plugin instance="grains"/>{walls}</body></worldbody>
        </mujoco>""")
    data = mujoco.MjData(model)
    return model, data, dem.engine(model, data), np.array([float(v) for v in shape["clump"].split()]).reshape(-1, 4)


def grain_on_trough(members: np.ndarray, gamma: float, e: float = 0.1, youngs: float = 1e9,
                    timestep: float = 3e-6, **config) -> tuple[float, list[float]]:
    """One grain on the kinematic trough (mu 0.5, beta 30 deg, 50 Hz, throw number gamma, contact
    restitution e), settled 0.3 s, 10 periods of run-in, 30 timed: its mean velocity along the
    trough [m/s] and its tilt (the angle of its axis from the vertical) once a period [deg].
    ``config``: more engine config (rotation, tangential_cap)."""
    model, data, bed, spheres = engine_scene(members, timestep=timestep, youngs_modulus=youngs, restitution=e,
                                             wall_restitution=e, **config)
    bed.pos[0] = [0.0, 0.0, -0.005 * float((spheres[:, 2] - spheres[:, 3]).min())]
    bed.flag[:] = 3.0
    mujoco.mj_step(model, data, nstep=round(0.3 / timestep))         # settle 0.3 s
    amplitude = point_theory.amplitude_for_throw_number(gamma, F, BETA)
    omega = 2 * math.pi * F
    bed.frame_acceleration(amplitude=amplitude * omega**2 * np.array([math.cos(BETA), 0, math.sin(BETA)]),
                           omega=omega, phase=-omega * data.time)
    per_period = round(1 / F / model.opt.timestep)
    mujoco.mj_step(model, data, nstep=10 * per_period)
    x0, t0, tilts = bed.pos[0, 0], data.time, []
    for _ in range(30):
        mujoco.mj_step(model, data, nstep=per_period)
        q = bed.quat[0]
        tilts.append(math.degrees(2 * math.asin(min(1.0, math.hypot(q[1], q[2])))))
    return (bed.pos[0, 0] - x0) / (data.time - t0), tilts


def point_on_trough(gamma: float, e: float) -> float:
    """The material-point theory's velocity on the same trough, with restitution e and the Coulomb
    impulse at landing (vibro.references.point_theory.simulate_point) [m/s]."""
    amplitude = point_theory.amplitude_for_throw_number(gamma, F, BETA)
    return point_theory.simulate_point(amplitude, F, BETA, 0.0, MU, e=e).mean_velocity


def flat_drop(members: np.ndarray, e: float, youngs: float = 1e9, timestep: float = 3e-7,
              speed: float = 0.3, duration: float = 2e-3, **config) -> float:
    """The restitution of a grain that meets a plane flat at ``speed`` (no gravity, from 10 um
    above it): its speed after ``duration`` (past the impact, which lasts about 0.3 ms here)
    over its impact speed. ``config``: more engine config (limit_force)."""
    model, data, bed, spheres = engine_scene(members, timestep=timestep, gravity="0 0 0", youngs_modulus=youngs,
                                             restitution=e, wall_restitution=e, **config)
    bed.pos[0] = [0.0, 0.0, -0.005 * float((spheres[:, 2] - spheres[:, 3]).min()) + 1e-5]
    bed.vel[0] = [0.0, 0.0, -speed]
    mujoco.mj_step(model, data, nstep=round(duration / timestep))
    if not (bed.value("contacts") == 0 or abs(bed.vel[0, 2]) < 1e-3 * speed):
        raise RuntimeError(f"the grain is still in its impact after {duration} s")
    return float(bed.vel[0, 2]) / speed
