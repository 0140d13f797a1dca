"""The figures of docs/validation/, drawn from the benchmarks' results in bench/results
(nothing is simulated here). ``python bench/figures.py`` is the command; FIGURES maps each
figure's name (its PNG's file name) to the function that draws it."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

# the modules register their figures on import, in the order of the report
from . import machines, conveyor, bulk, hand_arm, plates, calibration  # noqa: F401,I001
from .core import DOCS_FIGURES, FIGURES, RESULTS, Context, ResultsError, save

__all__ = ["FIGURES", "ResultsError", "draw", "main"]


def draw(name: str, results: Path = RESULTS, ctx: Context | None = None):
    """(matplotlib Figure, the results files it read) of one registered figure."""
    ctx = ctx or Context(Path(results))
    return FIGURES[name].draw(ctx), ctx.sources


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="bench/figures.py", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DOCS_FIGURES), help="folder for the PNGs (default docs/figures)")
    parser.add_argument("--only", nargs="+", metavar="NAME", choices=sorted(FIGURES),
                        help="draw only these figures")
    parser.add_argument("--results", default=str(RESULTS), help="folder of the benchmarks' results")
    parser.add_argument("--list", action="store_true", help="list the figures and exit")
    args = parser.parse_args(argv)
    if args.list:
        for name, fig in FIGURES.items():
            print(f"{name}: {fig.caption}")
        return 0
    start = time.perf_counter()
    names = args.only or list(FIGURES)
    for name in names:
        ctx = Context(Path(args.results))
        try:
            fig, sources = draw(name, ctx=ctx)
        except ResultsError as err:
            print(f"bench/figures.py: figure {name}: {err}", file=sys.stderr)
            return 2
        except (TypeError, ValueError, LookupError) as err:     # a value of the wrong kind somewhere in the files read
            print(f"bench/figures.py: figure {name}: unexpected data in {', '.join(ctx.sources)}: "
                  f"{type(err).__name__}: {err}", file=sys.stderr)
            return 2
        path = save(fig, Path(args.out) / f"{name}.png", sources)
        print(f"{path} ({', '.join(sources)})")
    print(f"{len(names)} figures in {time.perf_counter() - start:.1f} s")
    return 0
