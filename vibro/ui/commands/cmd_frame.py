"""``vibro frame``: a torsional elastic frame's stiffness from its geometry (seed 000 Part II)."""

from __future__ import annotations

import math

from vibro.errors import VibroError
from vibro.ui.checks import output_file, positive, positive_count
from vibro.ui.commands.shared import write_json


def add_parser(sub) -> None:
    frame = sub.add_parser("frame", help="torsional elastic frame: stiffness from geometry (seed 000 Part II)")
    frame.add_argument("--bar-length", type=positive, required=True, metavar="M", help="torsion bar length l [m]")
    frame.add_argument("--lever-arm", type=positive, required=True, metavar="M", help="lever arm r [m]")
    frame.add_argument("--bar-diameter", type=positive, required=True, metavar="M", help="round torsion bar diameter d [m]")
    frame.add_argument("--lever-width", type=positive, required=True, metavar="M", help="lever section width b [m]")
    frame.add_argument("--lever-height", type=positive, required=True, metavar="M",
                       help="lever section height h, in the force's direction [m]")
    frame.add_argument("--frames", type=positive_count, default=8, help="number of frames in parallel (8)")
    frame.add_argument("--reduced-mass", type=positive, metavar="KG", help="reduced mass m_b: gives the natural frequency")
    frame.add_argument("--frequency", type=positive, metavar="HZ",
                       help="required natural frequency: gives the bar diameter (needs --reduced-mass)")
    frame.add_argument("--json", metavar="PATH", help="write the figures as JSON")
    frame.set_defaults(command=cmd_frame)


def cmd_frame(args) -> int:
    from vibro.references import torsion_frame_design as tf

    output_file(args.json, "--json")
    try:
        frame = tf.round_bar(args.bar_length, args.lever_arm, args.bar_diameter, args.lever_width, args.lever_height)
    except ValueError as exc:
        raise VibroError(f"vibro frame: {exc}") from None
    k1, k2 = tf.moment_coefficients(frame)
    z = tf.z_coefficients(frame)
    out = {"stiffness_n_m": tf.stiffness(frame), "k1": k1, "k2": k2, "z1": z[0], "z2": z[1], "z3": z[2],
           "frames": args.frames}
    lines = [f"torsional frame: k_t = {out['stiffness_n_m']:.4g} N/m per frame (II.6), K1 = {k1:g}, K2 = {k2:.4f}, "
             f"z1 = {z[0]:.4f}, z2 = {z[1]:.4f}, z3 = {z[2]:.4f} (II.4, II.7)"]
    if args.reduced_mass:
        out["natural_frequency_hz"] = tf.natural_frequency_hz(frame, args.frames, args.reduced_mass)
        lines.append(f"  {args.frames} frames on {args.reduced_mass:g} kg: natural frequency "
                     f"{out['natural_frequency_hz']:.4g} Hz")
        if args.frequency:
            designed = tf.bar_diameter_for(frame, args.frames, args.reduced_mass, args.frequency)
            out["bar_diameter_for_frequency_m"] = (designed.bar_torsion_m4 * 32.0 / math.pi) ** 0.25
            lines.append(f"  for {args.frequency:g} Hz: bar diameter {out['bar_diameter_for_frequency_m'] * 1e3:.2f} mm "
                         f"(II.17, round bar)")
    elif args.frequency:
        raise VibroError("vibro frame: --frequency needs --reduced-mass")
    print("\n".join(lines))
    if args.json:
        write_json(args.json, out)
    return 0
