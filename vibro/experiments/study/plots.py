"""The study's plots, DIR/plots/KEY.png for each numeric collected key: lines with error bars
(the seeds' standard deviation) over one grid dimension, a heat map over two. Units come from
the key's suffix (``_mm_s`` -> mm/s); tick labels are plain numbers (no offset notation)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

UNITS = (("_mm_s", "mm/s"), ("_m_s", "m/s"), ("_kg_h", "kg/h"), ("_mm", "mm"), ("_hz", "Hz"), ("_deg", "deg"),
         ("_rad", "rad"), ("_nm", "N m"), ("_n", "N"), ("_a", "A"), ("_w", "W"), ("_v", "V"), ("_kg", "kg"),
         ("_m", "m"), ("_s", "s"))


def unit(name: str) -> str:
    return next((u for suffix, u in UNITS if name.endswith(suffix)), "-")


def label(name: str) -> str:
    return f"{name} [{unit(name.split('.')[-1])}]"


def draw(folder: Path, study, store) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from vibro.experiments.sweep import figure_metadata

    dims = [d for d, values in study.grid.items() if len(values) > 1]
    rows = list(store.rows.values())
    summary = store.summary(rows)
    if not summary or len(dims) not in (1, 2):
        return []
    out = []
    (folder / "plots").mkdir(exist_ok=True)
    for key in store.numeric(rows):
        figure, axes = plt.subplots(figsize=(6.5, 4.2))
        if len(dims) == 1:
            others = [d for d in study.parameters if d != dims[0]]
            groups = {}
            for entry in summary:
                groups.setdefault(tuple(entry.get(o) for o in others), []).append(entry)
            for group, entries in groups.items():
                entries.sort(key=lambda e: e[dims[0]])
                x = [e[dims[0]] for e in entries]
                y = [np.nan if e[f"{key}_mean"] is None else e[f"{key}_mean"] for e in entries]
                err = [0.0 if e[f"{key}_std"] is None else e[f"{key}_std"] for e in entries]
                name = ", ".join(f"{o}={v:g}" for o, v in zip(others, group) if v is not None) or "vibro"
                axes.errorbar(x, y, yerr=err, marker="o", capsize=3, label=f"{name} (mean +- std over seeds)")
            axes.set_xlabel(label(dims[0]))
            axes.set_ylabel(label(key))
            axes.legend(fontsize=8)
        else:
            xs, ys = study.grid[dims[0]], study.grid[dims[1]]
            grid = np.full((len(ys), len(xs)), np.nan)
            for entry in summary:
                if entry.get(dims[0]) in xs and entry.get(dims[1]) in ys and entry[f"{key}_mean"] is not None:
                    grid[ys.index(entry[dims[1]]), xs.index(entry[dims[0]])] = entry[f"{key}_mean"]
            image = axes.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                                extent=_extent(xs) + _extent(ys))
            bar = figure.colorbar(image, ax=axes)
            bar.set_label(label(key) + " (mean over seeds)")
            bar.formatter.set_useOffset(False)
            axes.set_xlabel(label(dims[0]))
            axes.set_ylabel(label(dims[1]))
        axes.ticklabel_format(useOffset=False, style="plain")
        axes.set_title(f"{study.path.name}: {key}", fontsize=9)
        figure.tight_layout()
        path = folder / "plots" / f"{key}.png"
        figure.savefig(path, dpi=120, metadata=figure_metadata(str(path)))
        plt.close(figure)
        out.append(path)
    return out


def _extent(values: list[float]) -> list[float]:
    if len(values) == 1:
        return [values[0] - 0.5, values[0] + 0.5]
    step = (values[-1] - values[0]) / (len(values) - 1)
    return [values[0] - step / 2, values[-1] + step / 2]
