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
    model, data, gid = initial_pose(spec, bottom)
    axes = data.geom_xmat[gid].reshape(3, 3).copy()
    sx, sy, sz = model.geom_size[gid]
    origin = data.geom_xpos[gid] + axes @ np.array([-sx, 0.0, sz])
    return origin, axes, 2.0 * float(sx), 2.0 * float(sy)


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
