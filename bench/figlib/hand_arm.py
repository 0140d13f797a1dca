"""Figure of seed 002: RMS motion along the hand-arm chain of the impact drill."""

from __future__ import annotations

import numpy as np

from .core import VIBRO, VIBRO_3, Context, axes, figure, labels, legend_below

POINTS = ("handle", "m2", "m1", "m0")
QUANTITIES = (("RMS acceleration [m/s²]", 1.0), ("RMS velocity [m/s]", 1.0), ("RMS displacement [mm]", 1e3))


@figure("hand_arm_table1", "Seed 002 Table 1 (rear hand, along the spindle): RMS acceleration, velocity and "
        "displacement at the handle and the arm's masses, the seed's values against vibro's scene "
        "(scenes/impact_drill_hand_arm.xml) and its 'z only' variant.")
def hand_arm_table1(ctx: Context):
    data = ctx.json("hand_arm_table1.json")
    runs = {r["config"]: r for r in data["runs"]}
    fig, panels = axes(ncols=3, figsize=(6.5, 3.8))
    x = np.arange(len(POINTS))
    width = 0.27
    for i, (ax, (label, scale)) in enumerate(zip(panels, QUANTITIES)):
        seed = [data["seed_table1"][p].nums()[i] * scale for p in POINTS]
        ax.bar(x - width, seed, width, color="0.25", label="seed 002 Table 1")
        for k, (config, name, color) in enumerate((("z_only", "vibro, z only", VIBRO_3),
                                                   ("scene", "vibro, scene", VIBRO))):
            rear = runs[config]["rear_z"]
            values = [rear[p]["ours"][i] * scale if rear[p]["ours"] is not None else np.nan for p in POINTS]
            ax.bar(x + k * width, values, width, color=color, label=name)
        ax.set_xticks(x, POINTS)
        labels(ax, "point of the arm [-]", label)
    fig.suptitle("Rear hand, along the spindle, 90 N at 23.3 Hz + impulses (vibro's z set has no m0)", fontsize=9)
    legend_below(fig, ncol=3)
    return fig
