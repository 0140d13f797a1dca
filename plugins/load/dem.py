"""The native particle engine ``vibro.dem``: loading, its state as numpy views, its time step.

The engine is a MuJoCo engine plugin compiled from ``plugins/load/native/`` at install (see
README.md there for the stages of a step and the state layout). Its settings and state layout
are defined once, in :mod:`vibro.plugins.load.engine_schema`: this module's ATTRIBUTES,
HEADER_FIELDS, state views, RAYLEIGH_SHARE and damping mapping come from there, and so does the
C header the engine compiles against. ``import mujoco`` registers it in every process through
the entry point ``mujoco.plugins`` -> :func:`register_engine`, so a scene declaring
``<plugin plugin="vibro.dem">`` opens in ``python -m mujoco.viewer`` too.

This module imports nothing of vibro beyond the schema at import time: the entry point runs
while ``mujoco`` is still being imported.
"""

from __future__ import annotations

import ctypes
import functools
import importlib.machinery
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vibro.plugins.load import engine_schema as schema

PLUGIN = "vibro.dem"
HEADER_FIELDS = schema.header_fields()   # header slots of the state, by name (int or slice)
ATTRIBUTES = tuple(setting.key for setting in schema.SETTINGS)   # MuJoCo's attribute order
_registered = False
_load_error = ""


def library_path() -> Path | None:
    """The compiled engine next to this file, or None when it was not built."""
    here = Path(__file__).parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        candidate = here / f"_dem_engine{suffix}"
        if candidate.is_file():
            return candidate
    return None


def register_engine() -> bool:
    """Register the engine with MuJoCo (the ``mujoco.plugins`` entry point); False when it was
    not built or does not load (``_load_error`` says why). Safe to call again."""
    global _registered, _load_error
    if _registered:
        return True
    path = library_path()
    if path is None:
        return False
    import mujoco

    try:   # it links the libmujoco it was built against: another MuJoCo's does not do
        ctypes.CDLL(str(path))
    except OSError as error:
        _load_error = str(error)
        return False
    mujoco.mj_loadPluginLibrary(str(path))
    _registered = True
    return True


def require_engine(where: str, instead: str = ", or use load.engine=mujoco") -> None:
    """Make sure the engine is registered and matches the running MuJoCo; a clear error if not
    (``instead``: what the user may do without it)."""
    from vibro.errors import SceneError

    rebuild = "rebuild it with `python -m pip install -e . --no-deps --force-reinstall`"
    if not register_engine():
        if _load_error:
            raise SceneError(f"{where}: the native particle engine ({library_path()}) does not load with this "
                             f"MuJoCo ({_load_error}): {rebuild}{instead}")
        raise SceneError(
            f"{where}: the native particle engine ({PLUGIN}) is not built: reinstall with a C compiler "
            f"(`python -m pip install -e .`; it was skipped if VIBRO_NO_NATIVE was set){instead}")
    import mujoco

    digest = built_schema_digest()
    if digest != schema.digest():
        raise SceneError(f"{where}: the native particle engine was built from another engine_schema "
                         f"({digest or 'none'}, this one is {schema.digest()}): {rebuild}")
    built = _library().vibro_dem_layout(1, 1, 0, (ctypes.c_int * (len(schema.blocks()) + 1))())
    if built != mujoco.mj_version():
        raise SceneError(f"{where}: the native particle engine was compiled against MuJoCo {built} but MuJoCo "
                         f"{mujoco.mj_version()} is running: {rebuild}")


_DOUBLES = ctypes.POINTER(ctypes.c_double)


@functools.lru_cache(maxsize=1)
def _library() -> ctypes.CDLL:
    import mujoco   # noqa: F401  (the engine links the libmujoco that importing mujoco loads)

    lib = ctypes.CDLL(str(library_path()))
    lib.vibro_dem_layout.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.POINTER(ctypes.c_int))
    lib.vibro_dem_layout.restype = ctypes.c_int
    lib.vibro_dem_radii.argtypes = (ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_double, _DOUBLES)
    lib.vibro_dem_radii.restype = None
    lib.vibro_dem_pour.argtypes = (ctypes.c_int, *[ctypes.c_double] * 5, _DOUBLES)
    lib.vibro_dem_pour.restype = ctypes.c_int
    lib.vibro_dem_pour_height.argtypes = (ctypes.c_int, *[ctypes.c_double] * 3)
    lib.vibro_dem_pour_height.restype = ctypes.c_double
    return lib


def built_schema_digest() -> str:
    """The digest of the schema the compiled engine was built from ("" for one older than the
    schema); equal to ``engine_schema.digest()`` when the build is current."""
    try:
        fn = _library().vibro_dem_schema_digest
    except AttributeError:
        return ""
    fn.restype = ctypes.c_char_p
    return fn().decode()


def threads_for(requested: int, count: int) -> int:
    """The threads a step of ``count`` particles takes for config ``threads = requested`` (0: the
    cores this process may use, at most one a THREAD_PARTICLES particles), as the engine decides
    it (native/cores.c)."""
    return int(_library().vibro_dem_threads(int(requested), int(count)))


def pour_radii(n: int, seed: float, radius: float, spread: float) -> np.ndarray:
    """The pour's radii (native/pour.c): ``radius (1 + u)``, u uniform in +-spread, drawn as
    ``numpy.random.default_rng(int(seed)).uniform(-spread, spread, n)`` draws it."""
    out = np.empty(n)
    _library().vibro_dem_radii(int(n), float(seed), float(radius), float(spread), out.ctypes.data_as(_DOUBLES))
    return out


def pour_centres(n: int, seed: float, bound: float, start: float, span: float, width: float) -> np.ndarray | None:
    """The pour's centres (native/pour.c) for ``n`` particles of largest bounding radius ``bound``
    over ``start..start + span`` along and ``width`` across (centred), layers from height 0 up;
    None when the region does not hold one lattice site."""
    out = np.empty((n, 3))
    done = _library().vibro_dem_pour(int(n), float(seed), float(bound), float(start), float(span), float(width),
                                     out.ctypes.data_as(_DOUBLES))
    return out if done == 0 else None


def pour_height(n: int, bound: float, span: float, width: float) -> float:
    """Height of the pour's lattice (its top particle's top) for ``n`` particles of bounding
    radius ``bound`` over span x width; -1 when the region does not hold one site."""
    return float(_library().vibro_dem_pour_height(int(n), float(bound), float(span), float(width)))


def built_layout(n: int, k: int, nwall: int) -> dict[str, int]:
    """The state's block offsets as the compiled engine lays them out (a cross-check of
    ``engine_schema.state_offsets``): each block's start by name, and ``total``."""
    names = [block.name for block in schema.blocks()]
    out = (ctypes.c_int * (len(names) + 1))()
    _library().vibro_dem_layout(n, k, nwall, out)
    return dict(zip(names + ["total"], out))


@dataclass
class Engine:
    """Numpy views on one engine instance's state in an MjData (writes go into the state).

    pos, vel, omega (n, 3) [m, m/s, rad/s] world frame; quat (n, 4) (a clump's orientation; a
    sphere keeps the one it was given); radius (n,) [m]; flag (n,) (0 parked, 1 active, 3 active
    with its contact history cleared at the next step); contacts (n,) contacts of the last step;
    wall_normal (nwall,) normal force on each wall geom [N]; walls: their geom ids; header: the
    raw header. The probes' per-particle state (config probe_geom): along (n,) position along
    the trough at the last step [m], travel (n,) length added by periodic wraps [m], last_touch
    (n,) step of the last contact, rise (n,) and touch_height (n,) [m]. history_banks: where the
    two banks of contact histories lie in ``MjData.plugin_state`` ((start, stop) each).
    """

    instance: int
    n: int
    walls: np.ndarray
    density: float
    pos: np.ndarray
    quat: np.ndarray
    vel: np.ndarray
    omega: np.ndarray
    radius: np.ndarray
    flag: np.ndarray
    contacts: np.ndarray
    wall_normal: np.ndarray
    header: np.ndarray
    along: np.ndarray
    travel: np.ndarray
    last_touch: np.ndarray
    rise: np.ndarray
    touch_height: np.ndarray
    history_banks: tuple[tuple[int, int], ...] = ()

    mass_factor: float = 4.0 / 3.0 * math.pi

    @property
    def mass(self) -> np.ndarray:
        """Mass of each particle [kg]: density x mass_factor x radius^3 (a sphere's 4/3 pi)."""
        return self.mass_factor * self.radius**3 * self.density

    def frame_acceleration(self, constant=(0.0, 0.0, 0.0), amplitude=(0.0, 0.0, 0.0), omega: float = 0.0,
                           phase: float = 0.0, ramp_from: float = 0.0, ramp_s: float = 0.0) -> None:
        """Extra acceleration of every particle, a0 + a1 sin(omega t + phase) [m/s^2], world frame:
        the inertial field of a trough frame in translation (a kinematic drive), beside gravity.
        ``ramp_s`` > 0: a run-up from ``ramp_from`` on, the field of a displacement whose amplitude
        rises from 0 (formula ``run_up``; the sine becomes ``ramped_wave`` until it ends)."""
        self.header[HEADER_FIELDS["a0"]] = constant
        self.header[HEADER_FIELDS["a1"]] = amplitude
        self.header[HEADER_FIELDS["omega"]] = omega
        self.header[HEADER_FIELDS["phase"]] = phase
        self.header[HEADER_FIELDS["ramp_from"]] = ramp_from
        self.header[HEADER_FIELDS["ramp_s"]] = ramp_s

    def value(self, field: str):
        return self.header[HEADER_FIELDS[field]]


@functools.lru_cache(maxsize=1)
def plugin_slot() -> int:
    """MuJoCo's registry slot of the engine (``mjModel.plugin`` holds it for each instance)."""
    import mujoco

    lib = ctypes.CDLL(str(next(Path(mujoco.__file__).parent.glob("libmujoco.so*"), None)
                          or next(Path(mujoco.__file__).parent.glob("libmujoco*.dylib"))))
    slot = ctypes.c_int(-1)
    lib.mjp_getPlugin.restype = ctypes.c_void_p
    if not lib.mjp_getPlugin(PLUGIN.encode(), ctypes.byref(slot)):
        raise RuntimeError(f"{PLUGIN} is not registered")
    return slot.value


def instances(model) -> list[int]:
    """The ids of the model's vibro.dem instances."""
    if not model.nplugin or not register_engine():
        return []
    slot = plugin_slot()
    return [i for i in range(model.nplugin) if model.plugin[i] == slot]


def instance_of(model, body: int | None = None) -> int:
    """The id of the (first) vibro.dem instance, or of the one attached to ``body``."""
    for i in instances(model):
        if body is None or model.body_plugin[body] == i:
            return i
    raise ValueError("no vibro.dem instance in the model" + (f" on body {body}" if body is not None else ""))


def config(model, instance: int) -> dict[str, str]:
    """The instance's config attributes as MuJoCo stores them (empty: not given)."""
    start = model.plugin_attradr[instance]
    end = model.plugin_attradr[instance + 1] if instance + 1 < model.nplugin else len(model.plugin_attr)
    raw = bytes(np.asarray(model.plugin_attr[start:end], dtype=np.uint8)).split(b"\0")
    return {key: value.decode() for key, value in zip(ATTRIBUTES, raw)}


def config_number(model, instance: int, key: str, default: float | None = None) -> float:
    """A number of the instance's config: as given, else ``default``, else the schema's default
    (another setting's value times its factor where the schema says so)."""
    text = config(model, instance)[key]
    if text:
        return float(text)
    if default is not None:
        return default
    setting = schema.BY_KEY[key]
    if setting.default_from is not None:
        return setting.default_factor * config_number(model, instance, setting.default_from)
    return math.nan if setting.default is None else float(setting.default)


def wall_geoms(model, body: int) -> np.ndarray:
    """The walls the engine sees on ``body``: its colliding boxes, planes and meshes (as native/state_layout.c)."""
    import mujoco

    kinds = (int(mujoco.mjtGeom.mjGEOM_BOX), int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_MESH))
    start, count = model.body_geomadr[body], model.body_geomnum[body]
    return np.array([g for g in range(start, start + count)
                     if (model.geom_contype[g] or model.geom_conaffinity[g]) and int(model.geom_type[g]) in kinds],
                    dtype=int)


def mesh_asset(name: str, vertices, faces, shell: bool = False) -> str:
    """An MJCF ``<mesh>`` asset from vertices (m) and triangles (vertex indices), e.g. a wall of
    the engine; ``shell``: an open surface (its inertia as a shell)."""
    vertex = " ".join(f"{v:.9g}" for point in vertices for v in point)
    face = " ".join(str(int(k)) for triangle in faces for k in triangle)
    inertia = ' inertia="shell"' if shell else ""
    return f'<mesh name="{name}"{inertia} vertex="{vertex}" face="{face}"/>'


def engine(model, data, instance: int | None = None) -> Engine:
    """Views on an instance's state in ``data``."""
    require_engine("vibro.dem")
    instance = instance_of(model) if instance is None else instance
    body = [k for k in range(model.nbody) if model.body_plugin[k] == instance][0]
    walls = wall_geoms(model, body)
    n = int(config_number(model, instance, "count", 0))
    k = int(config_number(model, instance, "max_contacts"))
    off = schema.state_offsets(n, k, len(walls))
    total = off["total"][0]
    if total != model.plugin_statenum[instance]:
        raise RuntimeError(f"vibro.dem: state layout {total} != {model.plugin_statenum[instance]} slots")
    start = int(model.plugin_stateadr[instance])
    state = data.plugin_state[start:start + total]

    def block(name: str, width: int = 1) -> np.ndarray:
        start, stop = off[name]
        return state[start:stop].reshape(n, width) if width > 1 else state[start:stop]

    return Engine(
        instance=instance, n=n, walls=walls, density=config_number(model, instance, "density"),
        pos=block("pos", 3), quat=block("quat", 4), vel=block("vel", 3), omega=block("omega", 3),
        radius=block("radius"), flag=block("flag"), contacts=block("contacts"), wall_normal=block("wall_normal"),
        header=block("header"), along=block("along"), travel=block("travel"), last_touch=block("last_touch"),
        rise=block("rise"), touch_height=block("touch_height"),
        history_banks=tuple((start + off[bank][0], start + off[bank][1]) for bank in ("slots0", "slots1")),
        mass_factor=config_number(model, instance, "clump_mass", 4.0 / 3.0 * math.pi))


# -- time step -----------------------------------------------------------------------------------
def rayleigh_time(radius: float, density: float, youngs: float, poisson: float) -> float:
    """Rayleigh time of the smallest sphere, t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),
    G = E / (2 (1 + nu)) (the usual DEM step criterion, as LIGGGHTS's check/timestep/gran; the
    schema's formula, the engine's too)."""
    return _rayleigh_time(radius, density, youngs, poisson)


_rayleigh_time = schema.formula("rayleigh_time")
_damping_beta = schema.formula("damping_beta")


def hertz_time(radius: float, density: float, youngs: float, poisson: float, speed: float,
               wall: bool = False) -> float:
    """Duration of an elastic Hertz impact of two equal spheres (or one on an immovable wall of
    the same material) at relative speed v: t = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
    (Johnson, Contact Mechanics, eq. 11.24, with 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2)."""
    mass = 4.0 / 3.0 * math.pi * radius**3 * density
    estar = youngs / (2.0 * (1.0 - poisson**2))
    reff, meff = (radius, mass) if wall else (radius / 2.0, mass / 2.0)
    return 2.868 * (meff**2 / (reff * estar**2 * speed)) ** 0.2


#: The largest step as a share of the Rayleigh time (LIGGGHTS converges at 48 % on the
#: vibrating bed: docs/validation/liggghts.md; the schema's constant, the engine's too) and the fewest
#: steps per Hertz wall impact at the largest speed (a binary impact resolved in 10 steps gives
#: e 1.5 % high, in 20 steps 0.3 %).
RAYLEIGH_SHARE = schema.RAYLEIGH_SHARE
STEPS_PER_IMPACT = 5


def longest_timestep(radius: float, density: float, youngs: float, poisson: float, speed: float) -> float:
    """The largest step the engine accepts: RAYLEIGH_SHARE of the Rayleigh time, and
    STEPS_PER_IMPACT steps in a wall impact at ``speed`` (the shorter of the two)."""
    return min(RAYLEIGH_SHARE * rayleigh_time(radius, density, youngs, poisson),
               hertz_time(radius, density, youngs, poisson, speed, wall=True) / STEPS_PER_IMPACT)


# -- clumps ----------------------------------------------------------------------------------------
def damping_beta(restitution: float) -> float:
    """LIGGGHTS's damping factor of a restitution e, beta = ln e / sqrt(ln^2 e + pi^2) (the
    engine's and LIGGGHTS's Hertz dashpot: gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)); -1 at e = 0.
    The schema's formula, the engine's too."""
    return _damping_beta(restitution)


def restitution_of_beta(beta: float) -> float:
    """The restitution of damping factor beta, e = exp(pi beta / sqrt(1 - beta^2)) (the inverse of
    damping_beta); 0 (no rebound) from beta = -1 on."""
    return 0.0 if beta <= -1.0 else math.exp(math.pi * beta / math.sqrt(1.0 - beta * beta))


def hertz_rebound(beta: float, limit_force: bool = False) -> float:
    """Restitution of one damped Hertz contact of damping factor beta (the engine's law and
    LIGGGHTS's), from its equation of motion m x'' = -Fn, Fn = kn x + gn x',
    kn = 4/3 E* sqrt(R* x), gn = -2 sqrt(5/6) beta sqrt(2 E* sqrt(R* x) m), integrated (scipy,
    rtol 1e-10) from x = 0 to the separation: where x is back at 0, or with ``limit_force``
    (config limit_force=on, LIGGGHTS's limitForce on) where Fn would pull, the particle leaving
    at the speed it has then. It depends on beta alone (units m = E* = R* = v0 = 1). Without the
    limit it is restitution_of_beta(beta) to 1e-8 (the mapping is exact for this damping); with
    it, more: 0.253 at e = 0.1, 0.550 at e = 0.5. 0 where the contact never lets go (heavy
    damping without the limit)."""
    from scipy.integrate import solve_ivp

    damping = -2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(2.0)   # gn / x^(1/4)

    def force(x, rate):
        x = max(x, 0.0)
        return 4.0 / 3.0 * x**1.5 + damping * x**0.25 * rate

    def motion(_, y):
        return [y[1], -force(y[0], y[1])]

    def back_at_zero(_, y):
        return y[0]

    def pulls(_, y):   # Fn, while there is an overlap (at x = 0 it is 0 on the way in too)
        return force(y[0], y[1]) if y[0] > 1e-9 else 1.0

    for event in (back_at_zero, pulls):
        event.terminal, event.direction = True, -1.0
    events = [back_at_zero, pulls] if limit_force else [back_at_zero]   # the first one ends it
    result = solve_ivp(motion, (0.0, 200.0), [0.0, 1.0], events=events, rtol=1e-10, atol=1e-13, max_step=0.05)
    hits = [y for found in result.y_events for y in found]
    return float(-hits[0][1]) if hits else 0.0


def flat_landing_restitution(restitution: float, spheres: int, limit_force: bool = False) -> float:
    """Restitution of a clump that meets a wall on ``spheres`` of its spheres at once, each
    contact with restitution e. Every contact takes the clump's mass for m* (as LIGGGHTS's fix
    multisphere does), so n equal contacts at once act as one of mass m / n with sqrt(n) times
    the damping: beta_n = sqrt(n) beta(e). A tablet on 4 spheres at e = 0.5 rebounds at 0.223;
    at e = 0.1 it does not rebound. With ``limit_force`` (the normal force never pulls) the
    rebound is hertz_rebound(beta_n, True): the tablet's are then 0.341 and 0.107."""
    beta = math.sqrt(spheres) * damping_beta(restitution)
    return hertz_rebound(beta, True) if limit_force else restitution_of_beta(beta)


def restitution_for_flat_landing(target: float, spheres: int) -> float:
    """The contacts' restitution that gives a clump landing flat on ``spheres`` spheres the
    restitution ``target`` (the inverse of flat_landing_restitution)."""
    return restitution_of_beta(damping_beta(target) / math.sqrt(spheres))


def union_properties(members: np.ndarray, cells: int = 96) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, centre and inertia tensor (about the centre, unit density) of a union of spheres
    (rows x, y, z, r), by the midpoint rule on a grid of ``cells``^3 over their bounding box
    (relative error about 1e-3 at 96 cells)."""
    members = np.asarray(members, dtype=float)
    lo = (members[:, :3] - members[:, 3:]).min(axis=0)
    hi = (members[:, :3] + members[:, 3:]).max(axis=0)
    h = (hi - lo) / cells
    axes = [lo[a] + (np.arange(cells) + 0.5) * h[a] for a in range(3)]
    x, y, z = np.meshgrid(*axes, indexing="ij")
    inside = np.zeros(x.shape, dtype=bool)
    for cx, cy, cz, r in members:
        inside |= (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2 <= r * r
    dv = float(np.prod(h))
    p = np.column_stack([x[inside], y[inside], z[inside]])
    volume = len(p) * dv
    centre = p.mean(axis=0)
    q = p - centre
    inertia = dv * ((q * q).sum() * np.eye(3) - q.T @ q)
    return volume, centre, inertia


def clump_config(members: np.ndarray, cells: int = 96) -> dict[str, str]:
    """Config of the engine for particles of this shape (spheres x, y, z, r in units of the
    particle's radius): the spheres moved to the principal frame, the mass and inertia factors."""
    volume, centre, inertia = union_properties(members, cells)
    values, vectors = np.linalg.eigh(inertia)
    if np.linalg.det(vectors) < 0:
        vectors[:, 0] = -vectors[:, 0]
    local = (np.asarray(members, dtype=float)[:, :3] - centre) @ vectors
    spheres = np.column_stack([local, np.asarray(members, dtype=float)[:, 3]])
    return {"clump": " ".join(repr(float(v)) for v in spheres.ravel()), "clump_mass": repr(volume),
            "clump_inertia": " ".join(repr(float(v)) for v in values)}
