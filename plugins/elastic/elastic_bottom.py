"""An elastic trough bottom: a simply supported plate by its own modes (seed 000 Part I ch. 2).

``configure`` replaces the trough's bottom box (``trough_bottom``, which stays as the trough's
reference frame without colliding) by nx x ny rigid tiles ``trough_bottom_tile_i_j``, each a
body on a slide joint normal to the bottom (a child of the trough, so it moves with the frame),
with the plate's mass rho t dx dy. The plate's elasticity is written as MuJoCo fixed tendons, one
per plate mode: for the simply supported plate a x b the modes are

    phi_ij(x, y) = sin(i pi x / a) sin(j pi y / b),
    p_ij = pi^2 ((i / a)^2 + (j / b)^2) sqrt(D / (rho t)),  D = E t^3 / (12 (1 - nu^2))   (I.48)

sampled at the tile centres (there they are orthogonal and span every tile shape, i = 1..nx,
j = 1..ny). Mode k's tendon has length sum_tiles m_tile phi_k w_tile (its modal mass times its
modal coordinate), stiffness p_k^2 / m_k and damping 2 zeta p_k / m_k, m_k = sum m_tile phi_k^2,
so the tiles' stiffness matrix is exactly M Phi diag(p^2) Phi^T M: the discrete plate has the
plate's frequencies. Modes above ``max_mode_hz`` get that frequency instead (they matter little
at 25-100 Hz, and their true stiffness would need a far smaller time step; the summary says how
many). The flex shell is not used: bench/seeds/flex_plate.py measures it 14-21 % stiff.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError
from vibro.core.params import Param

BOX = mujoco.mjtGeom.mjGEOM_BOX


def plate_frequencies_hz(a: float, b: float, t: float, e: float, nu: float, rho: float, nx: int, ny: int):
    """p_ij / (2 pi) of the simply supported plate for i = 1..nx, j = 1..ny (I.48) [Hz], (nx, ny)."""
    rigidity = e * t ** 3 / (12.0 * (1.0 - nu * nu))
    i, j = np.meshgrid(np.arange(1, nx + 1), np.arange(1, ny + 1), indexing="ij")
    return math.pi / 2.0 * ((i / a) ** 2 + (j / b) ** 2) * math.sqrt(rigidity / (rho * t))


def take_over_bottom(spec: mujoco.MjSpec, where: str, body: str):
    """(trough body, its ``trough_bottom`` box) for a plugin that replaces the bottom by parts of
    its own: the box stays as the trough's reference frame (the bulk load pours onto it and
    measures along it) but no longer collides or shows."""
    trough = spec.body(body)
    if trough is None:
        raise SceneError(f"{where}: no <body name=\"{body}\"> for the trough")
    old = spec.geom("trough_bottom")
    if old is None or old.type != BOX:
        raise SceneError(f"{where}: the trough needs a box <geom name=\"trough_bottom\"> to replace")
    old.contype, old.conaffinity, old.group = 0, 0, 5
    return trough, old


def bottom_part(spec: mujoco.MjSpec, trough, old, name: str, pos) -> tuple:
    """A body ``name`` on the trough carrying a contact geom like the bottom box's (its class and
    friction), named ``<box>_tile_...`` so the bulk load counts it as the bottom: (body, geom)."""
    part = trough.add_body(name=name, pos=pos)
    surface = old.classname.name if old.classname is not None else "main"
    geom = part.add_geom(type=BOX, default=spec.find_default(surface))
    geom.friction = list(old.friction)
    exclude = spec.add_exclude()      # a trough welded to the world is not filtered as a parent
    exclude.bodyname1, exclude.bodyname2 = trough.name, part.name
    return part, geom


class ElasticBottom(ForceModel):
    PARAMS = (
        Param("body", "-", "body of the trough (frame) that carries the bottom", "trough", text=True),
        Param("length_m", "m", "plate length a (along the trough)", minimum=0.0, exclusive=True),
        Param("width_m", "m", "plate width b", minimum=0.0, exclusive=True),
        Param("thickness_m", "m", "plate thickness t", minimum=0.0, exclusive=True),
        Param("youngs_modulus_pa", "Pa", "E", 2.1e11, minimum=0.0, exclusive=True),
        Param("poisson_ratio", "-", "nu", 0.3, minimum=0.0),
        Param("density_kg_m3", "kg/m^3", "rho", 7850.0, minimum=0.0, exclusive=True),
        Param("tiles_x", "-", "tiles along the plate", 16.0, minimum=1.0, integer=True),
        Param("tiles_y", "-", "tiles across it", 4.0, minimum=1.0, integer=True),
        Param("damping_ratio", "-", "modal damping ratio", 0.02, minimum=0.0),
        Param("max_mode_hz", "Hz", "frequency cap for the highest modes", 1500.0, minimum=0.0, exclusive=True),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        where = f"{self.source}: {self.name!r}"
        if not 0.0 <= p["poisson_ratio"] < 0.5:
            raise SceneError(f"{where}: poisson_ratio = {p['poisson_ratio']:g} must be in [0, 0.5)")
        trough, old = take_over_bottom(spec, where, p["body"])
        half = np.array(old.size, dtype=float)
        centre = np.array(old.pos, dtype=float)
        a, b, t = p["length_m"], p["width_m"], p["thickness_m"]
        if abs(2 * half[0] - a) > 1e-6 or abs(2 * half[1] - b) > 1e-6:
            raise SceneError(f"{where}: the plate {a:g} x {b:g} m differs from trough_bottom "
                             f"{2 * half[0]:g} x {2 * half[1]:g} m")
        nx, ny = int(round(p["tiles_x"])), int(round(p["tiles_y"]))
        dx, dy = a / nx, b / ny
        tile_mass = p["density_kg_m3"] * t * dx * dy
        x = (np.arange(nx) + 0.5) * dx                 # tile centres from the plate's corner
        y = (np.arange(ny) + 0.5) * dy
        corner = centre - np.array([a / 2, b / 2, 0.0])
        self.joints = []
        for i in range(nx):
            for j in range(ny):
                tile, geom = bottom_part(spec, trough, old, f"{self.name}_tile_{i}_{j}",
                                         corner + np.array([x[i], y[j], 0.0]))
                geom.name, geom.size = f"{old.name}_tile_{i}_{j}", [dx / 2, dy / 2, float(half[2])]
                tile.mass, tile.inertia, tile.explicitinertial = tile_mass, [1e-6] * 3, True
                joint = tile.add_joint(name=f"{self.name}_w_{i}_{j}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
                self.joints.append(joint.name)
        freqs = plate_frequencies_hz(a, b, t, p["youngs_modulus_pa"], p["poisson_ratio"], p["density_kg_m3"], nx, ny)
        self.capped = int(np.sum(freqs > p["max_mode_hz"]))
        self.frequencies_hz = np.minimum(freqs, p["max_mode_hz"])
        for mi in range(nx):
            for mj in range(ny):
                shape = np.outer(np.sin((mi + 1) * math.pi * x / a), np.sin((mj + 1) * math.pi * y / b)).ravel()
                modal_mass = tile_mass * float(shape @ shape)
                omega = 2.0 * math.pi * self.frequencies_hz[mi, mj]
                tendon = spec.add_tendon(name=f"{self.name}_mode_{mi + 1}_{mj + 1}")
                for name, value in zip(self.joints, shape):
                    if abs(value) > 1e-12:
                        tendon.wrap_joint(name, tile_mass * float(value))
                tendon.stiffness = [omega * omega / modal_mass, 0.0, 0.0]
                tendon.damping = [2.0 * p["damping_ratio"] * omega / modal_mass, 0.0, 0.0]
                tendon.springlength = [0.0, 0.0]

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._qadr = np.array([model.joint(name).qposadr[0] for name in self.joints])
        nx, ny = int(round(self.p["tiles_x"])), int(round(self.p["tiles_y"]))
        self._middle = (nx // 2) * ny + ny // 2          # the tile at (or just past) the plate's centre
        self._qpos = data.qpos

    def apply(self, data: mujoco.MjData) -> None:
        """No force of its own: the plate is MuJoCo's tendons."""

    SIGNALS = (("deflection_rms_m", "m"), ("deflection_middle_m", "m"))

    def sample(self) -> tuple[float, ...]:
        w = self._qpos[self._qadr]
        return (float(np.sqrt(np.mean(w * w))), float(w[self._middle]))

    def summary(self) -> dict:
        return {"plate_first_mode_hz": float(self.frequencies_hz[0, 0]), "plate_modes_capped": self.capped}
