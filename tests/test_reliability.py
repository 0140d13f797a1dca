"""A user's mistakes end in exit code 2 with a message, never a traceback; nonsense runs are
refused; a long run's memory is bounded; Ctrl-C keeps what was simulated (issue: reliability)."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from vibro.analysis import sanity
from vibro.core.machine import exciter_axis
from vibro.analysis.summary import summarize
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.ui.cli import main

ROOT = Path(__file__).resolve().parents[1]
FEEDER = str(ROOT / "scenes" / "em_feeder_50hz.xml")
DEM = str(ROOT / "scenes" / "trough_dem.xml")


def cli(*argv: str) -> tuple[int, str]:
    """vibro's exit code and its stderr; a traceback fails the test."""
    err, out = io.StringIO(), io.StringIO()
    with redirect_stderr(err), redirect_stdout(out):
        try:
            code = main(list(argv))
        except SystemExit as exc:   # argparse: usage and exit code 2
            code = exc.code
    assert "Traceback" not in err.getvalue()
    return code, err.getvalue()


# --- each mistake of the list -----------------------------------------------------------
@pytest.mark.parametrize("flag", ["--json", "--csv"])
def test_output_that_is_a_directory_fails_before_the_run(tmp_path, flag):
    start = time.perf_counter()
    code, err = cli("run", FEEDER, flag, str(tmp_path))
    assert code == 2 and f"{flag} {tmp_path}: is a directory" in err
    assert time.perf_counter() - start < 5.0   # before simulating 2 s


def test_output_under_a_file_fails_before_the_run(tmp_path):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    code, err = cli("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--out", str(blocker / "a.csv"))
    assert code == 2 and "is not a directory" in err


def test_sweep_plot_name_is_checked_first(tmp_path):
    code, err = cli("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--plot", str(tmp_path / "a.txt"))
    assert code == 2 and "--plot" in err and ".png" in err


@pytest.mark.parametrize("argv, words", [
    (("run", FEEDER, "--duration", "0.00001"), "shorter than two time steps"),
    (("run", FEEDER, "--duration", "inf"), "not finite"),
    (("run", FEEDER, "--duration", "-1"), "must be > 0"),
    (("run", FEEDER, "--exaggerate", "-5"), "--exaggerate"),
    (("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--chunk", "-1"), "--chunk"),
    (("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--max-point-time", "0"), "--max-point-time"),
    (("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--workers", "0"), "--workers"),
    (("sweep", FEEDER, "--param", "magnet.frequency_hz=49:50:1", "--workers", "1.5"), "not a whole number"),
    (("sweep", FEEDER, "--param", "a=1:2"), "--param a=1:2: expected NAME=START:STOP:STEP"),
    (("frame", "--bar-length", "0.3", "--lever-arm", "0.1", "--bar-diameter", "0", "--lever-width", "0.02",
      "--lever-height", "0.04"), "--bar-diameter"),
    (("frame", "--bar-length", "0.3", "--lever-arm", "0.1", "--bar-diameter", "0.01", "--lever-width", "0.02",
      "--lever-height", "0.04", "--reduced-mass", "-20"), "--reduced-mass"),
    (("frame", "--bar-length", "0.3", "--lever-arm", "0.1", "--bar-diameter", "0.01", "--lever-width", "0.02",
      "--lever-height", "0.04", "--frames", "0"), "--frames"),
    (("run", DEM, "--set", "load.count=2.5"), "count=2.5 is not a whole number"),
    (("run", str(ROOT / "scenes"), "--duration", "0.1"), "is a directory, not a scene file"),
    (("run", FEEDER, "--set", "mjcf.body.trough.mass=-1"), "--set mjcf.body.trough.mass=-1"),
    (("run", FEEDER, "--set", "sim.timestep_s=0.01"), "the largest that works is 0.001 s"),
])
def test_mistake_is_exit_2_with_a_message(argv, words):
    code, err = cli(*argv)
    assert code == 2, err
    assert words in err


def test_malformed_xml_is_said_in_words(tmp_path):
    scene = tmp_path / "bad.xml"
    scene.write_text("<mujoco>\n<worldbody>\n<body name='a'>\n</worldbody>\n</mujoco>\n")
    code, err = cli("run", str(scene))
    assert code == 2 and "line 3: a closing tag does not match" in err


def test_plain_mjcf_says_nothing_is_measured(tmp_path):
    scene = tmp_path / "plain.xml"
    scene.write_text("<mujoco><worldbody><geom type='sphere' size='0.1'/></worldbody></mujoco>")
    code, err = cli("run", str(scene), "--duration", "0.01")
    assert code == 0 and "declares no force model" in err and "nothing is measured" in err


def test_nonsense_figures_are_named():
    scene = load(FEEDER)
    assert sanity.nonsense(scene, {"energy_balance_error": 1e-4, "gap_min_mm": 1.7}) is None
    assert "energy balance" in sanity.nonsense(scene, {"energy_balance_error": 3.19, "gap_min_mm": 1.7})
    # the shipped feeder's gap is 2 mm: -6.4e5 mm is through the stop
    assert "through its stop" in sanity.nonsense(scene, {"energy_balance_error": 1e-4, "gap_min_mm": -6.4e5})
    assert sanity.nonsense(scene, {"energy_balance_error": 1e-4, "gap_min_mm": -0.001}) is None


def test_every_shipped_scene_passes_its_own_timestep_check():
    for path in sorted((ROOT / "scenes").glob("*.xml")):
        scene = load(path)
        limit, why = sanity.largest_timestep(scene)
        assert scene.model.opt.timestep <= limit, f"{path.name}: {why}"


# --- memory bounded by the record's budget, not the duration -----------------------------------
def test_long_run_keeps_its_last_steps_and_the_same_figures():
    scene = load(FEEDER)
    full_sim = Simulation(scene)
    full = full_sim.run(3.0)
    short = Simulation(load(FEEDER))
    budget = 2.0e6   # about 0.8 s of this scene's steps
    tail = short.run(3.0, budget_bytes=budget)
    assert tail.meta["record_truncated"] and not full.meta["record_truncated"]
    assert tail.values.nbytes + tail.time.nbytes <= budget
    assert tail.total_steps == full.total_steps == len(full.time)
    assert tail.time[-1] == full.time[-1] and len(tail.time) % 200 == 0
    # the ring holds exactly the last steps of the run, in order
    assert (tail.values == full.values[-len(tail.time):]).all()
    a = summarize(scene, full.since(tail.time[0]), exciter_axis(scene, full_sim.model, full_sim.data))
    b = summarize(short.scene, tail, exciter_axis(short.scene, short.model, short.data))
    assert b["duration_s"] == pytest.approx(3.0) and b["record_from_s"] == pytest.approx(tail.time[0])
    assert b["gap_min_mm"] == pytest.approx(float(full["magnet.gap_m"].min()) * 1e3)   # the whole run's extreme
    for key in ("double_amplitude_mm", "trough_double_amplitude_mm", "current_rms_a", "dominant_frequency_hz",
                "energy_balance_error"):
        assert b[key] == pytest.approx(a[key], rel=1e-9), key


# --- Ctrl-C ---------------------------------------------------------------------------------------
def _interrupt(argv: list[str], after_s: float, tmp_path: Path) -> tuple[int, str, float]:
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    # Ctrl-C's default in the child, even where this test runs in the background (a shell's
    # background job inherits SIGINT ignored, and Python then installs no KeyboardInterrupt)
    proc = subprocess.Popen([sys.executable, "-m", "vibro.ui.cli", *argv], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(after_s)
    proc.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    out, err = proc.communicate(timeout=60)
    return proc.returncode, err, time.perf_counter() - sent


def test_ctrl_c_on_a_run_summarizes_within_5_s_and_exits_130(tmp_path):
    code, err, took = _interrupt(["run", FEEDER, "--duration", "300", "--json", "out.json"], 6.0, tmp_path)
    assert code == 130 and "Traceback" not in err and "interrupted" in err
    assert took < 5.0
    summary = json.loads((tmp_path / "out.json").read_text())
    assert summary["interrupted"] is True and 0 < summary["duration_s"] < 300


def test_ctrl_c_on_a_sweep_keeps_the_finished_points(tmp_path):
    code, err, _ = _interrupt(["sweep", FEEDER, "--param", "magnet.frequency_hz=40:60:0.25", "--direction", "up",
                               "--chunk", "0.5", "--max-point-time", "1.0", "--out", "afc.csv"], 10.0, tmp_path)
    assert code == 130 and "Traceback" not in err
    rows = (tmp_path / "afc.csv").read_text().splitlines()
    assert rows[0].startswith("direction,magnet.frequency_hz") and len(rows) >= 2, err


# --- checkpoints ---------------------------------------------------------------------------------
def _summary_without_clock(path: Path) -> dict:
    summary = json.loads(path.read_text())
    for key in ("wall_time_s", "versions", "stages_s"):
        summary.pop(key, None)
    return summary


@pytest.mark.parametrize("scene, duration, every", [(FEEDER, "1.0", "0.4"),
                                                    (str(ROOT / "scenes" / "inertial_conveyor.xml"), "1.0", "0.4"),
                                                    (DEM, "0.9", "0.4")])
def test_a_run_resumed_from_a_checkpoint_matches_the_uninterrupted_one(tmp_path, scene, duration, every):
    whole, resumed, saved = tmp_path / "whole.json", tmp_path / "resumed.json", tmp_path / "run.ckpt"
    assert cli("run", scene, "--duration", duration, "--json", str(whole), "--checkpoint", str(saved),
               "--checkpoint-every", every)[0] == 0
    assert saved.is_file()   # the last one, at 2 x every
    code, err = cli("run", "--resume", str(saved), "--json", str(resumed))
    assert code == 0, err
    again = _summary_without_clock(resumed)
    # it went on from the last checkpoint (2 x every, rounded up to whole 3D frames and check blocks)
    assert float(every) * 2 - 1e-9 <= again.pop("resumed_from_s") < float(duration)
    assert again == _summary_without_clock(whole)   # bit for bit


def test_resume_refuses_what_it_cannot_continue(tmp_path):
    junk = tmp_path / "junk.ckpt"
    junk.write_bytes(b"not a checkpoint")
    code, err = cli("run", "--resume", str(junk))
    assert code == 2 and "not a vibro checkpoint" in err
    code, err = cli("run", "--resume", str(tmp_path / "missing.ckpt"))
    assert code == 2 and "no such checkpoint" in err
    code, err = cli("run", FEEDER, "--resume", str(junk))
    assert code == 2 and "give no scene file" in err
    code, err = cli("run")
    assert code == 2 and "give a scene file" in err


def test_a_long_runs_particle_snapshots_keep_their_last_part(monkeypatch):
    from vibro.core.machine import bulk_load
    from vibro.plugins.load import bulk_load as module

    monkeypatch.setattr(module, "SNAPSHOT_BUDGET_BYTES", 1.0)   # the floor: 100 snapshots, 0.5 s at 200 Hz
    sim = Simulation(load(DEM))
    record = sim.run(1.0)
    bed = bulk_load(sim.scene)
    assert 100 - 100 // 8 <= len(bed.snap_time) <= 100
    assert len(bed.snap_x) == len(bed.snap_z) == len(bed.frames) == len(bed.snap_time)
    assert bed.snap_time[-1] > 0.99 and bed.snap_time[0] > 0.4   # the last ones
    summary = summarize(sim.scene, record, exciter_axis(sim.scene, sim.model, sim.data))
    assert summary["load"]["transport_velocity_median_mm_s"] is not None


def test_a_sweep_that_fails_at_a_point_keeps_the_points_before(tmp_path):
    out = tmp_path / "afc.csv"
    # a value refused by its declaration stops the sweep before any point (tests/test_study.py); a
    # point that diverges when it runs (spring1 at 6e9 N/m: omega dt past the integrator's limit)
    # stops it there, with its own error and exit code, the points before written
    code, err = cli("sweep", FEEDER, "--param", "mjcf.tendon.spring1.stiffness=280000:9e9:3e9", "--direction", "up",
                    "--chunk", "0.2", "--max-point-time", "0.4", "--out", str(out))
    assert code == 3 and "simulation diverged" in err and "stopped after 2 points" in err
    assert len(out.read_text().splitlines()) == 1 + 2
