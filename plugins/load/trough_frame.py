"""The trough a bulk load lies in, read from the scene: the body that carries the bottom, its
frame (x along the bottom from the inlet end, z normal to its top face), its moving parts."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from vibro.errors import SceneError


def moving_wall_geoms(body) -> list[str]:
    """Names of the colliding geoms of the bodies that move on ``body`` (tiles, hinged plates)."""
    return [g.name for child in body.bodies for g in child.find_all(mujoco.mjtObj.mjOBJ_GEOM)
            if g.contype or g.conaffinity]


def is_static(spec: mujoco.MjSpec, body) -> bool:
    """True when no joint moves ``body`` (nor a body it hangs from)."""
    while body is not None and body.name != "world" and body != spec.worldbody:
        if body.joints:
            return False
        body = body.parent
    return True


def trough_body_of(spec: mujoco.MjSpec, geom) -> mujoco.MjsBody:
    for body in [spec.worldbody, *spec.bodies]:
        if any(g.name == geom.name for g in body.geoms):
            return body
    raise SceneError(f"no body holds geom {geom.name!r}")


def initial_pose(spec: mujoco.MjSpec, bottom) -> tuple[mujoco.MjModel, mujoco.MjData, int]:
    """A compiled copy of the scene at its initial pose (its first keyframe, if any), positions
    computed, and the bottom geom's id."""
    model = spec.copy().compile()
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_kinematics(model, data)
    return model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, bottom.name)


def bottom_frame(spec: mujoco.MjSpec, bottom) -> tuple[np.ndarray, np.ndarray, float, float]:
    """World origin (inlet end of the top face) and axes of the trough frame at the initial pose,
    and the bottom's length and width, from a compiled copy of the scene."""
    return _frame(*initial_pose(spec, bottom))


def _frame(model: mujoco.MjModel, data: mujoco.MjData, gid: int) -> tuple[np.ndarray, np.ndarray, float, float]:
    """bottom_frame of bottom geom ``gid`` in a compiled scene at its initial pose."""
    axes = data.geom_xmat[gid].reshape(3, 3).copy()
    sx, sy, sz = model.geom_size[gid]
    origin = data.geom_xpos[gid] + axes @ np.array([-sx, 0.0, sz])
    return origin, axes, 2.0 * float(sx), 2.0 * float(sy)


def walls_across_the_ends(spec: mujoco.MjSpec, bottom, body) -> list[str]:
    """The colliding planes and boxes of ``body`` that stand across the trough at its inlet or
    discharge end (a back wall): where a periodic boundary along the trough has its seam, so that
    a particle re-entering there would start inside them. A plane not parallel to the trough's
    axis counts wherever it is; a box that ends at an end from outside the trough's length or
    runs through one, across the bottom between the side walls and above it (a lid or a side wall
    along the whole length does not count). Meshes are not looked at."""
    model, data, gid = initial_pose(spec, bottom)
    origin, axes, length, width = _frame(model, data, gid)
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body.name) if body.name else 0
    corners = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], dtype=float)
    tiny = 1e-9 * max(length, width)
    found = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != bid or g == gid or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        frame = data.geom_xmat[g].reshape(3, 3)
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            across = abs(float(axes[:, 0] @ frame[:, 2])) > 1e-9
        elif model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            points = (data.geom_xpos[g] + (corners * model.geom_size[g]) @ frame.T - origin) @ axes
            low, high = points.min(axis=0), points.max(axis=0)
            # outside the period and touching its end (a back wall), or through an end
            at_end = abs(high[0]) <= tiny or abs(low[0] - length) <= tiny or any(
                low[0] < end - tiny and high[0] > end + tiny for end in (0.0, length))
            across = at_end and low[1] < width / 2 - tiny and high[1] > -width / 2 + tiny and high[2] > tiny
        else:
            continue
        if across:
            found.append(model.geom(g).name or f"geom {g}")
    return found


def bottom_in_body(bottom) -> tuple[np.ndarray, bool]:
    """The trough frame's origin (inlet end of the bottom's top face) in the frame of the body
    that holds the bottom, and whether the bottom's axes are that body's (the scene's values)."""
    quat = np.asarray(bottom.quat, dtype=float)
    sx, _, sz = (float(v) for v in bottom.size[:3])
    pos = np.asarray(bottom.pos, dtype=float)
    if np.array_equal(quat / np.linalg.norm(quat), [1.0, 0.0, 0.0, 0.0]):
        return pos + np.array([-sx, 0.0, sz]), True
    axes = np.empty(9)
    mujoco.mju_quat2Mat(axes, quat / np.linalg.norm(quat))
    return pos + axes.reshape(3, 3) @ np.array([-sx, 0.0, sz]), False


def cache_dir() -> Path:
    return Path(os.environ.get("VIBRO_CACHE", Path.home() / ".cache" / "vibro"))
