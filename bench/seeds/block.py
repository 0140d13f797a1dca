"""The block on the trough of the three-mass machines (seed 000 Part I §1.4: a 0.45 kg block on
scenes/em_feeder_spatial_loaded.xml and its kin): its transport figures and its trajectory, as
the design-error and adjustable-exciter cases read them."""

from __future__ import annotations

from vibro.analysis.load_trajectory import load_trajectory
from vibro.core.machine import bulk_load

LOAD = ("transport_velocity_mm_s", "transport_velocity_block_spread_mm_s", "throw_number",
        "bed_point_amplitude_mm", "bed_point_vibration_angle_deg")


def load_figures(scene, record, loaded: dict, window: list[float], frequency_hz: float) -> dict:
    """The block's transport figures and its trajectory over ``window``, keys prefixed ``load_``."""
    figures = {f"load_{k}": loaded[k] for k in LOAD}
    figures.update({f"load_{k}": v for k, v in load_trajectory(
        bulk_load(scene), record, scene.machine["trough"], window, frequency_hz).items()})
    return figures
