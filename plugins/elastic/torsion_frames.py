"""The elastic system of a torsional vibrator: n torsion-bar frames from their geometry (seed 000 Part II).

``configure`` turns the frames' geometry into MuJoCo's own elements on the slide joint of the
active mass relative to the reactive mass:

- the frames' stiffness n k_t from ``vibro.references.torsion_frame_design`` (II.4-II.7), split into an elastic
  part, the joint's linear stiffness, and a share ``clamp_share`` that passes through the
  clamped ends of the bars, which slip: ``clamp_elements`` fixed tendons on the joint, each an
  ideal elasto-plastic spring (MuJoCo's ``springyield``), with slip onsets spread evenly up to
  ``clamp_slip_m`` (a parallel Iwan / Masing bank). Small amplitudes see the monolithic
  stiffness, larger ones less as clamps slip: the soft branch of II.77-II.83, with the
  hysteresis loops of II.52-II.76 (polygonal for one element, curved for many) and an
  absorption coefficient psi that rises with the amplitude;
- the lateral force of the bars (II.9-II.10) as the joint's cubic stiffness: a bar bent
  sideways by Delta r = r (1/cos(phi) - 1) ~ lambda^2 / (2 r) stores 3 E I Delta r^2 / (2 l^3),
  whose derivative is k3 lambda^3 with k3 = 3 E I / (2 l^3 r^2) per bar, two bars per frame:
  the hard branch at large amplitudes.

It applies no force of its own.
"""

from __future__ import annotations

import mujoco

from vibro.core.force_model import ForceModel
from vibro.references import torsion_frame_design
from vibro.errors import SceneError
from vibro.core.params import Param


class TorsionFrames(ForceModel):
    PARAMS = (
        Param("joint", "-", "slide joint of the active mass relative to the reactive mass", "frames", text=True),
        Param("frames", "-", "number of frames in parallel", 8.0, minimum=1.0, integer=True),
        Param("bar_length_m", "m", "torsion bar length l", minimum=0.0, exclusive=True),
        Param("lever_arm_m", "m", "lever arm r", minimum=0.0, exclusive=True),
        Param("bar_diameter_m", "m", "round torsion bar diameter d", minimum=0.0, exclusive=True),
        Param("lever_width_m", "m", "lever section width b", minimum=0.0, exclusive=True),
        Param("lever_height_m", "m", "lever section height h (in the force's direction)", minimum=0.0, exclusive=True),
        Param("youngs_modulus_pa", "Pa", "E", 2.1e11, minimum=0.0, exclusive=True),
        Param("shear_modulus_pa", "Pa", "G", 8.1e10, minimum=0.0, exclusive=True),
        Param("damping_n_s_m", "N s/m", "viscous damping of the elastic system", 0.0, minimum=0.0),
        Param("clamp_share", "-", "share of the stiffness that passes through the slipping clamps", 0.0,
              minimum=0.0),
        Param("clamp_slip_m", "m", "displacement at which the last clamp element slips", 1e-3, minimum=0.0,
              exclusive=True),
        Param("clamp_elements", "-", "elasto-plastic elements of the clamp bank", 8.0, minimum=1.0, integer=True),
        Param("lateral_hardening", "-", "1: the bars' lateral force (II.9) as cubic stiffness; 0: off", 1.0,
              minimum=0.0),
    )

    def configure(self, spec: mujoco.MjSpec) -> None:
        p = self.p
        where = f"{self.source}: {self.name!r}"
        joint = spec.joint(p["joint"])
        if joint is None or joint.type != mujoco.mjtJoint.mjJNT_SLIDE:
            raise SceneError(f"{where}: no slide <joint name=\"{p['joint']}\"> for the frames")
        if p["clamp_share"] > 1.0:
            raise SceneError(f"{where}: clamp_share = {p['clamp_share']:g} must be <= 1")
        try:
            self.frame = torsion_frame_design.round_bar(p["bar_length_m"], p["lever_arm_m"], p["bar_diameter_m"],
                                                 p["lever_width_m"], p["lever_height_m"],
                                                 youngs_modulus_pa=p["youngs_modulus_pa"],
                                                 shear_modulus_pa=p["shear_modulus_pa"])
        except ValueError as exc:
            raise SceneError(f"{where}: {exc}") from None
        n = int(round(p["frames"]))
        self.stiffness_n_m = n * torsion_frame_design.stiffness(self.frame)
        f = self.frame
        self.cubic_n_m3 = (n * 2 * 1.5 * f.youngs_modulus_pa * f.bar_bending_m4 / (f.bar_length_m ** 3 * f.lever_arm_m ** 2)
                           if p["lateral_hardening"] else 0.0)
        elastic = (1.0 - p["clamp_share"]) * self.stiffness_n_m
        joint.stiffness = [elastic, 0.0, self.cubic_n_m3]
        joint.damping = [p["damping_n_s_m"], 0.0, 0.0]
        count = int(round(p["clamp_elements"]))
        self.clamps = []
        if p["clamp_share"] > 0.0:
            k = p["clamp_share"] * self.stiffness_n_m / count
            for j in range(1, count + 1):
                tendon = spec.add_tendon(name=f"{self.name}_clamp{j}")
                tendon.wrap_joint(joint.name, 1.0)
                tendon.stiffness = [k, 0.0, 0.0]
                tendon.springlength = [0.0, 0.0]
                tendon.springyield = p["clamp_slip_m"] * j / count
                self.clamps.append((k, tendon.springyield))

    def bind(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Nothing to bind: the frames are MuJoCo's joint and tendon springs."""

    def apply(self, data: mujoco.MjData) -> None:
        """No force of its own."""

    def summary(self) -> dict:
        return {"frames_stiffness_n_m": self.stiffness_n_m, "frames_cubic_stiffness_n_m3": self.cubic_n_m3,
                "clamp_elements": [{"stiffness_n_m": k, "slip_m": y} for k, y in self.clamps]}
