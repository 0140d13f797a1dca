"""``vibro study``: a parameter study (grid, points, seeds) on Dask, resumable."""

from __future__ import annotations

import sys

from vibro.ui.checks import positive_count
from vibro.ui.commands.shared import INTERRUPTED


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
