"""``vibro picture``: an offscreen picture of a scene's settled state, the bed included."""

from __future__ import annotations

import mujoco

from vibro.core.scene import load
from vibro.ui.checks import number, output_file
from vibro.ui.commands.shared import scene_args, size as parse_size, version_line


def add_parser(sub) -> None:
    picture = sub.add_parser("picture", help="an offscreen picture of a scene: its settled state, the bed included")
    scene_args(picture)
    picture.add_argument("--out", required=True, metavar="PATH.png", help="the picture (.png)")
    picture.add_argument("--size", default="1280x720", metavar="WxH", help="size in pixels (1280x720)")
    picture.add_argument("--camera", metavar="NAME", help="a <camera> of the scene (default: a free camera)")
    picture.add_argument("--at", type=number(0.0, exclusive=False), default=0.0, metavar="S",
                         help="simulate this long first [s] (default 0: the state the run starts from)")
    picture.set_defaults(command=cmd_picture)


def cmd_picture(args) -> int:
    from vibro.core.simulation import Simulation
    from vibro.ui.render import View, save_png

    output_file(args.out, "--out", (".png",))
    size = parse_size(args.size, "--size")
    scene = load(args.scene, args.assignments)
    view = View(scene.model, *size, camera=args.camera, trough=scene.machine["trough"], source=str(scene.path))
    sim = Simulation(scene, frame_rate_hz=0)
    if args.at > 0:
        sim.run(args.at)
        mujoco.mj_forward(sim.model, sim.data)
    save_png(args.out, view.frame(sim.data), {"Software": version_line(), "Source": str(scene.path)}, "--out")
    view.close()
    print(f"{args.out}: {scene.path} at {sim.data.time:.4g} s, {size[0]}x{size[1]}")
    return 0
