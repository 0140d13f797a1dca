"""``vibro info``: a scene's bodies, elastic elements, force models and their parameters."""

from __future__ import annotations

from vibro.core.scene import load
from vibro.ui.checks import output_file
from vibro.ui.commands.shared import scene_args, write_json


def add_parser(sub) -> None:
    info = sub.add_parser("info", help="bodies, elastic elements, force models and their parameters")
    scene_args(info)
    info.add_argument("--json", metavar="PATH", help="write the inventory as JSON")
    info.set_defaults(command=cmd_info)


def cmd_info(args) -> int:
    from vibro.ui.info import describe, format_text

    output_file(args.json, "--json")
    info = describe(load(args.scene, args.assignments))
    if args.json:
        write_json(args.json, info)
    print(format_text(info))
    return 0
