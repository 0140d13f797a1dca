"""The bench's one entry point, from the repository's root:

    python -m bench --list [--json]        every case: name, kind, results, figures, description
    python -m bench run NAME [ARGS ...]    run one case (ARGS are its own: python -m bench run NAME --help)
"""

from __future__ import annotations

import json
import sys

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import: the pictures render offscreen without a display

from bench import suite  # noqa: E402

USAGE = __doc__.split("\n", 1)[1].rstrip()


def _list(as_json: bool) -> int:
    described = suite.describe()
    if as_json:
        print(json.dumps(described, indent=1))
        return 0
    rows = [(c["name"], c["kind"], ", ".join(c["results"] + c["pictures"]) or "-", ", ".join(c["figures"]) or "-",
             c["description"]) for c in described["cases"]]
    header = ("case", "kind", "writes", "figures that read it", "description")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(2)]
    print("  ".join(h.ljust(w) for h, w in zip(header[:2], widths)) + "  " + " | ".join(header[2:]))
    kind = None
    for row in rows:
        if row[1] != kind:
            kind = row[1]
            folder, text = suite.KINDS[kind]
            print(f"\n{kind} (bench/{folder}/): {text}")
        print("  ".join(v.ljust(w) for v, w in zip(row[:2], widths)) + "  " + " | ".join(row[2:]))
    print(f"\n{len(rows)} cases; records no case writes: {', '.join(described['records']) or 'none'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(USAGE)
        return 0 if argv else 2
    if argv[0] == "--list":
        extra = argv[1:]
        if extra not in ([], ["--json"]):
            print(f"python -m bench --list: unknown arguments {' '.join(extra)}\n{USAGE}", file=sys.stderr)
            return 2
        return _list(bool(extra))
    if argv[0] == "run":
        if len(argv) < 2 or argv[1].startswith("-"):
            print(f"python -m bench run: name a case (python -m bench --list)\n{USAGE}", file=sys.stderr)
            return 2
        try:
            suite.load_case(argv[1])
        except KeyError as err:
            print(f"python -m bench run: {err.args[0]}", file=sys.stderr)
            return 2
        return suite.run(argv[1], argv[2:])
    print(f"python -m bench: unknown command {argv[0]!r}\n{USAGE}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
