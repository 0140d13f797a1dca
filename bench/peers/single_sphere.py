"""One free sphere on the kinematic trough: vibro.dem and LIGGGHTS 3.8 against the rolling-sphere
identity v = 2/7 v_point(7 mu / 2) + 5/7 K (vibro.references.point_theory.rolling_sphere_velocity).

The sphere (r = 2 mm, 2500 kg/m^3, E = 1e8 Pa, nu = 0.3, mu = 0.5, e = 0.1, no rolling resistance)
on the untilted trough at 50 Hz, beta = 30 deg, 20 us steps in both codes, Gamma 0.4 to 3: with
the drive's run-up from rest (drive.ramp_s's default; K = 0) and switched on at full speed
(ramp_s = 0; K = A w cos beta, which the sphere keeps: nothing dissipates it). vibro: the scene
path (scenes/trough_kinematic.xml, vibro.validation.single_sphere, 3 s, its summary's steady
window); LIGGGHTS: bench/peers/liggghts/bed.in with one sphere (periodic trough, the same run-up),
3 s, the mean over the last 2 s. Tolerances: the identity 3 %, LIGGGHTS 10 %.

    python -m bench run single_sphere [--no-peer]

Writes bench/results/single_sphere.json (about 2 min with the peer).
"""

from __future__ import annotations

import argparse
import math

from bench import suite
from bench.peers import liggghts_peer
from bench.suite import write_results

GAMMAS = (0.4, 0.8, 1.2, 1.6, 2.0, 2.5, 3.0)
F, MU, E, YOUNGS, STEP, SECONDS = 50.0, 0.5, 0.1, 1e8, 2e-5, 3.0


def peer(gamma: float, ramp_s: float) -> float:
    """LIGGGHTS's sphere [mm/s]."""
    out = liggghts_peer.run_case(n=1, gamma=gamma, duration_s=SECONDS, average_s=2.0, youngs_modulus=YOUNGS,
                                 timestep_s=STEP, restitution=E, friction=MU, radius_spread=0.0, ramp_s=ramp_s)
    return out["transport_velocity_mm_s"]


@suite.case(results=("single_sphere.json",))
def main(argv: list[str] | None = None) -> int:
    from vibro.plugins.drives.kinematic_drive import RAMP_S
    from vibro.references import point_theory
    from vibro.validation import POINT_BETA, single_sphere

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-peer", action="store_true", help="vibro and the identity only")
    args = parser.parse_args(argv)
    with_peer = not args.no_peer and liggghts_peer.available()
    if not with_peer:
        print("LIGGGHTS is not run (--no-peer, or no liggghts binary on PATH)")
    rows = []
    for gamma in GAMMAS:
        amplitude = point_theory.amplitude_for_throw_number(gamma, F, POINT_BETA)
        start = amplitude * 2 * math.pi * F * math.cos(POINT_BETA)
        row = {"gamma": gamma, "amplitude_mm": amplitude * 1e3}
        for label, ramp_s, k in (("run_up", RAMP_S, 0.0), ("sudden", 0.0, start)):
            identity = 1e3 * point_theory.rolling_sphere_velocity(amplitude, F, POINT_BETA, MU, e=E, start_velocity=k)
            ours = single_sphere(gamma, seconds=SECONDS, ramp_s=ramp_s)
            row[label] = {"ramp_s": ramp_s, "k_mm_s": 1e3 * k, "identity_mm_s": identity,
                          "vibro_mm_s": ours["transport_velocity_mm_s"],
                          "vibro_steady": ours["transport_velocity_steady"],
                          "liggghts_mm_s": peer(gamma, ramp_s) if with_peer else None}
        rows.append(row)
        print(f"Gamma {gamma}:",
              "; ".join(f"{label}: identity {row[label]['identity_mm_s']:.2f}, vibro {row[label]['vibro_mm_s']:.2f}, "
                        f"LIGGGHTS {row[label]['liggghts_mm_s'] if row[label]['liggghts_mm_s'] is None else round(row[label]['liggghts_mm_s'], 2)}"
                        for label in ("run_up", "sudden")), flush=True)
    write_results("single_sphere", {
        "peer": liggghts_peer.version() if with_peer else None,
        "case": {"radius_m": 0.002, "density": 2500.0, "youngs_modulus": YOUNGS, "poisson": 0.3, "friction": MU,
                 "restitution": E, "frequency_hz": F, "beta_deg": 30.0, "timestep_s": STEP, "seconds": SECONDS,
                 "run_up_s": RAMP_S},
        "rows": rows})
    return 0
