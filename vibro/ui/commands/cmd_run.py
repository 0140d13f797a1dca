"""``vibro run``: simulate a scene headless, summarise the steady state; its JSON, CSV, rerun
recording, video and checkpoints."""

from __future__ import annotations

import importlib
import sys
import threading
import time
from pathlib import Path

import numpy as np

from vibro.errors import DivergenceError, VibroError
from vibro.core.scene import Scene, load
from vibro.ui.checks import output_file, positive, writer
from vibro.ui.commands.run_summary import format_summary
from vibro.ui.commands.shared import INTERRUPTED, scene_args, size as parse_size, version_line, write_json

DEFAULT_CHECKPOINT_EVERY_S = 60.0
RESUME_LINES = 20   # differences between a checkpoint and its scene listed one by one


def add_parser(sub) -> None:
    run = sub.add_parser("run", help="simulate a scene headless and summarise the steady state")
    scene_args(run, optional=True)
    run.add_argument("--duration", type=positive, help="simulated time [s] (default: vibro.sim.duration_s)")
    run.add_argument("--json", metavar="PATH", help="write the summary as JSON")
    run.add_argument("--csv", metavar="PATH", help="write every step's signals as CSV")
    run.add_argument("--save", metavar="PATH.rrd", help="record the run for the rerun viewer")
    run.add_argument("--spawn", action="store_true", help="open the rerun viewer and stream the run to it")
    run.add_argument("--measure", action="append", default=[], choices=["sync-torque", "sync-loss"],
                     help="extra measurements: sync-torque (synchronizing torque of two vibrators, "
                          "about 15 s), sync-loss (also the torque mismatch that breaks synchronism, "
                          "about 30 s more)")
    run.add_argument("--checkpoint", metavar="PATH",
                     help="write the run's state to PATH every --checkpoint-every simulated seconds, to resume from")
    run.add_argument("--checkpoint-every", type=positive, metavar="S",
                     help="simulated time between checkpoints [s] (default 60; rounded up to whole 3D frames)")
    run.add_argument("--resume", metavar="PATH",
                     help="continue the run of a checkpoint (its scene, --set values and duration; bit for bit); "
                          "refused if the scene's values differ from the checkpoint's")
    run.add_argument("--resume-with-changes", action="store_true",
                     help="with --resume: continue although the scene's values (or --set ones given now) differ "
                          "from the checkpoint's, with the values now; the differences are printed")
    run.add_argument("--exaggerate", type=positive, default=1.0,
                     help="scale the bodies' displacements in the 3D recording and the video (default 1 = true scale)")
    run.add_argument("--video", metavar="PATH.mp4", help="render the run offscreen into an H.264 video")
    run.add_argument("--video-fps", type=positive, default=30.0, metavar="FPS", help="video frames per second (30)")
    run.add_argument("--video-size", default="1280x720", metavar="WxH", help="video size in pixels (1280x720)")
    run.add_argument("--video-speed", type=positive, default=1.0, metavar="X",
                     help="simulated seconds per second of video (1 = real time; 0.05 shows each period of a "
                          "50 Hz vibration in 12 frames)")
    run.add_argument("--video-camera", metavar="NAME",
                     help="a <camera> of the scene (default: a free camera framing the machine)")
    run.set_defaults(command=cmd_run)


def cmd_run(args) -> int:
    stages = Stages()
    size = _check_outputs(args)
    payload = _checkpoint_payload(args)
    scene = load(args.scene, args.assignments)
    stages.lap("scene")
    duration = _duration(args, scene, payload)
    _import_the_summarys_quantiles(scene)
    record, axis, history, changes = _simulate(args, scene, payload, duration, size, stages)
    summary, problem = _summary(args, scene, record, axis, history, changes)
    stages.lap("summary")
    summary["stages_s"] = stages.times
    return _report(args, scene, record, axis, summary, problem)


def _import_the_summarys_quantiles(scene: Scene) -> None:
    """A loaded scene's summary tests its transport for drift with scipy.special's quantiles
    (vibro.analysis.transport), an import of about 0.2 s: made on another thread while the run
    simulates (MuJoCo's step leaves the interpreter to it)."""
    from vibro.core.machine import bulk_load

    if bulk_load(scene) is not None:
        threading.Thread(target=importlib.import_module, args=("scipy.special",), name="import scipy.special").start()


class Stages:
    """Wall time of the command's stages [s], as the summary's ``stages_s`` gives them: ``start``
    (from the process's start to the command: Python, the imports), ``scene`` (read, force
    models configured, the bed poured, compiled), ``setup`` (bound, the bed settled or taken from
    the cache), ``loop`` (the steps), ``summary`` (the figures). Writing the outputs comes after."""

    def __init__(self):
        self.times = {"start": _process_age()}
        self._last = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.times[name] = now - self._last
        self._last = now


def _check_outputs(args) -> tuple[int, int] | None:
    """Refuse, before anything runs, an output that cannot be written; the video's size."""
    output_file(args.save, "--save", (".rrd",))
    output_file(args.json, "--json")
    output_file(args.csv, "--csv")
    output_file(args.checkpoint, "--checkpoint")
    if args.checkpoint_every is not None and not args.checkpoint:
        raise VibroError(f"--checkpoint-every {args.checkpoint_every:g}: give --checkpoint PATH too (where to write "
                         "the checkpoints)")
    if args.resume_with_changes and not args.resume:
        raise VibroError("--resume-with-changes: give --resume PATH too (the checkpoint to continue)")
    if not args.video:
        return None
    from vibro.ui import video

    output_file(args.video, "--video", video.SUFFIXES)
    return parse_size(args.video_size, "--video-size")


def _checkpoint_payload(args) -> dict | None:
    """The checkpoint of --resume (its scene and --set values become the run's, --set values given
    now after them), or None."""
    from vibro.core import checkpoint

    if args.resume:
        if args.scene:
            raise VibroError(f"--resume {args.resume}: continues the checkpoint's own scene; give no scene file")
        payload = checkpoint.read(args.resume)
        args.scene, args.assignments = payload["scene"], list(payload["assignments"]) + list(args.assignments)
        return payload
    if not args.scene:
        raise VibroError("vibro run: give a scene file (or --resume PATH)")
    return None


def _duration(args, scene: Scene, payload: dict | None) -> float:
    """The run's whole simulated time, checked against the time step; the scene checked too."""
    from vibro.analysis import sanity

    duration = args.duration if args.duration is not None else (
        payload["duration_s"] if payload else scene.sim["duration_s"])
    dt = float(scene.model.opt.timestep)
    if round(duration / dt) < 2:
        raise VibroError(f"--duration {duration:g}: shorter than two time steps of {scene.path} ({dt:g} s)")
    sanity.check_timestep(scene)
    if not scene.forces:
        print(f"vibro: {scene.path} declares no force model (<text name=\"vibro.NAME.plugin\" data=\"...\"/>): "
              "it is simulated as plain MJCF and nothing is measured; see `vibro info` and docs/user_guide.md",
              file=sys.stderr)
    return duration


def _process_age() -> float:
    """Seconds since this process started: the kernel's clock on Linux (/proc, to 10 ms), else the
    CPU time so far (the imports before a command are CPU-bound)."""
    import os

    try:
        uptime = float(Path("/proc/uptime").read_text().split()[0])
        started = int(Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()[19])
        return max(0.0, uptime - started / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return time.process_time()


def _simulate(args, scene: Scene, payload: dict | None, duration: float, size, stages: Stages):
    """Run the simulation (from the checkpoint when resuming): its record, the exciter axis at
    rest, and the record of the part before the checkpoint (None when not resuming)."""
    from vibro.core import checkpoint
    from vibro.core.machine import exciter_axis
    from vibro.core.simulation import Simulation, checkpoint_interval

    sim = Simulation(scene)
    made = checkpoint.made_of(sim) if payload or args.checkpoint else None
    dt = float(scene.model.opt.timestep)
    axis = exciter_axis(scene, sim.model, sim.data)   # at rest, as the uninterrupted run takes it
    history, remaining, changes = None, duration, []
    if payload:
        changes = _compare(args, payload, made, sim)
        checkpoint.restore(sim, payload, args.resume, retune=args.resume_with_changes)
        history = payload["record"]
        remaining = duration - history.total_steps * dt
        if round(remaining / dt) < 1:
            raise VibroError(f"--resume {args.resume}: its run has simulated {history.total_steps * dt:g} s of "
                             f"{duration:g} s already; give a longer --duration")
    save, steps = None, 0
    if args.checkpoint:
        every = args.checkpoint_every if args.checkpoint_every is not None else DEFAULT_CHECKPOINT_EVERY_S
        steps = checkpoint_interval(sim, every)
        if steps >= round(remaining / dt):
            print(f"vibro: --checkpoint {args.checkpoint}: checkpoints every {steps * dt:g} s (--checkpoint-every "
                  f"{every:g}, in whole 3D frames) and the run {'goes on for' if payload else 'lasts'} "
                  f"{remaining:g} s: no checkpoint will be written; give a shorter --checkpoint-every",
                  file=sys.stderr)
        save = lambda so_far: checkpoint.save(args.checkpoint, sim, so_far, args.assignments, duration,  # noqa: E731
                                              made)
    recorder = _video_recorder(args, scene, sim, size, remaining) if args.video else None
    stages.lap("setup")
    try:
        record = sim.run(remaining, progress=True, checkpoint=save, checkpoint_steps=steps, history=history,
                         watch=(recorder.steps_per_frame, recorder) if recorder else None)
    finally:
        if recorder is not None:
            recorder.close()
    stages.lap("loop")
    if recorder is not None:
        print(f"vibro: {args.video}: {recorder.written} frames at {args.video_fps:g} fps, "
              f"{recorder.speed:.4g} simulated s per video s", file=sys.stderr)
    return record, axis, history, changes


def _compare(args, payload: dict, made: dict, sim) -> list[tuple]:
    """Refuse a resume whose scene values differ from the checkpoint's, listing them; with
    --resume-with-changes, print them and return them (name, checkpoint's, now) for the summary."""
    from vibro.core import checkpoint

    checkpoint.check_fit(sim, payload, args.resume)
    rows = checkpoint.differences(payload["made_of"], made, sim.model)
    if not rows:
        return rows
    listed = "\n".join(f"  {name}: {old} in the checkpoint, {new} now" if old or new else f"  {name}"
                       for name, old, new in rows[:RESUME_LINES])
    if len(rows) > RESUME_LINES:
        listed += f"\n  and {len(rows) - RESUME_LINES} more"
    if not args.resume_with_changes:
        raise VibroError(f"--resume {args.resume}: {payload['scene']} with its --set values differs from the "
                         f"checkpoint's; the run would go on with other values than it began with:\n{listed}\n"
                         "give --resume-with-changes to continue with the values now, or restore the scene")
    print(f"vibro: --resume {args.resume}: continuing with the values now (--resume-with-changes); the part "
          f"before the checkpoint ran with the checkpoint's:\n{listed}", file=sys.stderr)
    return rows


def _summary(args, scene: Scene, record, axis, history, changes: list[tuple]) -> tuple[dict, str | None]:
    """The run's summary (--measure figures and versions included) and what is physically
    nonsense about it (None if nothing)."""
    from vibro.analysis import sanity
    from vibro.analysis.summary import summarize
    from vibro.core.versions import versions

    summary = summarize(scene, record, axis)
    summary["interrupted"] = record.meta.get("interrupted", False)
    if history is not None:
        summary["resumed_from_s"] = history.total_steps * float(scene.model.opt.timestep)
        if changes:
            summary["resumed_with_changes"] = [{"name": name, "checkpoint": old, "now": new}
                                               for name, old, new in changes]
    problem = sanity.nonsense(scene, summary)
    if problem:
        summary["diverged"] = problem
    if args.measure and not problem:
        summary.update(_measure(args, summary))
    summary["versions"] = versions()
    return summary, problem


def _report(args, scene: Scene, record, axis, summary: dict, problem: str | None) -> int:
    """Write --json and --csv, print the summary, then the rerun recording; the exit code."""
    if args.json:
        write_json(args.json, summary)
    if args.csv:
        _write_csv(args.csv, record)
    print(format_summary(summary))
    if problem:
        t = float(record.time[-1]) if len(record.time) else 0.0
        raise DivergenceError(f"{scene.path}: {problem} (after {t:.4g} s simulated)", t, scene.machine["exciter"])
    if args.save or args.spawn:
        _record(args, scene, record, axis)
    if summary["interrupted"]:
        print(f"vibro: interrupted at {record.time[-1] if len(record.time) else 0.0:.3f} s simulated; "
              "the summary above is of that part", file=sys.stderr)
        return INTERRUPTED
    return 0


def _measure(args, summary: dict) -> dict:
    """The --measure figures, at the rotor speed the run reached."""
    from vibro.experiments import sync_torque
    from vibro.core.scene import load

    if "rotor_speed_hz" not in summary or len(summary["rotor_speed_hz"]) < 2:
        raise VibroError(f"--measure {args.measure[0]}: {args.scene} has no pair of induction-motor vibrators")
    speed = float(abs(summary["rotor_speed_hz"][0]))
    out = sync_torque.synchronizing_torque(args.scene, args.assignments, speed)
    theory = sync_torque.scene_vibrational_torque(load(args.scene, args.assignments), speed)
    out["first_approximation_nm"] = theory["synchronizing_torque_nm"]
    if "sync-loss" in args.measure:
        limit = out["synchronizing_torque_nm"]
        out["mismatch_limit_nm"] = sync_torque.mismatch_limit(args.scene, args.assignments, 0.5 * limit, 1.1 * limit)
    return out


def _video_recorder(args, scene: Scene, sim, size, duration: float):
    """The video of the run, its renderer made (and checked) before the run starts."""
    from vibro.ui.render import View
    from vibro.ui.video import VideoRecorder

    drive = scene.force(scene.machine["exciter"])
    shift = (lambda t: drive.lab_displacement()) if hasattr(drive, "lab_displacement") else None
    view = View(scene.model, *size, camera=args.video_camera, exaggerate=args.exaggerate,
                trough=scene.machine["trough"], shift=shift, source=str(scene.path))
    label = f"displacements x{args.exaggerate:g}" if args.exaggerate != 1 else ""
    return VideoRecorder(args.video, view, args.video_fps, args.video_speed, sim.dt, duration, label=label,
                         metadata=f"{version_line()}; {scene.path}")


def _record(args, scene: Scene, record, axis) -> None:
    """Write the rerun recording; a viewer that cannot be reached is a clear error, not a traceback."""
    from vibro.core import rerun_log
    from vibro.core.machine import bulk_load
    from vibro.analysis.vibrators import fastening_points, phase_difference, point_positions

    phase = phase_difference(scene, record)
    last_second = slice(max(0, len(record.time) - int(round(1.0 / scene.model.opt.timestep))), len(record.time))
    paths = point_positions(scene, record, fastening_points(scene), last_second) if phase is not None else {}
    extra = {"phase_difference_deg": phase} if phase is not None else None
    try:
        if args.save:   # a folder that does not exist yet (checked before the run)
            Path(args.save).parent.mkdir(parents=True, exist_ok=True)
        stream = rerun_log.open_stream(save=args.save, spawn=args.spawn, channels=record.channels)
        rerun_log.log_model(stream, scene.model)
        rerun_log.log_record(stream, scene.model, record, axis=axis, exaggerate=args.exaggerate, extra=extra)
        rerun_log.log_trajectories(stream, paths, exaggerate=args.exaggerate)
        load = bulk_load(scene)
        if load is not None:
            rerun_log.log_load(stream, load, record, shift=_drive_shift(scene, record), model=scene.model,
                               trough=scene.machine["trough"])
        rerun_log.close(stream)
    except (RuntimeError, OSError) as exc:
        target = f"--save {args.save}" if args.save and not args.spawn else "--spawn"
        raise VibroError(f"{target}: rerun could not take the recording ({exc}); "
                         "the summary above and any --json/--csv output were written") from None


def _drive_shift(scene: Scene, record):
    """For a kinematic drive: t -> the trough's world displacement (its particles are simulated
    in the trough's frame; the recording shows them in the lab frame). None otherwise."""
    drive = scene.force(scene.machine["exciter"])
    if drive is None or not record.has(f"{drive.name}.displacement_normal_m"):
        return None
    from vibro.core.machine import bulk_load

    axes = bulk_load(scene).initial_frame[1]
    along, normal = record[f"{drive.name}.displacement_along_m"], record[f"{drive.name}.displacement_normal_m"]
    return lambda t: (np.interp(t, record.time, along) * axes[:, 0] + np.interp(t, record.time, normal) * axes[:, 2])


def _write_csv(path: str, record) -> None:
    import io

    header = ",".join(["time_s"] + record.channels)
    text = io.StringIO()
    np.savetxt(text, np.column_stack([record.time, record.values]), delimiter=",", header=header, comments="", fmt="%.9g")
    writer(path, "--csv")(text.getvalue())
