"""Command line: ``vibro run | picture | modes | sweep | calibrate | validate | info | frame``.

Units on the command line are the scene's SI units (``--set magnet.gap_m=0.003``);
``--duration`` is in seconds. Exit codes: 0 ok, 1 a validation row failed, 2 bad input (a
message naming the option or file, the value and what is accepted; never a traceback),
3 diverged or physically nonsense, 130 interrupted (Ctrl-C; what was simulated is summarized).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import: pictures and videos render headless

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from vibro import __version__  # noqa: E402
from vibro.errors import DivergenceError, VibroError  # noqa: E402
from vibro.core.scene import Scene, load  # noqa: E402
from vibro.ui.checks import number, output_file, positive, positive_count, writer  # noqa: E402

INTERRUPTED = 130   # the shell's code for a process ended by Ctrl-C (128 + SIGINT)


def main(argv: list[str] | None = None) -> int:
    """The one place where errors become exit codes and messages."""
    parser = _parser()
    args = parser.parse_args(argv)   # bad options: argparse's usage message, exit code 2
    try:
        return args.command(args)
    except DivergenceError as exc:
        print(f"vibro: {exc}", file=sys.stderr)
        return 3
    except VibroError as exc:
        print(f"vibro: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vibro: interrupted", file=sys.stderr)
        return INTERRUPTED
    except MemoryError:
        print("vibro: out of memory; shorten --duration or lower the scene's size", file=sys.stderr)
        return 2
    except OSError as exc:   # a file that went away or filled the disk while running
        where = f" {exc.filename}" if exc.filename else ""
        print(f"vibro:{where} {exc.strerror or exc}", file=sys.stderr)
        return 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vibro", description="Simulate vibratory conveying machines (MuJoCo).")
    parser.add_argument("--version", action="version", version=version_line())
    sub = parser.add_subparsers(required=True, metavar="COMMAND")

    run = sub.add_parser("run", help="simulate a scene headless and summarise the steady state")
    _scene_args(run, optional=True)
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
    run.add_argument("--checkpoint-every", type=positive, default=60.0, metavar="S",
                     help="simulated time between checkpoints [s] (default 60; rounded up to whole 3D frames)")
    run.add_argument("--resume", metavar="PATH",
                     help="continue the run of a checkpoint (its scene, --set values and duration; bit for bit)")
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

    picture = sub.add_parser("picture", help="an offscreen picture of a scene: its settled state, the bed included")
    _scene_args(picture)
    picture.add_argument("--out", required=True, metavar="PATH.png", help="the picture (.png)")
    picture.add_argument("--size", default="1280x720", metavar="WxH", help="size in pixels (1280x720)")
    picture.add_argument("--camera", metavar="NAME", help="a <camera> of the scene (default: a free camera)")
    picture.add_argument("--at", type=number(0.0, exclusive=False), default=0.0, metavar="S",
                         help="simulate this long first [s] (default 0: the state the run starts from)")
    picture.set_defaults(command=cmd_picture)

    modes = sub.add_parser("modes", help="natural frequencies and mode shapes about the static equilibrium")
    _scene_args(modes)
    modes.add_argument("--json", metavar="PATH", help="write the modes as JSON")
    modes.set_defaults(command=cmd_modes)

    sweep = sub.add_parser("sweep", help="amplitude-frequency characteristic: sweep a parameter with continuation")
    _scene_args(sweep)
    sweep.add_argument("--param", required=True, metavar="NAME=START:STOP:STEP",
                       help="the swept parameter, e.g. magnet.frequency_hz=40:60:0.5 (scene units)")
    sweep.add_argument("--direction", choices=["up", "down", "both"], default="both")
    sweep.add_argument("--out", metavar="PATH.csv", help="one row per point")
    sweep.add_argument("--plot", metavar="PATH.png", help="the --quantity against the parameter (.png, .svg, .pdf)")
    sweep.add_argument("--quantity", default="double_amplitude_mm", choices=sorted(_sweep_quantities()),
                       help="what --plot shows (default double_amplitude_mm)")
    sweep.add_argument("--json", metavar="PATH", help="the rows as JSON")
    sweep.add_argument("--chunk", type=positive, default=0.5, help="simulated time per steadiness check [s]")
    sweep.add_argument("--max-point-time", type=positive, default=10.0, help="give a point up after this [s]")
    sweep.add_argument("--workers", type=positive_count, help="processes (default: one per core, at most one per curve)")
    sweep.add_argument("--cluster", metavar="ADDRESS", help="run the curves on an existing Dask scheduler, "
                       "e.g. tcp://host:8786")
    sweep.set_defaults(command=cmd_sweep)

    study = sub.add_parser("study", help="a parameter study (grid, points, seeds) on Dask: resumable, on every core "
                                         "or a cluster")
    study.add_argument("study_file", metavar="STUDY.toml", help="the study file (see docs/user_guide.md, studies/)")
    study.add_argument("--out", required=True, metavar="DIR", help="folder of the results (results.parquet, "
                       "results.csv, summary.csv, plots/)")
    study.add_argument("--resume", action="store_true", help="run only the points DIR does not hold yet")
    study.add_argument("--cluster", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    study.add_argument("--workers", type=positive_count, help="local worker processes (default: one per core)")
    study.set_defaults(command=cmd_study)

    validate = sub.add_parser("validate", help="run the validation cases: vibro beside analytic and seed references")
    validate.add_argument("--case", action="append",
                          help="only this case (repeatable); default: all but the slow ones (table2_sync_torque)")
    validate.add_argument("--json", metavar="PATH", help="write the rows as JSON")
    validate.set_defaults(command=cmd_validate)

    calibrate = sub.add_parser("calibrate", help="fit scene parameters to measured vibration (system identification)")
    _scene_args(calibrate)
    calibrate.add_argument("--data", required=True, metavar="MEASURED.csv",
                           help="a record (time_s + signal columns), a sweep (vibro sweep's CSV) or figures "
                                "(figure,value[,uncertainty])")
    calibrate.add_argument("--fit", action="append", default=[], metavar="NAME[=LO:HI]",
                           help="a --set name to fit within bounds (scene units); scale:NAME fits a factor on all "
                                "its numbers (scale:isolators.stiffness, scale:mjcf.tendon.spring?.stiffness)")
    calibrate.add_argument("--signal", action="append", default=[], metavar="COLUMN=CHANNEL",
                           help="a measured column and what the simulation gives for it: a record channel, "
                                "sensor.NAME[i], a sweep column, summary.KEY or decay.CHANNEL.FIELD")
    calibrate.add_argument("--duration", type=positive, help="simulated time of each run for figures [s] "
                           "(default: vibro.sim.duration_s; a record's runs last as long as the record)")
    calibrate.add_argument("--time-offset", type=number(), default=0.0, metavar="S",
                           help="measured time t is simulated time t + S [s] (default 0)")
    calibrate.add_argument("--max-simulations", type=positive_count, default=60,
                           help="most simulations the fit may run (60)")
    calibrate.add_argument("--chunk", type=positive, default=0.5, help="sweeps: simulated time per steadiness check [s]")
    calibrate.add_argument("--max-point-time", type=positive, default=10.0, help="sweeps: give a point up after this [s]")
    calibrate.add_argument("--json", metavar="PATH", help="the fit as JSON")
    calibrate.add_argument("--write", metavar="FITTED.xml", help="the scene with the fitted values in place")
    calibrate.add_argument("--plot", metavar="PATH.png", help="measured against simulated, before and after")
    calibrate.set_defaults(command=cmd_calibrate)

    info = sub.add_parser("info", help="bodies, elastic elements, force models and their parameters")
    _scene_args(info)
    info.add_argument("--json", metavar="PATH", help="write the inventory as JSON")
    info.set_defaults(command=cmd_info)

    frame = sub.add_parser("frame", help="torsional elastic frame: stiffness from geometry (seed 000 Part II)")
    frame.add_argument("--bar-length", type=positive, required=True, metavar="M", help="torsion bar length l [m]")
    frame.add_argument("--lever-arm", type=positive, required=True, metavar="M", help="lever arm r [m]")
    frame.add_argument("--bar-diameter", type=positive, required=True, metavar="M", help="round torsion bar diameter d [m]")
    frame.add_argument("--lever-width", type=positive, required=True, metavar="M", help="lever section width b [m]")
    frame.add_argument("--lever-height", type=positive, required=True, metavar="M",
                       help="lever section height h, in the force's direction [m]")
    frame.add_argument("--frames", type=positive_count, default=8, help="number of frames in parallel (8)")
    frame.add_argument("--reduced-mass", type=positive, metavar="KG", help="reduced mass m_b: gives the natural frequency")
    frame.add_argument("--frequency", type=positive, metavar="HZ",
                       help="required natural frequency: gives the bar diameter (needs --reduced-mass)")
    frame.add_argument("--json", metavar="PATH", help="write the figures as JSON")
    frame.set_defaults(command=cmd_frame)
    return parser


def _sweep_quantities():
    from vibro.experiments.sweep import PLOTTED

    return PLOTTED


def cmd_calibrate(args) -> int:
    from vibro.experiments.calibration import output
    from vibro.experiments.calibration.calibrate import calibrate
    from vibro.experiments.calibration.experiment import ALIGNMENT

    output_file(args.json, "--json")
    output_file(args.write, "--write", (".xml",))
    output_file(args.plot, "--plot", (".png", ".svg", ".pdf"))
    result, run = calibrate(args.scene, args.data, args.fit, args.signal, args.assignments, args.duration,
                            args.time_offset, args.chunk, args.max_point_time, args.max_simulations,
                            progress=lambda line: print(line, file=sys.stderr))
    data = run.measurement
    print(format_calibration(result))
    if args.json:
        from vibro.core.versions import versions

        report = result.as_dict()
        report.update(scene=str(args.scene), data=str(args.data), kind=data.kind, set=args.assignments,
                      signals={s.column: s.channel for s in run.signals}, time_offset_s=args.time_offset,
                      alignment=ALIGNMENT[data.kind], versions=versions())
        _write_json(args.json, report)
    if args.write:
        output.write_scene(args.write, args.scene, args.assignments, result, args.data)
    if args.plot:
        output.plot(args.plot, result, run, f"{args.scene} against {args.data}")
    return 0


def format_calibration(result) -> str:
    lines = [f"fitted in {result.runs} simulations ({result.wall_s:.1f} s): residual rms {result.residual_before:.4g} "
             f"-> {result.residual_after:.4g} (normalized)"]
    for p, value, std, (low, high) in zip(result.parameters, result.fitted, result.std, result.ci95):
        spread = f"+- {std:.3g}, 95 % {low:.6g} .. {high:.6g}" if np.isfinite(std) else "uncertainty not determined"
        change = f" ({value / p.nominal_value - 1.0:+.2%})" if p.nominal_value else ""
        lines.append(f"  {p.name}: {p.nominal_value:.6g} -> {value:.6g}{change}, {spread}")
    for column in result.signal_rms_before:
        lines.append(f"  {column}: rms misfit {result.signal_rms_before[column]:.4g} -> "
                     f"{result.signal_rms_after[column]:.4g}")
    if len(result.parameters) > 1:
        names = [p.name for p in result.parameters]
        lines.append("  correlation: " + "; ".join(
            f"{names[i]} / {names[j]} {result.correlation[i, j]:+.3f}"
            for i in range(len(names)) for j in range(i + 1, len(names))))
    lines += [f"  warning: {w}" for w in result.warnings]
    return "\n".join(lines)


def cmd_study(args) -> int:
    from vibro.experiments.study import runner, spec

    study = spec.read(args.study_file)
    tasks = study.tasks()
    where = args.cluster or f"{args.workers or 'one per core'} local worker(s)"
    print(f"{args.study_file}: {len(tasks)} runs ({len(tasks) // max(study.seeds, 1)} points x "
          f"{max(study.seeds, 1)} seed(s)) of {study.scene.name}, {study.duration_s:g} s each, on {where}",
          file=sys.stderr)
    try:
        store = runner.run(study, args.out, args.resume, args.cluster, args.workers)
    except runner.StudyInterrupted as stop:
        print(f"vibro: {stop}", file=sys.stderr)
        return INTERRUPTED
    failed = sum(1 for r in store.rows.values() if r.get("error"))
    print(f"{args.out}: {len(store.rows)} runs in results.parquet / results.csv, summary.csv, plots/"
          + (f"; {failed} failed (see the error column)" if failed else ""))
    return 0


def cmd_frame(args) -> int:
    from vibro.references import torsion_frame_design as tf

    output_file(args.json, "--json")
    try:
        frame = tf.round_bar(args.bar_length, args.lever_arm, args.bar_diameter, args.lever_width, args.lever_height)
    except ValueError as exc:
        raise VibroError(f"vibro frame: {exc}") from None
    k1, k2 = tf.moment_coefficients(frame)
    z = tf.z_coefficients(frame)
    out = {"stiffness_n_m": tf.stiffness(frame), "k1": k1, "k2": k2, "z1": z[0], "z2": z[1], "z3": z[2],
           "frames": args.frames}
    lines = [f"torsional frame: k_t = {out['stiffness_n_m']:.4g} N/m per frame (II.6), K1 = {k1:g}, K2 = {k2:.4f}, "
             f"z1 = {z[0]:.4f}, z2 = {z[1]:.4f}, z3 = {z[2]:.4f} (II.4, II.7)"]
    if args.reduced_mass:
        out["natural_frequency_hz"] = tf.natural_frequency_hz(frame, args.frames, args.reduced_mass)
        lines.append(f"  {args.frames} frames on {args.reduced_mass:g} kg: natural frequency "
                     f"{out['natural_frequency_hz']:.4g} Hz")
        if args.frequency:
            designed = tf.bar_diameter_for(frame, args.frames, args.reduced_mass, args.frequency)
            out["bar_diameter_for_frequency_m"] = (designed.bar_torsion_m4 * 32.0 / math.pi) ** 0.25
            lines.append(f"  for {args.frequency:g} Hz: bar diameter {out['bar_diameter_for_frequency_m'] * 1e3:.2f} mm "
                         f"(II.17, round bar)")
    elif args.frequency:
        raise VibroError("vibro frame: --frequency needs --reduced-mass")
    print("\n".join(lines))
    if args.json:
        _write_json(args.json, out)
    return 0


def _scene_args(parser: argparse.ArgumentParser, optional: bool = False) -> None:
    if optional:
        parser.add_argument("scene", nargs="?", help="MJCF scene file (not with --resume)")
    else:
        parser.add_argument("scene", help="MJCF scene file")
    parser.add_argument("--set", dest="assignments", action="append", default=[], metavar="NAME=VALUE",
                        help="override a scene parameter, e.g. magnet.voltage_v=200 (repeatable; see `vibro info`)")


def cmd_run(args) -> int:
    from vibro.core import checkpoint
    from vibro.core.simulation import Simulation, checkpoint_interval
    from vibro.analysis import sanity
    from vibro.core.machine import exciter_axis
    from vibro.analysis.summary import summarize
    from vibro.core.versions import versions

    output_file(args.save, "--save", (".rrd",))
    output_file(args.json, "--json")
    output_file(args.csv, "--csv")
    output_file(args.checkpoint, "--checkpoint")
    if args.video:
        from vibro.ui import video

        output_file(args.video, "--video", video.SUFFIXES)
        size = _size(args.video_size, "--video-size")
    payload = None
    if args.resume:
        if args.scene or args.assignments:
            raise VibroError(f"--resume {args.resume}: continues the checkpoint's own scene and --set values; "
                             "give neither")
        payload = checkpoint.read(args.resume)
        args.scene, args.assignments = payload["scene"], payload["assignments"]
    elif not args.scene:
        raise VibroError("vibro run: give a scene file (or --resume PATH)")
    scene = load(args.scene, args.assignments)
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
    sim = Simulation(scene)
    axis = exciter_axis(scene, sim.model, sim.data)   # at rest, as the uninterrupted run takes it
    history, remaining = None, duration
    if payload:
        checkpoint.restore(sim, payload, args.resume)
        history = payload["record"]
        remaining = duration - history.total_steps * dt
        if round(remaining / dt) < 1:
            raise VibroError(f"--resume {args.resume}: its run has simulated {history.total_steps * dt:g} s of "
                             f"{duration:g} s already; give a longer --duration")
    save, steps = None, 0
    if args.checkpoint:
        steps = checkpoint_interval(sim, args.checkpoint_every)
        save = lambda so_far: checkpoint.save(args.checkpoint, sim, so_far, args.assignments, duration)  # noqa: E731
    recorder = _video_recorder(args, scene, sim, size, remaining) if args.video else None
    try:
        record = sim.run(remaining, progress=True, checkpoint=save, checkpoint_steps=steps, history=history,
                         watch=(recorder.steps_per_frame, recorder) if recorder else None)
    finally:
        if recorder is not None:
            recorder.close()
    if recorder is not None:
        print(f"vibro: {args.video}: {recorder.written} frames at {args.video_fps:g} fps, "
              f"{recorder.speed:.4g} simulated s per video s", file=sys.stderr)
    summary = summarize(scene, record, axis)
    summary["interrupted"] = record.meta.get("interrupted", False)
    if history is not None:
        summary["resumed_from_s"] = history.total_steps * dt
    problem = sanity.nonsense(scene, summary)
    if problem:
        summary["diverged"] = problem
    if args.measure and not problem:
        summary.update(_measure(args, summary))
    summary["versions"] = versions()
    if args.json:
        _write_json(args.json, summary)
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


def version_line() -> str:
    from vibro.core.versions import versions

    v = versions()
    return f"vibro {__version__} (mujoco {v['mujoco']}, numpy {v['numpy']}, python {v['python']})"


def _size(text: str, flag: str) -> tuple[int, int]:
    from vibro.ui.render import parse_size

    return parse_size(text, flag)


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


def cmd_picture(args) -> int:
    from vibro.core.simulation import Simulation
    from vibro.ui.render import View, save_png

    output_file(args.out, "--out", (".png",))
    size = _size(args.size, "--size")
    scene = load(args.scene, args.assignments)
    view = View(scene.model, *size, camera=args.camera, trough=scene.machine["trough"], source=str(scene.path))
    sim = Simulation(scene, frame_rate_hz=0)
    if args.at > 0:
        sim.run(args.at)
        mujoco.mj_forward(sim.model, sim.data)
    save_png(args.out, view.frame(sim.data), {"Software": version_line(), "Source": str(scene.path)}, "--out")
    view.close()
    print(f"{args.out}: {scene.path} at {sim.data.time:.4g} s, {size[0]}x{size[1]}")
    return 0


def _measure(args, summary: dict) -> dict:
    """The --measure figures, at the rotor speed the run reached."""
    from vibro.references import blekhman
    from vibro.experiments import sync_torque
    from vibro.core.scene import load

    if "rotor_speed_hz" not in summary or len(summary["rotor_speed_hz"]) < 2:
        raise VibroError(f"--measure {args.measure[0]}: {args.scene} has no pair of induction-motor vibrators")
    speed = float(abs(summary["rotor_speed_hz"][0]))
    out = sync_torque.synchronizing_torque(args.scene, args.assignments, speed)
    theory = blekhman.vibrational_torque(load(args.scene, args.assignments), speed)
    out["first_approximation_nm"] = theory["synchronizing_torque_nm"]
    if "sync-loss" in args.measure:
        limit = out["synchronizing_torque_nm"]
        out["mismatch_limit_nm"] = sync_torque.mismatch_limit(args.scene, args.assignments, 0.5 * limit, 1.1 * limit)
    return out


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


def cmd_modes(args) -> int:
    from vibro.core.modes import modes_table, natural_modes

    output_file(args.json, "--json")
    scene = load(args.scene, args.assignments)
    axis = _axis_at_rest(scene)
    passive = tuple(f for f in scene.forces if getattr(f, "PASSIVE", False))
    modes, found = natural_modes(spec=scene.spec, axis_names={"exciter axis": axis} if axis is not None else None,
                                 passive=passive)
    if not found:
        print("vibro: no static equilibrium found; linearised about qpos0", file=sys.stderr)
    table = modes_table(modes)
    if args.json:
        _write_json(args.json, {"scene": str(scene.path), "equilibrium_found": found, "modes": table})
    print(f"{len(modes)} modes of {scene.path} (actuators off, contacts off, bulk material excluded):")
    for i, mode in enumerate(modes, 1):
        print(f"  {i:2d}. {mode.describe()}")
    return 0


def cmd_sweep(args) -> int:
    from vibro.experiments import sweep

    output_file(args.out, "--out", (".csv",))
    output_file(args.plot, "--plot", (".png", ".svg", ".pdf"))
    output_file(args.json, "--json")
    load(args.scene, args.assignments)  # bad scene or --set: fail before starting workers
    curve_list = sweep.curves(args.scene, args.assignments, args.param, args.direction,
                              chunk_s=args.chunk, max_s=args.max_point_time)
    name = f"{curve_list[0].instance}.{curve_list[0].field}"
    print(f"sweeping {name} over {len(curve_list[0].values)} points, {len(curve_list)} curve(s)", file=sys.stderr)
    interrupted, failure = False, None
    try:
        rows = sweep.sweep(curve_list, args.workers, progress=sys.stderr.isatty(), cluster=args.cluster)
    except sweep.SweepInterrupted as stop:   # keep the points that had finished
        rows, interrupted, failure = stop.rows, True, stop.error
    if args.out:
        sweep.write_csv(args.out, rows, name)
    if args.json:
        _write_json(args.json, {"scene": args.scene, "parameter": name, "rows": rows, "interrupted": interrupted,
                                "error": str(failure) if failure else None, "versions": _versions()})
    if args.plot and rows:
        sweep.plot(args.plot, rows, name, args.quantity)
    for row in rows:
        amplitude = row["double_amplitude_mm"]
        print(f"{row['direction']:>4} {name}={row['value']:<8g} double amplitude "
              f"{'n/a' if amplitude is None else format(amplitude, '.4g')} mm, ratio {row['frequency_ratio'] or 0:.3f}, "
              f"impacts {row['impacts']}, {'steady' if row['steady_state'] else 'NOT steady'}")
    if interrupted:
        written = ", ".join(f"{flag} {path}" for flag, path in (("--out", args.out), ("--json", args.json)) if path)
        kept = f"; they are in {written}" if written else ""
        if failure is not None:   # the point's own error (exit 2 or 3), after the finished points were written
            failure.args = (f"{failure} (the sweep stopped after {len(rows)} points{kept})",)
            raise failure
        print(f"vibro: sweep interrupted after {len(rows)} points{kept}", file=sys.stderr)
        return INTERRUPTED
    return 0


def cmd_validate(args) -> int:
    from vibro.validation import CASES, SLOW_CASES, markdown

    output_file(args.json, "--json")
    known = {**CASES, **SLOW_CASES}
    names = args.case or list(CASES)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise VibroError(f"--case {unknown[0]}: no such case; cases: {', '.join(known)}")
    rows = [r for name in names for r in known[name]()]
    if args.json:
        _write_json(args.json, {"rows": rows, "versions": _versions()})
    print(markdown(rows))
    failed = [r for r in rows if not r["ok"]]
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


def _versions() -> dict:
    from vibro.core.versions import versions

    return versions()


def cmd_info(args) -> int:
    from vibro.ui.info import describe, format_text

    output_file(args.json, "--json")
    info = describe(load(args.scene, args.assignments))
    if args.json:
        _write_json(args.json, info)
    print(format_text(info))
    return 0


def _axis_at_rest(scene: Scene) -> np.ndarray | None:
    from vibro.core.machine import exciter_axis

    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    for force in scene.forces:
        force.bind(scene.model, data)
    return exciter_axis(scene, scene.model, data)


def format_summary(s: dict) -> str:
    """A short human summary of a run."""
    def fmt(key, unit="", spec=".4g"):
        value = s.get(key)
        return "n/a" if value is None else f"{value:{spec}}{unit}"

    lines = [f"{s['scene']}: {fmt('duration_s', ' s', '.3g')} simulated in {fmt('wall_time_s', ' s', '.2f')}"
             + (" (interrupted)" if s.get("interrupted") else "")]
    if "double_amplitude_mm" in s:
        state = f"steady from {s['steady_from_s']:.2f} s" if s["steady_state"] else "NOT steady (amplitude still changing)"
        lines += [
            f"  supply {fmt('supply_frequency_hz', ' Hz')}, response {fmt('dominant_frequency_hz', ' Hz')} "
            f"(ratio {fmt('frequency_ratio', '', '.3f')}), {state}",
            f"  double amplitude {fmt('double_amplitude_mm', ' mm')} relative, trough {fmt('trough_double_amplitude_mm', ' mm')}"
            f" along exciter axis, throw number {fmt('throw_number', '', '.3f')}, phase lag {fmt('phase_deg', ' deg', '.1f')}",
            f"  current {fmt('current_rms_a', ' A')} rms / {fmt('current_peak_a', ' A')} peak, force {fmt('force_min_n', '')} to {fmt('force_peak_n', ' N')}",
            f"  gap min {fmt('gap_min_mm', ' mm')}, impacts {s.get('impacts', 0)}, "
            f"power {fmt('electrical_power_w', ' W')} in, energy balance error {fmt('energy_balance_error', '', '.2e')}",
        ]
    if s.get("free_decay"):
        decay = s["free_decay"]
        lines.append(f"  after switch-off at {s['switch_off_s']:g} s: free decay at {decay['frequency_hz']:.4g} Hz, "
                     f"logarithmic decrement {decay['logarithmic_decrement']:.4f}, zeta {decay['damping_ratio']:.4f}, "
                     f"psi {decay['psi']:.4f} ({decay['cycles']} cycles)")
    if "rotor_speed_hz" in s:
        speeds = ", ".join(f"{v:.3f}" for v in s["rotor_speed_hz"])
        state = f"steady from {s['steady_from_s']:.2f} s" if s["steady_state"] else "NOT steady"
        sync = "in synchronism" if s.get("synchronized") else "NOT synchronized"
        lines += [
            f"  rotors {speeds} Hz, {sync}, phase difference {fmt('phase_difference_deg', ' deg', '.1f')} "
            f"(spread {fmt('phase_difference_spread_deg', ' deg', '.2f')}), {state}",
            f"  work direction {fmt('work_direction_double_amplitude_mm', ' mm')} double amplitude at "
            f"{fmt('work_direction_angle_deg', ' deg', '.1f')}, transverse {fmt('transverse_double_amplitude_mm', ' mm')}, "
            f"rocking {fmt('rocking_amplitude_rad', ' rad', '.2e')}",
        ]
    if "load" in s:
        lines += _format_load(s["load"])
    for name, part in s.items():
        if isinstance(part, dict) and "edge_total_amplitude_mm" in part:
            lines.append(f"  {name}: rotation {part['rotation_amplitude_rad']:.3g} rad at {part['plate_frequency_hz']:.4g} Hz "
                         f"tuning; upstream edge {part['edge_total_amplitude_mm']:.4g} mm normal amplitude against the "
                         f"frame's {part['frame_normal_amplitude_mm']:.4g} mm (phase {part['edge_phase_to_frame_deg']:.0f} deg)")
    if "rms" in s:
        lines += _format_exposure(s)
    if "synchronizing_torque_nm" in s:
        lines.append(f"  synchronizing torque {fmt('synchronizing_torque_nm', ' N m')} at {fmt('speed_hz', ' Hz')} "
                     f"(first approximation {fmt('first_approximation_nm', ' N m')})"
                     + (f"; synchronism lost for a mismatch between {s['mismatch_limit_nm']['holds_nm']:.3f} and "
                        f"{s['mismatch_limit_nm']['loses_nm']:.3f} N m" if "mismatch_limit_nm" in s else ""))
    return "\n".join(lines)


def _format_exposure(s: dict) -> list[str]:
    """Hand-arm figures: RMS along each arm, weighted handle acceleration, A(8)."""
    lines = [f"  from {s['evaluated_from_s']:.2f} s; RMS acceleration x / y / z [m/s^2], handle -> shoulder:"]
    for point, values in s["rms"].items():
        acc = values["acceleration_m_s2"]
        lines.append(f"    {point:14s} " + " / ".join(f"{acc[a]:.3g}" if a in acc else "-" for a in "xyz"))
    for hand, weighted in s["weighted_acceleration_m_s2"].items():
        lines.append(f"  {hand} hand: a_hw {' / '.join(f'{weighted[a]:.3g}' for a in 'xyz')} m/s^2, "
                     f"a_hv {s['vibration_total_value_m_s2'][hand]:.3g} m/s^2, "
                     f"A(8) {s['a8_m_s2'][hand]:.3g} m/s^2 for {s['exposure_hours']:g} h")
    verdict = s["exposure_assessment"]
    lines.append(f"  {verdict['hand']} hand {verdict['verdict']}; action value reached after "
                 f"{verdict['hours_to_action_value']:.2g} h, limit value after {verdict['hours_to_limit_value']:.2g} h a day")
    return lines


def _format_load(load: dict) -> list[str]:
    """Lines of the bulk-load part of the summary."""
    if "error" in load:
        return [f"  load: {load['error']}"]

    def fmt(key, unit="", spec=".4g"):
        value = load.get(key)
        return "n/a" if value is None else f"{value:{spec}}{unit}"

    window = load.get("transport_window_s", [0.0, 0.0])
    lines = [
        f"  load {load.get('load_count')} {load.get('load_shape')} particles, {fmt('load_mass_kg', ' kg')}, "
        f"feed {load.get('load_feed')}, bed height {fmt('bed_height_mm', ' mm', '.3g')}",
        f"  transport velocity {fmt('transport_velocity_mm_s', ' mm/s')} mean, {fmt('transport_velocity_median_mm_s', ' mm/s')}"
        f" median (block spread {fmt('transport_velocity_block_spread_mm_s', ' mm/s', '.2g')}) over "
        f"{window[0]:.2f}-{window[1]:.2f} s; mass flow {fmt('mass_flow_kg_h', ' kg/h')}",
        f"  throw number {fmt('throw_number', '', '.3f')}, airborne {fmt('airborne_fraction', '', '.2f')}, "
        f"normal force on the bottom {fmt('normal_force_n', ' N')} (load weight x cos(tilt) {fmt('load_weight_normal_n', ' N')})",
    ]
    profile = load.get("velocity_profile")
    if profile:
        lines.append("  profile over bed height: " + ", ".join(
            f"{layer['height_mm']:.1f} mm: {layer['velocity_mm_s']:.3g} mm/s" for layer in profile
            if layer["velocity_mm_s"] is not None))
    return lines


def _write_json(path: str, payload: dict, flag: str = "--json") -> None:
    writer(path, flag)(json.dumps(payload, indent=2, default=_jsonable) + "\n")


def _jsonable(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _write_csv(path: str, record) -> None:
    import io

    header = ",".join(["time_s"] + record.channels)
    text = io.StringIO()
    np.savetxt(text, np.column_stack([record.time, record.values]), delimiter=",", header=header, comments="", fmt="%.9g")
    writer(path, "--csv")(text.getvalue())


if __name__ == "__main__":
    sys.exit(main())
