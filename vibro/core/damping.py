"""The machine's damping from the sources' damping coefficient psi (``--set machine.psi=...``).

Seed 000 Part III gives the damping of its machines as "the total damping coefficient" psi
(0.06-0.3 in Table III.2) without a definition. Readings, side by side (``machine.psi_reading``):

- ``absorption``: psi = Delta W / W, the energy lost per cycle over the vibration energy,
  = 2 x the logarithmic decrement = 4 pi zeta (usual in that literature);
- ``decrement``: psi = the logarithmic decrement = 2 pi zeta;
- ``zeta``: psi = the damping ratio itself.

The springs of the elastic system (``machine.springs``, tendons) get the viscous damping that
gives the two-mass working mode that ratio: c_i = 2 zeta m_r omega_0 k_i / sum k, with
omega_0 = sqrt(sum k / m_r) and m_r the reduced mass of trough and reactive mass. Other dampers
of the scene (mounts) keep theirs.
"""

from __future__ import annotations

import math

import mujoco

from vibro.errors import SceneError

READINGS = {"absorption": 1.0 / (4.0 * math.pi), "decrement": 1.0 / (2.0 * math.pi), "zeta": 1.0}


def damping_ratio(psi: float, reading: str) -> float:
    """zeta of the working mode for the source's psi read as ``reading`` [-]."""
    return psi * READINGS[reading]


def apply_psi(spec: mujoco.MjSpec, machine: dict, path) -> float | None:
    """Set the springs' damping from machine.psi (> 0); returns the damping ratio, or None."""
    psi = machine.get("psi", 0.0)
    if not psi:
        return None
    names = machine["springs"].split()
    springs = [spec.tendon(name) for name in names]
    missing = [n for n, t in zip(names, springs) if t is None]
    if missing or not names:
        raise SceneError(f"{path}: machine.springs = {machine['springs']!r}: no <tendon> named "
                         f"{', '.join(missing) or '(none given)'} for machine.psi = {psi:g}")
    bodies = [spec.body(machine[key]) for key in ("trough", "reactive_mass")]
    if any(b is None or not b.mass > 0 for b in bodies):
        raise SceneError(f"{path}: machine.psi needs the bodies machine.trough = {machine['trough']!r} and "
                         f"machine.reactive_mass = {machine['reactive_mass']!r} with explicit masses")
    m1, m2 = (b.mass for b in bodies)
    reduced = m1 * m2 / (m1 + m2)
    total = sum(t.stiffness[0] for t in springs)
    zeta = damping_ratio(psi, machine["psi_reading"])
    for tendon in springs:
        tendon.damping = [2.0 * zeta * reduced * math.sqrt(total / reduced) * tendon.stiffness[0] / total, 0.0, 0.0]
    return zeta
