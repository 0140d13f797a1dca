"""The JSON a benchmark writes: its figures with the machine, the versions and the wall time."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path


def write(path: str | Path, figures: dict, started: float) -> dict:
    """Write ``figures`` to ``path`` with the machine, mujoco/numpy versions and the wall time
    since ``started`` (a time.perf_counter() value); returns what was written."""
    import mujoco
    import numpy as np

    result = {"machine": {"platform": platform.platform(), "processor": platform.processor(),
                          "python": platform.python_version()},
              "versions": {"mujoco": mujoco.__version__, "numpy": np.__version__},
              **figures, "wall_s": time.perf_counter() - started}
    Path(path).write_text(json.dumps(result, indent=1))
    print(f"wrote {path} ({result['wall_s']:.0f} s)")
    return result
