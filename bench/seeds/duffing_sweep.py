"""The hardening Duffing oscillator's amplitude-frequency characteristic: sweeps up and down with
continuation against harmonic balance (seed 000 Part II section 14, eq. II.104, Fig. II.29-II.30).

scenes/duffing_oscillator.xml (1 kg, f0 = 10 Hz, zeta 0.02, k3 = 1.1e6 N/m^3, 10 N) is swept
over 8-16 Hz in 0.1 Hz steps in both directions (vibro.experiments.sweep, each point from the
previous one's state). The reference is the first-order harmonic balance of

    m x'' + c x' + k x + k3 x^3 = F cos(w t):
    ((k/m - w^2) + 3/4 (k3/m) A^2)^2 A^2 + (c w / m)^2 A^2 = (F/m)^2,

a cubic in A^2 solved at every 0.01 Hz: one real amplitude outside the band, three inside it
(the middle one unstable). The mass, stiffness, damping, k3 and F are read from the compiled
scene, not restated here. The figures of docs/validation/nonlinear_responses.md
come from bench/results/duffing_sweep.json (python -m bench run figures draws them).

    python -m bench run duffing_sweep [--step 0.1]

About 10 s on two cores (the two directions in two processes).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments import sweep

SCENE = ROOT / "scenes" / "duffing_oscillator.xml"
LOW_HZ, HIGH_HZ = 8.0, 16.0
CHUNK_S, MAX_S = 1.5, 12.0      # a chunk holds 5 steadiness windows of 2 periods down to 8 Hz


def oscillator() -> dict:
    """m, k, c, k3 and the force amplitude of the shipped scene (SI)."""
    scene = load(SCENE)
    model = scene.model
    joint = model.joint("x")
    return {"m_kg": float(model.body_mass[model.body("trough").id]),
            "k_n_m": float(model.jnt_stiffness[joint.id]),
            "c_n_s_m": float(model.dof_damping[int(joint.dofadr[0])]),
            "k3_n_m3": float(scene.force("hardening").p["stiffness_n_m3"]),
            "force_n": float(scene.force("magnet").p["amplitude_n"])}


def harmonic_balance(osc: dict, frequencies_hz: np.ndarray) -> list[dict]:
    """Every positive real amplitude of the harmonic balance at each frequency, as double
    amplitudes [mm], with the stability of each (the middle of three is the saddle)."""
    m, k, c, k3, f = osc["m_kg"], osc["k_n_m"], osc["c_n_s_m"], osc["k3_n_m3"], osc["force_n"]
    out = []
    for hz in frequencies_hz:
        w = 2 * math.pi * hz
        a, b = 0.75 * k3 / m, k / m - w * w
        roots = np.roots([a * a, 2 * a * b, b * b + (c / m * w) ** 2, -(f / m) ** 2])
        u = sorted(r.real for r in roots if abs(r.imag) <= 1e-9 * abs(r) and r.real > 0)
        amplitudes = [2e3 * math.sqrt(v) for v in u]
        stable = [True] if len(amplitudes) == 1 else [True, False, True]
        out.append({"frequency_hz": float(hz), "double_amplitude_mm": amplitudes, "stable": stable})
    return out


def band(branches: list[dict]) -> list[float]:
    inside = [b["frequency_hz"] for b in branches if len(b["double_amplitude_mm"]) == 3]
    return [min(inside), max(inside)]


@suite.case(results=("duffing_sweep.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=0.1, help="sweep step [Hz]")
    parser.add_argument("--out", help="the results file (default bench/results/duffing_sweep.json)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    osc = oscillator()
    spec = f"magnet.frequency_hz={LOW_HZ}:{HIGH_HZ}:{args.step}"
    rows = sweep.sweep(sweep.curves(str(SCENE), [], spec, "both", chunk_s=CHUNK_S, max_s=MAX_S), workers=2)
    branches = harmonic_balance(osc, np.arange(LOW_HZ, HIGH_HZ + 1e-9, 0.01))
    keep = ("direction", "value", "double_amplitude_mm", "frequency_ratio", "phase_deg", "steady_state",
            "point_time_s")
    result = {
        "scene": str(SCENE.relative_to(ROOT)), "sweep": spec, "chunk_s": CHUNK_S, "max_s": MAX_S,
        "oscillator": osc,
        "sweep_points": [{k: r.get(k) for k in keep} for r in rows],
        "harmonic_balance": branches,
        "harmonic_balance_band_hz": band(branches),
        "reference": "harmonic balance of m x'' + c x' + k x + k3 x^3 = F cos w t (seed 000 eq. II.104)",
        "wall_s": time.perf_counter() - started,
    }
    up = [r for r in rows if r["direction"] == "up"]
    print(f"{len(rows)} points, {sum(not r['steady_state'] for r in rows)} not steady; harmonic balance band "
          f"{result['harmonic_balance_band_hz'][0]:.2f}-{result['harmonic_balance_band_hz'][1]:.2f} Hz; "
          f"up peak {max(r['double_amplitude_mm'] for r in up):.1f} mm; {result['wall_s']:.0f} s")
    write_results("duffing_sweep", result, args.out)
    return 0

