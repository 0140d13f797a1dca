"""Figure of a calibration: the 50 Hz feeder's spring rate fitted to a measured resonance curve."""

from __future__ import annotations

from .core import REFERENCE, VIBRO, VIBRO_2, Context, axes, figure, labels, legend, reference_line, vibro_line


@figure("calibration_feeder_springs", "vibro calibrate on the 50 Hz feeder (scenes/em_feeder_50hz.xml): a resonance "
        "curve measured on a machine with 6 % stiffer springs (2 % noise), the shipped scene's curve and the curve "
        "after one factor on the four springs was fitted.")
def calibration_feeder_springs(ctx: Context):
    run = ctx.json("calibrate_seeds.json")["seed000"]
    hz = run.nums("swept_hz")
    (name, fitted), = run["parameters"].items()
    fig, ax = axes()
    reference_line(ax, hz, run.nums("measured_mm"), "measured: springs x 1.06, 2 % noise "
                   "(bench/seeds/calibrate_seeds.py)", ls="none", marker="o", color=REFERENCE)
    vibro_line(ax, hz, run.nums("simulated_before_mm"), "vibro, shipped scene (springs x 1)", color=VIBRO_2,
               ls="--", marker=".")
    vibro_line(ax, hz, run.nums("simulated_after_mm"), f"vibro, calibrated (springs x {fitted.num('fitted'):.4f})",
               color=VIBRO, marker=".")
    labels(ax, "supply frequency [Hz]", "double amplitude along the exciter axis [mm]",
           "Calibrating the spring rate from a resonance curve")
    legend(ax)
    return fig
