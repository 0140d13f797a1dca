"""The machine's named parts in a compiled scene: the exciter's axis and the bulk load."""

from __future__ import annotations

import mujoco
import numpy as np

from vibro.core.scene import Scene


def exciter_axis(scene: Scene, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray | None:
    """World direction of the exciter axis: the stator site's z axis (refsite of the actuator)."""
    exciter = scene.force(scene.machine["exciter"])
    aid = getattr(exciter, "aid", None)
    if aid is None or model.actuator_trntype[aid] != mujoco.mjtTrn.mjTRN_SITE:
        return None
    site = int(model.actuator_trnid[aid, 1])
    if site < 0:
        site = int(model.actuator_trnid[aid, 0])
    return np.array(data.site_xmat[site].reshape(3, 3)[:, 2])


def axis_and_normal(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit exciter axis and the unit normal to it in the vertical plane through it."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    normal = np.array([0.0, 0.0, 1.0]) - axis[2] * axis
    if np.linalg.norm(normal) < 1e-9:  # vertical axis: across = world x
        normal = np.array([1.0, 0.0, 0.0]) - axis[0] * axis
    return axis, normal / np.linalg.norm(normal)


def bulk_load(scene: Scene):
    """The scene's bulk load model, or None."""
    return next((f for f in scene.forces if getattr(type(f), "TYPE", "") == "bulk_load"), None)
