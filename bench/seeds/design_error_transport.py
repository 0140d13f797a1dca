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

    python -m bench run design_error_transport

Writes bench/results/design_error_transport.json (about 1 min on one core).
"""

from __future__ import annotations

import argparse
import time

from bench.seeds.block import load_figures
from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "em_feeder_spatial_loaded.xml"
SECONDS = 1.5
TUNED = {"tuned": ["mjcf.joint.spring_transverse.stiffness=700000"], "detuned": []}
SERIES = (("phi0_rad", (0.05, 0.10, 0.15), ("tuned", "detuned")),
          ("ey_m", (0.005, 0.010, 0.015), ("tuned", "detuned")),
          ("psi0_rad", (0.05, 0.10, 0.15), ("detuned",)))
TROUGH = ("trough_double_amplitude_mm", "vibration_angle_deg", "transverse_double_amplitude_mm",
          "vertical_double_amplitude_mm", "rocking_amplitude_rad", "torsion_amplitude_rad", "yaw_amplitude_rad")


def measure(settings: list[str], seconds: float = SECONDS) -> dict:
    """Trough and load figures of one run of the loaded spatial feeder."""
    scene = load(SCENE, settings)
    summary, record = simulate(scene, seconds)
    figures = {k: summary[k] for k in TROUGH}
    figures.update(load_figures(scene, record, summary["load"], summary["load"]["transport_window_s"], 50.0))
    return figures


@suite.case(results=("design_error_transport.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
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
    write_results("design_error_transport", {"scene": str(SCENE.relative_to(ROOT)), "seconds": SECONDS,
                                             "tunings": TUNED, "rows": rows, "wall_s": time.perf_counter() - start})
    return 0
