"""Design relations of the torsional elastic frame (seed 000 Part II §1-§5, Fig. II.2-II.5).

A frame is two torsion bars (length l) in series with one connecting lever (arm r); the working
force P_t acts at the lever's end, normal to the frame's plane. Torsion bars: bending second
moment I, torsion constant I_k; lever: bending second moment I_0, torsion constant I_ko; E, G,
mu the elastic moduli and Poisson's ratio. SI units: m, m^4, Pa, N, N/m, rad.

- Internal moments (II.4): M_k = K1 P_t r, M_u = K2 P_t l, K1 = 0.5,
  K2 = (0.5 m + 1)/(m + 1), m = I_ko l / ((1 - mu) I r).
- Displacement of the lever end (II.5, Vereshchagin's rule):
      lambda / P_t = K1 r^2 l / (G I_k) + (2 - 3 K2 + 2 K2^3)/3 l^3 / (E I)
                     + (K1^2 + 2 K1^3)/3 r^3 / (E I_0) + (1 + K2) r l^2 / (G I_ko)
  and the frame's stiffness k_t = P_t / lambda = G I_k / (K1 r^2 l (1 + z1 + z2 + z3)) (II.6),
  z_i the ratios of the last three terms to the first (II.7: bending of the bar, bending of
  the lever, torsion of the lever). As printed, II.7's z1 and z2 lack the 1/K1 that its z3 has
  and that II.5 requires; we take the z_i from II.5.
- Lateral force of the bars at a twist phi = lambda / r (II.9), and its small-angle form (II.10):
      P_r = 3 E I r / l^3 (1/cos(phi) - 1) ~ 3 E I r phi^2 / (2 l^3).
- Stresses and safety factors (II.18-II.19): tau = M_k / W_k, sigma = M_u / W_u,
  sigma_eq = sqrt(4 tau^2 + sigma^2); n_tau = tau_-1 / tau, n_sigma = sigma_-1 / sigma,
  n = n_tau n_sigma / sqrt(n_tau^2 + n_sigma^2) (endurance limits already scaled to size).
- The 25 Hz redesign (II.20-II.22), see :func:`redesign_for_half_frequency`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

K1 = 0.5   # share of the working moment taken by each torsion bar (II.4) [-]


@dataclass(frozen=True)
class TorsionFrame:
    """Geometry and material of one frame."""

    bar_length_m: float               # l
    lever_arm_m: float                # r
    bar_bending_m4: float             # I
    bar_torsion_m4: float             # I_k
    lever_bending_m4: float           # I_0
    lever_torsion_m4: float           # I_ko
    youngs_modulus_pa: float = 2.1e11  # E (spring steel)
    shear_modulus_pa: float = 8.1e10   # G
    poisson_ratio: float = 0.3         # mu

    def __post_init__(self):
        for name in ("bar_length_m", "lever_arm_m", "bar_bending_m4", "bar_torsion_m4", "lever_bending_m4",
                     "lever_torsion_m4", "youngs_modulus_pa", "shear_modulus_pa"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"torsion frame: {name} = {value!r} must be a number > 0")
        if not 0.0 <= self.poisson_ratio < 0.5:
            raise ValueError(f"torsion frame: poisson_ratio = {self.poisson_ratio!r} must be in [0, 0.5)")


def round_bar(frame_length_m: float, lever_arm_m: float, bar_diameter_m: float, lever_width_m: float,
              lever_height_m: float, **material) -> TorsionFrame:
    """A frame of round torsion bars (I = pi d^4/64, I_k = pi d^4/32) and a rectangular lever
    (I_0 = b h^3/12 bending in the force's direction, I_ko by :func:`rectangle_torsion_constant`)."""
    d, b, h = bar_diameter_m, lever_width_m, lever_height_m
    return TorsionFrame(frame_length_m, lever_arm_m, math.pi * d ** 4 / 64.0, math.pi * d ** 4 / 32.0,
                        b * h ** 3 / 12.0, rectangle_torsion_constant(b, h), **material)


def rectangle_torsion_constant(width_m: float, height_m: float, terms: int = 50) -> float:
    """Saint-Venant torsion constant of a b x h rectangle (series solution, Timoshenko & Goodier
    §109): J = b t^3 / 3 [1 - 192 t / (pi^5 b) sum_{n odd} tanh(n pi b / (2 t)) / n^5], t = min side."""
    b, t = max(width_m, height_m), min(width_m, height_m)
    series = sum(math.tanh(n * math.pi * b / (2.0 * t)) / n ** 5 for n in range(1, 2 * terms, 2))
    return b * t ** 3 / 3.0 * (1.0 - 192.0 * t / (math.pi ** 5 * b) * series)


def moment_coefficients(frame: TorsionFrame) -> tuple[float, float]:
    """(K1, K2) of II.4."""
    m = frame.lever_torsion_m4 * frame.bar_length_m / ((1.0 - frame.poisson_ratio) * frame.bar_bending_m4
                                                        * frame.lever_arm_m)
    return K1, (0.5 * m + 1.0) / (m + 1.0)


def compliance_terms(frame: TorsionFrame) -> tuple[float, float, float, float]:
    """The four terms of II.5, lambda / P_t [m/N]: bar torsion, bar bending, lever bending, lever torsion."""
    k1, k2 = moment_coefficients(frame)
    l, r, e, g = frame.bar_length_m, frame.lever_arm_m, frame.youngs_modulus_pa, frame.shear_modulus_pa
    return (k1 * r * r * l / (g * frame.bar_torsion_m4),
            (2.0 - 3.0 * k2 + 2.0 * k2 ** 3) / 3.0 * l ** 3 / (e * frame.bar_bending_m4),
            (k1 ** 2 + 2.0 * k1 ** 3) / 3.0 * r ** 3 / (e * frame.lever_bending_m4),
            (1.0 + k2) * r * l * l / (g * frame.lever_torsion_m4))


def z_coefficients(frame: TorsionFrame) -> tuple[float, float, float]:
    """z1, z2, z3 of II.6-II.7 (from II.5): bar bending, lever bending, lever torsion over bar torsion."""
    first, *rest = compliance_terms(frame)
    return tuple(t / first for t in rest)


def stiffness(frame: TorsionFrame) -> float:
    """k_t = P_t / lambda of one frame (II.6) [N/m]."""
    return 1.0 / sum(compliance_terms(frame))


def natural_frequency_hz(frame: TorsionFrame, frames: int, reduced_mass_kg: float) -> float:
    """f = sqrt(n k_t / m_b) / (2 pi) of n frames in parallel carrying the reduced mass (II.14)."""
    return math.sqrt(frames * stiffness(frame) / reduced_mass_kg) / (2.0 * math.pi)


def lateral_force(frame: TorsionFrame, twist_rad: float, small_angle: bool = False) -> float:
    """P_r at twist phi = lambda / r (II.9, or II.10 with ``small_angle``) [N]."""
    scale = 3.0 * frame.youngs_modulus_pa * frame.bar_bending_m4 * frame.lever_arm_m / frame.bar_length_m ** 3
    if small_angle:
        return scale * 0.5 * twist_rad ** 2
    return scale * (1.0 / math.cos(twist_rad) - 1.0)


def moments(frame: TorsionFrame, force_n: float) -> tuple[float, float]:
    """(M_k, M_u) in a torsion bar for the working force P_t (II.4) [N m]."""
    k1, k2 = moment_coefficients(frame)
    return k1 * force_n * frame.lever_arm_m, k2 * force_n * frame.bar_length_m


def stresses(torque_nm: float, bending_nm: float, torsion_modulus_m3: float, bending_modulus_m3: float):
    """(tau, sigma, sigma_eq) of II.18 [Pa]."""
    tau, sigma = torque_nm / torsion_modulus_m3, bending_nm / bending_modulus_m3
    return tau, sigma, math.sqrt(4.0 * tau * tau + sigma * sigma)


def safety_factors(tau_pa: float, sigma_pa: float, tau_limit_pa: float, sigma_limit_pa: float):
    """(n_tau, n_sigma, n) of II.19 (endurance limits for the bar's size) [-]."""
    n_tau, n_sigma = tau_limit_pa / tau_pa, sigma_limit_pa / sigma_pa
    return n_tau, n_sigma, n_tau * n_sigma / math.hypot(n_tau, n_sigma)


def bar_diameter_for(frame: TorsionFrame, frames: int, reduced_mass_kg: float, frequency_hz: float,
                     torsion_coefficient: float = math.pi / 32.0, iterations: int = 100) -> TorsionFrame:
    """The frame with the torsion-bar diameter that gives n frames on m_b the natural frequency f
    (II.13-II.17: G I_k / l = k_t K1 r^2 (1 + z), I_k = K_i d^4; the z_i depend on d, so the
    relation is iterated; the bar's bending second moment follows as I = I_k / 2, a round bar).
    Returns the new frame; its ``bar_torsion_m4`` gives d = (I_k / K_i)^(1/4)."""
    required = reduced_mass_kg * (2.0 * math.pi * frequency_hz) ** 2 / frames      # k_t per frame
    current = frame
    for _ in range(iterations):
        z = sum(z_coefficients(current))
        torsion = required * K1 * current.lever_arm_m ** 2 * current.bar_length_m * (1.0 + z) / current.shear_modulus_pa
        updated = replace(current, bar_torsion_m4=torsion, bar_bending_m4=0.5 * torsion)
        if abs(updated.bar_torsion_m4 - current.bar_torsion_m4) <= 1e-12 * torsion:
            return updated
        current = updated
    return current


def redesign_for_half_frequency(keep: str = "ratio") -> dict:
    """Scale factors of a frame redesigned for the 25 Hz (subharmonic) mode (II.20-II.22).

    The 25 Hz machine needs a quarter of the stiffness and twice the amplitude (lambda_o = 2
    lambda) at the same stress (tau_o = tau), with n_o = n/4 frames (so each frame keeps its
    stiffness). With the z_i unchanged (geometry similar), k_t ~ d^4 / (r^2 l) (II.6) and
    tau ~ k_t lambda r / d^3 (II.4, II.18):

        keep="ratio"  (r / l = i fixed, II.22): d_o / d = 8^(1/5), l_o / l = (d_o / d)^3 / 2
        keep="length" (l_o = l):                d_o / d = 2,       r_o / r = 4

    The book states d_o = 1.5 d, l_o = 1.74 l, and d_o = 2 d, r_o = 4 r. Returns the factors
    and the ratio of the torsion bars' total mass, n_o d_o^2 l_o / (n d^2 l)."""
    if keep == "ratio":
        d = 8.0 ** 0.2
        length = d ** 3 / 2.0
        arm = length
    elif keep == "length":
        d, length, arm = 2.0, 1.0, 4.0
    else:
        raise ValueError(f"keep = {keep!r} must be 'ratio' or 'length'")
    return {"bar_diameter": d, "bar_length": length, "lever_arm": arm, "frames": 0.25,
            "bar_mass": 0.25 * d * d * length}
