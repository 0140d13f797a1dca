"""The electromagnetic oscillator fed through a diode (scenes/rectified_oscillator.xml; seed 000
Part II section 14, eq. II.103, Fig. II.31): its numbers as the closed forms of
vibro.references.rectified_drive take them, read from the scene."""

from __future__ import annotations

import math
from pathlib import Path

from vibro.core.scene import load

SCENE = Path(__file__).resolve().parents[2] / "scenes" / "rectified_oscillator.xml"
MU0 = 4e-7 * math.pi


def oscillator(scene_path: str | Path = SCENE, assignments: tuple[str, ...] = ()) -> dict:
    """Mass, stiffness, damping, cubic stiffness and the pull's peak F0 of the scene (SI)."""
    scene = load(scene_path, list(assignments))
    model, magnet = scene.model, scene.force("magnet").p
    joint = model.joint("x")
    dof = int(joint.dofadr[0])
    mass = float(model.body_mass[model.body("trough").id])
    l0 = magnet["turns"] ** 2 * MU0 * magnet["pole_area_m2"] / (magnet["poles"] * magnet["gap_m"])
    current = math.sqrt(2.0) * magnet["voltage_v"] / magnet["resistance_ohm"]
    return {"m_kg": mass, "k_n_m": float(model.jnt_stiffness[joint.id]), "c_n_s_m": float(model.dof_damping[dof]),
            "k3_n_m3": float(scene.force("hardening").p["stiffness_n_m3"]), "l0_h": l0,
            "peak_current_a": current,
            "f0_peak_n": 0.5 * l0 * current**2 / magnet["gap_m"]}       # eq. III.28 at x = 0
