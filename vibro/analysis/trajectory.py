"""Shape of a body's steady trajectory in its vibration plane (seed 000 Part I §1.4.6, Fig. I.21).

The path is split into its harmonics of the exciting frequency f along the exciting force
(x') and across it in the vibration plane (y'): x'(t) = Re(X1 e^{i w t} + X2 e^{2 i w t}) + ...
The first harmonics trace an ellipse whose semi-axes are the singular values of
[[Re X1, Im X1], [Re Y1, Im Y1]]; ``ellipse_ratio`` is minor / major (0: a straight line).
``shape``, judged in the first-harmonic ellipse's own axes (major m, minor n) against its
major semi-axis: "eight-shaped" when the motion along n is mainly at 2 f and that second
harmonic exceeds 30 %; "biharmonic" when a second harmonic exceeds 30 % otherwise;
"rectilinear" when the ratio is below 0.05; else "elliptical".
"""

from __future__ import annotations

import math

import numpy as np

from vibro.core.harmonics import harmonic

LINE_RATIO = 0.05        # minor / major below which the path counts as a line [-]
SECOND_HARMONIC = 0.3    # second-harmonic share above which the path counts as biharmonic [-]


def planar_shape(pos: np.ndarray, force_axis: np.ndarray, dt: float, frequency_hz: float) -> dict:
    """Shape figures of the path ``pos`` (n, 3) [m] under a force along ``force_axis`` at f [Hz]."""
    rel = pos - pos.mean(axis=0)
    along_axis = np.asarray(force_axis, dtype=float) / np.linalg.norm(force_axis)
    rest = rel - np.outer(rel @ along_axis, along_axis)
    _, _, vt = np.linalg.svd(rest, full_matrices=False)
    across_axis = vt[0]
    x, y = rel @ along_axis, rel @ across_axis
    h = {name: (harmonic(s, dt, frequency_hz), harmonic(s, dt, 2.0 * frequency_hz)) for name, s in (("x", x), ("y", y))}
    first = np.array([[h["x"][0].real, h["x"][0].imag], [h["y"][0].real, h["y"][0].imag]])
    u, sv, _ = np.linalg.svd(first)
    ratio = float(sv[1] / sv[0]) if sv[0] > 0 else 0.0
    angle = math.degrees(math.atan2(u[1, 0], u[0, 0]))
    angle = (angle + 90.0) % 180.0 - 90.0
    amp = {name: (abs(v[0]), abs(v[1])) for name, v in h.items()}
    # in the first harmonic's own axes (major m, minor n): an eight moves along m at f and
    # along n mainly at 2 f
    major, minor = u[:, 0], np.array([-u[1, 0], u[0, 0]])
    first_n = abs(minor @ np.array([h["x"][0], h["y"][0]]))
    second_n = abs(minor @ np.array([h["x"][1], h["y"][1]]))
    second_m = abs(major @ np.array([h["x"][1], h["y"][1]]))
    eight = second_n > first_n and second_n > SECOND_HARMONIC * sv[0]
    second = max(second_m, second_n) / sv[0] if sv[0] > 0 else 0.0
    if eight:
        shape = "eight-shaped"
    elif second > SECOND_HARMONIC:
        shape = "biharmonic"
    elif ratio < LINE_RATIO:
        shape = "rectilinear"
    else:
        shape = "elliptical"
    return {"shape": shape, "ellipse_ratio": ratio, "major_axis_angle_deg": angle,
            "along_force_mm": [2e3 * amp["x"][0], 2e3 * amp["x"][1]],
            "across_force_mm": [2e3 * amp["y"][0], 2e3 * amp["y"][1]]}
