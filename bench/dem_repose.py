"""Angle of repose of a heap on a square base: the native engine against LIGGGHTS.

A block of N spheres (r = 2 mm +-10 %, 2500 kg/m^3, E = 1e7 Pa, nu = 0.3, e = 0.5, mu = 0.5,
constant-torque rolling resistance mu_r, LIGGGHTS's `rolling_friction cdt`) stands at rest on
a jittered lattice on a square plate of half-width 30 mm (the block as wide as the plate); at
t = 0 it slumps, what spills over the plate's edges falls away, and a heap remains. Both codes
start from the same positions and radii (the runner writes LIGGGHTS's data file and the plate
as an STL mesh) and run at the same step (48 % of the Rayleigh time of the smallest sphere).
The angle is taken the same way from both final states: the heap's surface is the highest
particle top in rings around the plate's centre, and the angle is the slope of a straight line
fitted to that surface between 25 % and 75 % of the plate's half-width.

    python bench/dem_repose.py [--count 2000] [--rolling 0.1 0.3] [--seconds 1.5] [--no-peer]

Writes bench/results/dem_repose.json.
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

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench" / "peers"))
DECK = ROOT / "bench" / "peers" / "liggghts" / "heap.in"

RADIUS, SPREAD, DENSITY, YOUNGS, POISSON, RESTITUTION, FRICTION = 0.002, 0.1, 2500.0, 1e7, 0.3, 0.5, 0.5
BASE = 0.03          # half-width of the square plate [m]


def column(count: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Centres and radii of the starting block: a square lattice over the plate, stacked up,
    with a jitter of 5 % of the radius (no two spheres overlap)."""
    rng = np.random.default_rng(seed)
    radii = RADIUS * (1 + rng.uniform(-SPREAD, SPREAD, count))
    pitch = 2.05 * RADIUS * (1 + SPREAD)
    side = np.arange(-BASE + pitch / 2, BASE - pitch / 2 + 1e-12, pitch)
    xy = np.array([(x, y) for x in side for y in side])
    layers = math.ceil(count / len(xy))
    sites = np.array([(x, y, pitch / 2 + k * pitch) for k in range(layers) for x, y in xy])[:count]
    return sites + rng.uniform(-0.05, 0.05, sites.shape) * RADIUS, radii


def repose_angle(centres: np.ndarray, radii: np.ndarray) -> dict:
    """The heap's angle [deg] from the tops of its particles (see the module's doc)."""
    on_base = (centres[:, 2] > -RADIUS) & (np.abs(centres[:, 0]) < BASE) & (np.abs(centres[:, 1]) < BASE)
    c, r = centres[on_base], radii[on_base]
    rho = np.hypot(c[:, 0], c[:, 1])
    top = c[:, 2] + r
    extent = BASE
    edges = np.linspace(0, extent, 21)
    mids, surface = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        ring = (rho >= lo) & (rho < hi)
        if ring.sum() >= 3:
            mids.append(0.5 * (lo + hi))
            surface.append(float(np.max(top[ring])))
    mids, surface = np.array(mids), np.array(surface)
    fit = (mids > 0.25 * extent) & (mids < 0.75 * extent)
    slope = np.polyfit(mids[fit], surface[fit], 1)[0]
    return {"angle_deg": float(math.degrees(math.atan(-slope))), "on_base": int(on_base.sum()),
            "heap_height_mm": float(surface.max() * 1e3), "rings": int(fit.sum())}


def run_vibro(centres, radii, rolling: float, seconds: float, dt: float) -> dict:
    import mujoco

    from vibro.plugins.load import dem

    config = {"count": len(radii), "radius": RADIUS, "radius_spread": SPREAD, "density": DENSITY,
              "youngs_modulus": YOUNGS, "poisson": POISSON, "restitution": RESTITUTION, "friction": FRICTION,
              "rolling_friction": rolling}
    entries = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
    xml = f"""<mujoco><option timestep="{dt}" integrator="Euler" gravity="0 0 -9.81"/>
      <extension><plugin plugin="vibro.dem"><instance name="heap">{entries}</instance></plugin></extension>
      <worldbody><body name="base"><plugin instance="heap"/>
        <geom type="box" size="{BASE} {BASE} 0.001" pos="0 0 -0.001"/></body></worldbody>
    </mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    bed = dem.engine(model, data)
    bed.pos[:], bed.radius[:] = centres, radii
    bed.flag[:] = 3.0
    start = time.perf_counter()
    mujoco.mj_step(model, data, nstep=round(seconds / dt))
    wall = time.perf_counter() - start
    speed = float(np.sqrt((bed.vel**2).sum(1)).max())
    return dict(repose_angle(bed.pos.copy(), bed.radius.copy()), wall_s=wall, largest_speed_m_s=speed)


def run_liggghts(centres, radii, rolling: float, seconds: float, dt: float) -> dict | None:
    import liggghts_peer

    exe = liggghts_peer.executable()
    if exe is None:
        print("LIGGGHTS not installed (apt-get install liggghts): peer skipped", file=sys.stderr)
        return None
    with tempfile.TemporaryDirectory(prefix="liggghts_heap_") as wd:
        lo, hi = centres.min(0) - 0.2, centres.max(0) + 0.2
        lo[2] = -0.05
        lines = ["vibro column", "", f"{len(radii)} atoms", "1 atom types", "",
                 f"{lo[0]} {hi[0]} xlo xhi", f"{lo[1]} {hi[1]} ylo yhi", f"{lo[2]} {hi[2]} zlo zhi", "", "Atoms", ""]
        lines += [f"{i + 1} 1 {2 * float(r)!r} {DENSITY} {float(x)!r} {float(y)!r} {float(z)!r}"
                  for i, ((x, y, z), r) in enumerate(zip(centres, radii))]
        (Path(wd) / "column.data").write_text("\n".join(lines) + "\n")
        b = BASE
        corners = [(-b, -b), (b, -b), (b, b), (-b, b)]
        facets = [(corners[0], corners[1], corners[2]), (corners[0], corners[2], corners[3])]
        stl = ["solid base"] + [line for f in facets for line in (
            "facet normal 0 0 1", " outer loop", *[f"  vertex {x!r} {y!r} 0.0" for x, y in f], " endloop", "endfacet")]
        (Path(wd) / "base.stl").write_text("\n".join(stl + ["endsolid base"]) + "\n")
        cmd = [exe, "-in", str(DECK), "-echo", "none", "-log", "log.liggghts", "-nocite",
               "-var", "dt", repr(dt), "-var", "t", repr(seconds), "-var", "murf", repr(rolling),
               "-var", "E", repr(YOUNGS), "-var", "nu", repr(POISSON), "-var", "e", repr(RESTITUTION),
               "-var", "mu", repr(FRICTION)]
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, env=liggghts_peer.environment(), check=False)
        wall = time.perf_counter() - start
        log = (Path(wd) / "log.liggghts").read_text(errors="replace") if (Path(wd) / "log.liggghts").exists() else ""
        if proc.returncode != 0 or "PEER_DONE" not in log:
            raise RuntimeError("liggghts failed:\n" + "\n".join((log or proc.stdout).splitlines()[-20:]))
        dump = np.loadtxt(Path(wd) / "heap.dump", skiprows=9)
    return dict(repose_angle(dump[:, 2:5], dump[:, 1]), wall_s=wall, atoms=int(len(dump)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2000)
    parser.add_argument("--rolling", type=float, nargs="+", default=[0.1, 0.3])
    parser.add_argument("--seconds", type=float, default=1.5)
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "dem_repose.json"))
    args = parser.parse_args(argv)
    import liggghts_peer
    from vibro.analysis.summary import versions

    dt = liggghts_peer.choose_timestep(RADIUS * (1 - SPREAD), YOUNGS, 50.0, POISSON, DENSITY, 0.48)[0]
    centres, radii = column(args.count)
    out = {"versions": versions(), "count": args.count, "timestep_s": dt, "seconds": args.seconds, "runs": []}
    for rolling in args.rolling:
        row = {"rolling_friction": rolling, "vibro": run_vibro(centres, radii, rolling, args.seconds, dt)}
        if not args.no_peer:
            row["liggghts"] = run_liggghts(centres, radii, rolling, args.seconds, dt)
        out["runs"].append(row)
        print(json.dumps(row), flush=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
