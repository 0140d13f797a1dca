"""Memory of a long run: peak resident memory of `vibro run` on the 50 Hz feeder for a long
duration against a 10 s run, and their summary figures side by side.

Each run is its own process (`vibro run ... --json`), its peak RSS from the operating system
(getrusage of the child). The long run's record keeps its last steps within
RECORD_BUDGET_BYTES (64 MB), so its memory should not depend on the duration.

    python -m bench run long_run [--duration 3600] [--scene scenes/em_feeder_50hz.xml]

Writes bench/results/long_run.json.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench import suite
from bench.suite import ROOT, write_results

KEYS = ("double_amplitude_mm", "trough_double_amplitude_mm", "current_rms_a", "dominant_frequency_hz",
        "phase_deg", "gap_min_mm", "electrical_power_w", "energy_balance_error")


def run(scene: str, duration: float) -> dict:
    """One `vibro run` in a child process: its summary, wall time and peak RSS [MB]."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "summary.json"
        start = time.perf_counter()
        # a child of a child of its own: getrusage(RUSAGE_CHILDREN) is then this run's alone
        code = ("import resource, subprocess, sys; "
                f"r = subprocess.run([sys.executable, '-m', 'vibro.ui.cli', 'run', {scene!r}, '--duration', "
                f"'{duration}', '--json', {str(out)!r}], capture_output=True, text=True); "
                "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(r.returncode)")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        wall = time.perf_counter() - start
        summary = json.loads(out.read_text())
    return {"duration_s": duration, "wall_s": wall, "peak_rss_mb": int(done.stdout.split()[-1]) / 1024.0,
            "record_from_s": summary.get("record_from_s"), **{k: summary.get(k) for k in KEYS}}


@suite.case(results=("long_run.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3600.0)
    parser.add_argument("--scene", default=str(ROOT / "scenes" / "em_feeder_50hz.xml"))
    parser.add_argument("--out", help="the results file (default bench/results/long_run.json)")
    args = parser.parse_args(argv)
    short, long = run(args.scene, 10.0), run(args.scene, args.duration)
    for row in (short, long):
        print(f"{row['duration_s']:g} s: peak {row['peak_rss_mb']:.0f} MB, wall {row['wall_s']:.0f} s, "
              + ", ".join(f"{k} {row[k]:.6g}" for k in KEYS if row[k] is not None), flush=True)
    differences = {k: (long[k] - short[k]) / abs(short[k]) for k in KEYS if short[k] and long[k] is not None}
    out = {"scene": args.scene, "short": short, "long": long, "relative_difference": differences,
           "rss_long_over_short": long["peak_rss_mb"] / short["peak_rss_mb"]}
    write_results("long_run", out, args.out)
    return 0
