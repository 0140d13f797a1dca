"""Long C calls that Ctrl-C can stop: Python raises KeyboardInterrupt in the main thread only
between Python calls, so a scene's compile or ``MjSpec.to_xml`` of a bed of thousands of bodies
(seconds, growing with the square of the count) would hold it until it returns. Both release
the GIL; run in a worker thread, the main thread waits in short joins and answers Ctrl-C at
once. The worker goes on until its call returns (it holds what it works on); a command that
ends on Ctrl-C meanwhile ends with :func:`exit_if_busy`, not through the interpreter's shutdown,
which would free the scene under the running call."""

from __future__ import annotations

import os
import sys
import threading

WAIT_S = 0.05   # the main thread's wait: how soon Ctrl-C is answered
_running: set[threading.Event] = set()   # each running call's "finished" (Thread.is_alive is not
                                        # to be trusted after a join that Ctrl-C interrupted)


def call(function, *args):
    """``function(*args)``, in a worker thread when called from the main thread; its result or
    its exception."""
    if threading.current_thread() is not threading.main_thread():
        return function(*args)
    outcome: dict = {}
    finished = threading.Event()

    def work():
        try:
            outcome["value"] = function(*args)
        except BaseException as exc:   # handed to the caller as it is
            outcome["error"] = exc
        finally:
            finished.set()

    _running.add(finished)
    threading.Thread(target=work, name="vibro-long-call", daemon=True).start()
    while not finished.wait(WAIT_S):
        pass
    _running.discard(finished)
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def exit_if_busy(code: int) -> None:
    """End the process now with ``code`` where a long call still runs (after Ctrl-C): its output
    flushed, without the interpreter's shutdown."""
    if any(not finished.is_set() for finished in _running):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
