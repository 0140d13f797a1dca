"""A cube as a clump of spheres on the kinematic trough: how the spheres fill it decides whether
it transports as the grain that cannot roll of the material-point theory; vibro.dem against
LIGGGHTS 3.8 (fix multisphere, bench/peers/liggghts/grain.in) on the same clump.

The cube of the volume of a sphere of radius r = 5 mm (half side h = (pi/6)^(1/3) r), 2500
kg/m^3, E = 1e9 Pa, nu = 0.3, mu = 0.5, e = 0.1 at each sphere's contact, on a plane at 50 Hz,
beta = 30 deg, 3 us steps, free to turn; settled 0.3 s, 10 periods of run-in, 30 timed (as
bench/peers/flat_grain_peer.py). Fills: ``lattice N``, the N x N x N lattice of spheres of radius
h/N that touch one another and the cube's faces (8 and 27 spheres); ``corners F``, one sphere of
radius F h in each corner, touching the three faces there (8). Mass and inertia: the union of the
spheres in both codes (LIGGGHTS's Monte Carlo; vibro.dem.clump_config on a grid). Reference:
vibro.references.point_theory.simulate_point (e = 0.1, Coulomb impulse at landing), and with
e = 0, the flat landing of four spheres at e = 0.1 (dem.flat_landing_restitution).

    python -m bench run box_clump [--no-peer]

Writes bench/results/box_clump.json (about 15 min with the peer).
"""

from __future__ import annotations

import argparse
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from bench import suite
from bench.peers import liggghts_peer
from bench.peers.flat_grain_peer import DECK, RADIUS, YOUNGS, TIMESTEP, peer
from bench.suite import write_results

GAMMAS = (0.5, 0.8, 1.2, 2.0, 3.0)
E = 0.1


def fill(name: str) -> list[list[float]]:
    """The spheres (x, y, z, r per r) of the fill ``name``: ``lattice N`` (N^3 touching spheres of
    radius h/N, the cube's lattice) or ``corners F`` (8 spheres of radius F h in the corners)."""
    from vibro.plugins.load.grain_shapes import BOX_HALF

    h = BOX_HALF
    kind, value = name.split()
    if kind == "lattice":
        radius = h / int(value)
        centres = [-h + radius * (2 * k + 1) for k in range(int(value))]
        return [[x, y, z, radius] for x in centres for y in centres for z in centres]
    radius = float(value) * h
    inset = h - radius
    return [[sx * inset, sy * inset, sz * inset, radius] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]


@suite.case(results=("box_clump.json",))
def main(argv: list[str] | None = None) -> int:
    from vibro.experiments.flat_grain import grain_on_trough, point_on_trough
    from vibro.plugins.load.grain_shapes import BOX_HALF

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-peer", action="store_true", help="vibro and the theory only")
    parser.add_argument("--fills", nargs="+", default=["lattice 2", "lattice 3", "corners 0.35", "corners 0.25"])
    args = parser.parse_args(argv)
    with_peer = not args.no_peer and liggghts_peer.available() and DECK.exists()
    pool = ThreadPoolExecutor(max_workers=1)   # each peer run beside our own of the same case
    rows = []
    for name in args.fills:
        members = fill(name)
        for gamma in GAMMAS:
            amplitude = liggghts_peer.amplitude_from_gamma(gamma, 50.0, 30.0)
            job = pool.submit(peer, members, {"e": E, "A": amplitude, "h": BOX_HALF * RADIUS + 1e-4,
                                              "limit": "off", "rotflags": " "}) if with_peer else None
            velocity, _ = grain_on_trough(np.array(members), gamma, E, YOUNGS, TIMESTEP)
            row = {"fill": name, "gamma": gamma, "theory_mm_s": 1e3 * point_on_trough(gamma, E),
                   "theory_plastic_mm_s": 1e3 * point_on_trough(gamma, 0.0), "vibro_mm_s": 1e3 * velocity,
                   "liggghts_mm_s": job.result()["velocity_mm_s"] if job else None}
            rows.append(row)
            peer_text = "" if row["liggghts_mm_s"] is None else f", LIGGGHTS {row['liggghts_mm_s']:.2f}"
            print(f"{name:13} Gamma {gamma}: theory {row['theory_mm_s']:.2f} (plastic {row['theory_plastic_mm_s']:.2f}), "
                  f"vibro {row['vibro_mm_s']:.2f} ({100 * (row['vibro_mm_s'] / row['theory_mm_s'] - 1):+.1f} %)"
                  f"{peer_text}", flush=True)
    write_results("box_clump", {
        "peer": liggghts_peer.version() if with_peer else None,
        "case": {"radius_m": RADIUS, "half_side_over_radius": BOX_HALF, "youngs_modulus": YOUNGS,
                 "timestep_s": TIMESTEP, "friction": 0.5, "restitution": E, "frequency_hz": 50.0, "beta_deg": 30.0},
        "rows": rows})
    return 0
