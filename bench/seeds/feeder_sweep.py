"""The 50 Hz feeder's amplitude-frequency characteristic, up and down, without and with a bias
current (seed 000 Part II section 14, Part III section 8).

scenes/em_feeder_50hz.xml (half-wave, 230 V) swept over the supply frequency 44-60 Hz in
0.5 Hz steps, both directions with continuation (vibro.experiments.sweep, as
bench/seeds/magnetic_circuit.py sweeps it up only: 0.4 s chunks, at most 2 s a point, steady within
2 %), at magnet.bias_ampere_turns = 0 and 1000. The reference is linear: the working mode along
the exciter axis (frequency and damping ratio by vibro.core.modes, `vibro modes`) as one
degree of freedom, whose displacement lags the force by atan2(2 zeta r, 1 - r^2), r = f / f0;
with the bias the natural frequency of bench/magnetic_circuit.json (free decay and
f0 sqrt(1 + k_m / k0)) takes f0's place in the figure.

    python -m bench run feeder_sweep

Writes bench/results/feeder_sweep.json; about 1 min on two cores (the four curves in two
processes).
"""

from __future__ import annotations

import argparse
import time

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.experiments.sweep import curves, sweep
from vibro.validation import AXIS

SCENE = ROOT / "scenes" / "em_feeder_50hz.xml"
RANGE = "magnet.frequency_hz=44:60:0.5"
BIAS = (0, 1000)
KEEP = ("direction", "value", "double_amplitude_mm", "frequency_ratio", "phase_deg", "force_peak_n", "impacts",
        "steady_state", "point_time_s")


def working_mode() -> dict:
    modes, _ = natural_modes(spec=load(SCENE).spec, axis_names={"exciter axis": AXIS})
    mode = next(m for m in modes if m.motion == "along exciter axis" and m.frequency_hz > 10.0)
    return {"frequency_hz": mode.frequency_hz, "damping_ratio": mode.damping_ratio, "describe": mode.describe()}


@suite.case(results=("feeder_sweep.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="the results file (default bench/results/feeder_sweep.json)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    curve_list = [c for ni in BIAS for c in curves(str(SCENE), [f"magnet.bias_ampere_turns={ni}"], RANGE, "both",
                                                   chunk_s=0.4, max_s=2.0, tol=0.02)]
    rows = sweep(curve_list, workers=2)
    n = len(curve_list[0].values)
    result = {"scene": str(SCENE.relative_to(ROOT)),
              "sweep": RANGE, "chunk_s": 0.4, "max_s": 2.0, "tol": 0.02, "working_mode": working_mode(),
              "curves": []}
    for i, curve in enumerate(curve_list):
        part = rows[i * n:(i + 1) * n]
        result["curves"].append({"bias_ampere_turns": BIAS[i // 2], "direction": curve.direction,
                                 "points": [{k: r.get(k) for k in KEEP} for r in part]})
    result["wall_s"] = time.perf_counter() - started
    for c in result["curves"]:
        best = max(c["points"], key=lambda p: p["double_amplitude_mm"])
        print(f"bias {c['bias_ampere_turns']:5d} {c['direction']:4}: peak {best['double_amplitude_mm']:.3f} mm at "
              f"{best['value']} Hz, {sum(not p['steady_state'] for p in c['points'])} points not steady")
    print(f"working mode {result['working_mode']['describe']} ({result['wall_s']:.0f} s)")
    write_results("feeder_sweep", result, args.out)
    return 0

