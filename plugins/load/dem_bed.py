"""A bulk load's bed on the native engine ``vibro.dem`` (:mod:`vibro.plugins.load.dem`,
Hertz-Mindlin as LIGGGHTS, with Young's modulus and Poisson's ratio): one engine instance
attached to the trough body, whose boxes, planes and meshes are its walls. The engine measures
the probes itself every step; Python acts only when a particle is fed back, and at snapshots."""

from __future__ import annotations

import hashlib

import mujoco
import numpy as np

from vibro.errors import SceneError
from vibro.plugins.load import dem, grain_shapes
from vibro.plugins.load.engine_schema import SETTINGS
from vibro.plugins.load.bed import FELL_OFF, FLIGHT_RISE, SETTLE_VERSION, SETTLED_SPEED, TOUCH_STEPS, settle_bar
from vibro.plugins.load.trough_frame import (bottom_frame, bottom_in_body, cache_dir, is_static, moving_wall_geoms,
                                             trough_body_of, walls_across_the_ends)

PROBES = ("probe_velocity", "probe_outside", "probe_passed", "probe_flight", "probe_wraps")
#: the header's frame acceleration a0 + a1 sin(omega t + phase): the settling runs without it (its
#: run-up, ramp_from and ramp_s, does nothing while a1 is 0)
FRAME = slice(dem.HEADER_FIELDS["a0"].start, dem.HEADER_FIELDS["phase"] + 1)


class DemBed:
    """The particles in the native engine, for the bulk load ``load`` (its parameters, pour and feeds)."""

    engine = "dem"
    first_body = None      # the particles live in the engine's state, not as bodies
    force_lag_steps = 0

    def __init__(self, load):
        self.load = load

    # -- scene -------------------------------------------------------------------------------
    def configure(self, spec: mujoco.MjSpec, bottom, timestep: float) -> str:
        """One vibro.dem instance on the trough body, configured from the physical values; the
        poured positions and the radii go into its state at reset. Returns the cache key."""
        load, p = self.load, self.load.p
        where = f"{load.source}: {load.name!r}"
        if p["shape"] not in ("sphere", "clump"):
            raise SceneError(f"{where}: engine=dem takes shape=sphere or clump, not {p['shape']!r} "
                             "(load.engine=mujoco for boxes and grains)")
        dem.require_engine(where)
        body = trough_body_of(spec, bottom)
        moving_parts = moving_wall_geoms(body)
        if moving_parts:
            raise SceneError(f"{where}: engine=dem sees the walls of one body only; {moving_parts[0]!r} moves on its "
                             "own joint (an elastic or hinged bottom): use load.engine=mujoco")
        load.radii = load.draw_radii()
        shape, smallest = self._grain()
        self._check_timestep(where, timestep, smallest)
        origin, frame, load.length, load.width = bottom_frame(spec, bottom)
        self.poured = np.vstack([origin + load.pour() @ frame.T, load.parking(load.n_fill, load.n)])
        # the periodic feed on a trough that does not move: the engine's own periodic boundary
        # along the trough (contacts across the seam, as LIGGGHTS's), no re-feeding in Python
        self.periodic = p["feed"] == "periodic" and body.name != "world" and is_static(spec, body)
        ends = walls_across_the_ends(spec, bottom, body) if self.periodic else []
        if ends:
            raise SceneError(f"{where}: feed=periodic on engine dem wraps particles from the discharge end to the "
                             f"inlet, and wall {ends[0]!r} stands across the trough there (a particle re-entering "
                             "would start inside it): take it out (trough.back_wall=0 for the open trough) or "
                             "use feed=recirculate")
        instance = self._instance(spec, body)
        instance.config = {**instance.config, **self._config(bottom.name, shape), "fill": self._fill_box(bottom)}
        self.threads = dem.threads_for(int(p["threads"]), load.n)   # as the engine resolves 0
        if self.periodic:
            instance.config = dict(instance.config, periodic=" ".join(
                repr(float(v)) for v in [*origin, *frame[:, 0], load.length]))
        return hashlib.sha1(f"{spec.to_xml()}{mujoco.__version__}/{SETTLE_VERSION}/{self.threads} threads/"
                            f"{self.poured.tobytes().hex()}{load.radii.tobytes().hex()}".encode()).hexdigest()

    def _fill_box(self, bottom) -> str:
        """The pour's region as the engine's fill box in the body's frame, where MuJoCo's own tools
        pour the bed: along the region, across the bottom, from its top face to the top of the
        lattice of particles as large as the spread allows."""
        load, p = self.load, self.load.p
        origin, _ = bottom_in_body(bottom)
        start, span = load.fill_region
        largest = float(load.bounding_radius(np.array([p["radius_m"] * (1.0 + p["radius_spread"])]))[0])
        height = dem.pour_height(load.n, largest, span, load.width) + largest
        low = origin + [start, -load.width / 2, 0.0]
        high = origin + [start + span, load.width / 2, height]
        return " ".join(repr(float(v)) for v in [*low, *high])

    def _grain(self) -> tuple[dict, float]:
        """The engine's shape config (empty for spheres) and its smallest sphere per unit radius."""
        p = self.load.p
        if p["shape"] != "clump":
            return {}, 1.0
        # two spheres along x of the union's volume of a sphere of radius r
        sphere, offset = grain_shapes.clump(1.0, p["aspect"])
        rng = np.random.default_rng(int(p["seed"]) + 104729)       # as the MuJoCo clumps' orientations
        self.initial_quats = np.array([grain_shapes.random_quat(rng) for _ in range(self.load.n)])
        return dem.clump_config([[-offset, 0, 0, sphere], [offset, 0, 0, sphere]]), sphere

    def _materials(self) -> tuple[float, float, float, float]:
        """Young's modulus and Poisson's ratio of the particles and of the walls (0: the particles')."""
        p = self.load.p
        youngs, poisson = p["youngs_modulus_pa"], p["poisson_ratio"]
        return youngs, poisson, p["wall_youngs_modulus_pa"] or youngs, p["wall_poisson_ratio"] or poisson

    def _check_timestep(self, where: str, timestep: float, smallest: float) -> None:
        p = self.load.p
        youngs, poisson, wall_youngs, wall_poisson = self._materials()
        r_min = p["radius_m"] * (1.0 - p["radius_spread"]) * smallest   # the smallest sphere the seed can give
        longest = min(dem.longest_timestep(r_min, p["density_kg_m3"], youngs, poisson, p["impact_speed_m_s"]),
                      dem.longest_timestep(r_min, p["density_kg_m3"], wall_youngs, wall_poisson, p["impact_speed_m_s"]))
        if timestep > longest:
            raise SceneError(
                f"{where}: engine=dem with youngs_modulus_pa={youngs:g}, radius_m={p['radius_m']:g} (smallest "
                f"{r_min:.4g} m) needs a time step <= {longest:.4g} s, not {timestep:g} s (half the Rayleigh time, "
                f"and {dem.STEPS_PER_IMPACT} steps in an impact at impact_speed_m_s={p['impact_speed_m_s']:g}): "
                "set sim.timestep_s")

    def _instance(self, spec: mujoco.MjSpec, body):
        """The engine instance on the trough body: the scene's own (``<plugin instance=.../>``), or a new one."""
        spec.activate_plugin(dem.PLUGIN)
        instance = declared_engine(spec, body)     # a scene may declare it the MuJoCo way
        if instance is None:
            instance = spec.add_plugin(name=f"{self.load.name}/engine", plugin_name=dem.PLUGIN, active=True)
            body.plugin.name = instance.name
            body.plugin.active = True
        return instance

    def _config(self, bottom: str, shape: dict) -> dict[str, str]:
        """The engine's config: every setting that is a bulk-load parameter (engine_schema.SETTINGS'
        ``param``) from the load's value, the count with the inflow, the walls' moduli where 0 says
        "the particles'", the walls' rolling resistance the particles', and the probes."""
        load, p = self.load, self.load.p
        values = dict(p, count=load.n)
        _, _, values["wall_youngs_modulus_pa"], values["wall_poisson_ratio"] = self._materials()
        whole = {param.name for param in load.PARAMS if param.integer}
        config = {s.key: _config_text(s, values[s.param], s.param in whole) for s in SETTINGS if s.param is not None}
        return {
            **config, "wall_rolling_friction": repr(p["rolling_friction"]),
            # the probes, computed by the engine: the bottom, the section, a flight
            "probe_geom": bottom,
            "probe": f"{load.length - p['section_m']!r} {FELL_OFF!r} {TOUCH_STEPS} {FLIGHT_RISE!r} "
                     f"{1 if p['feed'] == 'periodic' else 0}",
            **shape,
        }

    # -- run ---------------------------------------------------------------------------------
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        load = self.load
        self.model = model
        self.dem = dem.engine(model, data, dem.instance_of(model, int(model.geom_bodyid[load.bottom])))
        self.positions, self.velocities = self.dem.pos, self.dem.vel
        self.mass = self.dem.mass_factor * load.radii**3 * load.p["density_kg_m3"]
        self.bottom_walls = np.flatnonzero(self.dem.walls == load.bottom)
        # the header's slots a step reads (apply, observe), found once
        self._header = self.dem.header
        self._slot = {field: dem.HEADER_FIELDS[field] for field in PROBES}

    def settle(self, data: mujoco.MjData) -> None:
        """The poured positions and radii written into the engine's state, dropped with the machine
        held at its initial pose and no frame acceleration until it rests (cached on disk, as the
        MuJoCo bed); the run then starts from the settled bed at rest."""
        model, bed, load = self.model, self.dem, self.load
        path = cache_dir() / f"settled-dem-{load.cache_key}-{model.opt.timestep:.3e}-{load.p['settle_s']:g}.npz"
        drive = bed.header[FRAME].copy()              # the frame acceleration another model set
        keep = self._state_before(data)
        saved = None
        if path.is_file():
            saved = np.load(path)
            if saved["pos"].shape != bed.pos.shape:
                saved = None
        if saved is None:
            saved = self._settled(data)
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                np.savez(path, **saved)
            except OSError:
                pass  # no cache is no error
        mujoco.mj_resetData(model, data)
        self._restore(data, keep)
        bed.radius[:] = load.radii
        bed.pos[:], bed.quat[:] = saved["pos"], saved["quat"]
        bed.vel[:] = bed.omega[:] = 0.0
        bed.flag[:] = self._start_flags()             # active, no contact history; the inflow parked
        bed.header[FRAME] = drive
        mujoco.mj_forward(model, data)

    def _state_before(self, data: mujoco.MjData) -> tuple:
        """The state the settling must not change, to put back after it: MuJoCo's, and every
        plugin's but this engine's contact histories where they are empty (at the pour no two
        particles touch; a million spheres' histories are 1 GB, most of a copy of the state)."""
        machine = int(mujoco.mjtState.mjSTATE_INTEGRATION) & ~int(mujoco.mjtState.mjSTATE_PLUGIN)
        kept = np.empty(mujoco.mj_stateSize(self.model, machine))
        mujoco.mj_getState(self.model, data, kept, machine)
        plugin = data.plugin_state
        slots = list(self.dem.history_banks)
        if any(plugin[a:b].any() for a, b in slots):   # histories there: keep all, bit for bit
            slots = []
        bounds = [0] + [edge for pair in slots for edge in pair] + [len(plugin)]
        parts = [(a, plugin[a:b].copy()) for a, b in zip(bounds[::2], bounds[1::2])]
        return machine, kept, parts

    def _restore(self, data: mujoco.MjData, keep: tuple) -> None:
        """Put back what ``_state_before`` kept (the histories it left out stay as the reset left
        them: empty, as they were)."""
        machine, kept, parts = keep
        mujoco.mj_setState(self.model, data, kept, machine)
        for a, values in parts:
            data.plugin_state[a:a + len(values)] = values

    def _settled(self, data: mujoco.MjData) -> dict[str, np.ndarray]:
        """Step the poured bed with the machine held at rest every step (a jolt would throw it)."""
        model, bed = self.model, self.dem
        bed.radius[:] = self.load.radii
        bed.pos[:] = self.poured
        bed.quat[:] = getattr(self, "initial_quats", [1.0, 0.0, 0.0, 0.0])
        bed.vel[:] = bed.omega[:] = 0.0
        bed.flag[:] = self._start_flags()
        bed.header[FRAME] = 0.0
        machine = data.qpos.copy()
        data.qvel[:] = 0.0
        steps = int(self.load.p["settle_s"] / model.opt.timestep)
        check = max(1, int(0.01 / model.opt.timestep))
        bar = settle_bar(self.engine, steps, self.load.n, model.opt.timestep)
        try:
            for i in range(steps):
                mujoco.mj_step(model, data)
                data.qpos[:] = machine
                data.qvel[:] = 0.0
                if (i + 1) % check == 0:
                    if bar is not None:
                        bar.update(check)
                    if (i + 1) * model.opt.timestep > 0.1 and np.abs(bed.vel).max() < SETTLED_SPEED:
                        break
        finally:
            if bar is not None:
                bar.close()
        return {"pos": bed.pos.copy(), "quat": bed.quat.copy()}

    def _start_flags(self) -> np.ndarray:
        """The engine's flags at the start: the bed active (no contact history), the inflow parked."""
        return np.where(np.arange(self.load.n) < self.load.n_fill, 3.0, 0.0)

    def start(self, x: np.ndarray) -> None:
        """The engine's probes start from the positions ``x`` (trough frame)."""
        bed = self.dem
        bed.along[:], bed.touch_height[:] = x[:, 0], x[:, 2]
        bed.travel[:] = bed.last_touch[:] = bed.rise[:] = 0.0
        for field in PROBES:
            bed.header[dem.HEADER_FIELDS[field]] = 0.0

    def apply(self, data: mujoco.MjData) -> None:
        """Feed back what the engine found outside, bring in the inflow, take a snapshot when due."""
        load, bed, header = self.load, self.dem, self._header
        if header[self._slot["probe_outside"]] > 0:
            x, _, frame = load.relative(data)
            out = ~load.parked & load.outside(x)
            if out.any():
                load.reenter(np.flatnonzero(out), x, frame, data)
        if load.released < load.n - load.n_fill:
            load.inflow(data)
        load.velocity = float(header[self._slot["probe_velocity"]])
        if load.steps % load.snapshot_every == 0:
            x, v, _ = load.relative(data)
            load.snapshot(data, x, v, x[:, 0] + load.offset + bed.travel)
        load.steps += 1

    def observe(self, data: mujoco.MjData) -> tuple[float, ...]:
        bed, load, header, slot = self.dem, self.load, self._header, self._slot
        if len(self.bottom_walls) == 1:
            normal = float(bed.wall_normal[self.bottom_walls[0]])
        elif len(self.bottom_walls):
            normal = float(bed.wall_normal[self.bottom_walls].sum())
        else:  # a frame-only bottom box (a mesh trough): the load's force along the bottom's normal
            normal = -float(bed.value("wall_force") @ data.geom_xmat[load.bottom].reshape(3, 3)[:, 2])
        return (load.velocity, float(header[slot["probe_flight"]]), normal, float(header[slot["probe_passed"]]),
                float(load.reentered + header[slot["probe_wraps"]]))

    def force_on_trough(self, data: mujoco.MjData) -> np.ndarray:
        """The engine's reaction on its walls [N]."""
        return np.array(self.dem.value("wall_force"), dtype=float)

    # -- what the feeds do to a particle ------------------------------------------------------
    def park(self, i: int) -> None:
        self.dem.flag[i] = 0.0                  # out of the engine

    def enter(self, i: int, along: float) -> None:
        self.dem.flag[i] = 3.0                  # its contacts are new ones
        self.dem.along[i] = along               # no crossing of the section for the engine

    def stop(self, i: int) -> None:
        self.dem.vel[i] = self.dem.omega[i] = 0.0

    def wraps(self) -> int:
        return int(self.dem.value("probe_wraps"))


def _config_text(setting, value, whole: bool) -> str:
    """A value as the engine's config reads it: a word, a whole number, or a float exactly (repr)."""
    if setting.kind == "choice":
        return str(value)
    return str(int(value)) if whole else repr(float(value))


def declared_engine(spec: mujoco.MjSpec, body):
    """The vibro.dem instance the scene attached to ``body`` (``<plugin instance=.../>``), or None.
    Its config keys the bulk load does not set (skin, max_contacts, color, fill) stay."""
    name = body.plugin.name
    if not name:
        return None
    for instance in spec.plugins:
        if instance.name == name and instance.plugin_name == dem.PLUGIN:
            return instance
    return None
