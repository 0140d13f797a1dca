"""``vibro validate``: the validation cases, vibro beside analytic and seed references."""

from __future__ import annotations

from vibro.errors import VibroError
from vibro.ui.checks import output_file
from vibro.ui.commands.shared import versions, write_json


def add_parser(sub) -> None:
    validate = sub.add_parser("validate", help="run the validation cases: vibro beside analytic and seed references")
    validate.add_argument("--case", action="append",
                          help="only this case (repeatable); default: all but the slow ones (table2_sync_torque)")
    validate.add_argument("--json", metavar="PATH", help="write the rows as JSON")
    validate.set_defaults(command=cmd_validate)


def cmd_validate(args) -> int:
    from vibro.validation import CASES, SLOW_CASES, markdown

    output_file(args.json, "--json")
    known = {**CASES, **SLOW_CASES}
    names = args.case or list(CASES)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise VibroError(f"--case {unknown[0]}: no such case; cases: {', '.join(known)}")
    rows = [r for name in names for r in known[name]()]
    if args.json:
        write_json(args.json, {"rows": rows, "versions": versions()})
    print(markdown(rows))
    failed = [r for r in rows if not r["ok"]]
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0
