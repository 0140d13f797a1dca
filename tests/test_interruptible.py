"""Ctrl-C during a long C call (vibro.core.interruptible): a large scene's compile and MjSpec.to_xml
release the GIL, so the main thread answers KeyboardInterrupt while they run in a worker."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time

import pytest

from vibro.core import interruptible


def test_the_result_and_the_exception_of_the_call_come_back():
    assert interruptible.call(sum, [1, 2, 3]) == 6
    with pytest.raises(ZeroDivisionError):
        interruptible.call(lambda: 1 / 0)


def test_ctrl_c_is_answered_while_the_call_still_runs():
    # time.sleep releases the GIL as the compile does; Ctrl-C 0.2 s into a 3 s call is raised in
    # the main thread within WAIT_S, not when the call returns
    timer = threading.Timer(0.2, signal.raise_signal, (signal.SIGINT,))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        interruptible.call(time.sleep, 3.0)
    assert time.perf_counter() - start < 1.0


def test_a_command_interrupted_during_the_call_exits_130_at_once():
    # the process ends with the interrupt's code while the call still runs (not through the
    # interpreter's shutdown, which would free what the call works on); the call is C code that
    # releases the GIL for 10-15 s (PBKDF2, as MuJoCo's compile), not a sleep a signal cuts short
    script = ("import hashlib, signal, threading, time, sys\n"
              "from vibro.core import interruptible\n"
              "threading.Timer(0.3, signal.raise_signal, (signal.SIGINT,)).start()\n"
              "try:\n    interruptible.call(hashlib.pbkdf2_hmac, 'sha256', b'x', b'y', 40_000_000)\n"
              "except KeyboardInterrupt:\n    print('interrupted', flush=True)\n    interruptible.exit_if_busy(130)\n"
              "sys.exit(1)\n")
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=30)
    assert done.returncode == 130 and done.stdout.strip() == "interrupted", done.stderr
    assert time.perf_counter() - start < 8.0     # the imports, then well under the call's 10-15 s
