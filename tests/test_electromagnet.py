"""The electromagnet against the seed's equations and circuit theory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import run_file, run_scene, run_spec
from vibro.plugins.exciters.electromagnet import MU0, inductance_force, maxwell_force, reluctance
from vibro.builders.two_mass import TwoMassDesign, two_mass
from vibro.validation import fixed_gap

COIL = {"turns": 4000, "resistance_ohm": 180.0, "pole_area_m2": 1.2e-3, "poles": 2, "gap_m": 0.0025}


@pytest.mark.parametrize("gap_mm", [0.5, 1.0, 2.5, 4.0])
def test_force_law_three_ways(gap_mm):
    # References: Maxwell's pull per pole face F = Phi^2 / (2 mu0 S) (seed 000 eq. III.1);
    # the inductance form F = L0 delta i^2 / (2 (delta - x)^2) with L = L0 / (1 - x/delta)
    # (eq. III.28); and virtual work F = (i^2 / 2) dL/dx by a central difference of
    # L(g) = W^2 / R(g). Tolerance 1e-9 relative (1e-6 for the finite difference).
    turns, area, poles, delta = 4000.0, 1.2e-3, 2.0, 2.5e-3
    gap = gap_mm * 1e-3
    current = 0.3
    flux = turns * current / reluctance(gap, poles, area, 0.0, 1000.0)
    l0 = turns**2 / reluctance(delta, poles, area, 0.0, 1000.0)
    force = maxwell_force(flux, poles, area)
    assert force == pytest.approx(poles * flux**2 / (2 * MU0 * area), rel=1e-12)
    assert force == pytest.approx(inductance_force(current, l0, delta, delta - gap), rel=1e-9)
    h = gap * 1e-4
    inductance = lambda g: turns**2 / reluctance(g, poles, area, 0.0, 1000.0)  # noqa: E731
    virtual_work = 0.5 * current**2 * (inductance(gap - h) - inductance(gap + h)) / (2 * h)
    assert force == pytest.approx(virtual_work, rel=1e-6)


def test_applied_force_is_the_mid_step_pull():
    # Reference: the force MuJoCo receives (actuator ctrl) is the Maxwell pull of the flux the
    # plugin reports for that step (eq. III.1); exact to rounding (1e-12). The flux itself
    # against eq. II.90 is the validation case flux_transient.
    scene = fixed_gap("ac", 230.0, 180.0)
    run_scene(scene, 0.05)
    assert scene.force("magnet").force == pytest.approx(-scene_force(scene), rel=1e-12)


def scene_force(scene) -> float:
    return float(scene.force("magnet")._ctrl[scene.force("magnet").aid])


def test_dc_current_is_ohmic_and_force_matches():
    # Reference: DC steady state of U = r i + W dPhi/dt: i = U / r (Ohm's law), flux
    # Phi = W i / R(g); tolerance 1e-6 after 20 electrical time constants L/r.
    scene = fixed_gap("dc", 24.0, 180.0)
    tau = 4000.0**2 / reluctance(2.5e-3, 2, 1.2e-3, 0.0, 1000.0) / 180.0
    _, record = run_scene(scene, 20 * tau)
    current = record["magnet.current_a"][-1]
    assert current == pytest.approx(24.0 / 180.0, rel=1e-6)
    flux = 4000.0 * current / reluctance(2.5e-3, 2, 1.2e-3, 0.0, 1000.0)
    assert record["magnet.force_n"][-1] == pytest.approx(maxwell_force(flux, 2, 1.2e-3), rel=1e-5)


def test_diode_current_never_reverses_and_flux_does_not_accumulate():
    # Reference: seed 000 eq. II.95-II.97 and Fig. II.23a-II.25: with a diode the current
    # cannot reverse. While it conducts, the flux is the exact solution of eq. II.90 (the same
    # coil equation); once it is back to zero the diode blocks and flux stays zero until the
    # supply turns positive, so nothing accumulates from period to period (the false flux of
    # the "zeroed voltage" model, Fig. II.23a). Tolerances: current >= 0 exactly; flux within
    # 1e-3 of its peak of eq. II.90 while conducting; per-period peaks equal to 1e-9.
    scene = fixed_gap("halfwave", 230.0, 180.0)
    _, record = run_scene(scene, 0.2)
    t, current, flux = record.time, record["magnet.current_a"], record["magnet.flux_wb"]
    assert current.min() >= 0.0
    b = math.sqrt(2) * 230.0 / 4000.0
    a = 180.0 * reluctance(2.5e-3, 2, 1.2e-3, 0.0, 1000.0) / 4000.0**2
    w = 2 * math.pi * 50.0
    exact = b * w * np.exp(-a * t) / (a * a + w * w) + b * (a * np.sin(w * t) - w * np.cos(w * t)) / (a * a + w * w)
    conducting = np.cumprod(exact >= 0.0).astype(bool)  # first conduction interval
    conducting[0] = True
    assert np.max(np.abs(flux[conducting] - exact[conducting])) < 1e-3 * exact.max()
    periods = flux.reshape(10, -1)
    assert np.all(periods.min(axis=1) == 0.0)  # blocked part of every period
    peaks = periods.max(axis=1)
    assert np.allclose(peaks, peaks[0], rtol=1e-9)


def test_dc_pull_balances_the_spring():
    # Reference: static equilibrium of the two-mass machine with a DC magnet:
    # k (delta - g) = F(g) with F = W^2 i^2 mu0 S / (2 poles g^2) and i = U / r,
    # solved here by bisection on the stable branch. Tolerance 0.5 % of the deflection.
    k = 1.0e6
    design = TwoMassDesign(stiffness_n_m=k, damping_n_s_m=3000.0,
                           exciter="electromagnet", exciter_params={**COIL, "supply": "dc", "voltage_v": 40.0})
    _, record = run_spec(two_mass(design), 1.0)
    current = 40.0 / 180.0
    pull = lambda g: 4000.0**2 * current**2 * MU0 * 1.2e-3 / (2 * 2 * g * g)  # noqa: E731
    lo, hi = 1.5e-3, 2.5e-3  # k (delta - g) - F(g) changes sign once on the stable branch
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if k * (2.5e-3 - mid) - pull(mid) < 0 else (mid, hi)
    assert 2.5e-3 - record["magnet.gap_m"][-1] == pytest.approx(2.5e-3 - lo, rel=5e-3)


def test_stop_counts_impacts_without_interpenetration(feeder_path):
    # Reference: the armature cannot pass the stator face; with 600 V the 2.5 mm gap closes.
    # Tolerance: penetration of the contact stop below 0.1 mm, at least one impact counted.
    summary, record = run_file(feeder_path, 0.5, ["magnet.voltage_v=600"])
    assert summary["impacts"] >= 1
    assert record["magnet.gap_m"].min() > -1e-4
    assert np.isfinite(record.values).all()


def test_free_decay_after_switch_off_gives_the_damping():
    # Reference: a linear two-mass machine (k = 1 MN/m, c = 200 N s/m, 15/35 kg) decays freely
    # once the coil is disconnected: zeta = c / (2 sqrt(k mu)) and f0 = sqrt(k/mu)/(2 pi); the
    # decrement of its peaks (seed 000 eq. II.23, seed 001 eq. 35) must give them.
    # Tolerances: zeta within 2 %, frequency within 0.5 %.
    design = TwoMassDesign(stiffness_n_m=1.0e6, damping_n_s_m=200.0, exciter="electromagnet",
                           exciter_params={**COIL, "supply": "halfwave", "voltage_v": 60.0, "switch_off_s": 0.6})
    summary, _ = run_spec(two_mass(design), 1.2)
    decay = summary["free_decay"]
    zeta = 200.0 / (2 * math.sqrt(1.0e6 * design.reduced_mass_kg))
    assert decay["damping_ratio"] == pytest.approx(zeta, rel=0.02)
    assert decay["frequency_hz"] == pytest.approx(design.natural_frequency_hz(), rel=0.005)
    assert decay["psi"] == pytest.approx(2 * decay["logarithmic_decrement"])


@pytest.mark.parametrize("supply", ["halfwave", "fullwave", "ac"])
def test_linear_step_agrees_with_the_general_circuit(feeder_path, supply):
    # Reference: the general step (nonlinear iron's Newton on the flux, III.15-III.17), which with
    # linear iron and no bias winding solves the same trapezoidal coil equation (III.2) by another
    # route; the per-step linear step must give the same record to rounding over 0.1 s of the
    # 50 Hz feeder: the magnet's signals (energies included) to 1e-9 of their range, the bodies'
    # poses to 1e-12 (m, quaternion), the impacts equal.
    from vibro.core.scene import load
    from vibro.core.simulation import Simulation

    records = []
    for general in (False, True):
        sim = Simulation(load(feeder_path, [f"magnet.supply={supply}"]))
        magnet = sim.scene.force("magnet")
        if general:
            magnet._simple = False   # the general path on the same linear circuit
            magnet._path = lambda gap: 0.0
        records.append((sim.run(0.1), magnet.impacts))
    (linear, impacts), (general, impacts_general) = records
    assert impacts == impacts_general
    for name in linear.channels:
        tolerance = 1e-9 * float(np.ptp(general[name])) if name.startswith("magnet.") else 1e-12
        assert np.max(np.abs(linear[name] - general[name])) <= tolerance, name
