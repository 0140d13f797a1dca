"""The figures of docs/validation/, drawn from the cases' results in bench/results (nothing is
simulated here). ``python -m bench run figures`` draws them (bench/figlib/figures.py); FIGURES maps
each figure's name (its PNG's file name) to the function that draws it and the results it reads."""

from __future__ import annotations

from pathlib import Path

# the modules register their figures on import, in the order of the report
from . import machines, conveyor, bulk, hand_arm, plates, calibration  # noqa: F401,I001
from .core import FIGURES, RESULTS, Context, ResultsError

__all__ = ["FIGURES", "ResultsError", "draw"]


def draw(name: str, results: Path = RESULTS, ctx: Context | None = None):
    """(matplotlib Figure, the results files it read) of one registered figure."""
    ctx = ctx or Context(Path(results))
    return FIGURES[name].draw(ctx), ctx.sources
