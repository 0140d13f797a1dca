"""Parasitic vibrations of the 50 Hz feeder tuned near resonance (seed 000 Part I §1.4, the book's method).

The book strengthens each parasitic vibration by tuning its mode near the operating frequency and
then varies the error (Fig. I.12-I.20). Here: scenes/em_feeder_spatial.xml with the trough's
transverse springs stiffened (mjcf.joint.spring_transverse.stiffness = 1.6 MN/m), so that its
rotation about its length (torsion, coupled with the transverse motion) can be tuned through
50 Hz by the torsional stiffness mjcf.joint.spring_rx.stiffness:

1. tuning curve: an eccentricity e_y = 10 mm, k_rx from 1000 to 13000 N m/rad (vibro sweep with
   continuation), beside the torsion mode's frequency from `vibro modes`;
2. error series at the tuned stiffness: e_y = 0, 5, 10, 15 mm.

    python -m bench run parasitic_modes

Writes bench/results/parasitic_modes.json (about 20 s).
"""

from __future__ import annotations

import argparse

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.modes import natural_modes
from vibro.core.scene import load
from vibro.experiments.run import simulate
from vibro.experiments.sweep import curves, sweep

SCENE = ROOT / "scenes" / "em_feeder_spatial.xml"
STIFF = ["mjcf.joint.spring_transverse.stiffness=1600000"]
KEYS = ("trough_double_amplitude_mm", "transverse_double_amplitude_mm", "vertical_double_amplitude_mm",
        "rocking_amplitude_rad", "torsion_amplitude_rad", "yaw_amplitude_rad")


def torsion_mode_hz(k_rx: float) -> float:
    modes, _ = natural_modes(spec=load(SCENE, STIFF + [f"mjcf.joint.spring_rx.stiffness={k_rx}"]).spec)
    return max((m for m in modes if m.body == "trough" and m.motion == "rotation about x"),
               key=lambda m: m.energy_share.get("trough", 0.0)).frequency_hz


@suite.case(results=("parasitic_modes.json",))
def main(argv: list[str] | None = None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    rows = sweep(curves(str(SCENE), STIFF + ["errors.ey_m=0.01"], "mjcf.joint.spring_rx.stiffness=1000:13000:1000",
                        "up"), workers=1)
    tuning = [{"k_rx_nm_rad": r["value"], "torsion_mode_hz": torsion_mode_hz(r["value"]),
               **{k: r[k] for k in ("torsion_amplitude_rad", "transverse_double_amplitude_mm", "yaw_amplitude_rad")}}
              for r in rows]
    tuned = max(tuning, key=lambda r: r["torsion_amplitude_rad"])["k_rx_nm_rad"]
    errors = []
    for ey in (0.0, 0.005, 0.01, 0.015):
        summary, _ = simulate(load(SCENE, STIFF + [f"mjcf.joint.spring_rx.stiffness={tuned}", f"errors.ey_m={ey}"]), 1.5)
        errors.append({"ey_m": ey, **{k: summary[k] for k in KEYS}})
    for r in tuning:
        print(f"k_rx {r['k_rx_nm_rad']:7.0f} N m/rad: torsion mode {r['torsion_mode_hz']:5.1f} Hz, "
              f"torsion {r['torsion_amplitude_rad']:.3g} rad, transverse {r['transverse_double_amplitude_mm'] * 1e3:.2f} um")
    for r in errors:
        print(f"e_y {r['ey_m'] * 1e3:4.1f} mm at k_rx {tuned:.0f}: torsion {r['torsion_amplitude_rad']:.3g} rad, "
              f"transverse {r['transverse_double_amplitude_mm'] * 1e3:.2f} um, along the axis "
              f"{r['trough_double_amplitude_mm']:.4f} mm")
    write_results("parasitic_modes", {"settings": STIFF, "tuning": tuning, "tuned_k_rx_nm_rad": tuned,
                                      "errors": errors})
    return 0

