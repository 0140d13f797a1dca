"""vibro calibrate: parameters recovered from data made outside vibro's step loop, parameters
that the data cannot separate, and bad data refused with exit code 2."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from vibro.core.scene import load
from vibro.ui.cli import main

# The true machine: trough m1 on a spring k with damper c, on a reactive mass m2 that is free
# along x (both on slide joints; the spring joint's coordinate is the relative displacement).
M1, M2, K, C = 15.0, 35.0, 1.0e5, 50.0
START_M = 0.002        # the relative displacement the free decay starts from
# the scene's nominal values, off from the truth by -10 %, +30 %, +15 %
NOMINAL = {"k": 0.9 * K, "c": 1.3 * C, "m1": 1.15 * M1}

SCENE = """<mujoco model="two_mass_free_decay">
  <option timestep="1e-4" integrator="RK4" gravity="0 0 0"/>
  <worldbody>
    <body name="reactive_mass">
      <joint name="base" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="{m2}" diaginertia="1 1 1"/>
      <geom type="box" size="0.1 0.1 0.1" contype="0" conaffinity="0"/>
      <body name="trough" pos="0 0 0.3">
        <joint name="spring" type="slide" axis="1 0 0" stiffness="{k}" damping="{c}"/>
        <inertial pos="0 0 0" mass="{m1}" diaginertia="1 1 1"/>
        <geom type="box" size="0.3 0.1 0.02" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <sensor>
    <jointpos name="relative" joint="spring"/>
    <jointpos name="base" joint="base"/>
  </sensor>
  <custom>
    <text name="vibro.sim.initial_offset" data="spring:{start}"/>
  </custom>
</mujoco>
"""


def closed_form(t: np.ndarray, k: float = K, c: float = C, m1: float = M1, m2: float = M2):
    """Free decay of the two-mass oscillator from a relative displacement, at rest: the relative
    coordinate x(t) = x0 e^(-zeta w t) (cos wd t + zeta w / wd sin wd t), w^2 = k / mu,
    mu = m1 m2 / (m1 + m2), zeta = c / (2 sqrt(k mu)); the centre of mass stays where it
    started, so the reactive mass's coordinate is m1 (x0 - x) / (m1 + m2)."""
    mu = m1 * m2 / (m1 + m2)
    w = math.sqrt(k / mu)
    zeta = c / (2.0 * math.sqrt(k * mu))
    wd = w * math.sqrt(1.0 - zeta**2)
    x = START_M * np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t))
    return x, m1 * (START_M - x) / (m1 + m2)


@pytest.fixture
def scene(tmp_path) -> Path:
    path = tmp_path / "two_mass.xml"
    path.write_text(SCENE.format(m1=NOMINAL["m1"], m2=M2, k=NOMINAL["k"], c=NOMINAL["c"], start=START_M))
    return path


def measured_record(path: Path, noise: float = 0.02, seed: int = 7, seconds: float = 1.0, rate_hz: float = 1000.0):
    """The closed-form decay sampled at rate_hz with Gaussian noise of ``noise`` x each signal's
    standard deviation."""
    t = np.arange(int(seconds * rate_hz) + 1) / rate_hz
    relative, base = closed_form(t)
    rng = np.random.default_rng(seed)
    relative = relative + noise * relative.std() * rng.standard_normal(t.size)
    base = base + noise * base.std() * rng.standard_normal(t.size)
    np.savetxt(path, np.column_stack([t, relative, base]), delimiter=",", header="time_s,relative_m,base_m",
               comments="")
    return path


FIT_ALL = ["--fit", "mjcf.joint.spring.stiffness=5e4:2e5", "--fit", "mjcf.joint.spring.damping=10:200",
           "--fit", "mjcf.body.trough.mass=5:40"]
SIGNALS = ["--signal", "relative_m=sensor.relative", "--signal", "base_m=sensor.base"]


def test_recovers_k_c_and_m_from_a_noisy_closed_form_decay(scene, tmp_path, capsys):
    data = measured_record(tmp_path / "decay.csv")
    out = tmp_path / "fit.json"
    fitted_scene = tmp_path / "fitted.xml"
    plot = tmp_path / "fit.png"
    assert main(["calibrate", str(scene), "--data", str(data), *FIT_ALL, *SIGNALS, "--json", str(out),
                 "--write", str(fitted_scene), "--plot", str(plot)]) == 0
    report = json.loads(out.read_text())
    truth = {"mjcf.joint.spring.stiffness": K, "mjcf.joint.spring.damping": C, "mjcf.body.trough.mass": M1}
    for name, true in truth.items():
        p = report["parameters"][name]
        # reference: the closed form's k, c, m1; tolerance 1 % (the figure)
        assert p["fitted"] == pytest.approx(true, rel=0.01), name
        low, high = p["ci95"]
        assert low <= true <= high, f"{name}: 95 % interval {low:g}..{high:g} misses {true:g}"
        assert 0 < p["std"] < 0.01 * true
    assert report["residual_rms_after"] < 0.1 * report["residual_rms_before"]
    # the misfit left is the noise: 2 % of each signal's spread
    relative, base = closed_form(np.arange(1001) / 1000.0)
    assert report["signal_rms_after"]["relative_m"] == pytest.approx(0.02 * relative.std(), rel=0.15)
    # k and m1 are strongly correlated here (both set the frequency) but told apart by the
    # reactive mass's motion: noted, not refused
    assert not any("cannot be told apart" in w or "not identifiable" in w for w in report["warnings"])
    assert 0.95 < report["correlation"]["mjcf.joint.spring.stiffness"]["mjcf.body.trough.mass"] < 0.999
    # the fitted scene loads in vibro and carries the values (MuJoCo writes 6 significant digits)
    fitted = load(fitted_scene)
    assert fitted.model.jnt_stiffness[fitted.model.joint("spring").id] == pytest.approx(
        report["parameters"]["mjcf.joint.spring.stiffness"]["fitted"], rel=1e-5)
    assert fitted.model.body("trough").mass[0] == pytest.approx(
        report["parameters"]["mjcf.body.trough.mass"]["fitted"], rel=1e-5)
    assert plot.stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "mjcf.joint.spring.stiffness: 90000 ->" in printed


def test_stiffness_and_mass_from_one_frequency_are_flagged(scene, tmp_path, capsys):
    # one measured figure (the relative coordinate's frequency) cannot give k and m1 apart: only
    # k / mu enters it
    mu = M1 * M2 / (M1 + M2)
    frequency = math.sqrt(K / mu) / (2 * math.pi) * math.sqrt(1 - (C / (2 * math.sqrt(K * mu))) ** 2)
    data = tmp_path / "frequency.csv"
    data.write_text(f"figure,value\nfrequency_hz,{frequency!r}\n")
    out = tmp_path / "fit.json"
    assert main(["calibrate", str(scene), "--data", str(data), "--duration", "1",
                 "--fit", "mjcf.joint.spring.stiffness=5e4:2e5", "--fit", "mjcf.body.trough.mass=5:40",
                 "--signal", "frequency_hz=decay.sensor.relative.frequency_hz", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert any("not identifiable" in w for w in report["warnings"])
    assert any("cannot be told apart" in w and "stiffness" in w and "mass" in w for w in report["warnings"])
    corr = report["correlation"]["mjcf.joint.spring.stiffness"]["mjcf.body.trough.mass"]
    assert abs(corr) > 0.999
    assert "warning: not identifiable" in capsys.readouterr().out


@pytest.mark.parametrize("content, args, message", [
    ("time_s,relative_m\n" + "".join(f"{i / 100},{math.sin(i)}\n" for i in range(30)),
     ["--signal", "missing_m=sensor.relative"], "no column 'missing_m'"),
    ("time_s,relative_m\n" + "".join(f"{i / 100},{'nan' if i == 12 else math.sin(i)}\n" for i in range(30)),
     ["--signal", "relative_m=sensor.relative"], "line 14: 'nan' is not finite"),
    ("time_s,relative_m\n0,1\n0.01,2\n0.02,1\n", ["--signal", "relative_m=sensor.relative"], "at least 10"),
    ("time_s,relative_m\n" + "".join(f"{i / 100},0.001\n" for i in range(30)),
     ["--signal", "relative_m=sensor.relative"], "is flat"),
    ("time_s,relative_m\n" + "".join(f"{i / 100},{math.sin(i)}\n" for i in range(30)),
     ["--signal", "relative_m=sensor.nowhere"], "no <sensor> named 'nowhere'"),
])
def test_bad_data_exit_code_2(scene, tmp_path, capsys, content, args, message):
    data = tmp_path / "bad.csv"
    data.write_text(content)
    assert main(["calibrate", str(scene), "--data", str(data), "--fit", "mjcf.joint.spring.stiffness", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_bounds_that_exclude_the_nominal_value(scene, tmp_path, capsys):
    data = measured_record(tmp_path / "decay.csv")
    assert main(["calibrate", str(scene), "--data", str(data), "--fit", "mjcf.joint.spring.stiffness=1e5:2e5",
                 *SIGNALS]) == 2
    assert "exclude the nominal value 90000" in capsys.readouterr().err
    assert main(["calibrate", str(scene), "--data", str(data), "--fit", "mjcf.joint.nowhere.stiffness",
                 *SIGNALS]) == 2
    assert 'no <joint name="nowhere">' in capsys.readouterr().err


def test_initial_motion_is_checked(scene):
    from vibro.core.simulation import Simulation
    from vibro.errors import SceneError

    sim = Simulation(load(scene))
    assert sim.data.qpos[sim.model.joint("spring").qposadr[0]] == pytest.approx(START_M)
    with pytest.raises(SceneError, match="no <joint name=\"lid\">"):
        Simulation(load(scene, ["sim.initial_velocity=lid:0.1"]))
    with pytest.raises(SceneError, match="index 3 is not one of the joint's 0..0"):
        Simulation(load(scene, ["sim.initial_velocity=spring:3:0.1"]))


def test_spring_rate_from_a_measured_resonance_curve(tmp_path):
    """A sweep-format measurement: the 50 Hz feeder's up-sweep from a machine whose four springs
    are 6 % stiffer (made by vibro's sweep, 1 % noise), fitted from the shipped scene with one
    factor on the springs. Reference: the factor that made the data (1.06); tolerance 1 %."""
    from vibro.experiments import sweep
    from vibro.experiments.calibration.calibrate import calibrate

    feeder = Path(__file__).resolve().parents[1] / "scenes" / "em_feeder_50hz.xml"
    springs = tuple(f"mjcf.tendon.spring{i}.stiffness={280000.0 * 1.06!r}" for i in range(1, 5))
    hz = (48.0, 50.0, 52.0, 54.0, 56.0)
    rows = sweep.run_curve(sweep.Curve(str(feeder), springs, "magnet", "frequency_hz", hz, "up", 0.2, 1.0))
    rng = np.random.default_rng(3)
    for row in rows:
        row["double_amplitude_mm"] *= 1.0 + 0.01 * rng.standard_normal()
    data = tmp_path / "resonance.csv"
    sweep.write_csv(str(data), rows, "magnet.frequency_hz")
    result, run = calibrate(feeder, data, ["scale:mjcf.tendon.spring?.stiffness=0.8:1.25"],
                            ["double_amplitude_mm=double_amplitude_mm"], chunk_s=0.2, max_s=1.0)
    assert run.measurement.kind == "sweep" and run.measurement.swept == "magnet.frequency_hz"
    assert [p.targets for p in result.parameters][0] == [f"mjcf.tendon.spring{i}.stiffness" for i in range(1, 5)]
    assert result.fitted[0] == pytest.approx(1.06, rel=0.01)
    low, high = result.ci95[0]
    assert low <= 1.06 <= high
    assert result.residual_after < 0.2 * result.residual_before
