"""Measured data for a calibration, read from CSV and checked.

Three kinds, told apart by their columns:

- a **record**: a time column (``time_s``, ``time`` or ``t``, seconds) and signal columns, e.g.
  an accelerometer or displacement record of a free decay;
- a **sweep**: ``vibro sweep``'s CSV (``direction``, the swept parameter, the summary columns),
  a measured amplitude-frequency curve;
- **figures**: ``figure``, ``value`` and optionally ``uncertainty`` columns, single numbers
  such as a measured natural frequency and logarithmic decrement.

Every failure is a VibroError (exit code 2) naming the file, the column and the value.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vibro.errors import VibroError

TIME_COLUMNS = ("time_s", "time", "t")
MIN_SAMPLES = 10


@dataclass
class Measurement:
    """kind: "record", "sweep" or "figures". columns: name -> values (floats; the sweep's
    ``direction`` as text). For a sweep, ``swept`` is the swept parameter's column."""

    path: Path
    kind: str
    columns: dict[str, np.ndarray]
    swept: str | None = None
    uncertainty: dict[str, float] = field(default_factory=dict)

    @property
    def time(self) -> np.ndarray:
        return self.columns[self.time_column]

    @property
    def time_column(self) -> str:
        return next(c for c in TIME_COLUMNS if c in self.columns)

    def column(self, name: str) -> np.ndarray:
        if name not in self.columns:
            known = ", ".join(c for c in self.columns if c != "direction")
            raise VibroError(f"{self.path}: no column {name!r}; columns: {known}")
        return self.columns[name]


def read(path: str | Path) -> Measurement:
    """The measurement in ``path``, its kind found from its header."""
    path = Path(path)
    if not path.is_file():
        raise VibroError(f"--data {path}: no such file")
    try:
        with open(path, newline="") as handle:
            rows = [row for row in csv.reader(handle) if row and not row[0].lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise VibroError(f"--data {path}: cannot be read ({exc})") from None
    if len(rows) < 2:
        raise VibroError(f"--data {path}: needs a header line and at least one row of values")
    header = [h.strip() for h in rows[0]]
    body = rows[1:]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise VibroError(f"--data {path}: line {number} has {len(row)} values, the header {len(header)}")
    raw = {name: [row[i].strip() for row in body] for i, name in enumerate(header)}
    if "figure" in raw and "value" in raw:
        return _figures(path, raw)
    if "direction" in raw:   # a sweep's CSV also holds words (steady_state) and empty cells: kept as text
        columns = {name: _lenient(values) for name, values in raw.items()}
        swept = next((h for h in header if h != "direction"), None)
        if swept is None or not set(columns["direction"]) <= {"up", "down"}:
            raise VibroError(f"--data {path}: a sweep needs columns direction (up or down) and the swept "
                             "parameter, as `vibro sweep --out` writes them")
        if columns[swept].dtype.kind != "f" or not np.isfinite(columns[swept]).all():
            raise VibroError(f"--data {path}: column {swept!r} (the swept parameter) must be numbers throughout")
        return Measurement(path, "sweep", columns, swept=swept)
    columns = {name: _numbers(path, name, values) for name, values in raw.items()}
    if not any(c in columns for c in TIME_COLUMNS):
        raise VibroError(f"--data {path}: no time column ({' or '.join(TIME_COLUMNS)}), no sweep columns "
                         "(direction, ...) and no figure,value columns: which kind of measurement is it?")
    measurement = Measurement(path, "record", columns)
    t = measurement.time
    if len(t) < MIN_SAMPLES:
        raise VibroError(f"--data {path}: {len(t)} samples; a record needs at least {MIN_SAMPLES}")
    if np.any(np.diff(t) <= 0):
        bad = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 3
        raise VibroError(f"--data {path}: column {measurement.time_column!r} does not increase at line {bad}")
    return measurement


def _numbers(path: Path, name: str, values: list[str]) -> np.ndarray:
    out = np.empty(len(values))
    for i, value in enumerate(values):
        try:
            out[i] = float(value)
        except ValueError:
            raise VibroError(f"--data {path}: column {name!r}, line {i + 2}: {value!r} is not a number") from None
        if not math.isfinite(out[i]):
            raise VibroError(f"--data {path}: column {name!r}, line {i + 2}: {value!r} is not finite (NaN or inf)")
    return out


def _lenient(values: list[str]) -> np.ndarray:
    """Numbers (an empty cell is NaN) where every cell is one, else the words as they are."""
    try:
        return np.array([float(v) if v else math.nan for v in values])
    except ValueError:
        return np.array(values)


def _figures(path: Path, raw: dict) -> Measurement:
    names = raw["figure"]
    if len(set(names)) != len(names):
        raise VibroError(f"--data {path}: a figure is named twice in column 'figure'")
    values = _numbers(path, "value", raw["value"])
    columns = {name: np.array([value]) for name, value in zip(names, values)}
    uncertainty = {}
    if "uncertainty" in raw:
        for name, sigma in zip(names, _numbers(path, "uncertainty", raw["uncertainty"])):
            if not sigma > 0:
                raise VibroError(f"--data {path}: figure {name!r}: uncertainty {sigma:g} must be > 0")
            uncertainty[name] = float(sigma)
    return Measurement(path, "figures", columns, uncertainty=uncertainty)


def check_signal(measurement: Measurement, column: str) -> np.ndarray:
    """The column's values, refused when they cannot inform a fit (too short, flat)."""
    values = measurement.column(column)
    if measurement.kind == "figures":
        return values
    if values.dtype.kind != "f":
        raise VibroError(f"{measurement.path}: column {column!r} holds words ({values[0]!r}), not numbers")
    if not np.isfinite(values).all():
        line = int(np.flatnonzero(~np.isfinite(values))[0]) + 2
        raise VibroError(f"{measurement.path}: column {column!r}, line {line}: empty or NaN")
    if len(values) < (MIN_SAMPLES if measurement.kind == "record" else 2):
        raise VibroError(f"{measurement.path}: column {column!r} has {len(values)} values: too short to fit")
    spread = float(np.ptp(values))
    if not spread > 1e-9 * max(float(np.max(np.abs(values))), 1e-300):
        raise VibroError(f"{measurement.path}: column {column!r} is flat ({values[0]:g} throughout): "
                         "nothing to fit")
    return values
