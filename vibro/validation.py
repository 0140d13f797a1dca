"""Validation cases: vibro's numbers beside a reference nobody here wrote.

Each case returns rows ``{check, quantity, ours, reference, tolerance, source, ok}``;
``vibro validate`` prints them as the table of docs/validation/validate.md and the tests assert
``ok`` on every row. A tolerance is relative unless its text says otherwise.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from vibro.plugins.exciters.electromagnet import reluctance
from vibro.analysis import periodic
from vibro.builders.two_mass import TwoMassDesign, stiffness_for, two_mass
from vibro.core.modes import natural_modes
from vibro.core.scene import Scene, from_spec, load
from vibro.core.simulation import Simulation
from vibro.experiments.run import simulate

SCENES = Path(__file__).resolve().parents[1] / "scenes"
BETA = math.radians(20.0)
AXIS = np.array([math.cos(BETA), 0.0, math.sin(BETA)])
POINT_BETA = math.radians(30.0)  # vibration angle of the material-point checks


def row(check: str, quantity: str, ours: float, reference: float, tolerance: float, source: str,
        absolute: bool = False) -> dict:
    error = abs(ours - reference) if absolute else abs(ours - reference) / abs(reference)
    return {"check": check, "quantity": quantity, "ours": float(ours), "reference": float(reference),
            "tolerance": f"{tolerance:g}" + ("" if absolute else " rel"), "source": source,
            "ok": bool(error <= tolerance)}


run = simulate  # (scene, duration_s) -> (summary, record)


def working_mode_hz(scene: Scene) -> float:
    """Frequency of the one elastic mode along the exciter axis [Hz]."""
    modes, _ = natural_modes(spec=scene.spec, axis_names={"exciter axis": AXIS})
    working = [m for m in modes if m.motion == "along exciter axis" and m.frequency_hz > 10.0]
    if len(working) != 1:
        raise AssertionError(f"expected one working mode, found {[m.describe() for m in working]}")
    return working[0].frequency_hz


# -- cases --------------------------------------------------------------------------------------

def two_mass_modes() -> list[dict]:
    """Natural frequency of two free masses joined by a spring."""
    rows = []
    for m1, m2, k in ((15.0, 35.0, 1.0e6), (230.0, 420.0, 3.6e6), (2.0, 2.0, 5.0e4)):
        design = TwoMassDesign(trough_mass_kg=m1, reactive_mass_kg=m2, stiffness_n_m=k,
                               exciter_params={"amplitude_n": 1.0, "frequency_hz": 10.0})
        ours = working_mode_hz(from_spec(two_mass(design), "two_mass"))
        rows.append(row("two-mass natural frequency", f"f0 [Hz], m1={m1:g}, m2={m2:g} kg, k={k:g} N/m", ours,
                        math.sqrt(k * (1 / m1 + 1 / m2)) / (2 * math.pi), 0.005, "sqrt(k (1/m1 + 1/m2)) / (2 pi)"))
    return rows


def forced_response() -> list[dict]:
    """Steady amplitude and phase of the two-mass machine under a harmonic internal force."""
    rows = []
    k, c, force = 1.0e6, 200.0, 50.0
    for f in (30.0, 45.0, 49.0, 55.0, 80.0):
        design = TwoMassDesign(stiffness_n_m=k, damping_n_s_m=c, exciter_params={"amplitude_n": force, "frequency_hz": f})
        summary, _ = run(from_spec(two_mass(design), "two_mass"), 2.5)
        w, mu = 2 * math.pi * f, design.reduced_mass_kg
        rows.append(row("forced two-mass response", f"amplitude [mm] at {f:g} Hz", summary["double_amplitude_mm"] / 2,
                        1e3 * force / math.hypot(k - mu * w * w, c * w), 0.02, "F / sqrt((k - mu w^2)^2 + (c w)^2)"))
        rows.append(row("forced two-mass response", f"phase lag [deg] at {f:g} Hz", summary["phase_deg"],
                        math.degrees(math.atan2(c * w, k - mu * w * w)), 1.0, "atan2(c w, k - mu w^2)", absolute=True))
    return rows


SUPPLY_COIL = {"turns": 4000, "resistance_ohm": 180.0, "pole_area_m2": 1.2e-3, "poles": 2, "gap_m": 0.0025,
               "iron_path_m": 0.25, "iron_permeability": 2500}
SUPPLY_ZETA = 0.03


def supply_gain(supply: str, frequency_hz: float, voltage_v: float) -> tuple[float, float]:
    """(response frequency [Hz], amplitude over the static deflection by that force harmonic) of a
    two-mass machine tuned to 50 Hz."""
    m1, m2 = 15.0, 35.0
    k = stiffness_for(50.0, m1, m2)
    mu = m1 * m2 / (m1 + m2)
    design = TwoMassDesign(trough_mass_kg=m1, reactive_mass_kg=m2, stiffness_n_m=k,
                           damping_n_s_m=2 * SUPPLY_ZETA * math.sqrt(k * mu), exciter="electromagnet",
                           exciter_params={**SUPPLY_COIL, "supply": supply, "voltage_v": voltage_v,
                                           "frequency_hz": frequency_hz})
    summary, record = run(from_spec(two_mass(design), "two_mass"), 2.0)
    if not summary["steady_state"] or summary["impacts"]:
        raise AssertionError(f"{supply} {frequency_hz} Hz: not a clean steady run: {summary}")
    seg = slice(int(round(summary["steady_from_s"] / design.timestep_s)), len(record.time))
    freqs, xs = periodic.spectrum(-record["magnet.gap_m"][seg], design.timestep_s)
    _, fs = periodic.spectrum(record["magnet.force_n"][seg], design.timestep_s)
    i = periodic.dominant(freqs, xs)
    return float(freqs[i]), float(abs(xs[i]) / (abs(fs[i]) / k))


def supply_behaviour() -> list[dict]:
    """Seed 000 Fig. II.26-II.27: AC 50 Hz does not resonate, half-wave 50 Hz and AC 25 Hz do."""
    def gain(r: float) -> float:
        return 1.0 / math.hypot(1 - r * r, 2 * SUPPLY_ZETA * r)

    rows = []
    for supply, f, volts, multiple, text in (("ac", 50.0, 230.0, 2, "Fig. II.26a: force at 100 Hz, no resonance"),
                                             ("halfwave", 50.0, 40.0, 1, "Fig. II.26b: diode, resonance"),
                                             ("ac", 25.0, 20.0, 2, "Fig. II.27: 25 Hz AC, resonance again")):
        response, ours = supply_gain(supply, f, volts)
        rows.append(row("supply behaviour, machine tuned to 50 Hz", f"{supply} {f:g} Hz: response frequency [Hz]",
                        response, multiple * f, 1e-6, f"seed 000 {text}"))
        rows.append(row("supply behaviour, machine tuned to 50 Hz", f"{supply} {f:g} Hz: dynamic gain [-]", ours,
                        gain(multiple * f / 50.0), 0.02, "linear abs(H) = 1/sqrt((1 - r^2)^2 + (2 zeta r)^2), zeta 0.03"))
    return rows


#: A coil whose armature and stator are both fixed in the world: the gap stays 2.5 mm.
FIXED_GAP = """<mujoco><option timestep="1e-4"/><custom>
<text name="vibro.magnet.plugin" data="electromagnet"/><text name="vibro.magnet.supply" data="{supply}"/>
<numeric name="vibro.magnet.voltage_v" data="{voltage}"/><numeric name="vibro.magnet.turns" data="4000"/>
<numeric name="vibro.magnet.resistance_ohm" data="{r}"/><numeric name="vibro.magnet.gap_m" data="0.0025"/>
<numeric name="vibro.magnet.pole_area_m2" data="0.0012"/></custom>
<worldbody><site name="stator"/><site name="armature" pos="0 0 0.0025"/></worldbody>
<actuator><general name="magnet" site="armature" refsite="stator" gear="0 0 1 0 0 0"/></actuator></mujoco>"""


def fixed_gap(supply: str = "ac", voltage_v: float = 230.0, resistance_ohm: float = 180.0) -> Scene:
    """The FIXED_GAP coil as a scene (4000 turns, 2 x 12 cm^2 poles, ideal iron)."""
    xml = FIXED_GAP.format(supply=supply, voltage=voltage_v, r=resistance_ohm)
    return from_spec(mujoco.MjSpec.from_string(xml), "fixed_gap")


def flux_transient() -> list[dict]:
    """Flux of an AC-fed coil at a fixed gap from switch-on, against seed 000 eq. II.90."""
    _, record = run(fixed_gap("ac", 230.0, 180.0), 0.3)
    t = record.time
    b = math.sqrt(2) * 230.0 / 4000.0
    a = 180.0 * reluctance(2.5e-3, 2, 1.2e-3, 0.0, 1000.0) / 4000.0**2
    w = 2 * math.pi * 50.0
    exact = b * w * np.exp(-a * t) / (a * a + w * w) + b * (a * np.sin(w * t) - w * np.cos(w * t)) / (a * a + w * w)
    error = float(np.max(np.abs(record["magnet.flux_wb"] - exact)) / np.max(np.abs(exact)))
    return [row("coil flux from switch-on, fixed gap", "max abs(Phi - Phi_exact) / max abs(Phi_exact) [-]", error, 0.0,
                1e-3, "seed 000 eq. II.88-II.90 (exact solution)", absolute=True)]


def energy_balance() -> list[dict]:
    """Electrical input = resistive loss + mechanical work + magnetic energy change, whole periods."""
    rows = []
    for supply, volts in (("halfwave", 230), ("ac", 230), ("fullwave", 20)):
        summary, _ = run(load(SCENES / "em_feeder_50hz.xml", [f"magnet.supply={supply}", f"magnet.voltage_v={volts}"]), 1.0)
        rows.append(row("energy balance of the electromagnet, em_feeder_50hz", f"{supply} {volts} V: relative error [-]",
                        summary["energy_balance_error"], 0.0, 0.01, "energy conservation over whole periods",
                        absolute=True))
    return rows


def seed_half_kilowatt() -> list[dict]:
    """The 25/50 scene against seed 000 Part III sections 6-7."""
    scene = load(SCENES / "em_feeder_25_50.xml")
    return [row("half-kilowatt machine (em_feeder_25_50)", "natural frequency of the elastic system [Hz]",
                working_mode_hz(scene), 24.8, 0.005, "seed 000 Part III section 7: omega0/(2 pi) = 24.8 Hz")]


def two_gap_exciter() -> list[dict]:
    """The two-gap exciter (relay reading of eq. III.8) against seed 000 Part III section 4."""
    rows = []
    for scene, assignments, ratio, source in (
            ("two_gap_25hz.xml", ["magnet.frequency_hz=41"], 0.5,
             "seed 000 Fig. III.5a: switched on at 41 Hz, the half-frequency mode"),
            ("two_gap_25hz.xml", ["magnet.frequency_hz=47"], 1.0,
             "seed 000 Fig. III.5c: at 47 Hz the forced motion at the pulse frequency"),
            ("two_gap_27p5hz.xml", [], 0.5,
             "seed 000 section 4: retuned to 27.5 Hz, the mode at 50 Hz (here after a run-up)")):
        summary, _ = run(load(SCENES / scene, assignments), 6.0)
        where = f"two-gap exciter ({scene.removesuffix('.xml')}, {summary['supply_frequency_hz']:g} Hz)"
        rows.append(row(where, "response / supply frequency", summary["frequency_ratio"], ratio, 0.01, source,
                        absolute=True))
    return rows


def feeder_tuning() -> list[dict]:
    scene = load(SCENES / "em_feeder_50hz.xml")
    return [row("50 Hz feeder (em_feeder_50hz)", "working mode along the exciter axis [Hz]", working_mode_hz(scene),
                52.0, 0.01, "design target: 4 % above the 50 Hz supply (issue 2: near 50 Hz)")]


def inertial_conveyor() -> list[dict]:
    """Seed 001's laboratory conveyor: free-body amplitude, work direction, synchronism."""
    summary, _ = run(load(SCENES / "inertial_conveyor.xml"), 20.0)
    amplitude = summary["work_direction_double_amplitude_mm"] / 2
    check = "inertial conveyor (inertial_conveyor, seed 001 Table 1)"
    return [
        row(check, "work-direction amplitude [mm]", amplitude, 2 * 4.0 * 0.0211 / (50.92 + 8.0) * 1e3, 0.02,
            "free body: 2 m_w e / (m_k + 2 m_w)"),
        row(check, "work-direction amplitude [mm]", amplitude, 2.87, 0.03, "seed 001 section 3: measured 2.87 mm"),
        row(check, "work direction to the horizontal [deg]", summary["work_direction_angle_deg"], 30.0, 2.0,
            "seed 001: vibration angle 30 deg", absolute=True),
        row(check, "phase-difference spread in steady state [deg]", summary["phase_difference_spread_deg"], 0.0,
            1.0, "self-synchronization of the two vibrators", absolute=True),
    ]


def suspension_decay() -> list[dict]:
    """Free vertical decay of the conveyor on its isolators, motors off, against its own mode."""
    scene = load(SCENES / "inertial_conveyor.xml", ["motor1.switch_on_s=1e9", "motor2.switch_on_s=1e9"])
    delta, period = free_decay(scene, 4.0)
    passive = tuple(f for f in scene.forces if getattr(f, "PASSIVE", False))
    modes, _ = natural_modes(spec=scene.spec, passive=passive)
    vertical = min((m for m in modes if m.motion == "along z"), key=lambda m: abs(m.frequency_hz - 1 / period))
    zeta = vertical.damping_ratio
    return [row("suspension free decay (inertial_conveyor, beta = 0.008 s)", "logarithmic decrement [-]", delta,
                2 * math.pi * zeta / math.sqrt(1 - zeta * zeta), 0.03,
                f"2 pi zeta / sqrt(1 - zeta^2), zeta of the {vertical.frequency_hz:.2f} Hz mode (vibro modes)")]


def free_decay(scene: Scene, duration_s: float, kick_m_s: float = 0.05) -> tuple[float, float]:
    """(logarithmic decrement over 5 cycles [-], period [s]) of the body's vertical free vibration
    after a vertical velocity kick, from the peaks of its displacement (seed 001 eq. 35)."""
    sim = Simulation(scene)
    sim.data.qvel[2] = kick_m_s
    mujoco.mj_forward(sim.model, sim.data)
    record = sim.run(duration_s)
    decay = periodic.free_decay(record[f"{scene.machine['trough']}.pos_z_m"], scene.model.opt.timestep, cycles=5)
    return decay["logarithmic_decrement"], 1.0 / decay["frequency_hz"]


#: seed 001's vertical free vibration as vibro calibrate reads it: the data, the experiment (motors
#: off, a 0.05 m/s vertical kick, 4 s), the fitted isolator parameters and the signals
SEED001_DECAY = {
    "data": SCENES / "measured" / "seed001_vertical_decay.csv",
    "fixed": ["motor1.switch_on_s=1e9", "motor2.switch_on_s=1e9", "sim.initial_velocity=body:2:0.05"],
    "fits": ["scale:isolators.stiffness=0.5:2", "isolators.beta_s=0.001:0.02"],
    "signals": ["frequency_hz=decay.trough.pos_z_m.frequency_hz",
                "logarithmic_decrement=decay.trough.pos_z_m.logarithmic_decrement"],
    "duration_s": 4.0,
}


def isolator_calibration() -> list[dict]:
    """vibro calibrate on the conveyor's isolators against seed 001's measured 3.59 Hz and
    decrement 0.286, checked by the one-mode linear theory: f ~ sqrt(K); B = beta K gives
    zeta = beta w0 / 2 and delta = 2 pi zeta / sqrt(1 - zeta^2)."""
    from vibro.experiments.calibration.calibrate import calibrate

    c = SEED001_DECAY
    fit, _ = calibrate(SCENES / "inertial_conveyor.xml", c["data"], c["fits"], c["signals"], c["fixed"],
                       duration_s=c["duration_s"])
    f0 = float(fit.simulated_before["frequency_hz"][0])
    zeta = 0.286 / math.sqrt(4 * math.pi**2 + 0.286**2)
    check = "isolators calibrated to seed 001's free vibration (vibro calibrate)"
    return [row(check, "stiffness factor [-]", fit.fitted[0], (3.59 / f0) ** 2, 0.02,
                f"one vertical mode: (3.59 Hz measured / {f0:.3f} Hz nominal)^2"),
            row(check, "beta [s]", fit.fitted[1], 2 * zeta / (2 * math.pi * 3.59), 0.02,
                "B = beta K: zeta = beta w0 / 2 at the measured 3.59 Hz, decrement 0.286"),
            row(check, "vertical frequency after the fit [Hz]", fit.simulated_after["frequency_hz"][0], 3.59, 0.002,
                "seed 001 section 3: measured 3.59 Hz")]


#: seed 001 Table 2: gamma [deg], nu [deg], xi10 [m], eta10 [m], M_sync,max [N m]
TABLE2 = ((30.0, 0.0, 0.151, 0.0, 0.59), (25.0, 5.0, 0.150, 0.013, 0.59), (20.0, 10.0, 0.149, 0.026, 0.61),
          (15.0, 15.0, 0.146, 0.039, 0.64), (10.0, 20.0, 0.142, 0.052, 0.69), (7.0, 23.0, 0.139, 0.059, 0.72),
          (5.0, 25.0, 0.137, 0.064, 0.75), (0.0, 30.0, 0.138, 0.076, 0.82))


def table2_sync_torque() -> list[dict]:
    """Seed 001 Table 2: synchronizing torque as the principal axes turn against the vibrators'
    working plane (resultant through the centre of mass). About a minute."""
    from vibro.experiments.sync_torque import scene_vibrational_torque
    from vibro.builders.conveyor_variants import conveyor_variant
    from vibro.experiments.sync_torque import synchronizing_torque

    ours, theory = [], []
    for gamma, nu, xi10, eta10, _ in TABLE2:
        spec = conveyor_variant(SCENES / "inertial_conveyor.xml", gamma, nu, xi10, eta10)
        ours.append(synchronizing_torque(spec, [], 24.9, count=4)["synchronizing_torque_nm"])
        theory.append(scene_vibrational_torque(spec, 24.9)["synchronizing_torque_nm"])
    paper = [row_[4] for row_ in TABLE2]
    ratios = np.array(ours) / np.array(paper)
    check = "seed 001 Table 2, synchronizing torque vs gamma/nu"
    rows = [row(check, f"M_sync,max [N m], gamma {g:g}, nu {n:g}", m, p, 0.30, "seed 001 Table 2 (magnitude)")
            for (g, n, *_), m, p in zip(TABLE2, ours, paper)]
    rows += [row(check, f"M_sync,max [N m], gamma {g:g}, nu {n:g}: time-stepped vs first approximation", m, t,
                 0.01, "Blekhman's first approximation on the same model (vibro.references.blekhman)")
             for (g, n, *_), m, t in zip(TABLE2, ours, theory)]
    rows.append(row(check, "growth, last row over first [-]", ours[-1] / ours[0], paper[-1] / paper[0], 0.05,
                    "seed 001 Table 2: 0.82 / 0.59"))
    rows.append(row(check, "spread of ours/paper over the rows [-]", float(np.ptp(ratios) / ratios.mean()), 0.0,
                    0.1, "a constant factor: the trend is the paper's", absolute=True))
    return rows


#: scenes/trough_kinematic.xml on MuJoCo's contacts at the settings of its reference figures
#: (docs/validation/mujoco_contacts.md: the scene's 1 ms collisions in 4 Euler steps of 0.25 ms);
#: the scene itself runs on the native engine
KINEMATIC_MUJOCO = ("load.engine=mujoco", "sim.timestep_s=0.00025")


def one_on_the_trough(gamma: float, seconds: float, assignments: list[str]) -> dict:
    """Load figures of one particle of radius 2 mm (e = 0.1 on it and on the walls) on
    scenes/trough_kinematic.xml at throw number gamma (mu = 0.5, beta = 30 deg, alpha = 0,
    f = 50 Hz), fed periodically, with the ``assignments`` of its engine and shape."""
    from vibro.references import point_theory

    amplitude = point_theory.amplitude_for_throw_number(gamma, 50.0, POINT_BETA)
    scene = load(SCENES / "trough_kinematic.xml", [
        "load.count=1", "load.radius_spread=0", "load.restitution=0.1", "load.wall_restitution=0.1",
        "load.fill_start_m=0.02", "load.fill_length_m=0.02", "load.feed=periodic", "load.settle_s=0.1",
        f"drive.amplitude_m={amplitude}", *assignments])   # the assignments last: they may override these
    summary, _ = run(scene, seconds)
    return summary["load"]


def single_particle(gamma: float, shape: str = "box", rolling: float = 0.0, seconds: float = 1.0,
                    extra: list[str] | None = None) -> dict:
    """One particle on MuJoCo's contacts (:func:`one_on_the_trough`), with 2 ms collisions in 10
    implicitfast steps: so plastic an impact needs the finer resolution (at the scene's 4 Euler
    steps of 0.25 ms a cube with e = 0.1 chatters where it should slide)."""
    return one_on_the_trough(gamma, seconds, [
        *KINEMATIC_MUJOCO, f"load.shape={shape}", f"load.rolling_friction={rolling}", "sim.timestep_s=0.0002",
        "load.contact_time_s=0.002", "sim.integrator=implicitfast", *(extra or [])])


def single_sphere(gamma: float, seconds: float = 3.0, ramp_s: float | None = None,
                  extra: list[str] | None = None) -> dict:
    """One free sphere (no rolling resistance) on the native engine (:func:`one_on_the_trough`),
    the drive's run-up ``ramp_s`` (None: its default), the trough open at its inlet (the periodic
    seam). E = 1e8 Pa at 20 us steps: the rolling-sphere identity's impacts are Coulomb impulses,
    and the scene's softer 1e7 Pa leaves the sphere 7 % under it at Gamma 3 (1 % at 1e8)."""
    return one_on_the_trough(gamma, seconds, [
        "load.engine=dem", "load.shape=sphere", "load.rolling_friction=0", "load.youngs_modulus_pa=1e8",
        "sim.timestep_s=2e-5", "trough.back_wall=0",
        *([f"drive.ramp_s={ramp_s}"] if ramp_s is not None else []), *(extra or [])])


def material_point() -> list[dict]:
    """A cube on the kinematically vibrating trough against the material-point theory."""
    from vibro.references import point_theory

    rows = []
    source = "material-point theory (Blekhman; Goncharevich), vibro.references.point_theory"
    for gamma in (0.8, 2.0):
        theory = point_theory.simulate_point(point_theory.amplitude_for_throw_number(gamma, 50.0, POINT_BETA),
                                             50.0, POINT_BETA, 0.0, 0.5)
        ours = single_particle(gamma)
        rows.append(row(f"cube on the trough, Gamma {gamma:g}", "transport velocity [mm/s]",
                        ours["transport_velocity_mm_s"], theory.mean_velocity * 1e3, 0.10, source))
        if gamma > 1:
            rows.append(row(f"cube on the trough, Gamma {gamma:g}", "airborne share [-]",
                            ours["airborne_fraction"], theory.flight_fraction, 0.10, source, absolute=True))
    return rows


def hand_arm() -> list[dict]:
    """The impact drill with two ISO 10068-structure arms (seed 002): MuJoCo against the matrix
    model, the arm parameters against ISO 10068's impedance, W_h against ISO 5349-1."""
    from vibro.references import iso5349
    from vibro.references.hand_arm_model import (ISO10068_FREQUENCIES_HZ, ISO10068_IMPEDANCE_N_S_M, driving_point_impedance,
                                natural_frequencies_hz, read_parameters, scene_matrices)
    from vibro.core.modes import linearize

    scene = load(SCENES / "impact_drill_hand_arm.xml")
    m = scene.model
    sets = read_parameters(Path(scene.path).parent / scene.force("rear").p["parameters"])
    mass, _, stiffness, _ = scene_matrices(scene)
    theirs = natural_frequencies_hz(mass, stiffness)
    mass_mj, stiffness_mj, _ = linearize(m, m.qpos0.copy())
    ours = natural_frequencies_hz(mass_mj, stiffness_mj)
    check = "hand-arm: MuJoCo scene = matrix model"
    source = "[M], [K] assembled directly (seed 002 eq. A-C, 2-7, 9-14), numpy"
    rows = [row(check, f"natural frequency {k + 1} [Hz]", ours[k], theirs[k], 1e-3, source) for k in (0, 6, 12, 21)]
    freqs = ISO10068_FREQUENCIES_HZ
    for f in (16.0, 100.0, 400.0):
        k = freqs.index(f)
        z = abs(driving_point_impedance(sets["x"], [f])[0])
        rows.append(row("hand-arm x_h parameters (Dong et al. 2013)", f"|Z| at {f:g} Hz [N s/m]", z,
                        ISO10068_IMPEDANCE_N_S_M["x"]["mean"][k], 0.2, "ISO 10068:2012 Annex A, x_h mean"))
    for f, table in ((6.3, 0.727), (16.0, 0.896), (80.0, 0.202), (1000.0, 0.0135)):
        exact = 10.0 ** (round(10.0 * math.log10(f)) / 10.0)
        rows.append(row("W_h frequency weighting", f"W_h at {f:g} Hz [-]", abs(iso5349.weighting(exact)), table,
                        0.006, "ISO 5349-1:2001 Table A.2"))
    return rows


#: cases that take minutes, run only when named (``vibro validate --case NAME``)
SLOW_CASES = {"table2_sync_torque": table2_sync_torque}

CASES = {
    "two_mass_modes": two_mass_modes,
    "forced_response": forced_response,
    "supply_behaviour": supply_behaviour,
    "flux_transient": flux_transient,
    "energy_balance": energy_balance,
    "seed_half_kilowatt": seed_half_kilowatt,
    "two_gap_exciter": two_gap_exciter,
    "feeder_tuning": feeder_tuning,
    "inertial_conveyor": inertial_conveyor,
    "suspension_decay": suspension_decay,
    "isolator_calibration": isolator_calibration,
    "material_point": material_point,
    "hand_arm": hand_arm,
}


def markdown(rows: list[dict]) -> str:
    lines = ["| check | quantity | vibro | reference | tolerance | source | ok |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['check']} | {r['quantity']} | {r['ours']:.6g} | {r['reference']:.6g} | {r['tolerance']} | "
              f"{r['source']} | {'yes' if r['ok'] else '**NO**'} |" for r in rows]
    return "\n".join(lines)
