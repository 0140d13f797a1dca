"""The bulk load's set-up: shapes, feeds, errors, and the settled start."""

from __future__ import annotations

import numpy as np
import pytest

from vibro.errors import SceneError
from vibro.core.scene import load
from vibro.core.simulation import Simulation
from vibro.validation import KINEMATIC_MUJOCO
from vibro.experiments.run import simulate

from conftest import ROOT

KINEMATIC = ROOT / "scenes" / "trough_kinematic.xml"
SMALL = [*KINEMATIC_MUJOCO, "load.count=40", "load.fill_length_m=0.04", "trough.length_m=0.1", "load.settle_s=0.2"]


@pytest.mark.parametrize("shape", ["clump", "grain", "box"])
def test_other_shapes_have_the_mass_asked_and_move_forward(shape):
    scene = load(KINEMATIC, SMALL + [f"load.shape={shape}", "load.radius_spread=0"])
    summary, _ = simulate(scene, 0.3)
    figures = summary["load"]
    # Reference: mass = density x volume of the equal-volume sphere (clumps: the two spheres'
    # union, their lens counted once; grains: the hull scaled to that volume); 2 % for the
    # clump, whose inertia MuJoCo sums over overlapping geoms.
    sphere = 2500 * 4 / 3 * np.pi * 0.002**3
    assert figures["load_mass_kg"] == pytest.approx(40 * sphere, rel=0.02)
    assert figures["transport_velocity_mm_s"] > 10.0  # hopping at Gamma 2: forward


def test_batch_feed_removes_what_leaves_the_discharge_end():
    # 1 s: the drive's run-up (0.1 s) starts the thin bed slowly; the first grains leave at about 0.7 s
    scene = load(KINEMATIC, SMALL + ["load.feed=batch", "trough.length_m=0.05", "load.fill_length_m=0.04"])
    sim = Simulation(scene)
    record = sim.run(1.0)
    load_model = scene.force("load")
    parked = int(load_model.parked.sum())
    assert parked > 0
    # what passed the mass-flow section has left, or lies between it and the discharge end:
    # mass balance within one particle (one may be on the section)
    x, _, _ = load_model.relative(sim.data)
    beyond = ~load_model.parked & (x[:, 0] > load_model.section)
    assert record["load.passed_mass_kg"][-1] == pytest.approx(load_model.mass[load_model.parked | beyond].sum(),
                                                              abs=float(load_model.mass.max()))


def test_recirculated_particles_land_on_the_bed_not_in_it():
    scene = load(KINEMATIC, SMALL + ["trough.length_m=0.06", "load.hopper_length_m=0.02"])
    sim = Simulation(scene)
    sim.run(1.2)          # the first grains come round at about 0.9 s
    load_model = scene.force("load")
    assert load_model.reentered > 0
    x, _, _ = load_model.relative(sim.data)
    gaps = np.linalg.norm(x[:, None] - x[None], axis=-1) - (load_model.top[:, None] + load_model.top[None])
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() > -0.05 * load_model.top.min()  # no deep overlap anywhere (soft contacts: a little)


def test_settled_start_is_the_same_cached_or_not(tmp_path, monkeypatch):
    monkeypatch.setenv("VIBRO_CACHE", str(tmp_path))
    first = Simulation(load(KINEMATIC, SMALL)).data.qpos.copy()
    assert list(tmp_path.iterdir())
    second = Simulation(load(KINEMATIC, SMALL)).data.qpos.copy()
    np.testing.assert_array_equal(first, second)


@pytest.mark.parametrize("assignment, words", [
    ("load.bottom=trough_wall_left", ["trough_kinematic.xml", "bottom", "trough_wall_left", "box"]),
    ("load.restitution=1.2", ["trough_kinematic.xml", "restitution", "1.2"]),
    ("load.fill_length_m=2", ["trough_kinematic.xml", "fill region", "does not fit"]),
    ("load.shape=cylinder", ["shape", "cylinder", "sphere"]),
    # e = 0.1 in 1 ms collisions: solref timeconst 0.33 ms < 2 steps of 0.25 ms (MuJoCo's refsafe)
    ("load.wall_restitution=0.1", ["trough_kinematic.xml", "wall_restitution=0.1", "time step", "0.00025"]),
])
def test_bad_load_input_names_the_file_the_element_and_the_value(assignment, words):
    with pytest.raises(SceneError) as error:
        load(KINEMATIC, SMALL + [assignment])
    for word in words:
        assert word in str(error.value)


# -- beds bounded by the machine ----------------------------------------------------------------
DEM_SCENE = ROOT / "scenes" / "trough_dem.xml"
LONG_TROUGH = ["trough.length_m=2", "trough.width_m=0.2", "load.fill_length_m=0"]


#: The peak resident memory of the process so far [bytes]: Linux's VmHWM, which starts anew at exec
#: (ru_maxrss keeps the forking parent's).
PEAK = """
def peak(field="VmHWM"):
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) * 1024 for line in status if line.startswith(field))
"""


def _child(code: str, timeout: float = 60.0) -> dict:
    """Run ``code`` in a fresh Python (with ``peak()``) and return the JSON it prints last."""
    import json
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", PEAK + code], capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_bed_too_large_for_the_memory_is_refused_at_once_before_it_is_made():
    out = _child(f"""
import contextlib, io, json, time
from vibro.ui.cli import main
rows = []
for count in (10**8, 10**8, 10**7):    # the first call also imports the scene's force models
    before = peak()
    err = io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stderr(err):
        rc = main(["run", {str(DEM_SCENE)!r}, "--set", f"load.count={{count}}"])
    rows.append(dict(rc=rc, s=time.perf_counter() - start, message=err.getvalue(),
                     grew=peak() - before))
print(json.dumps(rows))
""")
    for row, count in zip(out, ("100000000", "100000000", "10000000")):
        assert row["rc"] == 2
        for word in ("trough_dem.xml", f"load.count={count}", "GB", "at most"):
            assert word in row["message"]
    assert out[0]["grew"] < 150e6               # the force models' imports: 73 MB on the 2-core VM
    for row in out[1:]:
        assert row["grew"] < 10e6               # 10**8 spheres' state alone would be 120 GB
        assert row["s"] < 0.2                   # the scene's parse and one compile of it: 13 ms on the 2-core VM
    fits = int(out[2]["message"].split("at most ")[1].split()[0])
    assert 0 < fits < 10**7


def test_the_memory_estimate_is_that_of_a_real_bed():
    from vibro.plugins.load import bed_limits

    count = 20000
    out = _child(f"""
import json
from vibro.core.scene import load
from vibro.core.simulation import Simulation
Simulation(load({str(DEM_SCENE)!r}, ["load.count=10", "load.settle_s=0"])).run(0.001)   # the imports
before = peak("VmRSS")
scene = load({str(DEM_SCENE)!r}, {LONG_TROUGH + [f"load.count={count}", "load.settle_s=0"]!r})
Simulation(scene).run(0.001)
print(json.dumps(dict(grew=peak() - before)))
""")
    fixed, per_particle = bed_limits.BED_BYTES["dem"]
    estimate = fixed + per_particle * count   # the bed's part; a 14-step run keeps no snapshot store
    # measured 138 MB against 120 MB estimated (2-core VM): the estimate within 1.5 times either way
    assert estimate / 1.5 < out["grew"] < estimate * 1.5


def test_a_bed_higher_than_the_walls_is_refused_with_the_numbers():
    import math

    # reference: 5000 spheres of r = 2 mm +-10 % (mean volume 4/3 pi r^3 (1 + 0.1^2)) at packing
    # 0.6 over the 0.1 x 0.05 m fill region stand 56.4 mm high, above the trough's 50 mm walls
    height = 5000 * 4 / 3 * math.pi * 0.002**3 * 1.01 / (0.6 * 0.1 * 0.05)
    assert height == pytest.approx(0.0564, abs=1e-4)
    for scene, wall in ((DEM_SCENE, "trough_wall_left"), (ROOT / "scenes" / "trough_dem_mesh.xml", "trough_shell")):
        with pytest.raises(SceneError) as error:
            load(scene, ["load.count=5000"])
        message = str(error.value)
        for word in (scene.name, "load.count=5000", "56 mm", "(50 mm", wall, f"at most {int(5000 * 0.05 / height)}",
                     "fill_length_m"):
            assert word in message
    scene = load(DEM_SCENE, ["load.count=4000"])    # 45 mm: below the walls
    assert scene.force("load").n == 4000


def test_ctrl_c_while_a_large_bed_settles_stops_within_two_seconds(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    code = f"""
import sys
from vibro.core.scene import load
from vibro.core.simulation import Simulation
scene = load({str(DEM_SCENE)!r}, {LONG_TROUGH + ["load.count=20000"]!r})
print("settling", flush=True)
try:
    Simulation(scene)        # 20 000 spheres settle in about a minute
except KeyboardInterrupt:
    sys.exit(130)
"""
    env = dict(__import__("os").environ, VIBRO_CACHE=str(tmp_path))
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert child.stdout.readline().strip() == "settling"
        time.sleep(1.0)
        assert child.poll() is None                  # still settling
        child.send_signal(signal.SIGINT)
        sent = time.perf_counter()
        assert child.wait(timeout=10) == 130
        assert time.perf_counter() - sent < 2.0      # measured 0.2-0.5 s on the 2-core VM
    finally:
        child.kill()
