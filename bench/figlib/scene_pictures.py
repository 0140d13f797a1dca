"""A picture of every shipped scene for the README: an offscreen MuJoCo render of the state a
run starts from (a bulk load's bed settled, from the settled-bed cache), from the default camera.

    python -m bench run scene_pictures [--size 640x360] [--out docs/figures/scenes] [SCENE ...]

About 1 minute with a warm bed cache (~/.cache/vibro); the first time, settling the beds adds a
few minutes. Writes docs/figures/scenes/NAME.png and bench/results/scene_pictures.json (the
scenes, the seconds each took).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import

from bench import suite  # noqa: E402
from bench.suite import ROOT, write_results  # noqa: E402
from vibro import Simulation, load  # noqa: E402
from vibro.ui.cli import version_line  # noqa: E402
from vibro.ui.render import View, parse_size, save_png  # noqa: E402


def picture(path: Path, out: Path, size: tuple[int, int]) -> float:
    start = time.perf_counter()
    scene = load(path)
    sim = Simulation(scene, frame_rate_hz=0)
    view = View(scene.model, *size, trough=scene.machine["trough"], source=str(path))
    save_png(str(out), view.frame(sim.data),
             {"Software": version_line(), "Source": str(path.relative_to(ROOT))}, "--out")
    view.close()
    return time.perf_counter() - start


@suite.case(results=("scene_pictures.json",), pictures=("docs/figures/scenes/*.png",))
def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", help="scene files (default: every scenes/*.xml)")
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--out", default=str(ROOT / "docs" / "figures" / "scenes"))
    args = parser.parse_args(argv)
    size = parse_size(args.size, "--size")
    folder = Path(args.out)
    folder.mkdir(parents=True, exist_ok=True)
    scenes = [Path(s).resolve() for s in args.scenes] or sorted((ROOT / "scenes").glob("*.xml"))
    seconds = {}
    for path in scenes:
        seconds[path.name] = round(picture(path, folder / f"{path.stem}.png", size), 2)
        print(f"{path.name}: {seconds[path.name]:.1f} s", flush=True)
    if not args.scenes:
        write_results("scene_pictures", {"size": list(size), "seconds": seconds})
    return 0
