"""The magnetic core: skeleton curve, elliptic hysteresis loop, its losses (seed 000 Part III §6).

Field strength in the iron as a function of the flux Phi [Wb] through it:

    skeleton        H_md(Phi) = a Phi / (c - |Phi|)                         (III.10, III.18)
    loop half-width H_n(Phi)  = (H_max / Phi_max) sqrt(Phi_max^2 - Phi^2)    (III.10)
    branches        H = H_md + s H_n,  s = +1 rising flux, -1 falling flux  (III.11, III.20)

The skeleton is extended as an odd function (the book: the lower part of the loop is the same
formula with the sign of H changed); III.19 prints sqrt(Phi_max^2 - Phi), read as Phi^2 as in
III.10 (the printed form is not dimensionally consistent). Outside |Phi| < Phi_max the loop is
closed (H_n = 0) and both branches are the skeleton. Hysteresis loss per cycle and unit volume
of steel (III.21-III.22): Q = oint H dB = oint H dPhi / S; for the symmetric loop only H_n
encloses area, 2 int H_n dPhi = pi Phi_max H_max (the ellipse), so Q = pi Phi_max H_max / S.
"""

from __future__ import annotations

import math

IRON_MODELS = ("linear", "saturating", "hysteretic")


def skeleton_field(flux_wb: float, a_a_m: float, c_wb: float) -> float:
    """H_md = a Phi / (c - |Phi|) [A/m] (III.10, III.18); |Phi| must stay below c."""
    return a_a_m * flux_wb / (c_wb - abs(flux_wb))


def skeleton_slope(flux_wb: float, a_a_m: float, c_wb: float) -> float:
    """dH_md/dPhi = a c / (c - |Phi|)^2 [A/(m Wb)]."""
    d = c_wb - abs(flux_wb)
    return a_a_m * c_wb / (d * d)


def loop_half_width(flux_wb: float, h_max_a_m: float, flux_max_wb: float) -> float:
    """H_n = (H_max / Phi_max) sqrt(Phi_max^2 - Phi^2) [A/m] (III.10); 0 outside the loop."""
    q = flux_max_wb * flux_max_wb - flux_wb * flux_wb
    return h_max_a_m / flux_max_wb * math.sqrt(q) if q > 0.0 else 0.0


def loop_half_width_slope(flux_wb: float, h_max_a_m: float, flux_max_wb: float) -> float:
    """dH_n/dPhi [A/(m Wb)] (infinite at the tips; capped by the caller's Newton step)."""
    q = flux_max_wb * flux_max_wb - flux_wb * flux_wb
    return -h_max_a_m / flux_max_wb * flux_wb / math.sqrt(q) if q > 0.0 else 0.0


def branch_field(flux_wb: float, rising: float, a_a_m: float, c_wb: float, h_max_a_m: float,
                 flux_max_wb: float) -> float:
    """H = H_md + s H_n (III.11, III.20), s = +1 on the rising branch, -1 on the falling one."""
    return skeleton_field(flux_wb, a_a_m, c_wb) + rising * loop_half_width(flux_wb, h_max_a_m, flux_max_wb)


def loop_loss_density(h_max_a_m: float, flux_max_wb: float, area_m2: float) -> float:
    """Q = pi Phi_max H_max / S [J/m^3 per cycle] (III.22)."""
    return math.pi * flux_max_wb * h_max_a_m / area_m2


def loop_loss_density_integral(h_max_a_m: float, flux_max_wb: float, area_m2: float,
                               a_a_m: float = 0.0, c_wb: float = 1.0) -> float:
    """Q = oint H dPhi / S over the loop by quadrature (III.21): rising minus falling branch."""
    from scipy.integrate import quad

    def up(phi):
        return branch_field(phi, 1.0, a_a_m, c_wb, h_max_a_m, flux_max_wb)

    def down(phi):
        return branch_field(phi, -1.0, a_a_m, c_wb, h_max_a_m, flux_max_wb)

    rise, _ = quad(up, -flux_max_wb, flux_max_wb, limit=200)
    fall, _ = quad(down, -flux_max_wb, flux_max_wb, limit=200)
    return (rise - fall) / area_m2


def skeleton_constants(h1_a_m: float, flux1_wb: float, h2_a_m: float, flux2_wb: float) -> tuple[float, float]:
    """(a, c) of the skeleton through (H1, Phi1) and (H2, Phi2) (III.12)."""
    rh, rp = h2_a_m / h1_a_m, flux2_wb / flux1_wb
    return (rp - 1.0) / (rh - rp) * h2_a_m, (rh - 1.0) / (rh - rp) * flux2_wb
