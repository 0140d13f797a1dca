"""Loaded machines on both particle engines: the same figures from MuJoCo's contacts and vibro.dem.

The 50 Hz electromagnetic feeder carrying 400 spheres (scenes/em_feeder_50hz_loaded.xml, r = 5 mm)
and the inertial conveyor of seed 001 carrying 1000 (scenes/inertial_conveyor_loaded.xml,
r = 7 mm, 10 s), each with ``load.engine=mujoco`` (the scene's settings) and ``load.engine=dem``
(E = 1e7 Pa, nu = 0.3, the same e and mu; a step under half the Rayleigh time), three pour seeds
each. Figures: the machine's response (trough double amplitude and response frequency, coil
current; the conveyor's work-direction amplitude and rotor speed) and the load's (transport
velocity, per section, normal force on the bottom against the load's weight). The engines agree
where the difference of their seed means is within the seeds' spread.

    python bench/dem_machines.py [--machines feeder conveyor] [--seeds 1 2 3]

Writes bench/results/dem_machines.json (about 15 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vibro.core.scene import load  # noqa: E402
from vibro.analysis.summary import simulate, versions  # noqa: E402

# the scenes run on the native engine; MuJoCo's contacts at the settings of their own tables
# (the scenes' comments): 0.2 ms on the feeder, 0.4 ms on the conveyor
MACHINES = {
    "feeder": (ROOT / "scenes" / "em_feeder_50hz_loaded.xml", 1.5,
               {"mujoco": ["load.engine=mujoco", "sim.timestep_s=2e-4"], "dem": ["sim.timestep_s=1e-4"]}),
    # the conveyor's settled bed takes about 5 s to reach its transport velocity: 10 s, the
    # summary over the last 5
    "conveyor": (ROOT / "scenes" / "inertial_conveyor_loaded.xml", 10.0,
                 {"mujoco": ["load.engine=mujoco", "sim.timestep_s=4e-4"], "dem": ["sim.timestep_s=2.5e-4"]}),
}
DEM = ["load.engine=dem", "load.youngs_modulus_pa=1e7", "load.poisson_ratio=0.3"]


def figures(summary: dict, record) -> dict:
    load = summary.get("load", {})
    out = {key: summary.get(key) for key in ("trough_double_amplitude_mm", "dominant_frequency_hz", "current_rms_a",
                                             "work_direction_double_amplitude_mm", "rotor_speed_hz")
           if summary.get(key) is not None}
    if isinstance(out.get("rotor_speed_hz"), list):
        out["rotor_speed_hz"] = float(np.mean(out["rotor_speed_hz"]))
    for key in ("transport_velocity_mm_s", "normal_force_n", "load_weight_normal_n", "airborne_fraction"):
        out[key] = load.get(key)
    out["section_velocity_mm_s"] = [s.get("velocity_mm_s") for s in load.get("section_profile", [])]
    out["steady_from_s"] = summary.get("steady_from_s")
    # the bed's mean velocity along the trough in each whole second of the run: the run-in
    t, v = record.time, record["load.velocity_m_s"] * 1e3
    out["velocity_by_second_mm_s"] = [float(v[(t >= a) & (t < a + 1)].mean()) for a in range(int(t[-1] + 1e-9))]
    return out


def compare(rows: dict) -> dict:
    """Per figure: each engine's seed mean and spread, and whether the means agree within the
    larger spread (at least 1 % of the mean)."""
    out = {}
    keys = [k for k, v in rows["mujoco"][0].items() if isinstance(v, (int, float)) and k != "steady_from_s"]
    for key in keys:
        stats = {}
        for engine, runs in rows.items():
            values = np.array([r[key] for r in runs if r.get(key) is not None], dtype=float)
            stats[engine] = {"mean": float(values.mean()), "spread": float(values.std(ddof=1)) if len(values) > 1 else 0.0}
        allowed = max(stats["mujoco"]["spread"], stats["dem"]["spread"], 0.01 * abs(stats["mujoco"]["mean"]))
        stats["difference"] = stats["dem"]["mean"] - stats["mujoco"]["mean"]
        stats["agree"] = bool(abs(stats["difference"]) <= allowed)
        out[key] = stats
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--machines", nargs="+", default=list(MACHINES), choices=list(MACHINES))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "dem_machines.json"))
    args = parser.parse_args(argv)
    out = {"versions": versions(), "machines": {}}
    for machine in args.machines:
        path, seconds, settings = MACHINES[machine]
        rows = {"mujoco": [], "dem": []}
        for engine in ("mujoco", "dem"):
            for seed in args.seeds:
                assignments = [f"load.seed={seed}"] + settings[engine] + (DEM if engine == "dem" else [])
                start = time.perf_counter()
                summary, record = simulate(load(path, assignments), seconds)
                row = dict(figures(summary, record), seed=seed, wall_s=time.perf_counter() - start)
                rows[engine].append(row)
                print(f"{machine} {engine:6} seed {seed}: {json.dumps({k: v for k, v in row.items() if k != 'seed'})}",
                      flush=True)
        out["machines"][machine] = {"scene": str(path.relative_to(ROOT)), "seconds": seconds, "runs": rows,
                                    "comparison": compare(rows)}
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
