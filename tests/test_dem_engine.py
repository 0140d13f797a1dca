"""The native particle engine (vibro.dem) against closed forms: Hertz impacts, the oblique impact
in gross sliding, a sphere on an incline, momentum and energy conservation, and its state."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vibro.plugins.load import dem

E, NU, RHO, R = 1e7, 0.3, 2500.0, 0.002   # the LIGGGHTS peer's material (bench/peers/README.md)
G = 9.81


def scene(count: int, walls: str, config: dict | None = None, timestep: float = 1e-6, gravity: str = "0 0 0",
          joint: str = "", inertial: str = "", assets: str = "") -> mujoco.MjModel:
    keys = {"radius": R, "youngs_modulus": E, "poisson": NU, "density": RHO, **(config or {})}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in keys.items())
    xml = f"""<mujoco><option timestep="{timestep}" integrator="Euler" gravity="{gravity}"/>
      <asset>{assets}</asset>
      <extension><plugin plugin="vibro.dem"><instance name="load">
        <config key="count" value="{count}"/>{entries}
      </instance></plugin></extension>
      <worldbody><body name="trough">{joint}{inertial}<plugin instance="load"/>{walls}</body></worldbody>
    </mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


FAR_PLANE = '<geom type="plane" size="1 1 1" pos="0 0 -1"/>'


def head_on(restitution: float, speed: float, limit_force: str = "off"):
    """Two equal spheres meeting at ``speed``: (restitution measured, contact duration)."""
    model = scene(2, FAR_PLANE, {"restitution": restitution, "limit_force": limit_force})
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.pos[:] = [[-1.0005 * R, 0, 0], [1.0005 * R, 0, 0]]
    bed.vel[:] = [[speed / 2, 0, 0], [-speed / 2, 0, 0]]
    start = None
    for _ in range(200_000):
        mujoco.mj_step(model, data)
        touching = bed.contacts[0] > 0
        if touching and start is None:
            start = data.time
        if start is not None and not touching:
            return (bed.vel[1, 0] - bed.vel[0, 0]) / speed, data.time - start
    raise AssertionError("the spheres never separated")


@pytest.mark.parametrize("speed", [0.1, 1.0])
def test_elastic_impact_lasts_the_hertz_time(speed):
    # reference: Hertz's duration of an elastic impact, t = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
    # (Johnson, Contact Mechanics, 1985, eq. 11.24); tolerance 1 % (the issue's)
    e, duration = head_on(1.0, speed)
    assert e == pytest.approx(1.0, abs=1e-4)
    assert duration == pytest.approx(dem.hertz_time(R, RHO, E, NU, speed), rel=0.01)


@pytest.mark.parametrize("restitution", [0.9, 0.5, 0.1])
@pytest.mark.parametrize("speed", [0.1, 1.0])
def test_restitution_is_the_one_asked_at_any_speed(restitution, speed):
    # reference: the restitution asked, mapped to a damping as LIGGGHTS's hertz model does
    # (beta = ln e / sqrt(ln^2 e + pi^2)); Hertz damping ~ dn^(1/4) makes e independent of the
    # speed (Tsuji et al. 1992); tolerance 1 % (the issue's)
    e, _ = head_on(restitution, speed)
    assert e == pytest.approx(restitution, rel=0.01)


def oblique(mu: float, e: float, vn: float, vt: float, limit_force: str = "off"):
    """A sphere hitting a plane with normal speed vn and tangential speed vt: after the impact
    (normal speed, tangential speed, spin, normal impulse / mass)."""
    model = scene(1, '<geom type="plane" size="1 1 1"/>', {"restitution": e, "wall_restitution": e,
                                                            "friction": mu, "wall_friction": mu,
                                                            "limit_force": limit_force})
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.pos[0] = [0, 0, 1.0005 * R]
    bed.vel[0] = [vt, 0, -vn]
    magnitude = 0.0
    for _ in range(100_000):
        mujoco.mj_step(model, data)
        magnitude += abs(bed.wall_normal[0]) * model.opt.timestep
        if bed.vel[0, 2] > 0 and bed.contacts[0] == 0:
            return bed.vel[0, 2], bed.vel[0, 0], bed.omega[0, 1], magnitude / bed.mass[0]
    raise AssertionError("the sphere never left the plane")


@pytest.mark.parametrize("e", [1.0, 0.5])
def test_oblique_impact_in_gross_sliding(e):
    # reference: a sphere that slides through the whole impact (tangential speed above
    # 3.5 mu (1 + e) vn: Maw, Barber & Fawcett 1976, Thornton et al. 2013's regime of gross
    # sliding) gets the tangential impulse mu * (normal impulse): vt' = vt - mu J/m and
    # w' = 5/2 mu J/(m r); rigid-body theory gives J/m = (1 + e) vn. Tolerance 1 %.
    # With e < 1 the normal force of LIGGGHTS's law turns slightly tensile at the end of the
    # contact (no cut-off, its default) and the Coulomb limit takes |Fn|: there J/m is the
    # measured integral of |Fn| (7 % above (1 + e) vn at e = 0.5, docs/validation/dem_engine.md).
    mu, vn, vt = 0.3, 0.2, 0.5
    normal, tangential, spin, impulse = oblique(mu, e, vn, vt)
    assert normal == pytest.approx(e * vn, rel=0.01)
    if e == 1.0:
        assert impulse == pytest.approx((1 + e) * vn, rel=1e-3)
    assert tangential == pytest.approx(vt - mu * impulse, rel=0.01)
    assert spin == pytest.approx(2.5 * mu * impulse / R, rel=0.01)


@pytest.mark.parametrize("restitution", [0.9, 0.5, 0.1])
@pytest.mark.parametrize("speed", [0.1, 1.0])
def test_a_normal_force_that_cannot_pull_rebounds_as_its_equation_of_motion_says(restitution, speed):
    # reference: with limit_force=on (LIGGGHTS's limitForce on) the spheres part where the damped
    # Hertz force m x'' = -(kn x + gn x') would turn tensile, at the speed they have then:
    # dem.hertz_rebound, that equation integrated by scipy to 1e-10 (e = 0.5 -> 0.550,
    # e = 0.1 -> 0.253; a flat grain's landing in both codes, tests/test_dem_clumps.py, agrees
    # with it to 0.7 % in LIGGGHTS 3.8). 1 % (the issue's).
    expected = dem.hertz_rebound(dem.damping_beta(restitution), limit_force=True)
    e, _ = head_on(restitution, speed, limit_force="on")
    assert e == pytest.approx(expected, rel=0.01)
    if restitution < 0.9:
        assert expected > 1.09 * restitution     # the limit matters here


def test_a_normal_force_that_cannot_pull_gives_the_rigid_body_impulse():
    # reference: rigid-body theory in gross sliding (as test_oblique_impact_in_gross_sliding):
    # the normal impulse J/m = (1 + e') vn and the tangential one mu J/m, where e' is the
    # rebound; with limit_force=on the normal force never pulls, so J is the integral of Fn
    # itself (with it off the tensile end adds 7 % to the integral of |Fn|). 1e-3 on J, 1 % on
    # the rest.
    mu, e, vn, vt = 0.3, 0.5, 0.2, 0.5
    normal, tangential, spin, impulse = oblique(mu, e, vn, vt, limit_force="on")
    assert normal == pytest.approx(dem.hertz_rebound(dem.damping_beta(e), limit_force=True) * vn, rel=0.01)
    assert impulse == pytest.approx(vn + normal, rel=1e-3)
    assert tangential == pytest.approx(vt - mu * impulse, rel=0.01)
    assert spin == pytest.approx(2.5 * mu * impulse / R, rel=0.01)


def test_the_equation_of_motion_gives_the_restitution_asked_without_the_limit():
    # reference: LIGGGHTS's mapping beta(e) (dem.damping_beta) is exact for the damped Hertz
    # contact gn ~ dn^(1/4) (Tsuji et al. 1992: e depends on beta alone); the integration
    # returns e to 1e-6
    for e in (0.9, 0.5, 0.1):
        assert dem.hertz_rebound(dem.damping_beta(e)) == pytest.approx(e, rel=1e-6)
    assert dem.hertz_rebound(-1.2) == 0.0          # overdamped: it never lets go
    assert dem.hertz_rebound(0.0, limit_force=True) == pytest.approx(1.0, rel=1e-6)   # undamped: it never pulls


def test_oblique_impact_near_normal_does_not_slide_through():
    # reference (rigid-body bound): below 3.5 mu (1 + e) vn the contact sticks before it ends,
    # so the rebound keeps more tangential speed than gross sliding would leave it and less
    # than it came with, and it spins less than 5/2 mu (1 + e) vn / r
    mu, e, vn, vt = 0.5, 0.5, 0.2, 0.05
    _, tangential, spin, _ = oblique(mu, e, vn, vt)
    assert vt - mu * (1 + e) * vn < tangential < vt
    assert 0 < spin < 2.5 * mu * (1 + e) * vn / R


def incline(angle_deg: float, friction: float, rolling: float = 0.0, duration: float = 0.3, rotation: str = "free"):
    """A sphere released on a plane tilted by angle: (acceleration along the slope [m/s^2],
    travel [m], spin [rad/s])."""
    a = math.radians(angle_deg)
    quat = f"{math.cos(a / 2)} 0 {math.sin(a / 2)} 0"       # tilted about y: +x runs downhill
    model = scene(1, f'<geom type="plane" size="1 1 1" quat="{quat}"/>',
                  {"restitution": 0.1, "wall_restitution": 0.1, "friction": friction, "wall_friction": friction,
                   "rolling_friction": rolling, "wall_rolling_friction": rolling, "rotation": rotation},
                  timestep=2e-5, gravity=f"0 0 {-G}")
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    normal = np.array([math.sin(a), 0, math.cos(a)])          # the plane's z axis
    downhill = np.array([math.cos(a), 0, -math.sin(a)])
    bed.pos[0] = normal * R * 0.9999
    times, travel = [], []
    for _ in range(int(duration / model.opt.timestep)):
        mujoco.mj_step(model, data)
        times.append(data.time)
        travel.append(float(bed.pos[0] @ downhill))
    times, travel = np.array(times), np.array(travel)
    late = times > 0.05                                      # after the landing transient
    acceleration = 2.0 * np.polyfit(times[late], travel[late], 2)[0]
    return acceleration, travel[-1] - travel[late][0], float(bed.omega[0, 1])


def test_sphere_rolls_on_a_gentle_incline():
    # reference: rolling without slip for tan(alpha) <= 3.5 mu, a = 5/7 g sin(alpha) (rigid
    # body, solid sphere); tolerance 1 %
    acceleration, _, _ = incline(10.0, 0.5)
    assert acceleration == pytest.approx(5.0 / 7.0 * G * math.sin(math.radians(10.0)), rel=0.01)


def test_sphere_slides_on_a_steep_incline():
    # reference: slipping for tan(alpha) > 3.5 mu, a = g (sin(alpha) - mu cos(alpha)); 1 %
    mu = 0.1
    angle = 30.0                              # tan 30 deg = 0.577 > 3.5 * 0.1
    acceleration, _, _ = incline(angle, mu)
    a = math.radians(angle)
    assert acceleration == pytest.approx(G * (math.sin(a) - mu * math.cos(a)), rel=0.01)


def test_a_sphere_that_cannot_turn_sticks_or_slides_as_a_block():
    # reference: a particle that does not rotate (rotation=locked) is a block: it sticks while
    # tan(alpha) <= mu and slides with a = g (sin(alpha) - mu cos(alpha)) beyond; 1 %, and it
    # keeps no spin. At 10 deg and mu 0.5 a free sphere rolls at 5/7 g sin(alpha) instead.
    _, travel, spin = incline(10.0, 0.5, rotation="locked")
    assert abs(travel) < 1e-6 and spin == 0.0
    a = math.radians(30.0)
    acceleration, _, spin = incline(30.0, 0.3, rotation="locked")
    assert acceleration == pytest.approx(G * (math.sin(a) - 0.3 * math.cos(a)), rel=0.01)
    assert spin == 0.0


def test_an_unknown_rotation_is_refused():
    with pytest.raises(ValueError, match="plugin->init failed"):
        scene(1, FAR_PLANE, {"rotation": "tumbling"})


def test_an_unknown_limit_force_is_refused():
    with pytest.raises(ValueError, match="plugin->init failed"):
        scene(1, FAR_PLANE, {"limit_force": "yes"})


def test_rolling_resistance_holds_a_sphere_below_its_angle():
    # reference: constant rolling torque mu_r r N (cdt) holds a sphere while tan(alpha) < mu_r;
    # above it the sphere rolls with a = 5/7 g (sin(alpha) - mu_r cos(alpha)); 2 % (the
    # constant-torque model flips its sign as the spin crosses zero)
    mu_r = 0.1
    _, travel, _ = incline(math.degrees(math.atan(0.5 * mu_r)), 0.5, mu_r)
    assert abs(travel) < 0.01 * R
    angle = math.degrees(math.atan(2.0 * mu_r))
    acceleration, _, _ = incline(angle, 0.5, mu_r)
    a = math.radians(angle)
    assert acceleration == pytest.approx(5.0 / 7.0 * G * (math.sin(a) - mu_r * math.cos(a)), rel=0.02)


def box_of_planes(half: float) -> str:
    """A closed box of five planes (floor and four walls, normals inward) and a lid."""
    faces = [("0 0 -{h}", "1 0 0 0"), ("0 0 {h}", "0 1 0 0"),
             ("-{h} 0 0", "0.7071068 0 0.7071068 0"), ("{h} 0 0", "0.7071068 0 -0.7071068 0"),
             ("0 -{h} 0", "0.7071068 -0.7071068 0 0"), ("0 {h} 0", "0.7071068 0.7071068 0 0")]
    return "".join(f'<geom type="plane" size="1 1 1" pos="{p.format(h=half)}" quat="{q}"/>' for p, q in faces)


def closed_box(half: float) -> str:
    """Six boxes 1 mm thick closing the cube of half-width ``half`` about the body's origin."""
    return "".join(f'<geom type="box" size="{s}" pos="{p}"/>' for s, p in [
        (f"{half} {half} 0.001", f"0 0 {-half - 0.001}"), (f"{half} {half} 0.001", f"0 0 {half + 0.001}"),
        (f"0.001 {half} {half}", f"{-half - 0.001} 0 0"), (f"0.001 {half} {half}", f"{half + 0.001} 0 0"),
        (f"{half} 0.001 {half}", f"0 {-half - 0.001} 0"), (f"{half} 0.001 {half}", f"0 {half + 0.001} 0")])


def test_free_trough_and_bed_conserve_momentum():
    # reference: Newton's third law; the reaction of every wall contact goes onto the trough
    # (a free body, no gravity): total linear momentum constant to 1e-9 of the bed's momentum
    half = 0.01
    model = scene(32, closed_box(half), {"restitution": 0.5, "friction": 0.5, "fill": f"{-half} {-half} {-half} {half} {half} {half}"},
                  timestep=2e-5, joint='<freejoint/>')
    data = mujoco.MjData(model)
    drift, exchanged, scale = momentum_drift(model, data)
    assert exchanged > 0.01 * scale                       # the walls were hit
    assert drift < 1e-9 * scale


def test_two_threads_share_the_walls_and_conserve_momentum():
    # with threads, the wall contacts go in blocks of 128 particles to whichever thread is free,
    # each block's reaction on the trough summed on its own and the blocks added in order: the
    # free trough (each thread's share of about 300 spheres cut in three blocks) conserves the
    # total linear momentum to 1e-9 of the bed's (Newton's third law), and a run repeats bit
    # for bit, the trough's motion included, whichever thread took which block
    half = 0.025

    def run():
        config = {"restitution": 0.5, "friction": 0.5, "threads": 2, "fill": f"{-half} {-half} {-half} {half} {half} {half}"}
        model = scene(600, closed_box(half), config, timestep=2e-5, joint='<freejoint/>')
        data = mujoco.MjData(model)
        drift, exchanged, scale = momentum_drift(model, data, steps=2000)
        return drift, exchanged, scale, np.concatenate([data.qpos, data.qvel, data.plugin_state])

    drift, exchanged, scale, first = run()
    assert exchanged > 0.01 * scale                       # the walls were hit
    assert drift < 1e-9 * scale
    *_, second = run()
    assert np.array_equal(first, second)


def momentum_drift(model, data, steps: int = 5000, trough: int = 1) -> tuple[float, float, float]:
    """Stir the bed of a free trough (random velocities, 0.2 m/s) and run ``steps`` steps: the
    largest change of the total linear momentum, the largest momentum the trough took up, and
    the bed's momentum scale (sum of |m v|) [kg m/s]."""
    bed = dem.engine(model, data)
    bed.vel[:] = np.random.default_rng(3).normal(0, 0.2, bed.vel.shape)

    def momentum():
        mujoco.mj_subtreeVel(model, data)
        return model.body_mass[trough] * data.subtree_linvel[trough] + bed.mass @ bed.vel

    mujoco.mj_forward(model, data)
    before = momentum()
    scale = float(np.abs(bed.mass[:, None] * bed.vel).sum())
    exchanged = 0.0
    for _ in range(steps):
        mujoco.mj_step(model, data)
        exchanged = max(exchanged, float(np.linalg.norm(model.body_mass[trough] * data.qvel[:3])))
    mujoco.mj_forward(model, data)
    return float(np.abs(momentum() - before).max()), exchanged, scale


def contact_energy(bed: dem.Engine, planes: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """Elastic energy of the Hertz contacts, 8/15 E* sqrt(R*) dn^(5/2), for equal materials."""
    estar = E / (2 * (1 - NU**2))
    energy = 0.0
    d = np.linalg.norm(bed.pos[:, None] - bed.pos[None], axis=2)
    reach = bed.radius[:, None] + bed.radius[None]
    i, j = np.nonzero(np.triu(d < reach, 1))
    reff = bed.radius[i] * bed.radius[j] / (bed.radius[i] + bed.radius[j])
    energy += float(np.sum(8 / 15 * estar * np.sqrt(reff) * (reach[i, j] - d[i, j]) ** 2.5))
    for point, normal in planes:
        dn = bed.radius - (bed.pos - point) @ normal
        touching = dn > 0
        energy += float(np.sum(8 / 15 * estar * np.sqrt(bed.radius[touching]) * dn[touching] ** 2.5))
    return energy


def test_elastic_frictionless_bed_conserves_energy():
    # reference: with e = 1 and mu = 0 the contact forces are conservative (Hertz potential
    # 8/15 E* sqrt(R*) dn^(5/2), Johnson eq. 4.23 integrated): kinetic + gravity + contact
    # energy constant to 1e-3 over 1 s (the issue's). The velocity at a sampled step is the
    # central difference of the positions around it (the integrator's own velocity is half a
    # step off the positions, which inside a stiff contact reads as an error of 1e-2).
    half, dt = 0.015, 1e-5
    model = scene(60, box_of_planes(half), {"restitution": 1, "wall_restitution": 1, "friction": 0,
                                            "wall_friction": 0, "radius_spread": 0.2,
                                            "fill": f"{-half} {-half} {-half} {half} {half} {half}"},
                  timestep=dt, gravity=f"0 0 {-G}")
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.vel[:] = np.random.default_rng(5).normal(0, 0.3, bed.vel.shape)
    planes = [(np.array(p, dtype=float), np.array(n, dtype=float)) for p, n in [
        ((0, 0, -half), (0, 0, 1)), ((0, 0, half), (0, 0, -1)), ((-half, 0, 0), (1, 0, 0)),
        ((half, 0, 0), (-1, 0, 0)), ((0, -half, 0), (0, 1, 0)), ((0, half, 0), (0, -1, 0))]]
    inertia = 0.4 * bed.mass * bed.radius**2

    def energy():
        before = bed.pos.copy()
        mujoco.mj_step(model, data)
        now = bed.pos.copy()
        contact = contact_energy(bed, planes)
        mujoco.mj_step(model, data)
        v = (bed.pos - before) / (2 * dt)
        return float(0.5 * bed.mass @ (v**2).sum(1) + 0.5 * inertia @ (bed.omega**2).sum(1)
                     + G * bed.mass @ now[:, 2]) + contact

    start = energy()
    scale = float(0.5 * bed.mass @ (bed.vel**2).sum(1)) + abs(start)
    worst, touching = 0.0, 0
    for _ in range(50):
        mujoco.mj_step(model, data, nstep=1998)
        touching = max(touching, int(bed.contacts.sum()))
        worst = max(worst, abs(energy() - start))
    assert dem.engine(model, data).value("steps") == 100_002   # 1 s
    assert touching >= 10                                     # sampled inside contacts too
    assert worst < 1e-3 * scale


def settled_bed(seed: int = 1, count: int = 80, half: float = 0.01, threads: int = 1, steps: int = 2000):
    """Spheres dropped between two walls onto a floor, stirred, after ``steps`` steps."""
    model = scene(count, '<geom type="plane" size="1 1 1"/>' +
                  f'<geom type="box" size="0.001 0.02 {3 * half}" pos="{-half - 0.001} 0 {3 * half}"/>'
                  f'<geom type="box" size="0.001 0.02 {3 * half}" pos="{half + 0.001} 0 {3 * half}"/>',
                  {"fill": f"{-half} -0.01 0 {half} 0.01 {6 * half}", "radius_spread": 0.1, "seed": seed,
                   "threads": threads},
                  timestep=2e-5, gravity=f"0 0 {-G}")
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.vel[:] = np.random.default_rng(seed).normal(0, 0.05, bed.vel.shape)
    mujoco.mj_step(model, data, nstep=steps)
    return model, data


@pytest.mark.parametrize("threads", [1, 2])
def test_state_carries_the_run_bit_for_bit(threads):
    # mj_getState / mj_setState with the full physics, and mj_copyData, continue the run
    # exactly; an extra mj_forward between steps changes nothing; with two threads too (their
    # shares of the particles come from the state, not from when the restored run built its lists).
    # The bed is at rest: neither run rebuilds its lists in the 1500 steps (the rebuilds are
    # counted in the state, and a moving bed's restored run rebuilds at other steps)
    model, data = settled_bed(count=200, half=0.015, threads=threads, steps=8000) if threads > 1 else settled_bed()
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    saved = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, saved, spec)
    copy = mujoco.MjData(model)
    mujoco.mj_copyData(copy, model, data)
    mujoco.mj_step(model, data, nstep=1500)
    reference = data.plugin_state.copy()

    restored = mujoco.MjData(model)
    mujoco.mj_setState(model, restored, saved, spec)
    for _ in range(1500):
        mujoco.mj_forward(model, restored)
        mujoco.mj_step(model, restored)
    mujoco.mj_step(model, copy, nstep=1500)
    assert np.array_equal(restored.plugin_state, reference)
    assert np.array_equal(copy.plugin_state, reference)
    assert not np.array_equal(saved[-len(reference):], reference)   # the bed did move


def test_too_long_a_step_is_refused_with_the_largest_one():
    longest = 0.5 * dem.rayleigh_time(R, RHO, E, NU)
    assert longest == pytest.approx(8.654e-5, rel=1e-3)      # t_R = 1.731e-4 s (bench/peers/README.md)
    scene(1, FAR_PLANE, timestep=0.99 * longest)
    with pytest.raises(ValueError, match="plugin->init failed"):
        scene(1, FAR_PLANE, timestep=1.01 * longest)


def test_bed_shows_in_the_viewer_scene():
    model, data = settled_bed()
    option, scn = mujoco.MjvOption(), mujoco.MjvScene(model, maxgeom=500)
    mujoco.mjv_updateScene(model, data, option, None, mujoco.MjvCamera(), mujoco.mjtCatBit.mjCAT_ALL, scn)
    bed = dem.engine(model, data)
    spheres = [g for g in scn.geoms[:scn.ngeom] if g.type == mujoco.mjtGeom.mjGEOM_SPHERE]
    assert len(spheres) == bed.n
    assert np.allclose(sorted(g.pos[2] for g in spheres), np.sort(bed.pos[:, 2]), atol=1e-6)


def test_two_threads_repeat_and_agree_with_one():
    # threads split the particles between them and add their sums in a fixed order: a run
    # repeats bit for bit at a given thread count, and differs from one thread by rounding only
    def run(threads: int):
        model, data = settled_bed(seed=4, count=300, half=0.04, threads=threads, steps=3000)
        return data.plugin_state.copy(), dem.engine(model, data)

    first, bed = run(2)
    second, _ = run(2)
    assert bed.value("contacts") > 50                    # many contacts (99 here), not a gas
    assert np.array_equal(first, second)
    one, _ = run(1)
    assert np.allclose(one, first, rtol=1e-6, atol=1e-9)


def test_a_flat_layer_builds_its_cells():
    # every centre at one height: the cell grid is one cell thick, not none (150 centres at
    # z = 0.102255 m sum to a mean a rounding below that height; that once gave no cells)
    model = scene(150, '<geom type="plane" size="1 1 1"/>', timestep=2e-5, gravity=f"0 0 {-G}")
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    ix, iy = np.divmod(np.arange(150), 15)
    bed.pos[:] = np.column_stack([ix * 2.1 * R, iy * 2.1 * R, np.full(150, 0.102255)])
    mujoco.mj_step(model, data, nstep=10)
    assert bed.value("rebuilds") >= 1 and np.all(np.isfinite(bed.pos))


def test_an_engine_that_does_not_load_is_named_with_the_way_out(monkeypatch, tmp_path):
    # a library built against another MuJoCo does not load: the error says so and how to rebuild
    broken = tmp_path / "_dem_engine.so"
    broken.write_bytes(b"not a library")
    monkeypatch.setattr(dem, "_registered", False)
    monkeypatch.setattr(dem, "library_path", lambda: broken)
    from vibro.errors import SceneError
    with pytest.raises(SceneError, match="does not load with this MuJoCo.*force-reinstall"):
        dem.require_engine("scene.xml: 'load'")
    monkeypatch.setattr(dem, "library_path", lambda: None)
    monkeypatch.setattr(dem, "_load_error", "")
    with pytest.raises(SceneError, match="is not built.*C compiler"):
        dem.require_engine("scene.xml: 'load'")
