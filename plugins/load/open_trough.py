"""A straight open trough built from a few design numbers (length, width, wall height).

The trough's geoms live in a body (``trough`` by default, a static body for a kinematic
drive). Its frame: x along the trough from the inlet end (material flows to +x), y across,
z normal to the bottom, origin on the bottom's top surface at the inlet. The discharge end
is open; the inlet end has a back wall unless ``back_wall = 0``.
"""

from __future__ import annotations

import math

import mujoco

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param

BOX, PLANE = mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_PLANE
PARTS = ("trough_bottom", "trough_wall_left", "trough_wall_right", "trough_back_wall")


class OpenTrough(ForceModel):
    """Geometry only: writes the trough's geoms into the scene, applies no force."""

    PARAMS = (
        Param("length_m", "m", "inside length, inlet to discharge", 0.3, minimum=0.0, exclusive=True),
        Param("width_m", "m", "inside width", 0.05, minimum=0.0, exclusive=True),
        Param("wall_height_m", "m", "height of the side and back walls", 0.05, minimum=0.0, exclusive=True),
        Param("thickness_m", "m", "plate thickness", 0.005, minimum=0.0, exclusive=True),
        Param("back_wall", "-", "1: a wall closes the inlet end; 0: open", 1.0, minimum=0.0),
        Param("body", "-", "body that carries the trough's geoms", "trough", text=True),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        body = spec.body(self.p["body"])
        if body is None:
            raise SceneError(f"{self.source}: {self.name!r}: no <body name=\"{self.p['body']}\"> for the trough")
        length, width, wall, t = (self.p[k] for k in ("length_m", "width_m", "wall_height_m", "thickness_m"))
        # The bottom is a box (material falls off its open end); the walls are planes facing
        # inwards: the same contacts for the load, and the cheapest collision test there is.
        s = math.sqrt(0.5)
        boxes = {
            "trough_bottom": (BOX, [length / 2, width / 2, t / 2], [length / 2, 0, -t / 2], [1, 0, 0, 0]),
            "trough_wall_left": (PLANE, [length / 2, wall / 2, 0.01], [length / 2, width / 2, wall / 2], [s, s, 0, 0]),
            "trough_wall_right": (PLANE, [length / 2, wall / 2, 0.01], [length / 2, -width / 2, wall / 2], [s, -s, 0, 0]),
            "trough_back_wall": (PLANE, [wall / 2, width / 2, 0.01], [0, 0, wall / 2], [s, 0, s, 0]),
        }
        if not self.p["back_wall"]:
            boxes.pop("trough_back_wall")
        for name in PARTS:
            geom = spec.geom(name)
            if name not in boxes:
                if geom is not None:
                    spec.delete(geom)
                continue
            if geom is None:
                geom = body.add_geom(name=name)
            geom.type, geom.size, geom.pos, geom.quat = boxes[name]

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Nothing to bind: the trough is geometry."""

    def apply(self, data: mujoco.MjData) -> None:
        """No force."""
