"""One calibration from end to end: read the data, check the signals and parameters against the
scene, fit. ``vibro calibrate`` and the benchmarks call this."""

from __future__ import annotations

from pathlib import Path

from vibro.experiments.calibration import experiment, fit, measured, parameters
from vibro.errors import VibroError


def calibrate(scene: str | Path, data: str | Path, fits: list[str], signals: list[str], fixed: list[str] = (),
              duration_s: float | None = None, offset_s: float = 0.0, chunk_s: float = 0.5, max_s: float = 10.0,
              max_simulations: int = 60, progress=None) -> tuple[fit.Fit, experiment.Experiment]:
    """The fit of ``fits`` (--fit texts) to ``data`` through ``signals`` (--signal texts)."""
    fixed = list(fixed)
    measurement = measured.read(data)
    mapped = experiment.parse_signals(signals, measurement)
    fitted = parameters.parse(fits, scene, fixed)
    if measurement.kind == "sweep" and measurement.swept in {t for p in fitted for t in p.targets}:
        raise VibroError(f"--fit: {measurement.swept} is the measured sweep's own parameter")
    run = experiment.Experiment(scene, fixed, measurement, mapped, duration_s, offset_s, chunk_s, max_s)
    if progress is not None:
        progress(f"{scene}: fitting {', '.join(p.name for p in fitted)} to {data} ({measurement.kind}, "
                 f"{sum(len(s.measured) for s in mapped)} measured values)")
    return fit.run(fitted, run, max_simulations, progress=progress), run
