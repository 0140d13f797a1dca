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

import hashlib
import math
import os
from pathlib import Path

import mujoco
import numpy as np

from vibro.core.force_model import ForceModel
from vibro.plugins.load import contact_law
from vibro.errors import SceneError
from vibro.core.params import Param

SHAPES = ("sphere", "box", "clump", "grain")
ENGINES = ("auto", "dem", "mujoco")
FEEDS = ("recirculate", "periodic", "batch")
GRAIN_SHAPES = 8          # distinct convex grains in a load of shape "grain"
LATTICE_FILL = 0.6        # share of the pour lattice's sites that hold a particle
SETTLED_SPEED = 0.01      # [m/s] settling ends when no particle moves faster
PARK_DISTANCE = 100.0     # [m] where batch-mode particles go when they leave
TOUCH_STEPS = 10          # a flight: a gap in contact longer than this many steps ...
FLIGHT_RISE = 0.01        # ... in which the particle rose more than this many radii (a soft contact chatters)
SNAPSHOT_BUDGET_BYTES = 256e6   # the 200 Hz snapshots a run keeps, its last ones (1000 particles: 40 s)
ARENA_BASE = 16 << 20        # [bytes] mjData arena: base ...
ARENA_PER_PARTICLE = 16 << 10  # ... plus this per particle (contacts and constraint rows of a dense bed)
FELL_OFF = 0.05           # [m] below the bottom (or outside the walls): out of the trough
SETTLE_VERSION = 4        # part of the settled-bed cache key: raise it when the settling changes


class BulkLoad(ForceModel):
    PARAMS = (
        Param("count", "-", "number of particles", 500.0, minimum=1.0, integer=True),
        Param("radius_m", "m", "mean particle radius (equal-volume sphere)", 0.002, minimum=0.0, exclusive=True),
        Param("radius_spread", "-", "relative half-width of the uniform radius distribution", 0.1, minimum=0.0),
        Param("density_kg_m3", "kg/m^3", "particle density", 2500.0, minimum=0.0, exclusive=True),
        Param("friction", "-", "Coulomb friction coefficient particle-particle", 0.5, minimum=0.0),
        Param("wall_friction", "-", "Coulomb friction coefficient particle-trough", 0.5, minimum=0.0),
        Param("restitution", "-", "coefficient of restitution particle-particle", 0.5, minimum=0.0),
        Param("wall_restitution", "-", "coefficient of restitution particle-trough", 0.5, minimum=0.0),
        Param("rolling_friction", "-", "rolling resistance coefficient (torque <= mu_r r N); 0: free rolling",
              0.0, minimum=0.0),
        Param("contact_time_s", "s", "duration of a binary collision; 0: 10 time steps", 0.0, minimum=0.0),
        Param("shape", "-", "particle shape", "sphere", choices=SHAPES),
        Param("aspect", "-", "length/width of a clump (two spheres) or a grain", 1.5, minimum=1.0),
        Param("seed", "-", "seed of the pour and of the radii", 1.0, minimum=0.0, integer=True),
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
        Param("youngs_modulus_pa", "Pa", "Young's modulus of the particles (engine dem)", 1e7, minimum=0.0,
              exclusive=True),
        Param("poisson_ratio", "-", "Poisson's ratio of the particles (engine dem), below 0.5", 0.3, minimum=-1.0,
              exclusive=True),
        Param("wall_youngs_modulus_pa", "Pa", "Young's modulus of the trough (engine dem); 0: the particles'", 0.0,
              minimum=0.0),
        Param("wall_poisson_ratio", "-", "Poisson's ratio of the trough (engine dem); 0: the particles'", 0.0,
              minimum=-1.0, exclusive=True),
        Param("tangential_cap", "-", "engine dem: Coulomb limit on the whole tangential force, or on its spring "
              "only (LIGGGHTS)", "total", choices=("total", "spring")),
        Param("limit_force", "-", "engine dem: on: the normal force never pulls (LIGGGHTS's limitForce on; a "
              "damped contact then rebounds faster than e, dem.hertz_rebound); off: it may at a contact's end",
              "off", choices=("off", "on")),
        Param("threads", "-", "engine dem: threads of a step (OpenMP; a run repeats for a given count)", 1.0,
              minimum=1.0, integer=True),
        Param("impact_speed_m_s", "m/s", "largest impact speed the time step must resolve (engine dem)", 0.5,
              minimum=0.0, exclusive=True),
    )
    SIGNALS = (("velocity_m_s", "m/s"), ("flight_particle_steps", "-"), ("normal_force_n", "N"),
               ("passed_mass_kg", "kg"), ("reentered", "-"))
    SETS_INITIAL_STATE = True
    OBSERVES = True

    # -- scene -------------------------------------------------------------------------------
    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        self.n_fill = int(p["count"])
        self.n = self.n_fill + int(p["inflow_count"])
        bottom = spec.geom(p["bottom"])
        if bottom is None or bottom.type != mujoco.mjtGeom.mjGEOM_BOX:
            raise SceneError(f"{self.source}: {self.name!r}: bottom={p['bottom']!r} must name a box geom "
                             "(the trough bottom)")
        timestep = float(spec.option.timestep)   # sim.timestep_s is written there before configure
        self.engine = _engine_for(spec, bottom, p["engine"], p["shape"])
        meshes = [g for g in _trough_body_of(spec, bottom).geoms
                  if g.type == mujoco.mjtGeom.mjGEOM_MESH and (g.contype or g.conaffinity)]
        if self.engine != "dem" and meshes and not (bottom.contype or bottom.conaffinity):
            raise SceneError(f"{self.source}: {self.name!r}: bottom={p['bottom']!r} does not collide (the frame of a "
                             "mesh trough): that needs engine=dem (MuJoCo collides a mesh as its convex hull)")
        if self.engine == "dem":
            self._configure_engine(spec, bottom, timestep)
            return
        if self.n > self.n_fill:
            raise SceneError(f"{self.source}: {self.name!r}: inflow_count={self.n - self.n_fill} needs engine=dem "
                             f"(this load runs on {self.engine!r})")
        contact_time = p["contact_time_s"] or contact_law.default_contact_time(timestep)
        for key in ("restitution", "wall_restitution"):
            if p[key] >= 1.0:
                raise SceneError(f"{self.source}: {self.name!r}: {key}={p[key]:g} must be < 1")
        self.radii = self._radii()
        if p["shape"] == "grain":  # each particle is one of a few grains; its radius is that grain's
            rng = np.random.default_rng(int(p["seed"]) + 15485863)
            meshes = _add_grain_meshes(spec, p["aspect"], self.radii[:GRAIN_SHAPES], rng)
            pick = rng.integers(len(meshes), size=self.n)
            self.radii = self.radii[:GRAIN_SHAPES][pick]
            self.grains = (meshes, pick)
        particle = contact_law.ContactLaw(p["restitution"], p["friction"], contact_time, timestep,
                                          p["rolling_friction"], float(np.mean(self.radii)))
        wall = contact_law.ContactLaw(p["wall_restitution"], p["wall_friction"], contact_time, timestep,
                                      p["rolling_friction"], float(np.mean(self.radii)))
        for law, key in ((particle, "restitution"), (wall, "wall_restitution")):
            if timestep > law.longest_timestep_s:
                raise SceneError(
                    f"{self.source}: {self.name!r}: {key}={p[key]:g} with collisions of {contact_time:g} s needs "
                    f"a time step <= {law.longest_timestep_s:.3g} s, not {timestep:g} s (the contact's time "
                    f"constant {law.solref[0]:.3g} s must span two steps; a shorter one is clamped and the contact "
                    "chatters): set sim.timestep_s or a longer load.contact_time_s")
        self._dress_trough(spec, _trough_body_of(spec, bottom), wall)
        origin, frame, length, width = _bottom_frame(spec, bottom)
        self.length, self.width = length, width
        local = self._pour(length, width)
        world = origin + local @ frame.T
        self._add_particles(spec, world, particle)
        self._extend_keyframes(spec, world)
        if spec.memory < 0:   # contacts and constraint rows, plus the broadphase's ngeom^2 scratch
            spec.memory = ARENA_BASE + ARENA_PER_PARTICLE * self.n + 4 * (self.n + 64) ** 2
        self.cache_key = hashlib.sha1(f"{spec.to_xml()}{mujoco.__version__}/{SETTLE_VERSION}".encode()).hexdigest()

    def _configure_engine(self, spec: mujoco.MjSpec, bottom, timestep: float) -> None:
        """The native engine: one vibro.dem instance on the trough body (its boxes, planes and meshes are
        the walls), configured from the physical values; the poured positions and the radii go into
        its state at reset."""
        from vibro.plugins.load import dem

        p = self.p
        where = f"{self.source}: {self.name!r}"
        if p["shape"] not in ("sphere", "clump"):
            raise SceneError(f"{where}: engine=dem takes shape=sphere or clump, not {p['shape']!r} "
                             "(load.engine=mujoco for boxes and grains)")
        dem.require_engine(where)
        for key in ("restitution", "wall_restitution"):
            if p[key] > 1.0:
                raise SceneError(f"{where}: {key}={p[key]:g} must be <= 1")
        for key in ("poisson_ratio", "wall_poisson_ratio"):
            if p[key] >= 0.5:
                raise SceneError(f"{where}: {key}={p[key]:g} must be below 0.5")
        if p["radius_spread"] >= 1.0:
            raise SceneError(f"{where}: radius_spread={p['radius_spread']:g} must be below 1")
        body = _trough_body_of(spec, bottom)
        moving_parts = _moving_wall_geoms(body)
        if moving_parts:
            raise SceneError(f"{where}: engine=dem sees the walls of one body only; {moving_parts[0]!r} moves on its "
                             "own joint (an elastic or hinged bottom): use load.engine=mujoco")
        self.radii = self._radii()
        youngs, poisson = p["youngs_modulus_pa"], p["poisson_ratio"]
        wall_youngs = p["wall_youngs_modulus_pa"] or youngs
        wall_poisson = p["wall_poisson_ratio"] or poisson
        shape = {}
        smallest = 1.0
        if p["shape"] == "clump":   # two spheres along x of the union's volume of a sphere of radius r
            sphere, offset = _clump(1.0, p["aspect"])
            shape = dem.clump_config([[-offset, 0, 0, sphere], [offset, 0, 0, sphere]])
            smallest = sphere
            rng = np.random.default_rng(int(p["seed"]) + 104729)       # as the MuJoCo clumps' orientations
            self.initial_quats = np.array([_random_quat(rng) for _ in range(self.n)])
        r_min = p["radius_m"] * (1.0 - p["radius_spread"]) * smallest   # the smallest sphere the seed can give
        longest = min(dem.longest_timestep(r_min, p["density_kg_m3"], youngs, poisson, p["impact_speed_m_s"]),
                      dem.longest_timestep(r_min, p["density_kg_m3"], wall_youngs, wall_poisson, p["impact_speed_m_s"]))
        if timestep > longest:
            raise SceneError(
                f"{where}: engine=dem with youngs_modulus_pa={youngs:g}, radius_m={p['radius_m']:g} (smallest "
                f"{r_min:.4g} m) needs a time step <= {longest:.4g} s, not {timestep:g} s (half the Rayleigh time, "
                f"and {dem.STEPS_PER_IMPACT} steps in an impact at impact_speed_m_s={p['impact_speed_m_s']:g}): "
                "set sim.timestep_s")
        origin, frame, length, width = _bottom_frame(spec, bottom)
        self.length, self.width = length, width
        self.poured = np.vstack([origin + self._pour(length, width) @ frame.T, self._parking(self.n_fill, self.n)])
        # the periodic feed on a trough that does not move: the engine's own periodic boundary
        # along the trough (contacts across the seam, as LIGGGHTS's), no re-feeding in Python
        self.periodic = p["feed"] == "periodic" and body.name != "world" and _is_static(spec, body)
        spec.activate_plugin(dem.PLUGIN)
        instance = _declared_engine(spec, body)     # a scene may declare it the MuJoCo way
        if instance is None:
            instance = spec.add_plugin(name=f"{self.name}/engine", plugin_name=dem.PLUGIN, active=True)
            body.plugin.name = instance.name
            body.plugin.active = True
        instance.config = {**instance.config, **{
            "count": str(self.n), "radius": repr(p["radius_m"]), "radius_spread": repr(p["radius_spread"]),
            "density": repr(p["density_kg_m3"]), "youngs_modulus": repr(youngs), "poisson": repr(poisson),
            "restitution": repr(p["restitution"]), "friction": repr(p["friction"]),
            "rolling_friction": repr(p["rolling_friction"]), "wall_youngs_modulus": repr(wall_youngs),
            "wall_poisson": repr(wall_poisson), "wall_restitution": repr(p["wall_restitution"]),
            "wall_friction": repr(p["wall_friction"]), "wall_rolling_friction": repr(p["rolling_friction"]),
            "seed": str(int(p["seed"])), "tangential_cap": p["tangential_cap"],
            "limit_force": p["limit_force"], "threads": str(int(p["threads"])),
            # the probes, computed by the engine: the bottom, the section, a flight
            "probe_geom": bottom.name,
            "probe": f"{length - p['section_m']!r} {FELL_OFF!r} {TOUCH_STEPS} {FLIGHT_RISE!r} "
                     f"{1 if p['feed'] == 'periodic' else 0}",
            **shape,
        }}
        if self.periodic:
            instance.config = dict(instance.config, periodic=" ".join(
                repr(float(v)) for v in [*origin, *frame[:, 0], length]))
        self.cache_key = hashlib.sha1(f"{spec.to_xml()}{mujoco.__version__}/{SETTLE_VERSION}/"
                                      f"{self.poured.tobytes().hex()}{self.radii.tobytes().hex()}".encode()).hexdigest()

    def _radii(self) -> np.ndarray:
        rng = np.random.default_rng(int(self.p["seed"]))
        spread = self.p["radius_spread"]
        return self.p["radius_m"] * (1.0 + rng.uniform(-spread, spread, self.n))

    def _bounding_radius(self) -> np.ndarray:
        """Radius of the sphere around each particle (for the pour lattice)."""
        shape, aspect = self.p["shape"], self.p["aspect"]
        if shape == "box":
            return self.radii * _BOX_HALF * math.sqrt(3.0)
        if shape in ("clump", "grain"):
            return self.radii * _elongation(aspect)
        return self.radii

    def _pour(self, length: float, width: float) -> np.ndarray:
        """Centres in trough axes: a jittered lattice, ``LATTICE_FILL`` of its sites taken at random."""
        p = self.p
        rng = np.random.default_rng(int(p["seed"]) + 7919)
        bound = float(self._bounding_radius().max())
        pitch = 2.2 * bound
        start = p["fill_start_m"]
        span = (p["fill_length_m"] or length - start)
        if start + span > length + 1e-12 or span < pitch or width < pitch:
            raise SceneError(f"{self.source}: {self.name!r}: fill region {start:g}..{start + span:g} m does not "
                             f"fit the bottom ({length:g} x {width:g} m) for particles of {2 * bound:g} m")
        nx, ny = int(span // pitch), int(width // pitch)
        sites_needed = math.ceil(self.n_fill / LATTICE_FILL)
        nz = math.ceil(sites_needed / (nx * ny))
        ix, iy, iz = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
        sites = np.column_stack([start + (ix.ravel() + 0.5) * pitch + (span - nx * pitch) / 2,
                                 -width / 2 + (iy.ravel() + 0.5) * pitch + (width - ny * pitch) / 2,
                                 bound * 1.05 + iz.ravel() * pitch])
        chosen = sites[np.sort(rng.choice(len(sites), self.n_fill, replace=False))]
        chosen += rng.uniform(-0.05, 0.05, chosen.shape) * bound  # gaps stay >= 0.02 r
        return chosen

    def _parking(self, first: int, end: int) -> np.ndarray:
        """Places far from the trough, apart, for the inflow's particles first..end-1 (out of the
        engine until they enter)."""
        spacing = 3 * float(self._bounding_radius().max())
        return np.array([[PARK_DISTANCE + spacing * i, PARK_DISTANCE, PARK_DISTANCE]
                         for i in range(first, end)]).reshape(end - first, 3)

    def _add_particles(self, spec, world: np.ndarray, law) -> None:
        p = self.p
        rng = np.random.default_rng(int(p["seed"]) + 104729)
        kwargs = law.geom_kwargs()
        shape = p["shape"]
        meshes, pick = getattr(self, "grains", ([], None))
        for i, (centre, r) in enumerate(zip(world, self.radii)):
            body = spec.worldbody.add_body(name=f"load/p{i:04d}", pos=centre.tolist())
            body.add_freejoint(name=f"load/j{i:04d}")
            common = dict(kwargs, contype=1, conaffinity=1, density=p["density_kg_m3"], rgba=[0.85, 0.7, 0.4, 1])
            if shape == "sphere":
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], **common)
            elif shape == "box":
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[r * _BOX_HALF] * 3, **common)
            elif shape == "clump":
                sphere, offset = _clump(r, p["aspect"])
                common["density"] = p["density_kg_m3"] * _clump_density_factor(p["aspect"])
                for sign in (-1.0, 1.0):
                    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[sphere, 0, 0],
                                  pos=[sign * offset, 0, 0], **common)
            else:
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=meshes[pick[i]], **common)
            if shape in ("clump", "grain"):
                body.quat = _random_quat(rng)

    def _dress_trough(self, spec, body, wall) -> None:
        """Wall friction and restitution on the trough's contact geoms, those of the parts moving on
        it (an elastic bottom's tiles, hinged plates) included; priority over particles."""
        kwargs = wall.geom_kwargs()
        for geom in body.find_all(mujoco.mjtObj.mjOBJ_GEOM):
            if geom.conaffinity or geom.contype:
                for key, value in kwargs.items():
                    setattr(geom, key, value)
                geom.priority = 1

    def _extend_keyframes(self, spec, world: np.ndarray) -> None:
        """Keyframes of the machine get the particles' poured positions appended."""
        if not spec.keys:
            return
        extra = []
        for centre in world:
            extra.extend(centre.tolist() + [1.0, 0.0, 0.0, 0.0])
        for key in spec.keys:
            if len(key.qpos):
                key.qpos = list(key.qpos) + extra
            if len(key.qvel):
                key.qvel = list(key.qvel) + [0.0] * (6 * self.n)

    # -- run ---------------------------------------------------------------------------------
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        p = self.p
        self.model, self.data = model, data
        self.bottom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, p["bottom"])
        self.bottom_half = model.geom_size[self.bottom].copy()
        if self.engine == "dem":
            self._bind_engine(model, data)
        else:
            self._bind_bodies(model, data)
        self.top = self.radii * (_BOX_HALF if p["shape"] == "box" else 1.0)   # centre to bottom face at rest
        self._top_min = float(self.top.min())
        self.section = self.length - p["section_m"]
        self.snapshot_every = max(1, round(1.0 / (p["snapshot_hz"] * model.opt.timestep)))
        if self.n > self.n_fill:   # the inflow changes the load: a controller sees when
            self.load_change_s = float(p["inflow_from_s"])
        self._vel6 = np.zeros(6)
        self.moving_trough = model.body_weldid[model.geom_bodyid[self.bottom]] != 0  # not welded to the world

    def _bind_engine(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        from vibro.plugins.load import dem

        self.dem = dem.engine(model, data, dem.instance_of(model, int(model.geom_bodyid[self.bottom])))
        self.positions, self.velocities = self.dem.pos, self.dem.vel
        self.mass = self.dem.mass_factor * self.radii**3 * self.p["density_kg_m3"]
        self.total_mass = float(self.mass.sum())
        self.bottom_walls = np.flatnonzero(self.dem.walls == self.bottom)

    def _bind_bodies(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        p = self.p
        first = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "load/p0000")
        self.first_body = first
        self.bodies = np.arange(first, first + self.n)
        joints = model.body_jntadr[self.bodies]
        self.qadr = model.jnt_qposadr[joints]
        self.vadr = model.jnt_dofadr[joints]
        if not (np.all(np.diff(self.qadr) == 7) and np.all(np.diff(self.vadr) == 6)):
            raise SceneError(f"{self.source}: {self.name!r}: particles must be the scene's last free bodies")
        q0, v0 = int(self.qadr[0]), int(self.vadr[0])
        self.qpos = data.qpos[q0:q0 + 7 * self.n].reshape(self.n, 7)
        self.qvel = data.qvel[v0:v0 + 6 * self.n].reshape(self.n, 6)
        self.positions, self.velocities = self.qpos[:, :3], self.qvel[:, :3]
        self.mass = model.body_mass[self.bodies].copy()
        self.total_mass = float(self.mass.sum())
        # the bottom's contact geoms: the box, or the tiles of an elastic bottom ("<bottom>_tile...")
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(model.ngeom)]
        self.bottom_geoms = np.array([g for g, n in enumerate(names)
                                      if g == self.bottom or n.startswith(f"{p['bottom']}_tile")])
        geoms = np.full(model.ngeom, -1)
        for i, b in enumerate(self.bodies):
            start = model.body_geomadr[b]
            geoms[start:start + model.body_geomnum[b]] = i
        self.geom_particle = geoms
        self._touch_slot = np.where(geoms >= 0, geoms, self.n)   # geom -> particle, other geoms -> slot n
        self._is_bottom = np.zeros(model.ngeom, dtype=bool)
        self._is_bottom[self.bottom_geoms] = True
        self.elliptic = model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC

    def reset(self, data: mujoco.MjData) -> None:
        if self.engine == "dem":
            self._settle_engine(data)
        else:
            self.model.body_gravcomp[self.bodies] = 0.0   # a batch run parks the particles that left
            self._settle(data)
        self.offset = np.zeros(self.n)            # along-trough travel added by re-entries [m]
        self.passed = 0.0
        self.reentered = 0
        self.parked = np.zeros(self.n, dtype=bool)
        self.parked[self.n_fill:] = True             # the inflow, until it enters
        self.released = 0
        self.steps = 0
        self.last_contact = np.zeros(self.n, dtype=np.int64)
        self.flight_steps = 0
        self._touch = np.zeros(self.n + 1, dtype=bool)   # slot n: contacts of no particle
        self.snap_time, self.snap_x, self.snap_z, self.snap_local, self.snap_vz = [], [], [], [], []
        self.frames: list[tuple[float, np.ndarray, np.ndarray]] = []
        x, _, frame = self._relative(data)
        self.previous_x = x[:, 0].copy()
        self.height = x[:, 2].copy()
        self.rise = np.zeros(self.n)
        self.contact_height = x[:, 2].copy()
        self.initial_frame = (frame[0].copy(), frame[1].copy())
        self.values = (0.0, 0.0, 0.0, 0.0, 0.0)
        self.velocity = 0.0
        if self.engine == "dem":                      # the engine's probes start from here
            bed = self.dem
            bed.along[:], bed.touch_height[:] = x[:, 0], x[:, 2]
            bed.travel[:] = bed.last_touch[:] = bed.rise[:] = 0.0
            from vibro.plugins.load.dem import HEADER_FIELDS

            for field in ("probe_velocity", "probe_outside", "probe_passed", "probe_flight", "probe_wraps"):
                bed.header[HEADER_FIELDS[field]] = 0.0

    def _settle(self, data: mujoco.MjData) -> None:
        """Drop the poured bed with no excitation until it rests (cached on disk). The run
        starts from the settled positions at rest and the rest of the state as it was (the
        machine as the other models started it), so a cached and a fresh start are the same run."""
        model = self.model
        path = _cache_dir() / f"settled-{self.cache_key}-{model.opt.timestep:.3e}-{self.p['settle_s']:g}.npz"
        full = mujoco.mjtState.mjSTATE_INTEGRATION
        keep = np.empty(mujoco.mj_stateSize(model, full))
        mujoco.mj_getState(model, data, keep, full)     # the machine's initial state
        qpos = None
        if path.is_file():
            saved = np.load(path)
            if saved["qpos"].shape == data.qpos.shape:
                qpos = saved["qpos"]
        if qpos is None:
            qpos = self._settled_positions(data)
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                np.savez(path, qpos=qpos)
            except OSError:
                pass  # no cache is no error
        mujoco.mj_resetData(model, data)
        mujoco.mj_setState(model, data, keep, full)
        data.qpos[self.qadr[0]:self.qadr[0] + 7 * self.n] = qpos[self.qadr[0]:self.qadr[0] + 7 * self.n]
        data.qvel[self.vadr[0]:self.vadr[0] + 6 * self.n] = 0.0
        mujoco.mj_forward(model, data)

    def _settled_positions(self, data: mujoco.MjData) -> np.ndarray:
        """Step the particles alone: the machine is held at its initial pose, at rest (its
        suspension may be a force model, which does not act here)."""
        model = self.model
        steps = int(self.p["settle_s"] / model.opt.timestep)
        check = max(1, int(0.01 / model.opt.timestep))
        q0, v0 = int(self.qadr[0]), int(self.vadr[0])
        machine = data.qpos[:q0].copy()
        for i in range(steps):
            data.qpos[:q0] = machine
            data.qvel[:v0] = 0.0
            mujoco.mj_step(model, data)
            if i % check == check - 1 and i * model.opt.timestep > 0.1:
                if np.abs(self.qvel[:, :3]).max() < SETTLED_SPEED:
                    break
        return data.qpos.copy()

    def _settle_engine(self, data: mujoco.MjData) -> None:
        """The native engine's bed: the poured positions and radii written into its state, dropped
        with the machine held at its initial pose and no frame acceleration until it rests
        (cached on disk, as the MuJoCo bed); the run then starts from the settled bed at rest."""
        model, bed = self.model, self.dem
        path = _cache_dir() / f"settled-dem-{self.cache_key}-{model.opt.timestep:.3e}-{self.p['settle_s']:g}.npz"
        drive = bed.header[0:8].copy()                # the frame acceleration another model set
        full = mujoco.mjtState.mjSTATE_INTEGRATION
        keep = np.empty(mujoco.mj_stateSize(model, full))
        mujoco.mj_getState(model, data, keep, full)
        saved = None
        if path.is_file():
            saved = np.load(path)
            if saved["pos"].shape != bed.pos.shape:
                saved = None
        if saved is None:
            bed.radius[:] = self.radii
            bed.pos[:] = self.poured
            bed.quat[:] = getattr(self, "initial_quats", [1.0, 0.0, 0.0, 0.0])
            bed.vel[:] = bed.omega[:] = 0.0
            bed.flag[:] = self._start_flags()
            bed.header[0:8] = 0.0
            machine = data.qpos.copy()
            data.qvel[:] = 0.0
            steps = int(self.p["settle_s"] / model.opt.timestep)
            check = max(1, int(0.01 / model.opt.timestep))
            for i in range(steps):   # the machine held at rest every step: a jolt would throw the bed
                mujoco.mj_step(model, data)
                data.qpos[:] = machine
                data.qvel[:] = 0.0
                if (i + 1) % check == 0 and (i + 1) * model.opt.timestep > 0.1 and np.abs(bed.vel).max() < SETTLED_SPEED:
                    break
            saved = {"pos": bed.pos.copy(), "quat": bed.quat.copy()}
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                np.savez(path, **saved)
            except OSError:
                pass  # no cache is no error
        mujoco.mj_resetData(model, data)
        mujoco.mj_setState(model, data, keep, full)
        bed.radius[:] = self.radii
        bed.pos[:], bed.quat[:] = saved["pos"], saved["quat"]
        bed.vel[:] = bed.omega[:] = 0.0
        bed.flag[:] = self._start_flags()             # active, no contact history; the inflow parked
        bed.header[0:8] = drive
        mujoco.mj_forward(model, data)

    def _frame(self, data) -> tuple[np.ndarray, np.ndarray]:
        """Origin and axes (columns) of the trough frame in the world, now."""
        axes = data.geom_xmat[self.bottom].reshape(3, 3)
        sx, _, sz = self.bottom_half
        return data.geom_xpos[self.bottom] + axes @ np.array([-sx, 0.0, sz]), axes

    def _relative(self, data) -> tuple[np.ndarray, np.ndarray, tuple]:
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
        if self.engine == "dem":
            self._apply_engine(data)
            return
        x, v, frame = self._relative(data)
        along = x[:, 0]
        crossed = (self.previous_x < self.section) != (along < self.section)
        if crossed.any():
            forward = np.sign(along - self.previous_x)
            self.passed += float(np.sum((self.mass * forward)[crossed & ~self.parked]))
        if self._leaving(x):
            out = ~self.parked & self._outside(x)
            if out.any():
                self._reenter(np.flatnonzero(out), x, frame, data)
                x, v, frame = self._relative(data)
                along = x[:, 0]
        self.previous_x = along.copy()
        self.height = x[:, 2]
        np.maximum(self.rise, self.height - self.contact_height, out=self.rise)
        if self.parked.any():
            live = ~self.parked
            self.velocity = float(v[live, 0].mean()) if live.any() else 0.0
        else:
            self.velocity = float(v[:, 0].mean())
        if self.steps % self.snapshot_every == 0:
            self._snapshot(data, x, v, along + self.offset)
        self.steps += 1

    def _apply_engine(self, data: mujoco.MjData) -> None:
        """The native engine measures every step itself (mean velocity, section, flights, what
        left the trough); Python acts only when a particle is to be fed back, and at snapshots."""
        bed = self.dem
        if bed.value("probe_outside") > 0:
            x, _, frame = self._relative(data)
            out = ~self.parked & self._outside(x)
            if out.any():
                self._reenter(np.flatnonzero(out), x, frame, data)
        if self.released < self.n - self.n_fill:
            self._inflow(data)
        self.velocity = float(bed.value("probe_velocity"))
        if self.steps % self.snapshot_every == 0:
            x, v, _ = self._relative(data)
            self._snapshot(data, x, v, x[:, 0] + self.offset + bed.travel)
        self.steps += 1

    def _snapshot(self, data, x: np.ndarray, v: np.ndarray, travel: np.ndarray) -> None:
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

    def _outside(self, x: np.ndarray) -> np.ndarray:
        """Particles past the discharge end (or, periodic feed, the inlet end), below the bottom or
        beside the walls."""
        behind = self.p["feed"] == "periodic"   # periodic: also wrap what leaves the inlet end backwards
        return ((x[:, 0] > self.length + self.top) | (behind & (x[:, 0] < -self.top)) | (x[:, 2] < -FELL_OFF)
                | (np.abs(x[:, 1]) > self.width / 2 + FELL_OFF))

    def _leaving(self, x: np.ndarray) -> bool:
        """Cheap test whether any particle may be outside (four reductions instead of the masks)."""
        top = self._top_min
        return bool(x[:, 0].max() > self.length + top or x[:, 0].min() < -top or x[:, 2].min() < -FELL_OFF
                    or np.abs(x[:, 1]).max() > self.width / 2 + FELL_OFF)

    def observe(self, data: mujoco.MjData) -> None:
        """Contact probes after the solve: share of particles touching nothing, bottom force."""
        if self.engine == "dem":
            bed = self.dem
            if len(self.bottom_walls):
                normal = float(bed.wall_normal[self.bottom_walls].sum())
            else:  # a frame-only bottom box (a mesh trough): the load's force along the bottom's normal
                normal = -float(bed.value("wall_force") @ data.geom_xmat[self.bottom].reshape(3, 3)[:, 2])
            self.values = (self.velocity, float(bed.value("probe_flight")), normal, float(bed.value("probe_passed")),
                           float(self.reentered + bed.value("probe_wraps")))
            return
        normal = 0.0
        if data.ncon:
            contact = data.contact
            pairs = contact.geom
            touch = self._touch
            touch[:] = False
            touch[self._touch_slot[pairs]] = True
            self._landings(touch[:-1])
            bottom = self._is_bottom[pairs]
            on_bottom = (bottom[:, 0] | bottom[:, 1]) & (contact.efc_address >= 0)
            if on_bottom.any():
                normal = self._normal_force(data, np.flatnonzero(on_bottom))
        self.values = (self.velocity, float(self.flight_steps), normal, self.passed, float(self.reentered))

    def _landings(self, touch: np.ndarray) -> None:
        """Count the flights that end in a contact now (particles ``touch``)."""
        gap = self.steps - 1 - self.last_contact
        flew = touch & (gap > TOUCH_STEPS) & (self.rise > FLIGHT_RISE * self.top)
        if flew.any():
            self.flight_steps += int(gap[flew].sum())   # whole flights, counted on landing
        np.putmask(self.last_contact, touch, self.steps)
        np.putmask(self.rise, touch, 0.0)
        np.putmask(self.contact_height, touch, self.height)

    def _normal_force(self, data, rows: np.ndarray) -> float:
        """Sum of the normal forces of the given contacts (pyramidal: sum of the edge forces)."""
        adr = data.contact.efc_address[rows]
        dim = data.contact.dim[rows]
        force = data.efc_force
        if self.elliptic:
            return float(force[adr].sum())
        total = 0.0
        for k in range(int(2 * (dim.max() - 1))):
            valid = k < 2 * (dim - 1)
            total += float(force[adr[valid] + k].sum())
        return total

    def _reenter(self, which: np.ndarray, x: np.ndarray, frame, data) -> None:
        """Move the particles ``which`` back to the inlet (or park them). Only qpos/qvel change:
        the rest of this step (the solve, the integration) reads no body poses, and the next
        step's kinematics places the moved bodies."""
        origin, axes = frame
        feed = self.p["feed"]
        rng = np.random.default_rng(int(self.p["seed"]) * 1_000_003 + self.steps) if feed == "recirculate" else None
        for i in which:
            if feed == "batch":
                self.parked[i] = True
                self.positions[i] = [PARK_DISTANCE + 3 * self.top[i] * i, PARK_DISTANCE, PARK_DISTANCE]
                self._stop(i)
                if self.engine == "dem":
                    self.dem.flag[i] = 0.0                  # out of the engine
                else:
                    self.model.body_gravcomp[self.bodies[i]] = 1.0
                continue
            if feed == "periodic":
                # past an end: the other end; over a side wall or below the bottom: back inside
                # where it left (kept beside the wall, it would be "outside" again every step)
                past_end = x[i, 0] > self.length + self.top[i] or x[i, 0] < -self.top[i]
                shift = (-self.length if x[i, 0] > 0 else self.length) if past_end else 0.0
                half = max(self.width / 2 - self.top[i], 0.0)
                target = np.array([x[i, 0] + shift, min(max(x[i, 1], -half), half), max(x[i, 2], self.top[i])])
                target[0] = min(max(target[0], self.top[i]), self.length)
                keep_velocity = True
            else:
                target, keep_velocity = self._inlet_target(i, rng), False
            target[2] = self._free_height(i, target, x)
            travel = x[i, 0] - target[0]
            x[i] = target                       # later placements in this step see this one
            self.offset[i] += travel
            self.positions[i] = origin + axes @ target
            if self.engine == "dem":
                self.dem.flag[i] = 3.0                      # its contacts are new ones
                self.dem.along[i] = target[0]               # no crossing of the section for the engine
            if not keep_velocity:
                self._stop(i)
                if self.moving_trough:
                    self.velocities[i] = self._vel6[3:]
            self.reentered += 1

    def _inlet_target(self, i: int, rng, reach_m: float | None = None) -> np.ndarray:
        """A place for particle i at rest on the bottom within the hopper length of the inlet (or
        within ``reach_m`` of it)."""
        hopper = min(self.p["hopper_length_m"] if reach_m is None else reach_m, self.length)
        half = self.width / 2 - self.top[i]
        return np.array([rng.uniform(self.top[i], max(hopper - self.top[i], self.top[i] * 1.01)),
                         rng.uniform(-half, half), self.top[i]])

    def _inflow(self, data: mujoco.MjData) -> None:
        """The inflow particles due by now enter at the inlet, at rest with the trough, on top of
        what lies there (the recirculated particles' placement)."""
        p = self.p
        since = float(data.time) - p["inflow_from_s"]
        due = min(self.n - self.n_fill, int(since * p["inflow_per_s"] + 1e-9)) if since >= 0 else 0
        if due <= self.released:
            return
        x, _, (origin, axes) = self._relative(data)
        rng = np.random.default_rng(int(p["seed"]) * 2_000_003 + self.steps)
        for i in range(self.n_fill + self.released, self.n_fill + due):
            target = self._inlet_target(i, rng, self.length if p["inflow_region"] == "trough" else None)
            self.parked[i] = False
            target[2] = self._free_height(i, target, x)
            x[i] = target
            self.positions[i] = origin + axes @ target
            self.dem.flag[i] = 3.0
            self.dem.along[i] = target[0]
            self._stop(i)
            if self.moving_trough:
                self.velocities[i] = self._vel6[3:]
        self.released = due

    def _start_flags(self) -> np.ndarray:
        """The engine's flags at the start: the bed active (no contact history), the inflow parked."""
        return np.where(np.arange(self.n) < self.n_fill, 3.0, 0.0)

    def _stop(self, i: int) -> None:
        """Particle i at rest, turning included."""
        if self.engine == "dem":
            self.dem.vel[i] = self.dem.omega[i] = 0.0
        else:
            self.qvel[i] = 0.0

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
        reentered = self.reentered + (int(self.dem.value("probe_wraps")) if self.engine == "dem" else 0)
        fed = self.n_fill + self.released           # the load now: the bed and what the inflow brought
        out = {"load_count": fed, "load_mass_kg": float(self.mass[:fed].sum()),
               "load_shape": self.p["shape"], "load_feed": self.p["feed"], "load_engine": self.engine,
               "particles_reentered": reentered}
        if self.n > self.n_fill:
            out.update(inflow_released=self.released, load_mass_at_start_kg=float(self.mass[:self.n_fill].sum()))
        return out


# -- shapes ------------------------------------------------------------------------------------
_BOX_HALF = (math.pi / 6.0) ** (1.0 / 3.0)  # half side of the cube of a sphere's volume, per r


def _elongation(aspect: float) -> float:
    """Bounding radius of a clump or grain of equal volume to a unit sphere."""
    sphere, offset = _clump(1.0, aspect)
    return max(sphere + offset, aspect ** (2.0 / 3.0))


def _clump(r: float, aspect: float) -> tuple[float, float]:
    """Two equal spheres, length/width = aspect, whose union has the volume of a sphere of
    radius r: the spheres' radius and the offset of each centre from the middle."""
    sphere = r * (4.0 / 3.0 * math.pi / _union_volume(aspect)) ** (1.0 / 3.0)
    return sphere, (aspect - 1.0) * sphere


def _union_volume(aspect: float) -> float:
    """Volume of two unit spheres with centres 2 (aspect - 1) apart: 2 V - lens, where
    lens = pi (4 + d)(2 - d)^2 / 12 for centre distance d < 2."""
    d = 2.0 * (aspect - 1.0)
    lens = math.pi * (4.0 + d) * (2.0 - d) ** 2 / 12.0 if d < 2.0 else 0.0
    return 2.0 * 4.0 / 3.0 * math.pi - lens


def _clump_density_factor(aspect: float) -> float:
    """Geom density factor so that the two overlapping spheres (MuJoCo counts the lens twice)
    weigh as much as their union: V_union / (2 V_sphere)."""
    return _union_volume(aspect) / (2.0 * 4.0 / 3.0 * math.pi)


def _add_grain_meshes(spec, aspect: float, radii: np.ndarray, rng) -> list[str]:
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


def _random_quat(rng) -> list[float]:
    q = rng.normal(size=4)
    return (q / np.linalg.norm(q)).tolist()


# -- scene helpers -----------------------------------------------------------------------------
def _engine_for(spec: mujoco.MjSpec, bottom, asked: str, shape: str) -> str:
    """The engine of ``load.engine``: ``auto`` is the native one for spheres and clumps on a trough
    whose walls are one body, MuJoCo's contacts for other shapes and for bottoms of moving parts."""
    if asked != "auto":
        return asked
    moving_parts = _moving_wall_geoms(_trough_body_of(spec, bottom))
    return "dem" if shape in ("sphere", "clump") and not moving_parts else "mujoco"


def _moving_wall_geoms(body) -> list[str]:
    """Names of the colliding geoms of the bodies that move on ``body`` (tiles, hinged plates)."""
    return [g.name for child in body.bodies for g in child.find_all(mujoco.mjtObj.mjOBJ_GEOM)
            if g.contype or g.conaffinity]


def _declared_engine(spec: mujoco.MjSpec, body):
    """The vibro.dem instance the scene attached to ``body`` (``<plugin instance=.../>``), or None.
    Its config keys the bulk load does not set (skin, max_contacts, color, fill) stay."""
    from vibro.plugins.load import dem

    name = body.plugin.name
    if not name:
        return None
    for instance in spec.plugins:
        if instance.name == name and instance.plugin_name == dem.PLUGIN:
            return instance
    return None


def _is_static(spec: mujoco.MjSpec, body) -> bool:
    """True when no joint moves ``body`` (nor a body it hangs from)."""
    while body is not None and body.name != "world" and body != spec.worldbody:
        if body.joints:
            return False
        body = body.parent
    return True


def _trough_body_of(spec: mujoco.MjSpec, geom) -> mujoco.MjsBody:
    for body in [spec.worldbody, *spec.bodies]:
        if any(g.name == geom.name for g in body.geoms):
            return body
    raise SceneError(f"no body holds geom {geom.name!r}")


def _bottom_frame(spec: mujoco.MjSpec, bottom) -> tuple[np.ndarray, np.ndarray, float, float]:
    """World origin (inlet end of the top face) and axes of the trough frame at the initial pose,
    and the bottom's length and width, from a compiled copy of the scene."""
    model = spec.copy().compile()
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_kinematics(model, data)
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, bottom.name)
    axes = data.geom_xmat[gid].reshape(3, 3).copy()
    sx, sy, sz = model.geom_size[gid]
    origin = data.geom_xpos[gid] + axes @ np.array([-sx, 0.0, sz])
    return origin, axes, 2.0 * float(sx), 2.0 * float(sy)


def _cache_dir() -> Path:
    return Path(os.environ.get("VIBRO_CACHE", Path.home() / ".cache" / "vibro"))
