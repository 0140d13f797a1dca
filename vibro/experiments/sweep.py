"""Amplitude-frequency characteristics: sweeps of one parameter with continuation.

Each point of an up or down sweep starts from the previous point's state (mechanics, and the
force models' own state such as the flux, with the supply phase kept continuous), seed 000
Part II section 14 (eq. II.103-II.104 and the "correction" there): without it the two stable
branches of a nonlinear system are not found. A point runs in chunks until two consecutive
chunks agree (steady state, detected), or gives up at ``max_s``. Curves (directions, other
settings) are independent runs and go to the study engine (Dask), one worker process per core.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vibro.core import mjcf_values, params
from vibro.errors import VibroError
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.core.machine import exciter_axis
from vibro.analysis.summary import summarize

COLUMNS = ("direction", "value", "double_amplitude_mm", "dominant_frequency_hz", "frequency_ratio", "phase_deg",
           "current_rms_a", "force_peak_n", "force_min_n", "impacts", "steady_state", "point_time_s",
           "transverse_double_amplitude_mm", "vertical_double_amplitude_mm", "rocking_amplitude_rad",
           "torsion_amplitude_rad", "yaw_amplitude_rad")


@dataclass(frozen=True)
class Curve:
    """One sweep: the scene, its --set assignments, the swept parameter and its values in order."""

    scene: str
    assignments: tuple[str, ...]
    instance: str
    field: str
    values: tuple[float, ...]
    direction: str
    chunk_s: float = 0.5
    max_s: float = 10.0
    tol: float = 0.01


def parse_range(text: str) -> tuple[str, str, np.ndarray]:
    """``"magnet.frequency_hz=40:60:0.5"`` -> ("magnet", "frequency_hz", [40, 40.5, ..., 60])."""
    try:
        instance, field, spec = params.parse_assignment(text)
    except VibroError:
        raise VibroError(f"--param {text}: expected NAME=START:STOP:STEP with NAME like magnet.frequency_hz") from None
    return instance, field, params.number_range(spec, f"--param {text}", "NAME=START:STOP:STEP")


def curves(scene: str, assignments: list[str], text: str, direction: str, **options) -> list[Curve]:
    """The up and/or down curves of ``--param`` ``text``, its name and every value checked first."""
    instance, field, values = parse_range(text)
    check_param(scene, assignments, instance, field, values)
    directions = ("up", "down") if direction == "both" else (direction,)
    return [Curve(scene, tuple(assignments), instance, field,
                  tuple(values if d == "up" else values[::-1]), d, **options) for d in directions]


def check_param(scene: str, assignments: list[str], instance: str, field: str, values) -> None:
    """Refuse, before any run, a swept name the scene lacks or a value out of its declared range,
    as ``--set`` refuses them (``vibro.core.scene.apply_overrides``), naming the known names."""
    from vibro.core.scene import BUILTIN, apply_overrides, declared, read_spec

    if instance in BUILTIN:
        raise VibroError(f"--param {instance}.{field}: {instance}.* is set once per run (--set); a sweep varies a "
                         f"force model's parameter or an MJCF number ({mjcf_values.NAMESPACE}.<element>.<name>.<attribute>)")
    path = Path(scene)
    spec = read_spec(path)
    classes = declared(spec, path)
    apply_overrides(spec, path, classes, list(assignments))
    apply_overrides(spec, path, classes, [f"{instance}.{field}={float(v)!r}" for v in values], "--param")


def run_curve(curve: Curve, progress: bool = False) -> list[dict]:
    """All points of one curve, each from the previous point's state."""
    return list(points(curve, progress))


def points(curve: Curve, progress: bool = False):
    """The points of one curve, each as it ends, each from the previous point's state."""
    mjcf = curve.instance == mjcf_values.NAMESPACE
    first = [f"{curve.instance}.{curve.field}={curve.values[0]}"] if mjcf else []
    scene = load(curve.scene, list(curve.assignments) + first)
    force = scene.force(curve.instance)
    param = next((p for p in (type(force).PARAMS if force is not None else ()) if p.name == curve.field), None)
    if not mjcf and (force is None or param is None):
        raise VibroError(f"--param {curve.instance}.{curve.field}: {curve.scene} has no such force-model parameter")
    sim = Simulation(scene, frame_rate_hz=0)
    axis = exciter_axis(scene, sim.model, sim.data)
    rows = []
    for value in curve.values:
        where = f"--param {curve.instance}.{curve.field}"
        if mjcf:      # an MJCF number: written into the compiled model, the state kept
            mjcf_values.set_in_model(sim.model, curve.field, value, where)
        else:
            new = dict(force.p)
            new[curve.field] = param.check(value, where)
            force.retune(sim.model, sim.data, new)
        rows.append(_point(scene, sim, axis, curve, value))
        if progress:
            print(f"  {curve.direction} {curve.instance}.{curve.field}={value:g}: "
                  f"{rows[-1]['double_amplitude_mm']} mm", file=sys.stderr, flush=True)
        yield rows[-1]


def _point(scene, sim: Simulation, axis, curve: Curve, value: float) -> dict:
    """Run chunks until two consecutive ones give the same double amplitude (within tol)."""
    before = dict(scene.force(scene.machine["exciter"]).summary())
    previous, elapsed = None, 0.0
    while True:
        record = sim.run(curve.chunk_s)
        if record.meta["interrupted"]:   # Ctrl-C inside the step loop: the sweep stops, not just the chunk
            raise KeyboardInterrupt
        summary = summarize(scene, record, axis)
        elapsed += curve.chunk_s
        amplitude = summary.get("double_amplitude_mm")
        settled = (previous is not None and amplitude is not None and summary.get("steady_state")
                   and abs(amplitude - previous) <= curve.tol * max(abs(previous), 1e-12))
        if settled or elapsed >= curve.max_s:
            break
        previous = amplitude
    after = scene.force(scene.machine["exciter"]).summary()
    row = {key: summary.get(key) for key in COLUMNS}
    row.update(direction=curve.direction, value=float(value), steady_state=bool(settled), point_time_s=elapsed,
               impacts=int(after.get("impacts", 0) - before.get("impacts", 0)))
    return row


class SweepInterrupted(Exception):
    """Ctrl-C during a sweep, or a point that failed (``error``, e.g. a DivergenceError);
    ``rows`` are the points that had finished."""

    def __init__(self, rows: list[dict], error: Exception | None = None):
        super().__init__(f"sweep {'stopped by ' + str(error) if error else 'interrupted'} after {len(rows)} points")
        self.rows = rows
        self.error = error


def _journaled_curve(curve: Curve, progress: bool, journal: str) -> list[dict]:
    """run_curve, each finished point also appended to ``journal`` (JSON lines) as it ends."""
    import json

    rows = []
    with open(journal, "a") as out:
        for row in points(curve, progress):
            rows.append(row)
            out.write(json.dumps(row) + "\n")
            out.flush()
    return rows


def sweep(curve_list: list[Curve], workers: int | None = None, progress: bool = False,
          cluster: str | None = None) -> list[dict]:
    """Run the curves: one in this process; several as tasks on the study engine (Dask: a local
    cluster of one process per curve up to the cores, or the scheduler at ``cluster``).

    Each finished point is journaled as it ends; Ctrl-C stops the curves at once and raises
    SweepInterrupted with the points that had finished (on a remote cluster: the finished curves')."""
    import json
    import tempfile

    from vibro.experiments.study import engine

    workers = min(len(curve_list), workers or os.cpu_count() or 1)
    with tempfile.TemporaryDirectory(prefix="vibro-sweep-") as folder:
        journals = [os.path.join(folder, f"curve{i}.jsonl") for i in range(len(curve_list))]
        results: dict[int, list[dict]] = {}
        try:
            if workers <= 1 and not cluster:
                return [row for curve, journal in zip(curve_list, journals)
                        for row in _journaled_curve(curve, progress, journal)]

            def done(key: str, rows, error) -> None:
                if error is not None:
                    raise error if isinstance(error, VibroError) else VibroError(f"sweep curve {key}: {error}")
                results[int(key)] = rows

            with engine.client(cluster, workers) as connection:
                engine.run(connection, [(str(i), _journaled_curve, (c, progress, j))
                                        for i, (c, j) in enumerate(zip(curve_list, journals))], done)
            return [row for i in range(len(curve_list)) for row in results[i]]
        except (KeyboardInterrupt, VibroError) as stop:
            rows = []
            for i, journal in enumerate(journals):
                if os.path.exists(journal):
                    with open(journal) as lines:
                        rows += [json.loads(line) for line in lines if line.endswith("\n")]
                else:
                    rows += results.get(i, [])
            raise SweepInterrupted(rows, stop if isinstance(stop, VibroError) else None) from None


def write_csv(path: str, rows: list[dict], param_name: str) -> None:
    header = ["direction", param_name] + [c for c in COLUMNS if c not in ("direction", "value")]
    with open(path, "w") as out:
        out.write(",".join(header) + "\n")
        for row in rows:
            cells = [row["direction"], row["value"]] + [row.get(c) for c in header[2:]]
            out.write(",".join("" if v is None else str(v) for v in cells) + "\n")


# the columns a plot can show, with their axis labels
PLOTTED = {"double_amplitude_mm": "double amplitude along the exciter axis [mm]",
           "dominant_frequency_hz": "dominant frequency [Hz]", "frequency_ratio": "response / supply frequency [-]",
           "phase_deg": "phase lag [deg]", "current_rms_a": "coil current, rms [A]", "force_peak_n": "peak force [N]",
           "transverse_double_amplitude_mm": "trough's transverse double amplitude [mm]",
           "vertical_double_amplitude_mm": "trough's vertical double amplitude [mm]",
           "rocking_amplitude_rad": "trough's rocking amplitude [rad]",
           "torsion_amplitude_rad": "trough's torsion amplitude [rad]", "yaw_amplitude_rad": "trough's yaw amplitude [rad]"}


def plot(path: str, rows: list[dict], param_name: str, quantity: str = "double_amplitude_mm") -> None:
    """``quantity`` against the swept parameter, one line per direction (PNG, SVG or PDF by the
    file's suffix); plain tick labels (no offset notation)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 4))
    for direction, marker in (("up", "^-"), ("down", "v--")):
        points = [r for r in rows if r["direction"] == direction]
        if points:
            axes.plot([r["value"] for r in points], [r[quantity] for r in points], marker,
                      label=f"sweep {direction}", markersize=4)
    axes.set_xlabel(param_name)
    axes.set_ylabel(PLOTTED[quantity])
    axes.ticklabel_format(axis="both", style="plain", useOffset=False)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120, metadata=figure_metadata(path))
    plt.close(figure)


def figure_metadata(path: str) -> dict:
    """The versions that made a figure, in the key its format keeps them under."""
    from vibro.core.versions import versions

    v = versions()
    made = f"vibro {v['vibro']}, mujoco {v['mujoco']}"
    return {"Creator": made} if str(path).lower().endswith((".pdf", ".svg")) else {"Software": made}
