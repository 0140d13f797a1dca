"""One point of a study, as a worker runs it: everything it needs comes as plain text and numbers
(the study file's text and folder, the point, the seed), so a worker on another machine rebuilds
the run from the study file (the scene's path must reach it, e.g. a shared file system)."""

from __future__ import annotations

import json
import socket
import time
from pathlib import Path


def run_point(study_text: str, study_path: str, params: dict, seed: int | None, out_dir: str) -> dict:
    """The row of one run: the parameters, the collected summary keys, steady_state, the wall time,
    the host and worker, and ``error`` (None, or what stopped the run: a bad value, a divergence)."""
    from vibro.experiments.study.spec import parse

    study = parse(study_text, Path(study_path))
    row = {"key": study.key(params, seed), **params, "seed": seed, "steady_state": None, "error": None}
    for name in study.collect:
        row[name] = None
    start = time.perf_counter()
    try:
        summary = _simulate(study, params, seed, Path(out_dir), row["key"])
        row["steady_state"] = summary.get("steady_state")
        for name in study.collect:
            row[name] = _collected(summary, name)
        if summary.get("diverged"):
            row["error"] = f"diverged: {summary['diverged']}"
    except Exception as exc:   # a point that fails is recorded, the others go on
        row["error"] = f"{type(exc).__name__}: {exc}"
    row.update(wall_s=time.perf_counter() - start, host=socket.gethostname(), worker=_worker())
    return row


def _simulate(study, params: dict, seed: int | None, out_dir: Path, key: str) -> dict:
    from vibro.analysis import sanity
    from vibro.experiments.run import simulate
    from vibro.core.versions import versions
    from vibro.core.scene import load

    scene = load(study.scene, study.assignments(params, seed))
    sanity.check_timestep(scene)
    summary, record = simulate(scene, study.duration_s)
    problem = sanity.nonsense(scene, summary)
    if problem:
        summary["diverged"] = problem
    summary["versions"] = versions()
    if study.save_summary:
        folder = out_dir / "points"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{key}.json").write_text(json.dumps(summary, indent=1, default=_plain) + "\n")
    if study.save_rrd:
        from vibro.core import rerun_log

        folder = out_dir / "points"
        folder.mkdir(parents=True, exist_ok=True)
        stream = rerun_log.open_stream(save=str(folder / f"{key}.rrd"), channels=record.channels)
        rerun_log.log_model(stream, scene.model)
        rerun_log.log_record(stream, scene.model, record)
        rerun_log.close(stream)
    return summary


def _collected(summary: dict, name: str):
    """A collected key's value: None where the summary lacks it, JSON text for a list or table."""
    from vibro.analysis.summary import value_at

    try:
        value = value_at(summary, name)
    except KeyError:
        return None
    return value if isinstance(value, (int, float, bool, str)) or value is None else json.dumps(value, default=_plain)


def _plain(value):
    import numpy as np

    return value.tolist() if isinstance(value, np.ndarray) else float(value)


def _worker() -> str:
    try:
        from distributed import get_worker

        worker = get_worker()
        return str(worker.name if worker.name is not None else worker.address)
    except (ImportError, ValueError):
        return "in-process"
