"""Material-point theory of vibratory transport (Blekhman; Goncharevich).

The classical reference for vibratory conveying: a material point (it slides and flies,
it cannot roll) on a rigid plate that vibrates harmonically along a straight line.
Independent of MuJoCo; MuJoCo particle runs are compared against it.

Conventions (SI units inside; angles in radians in the API)
-----------------------------------------------------------
* Plate frame: x along the plate surface (the conveying direction), z along its outward
  normal. The plate is tilted by ``alpha``; ``alpha > 0`` means +x runs DOWNHILL, so gravity
  has the components ``+g sin(alpha)`` along x and ``-g cos(alpha)`` along z.
* The plate moves as ``s(t) = A sin(omega t)`` along the vibration direction, at the
  vibration angle ``beta`` to the plate surface, tilted up towards +x:
  ``x_p = A cos(beta) sin(omega t)``, ``z_p = A sin(beta) sin(omega t)``, so the plate
  acceleration is ``-A omega^2 sin(omega t) (cos beta, sin beta)``.
* Vibration acceleration ratio ``w = A omega^2 / g``; throw number
  ``Gamma = w sin(beta) / cos(alpha)``; friction angle ``rho = atan(mu)``.
* Coulomb friction with one coefficient ``mu`` (static = kinetic). At an impact the normal
  relative velocity ``v_n`` becomes ``-e v_n`` (``e`` = 0: plastic); with ``impact_friction``
  the tangential relative velocity also loses at most ``mu (1 + e) |v_n|`` (a Coulomb
  impulse: it can stop, never reverse).

With the phase ``phi = omega t`` and x, z the point's position relative to the plate, in
contact (z = 0)::

    N / (m g) = cos(alpha) - w sin(beta) sin(phi)                  normal load
    x'' / g   = sin(alpha) + w cos(beta) sin(phi) + F / (m g)       F: friction force along x

Stick needs ``|F| <= mu N``; forward slide has ``F = -mu N``, backward slide ``F = +mu N``;
in flight ``F = N = 0`` and ``z'' / g = -cos(alpha) + w sin(beta) sin(phi)``. Every phase
thus has a relative acceleration ``g (c0 + c1 sin(phi))``, integrated here in closed form;
only the phase ends (zero relative velocity, landing) need root finding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

G = 9.81  # standard gravity [m/s^2], the value vibro.analysis.summary uses for the throw number

STICK = "stick"
FORWARD = "slide forward"
BACKWARD = "slide backward"
FLIGHT = "flight"

HOPPING_LIMIT = math.sqrt(1.0 + math.pi**2)  # throw number at which a plastic hop lasts one period

_LOOK = 1e-9    # phase look-ahead [rad] for deciding which phase starts at a switching instant
_TWO_PI = 2.0 * math.pi
_RTOL = 4.0 * 2.220446049250313e-16  # tightest relative tolerance brentq accepts


# --- vibration parameters ------------------------------------------------------------------

def vibration_ratio(A: float, f: float, g: float = G) -> float:
    """Vibration acceleration ratio ``w = A omega^2 / g``."""
    return A * (_TWO_PI * f) ** 2 / g


def throw_number(A: float, f: float, beta: float, alpha: float = 0.0, g: float = G) -> float:
    """Throw number ``Gamma = A omega^2 sin(beta) / (g cos(alpha))``."""
    return vibration_ratio(A, f, g) * math.sin(beta) / math.cos(alpha)


def amplitude_for_throw_number(gamma: float, f: float, beta: float, alpha: float = 0.0,
                               g: float = G) -> float:
    """Amplitude A [m] that gives throw number ``gamma`` at frequency ``f`` [Hz]."""
    return gamma * g * math.cos(alpha) / ((_TWO_PI * f) ** 2 * math.sin(beta))


def friction_angle(mu: float) -> float:
    """Friction angle ``rho = atan(mu)`` (``pi/2`` for ``mu = inf``)."""
    return math.atan(mu)


# --- closed-form thresholds ----------------------------------------------------------------

def _onset(need: float, gain: float) -> float:
    """Smallest w with ``w |gain| > need`` (0 when need <= 0: the limit fails at rest)."""
    if need <= 0.0:
        return 0.0
    if gain == 0.0:
        return math.inf
    return need / abs(gain)


def forward_slip_onset(mu: float, beta: float, alpha: float = 0.0) -> float:
    """Smallest w at which the point, in contact, starts to slide forward (+x).

    Forward slide starts when the friction needed to stick exceeds mu N backwards:
    ``sin(alpha) + w s cos(beta) > mu (cos(alpha) - w s sin(beta))`` with ``s = sin(phi)``;
    times cos(rho): ``w s cos(beta - rho) > sin(rho - alpha)``, first met at ``|s| = 1``:

        w_forward = sin(rho - alpha) / |cos(beta - rho)|

    0 when tan(alpha) >= mu (the point slides without vibration). It lies below
    ``liftoff_onset`` whenever cos(beta - alpha) > 0: the friction limit mu N vanishes at
    lift-off while the needed friction does not.
    """
    rho = friction_angle(mu)
    return _onset(math.sin(rho - alpha), math.cos(beta - rho))


def backward_slip_onset(mu: float, beta: float, alpha: float = 0.0) -> float:
    """Smallest w at which the point, in contact, starts to slide backward (-x).

    Backward slide starts when the friction needed to stick exceeds mu N forwards:
    ``-sin(alpha) - w s cos(beta) > mu (cos(alpha) - w s sin(beta))``; times cos(rho):
    ``-w s cos(beta + rho) > sin(rho + alpha)``, first met at ``|s| = 1``:

        w_backward = sin(rho + alpha) / |cos(beta + rho)|

    0 when tan(-alpha) >= mu (uphill steeper than the friction angle). When
    beta + rho > pi/2 the value exceeds ``liftoff_onset`` (it needs a negative normal
    load): the point then never slides backward while in contact.
    """
    rho = friction_angle(mu)
    return _onset(math.sin(rho + alpha), math.cos(beta + rho))


def liftoff_onset(beta: float, alpha: float = 0.0) -> float:
    """w at which the point first leaves the plate (throw number Gamma = 1).

    ``N = 0`` at the phase ``sin(phi) = 1`` first when ``w sin(beta) = cos(alpha)``:
    ``w_liftoff = cos(alpha) / sin(beta)`` (inf for beta <= 0: no normal vibration).
    """
    if math.sin(beta) <= 0.0:
        return math.inf
    return math.cos(alpha) / math.sin(beta)


# --- closed form: plastic hopping ------------------------------------------------------------

def _theta_minus_sin(theta: float) -> float:
    """``theta - sin(theta)`` without cancellation for small theta."""
    if abs(theta) < 0.1:
        t2 = theta * theta
        return theta * t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)))
    return theta - math.sin(theta)


def _one_minus_cos(theta: float) -> float:
    """``1 - cos(theta)`` without cancellation."""
    return 2.0 * math.sin(0.5 * theta) ** 2


def hopping_flight(gamma: float) -> tuple[float, float]:
    """Lift-off phase phi0 and flight angle theta (omega * flight time) of a plastic hop.

    The point leaves the plate when N = 0: ``sin(phi0) = 1 / Gamma``. Relative to the plate,
    in units of A sin(beta), the gap after lift-off is
    ``z(theta) = cos(phi0) (theta - sin theta) + sin(phi0) (1 - cos theta) - theta^2 / (2 Gamma)``;
    it grows while ``theta < pi - 2 phi0`` and falls afterwards, so landing is its one root
    in ``(pi - 2 phi0, 2 pi)``, present while ``Gamma cos(phi0) < pi``, i.e.
    ``1 < Gamma < sqrt(1 + pi^2)`` (``HOPPING_LIMIT``; flight shorter than one period).
    """
    if not 1.0 < gamma < HOPPING_LIMIT:
        raise ValueError(f"plastic period-one hopping needs 1 < Gamma < {HOPPING_LIMIT:.4f}, "
                         f"got {gamma}")
    phi0 = math.asin(1.0 / gamma)

    def gap(theta: float) -> float:
        return (math.cos(phi0) * _theta_minus_sin(theta) + math.sin(phi0) * _one_minus_cos(theta)
                - theta**2 / (2.0 * gamma))

    return phi0, brentq(gap, math.pi - 2.0 * phi0, _TWO_PI, xtol=1e-15)


def hopping_velocity_closed_form(A: float, f: float, beta: float, alpha: float = 0.0,
                                 g: float = G) -> float:
    """Mean transport velocity [m/s] of plastic hopping without sliding (large mu, e = 0).

    Assumptions: the point sticks in contact (mu large enough that the sliding just before
    lift-off, which scales as 1/mu, is negligible), leaves at ``sin(phi0) = 1/Gamma`` with the
    plate's velocity, lands after the flight angle theta of ``hopping_flight`` (one flight a
    period, ``1 < Gamma < sqrt(1 + pi^2)``) and stops on the plate at landing (the impact
    friction mu |v_n| kills the tangential relative velocity). During the flight the relative
    displacement is ``x = g sin(alpha) tau^2/2 + A cos(beta) [cos phi0 (theta - sin theta) +
    sin phi0 (1 - cos theta)]``; the landing condition replaces the bracket by
    ``theta^2 / (2 Gamma)``, so one period moves the point by
    ``g theta^2 cos(alpha - beta) / (2 omega^2 sin(beta))`` and

        v = g theta^2 cos(alpha - beta) / (4 pi omega sin(beta)).
    """
    _, theta = hopping_flight(throw_number(A, f, beta, alpha, g))
    omega = _TWO_PI * f
    return g * theta**2 * math.cos(alpha - beta) / (4.0 * math.pi * omega * math.sin(beta))


# --- piecewise analytic integration ------------------------------------------------------------

@dataclass(frozen=True)
class _Drive:
    """Relative acceleration ``g (c0 + c1 sin(omega t))`` of one phase, integrated exactly."""

    c0: float
    c1: float
    g: float
    omega: float

    def acceleration(self, t: float) -> float:
        return self.g * (self.c0 + self.c1 * math.sin(self.omega * t))

    def velocity(self, t0: float, v0: float, t: float) -> float:
        """Velocity at t, starting with v0 at t0."""
        tau = t - t0
        half = 0.5 * self.omega * tau
        swing = 2.0 * math.sin(self.omega * t0 + half) * math.sin(half) / self.omega
        return v0 + self.g * (self.c0 * tau + self.c1 * swing)

    def displacement(self, t0: float, v0: float, t: float) -> float:
        """Displacement from t0 to t, starting with velocity v0 at t0."""
        tau = t - t0
        theta = self.omega * tau
        phi0 = self.omega * t0
        bracket = math.cos(phi0) * _theta_minus_sin(theta) + math.sin(phi0) * _one_minus_cos(theta)
        return v0 * tau + self.g * (0.5 * self.c0 * tau**2 + self.c1 * bracket / self.omega**2)

    def peak(self) -> float:
        """Bound on |acceleration|."""
        return self.g * (abs(self.c0) + abs(self.c1))


def _next_onset(phi0: float, k: float, c: float) -> float:
    """First phase after ``phi0 + _LOOK`` where ``k sin(phi) - c`` turns positive (inf if never).

    A condition that holds at every phase has no onset either (inf): the caller checks the
    current state separately.
    """
    if k == 0.0:
        return math.inf
    level = c / k
    if k > 0.0:                      # sin(phi) > level begins on the rising crossing
        if level >= 1.0 or level < -1.0:
            return math.inf
        crossing = math.asin(level)
    else:                            # sin(phi) < level begins on the falling crossing
        if level <= -1.0 or level > 1.0:
            return math.inf
        crossing = math.pi - math.asin(level)
    start = phi0 + _LOOK
    onset = crossing + _TWO_PI * math.ceil((start - crossing) / _TWO_PI)
    return onset + _TWO_PI if onset <= start else onset


def _positive_span(drive: _Drive, t0: float, rate0: float, sign: float) -> float:
    """A span after t0 over which ``sign * velocity`` (starting at rate0 >= 0) surely stays > 0.

    Either the start value outlasts the largest deceleration, or the acceleration points the
    right way until its next sign change.
    """
    peak = drive.peak()
    span = math.inf if peak == 0.0 else rate0 / peak
    phi0 = drive.omega * t0
    if sign * (drive.c0 + drive.c1 * math.sin(phi0 + _LOOK)) >= 0.0:
        turn = _next_onset(phi0, -sign * drive.c1, sign * drive.c0)
        span = max(span, (turn - phi0) / drive.omega)
    return span


def _first_zero(f, df, t0: float, t_end: float, first: float, step: float) -> float | None:
    """First time in (t0, t_end] where f, positive on (t0, t0 + first], reaches zero.

    Marches with ``step``; a sign change of f brackets the root, and a minimum of f inside a
    step (df from - to +) is checked so that short dips below zero are not missed.
    """
    a = min(t0 + max(min(first, step), 0.0), t_end)
    if f(a) <= 0.0:
        return a
    while a < t_end:
        b = min(a + step, t_end)
        if f(b) <= 0.0:
            return brentq(f, a, b, xtol=1e-15, rtol=_RTOL)
        if df(a) < 0.0 < df(b):
            m = brentq(df, a, b, xtol=1e-15, rtol=_RTOL)
            if f(m) <= 0.0:
                return brentq(f, a, m, xtol=1e-15, rtol=_RTOL)
        a = b
    return None


@dataclass(frozen=True)
class PointTransport:
    """Steady transport of a material point, averaged over whole periods after settling."""

    mean_velocity: float             # mean velocity along x relative to the plate [m/s]
    flight_fraction: float           # fractions of the averaging time [-]
    forward_slide_fraction: float
    backward_slide_fraction: float
    stick_fraction: float
    periods: int                     # periods averaged
    throw_number: float              # Gamma [-]
    vibration_ratio: float           # w = A omega^2 / g [-]


@dataclass
class _State:
    phase: str
    t: float
    x: float            # relative tangential position [m]
    vx: float           # relative tangential velocity [m/s]
    vz: float = 0.0     # relative normal velocity [m/s] (flight only)


class _PointOnPlate:
    """Phase-by-phase motion of the point relative to the plate."""

    def __init__(self, A, f, beta, alpha, mu, e, impact_friction, steps_per_period, g,
                 rest_velocity, max_bounces):
        self.omega = _TWO_PI * f
        self.period = 1.0 / f
        self.step = self.period / steps_per_period
        self.mu, self.e, self.impact_friction = mu, e, impact_friction
        self.rest_velocity, self.max_bounces = rest_velocity, max_bounces
        self.v_tol = 1e-12  # relative tangential velocity taken as zero [m/s]
        w = vibration_ratio(A, f, g)
        sb, cb, sa, ca = math.sin(beta), math.cos(beta), math.sin(alpha), math.cos(alpha)
        self.load = (ca, w * sb)  # N / (m g) = load[0] - load[1] sin(phi)

        def drive(c0: float, c1: float) -> _Drive:
            return _Drive(c0, c1, g, self.omega)

        self.tangential = {
            STICK: drive(0.0, 0.0),
            FORWARD: drive(sa - mu * ca, w * (cb + mu * sb)),
            BACKWARD: drive(sa + mu * ca, w * (cb - mu * sb)),
            FLIGHT: drive(sa, w * cb),
        }
        self.normal = drive(-ca, w * sb)  # relative normal acceleration in flight

    # phase selection ----------------------------------------------------------------------

    def _liftoff_onset(self, t: float) -> float:
        """Next time the normal load turns negative."""
        return _next_onset(self.omega * t, self.load[1], self.load[0]) / self.omega

    def contact_phase(self, t: float, vx: float) -> str:
        """Phase that starts at t for a point on the plate with tangential relative velocity vx."""
        phi = self.omega * t + _LOOK
        if self.load[0] - self.load[1] * math.sin(phi) < 0.0:
            return FLIGHT
        if vx > self.v_tol:
            return FORWARD
        if vx < -self.v_tol:
            return BACKWARD
        if self.tangential[FORWARD].acceleration(phi / self.omega) > 0.0:
            return FORWARD
        if self.tangential[BACKWARD].acceleration(phi / self.omega) < 0.0:
            return BACKWARD
        return STICK

    def _enter_contact(self, t: float, x: float, vx: float) -> _State:
        phase = self.contact_phase(t, vx)
        if phase == STICK or abs(vx) <= self.v_tol:
            vx = 0.0
        return _State(phase, t, x, vx)

    # phases ----------------------------------------------------------------------------------

    def _stick(self, s: _State, t_stop: float) -> tuple[float, _State | None]:
        """Stick until the normal load or the friction limit fails."""
        fwd, bwd = self.tangential[FORWARD], self.tangential[BACKWARD]
        phi0 = self.omega * s.t
        end = min(_next_onset(phi0, self.load[1], self.load[0]),   # N < 0
                  _next_onset(phi0, fwd.c1, -fwd.c0),               # forward acceleration > 0
                  _next_onset(phi0, -bwd.c1, bwd.c0)) / self.omega  # backward acceleration < 0
        if end >= t_stop:
            return t_stop, None
        return end, self._enter_contact(end, s.x, 0.0)

    def _slide(self, s: _State, t_stop: float) -> tuple[float, _State | None]:
        """Slide until the relative velocity vanishes or the point lifts off."""
        drive = self.tangential[s.phase]
        sign = 1.0 if s.phase == FORWARD else -1.0
        t_lift = min(self._liftoff_onset(s.t), t_stop)
        t_rest = _first_zero(lambda t: sign * drive.velocity(s.t, s.vx, t),
                             lambda t: sign * drive.acceleration(t),
                             s.t, t_lift, _positive_span(drive, s.t, sign * s.vx, sign), self.step)
        end = t_lift if t_rest is None else t_rest
        if end >= t_stop:
            return t_stop, None
        x = s.x + drive.displacement(s.t, s.vx, end)
        if t_rest is None:
            return end, _State(FLIGHT, end, x, drive.velocity(s.t, s.vx, end), 0.0)
        return end, self._enter_contact(end, x, 0.0)

    def _flight(self, s: _State, t_stop: float, bounces: int) -> tuple[float, _State | None]:
        """Fly until the gap to the plate closes, then apply the impact."""
        def gap(t: float) -> float:
            return self.normal.displacement(s.t, s.vz, t)

        def closing(t: float) -> float:
            return self.normal.velocity(s.t, s.vz, t)

        t_land = _first_zero(gap, closing, s.t, t_stop,
                             _positive_span(self.normal, s.t, s.vz, 1.0), self.step)
        if t_land is None or t_land >= t_stop:
            return t_stop, None
        drive = self.tangential[FLIGHT]
        x = s.x + drive.displacement(s.t, s.vx, t_land)
        return t_land, self._impact(t_land, x, drive.velocity(s.t, s.vx, t_land),
                                    min(closing(t_land), 0.0), bounces)

    def _impact(self, t: float, x: float, vx: float, vz: float, bounces: int) -> _State:
        """Restitution in the normal direction, Coulomb impulse in the tangential one."""
        approach = -vz
        rebound = self.e * approach
        if self.impact_friction:
            vx = math.copysign(max(abs(vx) - self.mu * (1.0 + self.e) * approach, 0.0), vx)
        if rebound < self.rest_velocity or bounces >= self.max_bounces:
            return self._enter_contact(t, x, vx)   # comes to rest in the normal direction
        return _State(FLIGHT, t, x, vx, rebound)

    # driver ----------------------------------------------------------------------------------

    def run(self, t_start: float, t_stop: float) -> tuple[float, dict[str, float]]:
        """Displacement over [t_start, t_stop] and the time spent in each phase there."""
        times = {STICK: 0.0, FORWARD: 0.0, BACKWARD: 0.0, FLIGHT: 0.0}
        s = self._enter_contact(0.0, 0.0, 0.0)   # starts at rest on the plate
        x_start = None
        bounces, bounce_period = 0, 0
        events, max_events = 0, 1000 * math.ceil(t_stop / self.period) + 1000
        while True:
            if s.phase == STICK:
                end, nxt = self._stick(s, t_stop)
            elif s.phase == FLIGHT:
                end, nxt = self._flight(s, t_stop, bounces)
            else:
                end, nxt = self._slide(s, t_stop)
            times[s.phase] += max(0.0, end - max(s.t, t_start))
            if x_start is None and end >= t_start:
                x_start = s.x + self.tangential[s.phase].displacement(s.t, s.vx, t_start)
            if nxt is None:
                return s.x + self.tangential[s.phase].displacement(s.t, s.vx, t_stop) - x_start, times
            if s.phase == FLIGHT and nxt.phase == FLIGHT and nxt.vz > 0.0:   # a bounce
                period_index = int(end / self.period)
                bounces = bounces + 1 if period_index == bounce_period else 1
                bounce_period = period_index
            events += 1
            if events > max_events:
                raise RuntimeError("point_theory: too many phase changes (chattering not resolved)")
            s = nxt


def simulate_point(A: float, f: float, beta: float, alpha: float, mu: float, e: float = 0.0,
                   periods: int = 20, settle_periods: int = 10, impact_friction: bool = True,
                   steps_per_period: int = 200, g: float = G, rest_velocity: float = 1e-6,
                   max_bounces: int = 100) -> PointTransport:
    """Transport of a material point on the vibrating plate, phase by phase.

    The point starts at rest on the plate at t = 0 and runs ``settle_periods`` periods before
    ``periods`` whole periods are averaged. Phases: stick, forward slide, backward slide and
    flight, each integrated in closed form; switching instants come from the analytic onset of
    ``N < 0`` or of the friction limit, and from root finding (``steps_per_period`` bracketing
    steps a period) for zero relative velocity and for landing. A bounce whose rebound speed
    ``e |v_n|`` is below ``rest_velocity`` [m/s], or beyond ``max_bounces`` in one period, ends
    in contact (chattering resolved as rest in the normal direction).
    """
    if (A < 0.0 or f <= 0.0 or not 0.0 <= mu < math.inf or not 0.0 <= e < 1.0 or periods < 1
            or settle_periods < 0):
        raise ValueError("need A >= 0, f > 0, finite mu >= 0, 0 <= e < 1, periods >= 1, "
                         "settle_periods >= 0")
    point = _PointOnPlate(A, f, beta, alpha, mu, e, impact_friction, steps_per_period, g,
                          rest_velocity, max_bounces)
    t_start = settle_periods / f
    duration = periods / f
    displacement, times = point.run(t_start, t_start + duration)
    return PointTransport(
        mean_velocity=displacement / duration,
        flight_fraction=times[FLIGHT] / duration,
        forward_slide_fraction=times[FORWARD] / duration,
        backward_slide_fraction=times[BACKWARD] / duration,
        stick_fraction=times[STICK] / duration,
        periods=periods,
        throw_number=throw_number(A, f, beta, alpha, g),
        vibration_ratio=vibration_ratio(A, f, g),
    )


def rolling_sphere_velocity(A: float, f: float, beta: float, mu: float, e: float = 0.0,
                            start_velocity: float = 0.0, **options) -> float:
    """Mean velocity of a solid sphere that rolls, slides and flies on the untilted plate [m/s]:
    v = 2/7 v_point(7 mu / 2) + 5/7 K.

    Every force on the sphere acts at its contact point (no rolling resistance), so with its
    slip u = x' - r w_y and K = x' + 2/5 r w_y (x' relative to the plate, I = 2/5 m r^2):
    u' = g_x + 7/2 F / m (a material point with friction 7 mu / 2, impulses included) and
    K' = g_x, the plate's inertial field along x, so K's mean stays what it was at the start,
    where the sphere lay at rest on the plate moving at ``start_velocity`` along x: A w cos beta
    for a plate switched on at s = A sin(w t), 0 for one that ran up from rest. x' = 2/7 u + 5/7 K.
    ``options``: more of :func:`simulate_point`'s (periods, settle_periods, ...)."""
    point = simulate_point(A, f, beta, 0.0, 3.5 * mu, e=e, **options)
    return 2.0 / 7.0 * point.mean_velocity + 5.0 / 7.0 * start_velocity
