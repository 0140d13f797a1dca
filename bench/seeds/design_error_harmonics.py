"""Transport against the design errors near the superharmonic (100 Hz) and subharmonic (25 Hz)
modes (seed 000 Part I §1.4.5: Fig. I.14, I.17 "subharmonic resonant mode", Fig. I.19-I.20
"superharmonic resonance mode (100 Hz)").

The 50 Hz three-mass machine scenes/em_feeder_spatial_loaded.xml (0.45 kg block, throw number
about 1.8) with its trough's transverse-torsion mode (torsion about the trough's length coupled
with the transverse motion) tuned by the transverse and torsional joint stiffnesses
(`vibro modes`, bulk load excluded):

- 100 Hz: tuned k_y = 3.0 MN/m, k_rx = 25 kN m/rad -> 100.4 Hz (zeta 0.030; neighbours 52.5 Hz
  working and 141.2 Hz); detuned k_y = 5.5 MN/m, k_rx = 45.5 kN m/rad -> 135.3 Hz (neighbours
  52.5 and 190 Hz). The diode-fed magnet's pull has a strong 100 Hz harmonic that drives it.
- 25 Hz: tuned k_y = 190 kN/m -> 25.1 Hz (zeta 0.056; the 27.0 Hz rocking mode lies in the
  vibration plane and is decoupled by symmetry); detuned as shipped, 43.8 Hz. The half-wave
  pull has no 25 Hz harmonic: a 25 Hz parasitic vibration could only arise parametrically.
  (Seed 000's own 25/50 machine, scenes/em_feeder_25_50.xml, does not enter its subharmonic
  mode in this model: it settles after 7 s at the forced 50 Hz, 0.46 mm, throw number 0.79,
  docs/validation/design_errors.md; so the subharmonic study is made on this 50 Hz machine.)

Errors phi0 (the force turned about the vertical) 0 to 0.15 rad and e_y (sideways eccentricity)
0 to 15 mm, tuned and detuned. Each row gives the trough's parasitic motion at 25, 50 and
100 Hz (vibro.analysis.parasitic_harmonics), the load's transport velocity and its trajectory
(vibro.analysis.load_trajectory).

    python -m bench run design_error_harmonics [--harmonic 100|25|all]

Writes bench/results/design_error_harmonics.json (about 1.5 min on one core; one harmonic:
design_error_harmonics_100hz.json, _25hz.json).
"""

from __future__ import annotations

import argparse
import time

from bench.seeds.block import load_figures
from bench import suite
from bench.suite import ROOT, write_results
from vibro.analysis.parasitic_harmonics import parasitic_harmonics
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "em_feeder_spatial_loaded.xml"
SECONDS = 1.5
FREQUENCIES_HZ = (25.0, 50.0, 100.0)
K_Y, K_RX = "mjcf.joint.spring_transverse.stiffness", "mjcf.joint.spring_rx.stiffness"
STUDIES = {
    "100": {"mode_hz": {"tuned": 100.4, "detuned": 135.3},
            "tunings": {"tuned": [f"{K_Y}=3000000", f"{K_RX}=25000"], "detuned": [f"{K_Y}=5500000", f"{K_RX}=45500"]}},
    "25": {"mode_hz": {"tuned": 25.1, "detuned": 43.8},
           "tunings": {"tuned": [f"{K_Y}=190000"], "detuned": []}},
}
ERRORS = (("phi0_rad", (0.05, 0.10, 0.15)), ("ey_m", (0.005, 0.010, 0.015)))


def measure(settings: list[str], seconds: float = SECONDS) -> dict:
    """Trough harmonics and load figures of one run of the loaded spatial feeder."""
    scene = load(SCENE, settings)
    summary, record = simulate(scene, seconds)
    window = summary["load"]["transport_window_s"]
    figures = {k: summary[k] for k in ("trough_double_amplitude_mm", "transverse_double_amplitude_mm",
                                       "torsion_amplitude_rad", "yaw_amplitude_rad")}
    figures.update(parasitic_harmonics(scene, record, window, FREQUENCIES_HZ))
    figures.update(load_figures(scene, record, summary["load"], window, 50.0))
    return figures


@suite.case(results=("design_error_harmonics.json", "design_error_harmonics_*hz.json"))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--harmonic", choices=("100", "25", "all"), default="all",
                        help="the mode tuned near 100 Hz, near 25 Hz, or both (default)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    rows = []
    studies = [s for s in STUDIES if args.harmonic in (s, "all")]
    for study in studies:
        f = float(study)
        for tuning, settings in STUDIES[study]["tunings"].items():
            cases = [("none", 0.0)] + [(e, v) for e, values in ERRORS for v in values]
            for error, value in cases:
                extra = [f"errors.{error}={value}"] if value else []
                rows.append({"study_hz": f, "tuning": tuning, "mode_hz": STUDIES[study]["mode_hz"][tuning],
                             "error": error, "value": value, **measure(settings + extra)})
                r = rows[-1]
                print(f"{study:>3s} Hz {tuning:8s} {error:9s} {value:6.3f}: V {r['load_transport_velocity_mm_s']:6.1f} mm/s, "
                      f"hop {r['load_hop_height_mm']:.3f} mm, z3 {r['load_vertical_double_amplitude_mm']:.3f} mm, "
                      f"y3 {r['load_transverse_double_amplitude_mm'] * 1e3:.0f} um; trough y at {f:g} / 50 Hz "
                      f"{r[f'transverse_{f:g}hz_double_amplitude_mm'] * 1e3:.2f} / {r['transverse_50hz_double_amplitude_mm'] * 1e3:.2f} um, "
                      f"torsion {r[f'torsion_{f:g}hz_amplitude_rad']:.2e} / {r['torsion_50hz_amplitude_rad']:.2e} rad",
                      flush=True)
    suffix = "" if args.harmonic == "all" else f"_{args.harmonic}hz"
    write_results(f"design_error_harmonics{suffix}", {"scene": str(SCENE.relative_to(ROOT)), "seconds": SECONDS,
                                                      "studies": STUDIES, "rows": rows,
                                                      "wall_s": time.perf_counter() - start})
    return 0
