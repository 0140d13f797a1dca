"""Seed 000 Table III.2: the double amplitude 2A of the 25/50 machine against the constant force F2.

scenes/amplitude_control_f2.xml (F1 = 2290 N, supply 50 Hz, natural frequency 24.8 Hz, the
exciting magnet read as current-driven, a 60 N s knock at t = 0 to seed the subharmonic mode)
for each psi of the table (read as 4 pi zeta, and as the logarithmic decrement 2 pi zeta) and
each F2 of the table; 8 s a point, the figures over the steady part. For comparison the
winding driven by its voltage (scenes/amplitude_control_f2_voltage.xml at 146 V, F1 = 2290 N).
Every point starts from rest with the knock (no continuation between points).

    python -m bench run amplitude_control_f2

Writes bench/results/amplitude_control_f2.json (about 4 min).
"""

from __future__ import annotations

import argparse
import time

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments.run import simulate

SECONDS = 8.0
#: Table III.2 of seed 000 (omega_1 / 2 pi = 50 Hz, omega_0 / 2 pi = 24.8 Hz, F1 = 2290 N):
#: psi -> {F2 [N]: 2A [mm]}; 3.7 mm: the gap closes (a collision).
BOOK = {
    0.06: {2290: 0.6, 2080: 0.7, 1660: 0.9, 1460: 1.4, 1350: 2.4, 1250: 2.8, 1040: 3.7, 0: 3.7},
    0.1: {2290: 0.0, 2080: 0.0, 1660: 0.0, 1460: 0.2, 1250: 0.5, 1040: 1.0, 830: 1.2, 728: 1.9, 625: 2.5,
          416: 3.7, 0: 3.7},
    0.2: {2290: 0.0, 2080: 0.0, 1660: 0.0, 1460: 0.0, 1250: 0.0, 832: 0.3, 625: 0.6, 416: 0.95, 270: 1.25,
          166: 3.7, 0: 3.7},
}
READINGS = ("absorption", "decrement")


def point(scene: str, settings: list[str]) -> dict:
    summary, _ = simulate(load(ROOT / "scenes" / scene, settings), SECONDS)
    return {key: summary[key] for key in ("double_amplitude_mm", "frequency_ratio", "dominant_frequency_hz",
                                          "gap_min_mm", "impacts", "steady_state")}


@suite.case(results=("amplitude_control_f2.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    start = time.perf_counter()
    rows = []
    for reading in READINGS:
        for psi, table in BOOK.items():
            for f2, book in table.items():
                r = point("amplitude_control_f2.xml", [f"machine.psi={psi}", f"machine.psi_reading={reading}",
                                                       f"regulator.force_n={f2}"])
                rows.append({"drive": "current", "psi_reading": reading, "psi": psi, "f2_n": f2, "book_2a_mm": book, **r})
                print(f"current {reading:10s} psi {psi:4.2f} F2 {f2:5d} N: 2A {r['double_amplitude_mm']:6.3f} mm "
                      f"(ratio {r['frequency_ratio']:.3f}, impacts {r['impacts']}); book {book} mm", flush=True)
    for f2, book in BOOK[0.1].items():
        r = point("amplitude_control_f2_voltage.xml", ["magnet.voltage_v=146", "machine.psi=0.1", f"regulator.force_n={f2}"])
        rows.append({"drive": "voltage", "psi_reading": "absorption", "psi": 0.1, "f2_n": f2, "book_2a_mm": book, **r})
        print(f"voltage absorption psi 0.10 F2 {f2:5d} N: 2A {r['double_amplitude_mm']:6.3f} mm "
              f"(ratio {r['frequency_ratio']:.3f}); book {book} mm", flush=True)
    write_results("amplitude_control_f2", {"seconds": SECONDS, "rows": rows, "wall_s": time.perf_counter() - start})
    return 0
