"""Transport over an elastic trough bottom in and out of phase with the frame (seed 000 Part I ch. 2).

scenes/elastic_bottom.xml (kinematic frame, beta = 30 deg, throw number 1.0; 400 spheres
r = 5 mm recirculated) with the bottom plate's thickness varied so that its first mode (p_11 of
the simply supported plate, eq. I.48) lies above the drive (the bottom bows in phase with the
frame), in resonance, or below it (out of phase). For each: the first mode, the middle tile's
deflection amplitude and its phase against the frame's normal displacement, the transport
velocity, the airborne share and the bed height.

    python -m bench run elastic_bottom [--seconds 4] [--thickness 0.01 0.0025 0.002 0.0017 0.0014 0.0012]
    python -m bench run elastic_bottom --study     # the book's 25 / 50 / 100 Hz frames, mode at f + 2, f, f - 2 Hz

Writes bench/results/elastic_bottom.json (about 60 s per case; --study: 12 cases, about 12 min,
to bench/results/elastic_bottom_study.json).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.harmonics import harmonic
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.plugins.elastic.elastic_bottom import plate_frequencies_hz

SCENE = ROOT / "scenes" / "elastic_bottom.xml"


def run(thickness: float, seconds: float, frequency_hz: float = 50.0) -> dict:
    omega = 2.0 * math.pi * frequency_hz
    amplitude = 9.81 / (omega * omega * math.sin(math.radians(30.0)))          # throw number 1.0
    settings = [f"bottom.thickness_m={thickness}", f"drive.frequency_hz={frequency_hz}", f"drive.amplitude_m={amplitude}"]
    if frequency_hz > 60.0:
        settings.append("sim.timestep_s=0.0001")      # the plate near 100 Hz: halve the step
    scene = load(SCENE, settings)
    summary, record = simulate(scene, seconds)
    dt = float(scene.model.opt.timestep)
    part = record.time >= 0.5 * seconds
    frequency = scene.force("drive").p["frequency_hz"]
    frame = harmonic(record["drive.displacement_normal_m"][part], dt, frequency)
    plate = harmonic(record["bottom.deflection_middle_m"][part], dt, frequency)
    p = scene.force("bottom").p
    first = float(plate_frequencies_hz(p["length_m"], p["width_m"], thickness, p["youngs_modulus_pa"],
                                       p["poisson_ratio"], p["density_kg_m3"], 1, 1)[0, 0])
    load_figures = summary["load"]
    return {"frame_frequency_hz": frequency_hz, "thickness_m": thickness, "first_mode_hz": first,
            "frame_normal_amplitude_mm": abs(frame) * 1e3, "middle_deflection_amplitude_mm": abs(plate) * 1e3,
            "deflection_phase_deg": math.degrees(np.angle(plate / frame)) if abs(frame) > 0 else None,
            "transport_velocity_mm_s": load_figures["transport_velocity_mm_s"],
            "transport_window_s": load_figures["transport_window_s"],
            "transport_velocity_steady": load_figures["transport_velocity_steady"],
            "transport_velocity_drift_mm_s": load_figures["transport_velocity_drift_mm_s"],
            "airborne_fraction": load_figures["airborne_fraction"], "bed_height_mm": load_figures["bed_height_mm"],
            "wall_time_s": summary["wall_time_s"]}


@suite.case(results=("elastic_bottom.json", "elastic_bottom_study.json"))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=4.0,
                        help="simulated time (1 s leaves the beds the bottom throws still speeding up)")
    parser.add_argument("--thickness", type=float, nargs="+", default=[0.01, 0.0025, 0.002, 0.0017, 0.0014, 0.0012])
    parser.add_argument("--study", action="store_true", help="the 25 / 50 / 100 Hz study")
    parser.add_argument("--out", help="the results file (default bench/results/elastic_bottom.json, with --study "
                        "elastic_bottom_study.json)")
    args = parser.parse_args(argv)
    t50 = 0.0017 / 50.61931767                      # thickness per hertz of the first mode [m/Hz]
    if args.study:
        cases = [(f, t) for f in (25.0, 50.0, 100.0) for t in (0.01, (f + 2) * t50, f * t50, (f - 2) * t50)]
    else:
        cases = [(50.0, t) for t in args.thickness]
    rows = []
    for frequency, t in cases:
        r = run(t, args.seconds, frequency)
        rows.append(r)
        print(f"f {frequency:5.1f} Hz, t {t * 1e3:5.2f} mm: first mode {r['first_mode_hz']:6.1f} Hz, middle deflection "
              f"{r['middle_deflection_amplitude_mm']:.3f} mm at {r['deflection_phase_deg']:+.0f} deg to the frame "
              f"({r['frame_normal_amplitude_mm']:.3f} mm), transport {r['transport_velocity_mm_s']:.1f} mm/s "
              f"({'steady' if r['transport_velocity_steady'] else 'NOT steady'}, drift "
              f"{r['transport_velocity_drift_mm_s']:+.1f} mm/s over {r['transport_window_s'][0]:.1f}-"
              f"{r['transport_window_s'][1]:.1f} s), "
              f"airborne {r['airborne_fraction']:.2f}, bed {r['bed_height_mm']:.1f} mm", flush=True)
    write_results("elastic_bottom_study" if args.study else "elastic_bottom", {"seconds": args.seconds, "runs": rows},
                  args.out)
    return 0

