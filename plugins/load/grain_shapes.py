"""The shapes of a bulk load's grains, each of the volume of a sphere of radius r (the load's
"equal-volume radius"): cubes, two-sphere clumps, convex grains."""

from __future__ import annotations

import math

import mujoco  # noqa: F401  (MjSpec in annotations)
import numpy as np

GRAIN_SHAPES = 8          # distinct convex grains in a load of shape "grain"
BOX_HALF = (math.pi / 6.0) ** (1.0 / 3.0)  # half side of the cube of a sphere's volume, per r


def elongation(aspect: float) -> float:
    """Bounding radius of a clump or grain of equal volume to a unit sphere."""
    sphere, offset = clump(1.0, aspect)
    return max(sphere + offset, aspect ** (2.0 / 3.0))


def clump(r: float, aspect: float) -> tuple[float, float]:
    """Two equal spheres, length/width = aspect, whose union has the volume of a sphere of
    radius r: the spheres' radius and the offset of each centre from the middle."""
    sphere = r * (4.0 / 3.0 * math.pi / union_volume(aspect)) ** (1.0 / 3.0)
    return sphere, (aspect - 1.0) * sphere


def union_volume(aspect: float) -> float:
    """Volume of two unit spheres with centres 2 (aspect - 1) apart: 2 V - lens, where
    lens = pi (4 + d)(2 - d)^2 / 12 for centre distance d < 2."""
    d = 2.0 * (aspect - 1.0)
    lens = math.pi * (4.0 + d) * (2.0 - d) ** 2 / 12.0 if d < 2.0 else 0.0
    return 2.0 * 4.0 / 3.0 * math.pi - lens


def clump_density_factor(aspect: float) -> float:
    """Geom density factor so that the two overlapping spheres (MuJoCo counts the lens twice)
    weigh as much as their union: V_union / (2 V_sphere)."""
    return union_volume(aspect) / (2.0 * 4.0 / 3.0 * math.pi)


def add_grain_meshes(spec, aspect: float, radii: np.ndarray, rng) -> list[str]:
    """``GRAIN_SHAPES`` convex grains (trimesh hulls of random points on an ellipsoid of the
    given aspect), each of the volume of a sphere of radius ``radii[k]``; returns mesh names."""
    import trimesh

    names = []
    for k in range(GRAIN_SHAPES):
        points = rng.normal(size=(40, 3))
        points /= np.linalg.norm(points, axis=1, keepdims=True)
        points *= [aspect, 1.0, 1.0 / math.sqrt(aspect)]
        hull = trimesh.convex.convex_hull(points)
        hull.apply_scale((4.0 / 3.0 * math.pi * radii[k] ** 3 / hull.volume) ** (1.0 / 3.0))
        name = f"load/grain{k}"
        spec.add_mesh(name=name, uservert=hull.vertices.ravel().tolist(), userface=hull.faces.ravel().tolist())
        names.append(name)
    return names


def random_quat(rng) -> list[float]:
    q = rng.normal(size=4)
    return (q / np.linalg.norm(q)).tolist()
