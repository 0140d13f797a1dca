"""Every figure of docs/validation/ from the cases' results in bench/results, without
simulating anything.

    python -m bench run figures [--out docs/figures] [--only NAME ...] [--results bench/results] [--list]
    python -m bench run figures --check      # the house style of each figure (bench/figlib/check.py), nothing written

A missing or malformed results file stops it with exit code 2 and a message naming the file and
the key. The figures themselves are in bench/figlib (one function each, registered by name).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import matplotlib.pyplot as plt

from bench.figlib import FIGURES, ResultsError, check, draw
from bench.figlib.core import DOCS_FIGURES, RESULTS, Context, save
from bench import suite

__all__ = ["FIGURES", "ResultsError", "draw", "main"]
PROG = "python -m bench run figures"


@suite.case(pictures=("docs/figures/*.png",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DOCS_FIGURES), help="folder for the PNGs (default docs/figures)")
    parser.add_argument("--only", nargs="+", metavar="NAME", choices=sorted(FIGURES),
                        help="draw only these figures")
    parser.add_argument("--results", default=str(RESULTS), help="folder of the cases' results")
    parser.add_argument("--list", action="store_true", help="list the figures and exit")
    parser.add_argument("--check", action="store_true", help="check each figure's house style instead of saving it "
                        "(exit code 1 naming what breaks it)")
    args = parser.parse_args(argv)
    if args.list:
        for name, fig in FIGURES.items():
            print(f"{name}: {fig.caption} (reads {', '.join(fig.reads)})")
        return 0
    start = time.perf_counter()
    names = args.only or list(FIGURES)
    found: list[str] = []
    for name in names:
        ctx = Context(Path(args.results))
        try:
            fig, sources = draw(name, ctx=ctx)
        except ResultsError as err:
            print(f"{PROG}: figure {name}: {err}", file=sys.stderr)
            return 2
        except (TypeError, ValueError, LookupError) as err:     # a value of the wrong kind somewhere in the files read
            print(f"{PROG}: figure {name}: unexpected data in {', '.join(ctx.sources)}: "
                  f"{type(err).__name__}: {err}", file=sys.stderr)
            return 2
        if args.check:
            found += check.problems(name, fig, sources, FIGURES[name].reads)
            plt.close(fig)
            continue
        path = save(fig, Path(args.out) / f"{name}.png", sources, ctx.digests)
        print(f"{path} ({', '.join(sources)})")
    if args.check:
        return _report(found, len(names))
    print(f"{len(names)} figures in {time.perf_counter() - start:.1f} s")
    return 0


def _report(found: list[str], count: int) -> int:
    """The house-style check's verdict: what breaks it (exit code 1) or how many figures keep it."""
    if plt.rcParams["axes.formatter.useoffset"]:
        found.append("the style leaves offset notation on (axes.formatter.useoffset)")
    found += [f"the checks miss {rule}" for rule in check.missed_by_the_checks()]
    for line in found:
        print(f"{PROG} --check: {line}", file=sys.stderr)
    if not found:
        print(f"{count} figures keep the house style (units, no offsets, legends with sources and vibro, "
              "the files they declare)")
    return 1 if found else 0
