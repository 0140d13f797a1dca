"""Two-mass builder: tuning and the modes command on a built scene file.

The forced response against the closed form is the validation case ``forced_response``.
"""

from __future__ import annotations

import math

import pytest

from vibro.builders.two_mass import TwoMassDesign, stiffness_for, two_mass


def test_stiffness_for_tunes_the_machine():
    # Reference: f0 = sqrt(k (1/m1 + 1/m2)) / (2 pi); exact inverse, tolerance 1e-12.
    k = stiffness_for(50.0, 15.0, 35.0)
    design = TwoMassDesign(trough_mass_kg=15.0, reactive_mass_kg=35.0, stiffness_n_m=k)
    assert design.natural_frequency_hz() == pytest.approx(50.0, rel=1e-12)


def test_vibro_modes_cli_on_a_built_scene_file(tmp_path):
    # Reference: f0 = sqrt(k (1/m1 + 1/m2)) / (2 pi) (two free masses joined by a spring).
    # Tolerance 0.5 % (issue 2). Here through the CLI on a scene written to a file by MjSpec
    # (the validation case two_mass_modes covers more designs).
    import json

    trough_kg, reactive_kg, k = 15.0, 35.0, 1.0e6

    from vibro.ui.cli import main

    design = TwoMassDesign(trough_mass_kg=trough_kg, reactive_mass_kg=reactive_kg, stiffness_n_m=k,
                           exciter_params={"amplitude_n": 1.0, "frequency_hz": 10.0})
    path = tmp_path / "two_mass.xml"
    path.write_text(two_mass(design).to_xml())
    assert main(["modes", str(path), "--json", str(tmp_path / "modes.json")]) == 0
    modes = json.loads((tmp_path / "modes.json").read_text())["modes"]
    elastic = [m for m in modes if m["frequency_hz"] > 0]
    assert len(elastic) == 1
    expected = math.sqrt(k * (1 / trough_kg + 1 / reactive_kg)) / (2 * math.pi)
    assert elastic[0]["frequency_hz"] == pytest.approx(expected, rel=0.005)
    assert elastic[0]["motion"] == "along exciter axis"
