"""What a calibration leaves: the scene with the fitted values in place, and a plot of the
measured against the simulated before and after."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vibro.experiments.calibration.fit import Fit
from vibro.core.scene import apply_overrides, declared, load, read_spec
from vibro.errors import VibroError


def write_scene(path: str, scene: str | Path, fixed: list[str], fit: Fit, data: str) -> None:
    """The scene with the fixed --set values and the fitted ones written into it (MJCF that
    vibro and MuJoCo load: includes are inlined), loaded back once as a check."""
    source = Path(scene)
    spec = read_spec(source)
    apply_overrides(spec, source, declared(spec, source), fixed + fit.assignments())
    lines = [f"  calibrated by vibro calibrate from {source} against {data}:"]
    lines += [f"    {p.name} = {v:.6g} (nominal {p.nominal_value:.6g})" for p, v in zip(fit.parameters, fit.fitted)]
    lines += [f"    with --set {a}" for a in fixed]
    xml = spec.to_xml()
    header, _, rest = xml.partition("\n") if xml.startswith("<?xml") else ("", "", xml)
    comment = "<!--\n" + "\n".join(line.replace("--", "- -") for line in lines) + "\n-->\n"
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text((header + "\n" if header else "") + comment + rest)
    except OSError as exc:
        raise VibroError(f"--write {path}: cannot be written ({exc.strerror or exc})") from None
    load(target)   # a fitted scene that does not load is a bug here, not the user's


def plot(path: str, fit: Fit, experiment, title: str) -> None:
    """Measured against simulated, before (nominal) and after (fitted), one panel per signal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from vibro.experiments.sweep import figure_metadata

    signals = experiment.signals
    m = experiment.measurement
    if m.kind == "figures":
        figure, axes = plt.subplots(figsize=(7, 3.8))
        names = [s.column for s in signals]
        x = np.arange(len(names))
        for offset, (label, simulated) in zip((-0.2, 0.2), (("nominal", fit.simulated_before),
                                                           ("fitted", fit.simulated_after))):
            errors = [100.0 * (simulated[s.column][0] / s.measured[0] - 1.0) for s in signals]
            axes.bar(x + offset, errors, width=0.4, label=f"vibro, {label}")
        axes.axhline(0.0, color="black", lw=0.8, label=f"measured ({m.path.name})")
        axes.set_xticks(x, names)
        axes.set_ylabel("simulated / measured - 1 [%]")
        axes.legend()
    else:
        figure, panels = plt.subplots(len(signals), 1, figsize=(7.5, 2.6 * len(signals) + 0.6), squeeze=False)
        for s, axes in zip(signals, panels[:, 0]):
            if m.kind == "record":
                x, style = m.time, "-"
                axes.set_xlabel(f"time ({m.time_column}) [s]")
            else:
                x, style = m.columns[m.swept], "o-"
                axes.set_xlabel(f"{m.swept} (measured column)")
            axes.plot(x, s.measured, "k.", ms=3, label=f"measured ({m.path.name})")
            axes.plot(x, fit.simulated_before[s.column], style, lw=1, alpha=0.7, label="vibro, nominal")
            axes.plot(x, fit.simulated_after[s.column], style, lw=1.2, label="vibro, fitted")
            axes.set_ylabel(f"{s.column}\n({s.channel})")
            axes.ticklabel_format(axis="both", style="plain", useOffset=False)
            axes.grid(True, alpha=0.3)
        panels[0, 0].legend(fontsize=8)
    figure.suptitle(title, fontsize=9)
    figure.tight_layout()
    try:
        figure.savefig(path, dpi=120, metadata=figure_metadata(path))
    except OSError as exc:
        raise VibroError(f"--plot {path}: cannot be written ({exc.strerror or exc})") from None
    finally:
        plt.close(figure)
