"""One point of a study, as a worker runs it: everything it needs comes as plain text and numbers
(the study file's text and folder, the point, the seed), so a worker on another machine rebuilds
the run from the study file (the scene's path must reach it, e.g. a shared file system)."""

from __future__ import annotations

import difflib
import json
import socket
import threading
import time
import warnings
from pathlib import Path

from vibro.errors import VibroError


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
    if record.meta.get("interrupted"):   # Ctrl-C: a run cut short is no result
        if threading.current_thread() is threading.main_thread():
            raise KeyboardInterrupt   # the study runs in this process: it stops
        raise VibroError(f"interrupted on the worker at {summary['duration_s']:g} s of {study.duration_s:g} s")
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


#: How long the short run that finds the summary's keys simulates [s] (the keys do not depend on
#: the length of the run; past switch_off_s, when the study's runs reach it, free_decay is one).
KEYS_RUN_S = 0.1
#: How many points the short run tries when one cannot run.
KEYS_RUN_TRIES = 3


def check_collect(study) -> None:
    """Refuse collected keys that a run of ``study`` has not got, before any run: the summary's
    keys come from which force models the scene has and how they are set, so a short run of the
    first point (KEYS_RUN_S) has the same keys as the study's runs; each collected key is looked up
    in it as a run's would be (``value_at``)."""
    from vibro.analysis.summary import value_at

    if not study.collect:
        return
    summary = _short_summary(study)
    missing = []
    for name in study.collect:
        try:
            value_at(summary, name)
        except KeyError:
            missing.append(name)
    if missing:
        known = summary_keys(summary)
        hints = []
        for name in missing:
            close = [k for k in known if k.endswith("." + name)] or difflib.get_close_matches(name, known, 3, 0.7)
            hints.append(f"{name!r}" + (f" (did you mean {' or '.join(close)}?)" if close else ""))
        raise VibroError(f"{study.path}: collect: the summary of {study.scene.name} has no {', '.join(hints)}; "
                         f"its keys: {', '.join(known)}")


def summary_keys(summary: dict, prefix: str = "") -> list[str]:
    """The dotted paths of a summary's values that collect can name (not the tables within)."""
    out = []
    for key, value in summary.items():
        if not isinstance(key, str) or "." in key:   # overrides' and exposure's names: not a path
            continue
        if isinstance(value, dict):
            out += summary_keys(value, f"{prefix}{key}.")
        else:
            out.append(prefix + key)
    return out


def _short_summary(study) -> dict:
    """The summary of a KEYS_RUN_S run of the study's first point that runs (at most KEYS_RUN_TRIES)."""
    import math

    from vibro.core.scene import load
    from vibro.experiments.run import simulate

    first = None
    for _, params, seed in study.tasks()[:KEYS_RUN_TRIES]:
        assignments = study.assignments(params, seed)
        try:
            scene = load(study.scene, assignments)
            exciter = scene.force(scene.machine["exciter"])
            off = exciter.p.get("switch_off_s", math.inf) if exciter is not None else math.inf
            reached = off < study.duration_s   # then the runs' summaries have free_decay: so must this one
            duration = min(study.duration_s, off + KEYS_RUN_S if reached else KEYS_RUN_S)
            with warnings.catch_warnings():   # a short run's empty slices are no news to the user
                warnings.simplefilter("ignore", RuntimeWarning)
                summary, record = simulate(scene, duration)
        except VibroError as exc:
            first = first or f"{' '.join(assignments)}: {exc}"
            continue
        if record.meta.get("interrupted"):
            raise KeyboardInterrupt
        return summary
    raise VibroError(f"{study.path}: collect: a short run of the study's first points, to find the summary's keys, "
                     f"fails: {first}")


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
