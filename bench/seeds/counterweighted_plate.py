"""Transport over counterweighted elastic plates against a rigid bottom (seed 000 Part I §2.5, Fig. I.33).

scenes/counterweighted_plate.xml (kinematic frame A = 0.2 mm, 50 Hz, beta = 30 deg, throw number
1.0; ten plates hinged at their downstream edges) with the plates' tuning varied: stiff
(n = 0.1, plate at 500 Hz: a rigid bottom), the book's multiples n = 1, 2, 3 of eq. I.65
(plate at 50, 25, 16.7 Hz) with the 2 kg counterweights, and a plain elastic plate (no
counterweight) at n = 2. For each, three loads: the bed of 400 spheres, the same bed of cubes
(which cannot roll), and a single cube (mu 0.5, e 0.1):
the plate's rotation, the normal amplitude of its free edge (relative and in space) and its
phase against the frame, transport velocity and airborne share; for the cube also the
material-point theory over the plate's local motion (harmonic mean along the plate).

    python -m bench run counterweighted_plate [--seconds 3]

Writes bench/results/counterweighted_plate.json (about 70 s per case, 5 cases, 6 min).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.references import point_theory

SCENE = ROOT / "scenes" / "counterweighted_plate.xml"
CASES = {
    "rigid (n = 0.1)": ["plates.multiple=0.1"],
    "counterweighted, n = 1": ["plates.multiple=1"],
    "counterweighted, n = 2": ["plates.multiple=2"],
    "counterweighted, n = 3": ["plates.multiple=3"],
    "plain plate, n = 2": ["plates.multiple=2", "plates.counterweight_kg=0"],
}
CUBE = ["load.count=1", "load.shape=box", "load.radius_spread=0", "load.restitution=0.1", "load.wall_restitution=0.1",
        "load.fill_start_m=0.32", "load.fill_length_m=0.02", "load.feed=periodic", "load.settle_s=0.1", "load.friction=0.5"]


def point_velocity(scene, relative_edge_mm: float, phase_deg: float, points: int = 10) -> float:
    """Material-point transport over one plate: the frame's motion plus the plate's normal motion,
    growing linearly from the hinge to the free edge (relative amplitude and phase as measured),
    as the harmonic mean of the local velocities [mm/s]."""
    drive = scene.force("drive").p
    beta = math.radians(drive["angle_deg"])
    along, normal = drive["amplitude_m"] * math.cos(beta), drive["amplitude_m"] * math.sin(beta)
    plate = relative_edge_mm * 1e-3 * math.cos(math.radians(phase_deg))     # its in-phase part
    local = []
    for share in (np.arange(points) + 0.5) / points:
        z = normal + plate * share
        v = point_theory.simulate_point(math.hypot(along, z), drive["frequency_hz"], math.atan2(z, along), 0.0, 0.5,
                                        e=0.1).mean_velocity
        local.append(v)
    local = np.array(local)
    return float(1e3 / np.mean(1.0 / local)) if np.all(local > 0) else float("nan")


def case(settings: list[str], seconds: float) -> dict:
    row = {}
    for kind, extra in (("bed", []), ("box_bed", ["load.shape=box"]), ("cube", CUBE)):
        scene = load(SCENE, settings + extra)
        summary, _ = simulate(scene, seconds)
        plates, bed = summary["plates"], summary["load"]
        row[kind] = {"transport_velocity_mm_s": bed["transport_velocity_mm_s"],
                     "airborne_fraction": bed["airborne_fraction"], "bed_height_mm": bed["bed_height_mm"],
                     "wall_time_s": summary["wall_time_s"]}
        row.setdefault("plates", plates)
        if kind == "cube":
            row[kind]["point_theory_mm_s"] = point_velocity(scene, plates["edge_relative_amplitude_mm"],
                                                            plates["edge_phase_to_frame_deg"])
    return row


@suite.case(results=("counterweighted_plate.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--out", help="the results file (default bench/results/counterweighted_plate.json)")
    args = parser.parse_args(argv)
    rows = {}
    for name, settings in CASES.items():
        r = rows[name] = case(settings, args.seconds)
        p = r["plates"]
        print(f"{name:24s} plate {p['plate_frequency_hz']:6.1f} Hz, rotation {p['rotation_amplitude_rad']:.2e} rad, edge "
              f"{p['edge_total_amplitude_mm']:.3f} mm ({p['edge_phase_to_frame_deg']:+.0f} deg) vs frame "
              f"{p['frame_normal_amplitude_mm']:.3f} mm; bed {r['bed']['transport_velocity_mm_s']:6.1f} mm/s "
              f"(airborne {r['bed']['airborne_fraction']:.2f}), box bed {r['box_bed']['transport_velocity_mm_s']:6.1f} mm/s, cube {r['cube']['transport_velocity_mm_s']:6.1f} mm/s "
              f"(point theory {r['cube']['point_theory_mm_s']:.1f})", flush=True)
    write_results("counterweighted_plate", {"scene": str(SCENE.relative_to(ROOT)), "seconds": args.seconds,
                                           "cases": rows}, args.out)
    return 0
