"""Figures of the bulk material: transport against the throw number, the bed's velocity profile,
convergence in the time step and the collision time, the angle of repose, speed against N."""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import NullFormatter

from .core import (REFERENCE_2, VIBRO, VIBRO_2, VIBRO_3, VIBRO_4, Context, axes, figure, labels, legend,
                   legend_below, reference_line, vibro_line)

VELOCITY = "transport velocity [mm/s]"
MIN_LAYER = 10          # particles a layer of the velocity profile needs to be drawn
LIGGGHTS = "LIGGGHTS 3.8"


def _runs(conv, case: str, varied: str):
    return [r for r in conv["runs"] if r["case"] == case and r["varied"] == varied]


def _liggghts_seeds(peer, case: str) -> np.ndarray:
    return np.array([r.num("transport_velocity_mm_s") for _, r in peer["liggghts"][case].items()])


@figure("transport_gamma", "Transport velocity against the throw number Gamma (mu 0.5, beta 30 deg, 50 Hz): one "
        "particle on the kinematic trough and the 1000-sphere bed, vibro against the material-point theory "
        "(vibro.references.point_theory) and LIGGGHTS 3.8 on the same bed (bench/peers).")
def transport_gamma(ctx: Context):
    theory = ctx.json("point_theory_curve.json")["rows"]
    point = ctx.json("point_comparison.json")["rows"]
    conv = ctx.json("transport_convergence.json")
    peer = ctx.json("dem_peer.json")
    spread = ctx.json("liggghts_spread01.json")
    fig, ax = axes(figsize=(6.5, 4.6))
    reference_line(ax, theory.column("gamma"), theory.column("velocity_mm_s"),
                   "material-point theory, plastic impact (Blekhman; Goncharevich, vibro.references.point_theory)")
    g = point.column("gamma")
    vibro_line(ax, g, point.column("box_mm_s"), "vibro, one cube (MuJoCo contacts)", ms=4)
    vibro_line(ax, g, point.column("held_sphere_mm_s"), "vibro, one sphere held by rolling resistance",
               color=VIBRO_3, marker="^", ls=":")
    vibro_line(ax, g, point.column("free_sphere_mm_s"), "vibro, one free sphere", color=REFERENCE_2, marker="v",
               ls=":", mfc="white")
    bed_g, mj, dem, lig, lig12 = [], [], [], [], []
    for case in ("sliding", "hopping"):
        runs = [r for v in ("scene", "seed 2", "seed 3") for r in _runs(conv, case, v)]
        bed_g.append(runs[0].num("gamma"))
        mj.append([r.num("transport_velocity_mm_s") for r in runs])
        dem.append([r.num("last_half_mm_s") for label, r in peer["vibro"][case].items()
                    if label in ("48 % t_R", "seed 2", "seed 3")])
        lig.append(_liggghts_seeds(peer, case))
        lig12.append(spread[case].num("transport_velocity_mm_s"))
    off = 0.035
    beds = ((mj, -off, VIBRO_2, "s", "vibro, 1000-sphere bed, MuJoCo contacts (3 seeds)"),
            (dem, 0.0, VIBRO_4, "D", "vibro.dem, 1000-sphere bed (3 seeds)"))
    for values, dx, color, marker, label in beds:
        means = [np.mean(v) for v in values]
        err = [np.ptp(v) / 2 for v in values]
        ax.errorbar(np.array(bed_g) + dx, means, yerr=err, fmt=marker, color=color, ms=5, capsize=2, zorder=5,
                    label=label)
    ax.errorbar(np.array(bed_g) + off, [np.mean(v) for v in lig], yerr=[np.ptp(v) / 2 for v in lig], fmt="*",
                color="black", ms=8, capsize=2, zorder=3,
                label=f"{LIGGGHTS}, same bed, 48 % t_R, 2 seeds (bench/peers)")
    ax.plot(np.array(bed_g) + 2 * off, lig12, "x", color="black", ms=6, zorder=3,
            label=f"{LIGGGHTS}, same bed, 12 % t_R (bench/peers)")
    ax.axvline(1.0, color=REFERENCE_2, lw=0.6, ls=":")
    ax.text(1.0, 0.97, " lift-off", transform=ax.get_xaxis_transform(), fontsize=7, color=REFERENCE_2, va="top")
    labels(ax, "throw number Γ [-]", VELOCITY, "Transport on the kinematic trough, f = 50 Hz, beta = 30 deg, mu = 0.5")
    legend_below(fig, ax)
    return fig


@figure("velocity_profile", "The bed's transport velocity over its height (1000 spheres, sliding Gamma 0.8 and "
        "hopping Gamma 2): vibro on MuJoCo's contacts and on vibro.dem against LIGGGHTS 3.8 on the same case "
        "(bench/peers).")
def velocity_profile(ctx: Context):
    data = ctx.json("velocity_profile.json")["cases"]
    fig, panels = axes(ncols=2, figsize=(6.5, 4.2))
    styles = (("LIGGGHTS", "black", "*", f"{LIGGGHTS}, 48 % t_R (bench/peers)"),
              ("vibro.dem", VIBRO_4, "D", "vibro.dem, 48 % t_R"),
              ("vibro, MuJoCo contacts", VIBRO, "o", "vibro, MuJoCo contacts (scene settings)"))
    for ax, case in zip(panels, ("sliding", "hopping")):
        entry = data[case]
        for key, color, marker, label in styles:
            profile = entry[key]["velocity_profile"]
            keep = profile.column("particles") >= MIN_LAYER        # a layer of one or two particles is noise
            v, h = profile.column("velocity_mm_s")[keep], profile.column("height_mm")[keep]
            draw = reference_line if key == "LIGGGHTS" else vibro_line
            kwargs = {"color": color, "marker": marker} if key != "LIGGGHTS" else {"marker": marker, "ms": 7}
            draw(ax, v, h, label, **kwargs)
            ax.axhline(entry[key].num("bed_height_mm"), color=color, lw=0.7, ls=":", zorder=1)
        labels(ax, VELOCITY, "height above the bottom [mm]", f"{case}, Γ = {entry.num('gamma'):g}")
        mean = entry["LIGGGHTS"].num("transport_velocity_mm_s")
        low, high = ax.get_xlim()
        ax.set_xlim(min(low, 0.7 * mean), max(high, 1.3 * mean))       # +-30 %: a flat profile looks flat
    panels[1].plot([], [], ":", color="0.4", label="dotted: bed height (95th percentile of the tops)")
    legend_below(fig, ncol=2)
    return fig


@figure("step_convergence", "Convergence of the bed's transport velocity in the time step, the collision held at "
        "1 ms (scenes/trough_kinematic.xml, MuJoCo contacts) and on vibro.dem, against LIGGGHTS 3.8 on the same bed "
        "(bench/peers).")
def step_convergence(ctx: Context):
    conv = ctx.json("transport_convergence.json")
    peer = ctx.json("dem_peer.json")
    spread = ctx.json("liggghts_spread01.json")
    fig, panels = axes(ncols=2, figsize=(6.5, 4.2))
    for ax, case in zip(panels, ("sliding", "hopping")):
        runs = [r for r in conv["runs"]
                if r["case"] == case and r.num("contact_time_s") == 0.001 and r.num("seed") == 1]
        runs.sort(key=lambda r: r.num("timestep_s"))
        lig = _liggghts_seeds(peer, case)
        lig12 = spread[case]
        ax.axhspan(lig12.num("transport_velocity_mm_s") - lig12.num("velocity_block_spread_mm_s"),
                   lig12.num("transport_velocity_mm_s") + lig12.num("velocity_block_spread_mm_s"), color="0.85",
                   zorder=0, label=f"{LIGGGHTS}, 12 % t_R, +- block spread (bench/peers)")
        reference_line(ax, [peer.num("timestep_s") * 1e3] * len(lig), lig,
                       f"{LIGGGHTS}, 48 % t_R, 2 seeds (bench/peers)", ls="none", marker="*", ms=8)
        dt = np.array([r.num("timestep_s") for r in runs]) * 1e3
        v = np.array([r.num("transport_velocity_mm_s") for r in runs])
        err = np.array([r.num("block_spread_mm_s") for r in runs])
        ax.errorbar(dt, v, yerr=err, color=VIBRO, marker="o", capsize=2, zorder=4,
                    label="vibro, MuJoCo contacts, 1 ms collisions (+- block spread)")
        dem = [(r.num("timestep_s") * 1e3, r.num("last_half_mm_s")) for label, r in peer["vibro"][case].items()
               if label in ("48 % t_R", "24 % t_R")]
        dem.sort()
        vibro_line(ax, *np.array(dem).T, "vibro.dem, 24 and 48 % t_R", color=VIBRO_4, marker="D")
        ax.set_xscale("log")
        ax.set_xticks([0.04, 0.1, 0.2, 0.4], ["0.04", "0.1", "0.2", "0.4"])
        ax.xaxis.set_minor_formatter(NullFormatter())
        labels(ax, "time step [ms]", VELOCITY, f"{case}, Γ = {runs[0].num('gamma'):g}")
    legend_below(fig, ncol=2)
    return fig


@figure("collision_time", "The bed's transport velocity against MuJoCo's collision time (4 steps a collision, "
        "scenes/trough_kinematic.xml), against LIGGGHTS 3.8 on the same bed (bench/peers), whose Hertz collisions "
        "last about 0.5 ms.")
def collision_time(ctx: Context):
    conv = ctx.json("transport_convergence.json")
    spread = ctx.json("liggghts_spread01.json")
    fig, panels = axes(ncols=2, figsize=(6.5, 4.0))
    for ax, case in zip(panels, ("sliding", "hopping")):
        runs = [r for r in conv["runs"] if r["case"] == case and r.num("seed") == 1
                and abs(r.num("contact_time_s") / r.num("timestep_s") - 4.0) < 1e-6]
        runs.sort(key=lambda r: r.num("contact_time_s"))
        lig = spread[case]
        mean, band = lig.num("transport_velocity_mm_s"), lig.num("velocity_block_spread_mm_s")
        ax.axhspan(mean - band, mean + band, color="0.85", zorder=0)
        ax.axhline(mean, color="black", lw=1.3, zorder=2,
                   label=f"{LIGGGHTS}, Hertz, E = 1e7 Pa, 12 % t_R (bench/peers)")
        tc = np.array([r.num("contact_time_s") for r in runs]) * 1e3
        vibro_line(ax, tc, [r.num("transport_velocity_mm_s") for r in runs],
                   "vibro, MuJoCo contacts, 4 steps a collision")
        labels(ax, "collision time [ms]", VELOCITY, f"{case}, Γ = {runs[0].num('gamma'):g}")
    legend_below(fig, ncol=2)
    return fig


@figure("speed", "Simulated seconds per wall second against the number of particles (one core, the hopping bed): "
        "vibro on MuJoCo's contacts, MuJoCo's step alone, vibro.dem, and LIGGGHTS 3.8 (bench/peers) at 12 % and "
        "48 % of the Rayleigh time.")
def speed(ctx: Context):
    mj = ctx.json("transport_speed.json")
    dem = ctx.json("dem_speed.json")
    fig, ax = axes()
    for rows, rf, marker, ls in ((mj["liggghts"], 0.12, "x", "-"), (mj["liggghts"], 0.48, "*", "--")):
        part = sorted((r.num("n"), r.num("sim_s_per_wall_s")) for r in rows if r.num("rayleigh_fraction") == rf)
        reference_line(ax, *np.array(part).T, f"{LIGGGHTS}, {rf * 100:.0f} % t_R (bench/peers, transport_speed.json)",
                       marker=marker, ls=ls, ms=7)
    part = sorted((r.num("n"), r.num("sim_s_per_wall_s")) for r in dem["liggghts"])
    reference_line(ax, *np.array(part).T, f"{LIGGGHTS}, 48 % t_R (bench/peers, dem_speed.json)", marker="*", ls="none",
                   ms=9, color=REFERENCE_2)
    for rows, label, color, marker in ((mj["vibro"], "vibro, MuJoCo contacts (scene: 0.25 ms steps)", VIBRO, "o"),
                                       (mj["mujoco_floor"], "MuJoCo's mj_step alone, same bed", VIBRO_3, "^"),
                                       (dem["vibro_dem"], "vibro.dem, 48 % t_R", VIBRO_4, "D")):
        part = sorted((r.num("n"), r.num("sim_s_per_wall_s")) for r in rows)
        vibro_line(ax, *np.array(part).T, label, color=color, marker=marker)
    ax.set_xscale("log")
    ax.set_yscale("log")
    labels(ax, "particles N [-]", "simulated seconds per wall second [s/s]", "Speed on one core, hopping bed (Γ = 2)")
    legend(ax, loc="upper right", fontsize=6.8)
    return fig


@figure("repose", "Angle of repose and height of a heap of 2000 spheres poured onto a plate, against the rolling "
        "resistance mu_r: vibro.dem against LIGGGHTS 3.8 with the same batches (bench/peers); lines through the "
        "seeds' means, the seeds as points.")
def repose(ctx: Context):
    runs = ctx.json("dem_repose.json")["runs"]
    fig, (left, right) = axes(ncols=2, figsize=(6.5, 3.6))
    mu_r = runs.column("rolling_friction")
    levels = np.unique(mu_r)
    for ax, key, unit in ((left, "angle_deg", "angle of repose [deg]"), (right, "heap_height_mm", "heap height [mm]")):
        peer = np.array([r["liggghts"].num(key) for r in runs])
        ours = np.array([r["vibro"].num(key) for r in runs])
        reference_line(ax, levels, [peer[mu_r == m].mean() for m in levels],
                       f"{LIGGGHTS}, cdt rolling (bench/peers)", marker="*", ms=8)
        ax.plot(mu_r - 0.004, peer, ls="none", marker="*", ms=4, color=REFERENCE_2, zorder=3)
        vibro_line(ax, levels, [ours[mu_r == m].mean() for m in levels], "vibro.dem, cdt rolling", color=VIBRO_4,
                   marker="D")
        ax.plot(mu_r + 0.004, ours, ls="none", marker="D", ms=3, color=VIBRO_4, alpha=0.5, zorder=3)
        labels(ax, "rolling resistance mu_r [-]", unit)
        ax.set_xlim(0.0, 0.4)
    legend(left, loc="upper left")
    return fig
