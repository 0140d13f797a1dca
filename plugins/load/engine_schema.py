"""The native particle engine's settings and state layout, written once.

Everything the engine ``vibro.dem`` (``plugins/load/native/``) and Python must agree on lives
here as plain data, and every other view is derived from it:

- ``SETTINGS``: the instance's config keys (type, unit, default, range, choices, one-line doc)
  and the bulk load's SI ``--set`` name of each (``param``; None for the engine's own keys).
- ``HEADER``, ``STATE`` and ``HISTORY``: the plugin state's header fields and blocks, in order,
  with their widths.
- ``CONSTANTS`` and ``FORMULAS``: the numbers and the expressions both sides use (the
  largest step over the Rayleigh time, the damping factor of a restitution, the Rayleigh time,
  a kinematic drive's run-up and the frame acceleration under it).

``setup.py`` writes the C header the engine compiles against from it (:func:`c_header`, as
``engine_schema.h`` in the build's include folder; never committed):
the attribute table, the validation ranges and their messages, the header offsets, the state
layout, the constants and the formulas. ``plugins/load/dem.py`` takes its attribute names,
header fields, state views and formulas from it. The module imports only the standard library,
so the bulk load's parameters exist where the engine was not built (``VIBRO_NO_NATIVE=1``).

    python plugins/load/engine_schema.py --header engine_schema.h   # the C header
    python plugins/load/engine_schema.py --markdown                 # the tables of native/README.md
"""

from __future__ import annotations

import hashlib
import math
import re
import sys
from dataclasses import dataclass

KINDS = ("double", "int", "choice", "vector", "text")
PER = ("instance", "wall", "particle", "slot")   # what a block's width counts: once, per wall, per particle, per history slot


@dataclass(frozen=True)
class Setting:
    """One config key of an engine instance (``<config key="radius" value="0.002"/>``).

    key: the config key. param: the bulk load's SI ``--set`` name of it, None where the engine
    alone has it. kind: double, int (a whole number), choice (one of ``choices``; the default is
    the first), vector (``size`` numbers separated by spaces; 0: any number, read by the
    engine's own code), text. unit: SI unit, ``-`` for none. default: the value when the key is
    not given; None: required (a double or int without ``default_from``) or absent (a vector or
    text: the feature is off). default_from, default_factor: the default is ``default_factor``
    times the value of that other setting. minimum, maximum: the range of a number (of each of a
    vector's numbers), inclusive unless ``exclusive`` (the minimum) or ``exclusive_maximum``.
    doc: what it is, one line.
    """

    key: str
    kind: str
    unit: str
    doc: str
    param: str | None = None
    default: float | str | tuple[float, ...] | None = None
    minimum: float | None = None
    maximum: float | None = None
    exclusive: bool = False
    exclusive_maximum: bool = False
    choices: tuple[str, ...] = ()
    size: int = 1
    default_from: str | None = None
    default_factor: float = 1.0

    def range_text(self) -> str:
        """What a value must be, as the engine's messages say it ("must lie in (-1, 0.5)")."""
        if self.kind == "choice":
            return "must be " + " or ".join(self.choices)
        low = None if self.minimum is None else _number(self.minimum)
        high = None if self.maximum is None else _number(self.maximum)
        whole = "a whole number " if self.kind == "int" else ""
        each = f"{self.size} numbers, each " if self.kind == "vector" and self.size > 1 else ""
        if low is not None and high is not None:
            if self.kind == "int" and not self.exclusive and not self.exclusive_maximum:
                return f"must be {each}{whole}in {low}..{high}"
            left, right = "(" if self.exclusive else "[", ")" if self.exclusive_maximum else "]"
            return f"must be {each}{whole}in {left}{low}, {high}{right}"
        if low is not None:
            return f"must be {each}{whole}{'>' if self.exclusive else '>='} {low}"
        if high is not None:
            return f"must be {each}{whole}{'<' if self.exclusive_maximum else '<='} {high}"
        if self.kind == "vector" and self.size > 0:
            return f"must be {self.size} numbers"
        return f"must be {whole.strip() or 'given'}" if self.kind == "int" else ""


@dataclass(frozen=True)
class Field:
    """A header field of the state: ``width`` doubles, in order from slot 0."""

    name: str
    width: int
    doc: str


@dataclass(frozen=True)
class Block:
    """A block of the state: ``width`` doubles per ``per`` (instance, wall, particle, slot)."""

    name: str
    per: str
    width: int
    doc: str


@dataclass(frozen=True)
class Constant:
    name: str
    value: float
    doc: str


@dataclass(frozen=True)
class Formula:
    """An expression both sides evaluate: C as generated into the header (static inline), Python
    by :func:`formula`. ``steps`` name intermediate values in order; ``guard``: (condition,
    value), the value where the condition holds. The expressions use + - * / ( ), comparisons,
    numbers, the arguments, the steps' names and log, sqrt, pi only: the same text reads the
    same in C and in Python (no division of two whole numbers)."""

    name: str
    args: tuple[str, ...]
    doc: str
    result: str
    steps: tuple[tuple[str, str], ...] = ()
    guard: tuple[str, str] | None = None


# -- constants -------------------------------------------------------------------------------------
CONSTANTS = (
    Constant("RAYLEIGH_SHARE", 0.5, "largest step / Rayleigh time of the smallest sphere (LIGGGHTS converges at "
             "48 % of it on the vibrating bed: docs/validation/liggghts.md)"),
    Constant("MAX_THREADS", 64, "most threads of a step (config threads)"),
    Constant("THREAD_PARTICLES", 500, "fewest particles a thread takes when config threads is 0 (at N = 1000, 2 "
             "threads gave 1.3-1.5 times one on the 2-core VM; smaller shares not measured)"),
    Constant("MAX_MEMBERS", 27, "most spheres of a clump (config clump; 27: a cube as 3 x 3 x 3)"),
    Constant("MAX_CONTACTS", 64, "most history slots per particle (config max_contacts)"),
    Constant("HISTORY_BANKS", 2, "banks of contact history: compute reads the current one and writes the other"),
    Constant("POUR_PITCH", 2.2, "the pour's lattice pitch / the largest bounding radius (native/pour.c)"),
    Constant("POUR_LIFT", 1.05, "the pour's first layer of centres above the bottom / that radius"),
    Constant("POUR_JITTER", 0.05, "largest move of a poured centre along an axis / that radius (gaps >= 0.02 of it)"),
    Constant("POUR_SITES_FILLED", 0.6, "share of the pour's lattice sites that hold a particle, taken at random"),
    Constant("POUR_SEED_OFFSET", 7919, "the pour draws its radii from seed, its sites and jitter from seed + this"),
)
_C = {c.name: c.value for c in CONSTANTS}
RAYLEIGH_SHARE = _C["RAYLEIGH_SHARE"]
MAX_THREADS = int(_C["MAX_THREADS"])
THREAD_PARTICLES = int(_C["THREAD_PARTICLES"])
MAX_MEMBERS = int(_C["MAX_MEMBERS"])
HISTORY_BANKS = int(_C["HISTORY_BANKS"])

# -- settings --------------------------------------------------------------------------------------
_MATERIAL = (  # (key, param, unit, default, doc, range)
    ("youngs_modulus", "youngs_modulus_pa", "Pa", 1e7, "Young's modulus", dict(minimum=0.0, exclusive=True)),
    ("poisson", "poisson_ratio", "-", 0.3, "Poisson's ratio",
     dict(minimum=-1.0, exclusive=True, maximum=0.5, exclusive_maximum=True)),
    ("restitution", "restitution", "-", 0.5, "coefficient of restitution (mapped to the Hertz dashpot)",
     dict(minimum=0.0, maximum=1.0)),
    ("friction", "friction", "-", 0.5, "Coulomb friction coefficient", dict(minimum=0.0)),
    ("rolling_friction", "rolling_friction", "-", 0.0, "rolling resistance coefficient (cdt: torque mu_r kn dn R*)",
     dict(minimum=0.0)),
)


def _materials() -> tuple[Setting, ...]:
    particle = tuple(Setting(key, "double", unit, f"{doc}, particle-particle", param=param, default=default, **rng)
                     for key, param, unit, default, doc, rng in _MATERIAL)
    # the trough's: the particles' value by default (the bulk load passes its rolling_friction for both)
    wall = tuple(Setting(f"wall_{key}", "double", unit, f"{doc}, particle-wall (default: the particles')",
                         param=None if key == "rolling_friction" else f"wall_{param}", default_from=key, **rng)
                 for key, param, unit, _, doc, rng in _MATERIAL)
    return particle, wall


_PARTICLE_MATERIAL, _WALL_MATERIAL = _materials()

# The order is the attribute order MuJoCo stores an instance's config in (mjModel.plugin_attr).
SETTINGS: tuple[Setting, ...] = (
    Setting("count", "int", "-", "number of particles (the state's size)", param="count", minimum=1.0, maximum=1e8),
    Setting("radius", "double", "m", "mean particle radius", param="radius_m", default=0.002, minimum=0.0,
            exclusive=True),
    Setting("radius_spread", "double", "-", "relative half-width of the uniform radius distribution of the "
            "starting bed", param="radius_spread", default=0.0, minimum=0.0, maximum=1.0, exclusive_maximum=True),
    Setting("density", "double", "kg/m^3", "particle density", param="density_kg_m3", default=2500.0, minimum=0.0,
            exclusive=True),
    *_PARTICLE_MATERIAL,
    *_WALL_MATERIAL,
    Setting("skin", "double", "m", "neighbour-list skin: lists are rebuilt once something moved half of it "
            "(default 0.4 radius)", default_from="radius", default_factor=0.4, minimum=0.0, exclusive=True),
    Setting("max_contacts", "int", "-", "contact history slots per particle (a contact without a free slot "
            "starts with no spring; header overflow counts them)", default=16.0, minimum=1.0,
            maximum=_C["MAX_CONTACTS"]),
    Setting("fill", "vector", "m", "box the starting bed is poured into, x0 y0 z0 x1 y1 z1 (body frame at qpos0): the "
            "pour's lattice along x0..x1, centred across y0..y1, its layers from z0 up, no higher than z1 (a box "
            "given that does not hold the count is refused; the default takes any count); vibro's bulk load reads "
            "x0..x1 as its region (it pours across the bottom's width from its top face)",
            default=(-0.05, -0.02, 0.0, 0.05, 0.02, 0.05), size=6),
    Setting("seed", "double", "-", "seed of the pour: numpy.random.default_rng(seed) draws the radii, "
            f"default_rng(seed + {int(_C['POUR_SEED_OFFSET'])}) the lattice sites and the jitter (native/pour.c)", param="seed", default=1.0, minimum=0.0,
            maximum=1e9),
    Setting("color", "vector", "-", "rgba of the particles in the viewer", default=(0.85, 0.7, 0.4, 1.0), size=4),
    Setting("tangential_cap", "choice", "-", "the Coulomb limit caps the whole tangential force (total) or its "
            "spring only, the dashpot on top (spring, LIGGGHTS)", param="tangential_cap", default="total",
            choices=("total", "spring")),
    Setting("periodic", "vector", "m", "periodic along one axis: origin (3), axis (3), length > 0, world frame "
            "(absent: not periodic)", size=7),
    Setting("threads", "int", "-", "OpenMP threads of a step; 0: the cores this process may use, at most one a "
            "THREAD_PARTICLES particles (a run repeats bit for bit for a given count)",
            param="threads", default=0.0, minimum=0.0, maximum=_C["MAX_THREADS"]),
    Setting("probe_geom", "text", "-", "box geom whose top face is the trough bottom: the transport probes' frame "
            "(absent: no probes)"),
    Setting("probe", "vector", "-", "the probes: section [m from the inlet], fell-off margin [m], steps without "
            "contact that make a flight, rise / radius of a flight, 1 to count the inlet end as outside",
            default=(0.0, 0.05, 10.0, 0.01, 0.0), size=5),
    Setting("clump", "vector", "-", f"the particle's shape: 1..{MAX_MEMBERS} spheres, x y z r each in units of its "
            "radius, principal frame (absent: a sphere)", size=0),
    Setting("clump_mass", "double", "-", "a clump's mass / (density radius^3) (required with clump)", minimum=0.0,
            exclusive=True),
    Setting("clump_inertia", "vector", "-", "a clump's principal inertia / (density radius^5), 3 values (required "
            "with clump)", size=3, minimum=0.0, exclusive=True),
    Setting("rotation", "choice", "-", "free: the particles turn; locked: they only translate (LIGGGHTS's "
            "tflag off)", default="free", choices=("free", "locked")),
    Setting("limit_force", "choice", "-", "on: the normal force never pulls (LIGGGHTS's limitForce on); off: it "
            "may at a contact's end", param="limit_force", default="off", choices=("off", "on")),
)
BY_KEY = {s.key: s for s in SETTINGS}
BY_PARAM = {s.param: s for s in SETTINGS if s.param}

# -- state -----------------------------------------------------------------------------------------
HEADER_SIZE = 32
HEADER = (
    Field("a0", 3, "constant frame acceleration [m/s^2]"),
    Field("a1", 3, "harmonic frame acceleration amplitude [m/s^2]: a0 + a1 sin(omega t + phase), the sine under "
          "its run-up (ramp_from, ramp_s) until that ends"),
    Field("omega", 1, "its angular frequency [rad/s]"),
    Field("phase", 1, "its phase [rad]"),
    Field("steps", 1, "steps advanced"),
    Field("overflow", 1, "contacts whose history found no free slot (whole run)"),
    Field("rebuilds", 1, "neighbour-list rebuilds (whole run)"),
    Field("max_overlap", 1, "largest overlap / radius of the last compute"),
    Field("contacts", 1, "contacts of the last compute"),
    Field("wall_force", 3, "total force of the particles on the walls, last compute [N]"),
    Field("version", 1, "mjVERSION_HEADER the engine was compiled against"),
    Field("bank", 1, "which history bank is current (0 or 1)"),
    # the transport probes (config probe_geom), in the frame of that box's top face
    Field("probe_velocity", 1, "mean velocity of the active particles along the trough, relative to it [m/s]"),
    Field("probe_outside", 1, "active particles outside the trough (past its ends, below it, beside it)"),
    Field("probe_passed", 1, "mass through the section, net downstream (whole run) [kg]"),
    Field("probe_flight", 1, "particle-steps in flight, counted on landing (whole run)"),
    Field("probe_wraps", 1, "passes through the periodic boundary (whole run)"),
    # the drive's run-up (formula ramped_wave): a1's wave rises from 0 over ramp_s from ramp_from
    Field("ramp_from", 1, "when the harmonic frame acceleration's run-up starts [s]"),
    Field("ramp_s", 1, "its length [s] (0: none, the full wave from the start)"),
)
STATE = (
    Block("header", "instance", HEADER_SIZE, "the header fields (HEADER), the rest free"),
    Block("wall_normal", "wall", 1, "normal force on each wall geom, last compute [N]"),
    Block("pos", "particle", 3, "centre, world frame [m]"),
    Block("quat", "particle", 4, "orientation (a clump's; a sphere keeps the one it was given)"),
    Block("vel", "particle", 3, "velocity [m/s]"),
    Block("omega", "particle", 3, "angular velocity, world frame [rad/s]"),
    Block("radius", "particle", 1, "radius [m]"),
    Block("flag", "particle", 1, "0 parked, 1 active, 3 active with its contact history cleared at the next step"),
    Block("contacts", "particle", 1, "contacts of the last compute"),
    Block("along", "particle", 1, "probes: position along the trough at the last step [m]"),
    Block("travel", "particle", 1, "probes: length added by periodic wraps [m]"),
    Block("last_touch", "particle", 1, "probes: step of the last contact"),
    Block("rise", "particle", 1, "probes: rise since that contact [m]"),
    Block("touch_height", "particle", 1, "probes: height of that contact [m]"),
)
# then HISTORY_BANKS banks of contact history, each these blocks (named count0, slots0, count1, ...)
HISTORY = (
    Block("count", "particle", 1, "history slots in use"),
    Block("slots", "slot", 4, "max_contacts slots a particle, slot by slot (slot q of particle i at 4 (q n + i)): "
          "the partner's key (>= 0: particle j > i, (j nm + a) nm + b for spheres a, b of clumps of nm; <= -2: "
          "face f of the walls, -2 - (f nm + a)), then the tangential spring (3) [m]"),
)

# -- formulas --------------------------------------------------------------------------------------
_RUN_UP = "u * u * u * (10 - 15 * u + 6 * u * u)"   # E(u) of formula run_up, also the first step of ramped_wave
FORMULAS = (
    Formula("damping_beta", ("e",), "LIGGGHTS's damping factor of a restitution e, beta = ln e / sqrt(ln^2 e + "
            "pi^2) (the Hertz dashpot gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)); -1 at e = 0",
            guard=("e <= 0", "-1.0"), steps=(("l", "log(e)"),), result="l / sqrt(l * l + pi * pi)"),
    Formula("run_up", ("u",), "the envelope of a drive's displacement over its run-up, E(u) = u^3 (10 - 15 u + "
            "6 u^2) at u = (t - start) / length (a quintic smoothstep: E = E' = E'' = 0 at u = 0, E = 1 and "
            "E' = E'' = 0 at u = 1); 1 from u = 1 on", guard=("u >= 1", "1.0"), result=_RUN_UP),
    Formula("ramped_wave", ("sn", "cs", "u", "wl"), "the wave of the frame acceleration under the run-up, "
            "-s''/(A w^2) for a displacement s = A E(u) sin(theta) (run_up): E sin - 2 E'/wl cos - E''/wl^2 sin, with "
            "sn = sin(theta), cs = cos(theta), wl = omega times the run-up's length, E' and E'' taken in u; sn "
            "from u = 1 on", guard=("u >= 1", "sn"),
            steps=(("e", _RUN_UP), ("de", "30 * u * u * (1 - u) * (1 - u)"), ("dde", "60 * u * (1 - u) * (1 - 2 * u)")),
            result="e * sn - 2 * de / wl * cs - dde / (wl * wl) * sn"),
    Formula("rayleigh_time", ("r", "rho", "E", "nu"), "Rayleigh time of a sphere, t_R = pi r sqrt(rho / G) / "
            "(0.1631 nu + 0.8766), G = E / (2 (1 + nu)) (LIGGGHTS's check/timestep/gran) [s]",
            steps=(("shear", "E / (2 * (1 + nu))"),), result="pi * r * sqrt(rho / shear) / (0.1631 * nu + 0.8766)"),
)
BY_FORMULA = {f.name: f for f in FORMULAS}


# -- derived views ---------------------------------------------------------------------------------
def header_fields() -> dict[str, int | slice]:
    """Each header field's slot (width 1) or slice of slots, by name."""
    fields, at = {}, 0
    for field in HEADER:
        fields[field.name] = at if field.width == 1 else slice(at, at + field.width)
        at += field.width
    return fields


def blocks() -> tuple[Block, ...]:
    """The state's blocks in order, the history banks' blocks named with their bank (count0, ...)."""
    banks = tuple(Block(f"{b.name}{bank}", b.per, b.width, b.doc) for bank in range(HISTORY_BANKS) for b in HISTORY)
    return STATE + banks


def state_offsets(n: int, k: int, nwall: int) -> dict[str, tuple[int, int]]:
    """(start, stop) of each block in an instance's state of n particles, k history slots each and
    nwall walls, by name; ``total`` the state's size."""
    counts = {"instance": 1, "wall": nwall, "particle": n, "slot": n * k}
    offsets, at = {}, 0
    for block in blocks():
        size = block.width * counts[block.per]
        offsets[block.name] = (at, at + size)
        at += size
    offsets["total"] = (at, at)
    return offsets


def state_size(n: int, k: int, nwall: int) -> int:
    return state_offsets(n, k, nwall)["total"][0]


_NAMESPACE = {"log": math.log, "sqrt": math.sqrt, "pi": math.pi, "__builtins__": {}}


def formula(name: str):
    """The formula ``name`` as a Python function of its arguments."""
    f = BY_FORMULA[name]
    code = [(step, compile(expr, f"<{name}:{step}>", "eval")) for step, expr in f.steps]
    result = compile(f.result, f"<{name}>", "eval")
    guard = None if f.guard is None else (compile(f.guard[0], f"<{name}:guard>", "eval"),
                                          compile(f.guard[1], f"<{name}:guard>", "eval"))

    def evaluate(*args: float) -> float:
        scope = dict(zip(f.args, (float(a) for a in args)))
        if guard is not None and eval(guard[0], _NAMESPACE, scope):
            return float(eval(guard[1], _NAMESPACE, scope))
        for step, expr in code:
            scope[step] = eval(expr, _NAMESPACE, scope)
        return float(eval(result, _NAMESPACE, scope))

    evaluate.__name__ = name
    evaluate.__doc__ = f.doc
    return evaluate


def check() -> None:
    """The schema's own consistency (names, kinds, defaults, formulas); raises ValueError."""
    keys = [s.key for s in SETTINGS]
    if len(set(keys)) != len(keys) or len(BY_PARAM) != len([s for s in SETTINGS if s.param]):
        raise ValueError("engine_schema: a config key or a param appears twice")
    for s in SETTINGS:
        if s.kind not in KINDS or not re.fullmatch(r"[a-z][a-z0-9_]*", s.key):
            raise ValueError(f"engine_schema: setting {s.key!r} has kind {s.kind!r}")
        if s.kind == "choice" and (len(s.choices) < 2 or s.default != s.choices[0]):
            raise ValueError(f"engine_schema: choice {s.key!r} must list its choices, the default first")
        if s.default_from is not None and (s.default_from not in BY_KEY or s.default is not None):
            raise ValueError(f"engine_schema: setting {s.key!r} takes its default from {s.default_from!r}")
        if s.kind == "vector" and s.default is not None and len(s.default) != s.size:
            raise ValueError(f"engine_schema: vector {s.key!r} has {len(s.default)} default numbers, not {s.size}")
    if sum(f.width for f in HEADER) > HEADER_SIZE or any(b.per not in PER for b in blocks()):
        raise ValueError("engine_schema: the header is larger than its block, or a block counts an unknown thing")
    allowed = re.compile(r"^[\sA-Za-z_0-9.+\-*/()<>=]*$")
    for f in FORMULAS:
        names = set(f.args) | {s for s, _ in f.steps} | {"log", "sqrt", "pi"}
        for text in [e for _, e in f.steps] + [f.result] + list(f.guard or ()):
            used = set(re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text))
            if not allowed.match(text) or used - names or re.search(r"(?<![\w.])\d+\s*/\s*\d+(?![\w.])", text):
                raise ValueError(f"engine_schema: formula {f.name}: {text!r} does not read the same in C and Python")


# -- the C header ------------------------------------------------------------------------------------
def _number(value: float) -> str:
    """A number as both C and Python read it back exactly (shortest round trip)."""
    value = float(value)
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def _c_double(value: float) -> str:
    text = repr(float(value))
    return text if any(c in text for c in ".en") else text + ".0"


def _c_string(text: str | None) -> str:
    if text is None:
        return "NULL"
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _c_setting(s: Setting) -> str:
    vector = s.default if isinstance(s.default, tuple) else ()
    number = s.default if isinstance(s.default, float) and s.kind in ("double", "int") else None
    fields = [
        f".key = {_c_string(s.key)}", f".kind = SETTING_{s.kind.upper()}", f".unit = {_c_string(s.unit)}",
        f".has_default = {int(number is not None or bool(vector))}",
        f".dflt = {{{', '.join(_c_double(v) for v in (vector or ([number] if number is not None else [0.0])))}}}",
        f".default_from = {('S_' + s.default_from.upper()) if s.default_from else -1}",
        f".default_factor = {_c_double(s.default_factor)}",
        f".has_minimum = {int(s.minimum is not None)}", f".minimum = {_c_double(s.minimum or 0.0)}",
        f".minimum_exclusive = {int(s.exclusive)}",
        f".has_maximum = {int(s.maximum is not None)}", f".maximum = {_c_double(s.maximum or 0.0)}",
        f".maximum_exclusive = {int(s.exclusive_maximum)}",
        f".size = {s.size}", f".nchoice = {len(s.choices)}",
        f".choices = {{{', '.join(_c_string(c) for c in s.choices) or 'NULL'}}}",
        f".range = {_c_string(s.range_text())}", f".doc = {_c_string(s.doc)}",
    ]
    return "  {" + ", ".join(fields) + "},"


def _c_formula(f: Formula) -> list[str]:
    lines = [f"// {f.doc}", f"static inline double {f.name}({', '.join('double ' + a for a in f.args)}) {{",
             "  const double pi = 3.14159265358979323846;"]
    if f.guard:
        lines.append(f"  if ({f.guard[0]}) return {f.guard[1]};")
    lines += [f"  const double {step} = {expr};" for step, expr in f.steps]
    lines += [f"  return {f.result};", "}"]
    if "pi" not in " ".join([e for _, e in f.steps] + [f.result]):
        lines.pop(2)
    return lines


def _c_layout() -> list[str]:
    plain = [b.name for b in STATE]
    history = [b.name for b in HISTORY]
    count = {"instance": "1", "wall": "nwall", "particle": "n", "slot": "k * n"}
    lines = ["// the state's blocks: offsets into an instance's state (mjData.plugin_state)",
             "typedef struct {", f"  int {', '.join(plain)};",
             f"  int {', '.join(f'{h}[{HISTORY_BANKS}]' for h in history)};", "  int total;", "} StateLayout;", "",
             "static inline StateLayout state_layout(int n, int k, int nwall) {",
             "  StateLayout o;", "  int at = 0;", "  (void)k;"]
    for b in STATE:
        size = str(b.width) if b.per == "instance" else f"{b.width} * {count[b.per]}"
        lines.append(f"  o.{b.name} = at;")
        lines.append(f"  at += {size};")
    lines.append(f"  for (int b = 0; b < {HISTORY_BANKS}; b++) {{")
    for b in HISTORY:
        lines.append(f"    o.{b.name}[b] = at;")
        lines.append(f"    at += {b.width} * {count[b.per]};")
    lines += ["  }", "  o.total = at;", "  return o;", "}", "",
              f"#define STATE_BLOCKS {len(blocks())}  // the blocks, history banks included",
              "// the blocks' offsets in the schema's order (count0, slots0, count1, ...), then the total",
              "static inline void state_offsets(const StateLayout* o, int* out) {"]
    at = 0
    for name in plain:
        lines.append(f"  out[{at}] = o->{name};")
        at += 1
    for bank in range(HISTORY_BANKS):
        for name in history:
            lines.append(f"  out[{at}] = o->{name}[{bank}];")
            at += 1
    lines += [f"  out[{at}] = o->total;", "}"]
    return lines


def _c_body() -> list[str]:
    out = ["#include <math.h>", "#include <stddef.h>", ""]
    for c in CONSTANTS:
        out.append(f"#define {c.name} {_number(c.value)}  // {c.doc}")
    out += ["", "// the header's fields (slots of the state)", "enum {"]
    at = 0
    for field in HEADER:
        out.append(f"  H_{field.name.upper()} = {at},  // {field.doc}{f' ({field.width})' if field.width > 1 else ''}")
        at += field.width
    out += [f"  HEADER = {HEADER_SIZE}", "};", ""]
    out += _c_layout() + [""]
    out += ["// the settings (config keys), in MuJoCo's attribute order",
            "enum { " + ", ".join(f"SETTING_{k.upper()}" for k in KINDS) + " };",
            "enum {", *[f"  S_{s.key.upper()}," for s in SETTINGS], "  NSETTING", "};",
            "typedef struct {",
            "  const char* key;",
            "  int kind;  // SETTING_*",
            "  const char* unit;",
            "  int has_default;",
            "  double dflt[8];  // the default (a vector's numbers)",
            "  int default_from;  // S_* whose value times default_factor is the default, -1: none",
            "  double default_factor;",
            "  int has_minimum;", "  double minimum;", "  int minimum_exclusive;",
            "  int has_maximum;", "  double maximum;", "  int maximum_exclusive;",
            "  int size;  // numbers of a vector (0: any)",
            "  int nchoice;", "  const char* choices[4];",
            "  const char* range;  // what a value must be (the messages')",
            "  const char* doc;",
            "} Setting;",
            "extern const Setting kSettings[NSETTING];",
            "extern const char* const kAttributes[NSETTING];",
            "#ifdef VIBRO_SCHEMA_TABLES  // defined in one translation unit",
            "const Setting kSettings[NSETTING] = {",
            *[_c_setting(s) for s in SETTINGS], "};",
            "const char* const kAttributes[NSETTING] = {",
            *[f"  {_c_string(s.key)}," for s in SETTINGS], "};",
            "#endif", ""]
    for f in FORMULAS:
        out += _c_formula(f) + [""]
    return out


def digest() -> str:
    """A digest of the schema as the C header has it (the library reports the one it was built from)."""
    return hashlib.sha256("\n".join(_c_body()).encode()).hexdigest()[:16]


def c_header() -> str:
    """The C header ``engine_schema.h`` the engine compiles against."""
    check()
    head = ["// Generated from plugins/load/engine_schema.py (setup.py writes it before compiling): do not edit.",
            "// python plugins/load/engine_schema.py --header engine_schema.h",
            "#ifndef VIBRO_ENGINE_SCHEMA_H", "#define VIBRO_ENGINE_SCHEMA_H", "",
            f'#define VIBRO_SCHEMA_DIGEST "{digest()}"', ""]
    return "\n".join(head + _c_body() + ["#endif  // VIBRO_ENGINE_SCHEMA_H", ""])


# -- documentation -----------------------------------------------------------------------------------
def markdown_layout() -> str:
    """The header and the blocks of the state as Markdown tables (plugins/load/native/README.md)."""
    rows = ["| slot | field | width | meaning |", "|---|---|---|---|"]
    at = 0
    for field in HEADER:
        rows.append(f"| {at} | `{field.name}` | {field.width} | {field.doc} |")
        at += field.width
    rows += ["", "| block | doubles | meaning |", "|---|---|---|"]
    per = {"instance": "", "wall": " per wall", "particle": " per particle", "slot": " per slot (max_contacts a particle)"}
    for block in blocks():
        rows.append(f"| `{block.name}` | {block.width}{per[block.per]} | {block.doc} |")
    return "\n".join(rows) + "\n"


def markdown_settings() -> str:
    """The settings as a Markdown table (plugins/load/native/README.md): the config key, the bulk
    load's ``--set`` name, unit, default, what a value must be, and what it is."""
    rows = ["| config key | `--set load.` | unit | default | value | meaning |", "|---|---|---|---|---|---|"]
    for s in SETTINGS:
        if s.default_from:
            default = f"{'' if s.default_factor == 1.0 else _number(s.default_factor) + ' x '}`{s.default_from}`"
        elif s.default is None:
            default = "required" if s.kind in ("double", "int") else "off"
        elif isinstance(s.default, tuple):
            default = " ".join(_number(v) for v in s.default)
        else:
            default = s.default if isinstance(s.default, str) else _number(s.default)
        param = f"`{s.param}`" if s.param else ""
        rows.append(f"| `{s.key}` | {param} | {s.unit} | {default} | {s.range_text()} | {s.doc} |")
    return "\n".join(rows) + "\n"


def main(argv: list[str]) -> int:
    if len(argv) == 2 and argv[0] == "--header":
        with open(argv[1], "w", encoding="utf-8") as out:
            out.write(c_header())
        return 0
    if argv == ["--markdown"]:
        sys.stdout.write(markdown_settings() + "\n" + markdown_layout())
        return 0
    sys.stderr.write(__doc__.split("\n\n")[-1])
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
