"""Command line: ``vibro run | picture | modes | sweep | calibrate | validate | info | frame``.

Units on the command line are the scene's SI units (``--set magnet.gap_m=0.003``);
``--duration`` is in seconds. Exit codes: 0 ok, 1 a validation row failed, 2 bad input (a
message naming the option or file, the value and what is accepted; never a traceback),
3 diverged or physically nonsense (a study: some of its runs failed), 130 interrupted (Ctrl-C;
what was simulated is summarized).

Each command is a module of ``vibro.ui.commands`` holding its sub-parser (``add_parser``) and
its ``cmd_...`` function; this module lists them and turns their errors into exit codes.
"""

from __future__ import annotations

import argparse
import sys

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import: pictures and videos render headless

from vibro.core import interruptible  # noqa: E402
from vibro.errors import DivergenceError, VibroError  # noqa: E402
from vibro.ui.commands import (cmd_calibrate, cmd_frame, cmd_info, cmd_modes, cmd_picture,  # noqa: E402
                               cmd_run, cmd_study, cmd_sweep, cmd_validate)
from vibro.ui.commands.shared import INTERRUPTED, version_line  # noqa: E402  (also vibro.ui.cli.version_line)

#: The commands, in the order ``vibro --help`` lists them.
COMMANDS = (cmd_run, cmd_picture, cmd_modes, cmd_sweep, cmd_study, cmd_validate, cmd_calibrate, cmd_info, cmd_frame)


def main(argv: list[str] | None = None) -> int:
    """The one place where errors become exit codes and messages."""
    parser = _parser()
    args = parser.parse_args(argv)   # bad options: argparse's usage message, exit code 2
    try:
        return args.command(args)
    except DivergenceError as exc:
        print(f"vibro: {exc}", file=sys.stderr)
        return 3
    except VibroError as exc:
        print(f"vibro: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vibro: interrupted", file=sys.stderr)
        interruptible.exit_if_busy(INTERRUPTED)   # a scene's compile still running: not through the shutdown
        return INTERRUPTED
    except MemoryError:
        print("vibro: out of memory; shorten --duration or lower the scene's size", file=sys.stderr)
        return 2
    except OSError as exc:   # a file that went away or filled the disk while running
        where = f" {exc.filename}" if exc.filename else ""
        print(f"vibro:{where} {exc.strerror or exc}", file=sys.stderr)
        return 2


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vibro", description="Simulate vibratory conveying machines (MuJoCo).")
    parser.add_argument("--version", action="version", version=version_line())
    sub = parser.add_subparsers(required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


if __name__ == "__main__":
    sys.exit(main())
