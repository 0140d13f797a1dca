"""The least-squares fit of a calibration and what it can say about its parameters.

scipy.optimize.least_squares (trust-region reflective, bounds, finite-difference Jacobian in the
parameters relative to their nominal values) on the experiment's residuals. At the optimum the
residual Jacobian J gives the covariance s^2 (J^T J)^-1 (s^2 = the residuals' sum of squares /
(m - n); with every figure's uncertainty given, s^2 = 1), the standard errors, 95 % confidence
intervals (Student's t with m - n degrees of freedom, the normal's 1.96 without residual freedom)
and the correlation matrix. Parameters whose effects the data cannot separate (|correlation| >
0.999, or J of lower rank than the parameters) are named in a warning, strongly correlated ones
(> 0.95) in a note.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from vibro.experiments.calibration.experiment import Experiment
from vibro.experiments.calibration.parameters import FitParameter

CORRELATED = 0.95     # |correlation| above which two parameters are reported as strongly correlated
INSEPARABLE = 0.999   # ... and above which the data cannot tell them apart
RANK_TOLERANCE = 1e-8   # singular values of J below this share of the largest count as zero


@dataclass
class Fit:
    parameters: list[FitParameter]
    fitted: np.ndarray                 # values (numbers or factors)
    std: np.ndarray                    # standard errors, same units; nan where not determined
    ci95: np.ndarray                   # (n, 2)
    correlation: np.ndarray            # (n, n)
    residual_before: float             # RMS of the normalized residual
    residual_after: float
    signal_rms_before: dict[str, float]
    signal_rms_after: dict[str, float]
    simulated_before: dict[str, np.ndarray]
    simulated_after: dict[str, np.ndarray]
    degrees_of_freedom: int
    runs: int
    wall_s: float
    message: str
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        out = {"parameters": {}, "correlation": {}, "warnings": self.warnings,
               "residual_rms_before": self.residual_before, "residual_rms_after": self.residual_after,
               "signal_rms_before": self.signal_rms_before, "signal_rms_after": self.signal_rms_after,
               "degrees_of_freedom": self.degrees_of_freedom, "simulations": self.runs, "wall_s": self.wall_s,
               "optimizer": self.message}
        for i, p in enumerate(self.parameters):
            out["parameters"][p.name] = {
                "nominal": p.nominal_value, "fitted": float(self.fitted[i]), "std": _number(self.std[i]),
                "ci95": [_number(v) for v in self.ci95[i]], "bounds": [p.low, p.high],
                "relative_change": float(self.fitted[i] / p.nominal_value - 1.0) if p.nominal_value else None,
                "kind": "factor" if p.scale else "value", "sets": p.assignments(float(self.fitted[i]))}
            out["correlation"][p.name] = {q.name: _number(self.correlation[i, j]) for j, q in enumerate(self.parameters)}
        return out

    def assignments(self) -> list[str]:
        return _assignments(self.parameters, self.fitted)


def _assignments(parameters: list[FitParameter], values) -> list[str]:
    """The --set assignments that put ``values`` (numbers or factors) into the scene."""
    return [a for p, v in zip(parameters, values) for a in p.assignments(float(v))]


def run(parameters: list[FitParameter], experiment: Experiment, max_simulations: int = 60,
        progress=None) -> Fit:
    start = time.perf_counter()
    reference = np.array([p.reference for p in parameters])
    x0 = np.array([p.nominal_value for p in parameters]) / reference
    low = np.array([p.low for p in parameters]) / reference
    high = np.array([p.high for p in parameters]) / reference
    runs: dict[bytes, dict] = {}   # x -> simulated signals: the optimizer's repeated points are not run again

    def simulated(x) -> dict:
        key = np.asarray(x, dtype=float).tobytes()
        if key not in runs:
            runs[key] = experiment.simulate(_assignments(parameters, x * reference))
        return runs[key]

    def residual(x) -> np.ndarray:
        r = experiment.residual(simulated(x))
        if progress is not None:
            shown = ", ".join(f"{p.name}={v:.6g}" for p, v in zip(parameters, x * reference))
            progress(f"  simulation {experiment.runs}: {shown}: residual rms {np.sqrt(np.mean(r**2)):.4g}")
        return r

    before = simulated(x0)
    r0 = experiment.residual(before)
    result = optimize.least_squares(residual, x0, bounds=(low, high), diff_step=1e-3, x_scale=1.0,
                                    max_nfev=max_simulations, method="trf")
    after = simulated(result.x)
    r1 = experiment.residual(after)
    fit_stats = _statistics(result.jac, r1, experiment, len(parameters))
    std = fit_stats["std"] * reference
    fitted = result.x * reference
    warnings = _warnings(parameters, fit_stats)
    for p, x, lo, hi in zip(parameters, result.x, low, high):
        if np.isclose(x, lo, rtol=1e-6, atol=1e-12) or np.isclose(x, hi, rtol=1e-6, atol=1e-12):
            warnings.append(f"{p.name} ends at its bound {x * p.reference:g}: the best value may lie beyond; "
                            "widen the bounds")
    return Fit(parameters, fitted, std, np.column_stack([fitted - fit_stats["t"] * std, fitted + fit_stats["t"] * std]),
               fit_stats["correlation"], _rms(r0), _rms(r1), _signal_rms(experiment, before),
               _signal_rms(experiment, after), before, after, fit_stats["dof"], experiment.runs,
               time.perf_counter() - start, result.message, warnings)


def _statistics(jac: np.ndarray, residual: np.ndarray, experiment: Experiment, n: int) -> dict:
    m = len(residual)
    dof = m - n
    weighted = experiment.measurement.kind == "figures" and all(
        s.column in experiment.measurement.uncertainty for s in experiment.signals)
    _, singular, vt = np.linalg.svd(jac, full_matrices=True)       # vt: n x n, also with fewer residuals
    singular = np.concatenate([singular, np.zeros(n - len(singular))])
    kept = singular > RANK_TOLERANCE * max(singular.max(initial=0.0), 1e-300)
    rank = int(kept.sum())
    unscaled = (vt.T * np.where(kept, 1.0 / np.where(kept, singular, 1.0) ** 2, 0.0)) @ vt   # pinv(J^T J)
    if weighted:
        variance = 1.0
    elif dof > 0:
        variance = float(residual @ residual) / dof
    else:
        variance = np.nan
    diagonal = np.sqrt(np.clip(np.diag(unscaled), 0.0, None))
    std = diagonal * np.sqrt(variance)
    if rank < n:   # a parameter that moves along a direction the data do not see: undetermined
        std = np.where(np.abs(vt[rank:]).max(axis=0) > 1e-6, np.nan, std)
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = unscaled / np.outer(diagonal, diagonal)
    t = float(stats.t.ppf(0.975, dof)) if dof > 0 and not weighted else 1.96
    return {"std": std, "correlation": correlation, "dof": dof, "t": t, "rank": rank, "residuals": m,
            "variance": variance}


def _warnings(parameters: list[FitParameter], fit_stats: dict) -> list[str]:
    """What the data cannot say: parameters they cannot separate, strongly correlated ones, no
    degrees of freedom left."""
    n, rank, correlation = len(parameters), fit_stats["rank"], fit_stats["correlation"]
    out = []
    if rank < n:
        out.append(f"not identifiable: the data determine only {rank} combination(s) of the {n} parameters "
                   f"({', '.join(p.name for p in parameters)}); fix some, or measure more")
    for i in range(n):
        for j in range(i + 1, n):
            r = correlation[i, j]
            if abs(r) > INSEPARABLE:
                out.append(f"{parameters[i].name} and {parameters[j].name} cannot be told apart from these "
                           f"data (correlation {r:+.4f})")
            elif abs(r) > CORRELATED:
                out.append(f"{parameters[i].name} and {parameters[j].name} are strongly correlated "
                           f"(correlation {r:+.4f}): their intervals hold only jointly")
    if np.isnan(fit_stats["variance"]):
        out.append(f"{fit_stats['residuals']} residual(s) for {n} parameter(s): no degrees of freedom left for "
                   "confidence intervals; give the figures' uncertainty, or measure more")
    return out


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r**2)))


def _signal_rms(experiment: Experiment, simulated: dict) -> dict[str, float]:
    """RMS of simulated - measured for each signal, in the signal's own units."""
    return {s.column: float(np.sqrt(np.nanmean((simulated[s.column] - s.measured) ** 2))) for s in experiment.signals}


def _number(value) -> float | None:
    return float(value) if np.isfinite(value) else None
