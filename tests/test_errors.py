"""Bad input: a clear error naming the file, the element and the value; non-zero exit."""

from __future__ import annotations

import shutil


from conftest import ROOT
from vibro.ui.cli import main


def scene_copy(tmp_path, replace: tuple[str, str] | None = None):
    """Copy the 50 Hz scene (and the fragments it includes) with one text replaced."""
    shutil.copytree(ROOT / "mjcf", tmp_path / "mjcf")
    (tmp_path / "scenes").mkdir()
    text = (ROOT / "mjcf" / "em_feeder_50hz.xml").read_text()
    if replace:
        assert replace[0] in text
        text = text.replace(*replace)
    path = tmp_path / "scenes" / "feeder.xml"
    path.write_text(text)
    return path


def run_cli(capsys, *args) -> tuple[int, str]:
    code = main(list(args))
    return code, capsys.readouterr().err


def test_missing_parameter(tmp_path, capsys):
    path = scene_copy(tmp_path, ('<numeric name="vibro.magnet.turns" data="4000"/>', ""))
    code, err = run_cli(capsys, "run", str(path), "--duration", "0.01")
    assert code == 2
    assert str(path) in err and "vibro.magnet.turns" in err and "coil turns" in err


def test_negative_parameter(tmp_path, capsys):
    path = scene_copy(tmp_path, ('data="180"', 'data="-180"'))
    code, err = run_cli(capsys, "run", str(path), "--duration", "0.01")
    assert code == 2
    assert str(path) in err and 'vibro.magnet.resistance_ohm' in err and "-180" in err and "> 0" in err


def test_unknown_set_name(capsys):
    path = ROOT / "mjcf" / "em_feeder_50hz.xml"
    code, err = run_cli(capsys, "run", str(path), "--set", "magnet.voltag_v=200")
    assert code == 2
    assert "voltag_v" in err and str(path) in err and "voltage_v" in err  # lists the known names
    code, err = run_cli(capsys, "run", str(path), "--set", "coil.turns=5")
    assert code == 2 and "'coil'" in err and "magnet" in err


def test_bad_set_value(capsys):
    path = ROOT / "mjcf" / "em_feeder_50hz.xml"
    code, err = run_cli(capsys, "run", str(path), "--set", "magnet.supply=triphase")
    assert code == 2 and "triphase" in err and "halfwave" in err
    code, err = run_cli(capsys, "run", str(path), "--set", "magnet.gap_m=abc")
    assert code == 2 and "abc" in err and "gap_m" in err


def test_not_mjcf(tmp_path, capsys):
    path = tmp_path / "notes.xml"
    path.write_text("<html><body>not a scene</body></html>")
    code, err = run_cli(capsys, "run", str(path))
    assert code == 2 and str(path) in err and "MJCF" in err
    code, err = run_cli(capsys, "modes", str(tmp_path / "missing.xml"))
    assert code == 2 and "missing.xml" in err


def test_unknown_force_model_and_stray_parameter(tmp_path, capsys):
    path = scene_copy(tmp_path, ('data="electromagnet"', 'data="electromagnit"'))
    code, err = run_cli(capsys, "info", str(path))
    assert code == 2 and "electromagnit" in err and "electromagnet" in err
    path = scene_copy(tmp_path / "b", ('<numeric name="vibro.magnet.poles" data="2"/>',
                                       '<numeric name="vibro.magnet.pole" data="2"/>'))
    code, err = run_cli(capsys, "info", str(path))
    assert code == 2 and "vibro.magnet.pole" in err and "poles" in err


def test_divergence_names_time_and_body(tmp_path, capsys):
    # A main spring a million times too stiff for the 0.1 ms step: explicit stiffness
    # integration is unstable (w dt >> 2), the run must stop and say when and where.
    path = scene_copy(tmp_path, ('<spatial name="spring1" class="spring" stiffness="280000"',
                                 '<spatial name="spring1" class="spring" stiffness="2.55e11"'))
    # vibro run refuses the step before running, naming the largest that works
    code, err = run_cli(capsys, "run", str(path), "--duration", "0.2")
    assert code == 2 and "too large" in err and "fastest natural mode" in err
    # run anyway, the step loop stops the blow-up and names when and where
    import pytest
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation
    from vibro.errors import DivergenceError

    with pytest.raises(DivergenceError) as stop:
        Simulation(load(path)).run(0.2)
    message = str(stop.value)
    assert "diverged" in message and "t = " in message and "body '" in message
