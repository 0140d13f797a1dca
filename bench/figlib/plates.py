"""Figure of the elastic trough bottom: transport against the bottom's detuning."""

from __future__ import annotations

import numpy as np

from .core import (VIBRO, VIBRO_2, VIBRO_3, VIBRO_4, Context, ResultsError, axes, figure, labels, legend_below,
                   vibro_line)

RIGID_M = 0.01      # the benches' rigid bottom: a 10 mm plate (first mode 298 Hz)


@figure("elastic_bottom_detuning", "Transport over the modal elastic bottom (scenes/elastic_bottom.xml, 400 spheres, "
        "frame throw number 1.0) relative to the rigid bottom, against the bottom's first mode minus the frame "
        "frequency, at 25, 50 and 100 Hz: seed 000 Part I ch. 2 says in phase helps, out of phase and resonance hurt.")
def elastic_bottom_detuning(ctx: Context):
    study = ctx.json("elastic_bottom_study.json")["runs"]
    thickness = ctx.json("elastic_bottom.json")["runs"]
    fig, ax = axes(figsize=(6.5, 4.6))
    ax.axhline(1.0, color="black", lw=1.3, zorder=2,
               label="rigid bottom, same frame motion (the comparison of seed 000 Part I ch. 2)")
    ax.axvspan(0.0, 30.0, color="0.93", zorder=0, label="mode above the frame: bowing in phase (seed 000: helps)")
    series = [(study, 25.0, VIBRO_3, "^", "vibro, 25 Hz frame, +-2 Hz study"),
              (study, 50.0, VIBRO, "o", "vibro, 50 Hz frame, +-2 Hz study"),
              (study, 100.0, VIBRO_4, "s", "vibro, 100 Hz frame, +-2 Hz study"),
              (thickness, 50.0, VIBRO_2, "D", "vibro, 50 Hz frame, plate 1.2-2.5 mm")]
    for runs, frame, color, marker, label in series:
        rows = [r for r in runs if r.num("frame_frequency_hz") == frame]
        rigid = [r.num("transport_velocity_mm_s") for r in rows if r.num("thickness_m") == RIGID_M]
        elastic = sorted((r.num("first_mode_hz") - frame, r.num("transport_velocity_mm_s")) for r in rows
                         if r.num("thickness_m") != RIGID_M)
        if not rigid or not elastic:
            raise ResultsError(runs.path, runs.key, f"needs the rigid ({RIGID_M * 1e3:g} mm) and elastic plates "
                               f"at {frame:g} Hz")
        d, v = np.array(elastic).T
        vibro_line(ax, d, v / rigid[0], label, color=color, marker=marker, ls="-" if runs is study else "--")
    ax.set_xlim(-16, 26)
    labels(ax, "bottom's first mode minus frame frequency [Hz]", "transport / rigid bottom's [-]",
           "Elastic trough bottom: transport against the bottom's tuning")
    legend_below(fig, ncol=2)
    return fig
