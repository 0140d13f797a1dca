"""A bulk load's bed on MuJoCo's own contacts: one free body a particle (``load/p0000``...), any
convex shape, the physical values mapped to MuJoCo's soft contacts by
:mod:`vibro.plugins.load.contact_law`; its probes (section, flights, force on the bottom) in
Python from MuJoCo's contacts and their solved forces."""

from __future__ import annotations

import hashlib

import mujoco
import numpy as np

from vibro.core import interruptible
from vibro.errors import SceneError
from vibro.plugins.load import contact_law, grain_shapes
from vibro.plugins.load.bed import FLIGHT_RISE, SETTLE_VERSION, SETTLED_SPEED, TOUCH_STEPS, settle_bar
from vibro.plugins.load.trough_frame import bottom_frame, cache_dir, trough_body_of

ARENA_BASE = 16 << 20        # [bytes] mjData arena: base ...
ARENA_PER_PARTICLE = 16 << 10  # ... plus this per particle (contacts and constraint rows of a dense bed)


class MujocoBed:
    """The particles as MuJoCo bodies, for the bulk load ``load`` (its parameters, pour and feeds)."""

    engine = "mujoco"
    force_lag_steps = 1    # the constraint forces read after a step are those of its solve, one step back
    threads = 1            # MuJoCo's step, one thread

    def __init__(self, load):
        self.load = load

    # -- scene -------------------------------------------------------------------------------
    def configure(self, spec: mujoco.MjSpec, bottom, timestep: float) -> str:
        """Add the particles and dress the trough; returns the settled bed's cache key."""
        load, p = self.load, self.load.p
        where = f"{load.source}: {load.name!r}"
        if load.n > load.n_fill:
            raise SceneError(f"{where}: inflow_count={load.n - load.n_fill} needs engine=dem "
                             "(this load runs on 'mujoco')")
        contact_time = p["contact_time_s"] or contact_law.default_contact_time(timestep)
        for key in ("restitution", "wall_restitution"):
            if p[key] >= 1.0:
                raise SceneError(f"{where}: {key}={p[key]:g} must be < 1")
        load.radii = load.draw_radii()
        if p["shape"] == "grain":  # each particle is one of a few grains; its radius is that grain's
            rng = np.random.default_rng(int(p["seed"]) + 15485863)
            meshes = grain_shapes.add_grain_meshes(spec, p["aspect"], load.radii[:grain_shapes.GRAIN_SHAPES], rng)
            pick = rng.integers(len(meshes), size=load.n)
            load.radii = load.radii[:grain_shapes.GRAIN_SHAPES][pick]
            self.grains = (meshes, pick)
        mean_radius = float(np.mean(load.radii))
        particle = contact_law.ContactLaw(p["restitution"], p["friction"], contact_time, timestep,
                                          p["rolling_friction"], mean_radius)
        wall = contact_law.ContactLaw(p["wall_restitution"], p["wall_friction"], contact_time, timestep,
                                      p["rolling_friction"], mean_radius)
        for law, key in ((particle, "restitution"), (wall, "wall_restitution")):
            if timestep > law.longest_timestep_s:
                raise SceneError(
                    f"{where}: {key}={p[key]:g} with collisions of {contact_time:g} s needs "
                    f"a time step <= {law.longest_timestep_s:.3g} s, not {timestep:g} s (the contact's time "
                    f"constant {law.solref[0]:.3g} s must span two steps; a shorter one is clamped and the contact "
                    "chatters): set sim.timestep_s or a longer load.contact_time_s")
        self._dress_trough(trough_body_of(spec, bottom), wall)
        origin, frame, load.length, load.width = bottom_frame(spec, bottom)
        world = origin + load.pour() @ frame.T
        self._add_particles(spec, world, particle)
        self._extend_keyframes(spec, world)
        if spec.memory < 0:   # contacts and constraint rows, plus the broadphase's ngeom^2 scratch
            spec.memory = ARENA_BASE + ARENA_PER_PARTICLE * load.n + 4 * (load.n + 64) ** 2
        xml = interruptible.call(spec.to_xml)   # seconds at thousands of bodies: Ctrl-C answered meanwhile
        return hashlib.sha1(f"{xml}{mujoco.__version__}/{SETTLE_VERSION}".encode()).hexdigest()

    def _add_particles(self, spec, world: np.ndarray, law) -> None:
        p = self.load.p
        rng = np.random.default_rng(int(p["seed"]) + 104729)
        kwargs = law.geom_kwargs()
        shape = p["shape"]
        meshes, pick = getattr(self, "grains", ([], None))
        for i, (centre, r) in enumerate(zip(world, self.load.radii)):
            body = spec.worldbody.add_body(name=f"load/p{i:04d}", pos=centre.tolist())
            body.add_freejoint(name=f"load/j{i:04d}")
            common = dict(kwargs, contype=1, conaffinity=1, density=p["density_kg_m3"], rgba=[0.85, 0.7, 0.4, 1])
            if shape == "sphere":
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], **common)
            elif shape == "box":
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[r * grain_shapes.BOX_HALF] * 3, **common)
            elif shape == "clump":
                sphere, offset = grain_shapes.clump(r, p["aspect"])
                common["density"] = p["density_kg_m3"] * grain_shapes.clump_density_factor(p["aspect"])
                for sign in (-1.0, 1.0):
                    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[sphere, 0, 0],
                                  pos=[sign * offset, 0, 0], **common)
            else:
                body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=meshes[pick[i]], **common)
            if shape in ("clump", "grain"):
                body.quat = grain_shapes.random_quat(rng)

    @staticmethod
    def _dress_trough(body, wall) -> None:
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
                key.qvel = list(key.qvel) + [0.0] * (6 * self.load.n)

    # -- run ---------------------------------------------------------------------------------
    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        load = self.load
        n = load.n
        self.model = model
        first = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "load/p0000")
        self.first_body = first
        self.bodies = np.arange(first, first + n)
        joints = model.body_jntadr[self.bodies]
        self.qadr = model.jnt_qposadr[joints]
        self.vadr = model.jnt_dofadr[joints]
        if not (np.all(np.diff(self.qadr) == 7) and np.all(np.diff(self.vadr) == 6)):
            raise SceneError(f"{load.source}: {load.name!r}: particles must be the scene's last free bodies")
        q0, v0 = int(self.qadr[0]), int(self.vadr[0])
        self.qpos = data.qpos[q0:q0 + 7 * n].reshape(n, 7)
        self.qvel = data.qvel[v0:v0 + 6 * n].reshape(n, 6)
        self.positions, self.velocities = self.qpos[:, :3], self.qvel[:, :3]
        self.mass = model.body_mass[self.bodies].copy()
        # the bottom's contact geoms: the box, or the tiles of an elastic bottom ("<bottom>_tile...")
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(model.ngeom)]
        self.bottom_geoms = np.array([g for g, name in enumerate(names)
                                      if g == load.bottom or name.startswith(f"{load.p['bottom']}_tile")])
        geoms = np.full(model.ngeom, -1)
        for i, b in enumerate(self.bodies):
            start = model.body_geomadr[b]
            geoms[start:start + model.body_geomnum[b]] = i
        self.geom_particle = geoms
        self._touch_slot = np.where(geoms >= 0, geoms, n)   # geom -> particle, other geoms -> slot n
        self._is_bottom = np.zeros(model.ngeom, dtype=bool)
        self._is_bottom[self.bottom_geoms] = True
        self.elliptic = model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC

    def settle(self, data: mujoco.MjData) -> None:
        """Drop the poured bed with no excitation until it rests (cached on disk). The run
        starts from the settled positions at rest and the rest of the state as it was (the
        machine as the other models started it), so a cached and a fresh start are the same run."""
        model, load = self.model, self.load
        model.body_gravcomp[self.bodies] = 0.0   # a batch run parks the particles that left
        path = cache_dir() / f"settled-{load.cache_key}-{model.opt.timestep:.3e}-{load.p['settle_s']:g}.npz"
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
        data.qpos[self.qadr[0]:self.qadr[0] + 7 * load.n] = qpos[self.qadr[0]:self.qadr[0] + 7 * load.n]
        data.qvel[self.vadr[0]:self.vadr[0] + 6 * load.n] = 0.0
        mujoco.mj_forward(model, data)

    def _settled_positions(self, data: mujoco.MjData) -> np.ndarray:
        """Step the particles alone: the machine is held at its initial pose, at rest (its
        suspension may be a force model, which does not act here)."""
        model = self.model
        steps = int(self.load.p["settle_s"] / model.opt.timestep)
        check = max(1, int(0.01 / model.opt.timestep))
        q0, v0 = int(self.qadr[0]), int(self.vadr[0])
        machine = data.qpos[:q0].copy()
        bar = settle_bar(self.engine, steps, self.load.n, model.opt.timestep)
        try:
            for i in range(steps):
                data.qpos[:q0] = machine
                data.qvel[:v0] = 0.0
                mujoco.mj_step(model, data)
                if bar is not None and i % check == check - 1:
                    bar.update(check)
                if i % check == check - 1 and i * model.opt.timestep > 0.1:
                    if np.abs(self.qvel[:, :3]).max() < SETTLED_SPEED:
                        break
        finally:
            if bar is not None:
                bar.close()
        return data.qpos.copy()

    def start(self, x: np.ndarray) -> None:
        """The probes start from the positions ``x`` (trough frame)."""
        n = self.load.n
        self.passed = 0.0
        self.last_contact = np.zeros(n, dtype=np.int64)
        self.flight_steps = 0
        self._touch = np.zeros(n + 1, dtype=bool)   # slot n: contacts of no particle
        self.previous_x = x[:, 0].copy()
        self.height = x[:, 2].copy()
        self.rise = np.zeros(n)
        self.contact_height = x[:, 2].copy()

    def apply(self, data: mujoco.MjData) -> None:
        """This step's probes in Python: the section's crossings, what left the trough (fed
        back), the mean velocity, a snapshot when one is due."""
        load = self.load
        x, v, frame = load.relative(data)
        along = x[:, 0]
        crossed = (self.previous_x < load.section) != (along < load.section)
        if crossed.any():
            forward = np.sign(along - self.previous_x)
            self.passed += float(np.sum((self.mass * forward)[crossed & ~load.parked]))
        if load.leaving(x):
            out = ~load.parked & load.outside(x)
            if out.any():
                load.reenter(np.flatnonzero(out), x, frame, data)
                x, v, frame = load.relative(data)
                along = x[:, 0]
        self.previous_x = along.copy()
        self.height = x[:, 2]
        np.maximum(self.rise, self.height - self.contact_height, out=self.rise)
        if load.parked.any():
            live = ~load.parked
            load.velocity = float(v[live, 0].mean()) if live.any() else 0.0
        else:
            load.velocity = float(v[:, 0].mean())
        if load.steps % load.snapshot_every == 0:
            load.snapshot(data, x, v, along + load.offset)
        load.steps += 1

    def observe(self, data: mujoco.MjData) -> tuple[float, ...]:
        """The signals after the solve: velocity, flight particle-steps, force on the bottom, mass
        passed, re-entries."""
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
        load = self.load
        return (load.velocity, float(self.flight_steps), normal, self.passed, float(load.reentered))

    def _landings(self, touch: np.ndarray) -> None:
        """Count the flights that end in a contact now (particles ``touch``)."""
        load = self.load
        gap = load.steps - 1 - self.last_contact
        flew = touch & (gap > TOUCH_STEPS) & (self.rise > FLIGHT_RISE * load.top)
        if flew.any():
            self.flight_steps += int(gap[flew].sum())   # whole flights, counted on landing
        np.putmask(self.last_contact, touch, load.steps)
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

    def force_on_trough(self, data: mujoco.MjData) -> np.ndarray:
        """Minus the constraint forces on the particles (their contacts with each other cancel) [N]."""
        v0 = int(self.vadr[0])
        return -data.qfrc_constraint[v0:v0 + 6 * self.load.n].reshape(-1, 6)[:, :3].sum(axis=0)

    # -- what the feeds do to a particle ------------------------------------------------------
    def park(self, i: int) -> None:
        """Particle i out of the simulation: held against gravity where it was parked."""
        self.model.body_gravcomp[self.bodies[i]] = 1.0

    def enter(self, i: int, along: float) -> None:
        """Particle i placed anew at ``along`` [m] (MuJoCo's contacts keep no history)."""

    def stop(self, i: int) -> None:
        """Particle i at rest, turning included."""
        self.qvel[i] = 0.0

    def wraps(self) -> int:
        """Re-entries the bed made itself (none: every feed acts in Python)."""
        return 0
