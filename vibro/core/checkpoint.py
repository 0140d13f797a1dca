"""Checkpoints of a long run (``vibro run --checkpoint PATH``, ``vibro run --resume PATH``).

A checkpoint holds what continues the run bit for bit: MuJoCo's integration state
(``mjSTATE_INTEGRATION``: time, positions, velocities, actuator and plugin state, warm start,
controls, applied forces), every force model's own state (``ForceModel.get_state``), the record so
far (within the record's budget), the run's scene, ``--set`` values and duration, and what the
run was made of (:func:`made_of`: every parameter's value and the compiled model's arrays).

The file is a fixed-size header -- ``MAGIC``, then a JSON line with the format, the MuJoCo
version, the payload's length and the SHA-256 of the payload and those fields -- followed by
the payload, a Python pickle. :func:`read` checks the header and the checksum before it unpickles
anything: a damaged, cut or foreign file is refused, never half read. Load only checkpoints of
your own runs.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
import pickle
from pathlib import Path

import mujoco
import numpy as np

from vibro.errors import SceneError, VibroError

FORMAT = 2
MAGIC = b"VIBRO-CHECKPOINT\n"
HEADER_BYTES = 512   # MAGIC and the header's JSON line, padded with spaces to this length
SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
_CHUNK = 1 << 20
#: Model arrays left out of :func:`made_of`: names and paths (not physics), the custom numbers and
#: texts (the parameters, compared by name), the engine plugins' config (the bulk load's parameters)
#: and what only draws the scene (colours, materials, textures, lights, cameras).
_NOT_COMPARED = ("name_", "names", "paths", "text_", "numeric_", "tuple_", "plugin_attr", "mat_", "tex_",
                 "light_", "cam_", "skin_", "geom_rgba", "site_rgba", "tendon_rgba", "flex_rgba", "geom_matid",
                 "site_matid", "tendon_matid", "flex_matid", "mesh_texcoord", "mesh_normal")
#: model-array prefix -> the kind of element its rows are and the model's count of them, to name them
_ELEMENTS = {"body_": (mujoco.mjtObj.mjOBJ_BODY, "nbody"), "jnt_": (mujoco.mjtObj.mjOBJ_JOINT, "njnt"),
             "geom_": (mujoco.mjtObj.mjOBJ_GEOM, "ngeom"), "site_": (mujoco.mjtObj.mjOBJ_SITE, "nsite"),
             "mesh_": (mujoco.mjtObj.mjOBJ_MESH, "nmesh"), "hfield_": (mujoco.mjtObj.mjOBJ_HFIELD, "nhfield"),
             "pair_": (mujoco.mjtObj.mjOBJ_PAIR, "npair"), "eq_": (mujoco.mjtObj.mjOBJ_EQUALITY, "neq"),
             "tendon_": (mujoco.mjtObj.mjOBJ_TENDON, "ntendon"), "actuator_": (mujoco.mjtObj.mjOBJ_ACTUATOR, "nu"),
             "sensor_": (mujoco.mjtObj.mjOBJ_SENSOR, "nsensor"), "key_": (mujoco.mjtObj.mjOBJ_KEY, "nkey"),
             "flex_": (mujoco.mjtObj.mjOBJ_FLEX, "nflex")}
_MODEL_LINES = 12   # model arrays listed one by one in a difference; the rest by name


def capture(sim) -> dict:
    """What continues the run: MuJoCo's integration state and every force model's own state."""
    state = np.empty(mujoco.mj_stateSize(sim.model, SPEC))
    mujoco.mj_getState(sim.model, sim.data, state, SPEC)
    return {"state": state, "forces": {force.name: force.get_state() for force in sim.scene.forces}}


def put_back(sim, captured: dict) -> None:
    """Return the run to what :func:`capture` took (the same Simulation, or one of the same scene)."""
    mujoco.mj_setState(sim.model, sim.data, captured["state"], SPEC)   # the next mj_step1 computes the rest
    for force in sim.scene.forces:
        force.set_state(captured["forces"][force.name])


def made_of(sim) -> dict:
    """What a run is made of, taken from a freshly built Simulation: every parameter's value
    (``sim.*``, ``machine.*``, ``exposure.*`` and each force model's, from the scene or ``--set``)
    and the compiled model's physical arrays and options."""
    scene = sim.scene
    values = {}
    for group, resolved in (("sim", scene.sim), ("machine", scene.machine), ("exposure", scene.exposure)):
        values.update({f"{group}.{key}": value for key, value in resolved.items()})
    for force in scene.forces:
        values.update({f"{force.name}.{key}": value for key, value in force.p.items()})
    model = sim.model
    arrays = {key: np.array(getattr(model, key)) for key in dir(model)
              if not key.startswith(("_",) + _NOT_COMPARED) and isinstance(getattr(model, key), np.ndarray)}
    for key in dir(model.opt):
        value = getattr(model.opt, key)
        if not key.startswith("_") and isinstance(value, (int, float, np.ndarray)):
            arrays[f"opt.{key}"] = np.array(value)
    return {"params": copy.deepcopy(values), "model": arrays}


def differences(then: dict, now: dict, model: mujoco.MjModel) -> list[tuple[str, str, str]]:
    """(name, value in the checkpoint, value now) of each parameter and model array that differ
    between two :func:`made_of`; ``model`` (the one now) names the elements."""
    rows = []
    for name in sorted(set(then["params"]) | set(now["params"])):
        old, new = then["params"].get(name, _ABSENT), now["params"].get(name, _ABSENT)
        if not _same(old, new):
            rows.append((name, _text(old), _text(new)))
    changed = [key for key in sorted(set(then["model"]) | set(now["model"]))
               if not _same(then["model"].get(key, _ABSENT), now["model"].get(key, _ABSENT))]
    for key in changed[:_MODEL_LINES]:
        rows.extend(_array_rows(key, then["model"].get(key, _ABSENT), now["model"].get(key, _ABSENT), model))
    if len(changed) > _MODEL_LINES:
        rest = changed[_MODEL_LINES:]
        rows.append((f"model: {len(rest)} more arrays", "", ", ".join(rest)))
    return rows


def save(path: str | Path, sim, record, assignments: list[str], duration_s: float, made: dict) -> None:
    """Write the run's checkpoint to ``path`` (replacing it whole: a run killed while writing
    leaves the previous one). ``made``: :func:`made_of` of the run's Simulation when it was built."""
    payload = {"scene": str(sim.scene.path), "assignments": list(assignments), "duration_s": float(duration_s),
               **capture(sim), "record": record, "made_of": made}
    path = Path(path)
    part = path.with_name(path.name + ".part")
    digest = hashlib.sha256()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(part, "wb") as out:
            out.write(b" " * HEADER_BYTES)
            pickle.dump(payload, _Hashing(out, digest), protocol=pickle.HIGHEST_PROTOCOL)
            fields = {"format": FORMAT, "mujoco": mujoco.__version__, "bytes": out.tell() - HEADER_BYTES}
            digest.update(_canonical(fields))
            out.seek(0)
            out.write(_header(fields, digest.hexdigest()))
            out.flush()
            os.fsync(out.fileno())
        os.replace(part, path)
    except OSError as exc:
        raise VibroError(f"--checkpoint {path}: cannot be written ({exc.strerror or exc}); "
                         "the run stopped here") from None


def read(path: str | Path) -> dict:
    """A checkpoint's contents, or a SceneError naming the file and what is wrong with it:
    missing, empty, not a checkpoint, of an earlier format, cut short, damaged (its checksum),
    of another MuJoCo version."""
    where = f"--resume {path}"
    try:
        source = open(path, "rb")
    except FileNotFoundError:
        raise SceneError(f"{where}: no such checkpoint") from None
    except IsADirectoryError:
        raise SceneError(f"{where}: is a directory, not a checkpoint") from None
    except OSError as exc:
        raise SceneError(f"{where}: cannot be read ({exc.strerror or exc})") from None
    with source:
        try:
            size = os.fstat(source.fileno()).st_size
            head = source.read(HEADER_BYTES)
            fields = _checked_header(head, size, where)
            digest = hashlib.sha256()
            for chunk in iter(lambda: source.read(_CHUNK), b""):
                digest.update(chunk)
            digest.update(_canonical({key: fields[key] for key in ("format", "mujoco", "bytes")}))
            if digest.hexdigest() != fields["sha256"]:
                raise SceneError(f"{where}: damaged: its SHA-256 checksum does not match its content (bytes changed "
                                 "since it was written); it is not resumed, run the scene again")
            if fields["mujoco"] != mujoco.__version__:
                raise SceneError(f"{where}: written with MuJoCo {fields['mujoco']}, this is {mujoco.__version__}; "
                                 "a run continues bit for bit only on the same version")
            source.seek(HEADER_BYTES)
            payload = pickle.load(source)
        except OSError as exc:
            raise SceneError(f"{where}: cannot be read ({exc.strerror or exc})") from None
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError, ValueError,
                TypeError) as exc:   # its checksum held: written by a vibro whose classes have changed since
            raise SceneError(f"{where}: its content cannot be read by this vibro ({type(exc).__name__}: {exc})") \
                from None
    keys = ("scene", "assignments", "duration_s", "state", "forces", "record", "made_of")
    if not isinstance(payload, dict) or any(key not in payload for key in keys):
        raise SceneError(f"{where}: not a vibro checkpoint of format {FORMAT} (its content lacks "
                         f"{', '.join(k for k in keys if not isinstance(payload, dict) or k not in payload)})")
    return payload


def restore(sim, payload: dict, path: str | Path, retune: bool = False) -> None:
    """Put the checkpoint's state into a freshly built Simulation of the same scene. ``retune``:
    the force models whose parameters the scene has changed since take their values now
    (``ForceModel.retune``, keeping their state), not the checkpoint's."""
    check_fit(sim, payload, path)
    now = {force.name: copy.deepcopy(force.p) for force in sim.scene.forces}
    put_back(sim, payload)
    if retune:
        for force in sim.scene.forces:
            if not _same(force.p, now[force.name]):
                force.retune(sim.model, sim.data, now[force.name])


def check_fit(sim, payload: dict, path: str | Path) -> None:
    """A SceneError unless the checkpoint's state fits the Simulation: the same size of MuJoCo
    state and the same force models (else it is another scene, changed or not)."""
    state = payload["state"]
    if state.size != mujoco.mj_stateSize(sim.model, SPEC):
        raise SceneError(f"--resume {path}: its state ({state.size} numbers) does not fit {sim.scene.path} "
                         f"({mujoco.mj_stateSize(sim.model, SPEC)}): the scene's bodies, joints or particles "
                         "changed since")
    names = {force.name for force in sim.scene.forces}
    if set(payload["forces"]) != names:
        raise SceneError(f"--resume {path}: its force models {sorted(payload['forces'])} are not the scene's "
                         f"{sorted(names)} (the scene changed since)")


# -- the file ------------------------------------------------------------------------------------
class _Hashing:
    """A file for pickle.dump that hashes what it writes."""

    def __init__(self, out, digest):
        self.out, self.digest = out, digest

    def write(self, data) -> int:
        self.digest.update(data)
        return self.out.write(data)


def _canonical(fields: dict) -> bytes:
    return json.dumps(fields, sort_keys=True, separators=(",", ":")).encode()


def _header(fields: dict, sha256: str) -> bytes:
    line = json.dumps({**fields, "sha256": sha256}, sort_keys=True).encode()
    head = MAGIC + line
    if len(head) + 1 > HEADER_BYTES:
        raise ValueError(f"checkpoint header of {len(head)} bytes does not fit {HEADER_BYTES}")
    return head + b" " * (HEADER_BYTES - len(head) - 1) + b"\n"


def _checked_header(head: bytes, size: int, where: str) -> dict:
    """The header's fields, or a SceneError saying what is wrong with the file."""
    if size == 0:
        raise SceneError(f"{where}: is empty (0 bytes), not a vibro checkpoint")
    if not head.startswith(MAGIC):
        if head[:2] == b"\x80\x05" and b"format" in head:
            raise SceneError(f"{where}: a checkpoint of an earlier vibro (format 1, without a checksum): it cannot "
                             f"be checked for damage and is not resumed; run the scene again with --checkpoint")
        raise SceneError(f"{where}: not a vibro checkpoint (it does not begin with {MAGIC.strip().decode()})")
    if len(head) < HEADER_BYTES:
        raise SceneError(f"{where}: cut short within its header ({size} bytes); it is not resumed")
    try:
        fields = json.loads(head[len(MAGIC):].decode("ascii"))
    except (UnicodeDecodeError, ValueError):
        fields = None
    kinds = {"format": int, "mujoco": str, "bytes": int, "sha256": str}
    if not isinstance(fields, dict) or any(not isinstance(fields.get(k), t) for k, t in kinds.items()):
        raise SceneError(f"{where}: damaged: its header cannot be read; it is not resumed")
    if fields["format"] != FORMAT:
        raise SceneError(f"{where}: a checkpoint of format {fields['format']}; this vibro reads format {FORMAT}")
    if size - HEADER_BYTES != fields["bytes"]:
        raise SceneError(f"{where}: {'cut short' if size - HEADER_BYTES < fields['bytes'] else 'damaged'}: it holds "
                         f"{size - HEADER_BYTES} bytes after its header, which says {fields['bytes']}; "
                         "it is not resumed")
    return fields


# -- differences -----------------------------------------------------------------------------------
_ABSENT = object()


def _same(old, new) -> bool:
    if old is _ABSENT or new is _ABSENT:
        return old is new
    if isinstance(old, np.ndarray) or isinstance(new, np.ndarray):
        old, new = np.asarray(old), np.asarray(new)
        return old.shape == new.shape and old.dtype == new.dtype and \
            bool(np.array_equal(old, new, equal_nan=old.dtype.kind in "fc"))
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() == new.keys() and all(_same(old[k], new[k]) for k in old)
    if isinstance(old, (list, tuple)) and isinstance(new, (list, tuple)):
        return len(old) == len(new) and all(_same(a, b) for a, b in zip(old, new))
    numbers = (int, float, np.integer, np.floating)
    if isinstance(old, numbers) and isinstance(new, numbers) and not isinstance(old, bool) \
            and not isinstance(new, bool):
        return bool(old == new) or (old != old and new != new)   # 230 and 230.0 alike; NaN and NaN
    return type(old) is type(new) and bool(old == new)


def _text(value) -> str:
    if value is _ABSENT:
        return "(none)"
    if isinstance(value, (float, np.floating)):
        return f"{value:.10g}"
    if isinstance(value, np.ndarray):
        return " ".join(_text(v) for v in value.ravel()[:8]) + (" ..." if value.size > 8 else "")
    return str(value)


def _array_rows(key: str, old, new, model: mujoco.MjModel) -> list[tuple[str, str, str]]:
    """The rows of one model array that differ, each named after its element; at most 3, then a count."""
    name = f"model {key}"
    if old is _ABSENT or new is _ABSENT or old.shape != new.shape or old.dtype != new.dtype:
        shape = lambda a: "(none)" if a is _ABSENT else f"{a.shape[0] if a.ndim else 1} entries"  # noqa: E731
        return [(name, shape(old), shape(new))]
    if old.ndim == 0:
        return [(name, _text(old), _text(new))]
    rows = np.flatnonzero([not _same(a, b) for a, b in zip(old, new)])
    out = [(f"{name}[{_element(key, int(i), model)}]", _text(old[i]), _text(new[i])) for i in rows[:3]]
    if len(rows) > 3:
        out.append((f"{name}: {len(rows) - 3} more entries", "", ""))
    return out


def _element(key: str, index: int, model: mujoco.MjModel) -> str:
    """The element a row of a model array belongs to, by name where it has one, else its index."""
    rows = len(getattr(model, key)) if hasattr(model, key) else -1
    if key.startswith("dof_") and rows == model.nv:
        key, index, rows = "jnt_", int(model.dof_jntid[index]), model.njnt
    kind, count = next((e for prefix, e in _ELEMENTS.items() if key.startswith(prefix)), (None, ""))
    label = mujoco.mj_id2name(model, kind, index) if kind is not None and rows == getattr(model, count) else None
    return f"{label!r}" if label else str(index)
