"""Checkpoints that cannot lie: a damaged, cut or foreign checkpoint is refused (exit code 2,
the file and what is wrong named, nothing run); a scene changed since the checkpoint is refused
with each difference listed, or continued with its values now under --resume-with-changes;
outputs are checked before the run; a checkpoint interval longer than the run is said."""

from __future__ import annotations

import io
import json
import pickle
import random
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import mujoco
import pytest

from vibro.core import checkpoint
from vibro.ui.cli import main

ROOT = Path(__file__).resolve().parents[1]


def cli(*argv) -> tuple[int, str, str]:
    """vibro's exit code, stdout and stderr; a traceback fails the test."""
    err, out = io.StringIO(), io.StringIO()
    with redirect_stderr(err), redirect_stdout(out):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:   # argparse: usage and exit code 2
            code = exc.code
    assert "Traceback" not in err.getvalue()
    return code, out.getvalue(), err.getvalue()


def scene_copy(folder: Path, name: str = "em_feeder_50hz.xml", as_name: str = "feeder.xml", edit=None) -> Path:
    """A shipped scene written into ``folder`` as one file (its includes taken in), edited by
    ``edit(spec)`` if given: the file a user edits."""
    spec = mujoco.MjSpec.from_file(str(ROOT / "scenes" / name))
    if edit is not None:
        edit(spec)
    path = folder / as_name
    path.write_text(spec.to_xml())
    return path


def checkpointed(folder: Path, name: str = "em_feeder_50hz.xml", duration: str = "0.4",
                 every: str = "0.2") -> tuple[Path, Path]:
    """A scene copy in ``folder`` run with a checkpoint: (scene, checkpoint)."""
    scene, saved = scene_copy(folder, name), folder / "run.ckpt"
    code, _, err = cli("run", scene, "--duration", duration, "--checkpoint", saved, "--checkpoint-every", every)
    assert code == 0 and saved.is_file(), err
    return scene, saved


def _numeric(name: str, value: float):
    def edit(spec):
        spec.numeric(name).data = [value]
    return edit


@pytest.fixture(scope="module")
def intact(tmp_path_factory) -> bytes:
    return checkpointed(tmp_path_factory.mktemp("intact"))[1].read_bytes()


def _flipped(data: bytes, offsets) -> bytes:
    damaged = bytearray(data)
    for offset in offsets:
        damaged[offset] ^= 0x01
    return bytes(damaged)


H = checkpoint.HEADER_BYTES
DAMAGE = {   # name -> (damage of the intact bytes, what the message says)
    "a flipped byte in the magic": (lambda d: _flipped(d, [3]), "not a vibro checkpoint"),
    "a flipped byte in the header's length": (lambda d: _flipped(d, [d.index(b'"bytes": ') + 10]), "it holds"),
    "a flipped byte in the checksum": (lambda d: _flipped(d, [d.index(b'"sha256": ') + 20]), "checksum"),
    "a flipped byte in the header's padding": (lambda d: _flipped(d, [H - 2]), "header cannot be read"),
    "a flipped byte just after the header": (lambda d: _flipped(d, [H]), "checksum"),
    "a flipped byte in the middle": (lambda d: _flipped(d, [len(d) // 2]), "checksum"),
    "a flipped last byte": (lambda d: _flipped(d, [len(d) - 1]), "checksum"),
    "200 flipped bytes": (lambda d: _flipped(d, random.Random(7).sample(range(H, len(d)), 200)), "checksum"),
    "cut in half": (lambda d: d[: len(d) // 2], "cut short"),
    "its last byte cut": (lambda d: d[:-1], "cut short"),
    "cut within the header": (lambda d: d[:100], "cut short within its header"),
    "a byte appended": (lambda d: d + b"\0", "damaged"),
    "empty": (lambda d: b"", "is empty"),
    "random bytes": (lambda d: random.Random(3).randbytes(4096), "not a vibro checkpoint"),
    "text": (lambda d: b"not a checkpoint\n", "not a vibro checkpoint"),
    "the earlier format (a bare pickle)": (lambda d: pickle.dumps({"format": 1, "state": [0.0]}, protocol=5),
                                           "earlier vibro (format 1, without a checksum)"),
}


@pytest.mark.parametrize("damage", list(DAMAGE))
def test_a_damaged_checkpoint_is_refused_before_anything_runs(tmp_path, intact, damage):
    make, says = DAMAGE[damage]
    bad = tmp_path / "bad.ckpt"
    bad.write_bytes(make(intact))
    start = time.perf_counter()
    code, out, err = cli("run", "--resume", bad)
    assert code == 2 and f"--resume {bad}: " in err and says in err, err
    assert out == ""                               # no summary: nothing ran
    assert time.perf_counter() - start < 2.0       # refused, not simulated


def test_an_intact_checkpoint_has_its_checksum_and_length_in_the_header(intact):
    header = json.loads(intact[len(checkpoint.MAGIC):H])
    assert intact.startswith(checkpoint.MAGIC) and header["format"] == checkpoint.FORMAT
    assert header["bytes"] == len(intact) - H and len(header["sha256"]) == 64


def test_a_directory_is_not_a_checkpoint(tmp_path):
    code, _, err = cli("run", "--resume", tmp_path)
    assert code == 2 and "is a directory" in err


def test_another_scenes_checkpoint_is_refused_with_or_without_the_flag(tmp_path):
    scene, saved = checkpointed(tmp_path)
    scene_copy(tmp_path, "inertial_conveyor.xml", scene.name)   # the file now holds another machine
    for flags in ([], ["--resume-with-changes"]):
        code, out, err = cli("run", "--resume", saved, *flags)
        assert code == 2 and f"--resume {saved}: " in err and "changed since" in err and out == "", err
    code, _, err = cli("run", scene, "--resume", saved)       # a scene beside --resume
    assert code == 2 and "give no scene file" in err


def test_a_parameter_edited_in_the_scene_is_refused_with_both_values(tmp_path):
    scene, saved = checkpointed(tmp_path)
    scene_copy(tmp_path, as_name=scene.name, edit=_numeric("vibro.magnet.voltage_v", 200.0))
    code, out, err = cli("run", "--resume", saved)
    assert code == 2 and out == ""
    assert "magnet.voltage_v: 230 in the checkpoint, 200 now" in err and "--resume-with-changes" in err


def test_a_friction_edited_in_the_mjcf_is_refused_naming_the_geom(tmp_path):
    scene, saved = checkpointed(tmp_path)
    first = mujoco.MjSpec.from_file(str(scene)).geoms[0]
    name, was = first.name, " ".join(f"{v:.10g}" for v in first.friction)

    def edit(spec):
        spec.geom(name).friction = [0.2, 0.005, 0.0001]
    scene_copy(tmp_path, as_name=scene.name, edit=edit)
    code, _, err = cli("run", "--resume", saved)
    assert code == 2 and f"model geom_friction['{name}']: {was} in the checkpoint, 0.2 0.005 0.0001 now" in err


def test_the_loads_friction_edited_in_the_scene_is_refused(tmp_path):
    scene, saved = checkpointed(tmp_path, "em_feeder_50hz_loaded.xml", duration="0.3", every="0.1")
    scene_copy(tmp_path, "em_feeder_50hz_loaded.xml", scene.name, edit=_numeric("vibro.load.friction", 0.3))
    code, out, err = cli("run", "--resume", saved)
    assert code == 2 and "load.friction: 0.5 in the checkpoint, 0.3 now" in err and out == ""


def test_a_set_value_at_resume_is_a_change_refused_then_continued_with_the_flag(tmp_path):
    scene, saved = checkpointed(tmp_path)
    same, changed = tmp_path / "same.json", tmp_path / "changed.json"
    code, _, err = cli("run", "--resume", saved, "--set", "magnet.voltage_v=150")
    assert code == 2 and "magnet.voltage_v: 230 in the checkpoint, 150 now" in err
    code, _, err = cli("run", "--resume", saved, "--json", same)
    assert code == 0 and "continuing" not in err, err
    code, _, err = cli("run", "--resume", saved, "--set", "magnet.voltage_v=150", "--resume-with-changes",
                       "--json", changed)
    assert code == 0, err
    assert "continuing with the values now (--resume-with-changes)" in err
    assert "magnet.voltage_v: 230 in the checkpoint, 150 now" in err
    same, changed = json.loads(same.read_text()), json.loads(changed.read_text())
    assert "resumed_with_changes" not in same
    assert changed["resumed_with_changes"] == [{"name": "magnet.voltage_v", "checkpoint": "230", "now": "150"}]
    assert changed["resumed_from_s"] == same["resumed_from_s"] == pytest.approx(0.2)
    assert changed["current_rms_a"] < 0.9 * same["current_rms_a"]   # the second part ran at the lower voltage


def test_resume_with_changes_needs_resume(tmp_path):
    code, out, err = cli("run", scene_copy(tmp_path), "--resume-with-changes")
    assert code == 2 and "--resume-with-changes: give --resume PATH too" in err and out == ""


# --- outputs checked first ----------------------------------------------------------------------
@pytest.mark.parametrize("name, says", [("run.txt", "expected a .rrd file name"),
                                        ("blocker/run.rrd", "is not a directory")])
def test_a_recording_that_cannot_be_written_is_refused_before_the_run(tmp_path, name, says):
    (tmp_path / "blocker").write_text("a file, not a folder")
    code, out, err = cli("run", scene_copy(tmp_path), "--save", tmp_path / name)
    assert code == 2 and f"--save {tmp_path / name}: " in err and says in err and out == ""


def test_a_recording_and_a_checkpoint_go_into_folders_made_for_them(tmp_path):
    rrd, saved = tmp_path / "new" / "deeper" / "run.rrd", tmp_path / "other" / "run.ckpt"
    code, _, err = cli("run", scene_copy(tmp_path), "--duration", "0.3", "--save", rrd, "--checkpoint", saved,
                       "--checkpoint-every", "0.1")
    assert code == 0, err
    assert rrd.stat().st_size > 0 and saved.stat().st_size > H


# --- a checkpoint interval that writes nothing ----------------------------------------------------
def test_a_checkpoint_interval_longer_than_the_run_is_said(tmp_path):
    saved = tmp_path / "run.ckpt"
    code, _, err = cli("run", scene_copy(tmp_path), "--duration", "0.2", "--checkpoint", saved)   # every 60 s
    assert code == 0
    assert f"--checkpoint {saved}: checkpoints every 60" in err and "no checkpoint will be written" in err
    assert not saved.exists()


def test_a_checkpoint_interval_without_a_checkpoint_file_is_refused(tmp_path):
    code, out, err = cli("run", scene_copy(tmp_path), "--checkpoint-every", "0.1")
    assert code == 2 and "--checkpoint-every 0.1: give --checkpoint PATH too" in err and out == ""


def test_a_checkpoint_of_another_engine_state_layout_is_refused():
    # The native engine's state (MuJoCo's plugin state) is read in this build's layout, whose
    # digest the bulk load's checkpoint state carries: one of another layout would be read wrong,
    # so it is refused with both layouts named.
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation
    from vibro.errors import SceneError
    from vibro.plugins.load import dem

    sim = Simulation(load(ROOT / "scenes" / "trough_dem.xml", ["load.count=60", "load.settle_s=0.01"]))
    bulk = sim.scene.force("load")
    state = bulk.get_state()
    assert state["engine_schema"] == dem.built_schema_digest()
    bulk.set_state(state)   # its own layout: taken
    state["engine_schema"] = "0123456789abcdef"
    with pytest.raises(SceneError, match="layout 0123456789abcdef, this build reads layout"):
        bulk.set_state(state)
    del state["engine_schema"]   # a checkpoint written before the layout was recorded
    with pytest.raises(SceneError, match="none given"):
        bulk.set_state(state)
