"""The simulated experiment of a calibration: the scene with candidate values, run as the
measurement was taken, and its signals at the measured points.

``--signal COLUMN=CHANNEL`` maps a measured column to what the simulation gives:

- a record's column to a record channel (``trough.pos_z_m``, ``magnet.gap_m``; see a run's
  ``--csv``) or a MuJoCo sensor (``sensor.NAME``, ``sensor.NAME[i]`` for one component). The
  simulated signal is linearly interpolated at the measured sample times (the simulation's
  step is finer than any measured sampling); measured time t is simulated time t + offset.
  Acceleration sensors are read after each step's positions and velocities: one step late.
- a sweep's column to the same column of the simulated sweep (``double_amplitude_mm``, ...),
  each point from the previous one's steady state, in the measured order of each direction.
- a figure to ``summary.KEY`` (a dotted path in the run's summary) or
  ``decay.CHANNEL.FIELD``: the free decay of a channel or sensor over the run (seed 000 eq.
  II.23, seed 001 eq. 35; FIELD frequency_hz, logarithmic_decrement or damping_ratio).

Residuals are divided by the measured column's standard deviation (records, sweeps) or by the
figure's uncertainty (or its magnitude, without one), so that signals of different units
combine; the fit's confidence intervals use the residuals' own spread.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from vibro.analysis import periodic
from vibro.core.machine import exciter_axis
from vibro.analysis.summary import summarize, value_at
from vibro.experiments.calibration.measured import Measurement, check_signal
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.errors import VibroError

DECAY_FIELDS = ("frequency_hz", "logarithmic_decrement", "damping_ratio")
#: how the simulation meets each kind of measurement (written into the JSON report)
ALIGNMENT = {
    "record": "simulated signals linearly interpolated at the measured sample times; measured t = simulated t "
              "+ time offset",
    "sweep": "one simulated point per measured point, each direction in the measured order, with continuation",
    "figures": "one simulated run; each figure from its summary key or from the free decay of its channel",
}
_SENSOR = re.compile(r"^sensor\.([^\[\]]+)(?:\[(\d+)\])?$")


@dataclass
class Signal:
    column: str
    channel: str
    measured: np.ndarray
    scale: float


def parse_signals(texts: list[str], measurement: Measurement) -> list[Signal]:
    if not texts:
        raise VibroError("vibro calibrate: give at least one --signal COLUMN=CHANNEL")
    out = []
    for text in texts:
        column, sep, channel = text.partition("=")
        if not sep or not column.strip() or not channel.strip():
            raise VibroError(f"--signal {text}: expected COLUMN=CHANNEL, e.g. z_m=trough.pos_z_m")
        column, channel = column.strip(), channel.strip()
        measured = check_signal(measurement, column)
        if measurement.kind == "figures":
            if not (channel.startswith("summary.") or channel.startswith("decay.")):
                raise VibroError(f"--signal {text}: a measured figure maps to summary.KEY or "
                                 f"decay.CHANNEL.FIELD ({', '.join(DECAY_FIELDS)})")
            scale = measurement.uncertainty.get(column, abs(float(measured[0])) or 1.0)
        else:
            scale = float(np.std(measured))
        out.append(Signal(column, channel, measured, scale))
    return out


class Experiment:
    """Runs the scene with the fixed --set values plus a candidate's, as the measurement was
    taken. duration_s: the run's length for figures (a record's is its last sample + offset)."""

    def __init__(self, scene: str | Path, fixed: list[str], measurement: Measurement, signals: list[Signal],
                 duration_s: float | None = None, offset_s: float = 0.0, chunk_s: float = 0.5, max_s: float = 10.0):
        self.scene, self.fixed, self.measurement, self.signals = str(scene), list(fixed), measurement, signals
        self.offset_s, self.chunk_s, self.max_s = offset_s, chunk_s, max_s
        if measurement.kind == "record":
            self.duration_s = float(measurement.time[-1]) + offset_s
            if float(measurement.time[0]) + offset_s < 0:
                raise VibroError(f"--time-offset {offset_s:g}: puts the first sample at "
                                 f"{measurement.time[0] + offset_s:g} s, before the simulation starts")
        else:
            self.duration_s = duration_s
        self.runs = 0
        self.check()

    def check(self) -> None:
        """The channels exist in the scene (a short load, before any fit)."""
        scene = load(self.scene, self.fixed)
        if self.measurement.kind == "sweep":
            from vibro.experiments.sweep import COLUMNS

            for s in self.signals:
                if s.channel not in COLUMNS:
                    raise VibroError(f"--signal {s.column}={s.channel}: a sweep gives {', '.join(COLUMNS[2:])}")
            return
        names, _ = Simulation(scene, frame_rate_hz=0).channels()
        for s in self.signals:
            channel = s.channel
            if channel.startswith("summary."):
                continue
            if channel.startswith("decay."):
                channel, _, field = channel[len("decay."):].rpartition(".")
                if field not in DECAY_FIELDS:
                    raise VibroError(f"--signal {s.column}={s.channel}: FIELD must be one of {', '.join(DECAY_FIELDS)}")
            if _SENSOR.match(channel):
                _sensor_slice(scene.model, channel, f"--signal {s.column}={s.channel}")
            elif channel not in names:
                raise VibroError(f"--signal {s.column}={s.channel}: {self.scene} has no channel {channel!r}; "
                                 f"channels: {', '.join(names)}, or sensor.NAME")

    def simulate(self, assignments: list[str]) -> dict[str, np.ndarray]:
        """column -> simulated values at the measured points."""
        self.runs += 1
        if self.measurement.kind == "sweep":
            return self._sweep(assignments)
        scene = load(self.scene, self.fixed + assignments)
        sim = Simulation(scene, frame_rate_hz=0)
        axis = exciter_axis(scene, sim.model, sim.data)
        sensors = _SensorLog(scene.model, [_channel_of(s.channel) for s in self.signals])
        duration = self.duration_s or scene.sim["duration_s"]
        if self.measurement.kind == "record":
            duration += sim.dt   # the record's steps start at t = 0: one more covers its last sample
        record = sim.run(duration, watch=(1, sensors) if sensors.wanted else None)
        times = record.time
        summary = summarize(scene, record, axis) if any(s.channel.startswith("summary.") for s in self.signals) else {}
        out = {}
        for s in self.signals:
            channel = _channel_of(s.channel)
            values = sensors.values(channel) if _SENSOR.match(channel or "") else (
                record[channel] if channel else None)
            if self.measurement.kind == "record":
                out[s.column] = np.interp(self.measurement.time + self.offset_s, times, values)
            elif s.channel.startswith("summary."):
                out[s.column] = np.array([_figure(summary, s.channel[len("summary."):], s.column)])
            else:
                field = s.channel.rpartition(".")[2]
                decay = periodic.free_decay(values, sim.dt, cycles=10)
                if decay is None:
                    raise VibroError(f"--signal {s.column}={s.channel}: the simulated {channel} shows no decaying "
                                     "oscillation (fewer than two peaks); check the excitation (sim.initial_*)")
                out[s.column] = np.array([decay[field]])
        return out

    def _sweep(self, assignments: list[str]) -> dict[str, np.ndarray]:
        from vibro.experiments.sweep import Curve, run_curve

        m = self.measurement
        instance, _, field = m.swept.partition(".")
        values = m.columns[m.swept]
        simulated = {s.column: np.full(len(values), np.nan) for s in self.signals}
        for direction in ("up", "down"):
            rows = np.flatnonzero(m.columns["direction"] == direction)
            if not rows.size:
                continue
            curve = Curve(self.scene, tuple(self.fixed + assignments), instance, field,
                          tuple(float(v) for v in values[rows]), direction, self.chunk_s, self.max_s)
            for row, point in zip(rows, run_curve(curve)):
                for s in self.signals:
                    simulated[s.column][row] = np.nan if point.get(s.channel) is None else float(point[s.channel])
        return simulated

    def residual(self, simulated: dict[str, np.ndarray]) -> np.ndarray:
        parts = []
        for s in self.signals:
            difference = (simulated[s.column] - s.measured) / s.scale
            parts.append(np.nan_to_num(difference, nan=10.0))   # a point with no response: far off
        return np.concatenate(parts)


def _channel_of(channel: str) -> str | None:
    """The record channel or sensor a signal reads (None for a summary figure)."""
    if channel.startswith("summary."):
        return None
    if channel.startswith("decay."):
        return channel[len("decay."):].rpartition(".")[0]
    return channel


def _figure(summary: dict, path: str, column: str) -> float:
    try:
        value = value_at(summary, path)
    except KeyError as missing:
        raise VibroError(f"--signal {column}=summary.{path}: the run's summary has no {missing.args[0]!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise VibroError(f"--signal {column}=summary.{path}: {value!r} is not a number")
    return float(value)


def _sensor_slice(model: mujoco.MjModel, channel: str, where: str) -> slice:
    name, index = _SENSOR.match(channel).groups()
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
    if sid < 0:
        names = [model.sensor(i).name for i in range(model.nsensor)]
        raise VibroError(f"{where}: no <sensor> named {name!r}; sensors: {', '.join(names) or 'none'}")
    adr, dim = int(model.sensor_adr[sid]), int(model.sensor_dim[sid])
    if index is None:
        if dim != 1:
            raise VibroError(f"{where}: sensor {name!r} has {dim} components; pick one, sensor.{name}[0..{dim - 1}]")
        return slice(adr, adr + 1)
    if int(index) >= dim:
        raise VibroError(f"{where}: sensor {name!r} has components 0..{dim - 1}")
    return slice(adr + int(index), adr + int(index) + 1)


class _SensorLog:
    """Every step's value of the sensors the signals read (a Simulation.run watch)."""

    def __init__(self, model: mujoco.MjModel, channels: list[str | None]):
        self.wanted = {c: _sensor_slice(model, c, c) for c in channels if c and _SENSOR.match(c)}
        self.rows: list[np.ndarray] = []
        self._index = np.concatenate([np.arange(s.start, s.stop) for s in self.wanted.values()]) \
            if self.wanted else np.empty(0, int)

    def __call__(self, data: mujoco.MjData) -> None:
        self.rows.append(data.sensordata[self._index])

    def values(self, channel: str) -> np.ndarray:
        column = list(self.wanted).index(channel)
        return np.array([row[column] for row in self.rows])
