"""Checks that a run means something: a time step the machine's dynamics allow (before the run)
and figures inside physics (after it). Failures name the quantity, its value and the limit."""

from __future__ import annotations

import math

from vibro.core.scene import Scene

#: Steps per period of the exciter's supply at least (the flux, the diode and the force are
#: resolved in time; the validated scenes take 100 or more).
STEPS_PER_SUPPLY_PERIOD = 20
#: Largest omega_max * dt for the fastest natural mode: MuJoCo's explicit springs become unstable
#: at 2 (symplectic Euler); 1.5 keeps a margin (the elastic bottom's validated runs take its
#: 1000 Hz cap at 1.26).
MODE_OMEGA_DT = 1.5
#: Largest energy-balance error of the electromagnet's circuit over the steady part:
#: |E_in - (E_R + E_mech + E_mag)| / E_in. The validated scenes stay under 1e-3.
ENERGY_TOLERANCE = 0.05
#: Deepest penetration of the stop that the gap may show, as a share of the nominal air gap
#: (a stiff stop lets it go a few micrometres below zero).
STOP_PENETRATION = 1.0


def largest_timestep(scene: Scene) -> tuple[float, str]:
    """The largest time step the scene's exciter and fastest natural mode allow, and why."""
    limits = []
    exciter = scene.force(scene.machine["exciter"])
    frequency = exciter.p.get("frequency_hz") if exciter is not None else None
    if frequency:
        limits.append((1.0 / (STEPS_PER_SUPPLY_PERIOD * frequency),
                       f"{STEPS_PER_SUPPLY_PERIOD} steps per period of the supply at {frequency:g} Hz"))
    try:
        from vibro.core.modes import natural_modes

        passive = tuple(f for f in scene.forces if getattr(f, "PASSIVE", False))
        modes, _ = natural_modes(spec=scene.spec, passive=passive)
    except Exception:   # a machine without modes (a kinematic drive, no joints): the supply decides
        modes = []
    fastest = max((m.frequency_hz for m in modes if math.isfinite(m.frequency_hz)), default=0.0)
    if fastest > 0:
        limits.append((MODE_OMEGA_DT / (2 * math.pi * fastest),
                       f"omega dt <= {MODE_OMEGA_DT:g} for the fastest natural mode at {fastest:.4g} Hz"))
    return min(limits) if limits else (math.inf, "no exciter frequency and no natural mode")


def check_timestep(scene: Scene) -> None:
    """Refuse a step larger than largest_timestep, naming the parameter and the step that works."""
    from vibro.errors import SceneError

    dt = float(scene.model.opt.timestep)
    limit, why = largest_timestep(scene)
    if dt > limit * (1 + 1e-9):
        raise SceneError(f"{scene.path}: time step {dt:g} s (sim.timestep_s or <option timestep>) is too large: "
                         f"the largest that works is {limit:.3g} s ({why})")


def nonsense(scene: Scene, summary: dict) -> str | None:
    """What in a run's figures is outside physics (a diverged or under-resolved run), or None."""
    error = summary.get("energy_balance_error")
    if error is not None and error > ENERGY_TOLERANCE:
        return (f"energy balance of {scene.machine['exciter']!r} off by {error:.3g} "
                f"(tolerance {ENERGY_TOLERANCE:g}): the run is not resolved; lower sim.timestep_s")
    exciter = scene.force(scene.machine["exciter"])
    gap = exciter.p.get("gap_m") if exciter is not None else None
    lowest = summary.get("gap_min_mm")
    if gap and lowest is not None and lowest * 1e-3 < -STOP_PENETRATION * gap:
        return (f"gap of {scene.machine['exciter']!r} went to {lowest:.4g} mm, through its stop by more than "
                f"{STOP_PENETRATION:g} x the nominal gap {gap * 1e3:g} mm: the run diverged; lower sim.timestep_s")
    return None
