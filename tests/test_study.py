"""vibro study on Dask: a real scheduler and two workers as separate processes, a study killed
with SIGKILL and resumed, a study stopped by Ctrl-C, a failing point, bad study files refused
before any run, the shipped studies; vibro sweep on the same cluster and its --param checked."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from vibro.ui.cli import main

ROOT = Path(__file__).resolve().parents[1]
FEEDER = ROOT / "scenes" / "em_feeder_50hz.xml"


def study_file(folder: Path, grid: str, duration: float = 0.3, extra: str = "") -> Path:
    path = folder / "study.toml"
    path.write_text(f'scene = "{FEEDER}"\nduration_s = {duration}\n'
                    'collect = ["double_amplitude_mm", "throw_number", "steady_state"]\n'
                    f"{extra}\n[grid]\n{grid}\n")
    return path


def rows(folder: Path) -> list[dict]:
    with open(folder / "results.csv") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """`dask scheduler` and two `dask worker`s (w1, w2), each a process of its own."""
    folder = tmp_path_factory.mktemp("dask")
    scheduler_file = folder / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    worker = [sys.executable, "-m", "distributed.cli.dask_worker"]
    procs = [subprocess.Popen(dask + ["--scheduler-file", str(scheduler_file), "--port", "0", "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    for _ in range(100):
        if scheduler_file.exists() and scheduler_file.stat().st_size:
            break
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    for name in ("w1", "w2"):
        procs.append(subprocess.Popen(worker + [address, "--nthreads", "1", "--name", name, "--no-dashboard",
                                                "--nworkers", "1"], stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
    from distributed import Client

    with Client(address, timeout=30) as client:
        client.wait_for_workers(2, timeout=60)
    yield address
    for proc in procs[::-1]:
        proc.terminate()
    for proc in procs:
        proc.wait(timeout=30)


def test_a_six_point_study_on_a_scheduler_and_two_workers(cluster, tmp_path, capsys):
    study = study_file(tmp_path, '"magnet.voltage_v" = [150.0, 200.0, 230.0]\n"magnet.frequency_hz" = [49.0, 50.0]',
                       duration=1.0)
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--cluster", cluster]) == 0
    table = rows(out)
    assert len(table) == 6 and len({r["key"] for r in table}) == 6
    assert {r["worker"] for r in table} == {"w1", "w2"}           # both workers ran points
    assert all(r["host"] for r in table) and all(not r["error"] for r in table)
    # the same point run by hand gives the same number (runs are deterministic)
    from vibro.experiments.run import simulate
    from vibro.core.scene import load

    by_hand, _ = simulate(load(FEEDER, ["magnet.voltage_v=200.0", "magnet.frequency_hz=50.0"]), 1.0)
    row = next(r for r in table if float(r["magnet.voltage_v"]) == 200.0 and float(r["magnet.frequency_hz"]) == 50.0)
    assert float(row["double_amplitude_mm"]) == by_hand["double_amplitude_mm"]
    header = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert header.count("steady_state") == 1 and len(set(header)) == len(header)   # collected, and its own: once
    assert (out / "results.parquet").stat().st_size > 0
    assert (out / "plots" / "double_amplitude_mm.png").exists()
    import pyarrow.parquet as pq

    assert pq.read_table(out / "results.parquet").num_rows == 6


def test_sweep_runs_its_curves_on_the_cluster(cluster, tmp_path):
    out = tmp_path / "afc.csv"
    assert main(["sweep", str(FEEDER), "--param", "magnet.frequency_hz=49:50:1", "--out", str(out),
                 "--cluster", cluster, "--max-point-time", "1"]) == 0
    lines = out.read_text().splitlines()
    assert len(lines) == 1 + 4 and {line.split(",")[0] for line in lines[1:]} == {"up", "down"}


def test_killed_and_resumed_study_has_every_point_once_with_the_same_numbers(tmp_path):
    grid = '"magnet.voltage_v" = [150.0, 170.0, 190.0, 210.0, 230.0]\n"magnet.frequency_hz" = [49.0, 51.0]'
    study = study_file(tmp_path, grid, duration=0.5)
    killed = tmp_path / "killed"
    command = [sys.executable, "-m", "vibro.ui.cli", "study", str(study), "--out", str(killed), "--workers", "1"]
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = killed / "journal.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not journal.exists() or len(journal.read_text().splitlines()) < 3):
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = len(journal.read_text().splitlines())
    assert 3 <= done_before < 10
    assert main(["study", str(study), "--out", str(killed), "--resume", "--workers", "1"]) == 0
    whole = tmp_path / "whole"
    assert main(["study", str(study), "--out", str(whole), "--workers", "1"]) == 0
    resumed, uninterrupted = rows(killed), rows(whole)
    assert len(resumed) == 10 and len({r["key"] for r in resumed}) == 10
    assert len(journal.read_text().splitlines()) == 10                  # each point committed once
    numbers = ("double_amplitude_mm", "throw_number")
    assert [(r["key"], *[r[n] for n in numbers]) for r in resumed] == \
        [(r["key"], *[r[n] for n in numbers]) for r in uninterrupted]


def test_a_failing_point_is_recorded_the_others_run_and_the_study_exits_non_zero(tmp_path, capsys):
    # 1000 Hz is a valid frequency, but the scene's time step is too large for it: refused when it runs
    study = study_file(tmp_path, '"magnet.frequency_hz" = [50.0, 1000.0, 49.0]')
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 3
    table = rows(out)
    assert [bool(r["error"]) for r in table] == [False, True, False]
    assert "time step" in table[1]["error"] and table[1]["double_amplitude_mm"] == ""
    assert float(table[2]["double_amplitude_mm"]) > 0
    captured = capsys.readouterr()
    assert "1 failed" in captured.out
    assert "1 of 3 runs" in captured.err and "magnet.frequency_hz=1000.0" in captured.err


def test_seeds_repeat_each_point_and_are_summarized(tmp_path):
    bed = ROOT / "scenes" / "trough_dem.xml"
    study = tmp_path / "study.toml"
    study.write_text(f'scene = "{bed}"\nduration_s = 0.2\nseeds = 2\nset = ["load.count=200"]\n'
                     'collect = ["load.transport_velocity_mm_s"]\n[grid]\n"drive.amplitude_m" = [0.0004]\n')
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 0
    table = rows(out)
    assert [r["seed"] for r in table] == ["1", "2"] and not any(r["error"] for r in table)
    values = [float(r["load.transport_velocity_mm_s"]) for r in table]
    assert values[0] != values[1]                                   # two pours, two beds
    with open(out / "summary.csv") as handle:
        summary = list(csv.DictReader(handle))
    assert len(summary) == 1 and summary[0]["load.transport_velocity_mm_s_count"] == "2"
    assert float(summary[0]["load.transport_velocity_mm_s_mean"]) == pytest.approx(sum(values) / 2)
    assert float(summary[0]["load.transport_velocity_mm_s_std"]) == pytest.approx(abs(values[0] - values[1]) / 2 ** 0.5)


@pytest.mark.parametrize("text, message", [
    ('scene = "nowhere.xml"\n[grid]\n"a.b" = [1]', "no such file"),
    (f'scene = "{FEEDER}"\ncolour = 1\n[grid]\n"a.b" = [1]', "unknown key(s) colour"),
    (f'scene = "{FEEDER}"\n[grid]\n"magnet.voltage_v" = "200:100:10"', "needs START <= STOP"),
    (f'scene = "{FEEDER}"\n', "nothing to run"),
    (f'scene = "{FEEDER}"\n[grid\n', "not valid TOML"),
])
def test_bad_study_files(tmp_path, capsys, text, message):
    path = tmp_path / "study.toml"
    path.write_text(text)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err


def test_an_existing_study_folder_needs_resume(tmp_path, capsys):
    study = study_file(tmp_path, '"magnet.voltage_v" = [200.0]')
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 0
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["study", str(study), "--out", str(out), "--workers", "1", "--resume"]) == 0   # nothing left
    assert len(rows(out)) == 1


def test_a_row_cut_short_by_a_kill_is_dropped_and_run_again(tmp_path):
    study = study_file(tmp_path, '"magnet.voltage_v" = [180.0, 200.0]')
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 0
    journal = out / "journal.jsonl"
    first, second = journal.read_text().splitlines()
    journal.write_text(first + "\n" + second[: len(second) // 2])      # the kill came while writing
    assert main(["study", str(study), "--out", str(out), "--workers", "1", "--resume"]) == 0
    lines = journal.read_text().splitlines()
    assert len(lines) == 2 and all(json.loads(line)["key"] for line in lines)
    assert len(rows(out)) == 2


BED = ROOT / "scenes" / "trough_dem.xml"


@pytest.mark.parametrize("body, said", [
    ('[grid]\n"magnet.voltge_v" = [150.0, 200.0]', ["[grid] magnet.voltge_v=150.0", "no parameter 'voltge_v'",
                                                    "known: supply, voltage_v"]),
    ('[grid]\n"magnet.voltage_v" = [150.0, -200.0]', ["[grid] magnet.voltage_v=-200.0", "must be >= 0"]),
    ('[grid]\n"magnett.voltage_v" = [150.0]', ["magnett.voltage_v=150.0", "it has: exposure, machine, magnet"]),
    ('[[points]]\n"magnet.voltage_v" = 200\n[[points]]\n"magnet.gap_m" = -1', ["[[points]] 2: magnet.gap_m=-1.0",
                                                                            "must be > 0"]),
    ('set = ["magnet.supply=triangle"]\n[grid]\n"magnet.voltage_v" = [150.0]', ["set magnet.supply=triangle",
                                                                               "not one of ac, halfwave"]),
    ('seeds = 2\n[grid]\n"magnet.voltage_v" = [150.0]', ["seeds = 2 (seed_param): load.seed=1", "no 'load'"]),
    ('collect = ["throw_numbr", "current_rms_a"]\n[grid]\n"magnet.voltage_v" = [150.0]',
     ["collect", "no 'throw_numbr' (did you mean throw_number?)", "its keys: ", "double_amplitude_mm"]),
    ('collect = ["load.throw_number"]\n[grid]\n"magnet.voltage_v" = [150.0]',
     ["no 'load.throw_number' (did you mean throw_number?)"]),
    ('collect = ["impacts", "impacts"]\n[grid]\n"magnet.voltage_v" = [150.0]', ["impacts given twice"]),
    ('[grid]\n"voltage_v" = [150.0]', ["grid: 'voltage_v' is not a parameter name"]),
    ('save_rrd = "yes"\n[grid]\n"magnet.voltage_v" = [150.0]', ["save_rrd = 'yes': expected true or false"]),
])
def test_a_bad_study_is_refused_before_any_run(tmp_path, capsys, body, said):
    path = tmp_path / "study.toml"
    path.write_text(f'scene = "{FEEDER}"\nduration_s = 0.3\n{body}\n')
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"vibro: {path}: ") and len(err.splitlines()) == 1, err
    for words in said:
        assert words in err, (words, err)
    assert not out.exists()                                           # nothing ran, nothing was written


def test_a_collected_key_of_the_bed_is_checked_against_the_bed_scene(tmp_path, capsys):
    path = tmp_path / "study.toml"
    path.write_text(f'scene = "{BED}"\nduration_s = 0.2\nset = ["load.count=100"]\n'
                    'collect = ["load.transport_velocity_mm_s", "throw_number"]\n[grid]\n"drive.amplitude_m" = [0.0003]\n')
    assert main(["study", str(path), "--out", str(tmp_path / "out"), "--workers", "1"]) == 2
    assert "no 'throw_number' (did you mean load.throw_number?)" in capsys.readouterr().err


@pytest.mark.parametrize("study_path", sorted((ROOT / "studies").glob("*.toml")), ids=lambda p: p.name)
def test_the_shipped_studies_collect_keys_their_scene_gives(study_path):
    from vibro.experiments.study import runner, spec, task

    study = spec.read(study_path)
    runner.check_study(study)
    summary = task._short_summary(study)
    from vibro.analysis.summary import value_at

    empty = [key for key in study.collect if value_at(summary, key) is None]
    assert not empty, f"{study_path.name} collects {empty}, empty on {study.scene.name}"
    if "double_amplitude_mm" not in summary:   # no exciter gap (a kinematic trough): steady_state is always false
        assert "steady_state" not in study.collect


def test_ctrl_c_stops_a_study_in_one_line_and_keeps_the_finished_runs(tmp_path):
    grid = '"magnet.voltage_v" = [150.0, 160.0, 170.0, 180.0, 190.0, 200.0, 210.0, 220.0]\n' \
           '"magnet.frequency_hz" = [49.0, 51.0]'
    study = study_file(tmp_path, grid, duration=2.0)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "vibro.ui.cli", "study", str(study), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    journal = out / "journal.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not journal.exists() or not journal.read_text()):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)                                # Ctrl-C reaches the whole process group
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "Error" not in stderr, stderr
    last = stderr.strip().splitlines()[-1]
    assert last.startswith("vibro: study interrupted: ") and "--resume" in last and "results.csv" in last
    done = len(journal.read_text().splitlines())
    assert 1 <= done < 16 and f"{done} of 16 runs done" in last
    assert len(rows(out)) == done and not any(r["error"] for r in rows(out))   # no run cut short kept as a result


@pytest.mark.parametrize("param, said", [
    ("magnet.frequncy_hz=49:50:1", "has no parameter 'frequncy_hz'; known: supply, voltage_v, frequency_hz"),
    ("magnet.frequency_hz=-1:50:1", "frequency_hz=-1 must be > 0"),
    ("mjcf.joint.nothing.stiffness=1:2:1", "no <joint name=\"nothing\">"),
    ("sim.timestep_s=1e-4:2e-4:1e-4", "sim.* is set once per run"),
])
def test_a_bad_sweep_parameter_is_one_line_before_any_run(tmp_path, capsys, param, said):
    out = tmp_path / "afc.csv"
    assert main(["sweep", str(FEEDER), "--param", param, "--out", str(out), "--workers", "2"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and said in err and f"--param {param.split('=')[0]}" in err, err
    assert not out.exists()


def test_a_ctrl_c_that_python_drops_is_still_noted():
    # Python drops an exception raised inside a gc callback ("Exception ignored in ..."), and
    # distributed has one: a Ctrl-C landing there must still stop the study (the event the
    # runner asks after each finished run), where before the study ran on to its end, and its
    # dropped KeyboardInterrupt is not reported as an error (no traceback on the terminal).
    import gc

    from vibro.experiments.study.engine import _ctrl_c_noted

    def callback(phase, info):
        if phase == "start":
            signal.raise_signal(signal.SIGINT)   # its handler runs here, in the callback
            sum(range(100))

    escaped, reported = False, []
    before = sys.unraisablehook
    sys.unraisablehook = reported.append   # what Python would print
    with _ctrl_c_noted() as pressed:
        gc.callbacks.append(callback)
        try:
            gc.collect()
        except KeyboardInterrupt:
            escaped = True
        finally:
            gc.callbacks.remove(callback)
    sys.unraisablehook = before
    assert pressed.is_set() and not escaped and not reported
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler   # Python's own handler back
