"""The bed on the kinematic trough on the native engine (load.engine=dem) against LIGGGHTS.

The case of bench/peers/README.md (N = 1 000 spheres r = 2 mm +-10 %, E = 1e7 Pa, nu = 0.3,
mu = 0.5, e = 0.5 particle-particle and particle-wall, trough 0.1 m x 50 mm, 50 Hz, beta =
30 deg), sliding (Gamma 0.8) and hopping (Gamma 2): the same contact law (Hertz, tangential
history, Coulomb) and the same parameters in both codes, at the same step, 48 % of the Rayleigh
time of the smallest sphere (LIGGGHTS's largest converged one). vibro also at half that step
(its convergence), with both Coulomb caps (tangential_cap total / spring, the latter as
LIGGGHTS), and with three pour seeds; LIGGGHTS with two seeds. Velocities are the mean along
the trough of all particles relative to it over the last half of a 1 s run, whole periods,
as bench/peers/liggghts_peer.py takes them (the runs of bench/peers/bed.py).

Differences that remain: LIGGGHTS's trough is periodic along x; vibro's re-feeds a particle
leaving the discharge end at the inlet with its height and velocity (load.feed=periodic, no
end walls). LIGGGHTS draws radii from 5 bins, vibro uniformly.

    python -m bench run dem_peer [--seconds 1.0] [--no-peer]

Writes bench/results/dem_peer.json.
"""

from __future__ import annotations

import argparse

from bench.peers import liggghts_peer
from bench.peers.bed import CASES, DEM, run, timestep
from bench import suite
from bench.suite import write_results


@suite.case(results=("dem_peer.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--out", help="the results file (default bench/results/dem_peer.json)")
    args = parser.parse_args(argv)
    step = timestep()
    variants = [("48 % t_R", {"timestep": step}), ("24 % t_R", {"timestep": step / 2}),
                ("48 % t_R, LIGGGHTS's cap", {"timestep": step, "assignments": ["load.tangential_cap=spring"]}),
                ("seed 2", {"timestep": step, "seed": 2}), ("seed 3", {"timestep": step, "seed": 3})]
    out = {"timestep_s": step, "vibro": {}, "liggghts": {}}
    for case, gamma in CASES.items():
        for label, kwargs in variants:
            kwargs = dict(kwargs, assignments=DEM + kwargs.get("assignments", []))
            r = run(gamma, args.seconds, **kwargs)
            out["vibro"].setdefault(case, {})[label] = r
            print(f"vibro {case:8} {label:26} {r['last_half_mm_s']:7.2f} mm/s (steady part "
                  f"{r['transport_velocity_mm_s']:.2f}), {r['wall_s']:.1f} s", flush=True)
        if not args.no_peer and liggghts_peer.available():
            for seed in (1, 2):
                r = liggghts_peer.run_case(case=case, duration_s=args.seconds, average_s=args.seconds / 2,
                                           radius_spread=0.1, rayleigh_fraction=0.48, seed=seed)
                out["liggghts"].setdefault(case, {})[f"seed {seed}"] = {
                    k: r.get(k) for k in ("transport_velocity_mm_s", "velocity_block_spread_mm_s", "timestep_s",
                                          "wall_s", "sim_s_per_wall_s", "liggghts_version")}
                print(f"LIGGGHTS {case:8} seed {seed}: {r['transport_velocity_mm_s']:7.2f} mm/s, "
                      f"dt {r['timestep_s']:.3e}", flush=True)
    write_results("dem_peer", out, args.out)
    return 0
