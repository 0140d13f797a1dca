"""``vibro calibrate``: scene parameters fitted to measured vibration (system identification)."""

from __future__ import annotations

import sys

import numpy as np

from vibro.ui.checks import number, output_file, positive, positive_count
from vibro.ui.commands.shared import scene_args, write_json


def add_parser(sub) -> None:
    calibrate = sub.add_parser("calibrate", help="fit scene parameters to measured vibration (system identification)")
    scene_args(calibrate)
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
        write_json(args.json, report)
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
