"""The distributed engine studies and sweeps run on: Dask distributed.

Without an address a ``LocalCluster`` of single-threaded worker processes, one per core (or
``workers``); for one worker no cluster: the tasks run one after the other in this process, so
Ctrl-C stops the running one at once. With ``cluster="tcp://host:8786"`` an
existing scheduler and its workers (started with ``dask scheduler`` / ``dask worker``, or on a
batch system with dask-jobqueue). Each task is a module-level function with plain arguments, so
workers rebuild everything from the installed vibro.
"""

from __future__ import annotations

import logging
import os
import uuid
from contextlib import contextmanager

from vibro.errors import VibroError


@contextmanager
def client(cluster: str | None = None, workers: int | None = None):
    """A dask.distributed Client, closed (and its local cluster stopped) on leaving; None for one
    local worker (``run`` then runs the tasks here)."""
    count = workers or os.cpu_count() or 1
    if not cluster and count == 1:
        yield None
        return
    from distributed import Client, LocalCluster

    for name in ("distributed", "distributed.worker", "distributed.scheduler", "distributed.nanny"):
        logging.getLogger(name).setLevel(logging.ERROR)
    if cluster:
        try:
            connection = Client(cluster, timeout=10)
        except (OSError, TimeoutError) as exc:
            raise VibroError(f"--cluster {cluster}: no scheduler answers there ({exc})") from None
        try:
            yield connection
        finally:
            connection.close()
        return
    with _deaf_to_ctrl_c(), _threads_each(count):
        local = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, dashboard_address=":0")
    connection = Client(local)
    try:
        yield connection
    finally:
        connection.close()
        local.close()


@contextmanager
def _environment(name: str, value: str):
    """``name`` set to ``value`` in this process's environment (so in the processes it starts),
    as it was on leaving."""
    before = os.environ.get(name)
    os.environ[name] = value
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = before


def _threads_each(workers: int):
    """Worker processes started in here share the cores: OMP_NUM_THREADS = cores / workers, which
    the particle engine's default thread count (load.threads = 0) keeps to."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return _environment("OMP_NUM_THREADS", str(max(1, cores // workers)))


@contextmanager
def _deaf_to_ctrl_c():
    """Worker processes started in here ignore SIGINT (a process keeps an ignored signal across
    exec, and Python then installs no KeyboardInterrupt handler): Ctrl-C reaches the whole process
    group, and only this process should answer it, cancelling the tasks, instead of every worker
    printing its traceback. Their logging is quiet too (DASK_LOGGING__DISTRIBUTED)."""
    import signal
    import threading

    main = threading.current_thread() is threading.main_thread()
    before = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        with _environment("DASK_LOGGING__DISTRIBUTED", "error"):
            yield
    finally:
        if main:
            signal.signal(signal.SIGINT, before)


def run(connection, calls: list[tuple[str, object, tuple]], on_done) -> None:
    """Submit ``calls`` (key, function, arguments) and hand each result to ``on_done(key, result,
    error)`` as it finishes (error: the exception of a task that raised or whose worker died).
    Ctrl-C cancels what is left and re-raises KeyboardInterrupt. ``connection`` None: the calls
    one after the other in this process."""
    if connection is None:
        for key, fn, args in calls:
            try:
                result, error = fn(*args), None
            except Exception as exc:
                result, error = None, exc
            on_done(key, result, error)
        return
    from distributed import as_completed

    batch = uuid.uuid4().hex[:8]   # task keys are the scheduler's, shared by every client of it
    futures = {connection.submit(fn, *args, key=f"vibro-{batch}-{key}", pure=False): key for key, fn, args in calls}
    try:
        with _ctrl_c_noted() as pressed:
            for future in as_completed(futures):
                key = futures[future]
                try:
                    result, error = future.result(), None
                except Exception as exc:   # the task raised, or its worker died (KilledWorker)
                    result, error = None, exc
                on_done(key, result, error)
                if pressed.is_set():   # a Ctrl-C whose KeyboardInterrupt Python dropped
                    raise KeyboardInterrupt
    except KeyboardInterrupt:
        connection.cancel(list(futures))
        raise


@contextmanager
def _ctrl_c_noted():
    """Ctrl-C noted in an event as well as raised: Python drops an exception raised inside a gc
    callback or a finalizer, and distributed has a gc callback, so a Ctrl-C that lands there
    would otherwise go unseen (and print "Exception ignored in ..." with its traceback; that
    report of a noted Ctrl-C is left out). Only where Python's own handler is on."""
    import signal
    import sys
    import threading

    pressed = threading.Event()
    ours = (threading.current_thread() is threading.main_thread()
            and signal.getsignal(signal.SIGINT) is signal.default_int_handler)

    def note(signum, frame):
        pressed.set()
        raise KeyboardInterrupt

    report = sys.unraisablehook

    def dropped(unraisable):
        if not (pressed.is_set() and issubclass(unraisable.exc_type, KeyboardInterrupt)):
            report(unraisable)

    before = signal.signal(signal.SIGINT, note) if ours else None
    sys.unraisablehook = dropped
    try:
        yield pressed
    finally:
        sys.unraisablehook = report
        if ours:
            signal.signal(signal.SIGINT, before)
