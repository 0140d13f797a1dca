"""The results of a study in its folder, committed point by point.

``DIR/journal.jsonl`` takes each finished row as one line, flushed and synced when the point
ends; it is the record a resumed study reads (a last line cut by a kill is ignored, a key
already present is kept once). From it ``results.parquet`` and ``results.csv`` (a row per
point and seed) and ``summary.csv`` (mean, standard deviation and count over the seeds of each
point) are written anew, each to a temporary file moved into place.
"""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

import numpy as np

JOURNAL = "journal.jsonl"


class Store:
    def __init__(self, folder: Path, parameters: list[str], collect: list[str]):
        self.folder, self.parameters, self.collect = Path(folder), parameters, collect
        self.rows: dict[str, dict] = {}
        path = self.folder / JOURNAL
        if path.exists():
            text = path.read_text()
            if text and not text.endswith("\n"):   # a row cut short by a kill: dropped, so the next append
                text = text[:text.rfind("\n") + 1]   # starts a line of its own
                path.write_text(text)
            for line in text.splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:   # the line a kill cut short
                    continue
                self.rows.setdefault(row["key"], row)

    @property
    def columns(self) -> list[str]:
        """Each once: a collected key that is also a fixed column (steady_state) stands where collect puts it."""
        names = ["key", *self.parameters, "seed", *self.collect, "steady_state", "wall_s", "host", "worker", "error"]
        return list(dict.fromkeys(names))

    def add(self, row: dict) -> None:
        if row["key"] in self.rows:
            return
        self.rows[row["key"]] = row
        self.folder.mkdir(parents=True, exist_ok=True)
        with open(self.folder / JOURNAL, "a") as out:
            out.write(json.dumps(row) + "\n")
            out.flush()
            os.fsync(out.fileno())

    def write_tables(self, order: list[str]) -> None:
        """results.parquet, results.csv and summary.csv, rows in the study's order."""
        rows = [self.rows[k] for k in order if k in self.rows]
        table = [{c: r.get(c) for c in self.columns} for r in rows]
        _replace(self.folder / "results.csv", lambda p: _write_csv(p, self.columns, table))
        _replace(self.folder / "results.parquet", lambda p: _write_parquet(p, table))
        summary = self.summary(rows)
        header = self.parameters + [f"{c}_{s}" for c in self.numeric(rows) for s in ("mean", "std", "count")]
        _replace(self.folder / "summary.csv", lambda p: _write_csv(p, header, summary))

    def numeric(self, rows: list[dict]) -> list[str]:
        return [c for c in self.collect if any(isinstance(r.get(c), (int, float)) and not isinstance(r.get(c), bool)
                                               for r in rows)]

    def summary(self, rows: list[dict]) -> list[dict]:
        """Per point (the parameters without the seed): mean, standard deviation and count of each
        numeric key over the seeds that ran without error."""
        groups: dict[tuple, list[dict]] = {}
        for r in rows:
            groups.setdefault(tuple(r.get(p) for p in self.parameters), []).append(r)
        out = []
        for point, members in groups.items():
            entry = dict(zip(self.parameters, point))
            for c in self.numeric(rows):
                values = np.array([m[c] for m in members if m.get("error") is None and isinstance(m.get(c), (int, float))],
                                  dtype=float)
                entry[f"{c}_mean"] = float(values.mean()) if values.size else None
                entry[f"{c}_std"] = float(values.std(ddof=1)) if values.size > 1 else None
                entry[f"{c}_count"] = int(values.size)
            out.append(entry)
        return out


def _replace(path: Path, write) -> None:
    partial = path.with_name(path.name + ".partial")
    write(partial)
    os.replace(partial, path)


def _write_csv(path: Path, header: list[str], rows: list[dict]) -> None:
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(header)
        for r in rows:
            writer.writerow(["" if r.get(c) is None or (isinstance(r.get(c), float) and math.isnan(r[c])) else r[c]
                             for c in header])


def _write_parquet(path: Path, rows: list[dict]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.Table.from_pylist(rows), path)
