"""Harmonic content of the trough's parasitic motion (seed 000 Part I §1.4.5, Fig. I.12-I.20).

The summary's transverse, vertical, torsion and yaw amplitudes are peak-to-peak over all
frequencies. Near the subharmonic (25 Hz) and superharmonic (100 Hz) modes the book tunes a
parasitic vibration to a frequency other than the 50 Hz operating one, so the part of the motion
at that frequency is what the tuning amplifies. This gives it, by a least-squares fit
(vibro.analysis.periodic.harmonic) of the recorded trough pose over the whole periods of f that fit in a
window (so that the other harmonics do not leak into it):

- ``transverse_<f>hz_double_amplitude_mm`` / ``vertical_<f>hz_double_amplitude_mm``: 2 |Y(f)|
  and 2 |Z(f)| of the trough's centre of mass (world y, z);
- ``torsion_<f>hz_amplitude_rad`` / ``yaw_<f>hz_amplitude_rad``: |Theta(f)| about world x (the
  trough's length) and z;
- ``force_<f>hz_n``: |F(f)| of the exciter's force (the half-wave magnet's pull has 50, 100,
  150 ... Hz and no 25 Hz).
"""

from __future__ import annotations

import numpy as np

from vibro.analysis import periodic
from vibro.errors import SceneError
from vibro.core.scene import Scene
from vibro.core.simulation import Record
from vibro.analysis.vibrators import rotation_about


def parasitic_harmonics(scene: Scene, rec: Record, window_s: list[float], frequencies_hz) -> dict:
    """The trough's parasitic motion and the exciter's force at each of ``frequencies_hz`` [Hz]
    over ``window_s`` [s] (see the module)."""
    body, exciter = scene.machine["trough"], scene.machine["exciter"]
    if not rec.has(f"{body}.quat_w"):
        raise SceneError(f"the trough body {body!r} has no recorded pose")
    seg = rec.steps(window_s)
    dt = float(scene.model.opt.timestep)
    if seg.stop - seg.start < 4:
        raise SceneError(f"window {window_s} s holds no samples")
    quat = np.column_stack([rec[f"{body}.quat_{c}"][seg] for c in "wxyz"])
    signals = {"transverse": rec[f"{body}.pos_y_m"][seg], "vertical": rec[f"{body}.pos_z_m"][seg],
               "torsion": rotation_about(quat, np.eye(3)[0]), "yaw": rotation_about(quat, np.eye(3)[2])}
    force = rec[f"{exciter}.force_n"][seg] if rec.has(f"{exciter}.force_n") else None
    out = {}
    for f in frequencies_hz:
        if f <= 0:
            raise SceneError(f"frequency must be positive, got {f} Hz")
        tag = f"{f:g}hz"
        n = int(round(int((seg.stop - seg.start) * dt * f + 1e-9) / f / dt))   # whole periods of f
        if n < 4:
            raise SceneError(f"window {window_s} s is shorter than one period of {f:g} Hz")
        amp = {name: abs(periodic.harmonic(x[:n], dt, f)) for name, x in signals.items()}
        out[f"transverse_{tag}_double_amplitude_mm"] = 2e3 * amp["transverse"]
        out[f"vertical_{tag}_double_amplitude_mm"] = 2e3 * amp["vertical"]
        out[f"torsion_{tag}_amplitude_rad"] = amp["torsion"]
        out[f"yaw_{tag}_amplitude_rad"] = amp["yaw"]
        if force is not None:
            out[f"force_{tag}_n"] = abs(periodic.harmonic(force[:n], dt, f))
    return out
