"""The ``vibro`` commands, one module each: its argparse sub-parser (``add_parser``) beside
its ``cmd_...`` function. ``vibro.ui.cli`` lists them and turns their errors into exit codes."""

from vibro.ui.headless import prefer_egl

prefer_egl()   # before MuJoCo's import: pictures and videos render headless
