"""Every figure of docs/validation/ from the benchmarks' results in bench/results, without
simulating anything.

    python bench/figures.py [--out docs/figures] [--only NAME ...] [--results bench/results] [--list]

A missing or malformed results file stops it with exit code 2 and a message naming the file and
the key. The figures themselves are in bench/figlib (one function each, registered by name).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from figlib import FIGURES, ResultsError, draw, main  # noqa: E402

__all__ = ["FIGURES", "ResultsError", "draw", "main"]

if __name__ == "__main__":
    sys.exit(main())
