"""What a bulk load's bed must fit before it is made: the machine's memory, and the trough below
its walls. Both are checked from the count and the radii alone, before any particle exists (the
MuJoCo bed's bodies, the native engine's state), and refused with the numbers (exit code 2)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import psutil

from vibro.core.simulation import RECORD_BUDGET_BYTES
from vibro.errors import SceneError
from vibro.plugins.load import engine_schema
from vibro.plugins.load.dem_bed import declared_engine
from vibro.plugins.load.trough_frame import initial_pose, trough_body_of

#: Share of the memory available now (psutil.virtual_memory().available) that a run's estimate may
#: take: the rest is left to the system, other programs and the estimate's scatter.
MEMORY_SHARE = 0.8
#: Peak resident memory of a run's bed, before its snapshots: fixed bytes and bytes per particle,
#: fitted to ru_maxrss over Python, numpy and MuJoCo imported, after the scene's load, the settle
#: and 135 steps (trough_dem.xml on a 2 x 0.2 m trough; trough_kinematic.xml for mujoco).
#: dem: 104 MB at 20 000 spheres, 255 MB at 60 000 -> 3.8 kB a sphere (28 MB fixed), of which 1208 B is the
#: engine's state (151 doubles: engine_schema.state_size, 16 history slots), held three times at
#: once (mjData.plugin_state, the settle's mj_getState copy, the compiler's own mjData), 0.3 kB its
#: scratch (forces, neighbour list, cells: native/scratch.c), the rest the pour's and the probes'
#: arrays; a settled bed's contacts add 0.4 kB a sphere (neighbour lists, pairs: 112 against 104 MB
#: at 20 000 spheres settled 0.6 s), in the figure below. Measured again once the pour moved into the
#: engine and the settling stopped copying the empty contact histories (two of the state's three
#: copies above were whole; tests/test_bulk_load.py's protocol: loaded, 135 steps, no settling):
#: 138 MB at 20 000, 201 MB at 60 000, and a million through `vibro run` 3254 MiB with its 4
#: snapshots (bench/results/run_million.json): about 60 MB fixed (the compiles' and the
#: allocator's share) and 3.0 kB a sphere (1.15, 0.84 and 1.0 times the estimate).
#: mujoco: 41 MB at 2 000 spheres, 139 MB at 8 000 unsettled -> 16.3 kB a free body (mjModel,
#: mjData, the MjSpec and the compiler's copies), taken as 26 kB with the contacts and constraint
#: rows of a settled bed (the arena reserves 16 kB a particle for them: mujoco_bed.ARENA_PER_PARTICLE).
BED_BYTES = {"dem": (60e6, 3000.0), "mujoco": (10e6, 26000.0)}
#: A snapshot keeps 32 bytes a particle (bulk_load.snapshot), at least 100 of them; the summary's
#: float64 copies of the analysed ones add 1.4 times the store (20 000 spheres: 357 MB over 256 MB).
SNAPSHOT_BYTES, SNAPSHOTS_KEPT, SUMMARY_COPIES = 32, 100, 1.4
#: Solid fraction of a poured bed at rest (random loose packing 0.55 to random close 0.64).
PACKING = 0.6
STATE_LIMIT = 2**31 - 1   # numbers in a MuJoCo plugin's state (an int)


def memory_bytes(engine: str, count: int, snapshot_budget: float) -> float:
    """Estimated peak memory [bytes] of a run with ``count`` particles on ``engine``: the bed, the
    per-step record's budget, the snapshots (``snapshot_budget`` bytes, or 100 snapshots if more)
    and the summary's copies of them."""
    fixed, per_particle = BED_BYTES[engine]
    snapshots = max(snapshot_budget, SNAPSHOTS_KEPT * SNAPSHOT_BYTES * count)
    return fixed + RECORD_BUDGET_BYTES + per_particle * count + (1.0 + SUMMARY_COPIES) * snapshots


def largest_count(engine: str, budget: float, snapshot_budget: float, limit: int) -> int:
    """The largest count whose estimate stays within ``budget`` bytes (at most ``limit``)."""
    low, high = 0, limit
    while low < high:
        middle = (low + high + 1) // 2
        if memory_bytes(engine, middle, snapshot_budget) <= budget:
            low = middle
        else:
            high = middle - 1
    return low


def check_memory(load, spec: mujoco.MjSpec, bottom, engine: str, snapshot_budget: float) -> None:
    """Refuse a bed whose run would not fit in the memory available now, or whose engine state
    would pass MuJoCo's limit, naming the count, the estimate and the largest count that fits."""
    count = load.n
    limit = int(engine_schema.BY_KEY["count"].maximum)
    if engine == "dem":
        instance = declared_engine(spec, trough_body_of(spec, bottom))
        slots = engine_schema.BY_KEY["max_contacts"].default
        max_contacts = int(float(instance.config.get("max_contacts", slots))) if instance is not None else int(slots)
        per = engine_schema.state_size(2, max_contacts, 0) - engine_schema.state_size(1, max_contacts, 0)
        limit = min(limit, (STATE_LIMIT - engine_schema.state_size(0, max_contacts, 64)) // per)
    available = psutil.virtual_memory().available
    budget = MEMORY_SHARE * available
    need = memory_bytes(engine, count, snapshot_budget)
    if need <= budget and count <= limit:
        return
    fits = largest_count(engine, budget, snapshot_budget, limit)
    inflow = f" (with inflow_count={load.n - load.n_fill})" if load.n > load.n_fill else ""
    if need > budget:
        why = (f"needs about {need / 1e9:.3g} GB of memory, and {MEMORY_SHARE:.0%} of the "
               f"{available / 1e9:.3g} GB available now is {budget / 1e9:.3g} GB")
    else:
        why = f"passes the engine's state limit of {STATE_LIMIT} numbers (MuJoCo's plugin state)"
    raise SceneError(f"{load.source}: {load.name!r}: {load.name}.count={load.n_fill}{inflow} on engine {engine} "
                     f"{why}: at most {fits} particles fit here")


def settled_height(count: int, radius: float, spread: float, area: float) -> float:
    """Height [m] of ``count`` particles of mean equal-volume radius ``radius`` (uniform within
    the relative ``spread``) at rest over ``area`` [m^2], packed at ``PACKING``."""
    mean_volume = 4.0 / 3.0 * math.pi * radius**3 * (1.0 + spread**2)   # E[(1 + u)^3], u uniform in +-spread
    return count * mean_volume / (PACKING * area)


def trough_walls(spec: mujoco.MjSpec, bottom) -> tuple[float, float, tuple[float, str] | None]:
    """The bottom's length and width [m], and the lowest top above its top face among the trough
    body's colliding boxes, planes (of finite size) and meshes other than the bottom, with that
    geom's name (None without walls), at the scene's initial pose."""
    model, data, gid = initial_pose(spec, bottom)
    axes = data.geom_xmat[gid].reshape(3, 3)
    top_face = data.geom_xpos[gid] + axes[:, 2] * model.geom_size[gid][2]
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    lowest = None
    body = model.geom_bodyid[gid]
    for g in np.flatnonzero(model.geom_bodyid == body):
        if g == gid or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        kind, size = model.geom_type[g], model.geom_size[g]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            local = corners * size
        elif kind == mujoco.mjtGeom.mjGEOM_PLANE and size[0] > 0 and size[1] > 0:
            local = corners * [size[0], size[1], 0.0]
        elif kind == mujoco.mjtGeom.mjGEOM_MESH:
            first = model.mesh_vertadr[model.geom_dataid[g]]
            local = model.mesh_vert[first:first + model.mesh_vertnum[model.geom_dataid[g]]]
        else:
            continue
        world = data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T
        top = float(((world - top_face) @ axes[:, 2]).max())
        if top > 1e-9 and (lowest is None or top < lowest[0]):
            lowest = (top, model.geom(g).name or f"geom {g}")
    return 2.0 * float(model.geom_size[gid][0]), 2.0 * float(model.geom_size[gid][1]), lowest


def check_height(load, spec: mujoco.MjSpec, bottom) -> None:
    """Refuse a poured bed that would settle higher than the trough's walls over its fill region."""
    p = load.p
    length, width, walls = trough_walls(spec, bottom)
    load.wall_height_m = None if walls is None else walls[0]
    start = p["fill_start_m"]
    span = p["fill_length_m"] or length - start
    if span <= 0 or start + span > length + 1e-12:
        return   # the pour names a fill region off the bottom
    if walls is None:
        return   # a plate without walls: the bed spreads
    wall, geom = walls
    area = span * width
    height = settled_height(load.n_fill, p["radius_m"], p["radius_spread"], area)
    if height <= wall:
        return
    fits = int(load.n_fill * wall / height)
    raise SceneError(
        f"{load.source}: {load.name!r}: {load.name}.count={load.n_fill} particles of radius_m={p['radius_m']:g} "
        f"(spread {p['radius_spread']:g}) settle into a bed about {height * 1e3:.0f} mm high over the fill region "
        f"{start:g}..{start + span:g} m x {width:g} m (packing fraction {PACKING:g}), above the trough's walls "
        f"({wall * 1e3:.0f} mm, {geom!r}): at most {fits} fit below them; lower {load.name}.count or "
        f"lengthen {load.name}.fill_length_m")
