"""Stability of a feeder controller's loops, from step tests on the machine it controls.

The controller (plugins/control/feeder_controller.py) acts once per supply period. About its
operating point the machine is a linear plant per period: a step of the supply frequency moves
the measured phase, a step of the voltage moves the measured amplitude, each with a response
h_j (the change of period k + j per unit step at period k, j = 0..M) taken from a step test on
the simulated machine with the controller holding its supply (the linearized plant). With the
loops

    frequency:  f_{k+1} = f_k - K_f (phase_k - phase_set)          (integrating)
    voltage:    U_k = U_i + K_p e_k,  U_i <- U_i + K_i T e_k,  e_k = (D_set - D_k) / D_set

and the supply computed at the end of period k applying to period k + 1
(U_{k+1} = U_i,{k+1} + K_p e_k), the closed loop's characteristic equations are, with
H(z) = sum_j h_j z^-j,

    (z - 1) + K_f H_phase(z) = 0,
    z (z - 1) + ((K_i T + K_p) z - K_p) H_amplitude(z) / D_set = 0,

and a loop is stable when all their roots lie inside the unit circle. The gain margin is the
factor on the loop's gains at which the first root reaches it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vibro.analysis import periodic
from vibro.analysis.summary import trough_positions
from vibro.core import checkpoint
from vibro.core.scene import load
from vibro.core.simulation import Simulation


@dataclass
class StepTest:
    """The per-period response of the measured phase [deg] and amplitude [m] to a step."""
    period_s: float
    frequency_step_hz: float
    phase_response_deg: np.ndarray       # per period after the step, minus the value before
    voltage_step_v: float
    amplitude_response_m: np.ndarray
    setpoint_m: float
    operating_point: dict


def step_tests(scene_path: str, assignments: list[str] | None = None, settle_s: float = 1.5,
               frequency_step_hz: float = 0.05, voltage_step_v: float = 1.0, periods: int = 40,
               controller: str = "controller") -> StepTest:
    """Lock and settle the controlled machine, then hold its supply and step the frequency, and
    (from the same state) the voltage; the responses per period."""
    scene = load(scene_path, assignments)
    sim = Simulation(scene, frame_rate_hz=0)
    sim.run(settle_s)
    control = scene.force(controller)
    if control.mode != "locked":
        raise RuntimeError(f"{scene_path}: the controller has not locked after {settle_s} s ({control.mode})")
    state = checkpoint.capture(sim)
    base = {"frequency_hz": control.frequency, "voltage_v": control.voltage, "phase_deg": control.phase,
            "double_amplitude_mm": control.double_amplitude * 1e3}
    phase = _response(sim, control, state, periods, df=frequency_step_hz, dv=0.0, column=4)
    amplitude = _response(sim, control, state, periods, df=0.0, dv=voltage_step_v, column=1)
    return StepTest(1.0 / base["frequency_hz"], frequency_step_hz, phase, voltage_step_v, amplitude,
                    control.p["setpoint_double_amplitude_mm"] * 1e-3, base)


def _response(sim: Simulation, control, state: dict, periods: int, df: float, dv: float, column: int) -> np.ndarray:
    """From the captured state: hold the supply one period, step it, record ``periods`` periods."""
    checkpoint.put_back(sim, state)
    control.mode = "open loop"
    start = len(control.history)
    while len(control.history) < start + 2:          # one whole period on the held supply
        sim.run(sim.dt * 20)
    before = control.history[-1][column]
    control.hold(float(sim.data.time), control.frequency + df, control.voltage + dv)
    mark = len(control.history)
    while len(control.history) < mark + periods:
        sim.run(sim.dt * 50)
    values = np.array([row[column] for row in control.history[mark:mark + periods]])
    return (values - before) / (df if df else dv)


def trough_double_amplitude_mm(scene, record, axis: np.ndarray, window: tuple[float, float],
                               frequency_hz: float) -> float:
    """The trough's double amplitude along ``axis`` at ``frequency_hz`` over the window [s], fitted
    to the recorded motion (periodic.harmonic): the machine's own figure, not the controller's."""
    keep = (record.time >= window[0]) & (record.time <= window[1])
    along = trough_positions(scene, record)[keep] @ axis
    return 2 * abs(periodic.harmonic(along, float(scene.model.opt.timestep), frequency_hz,
                                     float(record.time[keep][0]))) * 1e3


def roots(response: np.ndarray, denominator: np.ndarray, numerator: np.ndarray) -> np.ndarray:
    """Roots of Q(z) z^M + N(z) sum_j h_j z^(M - j): the loop's characteristic equation
    Q(z) + N(z) H(z) = 0 times z^M (polynomials highest power first)."""
    m = len(response) - 1
    left = np.polymul(denominator, np.r_[1.0, np.zeros(m)])
    right = np.polymul(numerator, response)
    size = max(len(left), len(right))
    return np.roots(np.pad(left, (size - len(left), 0)) + np.pad(right, (size - len(right), 0)))


def stable(response: np.ndarray, denominator: np.ndarray, numerator: np.ndarray) -> bool:
    return bool(np.max(np.abs(roots(response, denominator, numerator))) < 1.0)


def gain_margin(response: np.ndarray, denominator: np.ndarray, numerator: np.ndarray, high: float = 1e3) -> float:
    """The factor on the loop's gains (numerator) at which it becomes unstable (bisection);
    < 1: unstable as it is."""
    if stable(response, denominator, high * numerator):
        return math.inf
    low = 0.0
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if stable(response, denominator, mid * numerator) else (low, mid)
    return 0.5 * (low + high)


def margins(test: StepTest, frequency_gain_hz_deg: float, kp_v: float, ki_v_s: float) -> dict:
    """Gain margins of the two loops with these gains; the plants' responses h_j are the step
    responses' increments."""
    phase_h = np.diff(test.phase_response_deg, prepend=0.0)
    amplitude_h = np.diff(test.amplitude_response_m, prepend=0.0)
    integrator, delayed_pi = np.array([1.0, -1.0]), np.array([1.0, -1.0, 0.0])
    phase_loop = np.array([frequency_gain_hz_deg])
    amplitude_loop = np.array([ki_v_s * test.period_s + kp_v, -kp_v]) / test.setpoint_m
    frequency_margin = gain_margin(phase_h, integrator, phase_loop)
    return {
        "phase_slope_deg_hz": float(test.phase_response_deg[-1]),
        "amplitude_slope_mm_v": float(test.amplitude_response_m[-1] * 1e3),
        "frequency_loop_gain_margin": frequency_margin,
        "frequency_gain_critical_hz_deg": frequency_gain_hz_deg * frequency_margin,
        "amplitude_loop_gain_margin": gain_margin(amplitude_h, delayed_pi, amplitude_loop),
    }
