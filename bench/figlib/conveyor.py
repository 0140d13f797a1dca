"""Figures of seed 001's inertial conveyor: the synchronizing torque, the isolator points'
trajectories, the transport along the trough."""

from __future__ import annotations

import math

import numpy as np

from .core import (REFERENCE_2, VIBRO, VIBRO_2, VIBRO_3, Context, axes, figure, labels, legend, legend_below,
                   reference_line, vibro_line)

TORQUE = "synchronizing torque M_sync [N m]"


@figure("sync_torque_alpha", "The synchronizing torque M_sync(alpha) = (T_1 - T_2)/2 of the lab bench "
        "(scenes/inertial_conveyor.xml, 24.9 Hz): vibro time-stepped with both rotors on a prescribed motion, "
        "against Blekhman's first approximation (vibro.references.blekhman) and the maximum seed 001 reports.")
def sync_torque_alpha(ctx: Context):
    lab = ctx.json("sync_torque_curve.json")["lab_bench"]
    theory, stepped = lab["first_approximation"], lab["time_stepped"]
    paper = lab.num("paper_synchronizing_torque_nm")
    fig, ax = axes()
    for sign in (1, -1):
        ax.axhline(sign * paper, color=REFERENCE_2, ls="--", lw=1.2, zorder=2,
                   label=f"seed 001 §3: M_sync,max = {paper:g} N m (its simulation)" if sign > 0 else None)
    reference_line(ax, theory.nums("alpha_deg"), theory.nums("half_difference_nm"),
                   f"Blekhman's first approximation, max {theory.num('synchronizing_torque_nm'):.3f} N m "
                   "(vibro.references.blekhman)")
    vibro_line(ax, stepped.nums("alpha_deg"), stepped.nums("half_difference_nm"),
               f"vibro, time-stepped, max {stepped.num('synchronizing_torque_nm'):.3f} N m", ls="none", ms=6)
    ax.set_xticks(np.arange(0, 361, 45))
    labels(ax, "phase difference of the rotors α [deg]", TORQUE,
           "Lab bench (centre of mass 0.132 m above the line of action), 24.9 Hz")
    legend(ax, loc="lower left")
    return fig


@figure("sync_torque_table2", "Seed 001 Table 2: M_sync,max as the principal axes turn against the vibrators' "
        "working plane (resultant through the centre of mass), the paper against vibro time-stepped and the first "
        "approximation with the rotors carried by the body and without them.")
def sync_torque_table2(ctx: Context):
    rows = ctx.json("sync_torque_curve.json")["table2"]
    nu = rows.column("nu_deg")
    fig, ax = axes()
    reference_line(ax, nu, rows.column("paper_nm"), "seed 001 Table 2", marker="D", mfc="none", ms=6)
    reference_line(ax, nu, rows.column("first_approximation_nm"),
                   "first approximation, rotors carried (vibro.references.blekhman)", color=REFERENCE_2, ls="--")
    reference_line(ax, nu, rows.column("first_approximation_body_alone_nm"),
                   "first approximation, body alone (vibro.references.blekhman)", color=REFERENCE_2, ls=":")
    vibro_line(ax, nu, rows.column("time_stepped_nm"), "vibro, time-stepped")
    gamma = rows.column("gamma_deg")
    for x, g in zip(nu, gamma):
        ax.annotate(f"γ {g:g}", (x, 0.0), xycoords=("data", "axes fraction"), xytext=(0, 3),
                    textcoords="offset points", ha="center", fontsize=6.5, color=REFERENCE_2)
    labels(ax, "angle ν of the working direction to the principal axis [deg]", "M_sync,max [N m]",
           "Synchronizing torque, resultant through the centre of mass, 24.9 Hz")
    legend(ax, loc="upper left")
    return fig


@figure("isolator_trajectories", "Trajectories of the four isolator fastening points over four rotor periods "
        "(seed 001 Fig. 9-10) in the vertical longitudinal plane, the resultant through the centre of mass and "
        "the lab bench, against the free body's translation along the 30 deg work direction (seed 001 Table 1).")
def isolator_trajectories(ctx: Context):
    data = ctx.json("isolator_trajectories.json")
    free = data["free_body"]
    amplitude, angle = free.num("amplitude_mm"), math.radians(free.num("angle_deg"))
    fig, panels = axes(ncols=2, figsize=(6.5, 4.4))
    reach = 1.15 * amplitude
    for ax, name in zip(panels, ("resultant through the centre of mass", "lab bench")):
        run = data["runs"][name]
        s = np.linspace(-amplitude, amplitude, 2)
        reference_line(ax, s * math.cos(angle), s * math.sin(angle),
                       f"free body: 2 m_w e/(m_k + 2 m_w) = {amplitude:.3f} mm along 30 deg (seed 001 Table 1)", lw=3,
                       alpha=0.35)
        notes = []
        for site, color in (("iso1", VIBRO), ("iso3", VIBRO_2)):
            path = run["paths"][site]
            end = "discharge end" if path.num("site_x_m") > 0 else "feed end"
            vibro_line(ax, path.nums("x_mm"), path.nums("z_mm"), f"vibro, {site} and its pair ({end})", color=color,
                       marker=None)
            notes.append(f"{site}: {run['point_trajectories'][site].num('angle_deg'):.1f} deg")
        ax.text(0.03, 0.97, "\n".join(notes), transform=ax.transAxes, va="top", fontsize=7)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_aspect("equal", adjustable="box")
        labels(ax, "along the conveyor [mm]", "vertical [mm]", name)
    legend_below(fig, ncol=2)
    return fig


@figure("conveyor_sections", "Transport along the inertial conveyor's trough (1000 spheres, MuJoCo contacts, 6 s): "
        "the throw number under the bed and the bed's velocity per third, lab bench and resultant through the "
        "centre of mass, beside the material-point theory at the local motion (vibro.references.point_theory).")
def conveyor_sections(ctx: Context):
    data = ctx.json("conveyor_transport.json")
    fig, (top, bottom) = axes(nrows=2, sharex=True, figsize=(6.5, 5.2))
    names = {"lab": ("lab bench", VIBRO), "through_com": ("resultant through the centre of mass", VIBRO_3)}
    for run in data["runs"]:
        label, color = names.get(run["config"], (run["config"], VIBRO_2))
        sections = run["sections"]
        mid = 0.5 * (sections.column("from_mm") + sections.column("to_mm"))
        reference_line(bottom, mid, sections.column("point_theory_velocity_mm_s"),
                       f"material-point theory at the local motion, {label} (vibro.references.point_theory)",
                       color=color, ls=":", marker="x", alpha=0.8)
        vibro_line(bottom, mid, sections.column("velocity_mm_s"), f"vibro, bed, {label}", color=color)
        vibro_line(top, mid, sections.column("throw_number"), None, color=color)
    labels(top, "", "Γ under the bed [-]", "Inertial conveyor with 1000 spheres, per third of the trough")
    labels(bottom, "position along the trough from the inlet [mm]", "transport velocity [mm/s]")
    legend_below(fig, ncol=2)
    return fig
