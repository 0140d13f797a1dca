"""A user's own exciter: one module next to the scene, no change to vibro."""

from __future__ import annotations

import re

import numpy as np
import pytest

from test_errors import scene_copy

USER_MODULE = '''
from vibro.plugins import ForceModel
from vibro.core.params import Param


class ConstantPull(ForceModel):
    PARAMS = (Param("force_n", "N", "pull on the armature", minimum=0.0),
              Param("actuator", "-", "actuator that carries it", "magnet", text=True))
    SIGNALS = (("force_n", "N"),)

    def bind(self, model, data):
        self.aid = self.actuator_id(model, self.p["actuator"])
        self.ctrl = data.ctrl

    def apply(self, data):
        self.ctrl[self.aid] = -self.p["force_n"]

    def sample(self):
        return (self.p["force_n"],)
'''


def test_user_module_drives_the_feeder(tmp_path):
    # Reference: a constant pull F on the two-mass machine deflects the main springs
    # statically by (F + m1 g sin(beta)) / k (the trough's weight loads them too), with
    # k = 4 x 280 kN/m, m1 = 15 kg, beta = 20 deg. Tolerance 5 % (the two bodies, free in six
    # directions on their suspension and joint springs, are not the one-axis model: 2.5 % here).
    path = scene_copy(tmp_path)
    text = re.sub(r'<(numeric|text) name="vibro\.magnet\.(?!plugin)[^"]*" data="[^"]*"/>', "", path.read_text())
    text = text.replace('data="electromagnet"', 'data="my_exciters.py:ConstantPull"')
    text = text.replace("</custom>", '<numeric name="vibro.magnet.force_n" data="100"/></custom>')
    path.write_text(text)
    (path.parent / "my_exciters.py").write_text(USER_MODULE)
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation

    scene = load(path)
    sim = Simulation(scene)
    record = sim.run(1.5)
    magnet = scene.force("magnet")
    assert type(magnet).__name__ == "ConstantPull"
    gap = sim.data.actuator_length[magnet.aid]
    sag = 15.0 * 9.81 * np.sin(np.radians(20.0))
    assert 2.5e-3 - gap == pytest.approx((100.0 + sag) / 1.12e6, rel=0.05)
    assert np.all(record["magnet.force_n"] == 100.0)


def test_unknown_module_is_a_clear_error(tmp_path):
    from vibro.errors import SceneError
    from vibro.core.scene import load

    path = scene_copy(tmp_path, ('data="electromagnet"', 'data="missing_module.py:Exciter"'))
    with pytest.raises(SceneError, match="missing_module.py"):
        load(path)
