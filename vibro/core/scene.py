"""Load a scene: MJCF file + ``vibro.*`` parameters -> compiled model and bound force models."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco

from vibro.core import interruptible, mjcf_values, params, registry
from vibro.core.damping import apply_psi
from vibro.errors import SceneError
from vibro.core.params import Param

from vibro.core.force_model import ForceModel

#: Parameters of the run itself (``--set sim.timestep_s=5e-5``).
SIM_PARAMS = (
    Param("timestep_s", "s", "integration time step (default: the scene's <option timestep>)", 0.0, minimum=0.0),
    Param("duration_s", "s", "simulated time when --duration is not given", 2.0, minimum=0.0, exclusive=True),
    Param("solver", "-", "constraint solver (default: the scene's <option solver>)", "scene",
          choices=("scene", "Newton", "CG", "PGS")),
    Param("iterations", "-", "most solver iterations per step; 0: the scene's <option iterations>", 0.0, minimum=0.0,
          integer=True, maximum=1e6),
    Param("cone", "-", "friction cone (default: the scene's <option cone>)", "scene",
          choices=("scene", "pyramidal", "elliptic")),
    Param("integrator", "-", "integrator (default: the scene's <option integrator>)", "scene",
          choices=("scene", "Euler", "implicitfast", "implicit", "RK4")),
    Param("midphase", "-", "MuJoCo's midphase (geom BVH of multi-geom bodies; default: the scene's flag)",
          "scene", choices=("scene", "enable", "disable")),
    Param("initial_offset", "m, rad", "added to joints' start positions, 'JOINT:VALUE' or 'JOINT:INDEX:VALUE' "
          "separated by spaces (a free decay from a displacement); none: 'none'", "none", text=True),
    Param("initial_velocity", "m/s, rad/s", "added to joints' start velocities, 'JOINT:VALUE' or "
          "'JOINT:INDEX:VALUE' separated by spaces (a free decay from a kick); none: 'none'", "none", text=True),
)
#: Which bodies and exciter the feeder summary talks about (``vibro.machine.*``).
MACHINE_PARAMS = (
    Param("trough", "-", "body of the working member (trough)", "trough", text=True),
    Param("reactive_mass", "-", "body of the reactive mass", "reactive_mass", text=True),
    Param("exciter", "-", "force model instance that drives the machine", "magnet", text=True),
    Param("psi", "-", "the sources' damping coefficient of the working mode; 0: the scene's dampers", 0.0,
          minimum=0.0),
    Param("psi_reading", "-", "how psi is read: absorption (4 pi zeta) | decrement (2 pi zeta) | zeta",
          "absorption", choices=("absorption", "decrement", "zeta")),
    Param("springs", "-", "tendons of the elastic system that take the damping of machine.psi",
          "spring1 spring2 spring3 spring4", text=True),
)
#: How a hand-arm run is evaluated (``vibro.exposure.*``, ISO 5349-1).
EXPOSURE_PARAMS = (
    Param("hours", "h", "daily exposure time for A(8)", 8.0, minimum=0.0),
    Param("from_s", "s", "start of the evaluated part of the run (after the start-up)", 0.5, minimum=0.0),
)
BUILTIN = {"sim": SIM_PARAMS, "machine": MACHINE_PARAMS, "exposure": EXPOSURE_PARAMS}


@dataclass
class Scene:
    """A compiled scene ready to simulate."""

    path: Path
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    forces: list[ForceModel]
    sim: dict
    machine: dict
    overrides: dict[str, str] = field(default_factory=dict)
    exposure: dict = field(default_factory=dict)

    def force(self, name: str) -> ForceModel | None:
        return next((f for f in self.forces if f.name == name), None)


# tinyxml2's error names, in words a user can act on
_XML_ERRORS = {
    "XML_ERROR_MISMATCHED_ELEMENT": "a closing tag does not match the element it closes (or one is missing)",
    "XML_ERROR_PARSING_ELEMENT": "an element is malformed (a stray character, an unquoted value, a missing '>')",
    "XML_ERROR_PARSING_ATTRIBUTE": "an attribute is malformed (it needs name=\"value\")",
    "XML_ERROR_PARSING_TEXT": "text outside the elements is malformed (a bare '&' or '<'?)",
    "XML_ERROR_EMPTY_DOCUMENT": "the file is empty",
    "XML_ERROR_PARSING": "the file is not well-formed XML",
    "XML_ERROR_PARSING_COMMENT": "a comment is not closed with -->",
    "XML_ERROR_PARSING_DECLARATION": "the <?xml ...?> declaration is malformed",
}


def read_spec(path: str | Path) -> mujoco.MjSpec:
    """Parse an MJCF file into an MjSpec, or raise a SceneError naming the file."""
    path = Path(path)
    if path.is_dir():
        raise SceneError(f"{path}: is a directory, not a scene file (an MJCF .xml file)")
    if not path.is_file():
        raise SceneError(f"{path}: no such scene file")
    try:
        return mujoco.MjSpec.from_file(str(path))
    except Exception as exc:  # mujoco raises ValueError with the XML parser's message
        raise SceneError(f"{path}: not a valid MJCF scene: {_explain_xml(str(exc))}") from None


def _explain_xml(message: str) -> str:
    """MuJoCo's message, with tinyxml2's error code said in words and its line number first."""
    import re

    code = re.search(r"Error=(XML_\w+)", message)
    line = re.search(r"Line number=(\d+)", message)
    if not code:
        return message
    words = _XML_ERRORS.get(code.group(1), code.group(1).lower().replace("_", " "))
    return (f"line {line.group(1)}: " if line else "") + f"{words} ({message.strip()})"


def declared(spec: mujoco.MjSpec, path: Path) -> dict[str, type[ForceModel]]:
    """Force-model classes of the instances the scene declares."""
    classes = {}
    for name, kind in params.instances(spec).items():
        where = f"{path}: <text name=\"vibro.{name}.plugin\" data=\"{kind}\">"
        if name in BUILTIN:
            raise SceneError(f"{where}: {name!r} is reserved for vibro's own parameters")
        classes[name] = registry.lookup(kind, path.parent, where)
    return classes


def _check_namespaces(spec: mujoco.MjSpec, path: Path, classes: dict) -> None:
    for full, (kind, _value) in params.scene_entries(spec).items():
        owner = full[len(params.PREFIX):].split(".")[0]
        if owner not in classes and owner not in BUILTIN:
            raise SceneError(
                f"{path}: <{kind} name=\"{full}\">: no force model {owner!r} is declared "
                f"(add <text name=\"vibro.{owner}.plugin\" data=\"...\"/>)"
            )


def declaration(classes: dict, instance: str, name: str, where: str, path: Path) -> Param:
    """The declaration of ``instance.name`` (a force model's parameter or vibro's own, sim.*,
    machine.*, exposure.*), or a SceneError naming what the scene has."""
    if instance in BUILTIN:
        table = BUILTIN[instance]
    elif instance in classes:
        table = classes[instance].PARAMS
    else:
        known = sorted(set(classes) | set(BUILTIN))
        raise SceneError(f"{where}: {path} has no {instance!r}; it has: {', '.join(known)}")
    param = next((p for p in table if p.name == name), None)
    if param is None:
        raise SceneError(f"{where}: {instance!r} in {path} has no parameter {name!r}; "
                         f"known: {', '.join(p.name for p in table)}")
    return param


def apply_overrides(spec: mujoco.MjSpec, path: Path, classes: dict, assignments: list[str],
                    source: str = "--set") -> dict[str, str]:
    """Write ``--set NAME=VALUE`` assignments into the spec, checking each against the declarations
    (``source`` begins the messages: ``--set``, or a study file's key)."""
    applied = {}
    for text in assignments:
        instance, name, value = params.parse_assignment(text)
        if instance == mjcf_values.NAMESPACE:
            mjcf_values.set_in_spec(spec, name, value, f"{source} {text}: {path}")
            applied[f"{instance}.{name}"] = value
            continue
        param = declaration(classes, instance, name, f"{source} {text}", path)
        params.write(spec, instance, param, param.check(value, f"{source} {text}: {path}"))
        applied[f"{instance}.{name}"] = value
    return applied


def load(path: str | Path, assignments: list[str] | None = None) -> Scene:
    """Read, override, configure and compile a scene file."""
    return from_spec(read_spec(path), path, assignments)


def from_spec(spec: mujoco.MjSpec, path: str | Path, assignments: list[str] | None = None) -> Scene:
    """Override, configure and compile a scene given as an MjSpec (``path`` names it in messages)."""
    path = Path(path)
    classes = declared(spec, path)
    _check_namespaces(spec, path, classes)
    applied = apply_overrides(spec, path, classes, assignments or [])
    mjcf = [f"{k}={v}" for k, v in applied.items() if k.startswith(mjcf_values.NAMESPACE + ".")]
    if mjcf:   # an MJCF value MuJoCo refuses: say so now, not from whichever force model compiles first
        try:
            spec.compile()
        except Exception as exc:
            raise SceneError(f"--set {' '.join(mjcf)}: {path}: MuJoCo cannot compile the scene with it: "
                             f"{str(exc).strip()}") from None
    sim = params.resolve(spec, "sim", SIM_PARAMS, str(path))
    machine = params.resolve(spec, "machine", MACHINE_PARAMS, str(path))
    exposure = params.resolve(spec, "exposure", EXPOSURE_PARAMS, str(path))
    forces = [cls(name, params.resolve(spec, name, cls.PARAMS, str(path)), str(path))
              for name, cls in classes.items()]
    for force in forces:
        force.assigned = frozenset(key.split(".", 1)[1] for key in applied if key.startswith(f"{force.name}."))
    if sim["timestep_s"] > 0:   # before the force models compile copies (the particle engine checks it)
        spec.option.timestep = sim["timestep_s"]
    for force in sorted(forces, key=lambda f: f.SETS_INITIAL_STATE):  # a bulk load sees the finished machine
        try:
            force.configure(spec)
        except SceneError:
            raise
        except Exception as exc:
            raise SceneError(f"{path}: {force.name!r}: cannot set up the scene: {exc}") from None
    apply_psi(spec, machine, path)
    try:
        model = interruptible.call(spec.compile)   # seconds for a bed of thousands of bodies: Ctrl-C answered
    except Exception as exc:
        raise SceneError(f"{path}: MuJoCo cannot compile the scene: {exc}") from None
    if sim["timestep_s"] > 0:
        model.opt.timestep = sim["timestep_s"]
    if sim["solver"] != "scene":
        model.opt.solver = getattr(mujoco.mjtSolver, f"mjSOL_{sim['solver'].upper()}")
    if sim["cone"] != "scene":
        model.opt.cone = getattr(mujoco.mjtCone, f"mjCONE_{sim['cone'].upper()}")
    if sim["iterations"] > 0:
        model.opt.iterations = int(sim["iterations"])
    if sim["integrator"] != "scene":
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{sim['integrator'].upper()}")
    if sim["midphase"] == "disable":
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_MIDPHASE
    elif sim["midphase"] == "enable":
        model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
    return Scene(path, spec, model, forces, sim, machine, applied, exposure)
