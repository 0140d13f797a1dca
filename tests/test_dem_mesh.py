"""Mesh walls in the native engine: a sphere rolling down, and sliding across, a floor of
triangles; a closed mesh container that conserves momentum; a bed whose weight lies on a mesh
trough's floor; the bulk load on a mesh trough (scenes/trough_dem_mesh.xml)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vibro.plugins.load import dem

from test_dem_engine import G, R, momentum_drift, scene


def box_mesh(name: str, hx: float, hy: float, hz: float, inward: bool = False) -> str:
    """A closed box of 12 triangles as an MJCF mesh asset (outward faces, or inward)."""
    corners = [(x, y, z) for z in (-hz, hz) for y in (-hy, hy) for x in (-hx, hx)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    if inward:
        faces = [(a, c, b) for a, b, c in faces]
    return dem.mesh_asset(name, corners, faces)


def trough_mesh(name: str, length: float, width: float, height: float) -> str:
    """An open trough (floor and four walls, 10 triangles) as a shell mesh: x along, floor z = 0."""
    l, w, h = length / 2, width / 2, height
    corners = [(-l, -w, 0), (l, -w, 0), (l, w, 0), (-l, w, 0), (-l, -w, h), (l, -w, h), (l, w, h), (-l, w, h)]
    faces = [(0, 1, 2), (0, 2, 3), (0, 4, 5), (0, 5, 1), (1, 5, 6), (1, 6, 2), (2, 6, 7), (2, 7, 3), (3, 7, 4), (3, 4, 0)]
    return dem.mesh_asset(name, corners, faces, shell=True)


def model_with(count: int, assets: str, walls: str, config: dict | None = None, timestep: float = 2e-5,
               gravity: str = f"0 0 {-G}", joint: str = "") -> mujoco.MjModel:
    """test_dem_engine's scene with mesh assets, under gravity at 20 us steps by default."""
    return scene(count, walls, config, timestep=timestep, gravity=gravity, joint=joint, assets=assets)


def test_a_sphere_rolls_down_a_mesh_incline_across_its_triangles():
    # reference: rolling without slip for tan(alpha) <= 3.5 mu, a = 5/7 g sin(alpha) (rigid
    # body, solid sphere); 1 %, as on a plane (test_dem_engine). The slab's top face is two
    # triangles: the sphere's path crosses both of the face's diagonals (whichever MuJoCo's
    # mesh keeps as the shared edge), and it touches the mesh once at every step (no second
    # contact from the neighbour face)
    alpha = math.radians(10.0)
    quat = f"{math.cos(alpha / 2)} 0 {math.sin(alpha / 2)} 0"        # +x runs downhill
    model = model_with(1, box_mesh("slab", 0.1, 0.05, 0.005), f'<geom type="mesh" mesh="slab" quat="{quat}"/>',
                       {"restitution": 0.1, "wall_restitution": 0.1, "friction": 0.5, "wall_friction": 0.5})
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    normal = np.array([math.sin(alpha), 0, math.cos(alpha)])
    downhill = np.array([math.cos(alpha), 0, -math.sin(alpha)])
    across = np.array([0.0, 1.0, 0.0])
    bed.pos[0] = (0.005 + R * 0.9999) * normal - 0.06 * downhill + 0.01 * across   # diagonals at x = -+0.02
    times, travel, touches = [], [], []
    for _ in range(int(0.4 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        times.append(data.time)
        travel.append(float(bed.pos[0] @ downhill))
        touches.append(float(bed.contacts[0]))
    times, travel, touches = np.array(times), np.array(travel), np.array(touches)
    late = times > 0.05
    assert travel[late][0] < -0.02 and travel[-1] > 0.02       # it crossed both diagonals
    assert np.all(touches[late] == 1)
    acceleration = 2.0 * np.polyfit(times[late], travel[late], 2)[0]
    assert acceleration == pytest.approx(5.0 / 7.0 * G * math.sin(alpha), rel=0.01)


def sphere_on_mesh_floor(friction: float):
    """A sphere settled on a floor of 12 triangles (a box mesh, top face z = 0), at x = -0.03,
    y = -0.02: the top face's diagonals are x = y and x = -y, one of them its two triangles' edge."""
    model = model_with(1, box_mesh("floor", 0.05, 0.05, 0.005), '<geom type="mesh" mesh="floor" pos="0 0 -0.005"/>',
                       {"restitution": 0.5, "wall_restitution": 0.5, "friction": friction, "wall_friction": friction})
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.pos[0] = [-0.03, -0.02, R]
    mujoco.mj_step(model, data, nstep=5000)
    return model, data, bed


def test_a_frictionless_sphere_slides_across_a_mesh_floor_unchanged():
    # reference: Newton's first law on a flat frictionless floor: the horizontal velocity stays
    # what it was across the triangles' shared edge (1e-9 relative), and the sphere rests on it
    model, data, bed = sphere_on_mesh_floor(0.0)
    bed.vel[0, :2] = [0.2, 0.05]
    start = bed.vel[0].copy()
    mujoco.mj_step(model, data, nstep=15000)                    # 0.3 s: 60 mm along x, 15 mm along y
    x, y = bed.pos[0, :2]
    assert x - y > 0 and x + y > 0                              # it crossed both diagonals (from x - y, x + y < 0)
    assert np.abs(bed.vel[0, :2] - start[:2]).max() < 1e-9 * np.linalg.norm(start)
    assert abs(bed.pos[0, 2] - R) < 0.01 * R


def test_a_free_mesh_container_and_its_bed_conserve_momentum():
    # reference: Newton's third law; every mesh contact's reaction goes onto the container (a
    # free body, no gravity, spheres inside a closed box of triangles): total linear momentum
    # constant to 1e-9 of the bed's
    half = 0.015
    model = model_with(40, box_mesh("box", half, half, half, inward=True), '<geom type="mesh" mesh="box"/>',
                       {"restitution": 0.5, "friction": 0.5,
                        "fill": f"{-0.8 * half} {-0.8 * half} {-0.8 * half} {0.8 * half} {0.8 * half} {0.8 * half}"},
                       gravity="0 0 0", joint="<freejoint/>")
    data = mujoco.MjData(model)
    drift, exchanged, scale = momentum_drift(model, data)
    assert exchanged > 0.01 * scale                              # the walls were hit
    assert drift < 1e-9 * scale
    assert np.all(np.abs(dem.engine(model, data).pos - data.xpos[1]) < half)   # and nobody got out


def test_a_bed_rests_with_its_weight_on_an_open_mesh_trough():
    # reference: static equilibrium; a settled bed of 150 spheres in a trough of ten triangles
    # (floor and four walls, one open shell mesh): the walls' normal forces carry its weight
    # (1 %), and every sphere is inside
    length, width = 0.04, 0.03
    model = model_with(150, trough_mesh("trough", length, width, 0.03), '<geom type="mesh" mesh="trough"/>',
                       {"restitution": 0.3, "friction": 0.5, "rolling_friction": 0.05, "wall_rolling_friction": 0.05,
                        "fill": f"{-0.45 * length} {-0.45 * width} 0.003 {0.45 * length} {0.45 * width} 0.03"},
                       timestep=5e-5)
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    mujoco.mj_step(model, data, nstep=20000)                    # 1 s
    weight = float(bed.mass.sum()) * G
    assert bed.value("wall_force")[2] == pytest.approx(-weight, rel=0.01)
    assert float(np.sqrt((bed.vel**2).sum(1)).max()) < 0.01        # at rest
    assert np.all(np.abs(bed.pos[:, 0]) < length / 2) and np.all(np.abs(bed.pos[:, 1]) < width / 2)
    assert np.all(bed.pos[:, 2] > 0)


def test_a_rolling_sphere_keeps_its_friction_from_one_triangle_to_the_next():
    # reference: rolling without slip under a steady pull (a horizontal frame acceleration
    # a = 0.3 g, below 3.5 mu g): the floor's friction on the sphere is 2/7 m a throughout (rigid
    # body). Crossing the shared edge of the floor's two triangles, the contact moves on to the
    # next face with its tangential spring; a fresh spring would drop the friction to nothing
    # for a moment. 2 % at every step, after the landing
    model, data, bed = sphere_on_mesh_floor(0.5)
    pull = 0.3 * G
    bed.frame_acceleration(constant=(pull, 0.0, 0.0))
    mujoco.mj_step(model, data, nstep=1000)                     # the spring takes up the pull
    friction = []
    for _ in range(12000):                                      # 0.24 s: 60 mm along x
        mujoco.mj_step(model, data)
        friction.append(float(bed.value("wall_force")[0]))      # on the floor: +2/7 m a (the sphere's, backward)
    x, y = bed.pos[0, :2]
    assert x - y > 0 and x + y > 0                              # it crossed both diagonals
    expected = 2.0 / 7.0 * float(bed.mass[0]) * pull
    assert np.allclose(friction, expected, rtol=0.02)


def test_too_many_walls_beside_a_mesh_are_refused_naming_the_body():
    # bad input: a mesh wall needs each particle's mask of its walls, 32 walls at most; the
    # error names the body, the count and the way out
    walls = '<geom type="mesh" mesh="m"/>' + "".join(
        f'<geom type="box" size="0.01 0.01 0.01" pos="{0.05 * i} 0 -1"/>' for i in range(32))
    with pytest.raises(ValueError, match=r"body trough has 33 colliding walls with a mesh among them"):
        mujoco.MjData(model_with(10, box_mesh("m", 0.02, 0.02, 0.02), walls))


def test_the_bulk_load_runs_on_a_mesh_trough_as_on_its_boxes():
    # scenes/trough_dem_mesh.xml: trough_dem.xml's trough drawn as one shell mesh, a box that
    # does not collide giving the trough frame. References: Newton, over whole periods the
    # trough carries the load's weight along the bottom's normal (1 %: here that force is the
    # trough's whole force, side walls included); the same bed on the same trough of boxes
    # (trough_dem.xml) moves at the same speed (2 %, the seeds' block spread over 0.2 s is 1-2 %)
    from conftest import ROOT
    from vibro.experiments.run import simulate
    from vibro.core.scene import load

    mesh, _ = simulate(load(ROOT / "scenes" / "trough_dem_mesh.xml"), 0.3)
    boxes, _ = simulate(load(ROOT / "scenes" / "trough_dem.xml"), 0.3)
    assert mesh["load"]["load_engine"] == "dem"
    assert mesh["load"]["normal_force_n"] == pytest.approx(mesh["load"]["load_weight_normal_n"], rel=0.01)
    assert mesh["load"]["transport_velocity_mm_s"] == pytest.approx(boxes["load"]["transport_velocity_mm_s"], rel=0.02)


def test_a_frame_only_bottom_on_mujoco_contacts_is_refused_naming_it():
    from conftest import ROOT
    from vibro.core.scene import load
    from vibro.errors import SceneError

    with pytest.raises(SceneError, match=r"trough_dem_mesh\.xml.*bottom='trough_bottom' does not collide.*engine=dem"):
        load(ROOT / "scenes" / "trough_dem_mesh.xml", ["load.engine=mujoco"])
