"""The electromagnet's nonlinear iron (seed 000 Part III §6) and bias winding (§8-§9)."""

from __future__ import annotations

import math

import mujoco
import pytest

from conftest import run_scene, run_spec
from vibro.plugins.exciters import iron as core
from vibro.plugins.exciters.electromagnet import constant_mmf_pull, constant_mmf_stiffness
from vibro.plugins.exciters.electromagnet import MU0
from vibro.builders.two_mass import TwoMassDesign, two_mass
from vibro.errors import SceneError
from vibro.core.scene import from_spec
from vibro.validation import FIXED_GAP

BOOK_LOOP = {"a": 480.0, "c": 340e-4, "h_max": 60.0, "flux_max": 38e-4, "s": 120e-4}  # Part III §6, Fig. III.7
COIL = {"turns": 4000, "resistance_ohm": 180.0, "pole_area_m2": 1.2e-3, "poles": 2, "gap_m": 0.0025}


@pytest.mark.parametrize("a", [0.0, 480.0])
def test_loop_area_is_the_ellipse(a):
    # Reference: III.21 (Q = oint H dPhi / S, by scipy quad over the rising minus the falling
    # branch) against III.22 (Q = pi Phi_max H_max / S, the ellipse); the skeleton H_md adds no
    # area. Tolerance 1e-6 relative (quadrature).
    b = BOOK_LOOP
    quad = core.loop_loss_density_integral(b["h_max"], b["flux_max"], b["s"], a, b["c"])
    assert quad == pytest.approx(core.loop_loss_density(b["h_max"], b["flux_max"], b["s"]), rel=1e-6)


def test_book_loop_constants_and_table_first_column():
    # References: Part III §6 prints the experimental loop's point Phi1 = 35e-4 Wb, H1 = 55 A/m,
    # its tip Phi_max = 38e-4 Wb, H_max = 60 A/m, and a = 480 A/m, c = 340e-4 Wb: the skeleton
    # III.10 through them, tolerance 1 % (the printed rounding). Table III.1, first loop
    # (H = 60 A/m): Q * 1e-2 = 0.6 by III.22 with S = 120e-4 m^2, tolerance half the last digit.
    # III.12 returns (a, c) exactly from two points of a skeleton (round trip, 1e-9).
    b = BOOK_LOOP
    assert core.skeleton_field(35e-4, b["a"], b["c"]) == pytest.approx(55.0, rel=0.01)
    assert core.skeleton_field(38e-4, b["a"], b["c"]) == pytest.approx(60.0, rel=0.01)
    assert core.loop_loss_density(60.0, b["flux_max"], b["s"]) * 1e-2 == pytest.approx(0.6, abs=0.05)
    h1, h2 = core.skeleton_field(35e-4, b["a"], b["c"]), core.skeleton_field(38e-4, b["a"], b["c"])
    a, c = core.skeleton_constants(h1, 35e-4, h2, 38e-4)
    assert (a, c) == (pytest.approx(b["a"], rel=1e-9), pytest.approx(b["c"], rel=1e-9))


def test_branches_are_symmetric_and_close_at_the_tips():
    # Reference: III.10-III.11 and the book's rule for the lower part (-H = H_md + H_n): the
    # falling branch at -Phi is minus the rising branch at Phi; at +-Phi_max both branches meet
    # the skeleton; at Phi = 0 the rising branch is at +H_max (exact to 1e-12).
    b = BOOK_LOOP
    field = lambda phi, s: core.branch_field(phi, s, b["a"], b["c"], b["h_max"], b["flux_max"])  # noqa: E731
    for phi in (0.0, 1e-3, 3e-3, 37e-4):
        assert field(-phi, -1.0) == pytest.approx(-field(phi, 1.0), abs=1e-12)
    assert field(b["flux_max"], 1.0) == pytest.approx(field(b["flux_max"], -1.0), abs=1e-12)
    assert field(0.0, 1.0) == pytest.approx(b["h_max"], rel=1e-12)


def test_linear_iron_limit_of_the_skeleton():
    # Reference: for Phi << c the skeleton is linear, H = (a/c) Phi: with a/c = 1/(mu0 mu_r S)
    # and a fixed iron path (iron_path_change = 0) iron=saturating must give the flux of the
    # linear iron model (l / mu_r in the reluctance). c = 1e3 Wb makes the nonlinearity 1e-7;
    # tolerance 1e-6 of the peak flux over 0.1 s of the 50 Hz AC-fed fixed-gap coil.
    mu_r, length, area, c = 1000.0, 0.25, 1.2e-3, 1e3
    sets = [f"magnet.iron_path_m={length}", f"magnet.iron_permeability={mu_r}"]
    _, linear = run_scene(_fixed_gap_with(sets), 0.1)
    _, saturating = run_scene(_fixed_gap_with(sets + ["magnet.iron=saturating", "magnet.iron_path_change=0",
                                                      f"magnet.skeleton_c_wb={c}",
                                                      f"magnet.skeleton_a_a_m={c / (MU0 * mu_r * area)}"]), 0.1)
    a, b = linear["magnet.flux_wb"], saturating["magnet.flux_wb"]
    assert abs(a).max() > 1e-4
    assert abs(a - b).max() < 1e-6 * abs(a).max()


def _fixed_gap_with(assignments, supply="ac"):
    """The FIXED_GAP coil of vibro.validation (4000 turns, 2 x 12 cm^2, 2.5 mm) with assignments."""
    xml = FIXED_GAP.format(supply=supply, voltage=230.0, r=180.0)
    return from_spec(mujoco.MjSpec.from_string(xml), "fixed_gap", assignments)


def test_hysteresis_loss_per_cycle_is_the_loop_area():
    # Reference: with the flux swinging beyond +-Phi_max the whole loop is run once per period:
    # the iron loss per period is the loop's area times the iron volume, l S Q = l pi Phi_max
    # H_max (III.21-III.22, S cancels: Q is per unit volume, the loop is in Phi). The AC-fed
    # fixed-gap coil (flux amplitude 2.6e-4 Wb) with Phi_max = 2e-4 Wb, H_max = 200 A/m,
    # l = 0.25 m; periods 5-9 after switch-on. Tolerance 1 % (the step's sampling of the
    # loop's vertical tangents). The energy balance (input = copper + iron loss + mechanical +
    # stored) closes to 1e-3 over the same periods.
    length, h_max, flux_max = 0.25, 200.0, 2e-4
    sets = [f"magnet.iron_path_m={length}", "magnet.iron=hysteretic", "magnet.iron_path_change=0",
            "magnet.skeleton_a_a_m=2000", "magnet.skeleton_c_wb=0.002",
            f"magnet.loop_h_max_a_m={h_max}", f"magnet.loop_flux_max_wb={flux_max}"]
    five, _ = run_scene(_fixed_gap_with(sets), 0.1)
    ten, record = run_scene(_fixed_gap_with(sets), 0.2)
    flux = record["magnet.flux_wb"][1000:]
    assert flux.max() > flux_max and flux.min() < -flux_max
    per_period = (ten["iron_loss_j"] - five["iron_loss_j"]) / 5
    assert per_period == pytest.approx(length * math.pi * flux_max * h_max, rel=0.01)
    assert ten["energy_balance_error"] < 1e-3


def test_magnetic_stiffness_formula():
    # Reference: F(g) = poles NI^2 mu0 S / (2 (poles g + l/mu_r)^2) (III.1 with Phi = NI / R(g));
    # its derivative -2 poles F / (poles g + l/mu_r) against a central difference, 1e-6.
    ni, g, poles, s, lr = 1500.0, 2.5e-3, 2.0, 1.2e-3, 1e-4
    h = 1e-7
    fd = (constant_mmf_pull(ni, g + h, poles, s, lr) - constant_mmf_pull(ni, g - h, poles, s, lr)) / (2 * h)
    assert constant_mmf_stiffness(ni, g, poles, s, lr) == pytest.approx(fd, rel=1e-6)


def test_bias_lowers_the_natural_frequency_by_the_magnetic_stiffness():
    # Reference: after the coil is disconnected only the bias winding's constant ampere-turns
    # NI remain (III.16-III.17): the armature rests where k (delta - g) = F(g) and vibrates at
    # sqrt((k + dF/dg) / mu) / (2 pi), dF/dg = -2 poles F / (poles g) (the magnetic negative
    # stiffness of §8). Two-mass machine k = 1 MN/m, 15/35 kg, NI = 1500 A: dF/dg = -0.11 k.
    # Tolerances: frequency 0.3 % (the shift itself is 5.6 %), rest gap 1 %.
    k, ni = 1.0e6, 1500.0
    design = TwoMassDesign(stiffness_n_m=k, damping_n_s_m=100.0, exciter="electromagnet",
                           exciter_params={**COIL, "supply": "halfwave", "voltage_v": 10.0, "switch_off_s": 0.3,
                                           "bias_ampere_turns": ni})
    summary, record = run_spec(two_mass(design), 0.9)
    lo, hi = 1.5e-3, 2.5e-3
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if k * (2.5e-3 - mid) - constant_mmf_pull(ni, mid, 2, 1.2e-3) < 0 else (mid, hi)
    k_m = constant_mmf_stiffness(ni, lo, 2, 1.2e-3)
    assert -k_m > 0.1 * k
    expected = math.sqrt((k + k_m) / design.reduced_mass_kg) / (2 * math.pi)
    assert summary["free_decay"]["frequency_hz"] == pytest.approx(expected, rel=0.003)
    assert record["magnet.gap_m"][-1000:].mean() == pytest.approx(lo, rel=0.01)


def test_diode_current_stays_nonnegative_with_hysteretic_iron():
    # Reference: II.97 (the diode blocks) with the loop's remanent flux: the coil current is
    # never negative (exact), and the blocked flux is that of zero coil current (>= 0).
    scene = _fixed_gap_with(["magnet.iron_path_m=0.25", "magnet.iron=hysteretic", "magnet.iron_path_change=0",
                             "magnet.skeleton_a_a_m=2000", "magnet.skeleton_c_wb=0.002",
                             "magnet.loop_h_max_a_m=200", "magnet.loop_flux_max_wb=2e-4"], "halfwave")
    _, record = run_scene(scene, 0.1)
    assert record["magnet.current_a"].min() >= 0.0
    assert record["magnet.flux_wb"].min() > 0.0  # remanence: the flux no longer returns to zero


@pytest.mark.parametrize("assignment, words", [
    ("magnet.loop_flux_max_wb=0.05", ("loop_flux_max_wb=0.05", "skeleton_c_wb")),
    ("magnet.skeleton_a_a_m=-5", ("skeleton_a_a_m=-5",)),
    ("magnet.iron_path_m=0", ("iron_path_m > 0",)),
])
def test_bad_iron_input_names_the_file_element_and_value(assignment, words):
    # Reference: the brief's rule for bad input: a SceneError naming the file, the element and
    # the value (Phi_max >= c makes H_md infinite inside the loop, III.10).
    name, value = assignment.split("=")
    xml = FIXED_GAP.format(supply="ac", voltage=230.0, r=180.0).replace(
        "<custom>", f'<custom><numeric name="vibro.{name}" data="{value}"/>'
        '<text name="vibro.magnet.iron" data="hysteretic"/>', 1)
    if name != "magnet.iron_path_m":
        xml = xml.replace("<custom>", '<custom><numeric name="vibro.magnet.iron_path_m" data="1.0"/>', 1)
    with pytest.raises(SceneError) as error:
        run_scene(from_spec(mujoco.MjSpec.from_string(xml), "fixed_gap.xml"), 0.001)
    text = str(error.value)
    assert "fixed_gap" in text and "magnet" in text
    for word in words:
        assert word in text
