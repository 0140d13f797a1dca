"""Command-line values checked before anything runs: numbers in their range, output files
that can be written. Each failure is a ``VibroError`` (exit code 2) naming the option, the value
and what is accepted."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from vibro.errors import VibroError


def number(minimum: float | None = None, exclusive: bool = True, integer: bool = False, unit: str = ""):
    """An argparse ``type``: a finite number (an integer when ``integer``) above ``minimum``."""
    def parse(text: str):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite")
        if integer and not value.is_integer():
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number")
        if minimum is not None and (value <= minimum if exclusive else value < minimum):
            op = ">" if exclusive else ">="
            raise argparse.ArgumentTypeError(f"{text!r} must be {op} {minimum:g}{' ' + unit if unit else ''}")
        return int(value) if integer else value
    parse.__name__ = "whole number" if integer else "number"   # argparse names the type in its message
    return parse


positive = number(0.0)
positive_count = number(0.0, integer=True)


def output_file(path: str | None, flag: str, suffixes: tuple[str, ...] = ()) -> None:
    """Refuse, before a run, an output that cannot be written: a directory, a folder that cannot
    be made, a file or folder without write permission, a wrong suffix."""
    if not path:
        return
    target = Path(path)
    if suffixes and target.suffix.lower() not in suffixes:
        raise VibroError(f"{flag} {path}: expected a {' or '.join(suffixes)} file name")
    if target.is_dir():
        raise VibroError(f"{flag} {path}: is a directory; give a file name")
    folder = target.parent
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise VibroError(f"{flag} {path}: {existing} is not a directory")
    if not os.access(existing, os.W_OK | os.X_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise VibroError(f"{flag} {path}: no permission to write there")


def writer(path: str, flag: str):
    """A function that writes text to ``path``; an OSError becomes a VibroError naming the flag."""
    def write(text: str) -> None:
        try:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            Path(path).write_text(text)
        except OSError as exc:
            raise VibroError(f"{flag} {path}: cannot be written ({exc.strerror or exc})") from None
    return write
