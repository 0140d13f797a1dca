"""The house style every figure of docs/validation/ keeps, as checks of a drawn matplotlib figure:
it reads exactly the results files its source names, every axis label carries its [unit], no
axis uses offset notation, and a legend names a reference with its source beside vibro's own
line. ``python -m bench run figures --check`` runs them (after showing that they catch a
made-up figure that breaks each rule); tests/test_figures.py runs that command."""

from __future__ import annotations

import re

import matplotlib.pyplot as plt
from matplotlib.ticker import ScalarFormatter

UNIT = re.compile(r"\[[^\[\]]+\]")
#: a legend names where its reference comes from: a seed document, a bench file or peer, or vibro's own module
SOURCE = re.compile(r"seed 00\d|bench/|vibro\.(references|analysis|core|experiments)")


def problems(name: str, fig, sources: list[str], reads: tuple[str, ...]) -> list[str]:
    """What breaks the house style in figure ``name`` (drawn from ``sources``, declared to read ``reads``)."""
    fig.canvas.draw()               # tick labels and offsets exist only after a draw
    found = []
    if sorted(sources) != sorted(f"bench/results/{r}" for r in reads):
        found.append(f"{name}: reads {sorted(sources)}, its source names {sorted(reads)}")
    plotted = [ax for ax in fig.axes if ax.has_data()]
    if not plotted:
        found.append(f"{name}: no axes with data")
    for ax in plotted:
        for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if not label and not _shares_label(ax, which):
                found.append(f"{name}: an unlabelled {which} axis")
            elif label and not UNIT.search(label):
                found.append(f"{name}: {which} label {label!r} has no [unit]")
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            formatter = axis.get_major_formatter()
            if isinstance(formatter, ScalarFormatter) and (formatter.get_useOffset() or formatter.get_offset()):
                found.append(f"{name}: offset notation {formatter.get_offset()!r}")
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    entries = [t.get_text().replace("\n", " ") for legend in legends for t in legend.get_texts()]
    if not entries:
        found.append(f"{name}: no legend")
    elif not any(SOURCE.search(e) for e in entries):
        found.append(f"{name}: no legend entry names a source: {entries}")
    elif not any(e.startswith("vibro") for e in entries):
        found.append(f"{name}: no legend entry is vibro's: {entries}")
    return found


def _shares_label(ax, which: str) -> bool:
    """True when an axes sharing this one's x (or y) axis carries the label."""
    group = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    return any((other.get_xlabel() if which == "x" else other.get_ylabel()) for other in group.get_siblings(ax))


def missed_by_the_checks() -> list[str]:
    """The rules the checks fail to catch on made-up figures that break one each (empty: none)."""
    def drawn(xlabel="x [m]", ylabel="y [m]", offset=False, legend=("vibro", "seed 001, Table 1"), y0=0.0):
        fig, ax = plt.subplots()
        ax.ticklabel_format(useOffset=offset)
        for label in legend:
            ax.plot([0.0, 1.0], [y0, y0 + 1e-6 if offset else y0 + 1.0], label=label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if legend:
            ax.legend()
        return fig

    cases = {
        "a label without a unit": (drawn(ylabel="amplitude"), "has no [unit]"),
        "offset notation": (drawn(offset=True, y0=1000.0), "offset notation"),
        "no legend": (drawn(legend=()), "no legend"),
        "a legend without a source": (drawn(legend=("vibro", "theory")), "names a source"),
        "no line of vibro's": (drawn(legend=("seed 001, Table 1",)), "is vibro's"),
        "files it does not declare": (drawn(), "its source names"),
    }
    missed = []
    for rule, (fig, expected) in cases.items():
        sources = ["bench/results/other.json"] if rule == "files it does not declare" else ["bench/results/x.json"]
        if not any(expected in p for p in problems(rule, fig, sources, ("x.json",))):
            missed.append(rule)
    good = drawn()
    if problems("good", good, ["bench/results/x.json"], ("x.json",)):
        missed.append("a figure that keeps every rule was refused")
    plt.close("all")
    return missed
