"""The versions a result was made with (every JSON summary, recording, picture and figure)."""

from __future__ import annotations

import platform

import mujoco
import numpy as np


def versions() -> dict:
    from vibro import __version__

    return {"vibro": __version__, "mujoco": mujoco.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "machine": platform.machine(), "system": platform.system()}
