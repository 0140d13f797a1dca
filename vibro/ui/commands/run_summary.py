"""The text summary of a run that ``vibro run`` prints: the machine's steady state, the bulk
load, the hand-arm exposure and the --measure figures."""

from __future__ import annotations


def format_summary(s: dict) -> str:
    """A short human summary of a run."""
    def fmt(key, unit="", spec=".4g"):
        value = s.get(key)
        return "n/a" if value is None else f"{value:{spec}}{unit}"

    lines = [f"{s['scene']}: {fmt('duration_s', ' s', '.3g')} simulated in {fmt('wall_time_s', ' s', '.2f')}"
             + (" (interrupted)" if s.get("interrupted") else "")]
    if "double_amplitude_mm" in s:
        state = f"steady from {s['steady_from_s']:.2f} s" if s["steady_state"] else "NOT steady (amplitude still changing)"
        lines += [
            f"  supply {fmt('supply_frequency_hz', ' Hz')}, response {fmt('dominant_frequency_hz', ' Hz')} "
            f"(ratio {fmt('frequency_ratio', '', '.3f')}), {state}",
            f"  double amplitude {fmt('double_amplitude_mm', ' mm')} relative, trough {fmt('trough_double_amplitude_mm', ' mm')}"
            f" along exciter axis, throw number {fmt('throw_number', '', '.3f')}, phase lag {fmt('phase_deg', ' deg', '.1f')}",
            f"  current {fmt('current_rms_a', ' A')} rms / {fmt('current_peak_a', ' A')} peak, force {fmt('force_min_n', '')} to {fmt('force_peak_n', ' N')}",
            f"  gap min {fmt('gap_min_mm', ' mm')}, impacts {s.get('impacts', 0)}, "
            f"power {fmt('electrical_power_w', ' W')} in, energy balance error {fmt('energy_balance_error', '', '.2e')}",
        ]
    if s.get("free_decay"):
        decay = s["free_decay"]
        lines.append(f"  after switch-off at {s['switch_off_s']:g} s: free decay at {decay['frequency_hz']:.4g} Hz, "
                     f"logarithmic decrement {decay['logarithmic_decrement']:.4f}, zeta {decay['damping_ratio']:.4f}, "
                     f"psi {decay['psi']:.4f} ({decay['cycles']} cycles)")
    if "rotor_speed_hz" in s:
        speeds = ", ".join(f"{v:.3f}" for v in s["rotor_speed_hz"])
        state = f"steady from {s['steady_from_s']:.2f} s" if s["steady_state"] else "NOT steady"
        sync = "in synchronism" if s.get("synchronized") else "NOT synchronized"
        lines += [
            f"  rotors {speeds} Hz, {sync}, phase difference {fmt('phase_difference_deg', ' deg', '.1f')} "
            f"(spread {fmt('phase_difference_spread_deg', ' deg', '.2f')}), {state}",
            f"  work direction {fmt('work_direction_double_amplitude_mm', ' mm')} double amplitude at "
            f"{fmt('work_direction_angle_deg', ' deg', '.1f')}, transverse {fmt('transverse_double_amplitude_mm', ' mm')}, "
            f"rocking {fmt('rocking_amplitude_rad', ' rad', '.2e')}",
        ]
    if "load" in s:
        lines += _format_load(s["load"])
    for name, part in s.items():
        if isinstance(part, dict) and "edge_total_amplitude_mm" in part:
            lines.append(f"  {name}: rotation {part['rotation_amplitude_rad']:.3g} rad at {part['plate_frequency_hz']:.4g} Hz "
                         f"tuning; upstream edge {part['edge_total_amplitude_mm']:.4g} mm normal amplitude against the "
                         f"frame's {part['frame_normal_amplitude_mm']:.4g} mm (phase {part['edge_phase_to_frame_deg']:.0f} deg)")
    if "rms" in s:
        lines += _format_exposure(s)
    if "synchronizing_torque_nm" in s:
        lines.append(f"  synchronizing torque {fmt('synchronizing_torque_nm', ' N m')} at {fmt('speed_hz', ' Hz')} "
                     f"(first approximation {fmt('first_approximation_nm', ' N m')})"
                     + (f"; synchronism lost for a mismatch between {s['mismatch_limit_nm']['holds_nm']:.3f} and "
                        f"{s['mismatch_limit_nm']['loses_nm']:.3f} N m" if "mismatch_limit_nm" in s else ""))
    return "\n".join(lines)


def _format_exposure(s: dict) -> list[str]:
    """Hand-arm figures: RMS along each arm, weighted handle acceleration, A(8)."""
    lines = [f"  from {s['evaluated_from_s']:.2f} s; RMS acceleration x / y / z [m/s^2], handle -> shoulder:"]
    for point, values in s["rms"].items():
        acc = values["acceleration_m_s2"]
        lines.append(f"    {point:14s} " + " / ".join(f"{acc[a]:.3g}" if a in acc else "-" for a in "xyz"))
    for hand, weighted in s["weighted_acceleration_m_s2"].items():
        lines.append(f"  {hand} hand: a_hw {' / '.join(f'{weighted[a]:.3g}' for a in 'xyz')} m/s^2, "
                     f"a_hv {s['vibration_total_value_m_s2'][hand]:.3g} m/s^2, "
                     f"A(8) {s['a8_m_s2'][hand]:.3g} m/s^2 for {s['exposure_hours']:g} h")
    verdict = s["exposure_assessment"]
    lines.append(f"  {verdict['hand']} hand {verdict['verdict']}; action value reached after "
                 f"{verdict['hours_to_action_value']:.2g} h, limit value after {verdict['hours_to_limit_value']:.2g} h a day")
    return lines


def _format_load(load: dict) -> list[str]:
    """Lines of the bulk-load part of the summary."""
    if "error" in load:
        return [f"  load: {load['error']}"]

    def fmt(key, unit="", spec=".4g"):
        value = load.get(key)
        return "n/a" if value is None else f"{value:{spec}}{unit}"

    window = load.get("transport_window_s", [0.0, 0.0])
    lines = [
        f"  load {load.get('load_count')} {load.get('load_shape')} particles, {fmt('load_mass_kg', ' kg')}, "
        f"feed {load.get('load_feed')}, bed height {fmt('bed_height_mm', ' mm', '.3g')}",
        f"  transport velocity {fmt('transport_velocity_mm_s', ' mm/s')} mean, {fmt('transport_velocity_median_mm_s', ' mm/s')}"
        f" median (block spread {fmt('transport_velocity_block_spread_mm_s', ' mm/s', '.2g')}) over "
        f"{window[0]:.2f}-{window[1]:.2f} s; mass flow {fmt('mass_flow_kg_h', ' kg/h')}",
        f"  throw number {fmt('throw_number', '', '.3f')}, airborne {fmt('airborne_fraction', '', '.2f')}, "
        f"normal force on the bottom {fmt('normal_force_n', ' N')} (load weight x cos(tilt) {fmt('load_weight_normal_n', ' N')})",
    ]
    thrown, wall = load.get("throw_height_mm"), load.get("wall_height_mm")
    if thrown is not None and wall is not None and thrown > wall:
        lines.append(f"  WARNING: throw number {load['throw_number']:.3g}: a particle leaving the bottom flies about "
                     f"{thrown:.0f} mm high, above the trough's {wall:.0f} mm walls: the bed leaves the trough over "
                     "them (lower the amplitude, or raise trough.wall_height_m)")
    if load.get("transport_steady") is False:
        what = "mass flow" if load.get("transport_velocity_steady") else "transport velocity and mass flow"
        lines.append(f"  WARNING: {what} NOT steady: {load.get('transport_unsteady_reason')}")
    profile = load.get("velocity_profile")
    if profile:
        lines.append("  profile over bed height: " + ", ".join(
            f"{layer['height_mm']:.1f} mm: {layer['velocity_mm_s']:.3g} mm/s" for layer in profile
            if layer["velocity_mm_s"] is not None))
    return lines
