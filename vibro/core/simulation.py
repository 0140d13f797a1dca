"""The step loop: MuJoCo integrates the mechanics, force models add their forces.

Each step: ``mj_step1`` (positions and velocities are current), every force
model's ``apply`` (writes ``ctrl`` or adds applied forces), recording,
``mj_step2``. No process-global MuJoCo callback is used, so any number of
simulations can run in one process.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field

import mujoco
import numpy as np

from vibro.errors import DivergenceError, SceneError
from vibro.core.scene import Scene

CHECK_EVERY = 200  # steps between divergence checks
#: Most memory the per-step record of a run may take [bytes]. A longer run keeps its last steps
#: (as many as fit, a whole number of CHECK_EVERY blocks) and each signal's extremes over the
#: whole run, so its memory does not grow with the duration.
RECORD_BUDGET_BYTES = 64e6   # about 30 s of the 50 Hz feeder at 0.1 ms (its summary takes 4 times that)
_BAD = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQPOS)


@dataclass
class Record:
    """Signals of one run: every step for the channels, decimated for the 3D frames."""

    time: np.ndarray                      # (n,) [s]
    channels: list[str]                   # "magnet.gap_m", "trough.pos_x_m", ...
    units: list[str]
    values: np.ndarray                    # (n, channels)
    frame_time: np.ndarray                # (k,) [s]
    body_pos: np.ndarray                  # (k, nbody, 3) [m]
    body_quat: np.ndarray                 # (k, nbody, 4) wxyz
    wrap_pos: np.ndarray                  # (k, nwrap, 3) [m] tendon path points
    wall_time_s: float = 0.0
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[:, self.channels.index(name)]
        except ValueError:
            raise KeyError(f"no channel {name!r}; channels: {', '.join(self.channels)}") from None

    def has(self, name: str) -> bool:
        return name in self.channels

    def minimum(self, name: str) -> float:
        """The smallest value of a force model's signal over the whole run (also where the record
        keeps only the last steps)."""
        whole = self.meta.get("signal_min", {})
        return float(whole[name]) if name in whole else float(np.min(self[name]))

    @property
    def total_steps(self) -> int:
        """Steps simulated, kept or not."""
        return int(self.meta.get("steps", len(self.time)))

    def steps(self, span) -> slice:
        """The steps from span[0] to span[1] [s]."""
        return slice(int(np.searchsorted(self.time, span[0] - 1e-12)), int(np.searchsorted(self.time, span[1] - 1e-12)))

    def since(self, t: float) -> "Record":
        """The per-step part of the record from time ``t`` on (3D frames dropped), as a run that
        keeps only its last steps would hold it."""
        k = int(np.searchsorted(self.time, t - 1e-12))
        meta = dict(self.meta, record_truncated=k > 0, record_from_s=float(self.time[k]) if k < len(self.time) else t)
        return Record(self.time[k:], self.channels, self.units, self.values[k:], np.empty(0),
                      np.empty((0,) + self.body_pos.shape[1:]), np.empty((0,) + self.body_quat.shape[1:]),
                      np.empty((0,) + self.wrap_pos.shape[1:]), self.wall_time_s, meta)

    def until(self, t: float) -> "Record":
        """The per-step part of the record before time ``t`` (3D frames dropped)."""
        n = int(np.searchsorted(self.time, t))
        return Record(self.time[:n], self.channels, self.units, self.values[:n], np.empty(0),
                      np.empty((0,) + self.body_pos.shape[1:]), np.empty((0,) + self.body_quat.shape[1:]),
                      np.empty((0,) + self.wrap_pos.shape[1:]), self.wall_time_s, dict(self.meta))


class Simulation:
    """One run of a scene. ``frame_rate_hz``: rate of the recorded 3D frames."""

    def __init__(self, scene: Scene, frame_rate_hz: float = 250.0):
        self.scene = scene
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self.frame_every = max(1, round(1.0 / (frame_rate_hz * self.dt))) if frame_rate_hz > 0 else 0
        for force in scene.forces:
            force.bind(self.model, self.data)
        for force in scene.forces:
            force.link(scene)
        self.bodies = [b for b in (scene.machine["trough"], scene.machine["reactive_mass"])
                       if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, b) >= 0]
        # 3D frames hold the machine's bodies; a bulk load records its particles itself
        self.frame_bodies = min([f.first_body for f in scene.forces if f.first_body is not None] or [self.model.nbody])
        self.reset()

    def reset(self) -> None:
        mujoco.mj_resetData(self.model, self.data)
        if self.model.nkey > 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, 0)
        mujoco.mj_forward(self.model, self.data)
        for force in sorted(self.scene.forces, key=lambda f: f.SETS_INITIAL_STATE):  # a bulk load: on the started machine
            force.reset(self.data)
        if initial_motion(self.scene, self.data):
            mujoco.mj_forward(self.model, self.data)

    def channels(self) -> tuple[list[str], list[str]]:
        names, units = [], []
        for force in self.scene.forces:
            for signal, unit in force.SIGNALS:
                names.append(f"{force.name}.{signal}")
                units.append(unit)
        for body in self.bodies:
            for axis in "xyz":
                names.append(f"{body}.pos_{axis}_m")
                units.append("m")
        for body in self.bodies:
            for part in "wxyz":
                names.append(f"{body}.quat_{part}")
                units.append("-")
        return names, units

    def run(self, duration_s: float, progress: bool = False, budget_bytes: float = RECORD_BUDGET_BYTES,
            checkpoint=None, checkpoint_steps: int = 0, history: Record | None = None, watch=None) -> Record:
        """Simulate ``duration_s`` seconds from the current state and return the record (of the
        last steps that fit in ``budget_bytes``, see RECORD_BUDGET_BYTES).

        checkpoint: called with the record so far every ``checkpoint_steps`` steps (a whole
        number of 3D-frame intervals, see checkpoint_interval). history: the record of the run
        before this call (a resumed run), joined in front of this one's. watch: (steps, callable):
        called with the MjData every ``steps`` steps, its positions current (a video's frames)."""
        n = int(round(duration_s / self.dt))
        buffers = _RecordBuffers(self, n, budget_bytes, history)
        bar = _progress_bar(n, self.dt) if progress else None
        start = wallclock.perf_counter()
        done = self._steps(n, buffers, bar, start, checkpoint, checkpoint_steps, history, watch)
        if bar is not None:
            bar.close()
        record = buffers.record(done, wallclock.perf_counter() - start)
        record.meta["interrupted"] = done < n
        return buffers.joined(history, record)

    def _steps(self, n: int, buffers: "_RecordBuffers", bar, start: float, checkpoint, checkpoint_steps: int,
               history: Record | None, watch) -> int:
        """The step loop: ``n`` steps into ``buffers``; the steps done (fewer when interrupted)."""
        m, d = self.model, self.data
        forces = self.scene.forces
        signals, positions, orientations, times = buffers.signals, buffers.positions, buffers.orientations, buffers.times
        body_pos, body_quat, wrap_pos, frame_times = buffers.body_pos, buffers.body_quat, buffers.wrap_pos, \
            buffers.frame_times
        lowest, highest = buffers.lowest, buffers.highest
        keep, nframes, every, nbody, lo, hi = buffers.keep, buffers.nframes, buffers.every, buffers.nbody, \
            buffers.lo, buffers.hi
        xpos, xquat, wrap = d.xpos, d.xquat, d.wrap_xpos.reshape(-1, 3)[:buffers.nwrap]
        recorded_pos, recorded_quat = xpos[lo:hi], xquat[lo:hi]      # views, read each step
        sample = _sampler(forces)
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        clear = any(f.ADDS_APPLIED_FORCES for f in forces)
        applies = [f.apply for f in forces]
        observes = [f.observe for f in forces if f.OBSERVES]
        watch_every, watcher = watch if watch is not None else (0, None)
        frame, done, i, begin = 0, n, 0, 0
        try:
            while begin < n:
                # a block of steps up to the next divergence check or checkpoint (a ring's wrap
                # falls on a check: keep is a whole number of CHECK_EVERY blocks when keep < n)
                end = min(n, (begin // CHECK_EVERY + 1) * CHECK_EVERY)
                if checkpoint is not None:
                    end = min(end, (begin // checkpoint_steps + 1) * checkpoint_steps)
                r, i = begin % keep, begin
                for i in range(begin, end):
                    step1(m, d)
                    if clear:
                        d.qfrc_applied[:] = 0.0
                        d.xfrc_applied[:] = 0.0
                    for apply in applies:
                        apply(d)
                    signals[r] = sample()
                    positions[r] = recorded_pos
                    orientations[r] = recorded_quat
                    times[r] = d.time
                    if every and i % every == 0:
                        f = frame % nframes
                        body_pos[f] = xpos[:nbody]
                        body_quat[f] = xquat[:nbody]
                        wrap_pos[f] = wrap
                        frame_times[f] = d.time
                        frame += 1
                    if watch_every and i % watch_every == 0:
                        watcher(d)
                    step2(m, d)
                    for observe in observes:
                        observe(d)
                    r += 1
                r -= 1   # the block's last row
                if end % CHECK_EVERY == 0:
                    block = signals[r - CHECK_EVERY + 1: r + 1]
                    np.minimum(lowest, block.min(axis=0), out=lowest)
                    np.maximum(highest, block.max(axis=0), out=highest)
                    self._check(times[r - CHECK_EVERY + 1: r + 1], signals[r])
                    if bar is not None:
                        bar.update(CHECK_EVERY)
                if checkpoint is not None and end % checkpoint_steps == 0 and end < n:
                    part = buffers.record(end, wallclock.perf_counter() - start)
                    checkpoint(buffers.joined(history, part))
                begin = end
        except KeyboardInterrupt:  # keep what was simulated
            done = i
        return done

    def _check(self, block_times: np.ndarray, row: np.ndarray) -> None:
        """Stop a diverging run, naming the simulated time and what blew up.

        MuJoCo resets the state when it meets a bad acceleration, so the time of the
        blow-up is where the recorded clock jumps back.
        """
        m, d = self.model, self.data
        bad = [w for w in _BAD if d.warning[w].number > 0]
        if not bad and np.isfinite(row).all() and np.isfinite(d.qvel).all():
            return
        where = self.scene.path
        back = np.flatnonzero(np.diff(block_times) < 0)
        t = float(block_times[back[0]]) if back.size else float(block_times[-1])
        if not np.isfinite(row).all():
            names = [f"{f.name}.{s}" for f in self.scene.forces for s, _ in f.SIGNALS]
            culprit = names[int(np.flatnonzero(~np.isfinite(row))[0])]
            raise DivergenceError(f"{where}: simulation diverged near t = {t:.6f} s: "
                                  f"{culprit} is not finite", t, culprit)
        if bad:
            dof = int(d.warning[bad[0]].lastinfo)
        else:
            dof = int(np.argmax(~np.isfinite(d.qvel) | (np.abs(d.qvel) == np.nanmax(np.abs(d.qvel)))))
        dof = min(max(dof, 0), max(m.nv - 1, 0))
        body = m.body(int(m.dof_bodyid[dof])).name if m.nv else "world"
        warning = mujoco.mjtWarning(bad[0]).name if bad else "non-finite velocity"
        raise DivergenceError(f"{where}: simulation diverged near t = {t:.6f} s: body {body!r} "
                              f"(dof {dof}, MuJoCo {warning})", t, body)


class _RecordBuffers:
    """The record of one ``Simulation.run`` call while it runs: rings of the last ``keep`` steps
    and ``nframes`` 3D frames (all of them when the whole run fits the memory budget), and each
    signal's extremes over the checked blocks."""

    def __init__(self, sim: Simulation, n: int, budget_bytes: float, history: Record | None):
        m, d = sim.model, sim.data
        self.names, self.units = sim.channels()
        nsignal = sum(len(f.SIGNALS) for f in sim.scene.forces)
        ids = [m.body(b).id for b in sim.bodies]
        self.lo, self.hi = lo, hi = (min(ids), max(ids) + 1) if ids else (0, 0)
        self.rows = [b - lo for b in ids]
        self.every = every = sim.frame_every
        self.nwrap = nwrap = int(d.ten_wrapnum.sum()) if m.ntendon else 0
        self.nbody = nbody = sim.frame_bodies
        step_bytes = 8 * (1 + nsignal + 7 * (hi - lo)) + (8 * (7 * nbody + 3 * nwrap) / every if every else 0)
        total = n + (history.total_steps if history is not None else 0)   # steps of the whole run
        self.keep_all = keep_all = total if total * step_bytes <= budget_bytes else (
            max(1, int(budget_bytes / step_bytes) // CHECK_EVERY) * CHECK_EVERY)
        self.keep = keep = min(keep_all, n)   # this call's ring
        self.signals = np.empty((keep, nsignal))   # a ring of the last `keep` steps when keep < n
        self.positions = np.empty((keep, hi - lo, 3))  # xpos of the bodies lo..hi-1, every step
        self.orientations = np.empty((keep, hi - lo, 4))  # their xquat
        self.times = np.empty(keep)
        self.nframes = nframes = (keep + every - 1) // every if every else 0   # this call's ring of 3D frames
        self.frames_all = (keep_all + every - 1) // every if every else 0
        self.lowest, self.highest = np.full(nsignal, np.inf), np.full(nsignal, -np.inf)   # over the whole run
        self.body_pos = np.empty((nframes, nbody, 3))
        self.frame_times = np.empty(nframes)
        self.body_quat = np.empty((nframes, nbody, 4))
        self.wrap_pos = np.empty((nframes, nwrap, 3))

    def record(self, done: int, wall: float) -> Record:
        """The record of the first ``done`` steps of this call (the kept ones, oldest first)."""
        keep, every, signals, rows = self.keep, self.every, self.signals, self.rows
        order = _chronological(done, keep)
        tail = signals[order[len(order) - (done % CHECK_EVERY or CHECK_EVERY):]] if done else signals[:0]
        low, high = self.lowest.copy(), self.highest.copy()
        if len(tail):   # the last, unchecked block's extremes
            np.minimum(low, tail.min(axis=0), out=low)
            np.maximum(high, tail.max(axis=0), out=high)
        bodies = self.positions[order][:, rows].reshape(len(order), -1)
        quats = self.orientations[order][:, rows].reshape(len(order), -1)
        values = np.hstack([signals[order], bodies, quats])
        taken = (done + every - 1) // every if every else 0
        frames = _chronological(taken, self.nframes) if every else np.empty(0, int)
        meta = {"interrupted": False, "steps": done,
                "record_from_s": float(self.times[order[0]]) if done else 0.0, "record_truncated": done > keep,
                "signal_min": dict(zip(self.names, low.tolist())), "signal_max": dict(zip(self.names, high.tolist()))}
        return Record(self.times[order], self.names, self.units, values, self.frame_times[frames],
                      self.body_pos[frames], self.body_quat[frames], self.wrap_pos[frames], wall, meta)

    def joined(self, history: Record | None, record: Record) -> Record:
        """``record`` behind the run's earlier part ``history`` (a resumed run), kept to this
        run's budget; ``record`` itself without one."""
        return _joined(history, record, self.keep_all, self.frames_all) if history is not None else record


def initial_motion(scene: Scene, data: mujoco.MjData) -> bool:
    """Add ``sim.initial_offset`` and ``sim.initial_velocity`` to the start state (a free decay's
    excitation); True if there was any. Entries: JOINT:VALUE or JOINT:INDEX:VALUE (INDEX: the
    joint's position coordinate or dof, 0..5 for a free joint's x y z and rotations)."""
    m, any_motion = scene.model, False
    for param, target, address, count in (("initial_offset", data.qpos, m.jnt_qposadr, _QPOS_SIZE),
                                          ("initial_velocity", data.qvel, m.jnt_dofadr, _DOF_SIZE)):
        text = scene.sim.get(param, "none")
        if text == "none":
            continue
        for entry in text.split():
            where = f"{scene.path}: sim.{param} entry {entry!r}"
            parts = entry.split(":")
            if len(parts) not in (2, 3):
                raise SceneError(f"{where}: expected JOINT:VALUE or JOINT:INDEX:VALUE")
            joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, parts[0])
            if joint < 0:
                names = [m.joint(j).name for j in range(m.njnt)]
                raise SceneError(f"{where}: no <joint name=\"{parts[0]}\">; joints: {', '.join(names)}")
            try:
                index, value = (int(parts[1]) if len(parts) == 3 else 0), float(parts[-1])
            except ValueError:
                raise SceneError(f"{where}: the index must be a whole number and the value a number") from None
            size = count[int(m.jnt_type[joint])]
            if not 0 <= index < size or not np.isfinite(value):
                raise SceneError(f"{where}: index {index} is not one of the joint's 0..{size - 1}, "
                                 "or the value is not finite")
            target[int(address[joint]) + index] += value
            any_motion = True
    return any_motion


_QPOS_SIZE = {int(mujoco.mjtJoint.mjJNT_FREE): 7, int(mujoco.mjtJoint.mjJNT_BALL): 4,
              int(mujoco.mjtJoint.mjJNT_SLIDE): 1, int(mujoco.mjtJoint.mjJNT_HINGE): 1}
_DOF_SIZE = {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3,
             int(mujoco.mjtJoint.mjJNT_SLIDE): 1, int(mujoco.mjtJoint.mjJNT_HINGE): 1}


def _joined(before: Record, after: Record, keep: int, keep_frames: int) -> Record:
    """One record of two parts of a run: the last ``keep`` steps and ``keep_frames`` 3D frames."""
    def last(a, b, count):
        return np.concatenate([a, b])[-count:] if count else np.concatenate([a, b])[:0]

    steps = min(keep, len(before.time) + len(after.time))
    frames = min(keep_frames, len(before.frame_time) + len(after.frame_time))
    meta = dict(after.meta, steps=before.total_steps + after.total_steps,
                record_truncated=before.meta.get("record_truncated", False) or steps < len(before.time) + len(after.time),
                signal_min={k: min(v, after.meta["signal_min"][k]) for k, v in before.meta["signal_min"].items()},
                signal_max={k: max(v, after.meta["signal_max"][k]) for k, v in before.meta["signal_max"].items()})
    time = last(before.time, after.time, steps)
    meta["record_from_s"] = float(time[0]) if len(time) else 0.0
    return Record(time, after.channels, after.units, last(before.values, after.values, steps),
                  last(before.frame_time, after.frame_time, frames), last(before.body_pos, after.body_pos, frames),
                  last(before.body_quat, after.body_quat, frames), last(before.wrap_pos, after.wrap_pos, frames),
                  before.wall_time_s + after.wall_time_s, meta)


def checkpoint_interval(sim: "Simulation", seconds: float) -> int:
    """Steps between checkpoints: ``seconds`` rounded up to whole 3D-frame intervals and check
    blocks, so that a resumed run takes its frames and checks at the same steps."""
    unit = int(np.lcm(max(sim.frame_every, 1), CHECK_EVERY))
    return max(1, int(np.ceil(seconds / sim.dt / unit))) * unit


def _chronological(count: int, size: int) -> np.ndarray:
    """Indices, oldest first, of the last min(count, size) entries written in turn into a ring
    of ``size`` slots (entry k in slot k % size)."""
    if count <= size:
        return np.arange(count)
    start = count % size
    return np.concatenate([np.arange(start, size), np.arange(start)])


def _sampler(forces):
    """One call returning every force model's ``sample()`` as one tuple."""
    if len(forces) == 1:
        return forces[0].sample
    samplers = [force.sample for force in forces]

    def sample() -> tuple[float, ...]:
        out = ()
        for one in samplers:
            out += tuple(one())
        return out
    return sample


def _progress_bar(steps: int, dt: float):
    """A tqdm bar on a terminal for runs expected to take more than ~2 s, else None."""
    return progress_bar(steps, f"simulating {steps * dt:.3g} s") if steps >= 100_000 else None


def progress_bar(total: int, desc: str, unit: str = "step"):
    """A tqdm bar of ``total`` units on a terminal (stderr), gone when closed; None elsewhere."""
    import sys

    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit=unit, desc=desc, leave=False)

