"""Fuzzing the inputs: random --set names and values, random mutations of a shipped scene's XML,
random command lines. Every case ends in a scene, a VibroError (exit code 2 at the command
line) or argparse's usage exit; none in a traceback. Seeded, so a failure repeats."""

from __future__ import annotations

import io
import random
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

from vibro.core.scene import BUILTIN, declared, load, read_spec
from vibro.errors import VibroError
from vibro.ui.cli import main

ROOT = Path(__file__).resolve().parents[1]
FEEDER = ROOT / "scenes" / "em_feeder_50hz.xml"
VALUES = ["", " ", "nan", "inf", "-inf", "-1", "0", "1", "2.5", "1e308", "-1e-300", "abc", "1 2 3", "0x10", "1,2",
          "Newton", "halfwave", "sphere", "=", "..", "3=4", "1e", "\u00b5", "None", "True"]


def _names(path: Path) -> list[str]:
    """Every settable name of a scene, and some it does not have."""
    spec = read_spec(path)
    names = [f"{instance}.{p.name}" for instance, cls in declared(spec, path).items() for p in cls.PARAMS]
    names += [f"{instance}.{p.name}" for instance, table in BUILTIN.items() for p in table]
    names += ["mjcf.body.trough.mass", "mjcf.joint.nothing.stiffness", "mjcf.geom.trough_bottom.friction",
              "magnet.nothing", "nothing.gap_m", "magnet", ".gap_m", "magnet.", "mjcf.body", "mjcf.."]
    return names


def _ends_well(call) -> str:
    """'scene', 'error' or 'usage'; anything else raises (and fails the test)."""
    try:
        call()
        return "scene"
    except VibroError:
        return "error"


def test_random_set_assignments():
    rng = random.Random(1)
    names = _names(FEEDER)
    outcomes = {"scene": 0, "error": 0}
    for _ in range(1000):
        assignment = f"{rng.choice(names)}={rng.choice(VALUES + [repr(rng.uniform(-1e3, 1e3))])}"
        if rng.random() < 0.1:
            assignment = assignment.replace("=", rng.choice(["", "==", " = "]), 1)
        outcomes[_ends_well(lambda a=assignment: load(FEEDER, [a]))] += 1
    assert outcomes["scene"] > 50 and outcomes["error"] > 300, outcomes   # both paths were taken


def _mutate(text: str, rng: random.Random) -> str:
    kind = rng.randrange(6)
    i, j = sorted(rng.randrange(len(text)) for _ in range(2))
    if kind == 0:   # cut a piece
        return text[:i] + text[j:j + 1 + rng.randrange(40)]
    if kind == 1:   # truncate
        return text[:i]
    if kind == 2:   # a character of XML's own in a random place
        return text[:i] + rng.choice("<>&\"'=/") + text[i:]
    if kind == 3:   # a number replaced by something else
        digits = [k for k, c in enumerate(text) if c.isdigit()]
        k = rng.choice(digits)
        return text[:k] + rng.choice(["-", "nan", "1e9", "x", "", "0"]) + text[k + 1:]
    if kind == 4:   # an attribute's value replaced
        quotes = [k for k, c in enumerate(text) if c == '"']
        k = rng.choice(quotes[::2])
        end = text.find('"', k + 1)
        return text[:k + 1] + rng.choice(VALUES) + text[end:]
    return text[:i] + text[j:] + text[i:j]   # swap two parts


def test_random_mutations_of_a_scene(tmp_path):
    rng = random.Random(2)
    text = FEEDER.read_text()
    outcomes = {"scene": 0, "error": 0}
    (tmp_path / "mjcf").symlink_to(ROOT / "mjcf")   # the scene's includes, ../mjcf/*.xml
    (tmp_path / "scenes").mkdir()
    for _ in range(800):
        scene = tmp_path / "scenes" / "scene.xml"
        scene.write_text(_mutate(text, rng))
        outcomes[_ends_well(lambda path=scene: load(path))] += 1
    assert outcomes["scene"] > 20 and outcomes["error"] > 300, outcomes


def _command_line(rng: random.Random, tmp_path: Path) -> list[str]:
    scenes = [str(FEEDER), str(tmp_path / "missing.xml"), str(tmp_path), str(ROOT / "README.md")]
    values = VALUES + ["0.001", "5", "-5", "magnet.frequency_hz=49:50:1", "magnet.frequency_hz=50:49:1", "a=1:2",
                       str(tmp_path), str(tmp_path / "out.json"), str(tmp_path / "x" / "y.csv")]
    options = {"run": ["--json", "--csv", "--save", "--exaggerate", "--set", "--measure", "--duration"],
               "modes": ["--json", "--set"], "info": ["--json", "--set"],
               "sweep": ["--param", "--direction", "--out", "--plot", "--json", "--chunk", "--max-point-time",
                         "--workers", "--quantity"],
               "frame": ["--bar-length", "--lever-arm", "--bar-diameter", "--lever-width", "--lever-height",
                         "--frames", "--reduced-mass", "--frequency", "--json"],
               "validate": ["--case", "--json"]}
    command = rng.choice(list(options) + ["bogus"])
    argv = [command]
    if command in ("run", "modes", "info", "sweep"):
        argv.append(rng.choice(scenes))
    for _ in range(rng.randrange(5)):
        argv += [rng.choice(options.get(command, ["--x"])), rng.choice(values)]
    if command == "run":    # a scene that loads simulates only a few steps
        argv += ["--duration", "0.001"]
        argv = [a for a in argv if a not in ("--save", "--measure")] if rng.random() < 0.9 else argv
    if command == "sweep":  # never a real sweep: its parameter is always out of range
        argv += ["--param", "magnet.frequency_hz=50:49:1"]
    if command == "validate":
        argv += ["--case", "no_such_case"]
    return argv


def test_random_command_lines(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)   # a random value may name an output file: it lands here
    rng = random.Random(3)
    codes: dict[int, int] = {}
    for _ in range(600):
        argv = _command_line(rng, tmp_path)
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            try:
                code = main(argv)
            except SystemExit as exc:   # argparse's usage message
                code = exc.code
        assert code in (0, 2, 3), (argv, code, err.getvalue()[-500:])
        assert "Traceback" not in err.getvalue(), argv
        codes[code] = codes.get(code, 0) + 1
    assert codes.get(2, 0) > 300, codes


# pieces of study files: each line is drawn from its list, the first a good one (None: left out)
STUDY_LINES = {
    "scene": [f'"{FEEDER}"', '"nowhere.xml"', "3", '""', f'"{ROOT / "README.md"}"', f'"{ROOT}"', None],
    "duration_s": ["0.02", "0.05", "-1", "0", '"abc"', "true", "nan", "inf", None],
    "set": ["[]", '["magnet.voltage_v=200"]', '["magnet.voltge_v=200"]', '["x"]', '"magnet.voltage_v=200"', "[1]",
            '["magnet.gap_m=-1"]', '["=3"]', None],
    "seeds": ["0", "2", "-1", "true", "1.5", '"3"', None, None],
    "seed_param": ['"magnet.phase_deg"', '"nothing"', "4", '"load.seed"', None, None],
    "collect": ['["double_amplitude_mm"]', '["throw_number", "current_rms_a"]', '["nope"]', '["load.throw_number"]',
                '"double_amplitude_mm"', "[1]", "[]", '["impacts", "impacts"]', '[""]', '["steady_state", "impacts"]',
                None],
    "save_summary": ["true", "false", '"yes"', "1", None, None],
    "colour": [None, "1", None, None, None, None],
    "grid": [None, "3", None, None, None, None, None],
}
GRID_ENTRIES = ['"magnet.voltage_v" = [150.0, 200.0]', '"magnet.frequency_hz" = [50.0]', '"magnet.voltage_v" = "150:200:50"',
                '"magnet.frequency_hz" = [50.0, 1000.0]',   # good, but at 1000 Hz the time step is refused when it runs
                '"magnet.voltage_v" = "200:100:10"',
                '"magnet.voltage_v" = []', '"magnet.voltage_v" = ["a"]', '"magnet.voltage_v" = [nan]',
                '"magnet.voltage_v" = "x"', '"magnet.voltage_v" = 5', '"magnet.voltage_v" = [true]',
                '"magnet.voltge_v" = [1.0]', '"magnet.gap_m" = [0.002, -1.0]', '"voltage" = [1.0]',
                '"magnet.frequency_hz" = [49.0, 1e9]', '"mjcf.body.trough.mass" = [3.0]',
                '"mjcf.joint.nothing.stiffness" = [1.0]', '"magnet.supply" = [1.0]']
POINT_ENTRIES = ['"magnet.voltage_v" = 180', '"magnet.voltage_v" = "x"', '"magnet.voltage_v" = -5', '"nothing.a" = 1',
                 '"magnet.frequency_hz" = 51.0', '"magnet.frequency_hz" = [1]']
#: collected keys whose value is never empty on the feeder: a study that ends well has them in every row
ALWAYS_THERE = {"double_amplitude_mm", "throw_number", "current_rms_a", "impacts", "steady_state"}


def _study_text(rng: random.Random) -> str:
    """A random study file; one in two mostly good (each piece the good one nine times in ten)."""
    good = rng.random() < 0.5

    def pick(values: list, good_ones: int = 1):
        return rng.choice(values[:good_ones]) if good and rng.random() < 0.9 else rng.choice(values)

    lines = [f"{key} = {value}" for key, values in STUDY_LINES.items() if (value := pick(values)) is not None]
    if rng.random() < 0.7:
        lines.append("[grid]")
        lines += [pick(GRID_ENTRIES, 4 if rng.random() < 0.5 else 1) for _ in range(rng.randrange(1 if good else 0, 3))]
    for _ in range(rng.choice([0, 0, 1, 2])):
        lines.append("[[points]]")
        lines += [pick(POINT_ENTRIES) for _ in range(rng.randrange(1 if good else 0, 3))]
    text = "\n".join(lines) + "\n"
    if rng.random() < 0.1:   # malformed TOML: a piece cut, a bracket or a quote in a random place
        i = rng.randrange(len(text))
        text = text[:i] + rng.choice(["[", "]", '"', "=", "", "\n[grid]\n"]) + text[i + rng.randrange(4):]
    return text


def test_random_study_files(tmp_path):
    """No traceback; refused (2) means nothing ran; 0 means every run is in results.csv, once, with
    every collected key; 3 means the failed runs are in its error column."""
    from vibro.experiments.study import spec

    rng = random.Random(4)
    codes: dict[int, int] = {}
    for case in range(150):
        path = tmp_path / f"study{case}.toml"
        path.write_text(_study_text(rng))
        out = tmp_path / f"out{case}"
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            code = main(["study", str(path), "--out", str(out), "--workers", "1"])
        said = f"{path.read_text()}\n{err.getvalue()[-800:]}"
        assert code in (0, 2, 3), said
        assert "Traceback" not in err.getvalue(), said
        codes[code] = codes.get(code, 0) + 1
        if code == 2:
            assert not out.exists() and err.getvalue().startswith("vibro: "), said   # refused before any run
            continue
        study = spec.read(path)
        lines = (out / "results.csv").read_text().splitlines()
        header = lines[0].split(",")
        assert len(set(header)) == len(header), said
        import csv

        table = list(csv.DictReader(lines))
        assert len(table) == len(study.tasks()) == len({r["key"] for r in table}), said
        if code == 0:
            assert not any(r["error"] for r in table), said
            assert all(r[key] != "" for r in table for key in set(study.collect) & ALWAYS_THERE), said
        else:
            assert any(r["error"] for r in table) and "failed" in err.getvalue(), said
    assert codes.get(2, 0) > 60 and codes.get(0, 0) >= 3 and codes.get(3, 0) >= 1, codes   # every path was taken
