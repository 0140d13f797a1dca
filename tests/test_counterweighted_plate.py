"""The counterweighted elastic plate bottom (seed 000 Part I §2.5, Fig. I.33, eq. I.65)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from conftest import ROOT
from vibro.references import point_theory
from vibro.core.modes import linearize, natural_modes
from vibro.core.scene import load
from vibro.experiments.run import simulate

SCENE = ROOT / "scenes" / "counterweighted_plate.xml"
A, F, BETA = 0.0002, 50.0, math.radians(30.0)          # the frame (kinematic_drive)
ONE_GRAIN = ["load.count=1", "load.fill_length_m=0.02", "load.settle_s=0.05"]
CUBE = ["load.count=1", "load.shape=box", "load.radius_spread=0", "load.restitution=0.1", "load.wall_restitution=0.1",
        "load.fill_start_m=0.32", "load.fill_length_m=0.02", "load.feed=periodic", "load.settle_s=0.1", "load.friction=0.5"]


def by_hand(counterweight_kg=2.0):
    """Mass, inertia about the hinge, centre of mass of one plate and its counterweight, from the
    scene's design numbers: a 3 mm steel box 99.55 x 300 mm hinged at its downstream edge, and a
    point mass 50 mm downstream of and 15 mm below the hinge."""
    length = (1.0 - 9 * 0.0005) / 10
    plate = 7850 * 0.003 * length * 0.3
    inertia = plate * (length ** 2 + 0.003 ** 2) / 12 + plate * (length / 2) ** 2 + counterweight_kg * (0.05 ** 2 + 0.015 ** 2)
    mass = plate + counterweight_kg
    return mass, inertia, (counterweight_kg * 0.05 - plate * length / 2) / mass, -counterweight_kg * 0.015 / mass, length


@functools.lru_cache(maxsize=None)
def run(settings, seconds=1.0):
    scene = load(SCENE, list(settings))
    summary, _ = simulate(scene, seconds)
    return scene, summary


def test_the_plate_is_tuned_to_a_multiple_of_the_exciting_frequency():
    # Reference: eq. I.65, omega_plate = omega / n (n = 1, 2, 3), and the rotational oscillator's
    # f = sqrt((K + k_g) / I) / (2 pi) with I about the hinge by hand (box + point mass,
    # parallel-axis theorem): the model's inertia within 1e-6, `vibro modes` within 0.5 %.
    for n in (1, 2, 3):
        scene = load(SCENE, ONE_GRAIN + [f"plates.multiple={n}"])
        model = scene.model
        mass, inertia, _, _, _ = by_hand()
        dof = model.joint("plates_hinge_4").dofadr[0]
        m_matrix, _, _ = linearize(model, model.qpos0.copy())
        assert m_matrix[dof, dof] == pytest.approx(inertia, rel=1e-6)
        modes, _ = natural_modes(spec=scene.spec)
        plate_modes = [m.frequency_hz for m in modes if 1.0 < m.frequency_hz < 100.0]
        assert len(plate_modes) == 10
        assert plate_modes == pytest.approx([F / n] * 10, rel=0.005)


@pytest.mark.parametrize("counterweight_kg, in_phase", [(2.0, True), (0.0, False)])
def test_rotation_follows_the_base_excited_oscillator(counterweight_kg, in_phase):
    # Reference: linear vibration theory of a rotor on a hinge carried by a frame with
    # acceleration a = -A w^2 sin(w t) (cos beta, sin beta): I th'' + c th' + (K + k_g) th =
    # -M (z_c a_x - x_c a_z), so |Theta| = M w^2 A |z_c cos beta - x_c sin beta| / |K + k_g - I w^2
    # + i c w|, I, M, x_c, z_c by hand, K and c of the model. Time-stepped amplitude within 2 %
    # (seen 0.2 %). The book's claim (§2.5): with the counterweight the plate's free (upstream)
    # edge moves in phase with the frame, its normal amplitude the frame's plus its own
    # (A = A_frame + A_plate); a plain plate's inertia makes it move against the frame.
    scene, summary = run(tuple(ONE_GRAIN + [f"plates.counterweight_kg={counterweight_kg}"]))
    model = scene.model
    mass, inertia, x_c, z_c, length = by_hand(counterweight_kg)
    joint = model.joint("plates_hinge_5")
    k, c = float(joint.stiffness[0]), float(model.dof_damping[joint.dofadr[0]])
    w = 2 * math.pi * F
    k_g = -mass * 9.81 * z_c
    theory = mass * w * w * A * abs(z_c * math.cos(BETA) - x_c * math.sin(BETA)) / abs(k + k_g - inertia * w * w + 1j * c * w)
    plates = summary["plates"]
    assert plates["rotation_amplitude_rad"] == pytest.approx(theory, rel=0.02)
    frame = A * math.sin(BETA) * 1e3
    assert plates["frame_normal_amplitude_mm"] == pytest.approx(frame, rel=1e-3)
    if in_phase:
        assert abs(plates["edge_phase_to_frame_deg"]) < 10.0
        assert plates["edge_total_amplitude_mm"] == pytest.approx(frame + theory * length * 1e3, rel=0.03)
    else:
        assert abs(plates["edge_phase_to_frame_deg"]) > 170.0


def theory_velocity(relative_edge_m: float, points: int = 10) -> float:
    """Point-theory transport over one plate whose normal amplitude grows linearly from the frame's
    at the hinge to the frame's plus ``relative_edge_m`` at the upstream edge (in phase): the
    harmonic mean of the local velocities (a grain spends time 1 / v(x) at each place) [m/s]."""
    along, normal = A * math.cos(BETA), A * math.sin(BETA)
    local = []
    for share in (np.arange(points) + 0.5) / points:
        z = normal + relative_edge_m * share
        local.append(point_theory.simulate_point(math.hypot(along, z), F, math.atan2(z, along), 0.0, 0.5, e=0.1).mean_velocity)
    return 1.0 / float(np.mean(1.0 / np.array(local)))


def test_the_counterweighted_plate_speeds_up_transport_as_the_point_theory_says():
    # Reference: the material-point theory (vibro.references.point_theory, Blekhman / Goncharevich) applied
    # to the local motion of the plate (the frame's plus the plate's rotation), averaged over the
    # plate as a grain samples it (harmonic mean). One 4 mm cube (mu 0.5, e 0.1) on 40 plates
    # 24.5 mm long, so that the 1.5 s it is measured over cross whole plates: on the tuned plates
    # (n = 2) within 10 % (seen +3 %), on stiff ones (n = 0.1, 500 Hz: a rigid bottom) within 10 %
    # (seen +5 %). The book's claim (§2.5): the counterweighted plate "will allow to significantly
    # increase the productivity": seen +30 % (theory +32 %).
    fine = CUBE + ["plates.count=40", "load.radius_m=0.002"]
    _, stiff = run(tuple(fine + ["plates.multiple=0.1"]), 3.0)
    _, tuned = run(tuple(fine + ["plates.multiple=2"]), 3.0)
    edge = tuned["plates"]["edge_relative_amplitude_mm"] * 1e-3
    assert stiff["load"]["transport_velocity_mm_s"] == pytest.approx(theory_velocity(0.0) * 1e3, rel=0.10)
    assert tuned["load"]["transport_velocity_mm_s"] == pytest.approx(theory_velocity(edge) * 1e3, rel=0.10)
    assert tuned["load"]["transport_velocity_mm_s"] > 1.2 * stiff["load"]["transport_velocity_mm_s"]


@pytest.mark.parametrize("setting, message", [
    ("plates.hinge_fraction=1.5", "hinge_fraction = 1.5 must be in [0, 1]"),
    ("plates.gap_m=0.2", "10 plates with gap_m = 0.2 do not fit the 1 m bottom"),
])
def test_bad_plate_design_names_the_file_and_the_value(setting, message):
    # Reference: the project's rule for bad input: the error names the file, the element and the value.
    from vibro.errors import SceneError
    with pytest.raises(SceneError) as error:
        load(SCENE, ONE_GRAIN + [setting])
    assert "counterweighted_plate.xml" in str(error.value) and message in str(error.value)
