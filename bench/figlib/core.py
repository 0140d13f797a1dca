"""What every figure shares: the registry, reading bench/results with errors that name the file
and the key, the house style and the saving with the provenance in the PNG's metadata."""

from __future__ import annotations

import ast
import csv
import functools
import hashlib
import inspect
import json
import math
import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "bench" / "results"
DOCS_FIGURES = ROOT / "docs" / "figures"

STYLE = {
    "axes.formatter.useoffset": False,       # no "+1e3" offsets: an engineer reads the numbers
    "figure.figsize": (6.5, 4.0),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.markersize": 4,
}
plt.rcParams.update(STYLE)

#: the reference is drawn in black/grey under vibro's colours
REFERENCE = "black"
REFERENCE_2 = "0.45"
VIBRO = "tab:blue"
VIBRO_2 = "tab:orange"
VIBRO_3 = "tab:green"
VIBRO_4 = "tab:red"


class ResultsError(Exception):
    """A results file that is missing or does not hold what a figure reads."""

    def __init__(self, path: Path, key: str, problem: str):
        self.path, self.key, self.problem = path, key, problem
        where = f"{_show(path)}" + (f", key {key}" if key else "")
        super().__init__(f"{where}: {problem}")


def _show(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


class Node:
    """A JSON value read from a results file; indexing a key that is not there raises a
    ResultsError naming the file and the whole key path."""

    def __init__(self, value, path: Path, key: str = ""):
        self._value, self.path, self.key = value, path, key

    def _sub(self, k) -> str:
        return f"{self.key}[{k!r}]" if self.key else repr(k)

    def __getitem__(self, k):
        try:
            value = self._value[k]
        except (KeyError, IndexError, TypeError):
            raise ResultsError(self.path, self._sub(k), "missing") from None
        return wrap(value, self.path, self._sub(k))

    def get(self, k, default=None):
        try:
            return self[k]
        except ResultsError:
            return default

    def __contains__(self, k) -> bool:
        return isinstance(self._value, dict) and k in self._value

    def __iter__(self):
        if isinstance(self._value, dict):
            return iter(self._value)
        return (wrap(v, self.path, self._sub(i)) for i, v in enumerate(self._value))

    def __len__(self) -> int:
        return len(self._value)

    def items(self):
        if not isinstance(self._value, dict):
            raise ResultsError(self.path, self.key, "expected an object")
        return [(k, wrap(v, self.path, self._sub(k))) for k, v in self._value.items()]

    def num(self, k) -> float:
        """The number at key ``k`` (a ResultsError if it is missing or not a number)."""
        value = self[k]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ResultsError(self.path, self._sub(k), f"expected a number, found {value!r}")
        return float(value)

    def nums(self, k=None) -> np.ndarray:
        """The list of numbers at key ``k`` (or this list) as an array; None reads as NaN."""
        node = self if k is None else self[k]
        raw = node._value if isinstance(node, Node) else node
        if not isinstance(raw, list) or not all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
                                                for v in raw):
            raise ResultsError(self.path, node.key if isinstance(node, Node) else self._sub(k),
                               "expected a list of numbers")
        return np.array([np.nan if v is None else v for v in raw], dtype=float)

    def column(self, k) -> np.ndarray:
        """``k`` of every object in this list, as an array of numbers (None: NaN)."""
        out = []
        for row in self:
            value = row[k]
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
                raise ResultsError(self.path, row._sub(k), f"expected a number, found {value!r}")
            out.append(np.nan if value is None else value)
        return np.array(out, dtype=float)


def wrap(value, path: Path, key: str):
    return Node(value, path, key) if isinstance(value, (dict, list)) else value


@dataclass
class Context:
    """Where a figure reads its data; remembers every file it opened (the PNG's Source)."""

    results: Path = RESULTS
    sources: list[str] = field(default_factory=list)
    digests: dict[str, str] = field(default_factory=dict)   # label -> SHA-256 of the bytes read

    def _path(self, name: str) -> Path:
        path = self.results / name
        label = f"bench/results/{name}"
        if label not in self.sources:
            self.sources.append(label)
        if not path.is_file():
            raise ResultsError(path, "", "missing (run the case that writes it: python -m bench --list)")
        self.digests[label] = digest(path)
        return path

    def json(self, name: str) -> Node:
        path = self._path(name)
        try:
            return Node(json.loads(path.read_text()), path)
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise ResultsError(path, "", f"not valid JSON ({err})") from None

    def csv(self, name: str) -> Node:
        """The rows of a CSV file, numbers converted, as a list Node."""
        path = self._path(name)
        rows = []
        with path.open(newline="") as handle:
            for row in csv.DictReader(handle):
                rows.append({k: _number(v) for k, v in row.items()})
        if not rows:
            raise ResultsError(path, "", "no rows")
        return Node(rows, path)


def _number(text):
    if text in ("True", "False"):
        return text == "True"
    try:
        return float(text)
    except (TypeError, ValueError):
        return None if text in ("", None) else text


@dataclass(frozen=True)
class Figure:
    name: str
    draw: Callable[[Context], "matplotlib.figure.Figure"]
    caption: str

    @property
    def reads(self) -> tuple[str, ...]:
        """The results files the figure reads: the names its function passes to ``ctx.json`` and
        ``ctx.csv``, read from its source (nothing is drawn; tests/test_figures.py checks that a
        drawing opens these and no others)."""
        return _reads(self.draw)


@functools.cache
def _reads(draw: Callable) -> tuple[str, ...]:
    tree = ast.parse(textwrap.dedent(inspect.getsource(draw)))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in ("json", "csv") \
                and isinstance(node.func.value, ast.Name) and node.func.value.id == "ctx":
            if not (node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
                raise ValueError(f"figure function {draw.__name__}: ctx.{node.func.attr}() of a name that is not "
                                 "written out (the suite reads the results files a figure reads from its source)")
            found.append((node.lineno, node.col_offset, node.args[0].value))
    return tuple(dict.fromkeys(name for *_, name in sorted(found)))


FIGURES: dict[str, Figure] = {}


def figure(name: str, caption: str):
    """Register ``draw(ctx) -> matplotlib Figure`` under ``name`` (the PNG's file name)."""
    def register(draw):
        if name in FIGURES:
            raise ValueError(f"figure {name!r} registered twice")
        FIGURES[name] = Figure(name, draw, caption)
        return draw
    return register


# ------------------------------------------------------------------------------------ drawing

def axes(ncols: int = 1, nrows: int = 1, **kwargs):
    """A figure of the house size with its axes (an array when there are several)."""
    fig, ax = plt.subplots(nrows, ncols, layout="constrained", **kwargs)
    return fig, ax


def labels(ax, x: str, y: str, title: str | None = None) -> None:
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if title:
        ax.set_title(title)


def reference_line(ax, x, y, label: str, **kwargs):
    """The reference: black (or grey), under vibro's lines."""
    kwargs = {"color": REFERENCE, "lw": 1.3, "zorder": 2, **kwargs}
    return ax.plot(x, y, label=label, **kwargs)


def vibro_line(ax, x, y, label: str, color: str = VIBRO, **kwargs):
    """vibro's result: in colour, over the reference."""
    kwargs = {"color": color, "marker": "o", "lw": 1.2, "zorder": 4, **kwargs}
    return ax.plot(x, y, label=label, **kwargs)


def legend(ax, **kwargs):
    return ax.legend(**{"loc": "best", **kwargs})


def legend_below(fig, ax=None, ncol: int = 2, **kwargs):
    """One legend under the axes (for crowded plots), from ``ax`` or from all axes."""
    sources = [ax] if ax is not None else fig.axes
    handles, names = [], []
    for a in sources:
        for h, n in zip(*a.get_legend_handles_labels()):
            if n not in names:
                handles.append(h)
                names.append(n)
    kwargs = {"fontsize": 6.8, **kwargs}
    width = 44 if ncol > 1 else 100                       # characters a line: the legend fits the figure
    names = [textwrap.fill(n, width) for n in names]
    return fig.legend(handles, names, loc="outside lower center", ncol=ncol, **kwargs)


def software() -> str:
    import mujoco

    import vibro
    return f"vibro {vibro.__version__}, mujoco {mujoco.__version__}"


def digest(path: Path) -> str:
    """SHA-256 of a results file's bytes, as a PNG's ``Data`` names it."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def save(fig, path: Path, sources: list[str], digests: dict[str, str]) -> Path:
    """The PNG with its provenance: the software, the results files it was drawn from
    (``Source``) and the SHA-256 of each as read (``Data``: "file sha256, ..."), so that a figure
    older than its data can be found (tests/test_figures.py)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    data = ", ".join(f"{label} {digests[label]}" for label in sources)
    fig.savefig(path, dpi=150, metadata={"Software": software(), "Source": ", ".join(sources), "Data": data})
    plt.close(fig)
    return path
