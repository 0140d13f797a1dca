"""The feeder controller against the same machine on fixed mains (plugins/control/feeder_controller.py).

1. scenes/em_feeder_controlled.xml, 3 s, a 3 kg load (20 % of the trough) put on at 1 s:
   controlled and open loop (controller.enabled=0: 50 Hz, 230 V). The trough's double amplitude
   along the exciter axis before the step (from the controlled run's reported settling after the
   lock, about 0.89 s on the redesigned machine, to 1.0 s, as tests/test_controller.py; the old
   window 0.7-1.0 s began before the amplitude had settled) and after it (2.0-3.0 s), fitted to the recorded
   motion at the supply frequency (not the controller's own estimate); the frequencies tracked
   against the working mode of the machine as loaded (vibro modes); settling times.
2. A setpoint the gap cannot give (3 mm, 800 V allowed): the limit that acts, impacts.
3. Step tests on the locked machine (vibro.experiments.control): the plant's phase and amplitude
   responses, the loops' gain margins, and the phase loop run at 0.8 and 1.3 times its critical
   gain (held / not held).
4. scenes/em_feeder_controlled_loaded.xml with a deeper bed, 14 s: 2500 spheres (3.3 kg), and
   1000 more (+40 %) dropped along the trough from 8 s to 9 s, setpoint 0.6 mm; transport velocity (the bed's mean
   velocity along the trough), mass flow through the section and per kilogram of load, before
   (5-8 s) and after (11-14 s), controlled, on fixed mains, and on fixed mains at a constant load
   (how much the bed's transport drifts by itself).

    python -m bench run controller [--skip-bed]

Writes bench/results/controller.json (about 5 minutes; --skip-bed: 15 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bench import suite
from bench.suite import ROOT, write_results
from vibro.core.scene import load
from vibro.experiments import control
from vibro.experiments.run import simulate

LUMPED = ROOT / "scenes" / "em_feeder_controlled.xml"
BED = ROOT / "scenes" / "em_feeder_controlled_loaded.xml"
BEFORE, AFTER = (0.7, 1.0), (2.0, 3.0)
# a bed deep enough (2500 spheres, 1.5 layers) for its transport to settle by 5 s; 1000 more from 8 s to 9 s
# (its damping needs more than 230 V for 0.8 mm at resonance: the setpoint here is 0.6 mm)
DEEP_BED = ["load.count=2500", "load.inflow_count=1000", "load.inflow_per_s=1000", "load.inflow_from_s=8",
            "controller.setpoint_double_amplitude_mm=0.6"]
BED_BEFORE, BED_AFTER, BED_SECONDS = (5.0, 8.0), (11.0, 14.0), 14.0


def window_frequency(record, window) -> float:
    """The controller's supply frequency, mean over the window [Hz]."""
    keep = (record.time >= window[0]) & (record.time <= window[1])
    return float(record["controller.frequency_hz"][keep].mean())


def run(path: Path, seconds: float, assignments: list[str]) -> tuple[dict, object, object]:
    scene = load(path, assignments)
    summary, record = simulate(scene, seconds)
    return summary, record, scene


def load_step() -> dict:
    out = {}
    window = BEFORE
    for label, assignments in (("controlled", []), ("fixed mains", ["controller.enabled=0"])):
        summary, record, scene = run(LUMPED, 3.0, assignments)
        c = summary["controller"]
        axis = scene.force("controller").axis
        if label == "controlled":   # the window before the step: from the controller's settling after the lock
            first = c["after_changes"][0]
            if first.get("settling_time_s") is not None and first["from_s"] + first["settling_time_s"] < BEFORE[1] - 0.08:
                window = (first["from_s"] + first["settling_time_s"], BEFORE[1])
        before_f, after_f = (window_frequency(record, window), window_frequency(record, AFTER)) if label == "controlled" \
            else (50.0, 50.0)
        before = control.trough_double_amplitude_mm(scene, record, axis, window, before_f)
        after = control.trough_double_amplitude_mm(scene, record, axis, AFTER, after_f)
        out[label] = {"before_window_s": list(window), "double_amplitude_before_mm": before,
                      "double_amplitude_after_mm": after,
                      "change_pct": (after / before - 1) * 100, "frequency_before_hz": before_f,
                      "frequency_after_hz": after_f, "resonance_after_hz": c["resonance_hz"],
                      "settling_times_s": [a["settling_time_s"] for a in c["after_changes"]],
                      "amplitude_error_pct": c.get("amplitude_error_pct"), "voltage_v": c.get("voltage_v"),
                      "limited": c["limited"], "impacts": summary["impacts"]}
        print(f"{label}: {before:.4f} -> {after:.4f} mm ({out[label]['change_pct']:+.1f} %), "
              f"{before_f:.3f} -> {after_f:.3f} Hz (loaded mode {c['resonance_hz']:.3f} Hz), "
              f"settling {out[label]['settling_times_s']}", flush=True)
    return out


def gap_limit() -> dict:
    summary, _, _ = run(LUMPED, 3.0, ["controller.setpoint_double_amplitude_mm=3", "controller.voltage_max_v=800",
                                      "controller.current_max_a=5"])
    c = summary["controller"]
    out = {"setpoint_mm": 3.0, "limited": c["limited"], "double_amplitude_mm": c["double_amplitude_mm"],
           "gap_min_mm": summary["gap_min_mm"], "impacts": summary["impacts"], "voltage_v": c["voltage_v"]}
    print(f"gap limit: {out}", flush=True)
    return out


def stability() -> dict:
    test = control.step_tests(str(LUMPED), ["load_step.at_s=100"])
    found = control.margins(test, 0.01, 60.0, 1500.0)
    critical = found["frequency_gain_critical_hz_deg"]
    trials = []
    for factor in (0.8, 1.3):
        summary, _, _ = run(LUMPED, 3.0, ["load_step.at_s=100", f"controller.frequency_gain_hz_deg={factor * critical}"])
        c = summary["controller"]
        trials.append({"factor": factor, "frequency_gain_hz_deg": factor * critical, "phase_held": c["phase_held"],
                       "phase_error_rms_deg": c["after_changes"][0]["phase_error_rms_deg"],
                       "predicted_margin": control.margins(test, factor * critical, 60.0, 1500.0)[
                           "frequency_loop_gain_margin"]})
    for factor in (10.0, 14.0):   # the amplitude loop's gains scaled (margin from the step test above)
        summary, _, _ = run(LUMPED, 3.0, ["load_step.at_s=100", f"controller.amplitude_kp_v={60.0 * factor}",
                                          f"controller.amplitude_ki_v_s={1500.0 * factor}"])
        c = summary["controller"]
        trials.append({"amplitude_gain_factor": factor, "amplitude_error_pct": c["amplitude_error_pct"],
                       "predicted_margin": control.margins(test, 0.01, 60.0 * factor, 1500.0 * factor)[
                           "amplitude_loop_gain_margin"], "limited": c["limited"]})
    out = {"operating_point": test.operating_point, "period_s": test.period_s,
           "phase_response_deg_per_hz": test.phase_response_deg.tolist(),
           "amplitude_response_mm_per_v": (test.amplitude_response_m * 1e3).tolist(), **found, "trials": trials}
    print(f"stability: {found}; trials {trials}", flush=True)
    return out


def bed() -> dict:
    out = {}
    for label, assignments in (("controlled", []), ("fixed mains", ["controller.enabled=0"]),
                               ("fixed mains, constant load", ["controller.enabled=0", "load.inflow_count=0"])):
        summary, record, scene = run(BED, BED_SECONDS, DEEP_BED + assignments)
        bulk = scene.force("load")
        row = {"load_kg_before": float(bulk.mass[:bulk.n_fill].sum()), "load_kg_after": summary["load"]["load_mass_kg"]}
        axis = scene.force("controller").axis
        velocity, passed = record["load.velocity_m_s"], record["load.passed_mass_kg"]
        for name, window in (("before", BED_BEFORE), ("after", BED_AFTER)):
            keep = (record.time >= window[0]) & (record.time <= window[1])
            frequency = window_frequency(record, window) if label == "controlled" else 50.0
            row[f"frequency_{name}_hz"] = frequency
            row[f"transport_velocity_{name}_mm_s"] = float(velocity[keep].mean() * 1e3)
            row[f"mass_flow_{name}_kg_h"] = float((passed[keep][-1] - passed[keep][0]) / (window[1] - window[0]) * 3600)
            row[f"double_amplitude_{name}_mm"] = control.trough_double_amplitude_mm(scene, record, axis, window, frequency)
        for name, mass in (("before", row["load_kg_before"]), ("after", row["load_kg_after"])):
            row[f"mass_flow_per_kg_{name}_1_h"] = row[f"mass_flow_{name}_kg_h"] / mass
        for key, unit in (("transport_velocity", "mm_s"), ("mass_flow", "kg_h"), ("double_amplitude", "mm")):
            row[f"{key}_change_pct"] = (row[f"{key}_after_{unit}"] / row[f"{key}_before_{unit}"] - 1) * 100
        row["per_second"] = [{"from_s": t, "transport_velocity_mm_s":
                              float(velocity[(record.time >= t) & (record.time < t + 1)].mean() * 1e3)}
                             for t in range(int(BED_SECONDS))]
        row["frequency_hz"] = summary["controller"].get("frequency_hz")
        row["limited"] = summary["controller"]["limited"]
        row["wall_s"] = summary["wall_time_s"]
        out[label] = row
        print(f"bed, {label}: " + ", ".join(f"{k} {v:.4g}" for k, v in row.items() if isinstance(v, float)), flush=True)
    return out


@suite.case(results=("controller.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-bed", action="store_true", help="leave out the particle bed (about 5 minutes)")
    parser.add_argument("--out", help="the results file (default bench/results/controller.json)")
    args = parser.parse_args(argv)
    figures = {"load_step": load_step(), "gap_limit": gap_limit(), "stability": stability()}
    if not args.skip_bed:
        figures["bed"] = bed()
    write_results("controller", figures, args.out)
    return 0
