"""Physical contact values of a bulk material -> MuJoCo's contact parameters.

A user gives the coefficient of restitution e, the Coulomb friction coefficient mu, an
optional rolling-resistance coefficient and the duration of a binary collision t_c.
MuJoCo's soft contact with ``solref = (timeconst, dampratio)`` and a constant impedance
(``solimp = (d, d, ...)``) acts in the normal direction as a spring-damper normalised by the
effective mass: natural frequency w_n = 1/(timeconst * dampratio), damping ratio =
dampratio (MuJoCo documentation, "Solver parameters").

- Stiffness: w_n = pi / t_c, i.e. an undamped collision lasts t_c.
- Damping: for a linear oscillator e = exp(-zeta pi / sqrt(1 - zeta^2)), but a unilateral
  contact lets go as soon as its force would pull, and the step discretises the collision,
  so MuJoCo rebounds faster than that formula says (e = 0.5 asked, 0.57 obtained at 10 steps
  per collision). The damping ratio is therefore found by bisection on MuJoCo itself: one
  sphere hitting a plane at ``CALIBRATION_SPEED`` with the run's time step must rebound with
  e, averaged over where in a step the collision begins. tests/test_contact_map.py checks other impact speeds, sphere-sphere collisions and a
  ball bouncing under gravity. This holds for elliptic friction cones (the particle
  scenes' setting): with pyramidal cones the normal force runs through the pyramid's
  edges, whose damping differs, and e = 0.5 comes out as 0.39.

Friction: ``condim=3`` (sliding only) and mu as the first friction value; with a rolling
resistance coefficient mu_r > 0, ``condim=6`` and MuJoCo's rolling friction (a length:
resisting torque <= mu_r r N) = mu_r * r. Particle-wall contacts take the wall's values
through geom ``priority`` (the trough's geoms outrank the particles').
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco

#: Default number of time steps across one binary collision.
CONTACT_STEPS = 10
#: Constant impedance: penetration and static creep scale with (1 - d).
IMPEDANCE = 0.8
#: Impact speed of the calibrating collision [m/s] (A w of a feeder is 0.1-0.3 m/s).
CALIBRATION_SPEED = 0.3
#: Smallest restitution aimed at (e = 0 asks for this: the least damping that gives no bounce).
MIN_RESTITUTION = 0.01


def rebound(zeta: float, contact_time_s: float, timestep_s: float, speed: float = CALIBRATION_SPEED,
            pair: str = "wall", phases: int = 4) -> float:
    """Coefficient of restitution MuJoCo gives: a 2 mm sphere hits a plane (``pair="wall"``)
    or an equal free sphere (``"sphere"``) at ``speed``, under gravity, no friction.

    A collision starts at some point inside a time step; the result is the mean over
    ``phases`` starting gaps spread over one step's travel.
    """
    total = 0.0
    for k in range(phases):
        model, data = _collision_model(pair, contact_time_s, zeta, timestep_s, speed * timestep_s * (k + 0.5) / phases)
        data.qvel[2] = -speed
        touched = False
        for _ in range(int(50 * contact_time_s / timestep_s) + 100):
            mujoco.mj_step(model, data)
            if data.ncon:
                touched = True
            elif touched:
                break
        if pair == "wall":
            total += data.qvel[2] / speed
        else:
            total += (data.qvel[2] - data.qvel[8]) / speed  # separation / approach speed
    return float(total / phases)


def _collision_model(pair: str, contact_time_s: float, zeta: float, timestep_s: float, gap: float):
    radius = 0.002
    omega = math.pi / contact_time_s
    contact = {"solref": [1.0 / (omega * zeta), zeta], "solimp": [IMPEDANCE, IMPEDANCE, 0.001, 0.5, 2.0],
               "friction": [0.0, 0.0, 0.0], "condim": 1}
    spec = mujoco.MjSpec()
    spec.option.timestep = timestep_s
    spec.option.gravity = [0.0, 0.0, -9.81]  # as in the scenes: it acts during the collision too
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    mover = spec.worldbody.add_body(pos=[0.0, 0.0, 3 * radius + gap])
    mover.add_freejoint()
    mover.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0], density=2500, **contact)
    if pair == "wall":
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 1], pos=[0, 0, 2 * radius], **contact)
    else:
        target = spec.worldbody.add_body(pos=[0.0, 0.0, radius])
        target.add_freejoint()
        target.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0], density=2500, **contact)
    model = spec.compile()
    return model, mujoco.MjData(model)


@functools.lru_cache(maxsize=256)
def damping_ratio(restitution: float, contact_time_s: float, timestep_s: float) -> float:
    """MuJoCo dampratio for which a collision lasting ~t_c rebounds with e (bisection)."""
    if not 0.0 <= restitution < 1.0:
        raise ValueError(f"restitution {restitution!r} must be in [0, 1)")
    target = max(restitution, MIN_RESTITUTION)
    lo, hi = 0.005, 20.0  # rebound falls as zeta grows
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if rebound(mid, contact_time_s, timestep_s) > target:
            lo = mid
        else:
            hi = mid
        if hi / lo < 1.001:
            break
    return math.sqrt(lo * hi)


@dataclass(frozen=True)
class ContactLaw:
    """Restitution, friction and collision duration of one pair of surfaces."""

    restitution: float
    friction: float
    contact_time_s: float
    timestep_s: float
    rolling_friction: float = 0.0   # dimensionless: resisting torque <= mu_r r N
    radius_m: float = 0.0           # particle radius for the rolling length

    @property
    def condim(self) -> int:
        return 6 if self.rolling_friction > 0 else 3

    @property
    def solref(self) -> list[float]:
        zeta = damping_ratio(self.restitution, self.contact_time_s, self.timestep_s)
        omega = math.pi / self.contact_time_s
        return [1.0 / (omega * zeta), zeta]

    @property
    def longest_timestep_s(self) -> float:
        """Longest step that resolves this contact: MuJoCo's refsafe holds the solref time
        constant at two steps or more, so a longer step would clamp it (a stiffer contact than
        mapped, which chatters)."""
        return self.solref[0] / 2.0

    @property
    def solimp(self) -> list[float]:
        return [IMPEDANCE, IMPEDANCE, 0.001, 0.5, 2.0]

    @property
    def friction_values(self) -> list[float]:
        """MuJoCo's (sliding, torsional, rolling) friction of a geom."""
        rolling = self.rolling_friction * self.radius_m
        return [self.friction, rolling, rolling]

    def geom_kwargs(self) -> dict:
        """Keyword arguments for ``MjsBody.add_geom`` (also attribute names of an ``MjsGeom``)."""
        return {"friction": self.friction_values, "solref": self.solref, "solimp": self.solimp,
                "condim": self.condim}


def default_contact_time(timestep_s: float) -> float:
    """A collision resolved over ``CONTACT_STEPS`` steps."""
    return CONTACT_STEPS * timestep_s
