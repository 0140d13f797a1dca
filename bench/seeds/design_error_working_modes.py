"""Transport against the design errors on machines whose *working* vibration is at 100 Hz or in
the 25/50 subharmonic mode (seed 000 Part I §1.4.5: Fig. I.14, I.17 "subharmonic resonant
mode", Fig. I.19-I.20 "superharmonic resonance mode (100 Hz)"; "the patterns ... in the main
and subharmonic modes are not the same").

100 Hz machine: scenes/em_feeder_spatial_loaded.xml (0.45 kg block) with its magnet on AC
(``magnet.supply=ac``: the pull ~ Phi^2 pulses at 100 Hz from the 50 Hz supply, no 50 Hz part)
and its four main springs stiffened 285.6 -> 1078 kN/m (damping 49 -> 95 N s/m, the same zeta):
working mode 102.0 Hz along the exciter axis (zeta 0.029, `vibro modes`, bulk load excluded);
380 V puts the throw number under the block at about 1.75. The trough's transverse-torsion mode
tuned to 101.1 Hz (k_y = 3.0 MN/m, k_rx = 25 kN m/rad, zeta 0.028) or detuned to 135.8 Hz
(5.5 MN/m, 45.5 kN m/rad, zeta 0.022).

25 Hz machine: scenes/two_gap_spatial_loaded.xml, the two-gap exciter of seed 000 Part III §4
(plugin two_gap_electromagnet, ``parallel`` reading) on the same three-mass machine, its main
springs softened to 4 x 73.3 kN/m: working mode 26.7 Hz (zeta 0.024), so that the 50 Hz pulses
(212.1 V, the seed's U0 = 300 V) divide to 25 Hz as in scenes/two_gap_25hz.xml at 47 Hz. The
mode builds up over 2.2 s (3.5 s runs, figures over 2.5-3.5 s). Transverse mode tuned to
25.2 Hz (k_y = 168 kN/m, zeta 0.074) or, as designed, nothing out of plane below 36.4 Hz.

Errors phi0 (the force turned about the vertical) 0 to 0.15 rad and e_y (sideways
eccentricity) 0 to 15 mm. Each row: the trough's motion at the working frequency and at 50 Hz
(vibro.analysis.parasitic_harmonics), the load's transport velocity and throw number at the working
frequency (vibro.analysis.summary.summarize_load) and its trajectory over one working period
(vibro.analysis.load_trajectory).

    python -m bench run design_error_working_modes [--machine 100|25|all]

Writes bench/results/design_error_working_modes.json (about 2 min on one core).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bench.seeds.block import load_figures
from bench import suite
from bench.suite import ROOT, write_results
from vibro.analysis.parasitic_harmonics import parasitic_harmonics
from vibro.analysis.summary import summarize_load
from vibro.core.machine import bulk_load
from vibro.core.scene import load
from vibro.experiments.run import simulate

SECONDS = 1.5
K_Y, K_RX = "mjcf.joint.spring_transverse.stiffness", "mjcf.joint.spring_rx.stiffness"
SPRINGS_100 = [f"mjcf.tendon.spring{i}.{a}={v}" for i in range(1, 5) for a, v in (("stiffness", 1078000), ("damping", 95))]
MACHINES = {
    "100": {"scene": "scenes/em_feeder_spatial_loaded.xml", "working_hz": 100.0, "working_mode_hz": 102.0,
            "settings": SPRINGS_100 + ["magnet.supply=ac", "magnet.voltage_v=380"],
            "mode_hz": {"tuned": 101.1, "detuned": 135.8},
            "tunings": {"tuned": [f"{K_Y}=3000000", f"{K_RX}=25000"], "detuned": [f"{K_Y}=5500000", f"{K_RX}=45500"]},
            "frequencies_hz": (50.0, 100.0)},
    "25": {"scene": "scenes/two_gap_spatial_loaded.xml", "working_hz": 25.0, "working_mode_hz": 26.7,
           "settings": [], "seconds": 3.5, "window_from_s": 2.5,
           "mode_hz": {"tuned": 25.2, "detuned": 36.4},
           "tunings": {"tuned": [f"{K_Y}=168000"], "detuned": []},
           "frequencies_hz": (25.0, 50.0)},
}
ERRORS = (("phi0_rad", (0.05, 0.10, 0.15)), ("ey_m", (0.005, 0.010, 0.015)))


def measure(machine: dict, settings: list[str], seconds: float = SECONDS) -> dict:
    """Trough harmonics and load figures of one run of ``machine`` (an entry of MACHINES)."""
    scene = load(ROOT / machine["scene"], machine["settings"] + settings)
    seconds = machine.get("seconds", seconds)
    summary, record = simulate(scene, seconds)
    f = machine["working_hz"]
    figures = {k: summary[k] for k in ("dominant_frequency_hz", "trough_double_amplitude_mm", "throw_number",
                                       "transverse_double_amplitude_mm", "torsion_amplitude_rad", "yaw_amplitude_rad")}
    loaded = summarize_load(scene, bulk_load(scene), record, f)
    window = loaded["transport_window_s"]
    if "window_from_s" in machine:       # after the subharmonic mode has built up (about 2.2 s)
        t0 = machine["window_from_s"]
        window = [t0, t0 + int((seconds - t0) * f + 1e-9) / f]
        steps = record.steps(window)
        loaded["transport_velocity_mm_s"] = float(np.mean(record[f"{bulk_load(scene).name}.velocity_m_s"][steps]) * 1e3)
        loaded["throw_number"] = summary["throw_number"]          # the trough's, along the exciter axis
        loaded["transport_window_s"] = window
    figures["frequency_ratio"] = summary["frequency_ratio"]
    figures["load_transport_window_s"] = window
    figures.update(parasitic_harmonics(scene, record, window, machine["frequencies_hz"]))
    figures.update(load_figures(scene, record, loaded, window, f))
    return figures


def study(name: str) -> list[dict]:
    """All rows of one machine: tuned and detuned, without an error and with each error."""
    machine, rows = MACHINES[name], []
    f = machine["working_hz"]
    cases = [("none", 0.0)] + [(e, v) for e, values in ERRORS for v in values]
    for tuning, settings in machine["tunings"].items():
        for error, value in cases:
            extra = [f"errors.{error}={value}"] if value else []
            r = {"machine_hz": f, "tuning": tuning, "mode_hz": machine["mode_hz"][tuning], "error": error,
                 "value": value, **measure(machine, settings + extra)}
            rows.append(r)
            print(f"{name:>3s} Hz {tuning:8s} {error:9s} {value:6.3f}: V {r['load_transport_velocity_mm_s']:6.1f} mm/s, "
                  f"Gamma {r['load_throw_number']:.2f}, hop {r['load_hop_height_mm']:.3f} mm, "
                  f"z3 {r['load_vertical_double_amplitude_mm']:.3f} mm, y3 {r['load_transverse_double_amplitude_mm'] * 1e3:.0f} um; "
                  f"trough y at {f:g} / 50 Hz {r[f'transverse_{f:g}hz_double_amplitude_mm'] * 1e3:.2f} / "
                  f"{r['transverse_50hz_double_amplitude_mm'] * 1e3:.2f} um, torsion {r[f'torsion_{f:g}hz_amplitude_rad']:.2e} / "
                  f"{r['torsion_50hz_amplitude_rad']:.2e} rad", flush=True)
    return rows


@suite.case(results=("design_error_working_modes.json", "design_error_working_modes_*hz.json"))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--machine", choices=(*MACHINES, "all"), default="all",
                        help="the working frequency [Hz] of the machine to study, or all (default)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    names = [m for m in MACHINES if args.machine in (m, "all")]
    rows = [r for name in names for r in study(name)]
    suffix = "" if args.machine == "all" else f"_{args.machine}hz"
    write_results(f"design_error_working_modes{suffix}", {"seconds": SECONDS, "machines": MACHINES, "rows": rows,
                                                          "wall_s": time.perf_counter() - start})
    return 0
