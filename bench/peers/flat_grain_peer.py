"""Row 3 against the peer: one rigid grain of spheres on the kinematic trough, in vibro.dem and in
LIGGGHTS 3.8 (fix multisphere, bench/peers/liggghts/grain.in), against the material-point theory.

Three flat grains (radius 5 mm, 2500 kg/m^3): the test's tablet (4 spheres of 0.6 r in a square of
side r), a wider square (side 2 r) and a hexagon (7 spheres of 0.6 r, r from the centre). E = 1e9
Pa, nu = 0.3, mu = 0.5, 50 Hz, beta = 30 deg, on a plane, 3 us steps; settled 0.3 s, 10 periods of
run-in, 30 timed.

1. Drops: the grain meets the floor flat at 0.3 m/s (no gravity); its restitution in both codes
   against dem.flat_landing_restitution (each contact takes the grain's mass: sqrt(n) times the
   damping on n spheres at once).
2. Transport at Gamma 2 and 3, the grain free to turn or not turning (vibro: rotation=locked;
   LIGGGHTS: tflag off off off), with the contacts' e = 0.1 (the flat grain does not rebound)
   and with the e that gives the flat grain a restitution of 0.1; vibro with both Coulomb caps
   (total, and spring as LIGGGHTS). Reference: vibro.references.point_theory.simulate_point with
   the grain's flat restitution (Coulomb impulse at landing).
3. The test's case over Gamma 0.5 to 3 (tablet, not turning, flat restitution 0.1).
4. The normal force that never pulls (vibro: limit_force=on; LIGGGHTS: limitForce on): the
   drops, against dem.flat_landing_restitution(e, n, limit_force=True) (the damped Hertz
   contact's equation of motion, integrated to where its force would pull), and transport at
   Gamma 2 and 3 with the contacts' e = 0.1, against the theory at that rebound.

    python -m bench run flat_grain_peer [--no-peer]

Writes bench/results/flat_grain_peer.json (about 12 min with the peer).
"""

from __future__ import annotations

import argparse
import math
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from bench.peers import liggghts_peer
from bench import suite
from bench.suite import ROOT, write_results

RADIUS, YOUNGS, TIMESTEP, DROP_STEP, DROP_SPEED = 0.005, 1e9, 3e-6, 3e-7, 0.3
SHAPES = {
    "tablet (test)": [[sx * 0.5, sy * 0.5, 0.0, 0.6] for sx in (-1, 1) for sy in (-1, 1)],
    "wide square": [[sx * 1.0, sy * 1.0, 0.0, 0.6] for sx in (-1, 1) for sy in (-1, 1)],
    "hexagon": [[0.0, 0.0, 0.0, 0.6]] + [[math.cos(a), math.sin(a), 0.0, 0.6] for a in np.arange(6) * math.pi / 3],
}
DECK = ROOT / "bench" / "peers" / "liggghts" / "grain.in"


def peer(members: list, variables: dict) -> dict:
    """One LIGGGHTS run of the deck on this grain (members in units of RADIUS)."""
    with tempfile.TemporaryDirectory(prefix="vibro_grain_") as work:
        work = Path(work)
        (work / "grain.ms").write_text("".join(" ".join(f"{RADIUS * v:.12g}" for v in m) + "\n" for m in members))
        values = {"E": YOUNGS, "nsph": len(members), "msfile": "grain.ms", "dt": TIMESTEP, **variables}
        log, _ = liggghts_peer.run_deck(values, work, deck=DECK)
        if variables.get("drop"):
            return {"restitution": liggghts_peer.marker(log, "PEER_REBOUND")["vz"] / DROP_SPEED}
        a, b = liggghts_peer.marker(log, "PEER_X0"), liggghts_peer.marker(log, "PEER_X1")
        spread = max(float(line.split()[2]) for line in (work / "spread.txt").read_text().splitlines()
                     if line.startswith("PEER_SPREAD"))
        span = 2 * RADIUS * max(math.hypot(m[0], m[1]) for m in members)
        return {"velocity_mm_s": 1e3 * (b["x"] - a["x"]) / (b["t"] - a["t"]),
                "tilt_max_deg": math.degrees(math.asin(min(1.0, spread / span)))}


def ours(members: list, gamma: float, e: float, rotation: str, cap: str, limit: str) -> dict:
    from vibro.experiments.flat_grain import grain_on_trough

    velocity, tilts = grain_on_trough(np.array(members), gamma, e, YOUNGS, TIMESTEP, rotation=rotation,
                                      tangential_cap=cap, limit_force=limit)
    return {"velocity_mm_s": 1e3 * velocity, "tilt_max_deg": float(np.max(tilts))}


@suite.case(results=("flat_grain_peer.json",))
def main(argv: list[str] | None = None) -> int:
    from vibro.experiments.flat_grain import flat_drop, point_on_trough
    from vibro.plugins.load import dem

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-peer", action="store_true", help="vibro and the theory only")
    args = parser.parse_args(argv)
    with_peer = not args.no_peer and liggghts_peer.available() and DECK.exists()
    if not with_peer:
        print("LIGGGHTS is not run (--no-peer, or no liggghts binary on PATH)")
    pool = ThreadPoolExecutor(max_workers=1)   # each peer run beside our own of the same case
    out = {"peer": liggghts_peer.version() if with_peer else None,
           "case": {"radius_m": RADIUS, "youngs_modulus": YOUNGS, "timestep_s": TIMESTEP, "friction": 0.5,
                    "frequency_hz": 50.0, "beta_deg": 30.0}, "drops": [], "runs": []}

    for limit in ("off", "on"):
        for name, members in SHAPES.items():
            for e in (0.1, 0.5):
                job = pool.submit(peer, members, {"drop": 1, "e": e, "dt": DROP_STEP, "h": 0.6 * RADIUS + 5e-5,
                                                  "vdrop": DROP_SPEED, "nrun": 6000, "limit": limit}) \
                    if with_peer else None
                row = {"shape": name, "spheres": len(members), "e": e, "limit_force": limit,
                       "flat_restitution_formula": dem.flat_landing_restitution(e, len(members), limit == "on"),
                       "vibro": flat_drop(np.array(members), e, YOUNGS, DROP_STEP, DROP_SPEED, limit_force=limit),
                       "liggghts": job.result()["restitution"] if job else None}
                out["drops"].append(row)
                print(f"drop {name:14} e {e} limit_force {limit}: formula {row['flat_restitution_formula']:.4f}, "
                      f"vibro {row['vibro']:.4f}, "
                      f"LIGGGHTS {row['liggghts'] if row['liggghts'] is None else round(row['liggghts'], 4)}", flush=True)

    cases = [(name, gamma, flat, rotation, "off") for name in SHAPES for gamma in (2.0, 3.0) for flat in (None, 0.1)
             for rotation in ("free", "locked")]
    cases += [("tablet (test)", gamma, 0.1, "locked", "off") for gamma in (0.5, 0.8, 1.2)]
    cases += [(name, gamma, None, rotation, "on") for name in SHAPES for gamma in (2.0, 3.0)
              for rotation in ("free", "locked")]
    for name, gamma, flat, rotation, limit in cases:
        members = SHAPES[name]
        n = len(members)
        e = 0.1 if flat is None else dem.restitution_for_flat_landing(flat, n)
        e_flat = dem.flat_landing_restitution(e, n, limit == "on")
        amplitude = liggghts_peer.amplitude_from_gamma(gamma, 50.0, 30.0)
        job = pool.submit(peer, members, {"e": e, "A": amplitude, "h": 0.6 * RADIUS + 1e-4, "limit": limit,
                                          "rotflags": "tflag off off off" if rotation == "locked" else " "}) \
            if with_peer else None
        theory = 1e3 * point_on_trough(gamma, e_flat)
        row = {"shape": name, "gamma": gamma, "rotation": rotation, "limit_force": limit, "e": e,
               "flat_restitution": e_flat, "theory_mm_s": theory,
               "vibro_total_cap": ours(members, gamma, e, rotation, "total", limit),
               "vibro_spring_cap": ours(members, gamma, e, rotation, "spring", limit),
               "liggghts": job.result() if job else None}
        out["runs"].append(row)
        text = ", ".join(f"{k} {row[k]['velocity_mm_s']:.2f} ({100 * (row[k]['velocity_mm_s'] / theory - 1):+.1f} %, "
                         f"tilt {row[k]['tilt_max_deg']:.2f})" for k in ("vibro_total_cap", "vibro_spring_cap", "liggghts")
                         if row[k])
        print(f"{name:14} Gamma {gamma} {rotation:6} limit {limit:3} e {e:.3f} (flat {e_flat:.3f}): theory {theory:.2f}; "
              f"{text}",
              flush=True)
    write_results("flat_grain_peer", out)
    return 0
