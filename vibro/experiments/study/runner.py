"""A study from start to end: the missing points as tasks on the engine, each row committed as it
finishes, the tables and plots at the end (and, if stopped, of what was done)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from vibro.errors import VibroError
from vibro.experiments.study import engine, plots
from vibro.experiments.study.spec import Study, check_parameters
from vibro.experiments.study.store import JOURNAL, Store
from vibro.experiments.study.task import check_collect, run_point


class StudyInterrupted(Exception):
    """Ctrl-C: the tasks left were cancelled; the finished runs are in the folder's tables."""

    def __init__(self, done: int, total: int, folder: Path):
        super().__init__(f"study interrupted: {done} of {total} runs done, kept in {folder / 'results.csv'} "
                         f"(and {JOURNAL}); --resume goes on")
        self.done, self.total = done, total


def run(study: Study, out: str | Path, resume: bool = False, cluster: str | None = None,
        workers: int | None = None, progress: bool = True, check: bool = True) -> Store:
    """Run the runs ``out`` lacks. ``check``: first refuse what check_study refuses (False: the
    caller has)."""
    folder = Path(out)
    if (folder / JOURNAL).exists() and not resume:
        raise VibroError(f"--out {folder}: holds a study already ({JOURNAL}); give --resume to complete it, or "
                         "another folder")
    if check:
        check_study(study)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "study.toml").write_text(study.text)
    tasks = study.tasks()
    store = Store(folder, study.parameters, study.collect)
    order = [key for key, _, _ in tasks]
    missing = [(key, params, seed) for key, params, seed in tasks if key not in store.rows]
    bar = _bar(len(tasks), len(tasks) - len(missing), progress)
    started = time.perf_counter()

    def done(key: str, row: dict | None, error: Exception | None) -> None:
        if row is None:   # the task itself was lost (a worker died): recorded, not retried
            params, seed = next((p, s) for k, p, s in missing if k == key)
            row = {"key": key, **params, "seed": seed, "error": f"{type(error).__name__}: {error}"}
        store.add(row)
        store.write_tables(order)
        if bar is not None:
            bar.update(1)
        elif progress:
            print(f"  {len(store.rows)}/{len(tasks)} {key}: {row.get('error') or 'ok'} "
                  f"({time.perf_counter() - started:.0f} s)", file=sys.stderr, flush=True)

    calls = [(key, run_point, (study.text, str(study.path.resolve()), params, seed, str(folder.resolve())))
             for key, params, seed in missing]
    try:
        if calls:
            with engine.client(cluster, workers) as connection:
                engine.run(connection, calls, done)
    except KeyboardInterrupt:
        raise StudyInterrupted(len(store.rows), len(tasks), folder) from None
    finally:
        if bar is not None:
            bar.close()
        store.write_tables(order)
        plots.draw(folder, study, store)
    return store


def check_study(study: Study) -> None:
    """Before the first run: names and values the scene refuses, collected keys no run has."""
    check_parameters(study)
    check_collect(study)


def _bar(total: int, done: int, progress: bool):
    if not progress or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="run", desc="study", smoothing=0.1)
