"""Every figure of docs/validation/ from the cases' results in bench/results, without
simulating anything.

    python -m bench run figures [--out docs/figures] [--only NAME ...] [--results bench/results] [--list]

A missing or malformed results file stops it with exit code 2 and a message naming the file and
the key. The figures themselves are in bench/figlib (one function each, registered by name).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from bench.figlib import FIGURES, ResultsError, draw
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
    args = parser.parse_args(argv)
    if args.list:
        for name, fig in FIGURES.items():
            print(f"{name}: {fig.caption} (reads {', '.join(fig.reads)})")
        return 0
    start = time.perf_counter()
    names = args.only or list(FIGURES)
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
        path = save(fig, Path(args.out) / f"{name}.png", sources)
        print(f"{path} ({', '.join(sources)})")
    print(f"{len(names)} figures in {time.perf_counter() - start:.1f} s")
    return 0
