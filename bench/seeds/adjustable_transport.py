"""Transport against alpha on the exciter with an adjustable vibration direction (seed 000 Part I §1.4.6, Fig. I.21).

scenes/adjustable_exciter_loaded.xml: the springs' axis turned by alpha = 0, 10, 20, 30, 40 deg
against the magnet's force (20 deg to the horizontal), longitudinal / transverse frequencies
52 / 48 Hz, and the eight-shaped setting (100 / 50 Hz, alpha 10 deg); a 0.45 kg block on the
trough. Per setting: the trough's path (summary `trajectory`: shape, ellipse ratio, harmonics),
the bottom's motion under the block (amplitude, angle to the bottom, ellipse ratio), the block's
throw number, transport velocity and vertical trajectory (vibro.analysis.load_trajectory).

    python -m bench run adjustable_transport

Writes bench/results/adjustable_transport.json (about 20 s on one core).
"""

from __future__ import annotations

import argparse
import time

from bench.seeds.block import load_figures
from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "adjustable_exciter_loaded.xml"
SECONDS = 1.5
SETTINGS = [[f"axis.angle_deg={a}"] for a in (0, 10, 20, 30, 40)] + [
    ["axis.angle_deg=10", "axis.longitudinal_hz=100", "axis.transverse_hz=50"]]


def measure(settings: list[str], seconds: float = SECONDS) -> dict:
    """The trough's path and the block's transport for one setting."""
    scene = load(SCENE, settings)
    summary, record = simulate(scene, seconds)
    out = {"settings": settings, "trajectory": summary["trajectory"],
           "trough_double_amplitude_mm": summary["trough_double_amplitude_mm"]}
    out.update(load_figures(scene, record, summary["load"], summary["load"]["transport_window_s"], 50.0))
    return out


@suite.case(results=("adjustable_transport.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    start = time.perf_counter()
    rows = []
    for settings in SETTINGS:
        rows.append(measure(settings))
        r, t = rows[-1], rows[-1]["trajectory"]
        print(f"{' '.join(settings):60s}: {t['shape']:12s} ratio {t['ellipse_ratio']:.2f}, bed point "
              f"{r['load_bed_point_amplitude_mm']:.3f} mm at {r['load_bed_point_vibration_angle_deg']:.1f} deg, "
              f"Gamma {r['load_throw_number']:.2f}, V {r['load_transport_velocity_mm_s']:.1f} mm/s, "
              f"hop {r['load_hop_height_mm']:.3f} mm", flush=True)
    write_results("adjustable_transport", {"scene": str(SCENE.relative_to(ROOT)), "seconds": SECONDS, "rows": rows,
                                           "wall_s": time.perf_counter() - start})
    return 0
