"""What a bed of particles does to the machine that carries it: the load's force on the trough and
the bed's apparent mass, from a record; on linear models of the shipped machines, the resonance
shift and the amplitude that it gives.

On a machine, the apparent mass comes from the first harmonics of the load's force on the trough
F1 and of the trough's motion X1 at the bed (apparent_mass). On the kinematic trough, Newton for
the bed gives that force from the bed's mass-weighted mean velocity relative to the trough v(t)
and the trough's motion s(t) d alone: F_on_trough = -M (dv/dt + s'' d - g). Its first harmonic,
per unit bed mass and over the trough's own acceleration amplitude,

    m_app = (i w V1 - w^2 S1 d) . d / (-w^2 S1)        (V1, S1: first harmonics of v and s)

is the bed's apparent mass (bed_apparent_mass): 1 for a bed glued to the trough, 0 for one in
free flight; its real part is the mass that shifts the machine's resonance, its imaginary part
the damping the bed adds (negative: the bed takes energy from the trough, 1/2 M w^3 |S1|^2 |Im|
a second).
"""

from __future__ import annotations

import math

import numpy as np

# the machines without their load (the validation table, scenes' comments): the feeder's working
# mode (`vibro modes scenes/em_feeder_50hz.xml`, the redesigned machine; 52.0172 Hz before) and
# masses; the conveyor's moving mass (trough and both vibrators, `vibro info
# scenes/inertial_conveyor_loaded.xml`)
FEEDER_MODE_HZ, FEEDER_MODE_ZETA, FEEDER_TROUGH_KG, FEEDER_REACTIVE_KG = 52.0193, 0.034, 15.0, 35.0
CONVEYOR_MOVING_KG = 50.92 + 2 * 4.0


def first_harmonic(t: np.ndarray, x: np.ndarray, frequency: float) -> np.ndarray:
    """Complex amplitudes X of x(t) ~ Re(X e^(i w t)) + const (least squares, per column)."""
    w = 2 * np.pi * frequency
    basis = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    coef = np.linalg.lstsq(basis, x, rcond=None)[0]
    return coef[0] - 1j * coef[1]


def apparent_mass(samples: np.ndarray, lag: float, frequency: float, mass: float) -> dict:
    """The bed's apparent mass on the machine (as bed_apparent_mass's on the kinematic trough: 1 for
    a bed glued to the trough, its real part the mass the machine carries, its imaginary part the
    damping), from the first harmonics of the load's force on the trough F1 and of the trough's motion X1 at the bed:
    M_app = F1 . d / (M w^2 X1 . d), along the drive d (the trough's main direction of motion).
    ``lag``: how much earlier the force samples are than the motion's (MuJoCo's constraint force
    read after mj_step1 is that of the step before)."""
    t, point, force = samples[:, 0], samples[:, 1:4], samples[:, 4:7]
    x1 = first_harmonic(t, point, frequency)
    f1 = first_harmonic(t - lag, force, frequency)
    u, _, _ = np.linalg.svd(np.column_stack([x1.real, x1.imag]))
    drive = u[:, 0] * np.sign(u[:, 0] @ np.ones(3))
    m_app = complex(f1 @ drive) / (mass * (2 * np.pi * frequency) ** 2 * complex(x1 @ drive))
    return {"drive": [m_app.real, m_app.imag], "drive_direction": drive.tolist(),
            "drive_double_amplitude_mm": 2e3 * abs(complex(x1 @ drive))}


def harmonic(t: np.ndarray, x: np.ndarray, frequency: float) -> np.ndarray:
    """First harmonic (2/T) int x e^(-i w t) dt over the samples (whole periods, even spacing)."""
    phase = np.exp(-1j * 2 * math.pi * frequency * t)
    return 2.0 * (x * phase[:, None]).mean(axis=0)


def bed_apparent_mass(v1: np.ndarray, s1: complex, direction: np.ndarray, frequency: float) -> dict:
    """The bed's apparent mass along the drive d, and along x and z where the drive has a part,
    from the first harmonics V1 of its mass-weighted mean velocity relative to the trough and S1
    of the trough's motion s(t) d (module doc)."""
    w = 2 * math.pi * frequency
    glued = -w**2 * s1                                 # a glued bed's (i w V1 - w^2 S1 d) . d
    total = 1j * w * v1 - w**2 * s1 * direction       # per component x, y, z
    ratios = {"drive": complex(total @ direction) / glued}
    for key, axis in (("x", 0), ("z", 2)):
        if abs(direction[axis]) > 1e-9:
            ratios[key] = complex(total[axis]) / (glued * direction[axis])
    out = {key: [value.real, value.imag] for key, value in ratios.items()}
    out["v1_mm_s"] = [1e3 * abs(v1[0]), 1e3 * abs(v1[2])]
    return out


def bed_reaction(t: np.ndarray, v: np.ndarray, s: np.ndarray, dt: float, direction: np.ndarray, frequency: float,
                 block: int = 1, velocity_lag: float = 0.0) -> dict:
    """The bed on the kinematic trough over the last half of a record, whole periods of
    ``frequency``: the harmonics of its velocity v (3 components) and of the trough's motion s, its
    apparent mass (bed_apparent_mass) and its transport velocity [mm/s]. ``block``: v and s are
    means of blocks of that many steps of ``dt``; ``velocity_lag``: how much earlier than t the
    velocity samples are."""
    per = round(1.0 / frequency / (dt * block))
    n = len(t) // per * per
    keep = slice(n - (n // per // 2) * per, n)
    v1 = harmonic(t[keep] - velocity_lag, v[keep], frequency)
    s1 = complex(harmonic(t[keep], s[keep, None], frequency)[0])
    if block > 1:   # block means: the harmonic shrinks by sinc(pi block / steps a period)
        v1 = v1 / (np.sinc(block / (per * block)))
    out = bed_apparent_mass(v1, s1, direction, frequency)
    out["transport_velocity_mm_s"] = 1e3 * float(v[keep, 0].mean())
    return out


def machine_model(machine: str, rows: dict) -> dict:
    """What each engine's bed does to the machine, from its apparent mass M_app along the drive
    (seed means) on a linear model of the machine without the load:
    - the feeder, two masses (trough m1, reactive mass m2) on the spring of its working mode:
      the trough's amplitude X1 = F / (K (m1 + Ma + m2) / m2 - w^2 (m1 + Ma)), Ma = M_app M,
      K = k + i w c from the mode's 52.0 Hz and zeta 0.034 (`vibro modes`); the resonance
      shift from Re(Ma): f = f0 sqrt((1/(m1 + Re Ma) + 1/m2) / (1/m1 + 1/m2));
    - the conveyor, a free body (its isolators' modes are near 3 Hz, the drive near 25 Hz):
      X = F / (w^2 (m + Ma)).
    Returns each engine's resonance shift (feeder) and the amplitude of each native engine over
    MuJoCo's contacts that the model predicts (the feeder's times the ratio of the magnet's pulls, which
    follow the gap), beside the measured ones (the summary's peak-to-peak, and the drive
    frequency's harmonic at the bed)."""
    means = {engine: np.mean([complex(r["apparent_mass_drive_re"], r["apparent_mass_drive_im"])
                              * r["apparent_mass"]["load_mass_kg"] for r in runs])
             for engine, runs in rows.items()}
    w = 2 * np.pi * rows["mujoco"][0]["apparent_mass"]["frequency_hz"]
    out = {"added_mass_kg": {e: [m.real, m.imag] for e, m in means.items()}}
    if machine == "feeder":
        m1, m2 = FEEDER_TROUGH_KG, FEEDER_REACTIVE_KG
        mu = m1 * m2 / (m1 + m2)
        k = (2 * np.pi * FEEDER_MODE_HZ) ** 2 * mu
        stiffness = k + 1j * w * 2 * FEEDER_MODE_ZETA * np.sqrt(k * mu)

        def amplitude(ma):
            return 1 / abs(stiffness * (m1 + ma + m2) / m2 - w**2 * (m1 + ma))

        out["resonance_shift_hz"] = {e: FEEDER_MODE_HZ * (np.sqrt((1 / (m1 + m.real) + 1 / m2) / (1 / m1 + 1 / m2)) - 1)
                                     for e, m in means.items()}
        # the magnet's pull is not a given force: it follows the gap (the bed's own share of the
        # difference, through the pull's first harmonic in each run)
        pull = {e: np.mean([r["apparent_mass"]["exciter_force_harmonic_n"] for r in runs]) for e, runs in rows.items()}
        out["exciter_force_over_mujoco"] = {e: pull[e] / pull["mujoco"] for e in rows if e != "mujoco"}
        measured = "trough_double_amplitude_mm"
    else:
        def amplitude(ma):
            return 1 / abs(CONVEYOR_MOVING_KG + ma)

        measured = "work_direction_double_amplitude_mm"

    def over_mujoco(key: str, engine: str) -> float:
        return np.mean([r[key] for r in rows[engine]]) / np.mean([r[key] for r in rows["mujoco"]])

    native = [e for e in rows if e != "mujoco"]
    out["amplitude_over_mujoco_model"] = {e: amplitude(means[e]) / amplitude(means["mujoco"])
                                          * out.get("exciter_force_over_mujoco", {}).get(e, 1.0) for e in native}
    out["amplitude_over_mujoco_measured"] = {e: over_mujoco(measured, e) for e in native}
    out["harmonic_amplitude_over_mujoco_measured"] = {e: over_mujoco("harmonic_double_amplitude_mm", e)
                                                      for e in native}
    return out
