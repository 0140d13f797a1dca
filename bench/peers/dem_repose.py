"""Angle of repose of a poured heap on a square plate: the native engine against LIGGGHTS.

Spheres (r = 2 mm +-10 %, 2500 kg/m^3, E = 1e7 Pa, nu = 0.3, e = 0.5, mu = 0.5, constant-torque
rolling resistance mu_r, LIGGGHTS's `rolling_friction cdt`) are poured onto the centre of a
square plate of half-width 40 mm: every 40 ms a batch of 20 appears at rest on a jittered
5 x 4 lattice 60 mm above the plate (a batch falls a pitch before the next one comes), 100
batches in all; the heap grows as a cone, spills over the plate's edges, and after the pour it
rests for 1.5 s. Both codes are given the same batches (positions and radii; the runner writes
LIGGGHTS's batches as `create_atoms` and the plate as an STL mesh) at the same step (48 % of
the Rayleigh time of the smallest sphere). The spheres that fall below z = -50 mm leave both
runs (LIGGGHTS loses them at its box, vibro parks them).

The angle is taken the same way from both final states: the heap's surface is the highest
particle top in rings around the plate's centre, and the angle is the slope of a straight line
fitted to it over the rings between 20 % and 90 % of the plate's half-width. The mean speed of
the spheres on the plate is written with it (the heap is at rest). Each seed of the lattice's
jitter runs in both codes, so the seeds' spread shows how far one heap is from another.

    python -m bench run dem_repose [--rolling 0.1 0.2 0.3] [--seeds 1 2 ...] (1 to 16 by default) [--batches 100] [--no-peer]

Writes bench/results/dem_repose.json (about 75 minutes with the peer).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench.peers import liggghts_peer
from bench import suite
from bench.suite import ROOT, write_results

DECK = ROOT / "bench" / "peers" / "liggghts" / "pour.in"

RADIUS, SPREAD, DENSITY, YOUNGS, POISSON, RESTITUTION, FRICTION = 0.002, 0.1, 2500.0, 1e7, 0.3, 0.5, 0.5
BASE = 0.04          # half-width of the square plate [m]
BATCH = (5, 4)       # a batch's lattice
INTERVAL = 0.04      # between batches [s]
DROP = 0.06          # height of a batch above the plate [m]
REST = 1.5           # after the last batch [s]
FLOOR = -0.05        # spheres below this height leave the run (LIGGGHTS's box) [m]


def batches(count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Centres (count, 3) and radii of the poured spheres, batch after batch: each batch a
    lattice about the plate's axis, jittered by 10 % of the radius (no two spheres overlap)."""
    rng = np.random.default_rng(seed)
    pitch = 2.1 * RADIUS * (1 + SPREAD)
    nx, ny = BATCH
    lattice = np.array([((ix - (nx - 1) / 2) * pitch, (iy - (ny - 1) / 2) * pitch, DROP)
                        for ix in range(nx) for iy in range(ny)])
    sites = np.concatenate([lattice] * math.ceil(count / len(lattice)))[:count]
    return sites + rng.uniform(-0.1, 0.1, sites.shape) * RADIUS, RADIUS * (1 + rng.uniform(-SPREAD, SPREAD, count))


def repose_angle(centres: np.ndarray, radii: np.ndarray, velocities: np.ndarray) -> dict:
    """The heap's angle [deg] from the tops of its particles (see the module's doc), its height
    [mm], and the mean speed of the particles on the plate [m/s]."""
    on_base = (centres[:, 2] > -RADIUS) & (np.abs(centres[:, 0]) < BASE) & (np.abs(centres[:, 1]) < BASE)
    speed = float(np.sqrt((velocities[on_base] ** 2).sum(1)).mean())
    c, r = centres[on_base], radii[on_base]
    rho = np.hypot(c[:, 0], c[:, 1])
    top = c[:, 2] + r
    edges = np.linspace(0, BASE, 21)
    mids, surface = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        ring = (rho >= lo) & (rho < hi)
        if ring.sum() >= 3:
            mids.append(0.5 * (lo + hi))
            surface.append(float(np.max(top[ring])))
    mids, surface = np.array(mids), np.array(surface)
    fit = (mids > 0.2 * BASE) & (mids < 0.9 * BASE)
    slope = np.polyfit(mids[fit], surface[fit], 1)[0]
    return {"angle_deg": float(math.degrees(math.atan(-slope))), "on_base": int(on_base.sum()),
            "heap_height_mm": float(surface.max() * 1e3), "rings": int(fit.sum()), "mean_speed_on_base_m_s": speed}


def run_vibro(centres, radii, rolling: float, dt: float, save=None) -> dict:
    import mujoco

    from vibro.plugins.load import dem

    config = {"count": len(radii), "radius": RADIUS, "radius_spread": SPREAD, "density": DENSITY,
              "youngs_modulus": YOUNGS, "poisson": POISSON, "restitution": RESTITUTION, "friction": FRICTION,
              "rolling_friction": rolling}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
    xml = f"""<mujoco><option timestep="{dt}" integrator="Euler" gravity="0 0 -9.81"/>
      <extension><plugin plugin="vibro.dem"><instance name="heap">{entries}</instance></plugin></extension>
      <worldbody><body name="plate"><plugin instance="heap"/>
        <geom type="box" size="{BASE} {BASE} 0.001" pos="0 0 -0.001"/></body></worldbody>
    </mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.flag[:] = 0.0
    size = BATCH[0] * BATCH[1]
    interval = round(INTERVAL / dt)
    start = time.perf_counter()
    for first in range(0, len(radii), size):
        batch = slice(first, first + size)
        bed.pos[batch], bed.radius[batch], bed.vel[batch], bed.omega[batch] = centres[batch], radii[batch], 0, 0
        bed.flag[batch] = 3.0
        mujoco.mj_step(model, data, nstep=interval)
        bed.flag[bed.pos[:, 2] < FLOOR] = 0.0   # fallen off: out of the run, as LIGGGHTS loses them
    for _ in range(round(REST / INTERVAL)):
        mujoco.mj_step(model, data, nstep=interval)
        bed.flag[bed.pos[:, 2] < FLOOR] = 0.0
    wall = time.perf_counter() - start
    active = bed.flag != 0
    if save:
        np.savez(save, pos=bed.pos[active], radius=bed.radius[active], vel=bed.vel[active])
    return dict(repose_angle(bed.pos[active], bed.radius[active], bed.vel[active]), wall_s=wall,
                atoms=int(active.sum()))


def run_liggghts(centres, radii, rolling: float, dt: float, save=None) -> dict | None:
    exe = liggghts_peer.executable()
    if exe is None:
        print("LIGGGHTS not installed (apt-get install liggghts): peer skipped", file=sys.stderr)
        return None
    with tempfile.TemporaryDirectory(prefix="liggghts_pour_") as wd:
        size = BATCH[0] * BATCH[1]
        interval = round(INTERVAL / dt)
        lines = []
        for first in range(0, len(radii), size):
            for i in range(first, min(first + size, len(radii))):
                x, y, z = (float(v) for v in centres[i])
                lines += [f"create_atoms 1 single {x!r} {y!r} {z!r} units box",
                          f"set atom {i + 1} diameter {2 * float(radii[i])!r} density {DENSITY}"]
            lines.append(f"run {interval}")
        lines.append(f"run {round(REST / INTERVAL) * interval}")
        (Path(wd) / "batches.in").write_text("\n".join(lines) + "\n")
        b = BASE
        corners = [(-b, -b), (b, -b), (b, b), (-b, b)]
        facets = [(corners[0], corners[1], corners[2]), (corners[0], corners[2], corners[3])]
        stl = ["solid base"] + [line for f in facets for line in (
            "facet normal 0 0 1", " outer loop", *[f"  vertex {x!r} {y!r} 0.0" for x, y in f], " endloop", "endfacet")]
        (Path(wd) / "base.stl").write_text("\n".join(stl + ["endsolid base"]) + "\n")
        cmd = [exe, "-in", str(DECK), "-echo", "none", "-log", "log.liggghts", "-nocite",
               "-var", "dt", repr(dt), "-var", "murf", repr(rolling), "-var", "half", repr(0.2),
               "-var", "top", repr(DROP + 0.05), "-var", "bottom", repr(FLOOR),
               "-var", "E", repr(YOUNGS), "-var", "nu", repr(POISSON), "-var", "e", repr(RESTITUTION),
               "-var", "mu", repr(FRICTION)]
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, env=liggghts_peer.environment(), check=False)
        wall = time.perf_counter() - start
        log = (Path(wd) / "log.liggghts").read_text(errors="replace") if (Path(wd) / "log.liggghts").exists() else ""
        if proc.returncode != 0 or "PEER_DONE" not in log:
            raise RuntimeError("liggghts failed:\n" + "\n".join((log or proc.stdout).splitlines()[-20:]))
        dump = np.loadtxt(Path(wd) / "heap.dump", skiprows=9, ndmin=2)
    if save:
        np.savez(save, pos=dump[:, 2:5], radius=dump[:, 1], vel=dump[:, 5:8])
    return dict(repose_angle(dump[:, 2:5], dump[:, 1], dump[:, 5:8]), wall_s=wall, atoms=int(len(dump)))


@suite.case(results=("dem_repose.json",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batches", type=int, default=100, help="batches of 20 spheres poured")
    parser.add_argument("--rolling", type=float, nargs="+", default=[0.1, 0.2, 0.3])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 17)), help="seeds of the batches' jitter")
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--save", help="a folder for the final states (npz), for a look at them")
    parser.add_argument("--out", help="the results file (default bench/results/dem_repose.json)")
    args = parser.parse_args(argv)

    count = args.batches * BATCH[0] * BATCH[1]
    dt = liggghts_peer.choose_timestep(RADIUS * (1 - SPREAD), YOUNGS, 50.0, POISSON, DENSITY, 0.48)[0]
    out = {"count": count, "plate_half_width_m": BASE, "batch": list(BATCH),
           "interval_s": INTERVAL, "drop_height_m": DROP, "rest_s": REST, "timestep_s": dt, "runs": []}
    for seed in args.seeds:
        centres, radii = batches(count, seed)
        for rolling in args.rolling:
            def save(code: str, rolling=rolling, seed=seed) -> Path | None:
                return Path(args.save) / f"{code}_mur{rolling}_seed{seed}.npz" if args.save else None
            row = {"rolling_friction": rolling, "seed": seed, "vibro": run_vibro(centres, radii, rolling, dt, save("vibro"))}
            if not args.no_peer:
                row["liggghts"] = run_liggghts(centres, radii, rolling, dt, save("liggghts"))
            out["runs"].append(row)
            print(json.dumps(row), flush=True)
    write_results("dem_repose", out, args.out)
    return 0
