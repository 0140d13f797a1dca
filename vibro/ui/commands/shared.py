"""What the commands share: the scene arguments, the exit code of an interrupted command, the
version line, sizes in pixels and JSON output."""

from __future__ import annotations

import argparse
import json

import numpy as np

from vibro import __version__
from vibro.ui.checks import writer

INTERRUPTED = 130   # the shell's code for a process ended by Ctrl-C (128 + SIGINT)


def scene_args(parser: argparse.ArgumentParser, optional: bool = False) -> None:
    if optional:
        parser.add_argument("scene", nargs="?", help="MJCF scene file (not with --resume)")
    else:
        parser.add_argument("scene", help="MJCF scene file")
    parser.add_argument("--set", dest="assignments", action="append", default=[], metavar="NAME=VALUE",
                        help="override a scene parameter, e.g. magnet.voltage_v=200 (repeatable; see `vibro info`)")


def version_line() -> str:
    v = versions()
    return f"vibro {__version__} (mujoco {v['mujoco']}, numpy {v['numpy']}, python {v['python']})"


def versions() -> dict:
    from vibro.core.versions import versions

    return versions()


def size(text: str, flag: str) -> tuple[int, int]:
    from vibro.ui.render import parse_size

    return parse_size(text, flag)


def write_json(path: str, payload: dict, flag: str = "--json") -> None:
    writer(path, flag)(json.dumps(payload, indent=2, default=_jsonable) + "\n")


def _jsonable(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
