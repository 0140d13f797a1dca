"""Choose MuJoCo's offscreen GL backend before ``import mujoco`` (which reads MUJOCO_GL once)."""

from __future__ import annotations

import os
import sys


def prefer_egl() -> None:
    """On Linux without a display and without MUJOCO_GL set, use EGL: pictures and videos then
    render headless (CI, servers). Commands that do not render are unaffected."""
    if sys.platform.startswith("linux") and "MUJOCO_GL" not in os.environ \
            and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ["MUJOCO_GL"] = "egl"
