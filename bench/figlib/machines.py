"""Figures of the machines: amplitude-frequency characteristics, the two-gap exciter, the
50 Hz feeder, amplitude control by F2, the bias current, the controller."""

from __future__ import annotations

import math

import numpy as np

from .core import (REFERENCE_2, VIBRO, VIBRO_2, VIBRO_3, VIBRO_4, Context, ResultsError, axes, figure, labels,
                   legend, legend_below, reference_line, vibro_line)

AMPLITUDE = "double amplitude [mm]"
FREQUENCY = "supply frequency [Hz]"


def _branches(points, key="value"):
    """(up, down) lists of points sorted by the swept value."""
    up = sorted((p for p in points if p["direction"] == "up"), key=lambda p: p[key])
    down = sorted((p for p in points if p["direction"] == "down"), key=lambda p: p[key])
    return up, down


def _xy(rows, x="value", y="double_amplitude_mm"):
    return np.array([r[x] for r in rows], dtype=float), np.array([r[y] for r in rows], dtype=float)


@figure("duffing_sweep", "The hardening Duffing oscillator (scenes/duffing_oscillator.xml): vibro's sweeps up and "
        "down with continuation on the harmonic balance of seed 000 eq. II.104, its stable and unstable branches "
        "and the band of three amplitudes.")
def duffing_sweep(ctx: Context):
    data = ctx.json("duffing_sweep.json")
    fig, ax = axes()
    low, high = data.nums("harmonic_balance_band_hz")
    ax.axvspan(low, high, color="0.9", zorder=0, label=f"harmonic balance: three amplitudes, {low:.2f}-{high:.2f} Hz")
    upper, middle, lower = [], [], []
    for b in data["harmonic_balance"]:
        f, amps = b.num("frequency_hz"), b.nums("double_amplitude_mm")
        if len(amps) == 3:
            lower.append((f, amps[0]))
            middle.append((f, amps[1]))
            upper.append((f, amps[2]))
        elif len(amps) == 1:
            (lower if f > high else upper).append((f, amps[0]))
    for part, style, label in ((sorted(upper), "-", "harmonic balance, stable (seed 000 eq. II.104)"),
                               (sorted(lower), "-", None), (sorted(middle), "--", "harmonic balance, unstable")):
        x, y = np.array(part).T
        reference_line(ax, x, y, label, ls=style, color="black" if style == "-" else REFERENCE_2)
    up, down = _branches(data["sweep_points"])
    vibro_line(ax, *_xy(up), "vibro, sweep up", ms=3)
    vibro_line(ax, *_xy(down), "vibro, sweep down", color=VIBRO_2, marker="s", ms=2.5, ls="--")
    labels(ax, "forcing frequency [Hz]", AMPLITUDE,
           "Duffing oscillator: 1 kg, 10 Hz, zeta 0.02, k3 = 1.1e6 N/m^3, 10 N")
    legend(ax, loc="upper left")
    return fig


@figure("rectified_resonances", "The rectified electromagnetic oscillator (scenes/rectified_oscillator.xml, seed 000 "
        "eq. II.103, Fig. II.31): vibro's sweeps up and down with the hardening spring and with k3 = 0, on the linear "
        "reference (the half-wave pull's Fourier series times the receptance) and the harmonic-balance band of the "
        "main resonance (eq. II.104).")
def rectified_resonances(ctx: Context):
    from vibro.references.rectified_drive import linear_p2p     # the analytic reference, no simulation

    meta = ctx.json("rectified_resonances.json")
    linear_meta = ctx.json("rectified_resonances_linear.json")
    hard = ctx.csv("rectified_resonances.csv")
    linear = ctx.csv("rectified_resonances_linear.csv")
    osc = {k: linear_meta["oscillator"].num(k) for k in ("m_kg", "k_n_m", "c_n_s_m", "f0_peak_n")}
    fig, ax = axes()
    low, high = meta.nums("harmonic_balance_band_hz")
    ax.axvspan(low, high, color="0.9", zorder=0, label=f"harmonic-balance band {low:.1f}-{high:.1f} Hz (eq. II.104)")
    f = np.arange(7.0, 61.0 + 1e-9, 0.05)
    reference_line(ax, f, linear_p2p(f, osc) * 1e3,
                   "linear: Fourier series of the pull x receptance (seed 000 §II.14)")
    key = "magnet.frequency_hz"
    for rows, name, colors in ((hard, "hardening", (VIBRO, VIBRO_2)), (linear, "k3 = 0", (VIBRO_3, VIBRO_4))):
        up, down = _branches(rows, key)
        vibro_line(ax, *_xy(up, key), f"vibro, {name}, up", color=colors[0], ms=2.5)
        vibro_line(ax, *_xy(down, key), f"vibro, {name}, down", color=colors[1], ms=2, ls="--", marker="s")
    f0 = meta.num("f0_modes_hz")
    for n in (1, 2, 3, 4, 5):
        ax.axvline(f0 / n, color=REFERENCE_2, lw=0.6, ls=":", zorder=1)
        ax.text(f0 / n, 0.02, f" f0/{n}", transform=ax.get_xaxis_transform(), fontsize=7, color=REFERENCE_2)
    labels(ax, FREQUENCY, AMPLITUDE, "Rectified oscillator: 2 kg, f0 = 50 Hz, zeta 0.03, half-wave 220 V")
    legend(ax, loc="upper left")
    return fig


@figure("two_gap_curves", "The two-gap exciter (scenes/two_gap_25hz.xml, relay reading, 120 V and the seed's "
        "212.1 V): vibro's run-up and run-down with continuation against the statements of seed 000 Part III "
        "section 4 (Fig. III.4-III.5): the half-frequency mode switched on at 41-46 Hz, failure at 47 Hz.")
def two_gap_curves(ctx: Context):
    data = ctx.json("two_gap_readings.json")
    fig, ax = axes(figsize=(6.5, 4.8))
    ax.axvspan(41.0, 46.0, color="0.88", zorder=0,
               label="seed 000 §III.4: mode switched on at 41-46 Hz (Fig. III.5a-b)")
    ax.axvline(47.0, color="black", lw=1.3, zorder=2, label="seed 000 §III.4: failure at 47 Hz (Fig. III.5c)")
    for name, colors in (("25 Hz, relay, 120 V", (VIBRO, VIBRO_2)), ("25 Hz, relay, 212.1 V", (VIBRO_3, VIBRO_4))):
        up, down = _branches(data["curves"][name])
        for rows, direction, color, ls in ((up, "run-up", colors[0], "-"), (down, "run-down", colors[1], "--")):
            x, y = _xy(rows)
            ratio = np.array([r["frequency_ratio"] for r in rows], dtype=float)
            half = np.abs(ratio - 0.5) < 0.02
            vibro_line(ax, x, y, f"vibro, {name.split(', ', 1)[1]}, {direction}", color=color, ls=ls, marker=None)
            ax.plot(x[half], y[half], "o", color=color, ms=3.5, zorder=5)
            ax.plot(x[~half], y[~half], "o", mfc="white", color=color, ms=3.5, zorder=5)
    ax.plot([], [], "o", color="0.3", ms=3.5, label="filled: half-frequency mode; open: forced")
    labels(ax, FREQUENCY, AMPLITUDE, "Two-gap exciter tuned to 25 Hz (relay reading of eq. III.8)")
    legend_below(fig, ax)
    return fig


@figure("two_gap_switch_on", "The two-gap exciter switched on from rest (relay reading, 120 V, eight supply phases "
        "at switch-on, two time steps): the share of switch-ons that give the half-frequency mode, against seed 000 "
        "Part III section 4 (the mode at 41 and 46 Hz, failure at 47 Hz).")
def two_gap_switch_on(ctx: Context):
    data = ctx.json("two_gap_readings.json")["switch_on"]
    fig, ax = axes()
    book_f = [41.0, 46.0, 47.0]
    reference_line(ax, book_f, [1.0, 1.0, 0.0],
                   "seed 000 §III.4 (Fig. III.5): the mode forms at 41 and 46 Hz (drawn at 1), fails at 47 Hz (at 0)",
                   marker="D", ls="none", ms=7, mfc="none", mew=1.5)
    for step, color, marker in (("0.0001 s", VIBRO, "o"), ("5e-05 s", VIBRO_2, "s")):
        rows = [(float(k.split(" Hz")[0]), v) for k, v in data.items() if k.endswith(f"step {step}")]
        step_ms = float(step.split()[0]) * 1e3
        if not rows:
            raise ResultsError(data.path, f"switch_on[... step {step}]", "missing")
        rows.sort(key=lambda r: r[0])
        share = [v.num("half_frequency_mode_from_phases") / len(v["phases_deg"]) for _, v in rows]
        vibro_line(ax, [f for f, _ in rows], share, f"vibro, step {step_ms:g} ms", color=color, marker=marker)
    ax.set_ylim(-0.05, 1.1)
    labels(ax, "supply frequency at switch-on [Hz]", "switch-ons that give the half-frequency mode [-]",
           "Two-gap exciter, relay reading, 120 V, eight switch-on phases")
    legend(ax, loc="lower left")
    return fig


@figure("feeder_50hz_sweep", "The 50 Hz feeder (scenes/em_feeder_50hz.xml): vibro's sweeps up and down without and "
        "with a 1000 A bias, and the lag of the motion behind the pull, against one degree of freedom at the working "
        "mode of `vibro modes` (52.0 Hz, zeta 0.034).")
def feeder_50hz_sweep(ctx: Context):
    data = ctx.json("feeder_sweep.json")
    mode = data["working_mode"]
    f0, zeta = mode.num("frequency_hz"), mode.num("damping_ratio")
    fig, (top, bottom) = axes(nrows=2, sharex=True, figsize=(6.5, 5.6))
    top.axvline(f0, color="black", lw=1.3, zorder=2, label=f"working mode {f0:.1f} Hz (vibro.core.modes)")
    shift = [r for r in ctx.json("magnetic_circuit.json")["free_decay_50hz"] if r.num("bias_ampere_turns") == 1000]
    if shift:
        top.axvline(shift[0].num("predicted_hz"), color="black", lw=1.0, ls=":", zorder=2,
                    label=f"f0 sqrt(1 + k_m/k0) at 1000 A, {shift[0].num('predicted_hz'):.1f} Hz "
                          "(constant NI, seed 000 §III.8)")
    styles = {(0, "up"): (VIBRO, "-", "o"), (0, "down"): (VIBRO_2, "--", "s"),
              (1000, "up"): (VIBRO_3, "-", "o"), (1000, "down"): (VIBRO_4, "--", "s")}
    f = np.linspace(44.0, 60.0, 400)
    r = f / f0
    reference_line(bottom, f, np.degrees(np.arctan2(2 * zeta * r, 1 - r * r)),
                   f"lag of one dof at {f0:.1f} Hz, zeta {zeta:.3f}: atan2(2 zeta r, 1 - r^2)")
    for curve in data["curves"]:
        bias, direction = int(curve.num("bias_ampere_turns")), curve["direction"]
        color, ls, marker = styles.get((bias, direction), ("0.5", "-", "o"))
        pts = curve["points"]
        x, y = pts.column("value"), pts.column("double_amplitude_mm")
        label = f"vibro, bias {bias} A, {direction}"
        vibro_line(top, x, y, label, color=color, ls=ls, marker=marker, ms=2.5)
        moving = y > 0.05                       # the armature not pulled onto the stator
        vibro_line(bottom, x[moving], pts.column("phase_deg")[moving], None, color=color, ls="none",
                   marker=marker, ms=2.5)
    labels(top, "", AMPLITUDE, "50 Hz feeder, half-wave 230 V: relative motion along the exciter axis")
    labels(bottom, FREQUENCY, "lag of motion behind the pull [deg]")
    legend_below(fig, ncol=2, fontsize=6.5)
    return fig


@figure("bias_frequency_shift", "The bias current's shift of the natural frequency (Part III section 8): vibro's "
        "free decay with only the bias ampere-turns left, against f0 sqrt(1 + k_m / k0) with the constant-NI "
        "magnetic stiffness, on both machines.")
def bias_frequency_shift(ctx: Context):
    data = ctx.json("magnetic_circuit.json")
    fig, ax = axes()
    for key, name, color in (("free_decay_50hz", "50 Hz feeder (em_feeder_50hz)", VIBRO),
                             ("free_decay_25_50", "25/50 machine (em_feeder_25_50)", VIBRO_2)):
        rows = data[key]
        ni = rows.column("bias_ampere_turns")
        base = rows.column("free_decay_hz")[0]
        reference_line(ax, ni, rows.column("predicted_hz") - base,
                       f"f0 sqrt(1 + k_m/k0), {name.split(' (')[0]} (seed 000 §III.8)", marker="D", mfc="none",
                       ls=":" if color == VIBRO_2 else "-")
        vibro_line(ax, ni, rows.column("free_decay_hz") - base, f"vibro free decay, {name}", color=color)
    labels(ax, "bias ampere-turns NI [A]", "shift of the natural frequency [Hz]",
           "Natural frequency under a constant bias field")
    legend(ax, loc="lower left")
    return fig


@figure("amplitude_control_f2", "Amplitude control by a constant force F2 (seed 000 Part III section 7, Table "
        "III.2): the 25/50 mode's double amplitude against F2, the book's table against vibro with the winding read "
        "as current-driven and psi read as the decrement and as the absorption coefficient.")
def amplitude_control_f2(ctx: Context):
    data = ctx.json("amplitude_control_f2.json")
    fig, panels = axes(ncols=3, sharey=True, figsize=(6.5, 4.0))
    for ax, psi in zip(panels, (0.06, 0.1, 0.2)):
        book = sorted({(r.num("f2_n"), r["book_2a_mm"]) for r in data["rows"]
                       if r["drive"] == "current" and r.num("psi") == psi and r["book_2a_mm"] is not None})
        if book:
            x, y = np.array(book, dtype=float).T
            reference_line(ax, x, y, "seed 000 Table III.2", marker="D", mfc="none")
        for reading, color, marker in (("decrement", VIBRO, "o"), ("absorption", VIBRO_2, "s")):
            rows = sorted(((r.num("f2_n"), r.num("double_amplitude_mm"), r.num("frequency_ratio"))
                           for r in data["rows"] if r["drive"] == "current" and r["psi_reading"] == reading
                           and r.num("psi") == psi), key=lambda t: t[0])
            if not rows:
                continue
            x, y, ratio = np.array(rows).T
            vibro_line(ax, x, y, f"vibro, psi as {reading}", color=color, marker=None, lw=1.0)
            sub = np.abs(ratio - 0.5) < 0.02
            ax.plot(x[sub], y[sub], marker, color=color, ms=3.5, zorder=5)
            ax.plot(x[~sub], y[~sub], marker, color=color, mfc="white", ms=3.5, zorder=5)
        labels(ax, "F2 [N]", AMPLITUDE if psi == 0.06 else "", f"psi = {psi:g}")
    panels[0].plot([], [], "o", color="0.3", mfc="white", label="open: no 25/50 mode (follows 50 Hz)")
    legend_below(fig, ncol=2)
    return fig


@figure("controller_plant_step", "The feeder controller's plant (scenes/em_feeder_controlled.xml, locked at the "
        "working mode): the phase of the trough's motion per period after a +0.05 Hz step of the supply, per Hz, "
        "against the one-degree-of-freedom slope 180 / (pi zeta f0).")
def controller_plant_step(ctx: Context):
    data = ctx.json("controller.json")["stability"]
    response = data.nums("phase_response_deg_per_hz")
    period = data.num("period_s")
    slope = data.num("phase_slope_deg_hz")
    fig, ax = axes()
    t = period * (np.arange(len(response)) + 0.5)          # the middle of each period it is measured over
    theory = ctx.json("feeder_sweep.json")["working_mode"]
    zeta_modes, f_modes = theory.num("damping_ratio"), theory.num("frequency_hz")
    sdof = 180.0 / (math.pi * zeta_modes * f_modes)
    tau = 1.0 / (zeta_modes * 2 * math.pi * f_modes)
    tt = np.linspace(0.0, t[-1], 300)
    reference_line(ax, tt, sdof * (1 - np.exp(-tt / tau)),
                   f"one dof, zeta {zeta_modes:.3f}, f0 {f_modes:.1f} Hz: 180/(pi zeta f0) (1 - e^(-zeta w0 t)) "
                   "(vibro.core.modes)")
    vibro_line(ax, t, response, f"vibro, period by period (settles at {slope:.1f} deg/Hz)", ms=3)
    labels(ax, "time after the step [s]", "phase change per Hz of step [deg/Hz]",
           "Controller plant: phase response to a supply-frequency step")
    legend(ax, loc="lower right")
    return fig
