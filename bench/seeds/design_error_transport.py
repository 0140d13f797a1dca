"""Transport and the load's trajectory against the design errors (seed 000 Part I §1.4.5, Fig. I.12-I.20).

The book's method: tune a parasitic vibration of the trough near the 50 Hz operating frequency,
vary an error, and watch the load's transport velocity V and its vertical trajectory z3. Here
the three-mass machine scenes/em_feeder_spatial_loaded.xml (reactive mass, trough and a 0.45 kg
block, each free in six directions; throw number about 1.8 under the block):

- tuned: the trough's transverse springs stiffened from 450 to 700 kN/m, which puts its coupled
  transverse-torsion mode at 49.8 Hz (`vibro modes`; 43.8 Hz as shipped, the detuned baseline);
- errors: the angular error phi0 (the force turned sideways about the vertical, exciting the
  transverse vibration, Fig. I.12 / I.16) and the eccentricity e_y (torsion and yaw, Fig. I.14),
  0 to 0.15 rad and 0 to 15 mm, tuned and detuned; and psi0 (the force turned in the vertical
  plane, which changes the vibration angle itself; no mode needs tuning), 0 to 0.15 rad.

    python bench/design_error_transport.py

Writes bench/results/design_error_transport.json (about 1 min on one core).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vibro.analysis.load_trajectory import load_trajectory  # noqa: E402
from vibro.core.scene import load  # noqa: E402
from vibro.core.machine import bulk_load  # noqa: E402
from vibro.experiments.run import simulate  # noqa: E402
from vibro.core.versions import versions  # noqa: E402

SCENE = ROOT / "scenes" / "em_feeder_spatial_loaded.xml"
SECONDS = 1.5
TUNED = {"tuned": ["mjcf.joint.spring_transverse.stiffness=700000"], "detuned": []}
SERIES = (("phi0_rad", (0.05, 0.10, 0.15), ("tuned", "detuned")),
          ("ey_m", (0.005, 0.010, 0.015), ("tuned", "detuned")),
          ("psi0_rad", (0.05, 0.10, 0.15), ("detuned",)))
TROUGH = ("trough_double_amplitude_mm", "vibration_angle_deg", "transverse_double_amplitude_mm",
          "vertical_double_amplitude_mm", "rocking_amplitude_rad", "torsion_amplitude_rad", "yaw_amplitude_rad")
LOAD = ("transport_velocity_mm_s", "transport_velocity_block_spread_mm_s", "throw_number",
        "bed_point_amplitude_mm", "bed_point_vibration_angle_deg")


def measure(settings: list[str], seconds: float = SECONDS) -> dict:
    """Trough and load figures of one run of the loaded spatial feeder."""
    scene = load(SCENE, settings)
    summary, record = simulate(scene, seconds)
    figures = {k: summary[k] for k in TROUGH}
    figures.update(load_figures(scene, record, summary["load"], summary["load"]["transport_window_s"], 50.0))
    return figures


def load_figures(scene, record, loaded: dict, window: list[float], frequency_hz: float) -> dict:
    """The block's transport figures and its trajectory over ``window``, keys prefixed ``load_``."""
    figures = {f"load_{k}": loaded[k] for k in LOAD}
    figures.update({f"load_{k}": v for k, v in load_trajectory(
        bulk_load(scene), record, scene.machine["trough"], window, frequency_hz).items()})
    return figures


def main() -> int:
    start = time.perf_counter()
    rows = []
    for error, values, tunings in SERIES:
        for tuning in tunings:
            for value in (0.0,) + values:          # the error-free machine once per tuning
                if value == 0.0 and any(r["tuning"] == tuning and r["value"] == 0.0 for r in rows):
                    continue
                settings = TUNED[tuning] + [f"errors.{error}={value}"]
                rows.append({"error": error if value else "none", "value": value, "tuning": tuning,
                             **measure(settings)})
                r = rows[-1]
                print(f"{tuning:8s} {error:9s} {value:6.3f}: V {r['load_transport_velocity_mm_s']:6.1f} mm/s, "
                      f"Gamma {r['load_throw_number']:.2f}, hop {r['load_hop_height_mm']:.3f} mm, "
                      f"z3 {r['load_vertical_double_amplitude_mm']:.3f} mm, y3 {r['load_transverse_double_amplitude_mm']:.3f} mm, "
                      f"trough y {r['transverse_double_amplitude_mm'] * 1e3:.1f} um, torsion {r['torsion_amplitude_rad']:.2e}",
                      flush=True)
    out = ROOT / "bench" / "results" / "design_error_transport.json"
    out.write_text(json.dumps({"versions": versions(), "scene": str(SCENE.relative_to(ROOT)), "seconds": SECONDS,
                               "tunings": TUNED, "rows": rows, "wall_s": time.perf_counter() - start}, indent=1) + "\n")
    print(f"wrote {out} ({time.perf_counter() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
