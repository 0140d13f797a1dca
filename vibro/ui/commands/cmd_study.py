"""``vibro study``: a parameter study (grid, points, seeds) on Dask, resumable."""

from __future__ import annotations

import sys

from vibro.ui.checks import positive_count
from vibro.ui.commands.shared import INTERRUPTED

#: The exit code of a study in which runs failed (a divergence, a refused time step, a lost worker).
RUNS_FAILED = 3
#: How many failed runs the message names.
SHOWN = 10


def add_parser(sub) -> None:
    study = sub.add_parser("study", help="a parameter study (grid, points, seeds) on Dask: resumable, on every core "
                                         "or a cluster")
    study.add_argument("study_file", metavar="STUDY.toml", help="the study file (see docs/user_guide.md, studies/)")
    study.add_argument("--out", required=True, metavar="DIR", help="folder of the results (results.parquet, "
                       "results.csv, summary.csv, plots/)")
    study.add_argument("--resume", action="store_true", help="run only the points DIR does not hold yet")
    study.add_argument("--cluster", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    study.add_argument("--workers", type=positive_count, help="local worker processes (default: one per core)")
    study.set_defaults(command=cmd_study)


def cmd_study(args) -> int:
    from vibro.experiments.study import runner, spec

    study = spec.read(args.study_file)
    runner.check_study(study)   # bad names, values and collected keys: refused before the first run
    tasks = study.tasks()
    where = args.cluster or f"{args.workers or 'one per core'} local worker(s)"
    print(f"{args.study_file}: {len(tasks)} runs ({len(tasks) // max(study.seeds, 1)} points x "
          f"{max(study.seeds, 1)} seed(s)) of {study.scene.name}, {study.duration_s:g} s each, on {where}",
          file=sys.stderr)
    try:
        store = runner.run(study, args.out, args.resume, args.cluster, args.workers, check=False)
    except runner.StudyInterrupted as stop:
        print(f"vibro: {stop}", file=sys.stderr)
        return INTERRUPTED
    failed = [r for r in store.rows.values() if r.get("error")]
    print(f"{args.out}: {len(store.rows)} runs in results.parquet / results.csv, summary.csv, plots/"
          + (f"; {len(failed)} failed (see the error column)" if failed else ""))
    if not failed:
        return 0
    print(f"vibro: {len(failed)} of {len(store.rows)} runs of {args.study_file} failed:", file=sys.stderr)
    for row in failed[:SHOWN]:
        point = ", ".join(f"{name}={row.get(name)!r}" for name in study.parameters if name in row)
        seed = f" seed {row['seed']}" if row.get("seed") is not None else ""
        print(f"  {point}{seed}: {str(row['error']).splitlines()[0]}", file=sys.stderr)
    if len(failed) > SHOWN:
        print(f"  ... and {len(failed) - SHOWN} more (the error column of results.csv)", file=sys.stderr)
    return RUNS_FAILED
