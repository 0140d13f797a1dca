"""Offscreen pictures of a scene: MuJoCo's own renderer, a default camera that frames the
machine, and the bodies' displacements exaggerated (as the rerun recording does) so that a
sub-millimetre vibration shows.

Headless Linux needs an EGL (or OSMesa) context: ``MUJOCO_GL=egl``. MuJoCo reads that variable
when it is imported, so :func:`vibro.ui.headless.prefer_egl` must run before ``import mujoco``;
the ``vibro`` command does that itself.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np

from vibro.errors import VibroError
from vibro.core.rerun_log import is_particle, scaled_rotation

MAX_SIZE = 4096   # pixels, either side


def parse_size(text: str, flag: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, both even (H.264 needs it) and 16 to MAX_SIZE."""
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise VibroError(f"{flag} {text}: expected WIDTHxHEIGHT in pixels, e.g. 1280x720") from None
    for name, value in (("width", width), ("height", height)):
        if not 16 <= value <= MAX_SIZE or value % 2:
            raise VibroError(f"{flag} {text}: the {name} {value} must be an even number of pixels "
                             f"from 16 to {MAX_SIZE}")
    return width, height


def save_png(path: str, pixels: np.ndarray, text: dict, flag: str) -> None:
    """A PNG with text chunks (the versions that made it, the scene); ``flag`` names the option
    in the error when it cannot be written."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    for key, value in text.items():
        info.add_text(key, value)
    try:
        Image.fromarray(pixels).save(path, pnginfo=info)
    except OSError as exc:
        raise VibroError(f"{flag} {path}: cannot be written ({exc.strerror or exc})") from None


class View:
    """A camera on one model, rendering RGB frames of an ``MjData``.

    camera: a camera of the scene by name, or None for a free camera that looks at the trough
    (the model's centre without one) from the front left and above. exaggerate: factor on the
    machine's displacements from ``rest`` (a qpos; the first frame's when None); the bulk load
    is carried along rigidly with the trough so that it stays on it. shift: optional callable
    t -> (3,) lab displacement of a kinematically driven trough (whose particles are simulated
    in its frame), applied (exaggerated) to the trough, its parts and the load.
    """

    def __init__(self, model: mujoco.MjModel, width: int = 960, height: int = 540, camera: str | None = None,
                 exaggerate: float = 1.0, trough: str = "trough", shift=None, source: str = "scene"):
        self.model = model
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        try:
            self.renderer = mujoco.Renderer(model, height, width, max_geom=_geoms_needed(model))
        except Exception as exc:   # no GL context: the backend's own message says which library is missing
            backend = os.environ.get("MUJOCO_GL", "glfw (default)")
            raise VibroError(f"offscreen rendering is not available (MUJOCO_GL={backend}): {exc}. "
                             "Headless Linux needs EGL (libEGL, e.g. the libegl1 package) or OSMesa; set "
                             "MUJOCO_GL=egl or MUJOCO_GL=osmesa before Python starts") from None
        self.camera = _camera(model, camera, source)
        self.exaggerate = float(exaggerate)
        self.trough = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, trough)
        self.shift = shift
        self.rest = None
        self.shown = None
        particle = np.array([is_particle(model, b) for b in range(model.nbody)])
        self._particle_geom = particle[model.geom_bodyid]
        self._with_trough = _subtree(model, self.trough) if self.trough > 0 else np.zeros(model.nbody, bool)
        self._scaled = _machine_joints(model, particle)

    def close(self) -> None:
        self.renderer.close()

    def frame(self, data: mujoco.MjData) -> np.ndarray:
        """The (height, width, 3) uint8 picture of ``data`` (its positions current: after mj_step1
        or mj_forward)."""
        if self.exaggerate == 1.0 and self.shift is None:
            self.renderer.update_scene(data, self.camera)
        else:
            self._update_exaggerated(data)
        return self.renderer.render()

    def _update_exaggerated(self, data: mujoco.MjData) -> None:
        m = self.model
        if self.rest is None:
            self.rest = data.qpos.copy()
        if self.shown is None:
            self.shown = mujoco.MjData(m)
        shown, f = self.shown, self.exaggerate
        shown.time = data.time
        shown.qpos[:] = data.qpos
        shown.plugin_state[:] = data.plugin_state   # the particle engine draws its particles from it
        for kind, adr in self._scaled:
            if kind == mujoco.mjtJoint.mjJNT_FREE:
                shown.qpos[adr:adr + 3] = self.rest[adr:adr + 3] + f * (data.qpos[adr:adr + 3] - self.rest[adr:adr + 3])
                shown.qpos[adr + 3:adr + 7] = scaled_rotation(self.rest[adr + 3:adr + 7], data.qpos[adr + 3:adr + 7], f)
            elif kind == mujoco.mjtJoint.mjJNT_BALL:
                shown.qpos[adr:adr + 4] = scaled_rotation(self.rest[adr:adr + 4], data.qpos[adr:adr + 4], f)
            else:
                shown.qpos[adr] = self.rest[adr] + f * (data.qpos[adr] - self.rest[adr])
        for step in (mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_camlight, mujoco.mj_tendon):
            step(m, shown)
        move = np.zeros(3)
        if self.shift is not None:
            move = f * np.asarray(self.shift(data.time), dtype=float)
        self.renderer.update_scene(shown, self.camera)
        if self.trough <= 0:
            return
        # the load (and, for a kinematic drive, the trough's subtree) rides on the trough:
        # x -> p_shown + move + R_shown R_true^T (x - p_true)
        b = self.trough
        rotation = shown.xmat[b].reshape(3, 3) @ data.xmat[b].reshape(3, 3).T
        origin, target = data.xpos[b], shown.xpos[b] + move
        scene = self.renderer.scene
        for g in scene.geoms[:scene.ngeom]:
            if g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                carried = self._particle_geom[g.objid] or (
                    self.shift is not None and self._with_trough[m.geom_bodyid[g.objid]])
            else:   # drawn by the particle engine's visualize callback
                carried = g.objtype == mujoco.mjtObj.mjOBJ_UNKNOWN and g.objid == -1 \
                    and g.category == mujoco.mjtCatBit.mjCAT_DYNAMIC
            if carried:
                g.pos[:] = target + rotation @ (g.pos - origin)
                g.mat[:] = rotation @ g.mat


def _machine_joints(model: mujoco.MjModel, particle: np.ndarray) -> list[tuple[int, int]]:
    """(type, qpos address) of the joints whose displacement is exaggerated: all but the bulk
    load's and the rotors' (hinges driven by an actuator: they turn, they do not vibrate)."""
    driven = {int(model.actuator_trnid[a, 0]) for a in range(model.nu)
              if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT}
    joints = []
    for j in range(model.njnt):
        kind = int(model.jnt_type[j])
        if particle[model.jnt_bodyid[j]] or (kind == mujoco.mjtJoint.mjJNT_HINGE and j in driven):
            continue
        joints.append((kind, int(model.jnt_qposadr[j])))
    return joints


def _subtree(model: mujoco.MjModel, root: int) -> np.ndarray:
    """Which bodies descend from ``root`` (root included)."""
    inside = np.zeros(model.nbody, bool)
    inside[root] = True
    for b in range(root + 1, model.nbody):   # MuJoCo numbers a parent before its children
        inside[b] = inside[model.body_parentid[b]]
    return inside


def _geoms_needed(model: mujoco.MjModel) -> int:
    """Room in the scene for every geom, tendon and site, and the particle engine's spheres."""
    from vibro.plugins.load import dem

    drawn = 0
    for i in dem.instances(model):   # spheres per particle: a clump's members (4 numbers each)
        members = dem.config(model, i)["clump"].split()
        drawn += int(dem.config_number(model, i, "count", 0)) * max(1, len(members) // 4)
    return max(10000, 2 * (model.ngeom + model.ntendon * 8 + model.nsite) + drawn)


def _camera(model: mujoco.MjModel, name: str | None, source: str):
    if name is not None:
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name)
        if cid < 0:
            names = [model.camera(c).name for c in range(model.ncam)]
            raise VibroError(f"{source}: no <camera name=\"{name}\">; cameras: {', '.join(names) or 'none'}")
        return cid
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    centre, size = _machine_bounds(model, data)
    camera.lookat[:] = centre
    camera.distance = 1.2 * size
    camera.azimuth, camera.elevation = 125.0, -22.0
    return camera


def _machine_bounds(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, float]:
    """Centre and largest extent [m] of the drawn geoms (groups 0-2) that are not planes (the
    floor) or the bulk load's."""
    keep = [g for g in range(model.ngeom)
            if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE and model.geom_rgba[g, 3] > 0
            and model.geom_group[g] < 3
            and not is_particle(model, int(model.geom_bodyid[g]))]
    if not keep:
        return np.array(model.stat.center), float(model.stat.extent)
    radius = model.geom_rbound[keep][:, None]
    low = (data.geom_xpos[keep] - radius).min(axis=0)
    high = (data.geom_xpos[keep] + radius).max(axis=0)
    return 0.5 * (low + high), float(np.max(high - low))
