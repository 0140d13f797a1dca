"""Offscreen pictures and videos (vibro.ui.render, vibro.ui.video, `vibro picture`, `vibro run --video`)
and the version in every output (`vibro --version`, JSON summaries, rerun recordings)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import mujoco
import numpy as np
import pytest
from PIL import Image

from vibro import __version__
from vibro.errors import VibroError
from vibro.ui import cli, render, video

ROOT = Path(__file__).resolve().parents[1]
FEEDER = ROOT / "scenes" / "em_feeder_50hz.xml"

# a trough on a slide spring, a rotor turned by a motor on it, and one particle of a bulk load
MACHINE = """
<mujoco>
  <worldbody>
    <light pos="0 0 2"/>
    <geom name="floor" type="plane" size="1 1 0.01"/>
    <body name="trough" pos="0 0 0.2">
      <joint name="spring" type="slide" axis="1 0 0" stiffness="1000"/>
      <geom name="bottom" type="box" size="0.3 0.1 0.01" rgba="0.6 0.6 0.6 1"/>
      <body name="rotor" pos="0 0.15 0">
        <joint name="rotor" type="hinge" axis="0 1 0"/>
        <geom type="cylinder" size="0.03 0.02" euler="90 0 0" mass="1"/>
      </body>
    </body>
    <body name="load/0" pos="0.1 0 0.22">
      <freejoint/>
      <geom name="grain" type="sphere" size="0.01" rgba="0.8 0.6 0.2 1"/>
    </body>
  </worldbody>
  <actuator><motor joint="rotor"/></actuator>
</mujoco>
"""


def _scene_geom(view: render.View, name: str):
    gid = mujoco.mj_name2id(view.model, mujoco.mjtObj.mjOBJ_GEOM, name)
    scene = view.renderer.scene
    return next(g for g in scene.geoms[:scene.ngeom] if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid == gid)


def test_exaggeration_scales_the_machine_not_the_rotor_and_carries_the_load():
    model = mujoco.MjModel.from_xml_string(MACHINE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    view = render.View(model, 64, 48, exaggerate=50.0)
    view.frame(data)                       # the rest pose: the first frame's
    data.qpos[0] = 0.002                   # trough 2 mm along x
    data.qpos[1] = 1.0                     # rotor turned by 1 rad
    mujoco.mj_forward(model, data)
    view.frame(data)
    shown = view.shown
    assert shown.qpos[0] == pytest.approx(50.0 * 0.002, rel=1e-12)       # 50 x the displacement
    assert shown.qpos[1] == pytest.approx(1.0, rel=1e-12)                 # a rotor turns: not scaled
    grain = _scene_geom(view, "grain")
    # the particle rides on the trough: moved by the trough's extra 49 x 2 mm, not by its own
    np.testing.assert_allclose(grain.pos, data.geom_xpos[model.geom("grain").id] + [0.098, 0, 0], atol=1e-6)
    np.testing.assert_allclose(_scene_geom(view, "bottom").pos, [0.1, 0, 0.2], atol=1e-6)
    np.testing.assert_allclose(_scene_geom(view, "floor").pos, [0, 0, 0], atol=1e-12)
    view.close()


def test_picture_of_a_scene_is_not_blank(tmp_path):
    out = tmp_path / "feeder.png"
    assert cli.main([ "picture", str(FEEDER), "--out", str(out), "--size", "320x180"]) == 0
    image = Image.open(out)
    assert image.size == (320, 180)
    pixels = np.asarray(image.convert("RGB"), dtype=float)
    # not one colour: the machine, the floor and the background differ (a blank frame has std 0)
    assert pixels.std() > 20.0
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 200
    # the machine is in the middle of the frame: the central third is not all background
    centre = pixels[60:120, 106:213]
    assert (np.abs(centre - pixels[0, 0]).sum(axis=2) > 30).mean() > 0.3
    assert __version__ in image.info["Software"] and image.info["Source"].endswith("em_feeder_50hz.xml")


def test_bed_is_drawn_by_the_particle_engine():
    """A loaded scene's picture shows its bed: the engine's visualize callback adds one sphere
    per particle to MuJoCo's scene."""
    from vibro import Simulation, load
    from vibro.plugins.load import dem

    scene = load(ROOT / "scenes" / "em_feeder_50hz_loaded.xml")
    sim = Simulation(scene, frame_rate_hz=0)
    view = render.View(scene.model, 320, 180)
    picture = view.frame(sim.data)
    scn = view.renderer.scene
    drawn = sum(1 for g in scn.geoms[:scn.ngeom] if g.objtype == mujoco.mjtObj.mjOBJ_UNKNOWN and g.objid == -1)
    engine = dem.engine(scene.model, sim.data)
    assert drawn == int((engine.flag != 0).sum()) > 100
    assert np.asarray(picture, float).std() > 20.0
    view.close()


def test_video_of_a_run(tmp_path, capsys):
    out = tmp_path / "run.mp4"
    summary = tmp_path / "run.json"
    code = cli.main(["run", str(FEEDER), "--duration", "0.02", "--video", str(out), "--video-size", "320x180",
                     "--video-speed", "0.01", "--video-fps", "25", "--exaggerate", "100", "--json", str(summary)])
    assert code == 0
    meta, frames = video.read_frames(str(out))
    # 0.02 s at 0.01 simulated s per video s: 2 s of video at 25 fps, a frame every 4 steps of 0.1 ms
    assert meta["size"] == (320, 180) and meta["fps"] == 25.0 and meta["codec"] == "h264"
    assert len(frames) == 200 // 4
    assert "50 frames at 25 fps" in capsys.readouterr().err
    # the exaggerated trough moves: the first and the last frame differ beyond the encoding's noise
    first, last = (np.asarray(f, float) for f in (frames[1], frames[-1]))
    assert np.abs(first - last).mean() > 1.0
    assert all(np.asarray(f, float).std() > 20.0 for f in frames[::10])
    probe = subprocess.run([_ffmpeg(), "-hide_banner", "-i", str(out)], capture_output=True, text=True)
    assert f"vibro {__version__}" in probe.stderr                 # the version in the file's metadata
    assert json.loads(summary.read_text())["versions"]["vibro"] == __version__


def _ffmpeg() -> str:
    import imageio_ffmpeg

    return imageio_ffmpeg.get_ffmpeg_exe()


@pytest.mark.parametrize("args, message", [
    (["--video-size", "641x360"], "width 641 must be an even number"),
    (["--video-size", "big"], "expected WIDTHxHEIGHT"),
    (["--video-size", "8x8"], "from 16 to 4096"),
    (["--video-camera", "overhead"], 'no <camera name="overhead">'),
])
def test_bad_video_options_stop_before_the_run(tmp_path, capsys, args, message):
    out = tmp_path / "run.mp4"
    assert cli.main(["run", str(FEEDER), "--duration", "5", "--video", str(out)] + args) == 2
    err = capsys.readouterr().err
    assert message in err and "simulated" not in err
    assert not out.exists()


def test_bad_video_paths(tmp_path, capsys):
    assert cli.main(["run", str(FEEDER), "--video", str(tmp_path / "run.avi")]) == 2
    assert "expected a .mp4 file name" in capsys.readouterr().err
    (tmp_path / "taken").write_text("")
    assert cli.main(["run", str(FEEDER), "--video", str(tmp_path / "taken" / "run.mp4")]) == 2
    assert "is not a directory" in capsys.readouterr().err
    assert cli.main(["picture", str(FEEDER), "--out", str(tmp_path / "scene.jpg")]) == 2
    assert "expected a .png file name" in capsys.readouterr().err


def test_parse_size():
    assert render.parse_size("1280x720", "--size") == (1280, 720)
    with pytest.raises(VibroError, match="--size 0x720"):
        render.parse_size("0x720", "--size")


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"vibro {__version__} (mujoco {mujoco.__version__}")


def test_every_shipped_scene_is_pictured_in_the_readme():
    readme = (ROOT / "README.md").read_text()
    for path in sorted((ROOT / "scenes").glob("*.xml")):
        picture = ROOT / "docs" / "figures" / "scenes" / f"{path.stem}.png"
        assert f'src="docs/figures/scenes/{path.stem}.png"' in readme, path.name
        image = Image.open(picture)
        pixels = np.asarray(image.convert("RGB"), float)
        # something is drawn: at least 5 % of the frame differs from the background's corner
        assert (np.abs(pixels - pixels[0, 0]).sum(axis=2) > 30).mean() > 0.05, picture.name
        assert image.info["Source"] == f"scenes/{path.name}"
