"""What a scene contains: bodies, elastic elements, force models and their parameters."""

from __future__ import annotations

import mujoco
import numpy as np

from vibro.core.scene import BUILTIN, Scene

_JOINT_UNITS = {mujoco.mjtJoint.mjJNT_SLIDE: ("N/m", "N s/m"), mujoco.mjtJoint.mjJNT_HINGE: ("N m/rad", "N m s/rad")}


def describe(scene: Scene) -> dict:
    """JSON-ready inventory of the scene; parameter names are those ``--set`` accepts."""
    m = scene.model
    return {
        "scene": str(scene.path),
        "timestep_s": float(m.opt.timestep),
        "integrator": mujoco.mjtIntegrator(m.opt.integrator).name.removeprefix("mjINT_"),
        "bodies": [_body(m, b) for b in range(1, m.nbody)],
        "joint_springs": [_joint(m, j) for j in range(m.njnt) if m.jnt_stiffness[j] > 0 or m.dof_damping[m.jnt_dofadr[j]] > 0],
        "tendon_springs": [_tendon(m, t) for t in range(m.ntendon)],
        "force_models": [_force(f) for f in scene.forces],
        "run_parameters": {ns: {p.name: {"value": _value(scene, ns, p), "unit": p.unit, "doc": p.doc} for p in table}
                           for ns, table in BUILTIN.items()},
    }


def _body(m: mujoco.MjModel, b: int) -> dict:
    return {"name": m.body(b).name, "mass_kg": float(m.body_mass[b]),
            "parent": m.body(int(m.body_parentid[b])).name or "world",
            "joints": int(m.body_jntnum[b]), "inertia_kg_m2": [float(v) for v in m.body_inertia[b]]}


def _joint(m: mujoco.MjModel, j: int) -> dict:
    kind = mujoco.mjtJoint(m.jnt_type[j])
    units = _JOINT_UNITS.get(kind, ("-", "-"))
    return {"name": m.joint(j).name, "body": m.body(int(m.jnt_bodyid[j])).name, "type": kind.name.removeprefix("mjJNT_").lower(),
            "axis": [float(v) for v in m.jnt_axis[j]], "stiffness": float(m.jnt_stiffness[j]), "stiffness_unit": units[0],
            "damping": float(m.dof_damping[m.jnt_dofadr[j]]), "damping_unit": units[1],
            "stiffness_polynomial": [float(v) for v in m.jnt_stiffnesspoly[j]], "yield": float(m.jnt_springyield[j])}


def _tendon(m: mujoco.MjModel, t: int) -> dict:
    rest = m.tendon_lengthspring[t]
    return {"name": m.tendon(t).name, "stiffness_n_m": float(m.tendon_stiffness[t]),
            "damping_n_s_m": float(m.tendon_damping[t]), "rest_length_m": [float(v) for v in np.atleast_1d(rest)],
            "stiffness_polynomial": [float(v) for v in m.tendon_stiffnesspoly[t]],
            "yield_m": float(m.tendon_springyield[t])}


def _force(force) -> dict:
    return {"name": force.name, "model": getattr(type(force), "TYPE", type(force).__name__),
            "parameters": {p.name: {"value": force.p[p.name], "unit": p.unit, "doc": p.doc} for p in force.PARAMS}}


def _value(scene: Scene, namespace: str, param) -> object:
    return {"sim": scene.sim, "machine": scene.machine, "exposure": scene.exposure}[namespace][param.name]


def _nonlinear(poly: list[float], yield_: float, unit: str) -> str:
    """The nonlinear and elasto-plastic parts of a spring, for the text inventory."""
    text = ""
    if any(poly):
        text += f", + {poly[0]:.4g} x^2 + {poly[1]:.4g} x^3"
    if yield_ > 0:
        text += f", slips beyond {yield_:.4g}" + (f" {unit}" if unit else "")
    return text


def format_text(info: dict) -> str:
    """The inventory as a few aligned lines for a terminal."""
    lines = [f"scene {info['scene']}  (timestep {info['timestep_s']:g} s, {info['integrator']})", "bodies:"]
    machine = [b for b in info["bodies"] if not b["name"].startswith("load/")]
    particles = [b for b in info["bodies"] if b["name"].startswith("load/")]
    lines += [f"  {b['name']:<20} {b['mass_kg']:9.3f} kg  in {b['parent']}, {b['joints']} joints" for b in machine]
    if particles:
        masses = [b["mass_kg"] for b in particles]
        lines.append(f"  load/*: {len(particles)} particles, {sum(masses):.4g} kg in all "
                     f"({min(masses) * 1e3:.3g}-{max(masses) * 1e3:.3g} g each)")
    lines.append("elastic elements:")
    lines += [f"  tendon {t['name']:<16} k = {t['stiffness_n_m']:.6g} N/m, c = {t['damping_n_s_m']:.4g} N s/m, "
              f"rest length {t['rest_length_m'][0]:.4g} m" + _nonlinear(t["stiffness_polynomial"], t["yield_m"], "m")
              for t in info["tendon_springs"]]
    lines += [f"  joint  {j['name']:<16} ({j['type']} in {j['body']}) k = {j['stiffness']:.6g} {j['stiffness_unit']}, "
              f"c = {j['damping']:.4g} {j['damping_unit']}" + _nonlinear(j["stiffness_polynomial"], j["yield"], "")
              for j in info["joint_springs"]]
    for force in info["force_models"]:
        lines.append(f"force model {force['name']} ({force['model']}); --set {force['name']}.NAME=VALUE:")
        lines += _params(force["name"], force["parameters"])
    for namespace, table in info["run_parameters"].items():
        lines.append(f"{namespace} parameters:")
        lines += _params(namespace, table)
    return "\n".join(lines)


def _params(prefix: str, table: dict) -> list[str]:
    return [f"  {prefix + '.' + name:<34} = {_shown(entry['value']):<12} [{entry['unit']}]  {entry['doc']}"
            for name, entry in table.items()]


def _shown(value) -> str:
    """A value as typed on the command line: vectors as numbers separated by spaces."""
    if isinstance(value, (list, tuple, np.ndarray)):
        return '"' + " ".join(f"{float(v):g}" for v in value) + '"'
    return f"{value:g}" if isinstance(value, float) else str(value)
