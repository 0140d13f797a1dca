"""Checkpoints of a long run (``vibro run --checkpoint PATH``, ``vibro run --resume PATH``).

A checkpoint holds what continues the run bit for bit: MuJoCo's integration state
(``mjSTATE_INTEGRATION``: time, positions, velocities, actuator and plugin state, warm start,
controls, applied forces), every force model's own state (``ForceModel.get_state``), the record so
far (within the record's budget) and the run's scene, ``--set`` values and duration. It is a
Python pickle: load only checkpoints of your own runs.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path

import mujoco
import numpy as np

from vibro.errors import SceneError

FORMAT = 1
SPEC = mujoco.mjtState.mjSTATE_INTEGRATION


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


def save(path: str | Path, sim, record, assignments: list[str], duration_s: float) -> None:
    """Write the run's checkpoint to ``path`` (replacing it whole: a run killed while writing
    leaves the previous one)."""
    payload = {"format": FORMAT, "mujoco": mujoco.__version__, "scene": str(sim.scene.path),
               "assignments": list(assignments), "duration_s": float(duration_s), **capture(sim), "record": record}
    path = Path(path)
    part = path.with_name(path.name + ".part")
    with open(part, "wb") as out:
        pickle.dump(payload, out, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(part, path)


def read(path: str | Path) -> dict:
    """A checkpoint's contents, or a SceneError naming the file and what is wrong with it."""
    try:
        with open(path, "rb") as source:
            payload = pickle.load(source)
    except FileNotFoundError:
        raise SceneError(f"--resume {path}: no such checkpoint") from None
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError, ValueError) as exc:
        raise SceneError(f"--resume {path}: not a vibro checkpoint ({type(exc).__name__}: {exc})") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise SceneError(f"--resume {path}: not a vibro checkpoint of format {FORMAT}")
    if payload["mujoco"] != mujoco.__version__:
        raise SceneError(f"--resume {path}: written with MuJoCo {payload['mujoco']}, this is {mujoco.__version__}; "
                         "a run continues bit for bit only on the same version")
    return payload


def restore(sim, payload: dict, path: str | Path) -> None:
    """Put the checkpoint's state into a freshly built Simulation of the same scene."""
    state = payload["state"]
    if state.size != mujoco.mj_stateSize(sim.model, SPEC):
        raise SceneError(f"--resume {path}: its state does not fit {sim.scene.path} (the scene changed since)")
    names = {force.name for force in sim.scene.forces}
    if set(payload["forces"]) != names:
        raise SceneError(f"--resume {path}: its force models {sorted(payload['forces'])} are not the scene's "
                         f"{sorted(names)} (the scene changed since)")
    put_back(sim, payload)
