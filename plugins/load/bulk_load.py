"""Bulk load as discrete particles on a trough: fill, feed and the probes of transport.

The load is ``count`` particles added to the scene from physical values (radius and spread,
density, friction and restitution particle-particle and particle-wall, rolling resistance), on
one of two engines (``engine``):

- ``mujoco``: free bodies named ``load/p0000``... in MuJoCo's own contacts (any convex shape),
  the values mapped to MuJoCo by :mod:`vibro.plugins.load.contact_law`;
- ``dem``: spheres in the native discrete-element engine ``vibro.dem`` (:mod:`vibro.plugins.load.dem`,
  Hertz-Mindlin as LIGGGHTS, with Young's modulus and Poisson's ratio), one plugin instance
  attached to the trough body, whose boxes, planes and meshes are its walls;
- ``auto`` (the default): ``dem`` for spheres and clumps on a trough whose walls are one body,
  else ``mujoco``.

Each engine is a bed behind one protocol (:mod:`vibro.plugins.load.bed`: ``mujoco_bed``,
``dem_bed``); this module keeps what both share. The engine's settings that are parameters here
(radius, density, materials, ...) take name, unit and range from the engine's schema
(:mod:`vibro.plugins.load.engine_schema`, ``BED_DEFAULTS`` where the bed's defaults differ); a
scene that declares the engine on its trough declares its bed in that instance's config.

Trough frame: the bottom geom (a box) gives it -- x along the box from its inlet end
(-x face) to the discharge end (+x face), z normal to its top face, origin on that face
at the inlet end. Every probe is in this frame, velocities relative to the trough. On the
native engine the box need not collide (contype = conaffinity = 0): a trough drawn as one
mesh on the same body is then the walls, and the box only its frame.

- Fill: a loose random bed poured from ``seed`` -- particles on a jittered lattice
  with empty sites at random, above the region ``fill_start_m``..+``fill_length_m`` of
  the bottom, dropped and settled with no excitation before t = 0 (the settled state is
  cached on disk, keyed by the scene).
- Feed: ``recirculate`` -- a particle that leaves the discharge end re-enters at rest on
  top of the bed within ``hopper_length_m`` of the inlet; ``periodic`` -- it re-enters at
  the inlet with its y, height (raised if that spot is taken) and velocity; ``batch`` --
  it is parked far away, out of the simulation. An inflow (engine dem) raises the load during
  the run: ``inflow_count`` more particles, parked at first, enter at the inlet as the
  recirculated ones do (or anywhere along the trough, ``inflow_region``), ``inflow_per_s`` a
  second from ``inflow_from_s`` on.
- Probes, each step: mean velocity along the trough, particle-steps spent in flight (a gap
  in contact longer than ``TOUCH_STEPS`` steps, counted on landing),
  normal force of the load on the bottom (a frame-only bottom: the load's whole force on the
  trough along the bottom's normal), mass passed through the section ``section_m``
  upstream of the discharge end; snapshots of every particle's along-trough travel, position,
  height and vertical velocity at ``snapshot_hz`` for the median, the profile over bed height
  and the profile along the trough (``sections``).
"""

from __future__ import annotations

import math
import re

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.core import params
from vibro.core.params import Param
from vibro.errors import SceneError
from vibro.plugins.load import bed_limits, dem, grain_shapes
from vibro.plugins.load.bed import FELL_OFF, Bed
from vibro.plugins.load.dem_bed import DemBed, declared_engine
from vibro.plugins.load.engine_schema import SETTINGS
from vibro.plugins.load.mujoco_bed import MujocoBed
from vibro.plugins.load.trough_frame import bottom_in_body, moving_wall_geoms, trough_body_of

SHAPES = ("sphere", "box", "clump", "grain")
BEDS = {"dem": DemBed, "mujoco": MujocoBed}   # load.engine -> its bed
ENGINES = ("auto", *BEDS)
FEEDS = ("recirculate", "periodic", "batch")
PARK_DISTANCE = 100.0     # [m] where batch-mode particles go when they leave
SNAPSHOT_BUDGET_BYTES = 256e6   # the 200 Hz snapshots a run keeps, its last ones (1000 particles: 40 s)

#: Where the bulk load's bed differs from a bare engine instance (engine_schema.SETTINGS), and why.
BED_DEFAULTS = {
    "count": {"default": 500.0},                  # a bare instance must give its count
    "radius_spread": {"default": 0.1},            # a poured bed of unequal spheres; the engine's 0: equal ones
    "seed": {"integer": True},                    # it also seeds the pour and the feeds (numpy generators)
    # the walls' friction and restitution are the trough's own (the engine's default: the particles')
    "wall_friction": {"default": 0.5},
    "wall_restitution": {"default": 0.5},
    # 0 stands for the particles' value (the engine's default is theirs too)
    "wall_youngs_modulus_pa": {"default": 0.0, "exclusive": False, "doc": "; 0: the particles'"},
    "wall_poisson_ratio": {"default": 0.0, "doc": "; 0: the particles'"},
}
#: The engine settings only the native engine uses (MuJoCo's contacts have no place for them).
DEM_ONLY = {"youngs_modulus_pa", "poisson_ratio", "wall_youngs_modulus_pa", "wall_poisson_ratio", "tangential_cap",
            "limit_force", "threads"}


def bed_param(setting) -> Param:
    """The bulk load's ``--set`` parameter of an engine setting: name, unit, doc, kind and range
    from the engine's schema, the default from it unless ``BED_DEFAULTS`` says otherwise."""
    override = BED_DEFAULTS.get(setting.param, {})
    doc = setting.doc
    if "default" in override:   # the engine's note of its own default ("(default: the particles')") goes
        doc = re.sub(r"\s*\(default: [^)]*\)", "", doc)
    doc += override.get("doc", "") + (" (engine dem)" if setting.param in DEM_ONLY else "")
    default = override.get("default", setting.default)
    if setting.kind == "choice":
        return Param(setting.param, setting.unit, doc, default, choices=setting.choices)
    return Param(setting.param, setting.unit, doc, None if default is None else float(default),
                 minimum=setting.minimum, exclusive=override.get("exclusive", setting.exclusive),
                 maximum=setting.maximum, exclusive_maximum=setting.exclusive_maximum,
                 integer=override.get("integer", setting.kind == "int"))


BED_PARAMS = tuple(bed_param(setting) for setting in SETTINGS if setting.param is not None)


class BulkLoad(ForceModel):
    PARAMS = BED_PARAMS + (
        Param("contact_time_s", "s", "duration of a binary collision; 0: 10 time steps", 0.0, minimum=0.0),
        Param("shape", "-", "particle shape", "sphere", choices=SHAPES),
        Param("aspect", "-", "length/width of a clump (two spheres) or a grain", 1.5, minimum=1.0),
        Param("fill_start_m", "m", "start of the filled region, from the inlet end", 0.0, minimum=0.0),
        Param("fill_length_m", "m", "length of the filled region; 0: the whole bottom", 0.0, minimum=0.0),
        Param("feed", "-", "what happens to a particle leaving the discharge end", "recirculate", choices=FEEDS),
        Param("inflow_count", "-", "engine dem: particles fed in during the run on top of count (0: none)", 0.0,
              minimum=0.0, integer=True),
        Param("inflow_per_s", "1/s", "engine dem: particles a second the inflow brings in", 0.0, minimum=0.0),
        Param("inflow_from_s", "s", "engine dem: when the inflow starts", 0.0, minimum=0.0),
        Param("inflow_region", "-", "engine dem: where the inflow lands: within hopper_length_m of the inlet, or "
              "anywhere along the trough (the bed deepens evenly)", "inlet", choices=("inlet", "trough")),
        Param("hopper_length_m", "m", "inlet region where recirculated particles re-enter", 0.03,
              minimum=0.0, exclusive=True),
        Param("section_m", "m", "mass-flow section: this far upstream of the discharge end", 0.01, minimum=0.0),
        Param("settle_s", "s", "longest settling of the poured bed before t = 0", 0.6, minimum=0.0),
        Param("snapshot_hz", "Hz", "rate of the per-particle snapshots", 200.0, minimum=0.0, exclusive=True),
        Param("layers", "-", "layers of the velocity profile over bed height", 4.0, minimum=1.0, integer=True),
        Param("sections", "-", "equal sections along the trough of the profile along its length", 3.0,
              minimum=1.0, integer=True),
        Param("bottom", "-", "box geom whose top face is the trough bottom (engine dem: it may only give the frame, "
              "contype = conaffinity = 0, beside a mesh trough)", "trough_bottom", text=True),
        Param("engine", "-", "contact engine: the native DEM, MuJoCo's contacts, or auto (dem for spheres and "
              "clumps on a one-body trough, else mujoco)", "auto", choices=ENGINES),
        Param("impact_speed_m_s", "m/s", "largest impact speed the time step must resolve (engine dem)", 0.5,
              minimum=0.0, exclusive=True),
    )
    SIGNALS = (("velocity_m_s", "m/s"), ("flight_particle_steps", "-"), ("normal_force_n", "N"),
               ("passed_mass_kg", "kg"), ("reentered", "-"))
    SETS_INITIAL_STATE = True
    OBSERVES = True
    wall_height_m: float | None = None   # the trough's lowest wall above the bottom (bed_limits.trough_walls)

    # -- scene -------------------------------------------------------------------------------
    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        bottom = spec.geom(p["bottom"])
        if bottom is None or bottom.type != mujoco.mjtGeom.mjGEOM_BOX:
            raise SceneError(f"{self.source}: {self.name!r}: bottom={p['bottom']!r} must name a box geom "
                             "(the trough bottom)")
        self._take_declared_bed(spec, bottom)
        self.n_fill = int(p["count"])
        self.n = self.n_fill + int(p["inflow_count"])
        timestep = float(spec.option.timestep)   # sim.timestep_s is written there before configure
        self.engine = engine_for(spec, bottom, p["engine"], p["shape"])
        meshes = [g for g in trough_body_of(spec, bottom).geoms
                  if g.type == mujoco.mjtGeom.mjGEOM_MESH and (g.contype or g.conaffinity)]
        if self.engine != "dem" and meshes and not (bottom.contype or bottom.conaffinity):
            raise SceneError(f"{self.source}: {self.name!r}: bottom={p['bottom']!r} does not collide (the frame of a "
                             "mesh trough): that needs engine=dem (MuJoCo collides a mesh as its convex hull)")
        bed_limits.check_memory(self, spec, bottom, self.engine, SNAPSHOT_BUDGET_BYTES)   # before any particle exists
        bed_limits.check_height(self, spec, bottom)
        self.bed: Bed = BEDS[self.engine](self)
        self.cache_key = self.bed.configure(spec, bottom, timestep)

    def _take_declared_bed(self, spec: mujoco.MjSpec, bottom) -> None:
        """A scene that declares the engine on the trough (``<plugin instance=...>``, as MuJoCo's own
        tools read it) declares its bed there: each of the instance's config keys that is a bulk-load
        parameter (``engine_schema.SETTINGS``' ``param``) gives that parameter, unless the command
        line set it. The same setting also under ``vibro.<load>.<param>`` with another value is refused."""
        instance = declared_engine(spec, trough_body_of(spec, bottom))
        if instance is None:
            return
        file_values = params.scene_entries(spec)
        for setting in SETTINGS:
            if setting.param is not None and setting.key in instance.config:
                self._take_declared(instance, setting.key, setting.param, instance.config[setting.key], file_values)
        if "fill" in instance.config:
            for param, value in self._declared_fill(instance, bottom).items():
                self._take_declared(instance, "fill", param, value, file_values)
            # the bed's own box (DemBed) replaces it: the count set here may need more height
            instance.config = {key: value for key, value in instance.config.items() if key != "fill"}

    def _take_declared(self, instance, key: str, param: str, text, file_values: dict) -> None:
        """One parameter from the engine's ``<config key=...>``, unless the command line set it;
        refused when the scene also gives it under ``vibro.<load>.<param>`` with another value."""
        if param in self.assigned:
            return
        where = f'{self.source}: <config key="{key}" value="{instance.config[key]}"> of engine instance {instance.name!r}'
        value = {p.name: p for p in self.PARAMS}[param].check(text, where)
        name = params.custom_name(self.name, param)
        if name in file_values and file_values[name][1] != value:
            raise SceneError(
                f'{self.source}: the bed\'s {param} is declared twice with two values: <config key='
                f'"{key}" value="{instance.config[key]}"> of engine instance {instance.name!r} '
                f'and {name}={file_values[name][1]!r}: keep one (the engine\'s config is what MuJoCo\'s own '
                "tools read)")
        self.p[param] = value

    def _declared_fill(self, instance, bottom) -> dict[str, float]:
        """The pour's region from the engine's fill box (body frame): x0..x1 gives fill_start_m and
        fill_length_m. vibro pours across the bottom's whole width from its top face (the box's
        y0..y1 and z0..z1 are for MuJoCo's own tools; the shipped scenes give the bottom's)."""
        text = instance.config["fill"]
        where = f'{self.source}: <config key="fill" value="{text}"> of engine instance {instance.name!r}'
        try:
            x0, _, _, x1, _, _ = (float(v) for v in text.split())
        except ValueError:
            raise SceneError(f"{where}: six numbers x0 y0 z0 x1 y1 z1 expected") from None
        origin, aligned = bottom_in_body(bottom)
        if not aligned:
            raise SceneError(f"{where}: the bottom {bottom.name!r} is turned in its body, so a box in the body's frame "
                             "is no region of it: give the region as vibro.load.fill_start_m / fill_length_m")
        return {"fill_start_m": x0 - origin[0], "fill_length_m": x1 - x0}

    def draw_radii(self) -> np.ndarray:
        """Every particle's equal-volume radius, uniform within the spread from ``seed`` (the
        engine's pour, native/pour.c: the bed MuJoCo's own tools open too)."""
        dem.require_engine(f"{self.source}: {self.name!r}", " (its pour, native/pour.c, pours the bed on either engine)")
        return dem.pour_radii(self.n, self.p["seed"], self.p["radius_m"], self.p["radius_spread"])

    def bounding_radius(self, radii: np.ndarray | None = None) -> np.ndarray:
        """Radius of the sphere around each particle of equal-volume ``radii`` (default: the bed's;
        for the pour lattice)."""
        radii = self.radii if radii is None else radii
        shape, aspect = self.p["shape"], self.p["aspect"]
        if shape == "box":
            return radii * grain_shapes.BOX_HALF * math.sqrt(3.0)
        if shape in ("clump", "grain"):
            return radii * grain_shapes.elongation(aspect)
        return radii

    def pour(self) -> np.ndarray:
        """Centres in trough axes over the region ``fill_start_m``..+``fill_length_m``: the
        engine's pour (native/pour.c), a jittered lattice of which a share of the sites is taken
        at random, the one pour of both beds and of MuJoCo's own tools."""
        p = self.p
        length, width = self.length, self.width
        bound = float(self.bounding_radius().max())
        start = p["fill_start_m"]
        span = (p["fill_length_m"] or length - start)
        centres = None if start + span > length + 1e-12 else dem.pour_centres(self.n_fill, p["seed"], bound, start,
                                                                                span, width)
        if centres is None:
            raise SceneError(f"{self.source}: {self.name!r}: fill region {start:g}..{start + span:g} m does not "
                             f"fit the bottom ({length:g} x {width:g} m) for particles of {2 * bound:g} m")
        self.fill_region = (start, span)
        return centres

    def parking(self, first: int, end: int) -> np.ndarray:
        """Places far from the trough, apart, for the inflow's particles first..end-1 (out of the
        engine until they enter)."""
        spacing = 3 * float(self.bounding_radius().max())
        return np.array([[PARK_DISTANCE + spacing * i, PARK_DISTANCE, PARK_DISTANCE]
                         for i in range(first, end)]).reshape(end - first, 3)

    # -- run ---------------------------------------------------------------------------------
    def set_state(self, state: dict) -> None:
        """A checkpoint's state, refused when its engine state is in another layout than this
        build's (MuJoCo's plugin state would be read wrong)."""
        written = state.get("engine_schema", "")
        if self.engine == "dem" and written != self.engine_schema:
            raise SceneError(f"{self.source}: bulk load {self.name!r}: the checkpoint holds the native engine's "
                             f"state in layout {written or '(none given: a build before 2026-12-25)'}, this "
                             f"build reads layout {self.engine_schema}; resume it with the vibro that wrote it, "
                             "or run again from the start")
        super().set_state(state)

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        p = self.p
        self.model, self.data = model, data
        self.bottom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, p["bottom"])
        self.bottom_half = model.geom_size[self.bottom].copy()
        self.bed.bind(model, data)
        # the layout of the engine's state this build reads (a checkpoint holds it: set_state)
        self.engine_schema = dem.built_schema_digest() if self.engine == "dem" else ""
        self.positions, self.velocities = self.bed.positions, self.bed.velocities
        self.mass = self.bed.mass
        self.first_body = self.bed.first_body
        self.total_mass = float(self.mass.sum())
        self.top = self.radii * (grain_shapes.BOX_HALF if p["shape"] == "box" else 1.0)   # centre to bottom face at rest
        self._top_min = float(self.top.min())
        self.section = self.length - p["section_m"]
        self.snapshot_every = max(1, round(1.0 / (p["snapshot_hz"] * model.opt.timestep)))
        if self.n > self.n_fill:   # the inflow changes the load: a controller sees when
            self.load_change_s = float(p["inflow_from_s"])
        self._vel6 = np.zeros(6)
        self.moving_trough = model.body_weldid[model.geom_bodyid[self.bottom]] != 0  # not welded to the world

    def reset(self, data: mujoco.MjData) -> None:
        self.bed.settle(data)
        self.offset = np.zeros(self.n)            # along-trough travel added by re-entries [m]
        self.reentered = 0
        self.parked = np.zeros(self.n, dtype=bool)
        self.parked[self.n_fill:] = True             # the inflow, until it enters
        self.released = 0
        self.steps = 0
        self.snap_time, self.snap_x, self.snap_z, self.snap_local, self.snap_vz = [], [], [], [], []
        self.frames: list[tuple[float, np.ndarray, np.ndarray]] = []
        x, _, frame = self.relative(data)
        left = ~self.parked & self.outside(x)
        if left.any():   # left the trough while settling (a sphere rolling off the discharge end):
            self.reenter(np.flatnonzero(left), x, frame, data)   # in as the feed puts it, before t = 0
            self.offset[:], self.reentered = 0.0, 0
            mujoco.mj_forward(self.model, data)
            x, _, frame = self.relative(data)
        self.initial_frame = (frame[0].copy(), frame[1].copy())
        self.values = (0.0, 0.0, 0.0, 0.0, 0.0)
        self.velocity = 0.0
        self.bed.start(x)

    def _frame(self, data) -> tuple[np.ndarray, np.ndarray]:
        """Origin and axes (columns) of the trough frame in the world, now."""
        axes = data.geom_xmat[self.bottom].reshape(3, 3)
        sx, _, sz = self.bottom_half
        return data.geom_xpos[self.bottom] + axes @ np.array([-sx, 0.0, sz]), axes

    def relative(self, data) -> tuple[np.ndarray, np.ndarray, tuple]:
        """Particle positions and velocities in the trough frame (velocities relative to it)."""
        origin, axes = self._frame(data)
        pos = self.positions
        x = (pos - origin) @ axes
        vel = self.velocities
        if self.moving_trough:
            mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_GEOM, self.bottom, self._vel6, 0)
            omega, v = self._vel6[:3], self._vel6[3:]
            vel = vel - v - np.cross(omega, pos - data.geom_xpos[self.bottom])
        return x, vel @ axes, (origin, axes)

    def apply(self, data: mujoco.MjData) -> None:
        self.bed.apply(data)

    def observe(self, data: mujoco.MjData) -> None:
        """Contact probes after the solve: share of particles touching nothing, bottom force."""
        self.values = self.bed.observe(data)

    def snapshot(self, data, x: np.ndarray, v: np.ndarray, travel: np.ndarray) -> None:
        """Every particle's travel, position and height now (trough frame), its vertical velocity
        (world), and for rerun its world position and velocity along the trough."""
        live = ~self.parked
        self.snap_time.append(data.time)
        self.snap_x.append(travel.astype(np.float32))
        self.snap_z.append(np.where(live, x[:, 2], np.nan).astype(np.float32))
        self.snap_local.append(np.where(live, x[:, 0], np.nan).astype(np.float32))
        self.snap_vz.append(self.velocities[:, 2].astype(np.float32))
        self.frames.append((data.time, self.positions.astype(np.float32), v[:, 0].astype(np.float32)))
        most = max(100, int(SNAPSHOT_BUDGET_BYTES // (32 * self.n)))   # 32 bytes a particle a snapshot
        if len(self.snap_time) > most:   # a long run: the oldest eighth goes
            drop = most // 8
            for series in (self.snap_time, self.snap_x, self.snap_z, self.snap_local, self.snap_vz, self.frames):
                del series[:drop]

    def outside(self, x: np.ndarray) -> np.ndarray:
        """Particles past the discharge end (or, periodic feed, the inlet end), below the bottom or
        beside the walls."""
        behind = self.p["feed"] == "periodic"   # periodic: also wrap what leaves the inlet end backwards
        return ((x[:, 0] > self.length + self.top) | (behind & (x[:, 0] < -self.top)) | (x[:, 2] < -FELL_OFF)
                | (np.abs(x[:, 1]) > self.width / 2 + FELL_OFF))

    def leaving(self, x: np.ndarray) -> bool:
        """Cheap test whether any particle may be outside (four reductions instead of the masks)."""
        top = self._top_min
        return bool(x[:, 0].max() > self.length + top or x[:, 0].min() < -top or x[:, 2].min() < -FELL_OFF
                    or np.abs(x[:, 1]).max() > self.width / 2 + FELL_OFF)

    # -- feeds -------------------------------------------------------------------------------
    def reenter(self, which: np.ndarray, x: np.ndarray, frame, data) -> None:
        """Move the particles ``which`` back to the inlet (or park them). Only positions and
        velocities change: the rest of this step (the solve, the integration) reads no body poses,
        and the next step's kinematics places the moved bodies."""
        origin, axes = frame
        feed = self.p["feed"]
        rng = np.random.default_rng(int(self.p["seed"]) * 1_000_003 + self.steps) if feed == "recirculate" else None
        for i in which:
            if feed == "batch":
                self.parked[i] = True
                self.positions[i] = [PARK_DISTANCE + 3 * self.top[i] * i, PARK_DISTANCE, PARK_DISTANCE]
                self.bed.stop(i)
                self.bed.park(i)
                continue
            if feed == "periodic":
                target, keep_velocity = self._wrapped(i, x), True
            else:
                target, keep_velocity = self._inlet_target(i, rng), False
            target[2] = self._free_height(i, target, x)
            travel = x[i, 0] - target[0]
            x[i] = target                       # later placements in this step see this one
            self.offset[i] += travel
            self.positions[i] = origin + axes @ target
            self.bed.enter(i, target[0])
            if not keep_velocity:
                self._at_rest_with_trough(i)
            self.reentered += 1

    def _wrapped(self, i: int, x: np.ndarray) -> np.ndarray:
        """Periodic feed: past an end, the other end; over a side wall or below the bottom, back
        inside where it left (kept beside the wall, it would be "outside" again every step)."""
        past_end = x[i, 0] > self.length + self.top[i] or x[i, 0] < -self.top[i]
        shift = (-self.length if x[i, 0] > 0 else self.length) if past_end else 0.0
        half = max(self.width / 2 - self.top[i], 0.0)
        target = np.array([x[i, 0] + shift, min(max(x[i, 1], -half), half), max(x[i, 2], self.top[i])])
        target[0] = min(max(target[0], self.top[i]), self.length)
        return target

    def _at_rest_with_trough(self, i: int) -> None:
        self.bed.stop(i)
        if self.moving_trough:
            self.velocities[i] = self._vel6[3:]

    def _inlet_target(self, i: int, rng, reach_m: float | None = None) -> np.ndarray:
        """A place for particle i at rest on the bottom within the hopper length of the inlet (or
        within ``reach_m`` of it)."""
        hopper = min(self.p["hopper_length_m"] if reach_m is None else reach_m, self.length)
        half = self.width / 2 - self.top[i]
        return np.array([rng.uniform(self.top[i], max(hopper - self.top[i], self.top[i] * 1.01)),
                         rng.uniform(-half, half), self.top[i]])

    def inflow(self, data: mujoco.MjData) -> None:
        """The inflow particles due by now enter at the inlet, at rest with the trough, on top of
        what lies there (the recirculated particles' placement)."""
        p = self.p
        since = float(data.time) - p["inflow_from_s"]
        due = min(self.n - self.n_fill, int(since * p["inflow_per_s"] + 1e-9)) if since >= 0 else 0
        if due <= self.released:
            return
        x, _, (origin, axes) = self.relative(data)
        rng = np.random.default_rng(int(p["seed"]) * 2_000_003 + self.steps)
        for i in range(self.n_fill + self.released, self.n_fill + due):
            target = self._inlet_target(i, rng, self.length if p["inflow_region"] == "trough" else None)
            self.parked[i] = False
            target[2] = self._free_height(i, target, x)
            x[i] = target
            self.positions[i] = origin + axes @ target
            self.bed.enter(i, target[0])
            self._at_rest_with_trough(i)
        self.released = due

    def _free_height(self, i: int, target: np.ndarray, x: np.ndarray) -> float:
        """Lowest height from ``target``'s up, at its (x, y), where particle i overlaps no other
        particle: the target height itself, or resting on one of the particles around it."""
        reach = (self.top + self.top[i]) * 1.02
        lateral = np.hypot(x[:, 0] - target[0], x[:, 1] - target[1])
        near = (lateral < reach) & ~self.parked
        near[i] = False
        if not near.any():
            return float(target[2])
        zs, rs, ls = x[near, 2], reach[near], lateral[near]
        candidates = np.concatenate([[target[2]], zs + np.sqrt(np.maximum(rs**2 - ls**2, 0.0))])
        for z in np.sort(candidates[candidates >= target[2]]):
            if np.all(ls**2 + (zs - z) ** 2 >= rs**2 * 0.999):
                return float(z)
        return float(candidates.max())

    def sample(self) -> tuple[float, ...]:
        return self.values

    def summary(self) -> dict:
        fed = self.n_fill + self.released           # the load now: the bed and what the inflow brought
        out = {"load_count": fed, "load_mass_kg": float(self.mass[:fed].sum()),
               "load_shape": self.p["shape"], "load_feed": self.p["feed"], "load_engine": self.engine,
               "particles_reentered": self.reentered + self.bed.wraps()}
        if self.n > self.n_fill:
            out.update(inflow_released=self.released, load_mass_at_start_kg=float(self.mass[:self.n_fill].sum()))
        return out


def engine_for(spec: mujoco.MjSpec, bottom, asked: str, shape: str) -> str:
    """The engine of ``load.engine``: ``auto`` is the native one for spheres and clumps on a trough
    whose walls are one body, MuJoCo's contacts for other shapes and for bottoms of moving parts."""
    if asked != "auto":
        return asked
    moving_parts = moving_wall_geoms(trough_body_of(spec, bottom))
    return "dem" if shape in ("sphere", "clump") and not moving_parts else "mujoco"
