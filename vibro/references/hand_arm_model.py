"""The lumped hand-arm model (ISO 10068 structure, seed 002) outside MuJoCo: parameters and matrices.

Per direction i of the tool's frame one arm is five masses (seed 002 eq. A-C; Dong et al. 2013):

    ground -k0,c0- m0 -k1,c1- m1 -k3,c3- handle,   m1 -k2,c2- m2 -k4,c4- handle,

m3 and m4 moving with the handle. The handle point moves with the tool as a rigid body,

    W = x + phi x r                                                      (seed 002 eq. 2-7)

(x the tool's centre of mass, phi its small rotation, r the handle's offset from the centre of
mass). This module reads the parameter file and assembles [M], [C], [K] of tool plus arms directly
(numpy), the reference against which the MuJoCo scene is checked; and the driving-point impedance
of one arm, Z = F / v at the handle, the quantity ISO 10068 tabulates.
SI units: kg, N/m, N s/m, m, rad, Hz.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vibro.errors import SceneError

AXES = "xyz"
KEYS = ("m0_kg", "m1_kg", "m2_kg", "m3_kg", "m4_kg", "k0_n_m", "k1_n_m", "k2_n_m", "k3_n_m", "k4_n_m",
        "c0_n_s_m", "c1_n_s_m", "c2_n_s_m", "c3_n_s_m", "c4_n_s_m")
STATUSES = ("published", "placeholder")


@dataclass(frozen=True)
class ArmParameters:
    """One direction's masses [kg], stiffnesses [N/m] and damping coefficients [N s/m]."""

    m: tuple[float, float, float, float, float]
    k: tuple[float, float, float, float, float]
    c: tuple[float, float, float, float, float]
    status: str
    source: str

    @property
    def has_m0(self) -> bool:
        return self.m[0] > 0.0

    @property
    def contact_mass_kg(self) -> float:
        """m3 + m4: the skin that moves with the handle [kg]."""
        return self.m[3] + self.m[4]


def read_parameters(path: str | Path) -> dict[str, ArmParameters]:
    """The x, y, z sets of a parameter file; errors name the file, the set, the key and the value."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: no such hand-arm parameter file")
    try:
        table = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{path}: not a valid TOML file: {exc}") from None
    out = {}
    for axis in AXES:
        if axis not in table:
            raise SceneError(f"{path}: no [{axis}] set (one per direction x, y, z)")
        entry = table[axis]
        missing = [k for k in KEYS if k not in entry]
        if missing:
            raise SceneError(f"{path}: [{axis}] lacks {', '.join(missing)}")
        unknown = sorted(set(entry) - set(KEYS) - {"status", "source"})
        if unknown:
            raise SceneError(f"{path}: [{axis}] has unknown keys {', '.join(unknown)}; known: {', '.join(KEYS)}")
        values = {}
        for key in KEYS:
            value = entry[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise SceneError(f"{path}: [{axis}] {key} = {value!r} must be a number >= 0")
            values[key] = float(value)
        status = str(entry.get("status", ""))
        if status not in STATUSES:
            raise SceneError(f"{path}: [{axis}] status = {status!r} must be one of {', '.join(STATUSES)}")
        if not entry.get("source"):
            raise SceneError(f"{path}: [{axis}] needs a source (where the values come from)")
        m = tuple(values[f"m{j}_kg"] for j in range(5))
        k = tuple(values[f"k{j}_n_m"] for j in range(5))
        c = tuple(values[f"c{j}_n_s_m"] for j in range(5))
        for j in (1, 2):
            if m[j] <= 0.0:
                raise SceneError(f"{path}: [{axis}] m{j}_kg = {m[j]:g} must be > 0")
        if m[0] == 0.0 and (k[0] or c[0]):
            raise SceneError(f"{path}: [{axis}] m0_kg = 0 (4-dof form) needs k0_n_m = c0_n_s_m = 0, "
                             f"got {k[0]:g}, {c[0]:g}")
        out[axis] = ArmParameters(m, k, c, status, str(entry["source"]))
    return out


# ----------------------------------------------------------------------------------------------
# one arm: matrices with the handle as an input


def arm_matrices(p: ArmParameters):
    """M, C, K of the free arm masses (m0, m1, m2, or m1, m2 in the 4-dof form) and the coupling
    vectors to the handle: forces on the arm masses are -K q - C q' + k_h W + c_h W'."""
    def spring(s):        # s = (s0, s1, s2, s3, s4) on the 5-dof coordinates (m0, m1, m2)
        a = np.array([[s[0] + s[1], -s[1], 0.0],
                      [-s[1], s[1] + s[2] + s[3], -s[2]],
                      [0.0, -s[2], s[2] + s[4]]])
        return a, np.array([0.0, s[3], s[4]])
    mass = np.diag(p.m[:3])
    k, kh = spring(p.k)
    c, ch = spring(p.c)
    keep = slice(0, 3) if p.has_m0 else slice(1, 3)
    return mass[keep, keep], c[keep, keep], k[keep, keep], ch[keep], kh[keep]


def driving_point_impedance(p: ArmParameters, frequency_hz) -> np.ndarray:
    """Z(f) = F / v at the handle [N s/m] for a handle moved harmonically (ISO 10068's quantity).

    F = (m3 + m4) s^2 W + (k3 + s c3)(W - x1) + (k4 + s c4)(W - x2), s = i w, the arm masses'
    response x from (K + s C + s^2 M) x = (k_h + s c_h) W.
    """
    mass, c, k, ch, kh = arm_matrices(p)
    out = []
    for f in np.atleast_1d(np.asarray(frequency_hz, dtype=float)):
        s = 2j * math.pi * f
        x = np.linalg.solve(k + s * c + s * s * mass, kh + s * ch)   # per unit W
        force = p.contact_mass_kg * s * s + (kh + s * ch).sum() - (kh + s * ch) @ x
        out.append(force / s)
    return np.array(out)


# ----------------------------------------------------------------------------------------------
# tool + two arms


def handle_jacobian(r: np.ndarray) -> np.ndarray:
    """(3, 6) map of the tool's (x, y, z, phi_x, phi_y, phi_z) to the handle's displacement W = x + phi x r."""
    rx, ry, rz = r
    skew = np.array([[0.0, rz, -ry], [-rz, 0.0, rx], [ry, -rx, 0.0]])   # W_rot = -[r]x phi = phi x r
    return np.hstack((np.eye(3), skew))


def system_matrices(tool_mass_kg: float, tool_inertia: np.ndarray, handles: list[tuple[np.ndarray, dict]]):
    """[M], [C], [K] of the tool (6 dofs about its centre of mass) with arms at its handles.

    handles: [(r, {axis: ArmParameters})] with r the handle's offset from the centre of mass [m].
    Coordinates: the tool's 6, then per handle and axis the arm masses' absolute displacements
    (m0, m1, m2) in that axis. The contact masses add (m3 + m4) J_i^T J_i, J_i the handle's row for
    axis i (seed 002 eq. 9-10 are this matrix's diagonal; the exact form keeps its off-diagonal
    terms).
    """
    blocks = []
    n = 6
    for r, sets in handles:
        jac = handle_jacobian(np.asarray(r, dtype=float))
        for i, axis in enumerate(AXES):
            mass, c, k, ch, kh = arm_matrices(sets[axis])
            blocks.append((jac[i], sets[axis], mass, c, k, ch, kh, n))
            n += len(mass)
    big_m, big_c, big_k = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    big_m[:3, :3] = tool_mass_kg * np.eye(3)
    big_m[3:6, 3:6] = np.asarray(tool_inertia, dtype=float)
    for row, p, mass, c, k, ch, kh, start in blocks:
        arm = slice(start, start + len(mass))
        big_m[:6, :6] += p.contact_mass_kg * np.outer(row, row)
        big_m[arm, arm] = mass
        for big, own, couple in ((big_c, c, ch), (big_k, k, kh)):
            # energy 1/2 q^T own q - (couple . q) W + 1/2 sum(couple) W^2, W = row . q_tool
            big[arm, arm] += own
            big[arm, :6] -= np.outer(couple, row)
            big[:6, arm] -= np.outer(row, couple)
            big[:6, :6] += couple.sum() * np.outer(row, row)
    return big_m, big_c, big_k


def scene_matrices(scene, tool: str = "tool"):
    """[M], [C], [K] of a loaded scene's tool and hand_arm arms assembled by
    :func:`system_matrices` from the scene's inputs only (the tool body's mass and inertia, the
    handle sites, each hand's parameter file, the stiffness and damping of the tool's hinge
    joints), and the tool's joint names; no MuJoCo dynamics is used."""
    m = scene.model
    body = m.body(tool).id
    handles = []
    for force in scene.forces:
        if getattr(type(force), "TYPE", "") == "hand_arm":
            sets = read_parameters(Path(scene.path).parent / force.p["parameters"])
            handles.append((m.site(force.p["handle"]).pos.copy(), sets))
    mass, damping, stiffness = system_matrices(m.body_mass[body], np.diag(m.body_inertia[body]), handles)
    joints = [m.joint(j) for j in range(m.njnt) if m.jnt_bodyid[j] == body]
    for i, joint in enumerate(joints):
        stiffness[i, i] += m.jnt_stiffness[joint.id]
        damping[i, i] += m.dof_damping[joint.dofadr[0]]
    return mass, damping, stiffness, [j.name for j in joints]


def natural_frequencies_hz(mass: np.ndarray, stiffness: np.ndarray) -> np.ndarray:
    """Undamped natural frequencies, ascending [Hz]."""
    from scipy.linalg import eigh

    lam = eigh(stiffness, mass, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * math.pi)


def receptance(mass, damping, stiffness, force: np.ndarray, frequency_hz) -> np.ndarray:
    """Complex steady displacement amplitudes X(f) for the force amplitude vector F: (n_f, n)."""
    out = []
    for f in np.atleast_1d(np.asarray(frequency_hz, dtype=float)):
        w = 2.0 * math.pi * f
        out.append(np.linalg.solve(stiffness + 1j * w * damping - w * w * mass, force))
    return np.array(out)


# ----------------------------------------------------------------------------------------------
# reference: ISO 10068:2012 Annex A, driving-point mechanical impedance |Z| of the hand-arm
# system [N s/m] at the one-third-octave frequencies, mean and lower / upper limits, per
# direction (x_h normal to the palm, y_h along the handle, z_h along the forearm). Read in a
# public transcription of the standard's tables (carispen/IPEK_Mechanical_Impedance_Viewer,
# plotMIVPAResultsMatrix_Fp_glModel.m, struct ISO10068_MeanImpedance), not in the standard.

ISO10068_FREQUENCIES_HZ = (10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400, 500)
ISO10068_IMPEDANCE_N_S_M = {
    "x": {"mean": (38, 49, 54, 64, 72, 80, 95, 112, 140, 172, 199, 211, 210, 208, 189, 207, 224, 292),
          "lower": (24, 30, 33, 36, 43, 51, 62, 74, 90, 109, 120, 124, 123, 120, 119, 120, 134, 168),
          "upper": (59, 71, 80, 84, 104, 125, 154, 189, 233, 280, 300, 302, 294, 287, 287, 302, 260, 442)},
    "y": {"mean": (55, 62, 70, 86, 96, 88, 102, 101, 93, 86, 86, 80, 77, 71, 67, 69, 71, 79),
          "lower": (21, 23, 26, 30, 35, 40, 48, 55, 61, 64, 63, 60, 54, 49, 45, 45, 51, 66),
          "upper": (80, 90, 106, 119, 128, 132, 135, 130, 117, 106, 106, 106, 107, 108, 110, 113, 118, 134)},
    "z": {"mean": (145, 149, 181, 217, 266, 311, 315, 263, 216, 170, 158, 156, 163, 184, 212, 235, 243, 254),
          "lower": (120, 80, 133, 141, 200, 275, 240, 220, 140, 95, 85, 100, 108, 113, 150, 150, 190, 185),
          "upper": (200, 225, 250, 325, 361, 365, 358, 321, 285, 240, 239, 240, 247, 271, 320, 363, 365, 362)},
}
