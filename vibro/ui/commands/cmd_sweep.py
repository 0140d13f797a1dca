"""``vibro sweep``: the amplitude-frequency characteristic, a parameter swept with continuation."""

from __future__ import annotations

import sys

from vibro.core.scene import load
from vibro.ui.checks import output_file, positive, positive_count
from vibro.ui.commands.shared import INTERRUPTED, scene_args, versions, write_json


def add_parser(sub) -> None:
    sweep = sub.add_parser("sweep", help="amplitude-frequency characteristic: sweep a parameter with continuation")
    scene_args(sweep)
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


def _sweep_quantities():
    from vibro.experiments.sweep import PLOTTED

    return PLOTTED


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
        write_json(args.json, {"scene": args.scene, "parameter": name, "rows": rows, "interrupted": interrupted,
                               "error": str(failure) if failure else None, "versions": versions()})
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
