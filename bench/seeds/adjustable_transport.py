"""Transport against alpha on the exciter with an adjustable vibration direction (seed 000 Part I §1.4.6, Fig. I.21).

scenes/adjustable_exciter_loaded.xml: the springs' axis turned by alpha = 0, 10, 20, 30, 40 deg
against the magnet's force (20 deg to the horizontal), longitudinal / transverse frequencies
52 / 48 Hz, and the eight-shaped setting (100 / 50 Hz, alpha 10 deg); a 0.45 kg block on the
trough. Per setting: the trough's path (summary `trajectory`: shape, ellipse ratio, harmonics),
the bottom's motion under the block (amplitude, angle to the bottom, ellipse ratio), the block's
throw number, transport velocity and vertical trajectory (vibro.analysis.load_trajectory).

    python bench/adjustable_transport.py

Writes bench/results/adjustable_transport.json (about 20 s on one core).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.design_error_transport import load_figures  # noqa: E402
from vibro.core.scene import load  # noqa: E402
from vibro.experiments.run import simulate  # noqa: E402
from vibro.core.versions import versions  # noqa: E402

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


def main() -> int:
    start = time.perf_counter()
    rows = []
    for settings in SETTINGS:
        rows.append(measure(settings))
        r, t = rows[-1], rows[-1]["trajectory"]
        print(f"{' '.join(settings):60s}: {t['shape']:12s} ratio {t['ellipse_ratio']:.2f}, bed point "
              f"{r['load_bed_point_amplitude_mm']:.3f} mm at {r['load_bed_point_vibration_angle_deg']:.1f} deg, "
              f"Gamma {r['load_throw_number']:.2f}, V {r['load_transport_velocity_mm_s']:.1f} mm/s, "
              f"hop {r['load_hop_height_mm']:.3f} mm", flush=True)
    out = ROOT / "bench" / "results" / "adjustable_transport.json"
    out.write_text(json.dumps({"versions": versions(), "scene": str(SCENE.relative_to(ROOT)), "seconds": SECONDS,
                               "rows": rows, "wall_s": time.perf_counter() - start}, indent=1) + "\n")
    print(f"wrote {out} ({time.perf_counter() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
