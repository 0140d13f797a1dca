"""Force models by name: registered ones, ``module:Class`` or ``file.py:Class``.

A force model is registered by one line in its package's ``pyproject.toml``, under the entry-point
group ``vibro.force_models`` (``name = "package.module:Class"``); vibro's own are registered so.
They are loaded on first use, so the core never imports a force model by name, and a package of
the user's registers its models the same way. :func:`register` adds one at run time.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
from pathlib import Path

from vibro.core.force_model import ForceModel
from vibro.errors import SceneError

GROUP = "vibro.force_models"
REGISTRY: dict[str, type[ForceModel]] = {}
_entry_points_loaded = False


def register(name: str):
    """Class decorator: make a force model available to scenes as ``name``."""

    def decorate(cls: type[ForceModel]) -> type[ForceModel]:
        REGISTRY[name] = cls
        cls.TYPE = name
        return cls

    return decorate


def registered() -> dict[str, type[ForceModel]]:
    """Every registered force model by name (the entry points loaded once)."""
    global _entry_points_loaded
    if _entry_points_loaded:
        return REGISTRY
    _entry_points_loaded = True
    for entry in importlib.metadata.entry_points(group=GROUP):
        if entry.name not in REGISTRY:
            cls = entry.load()
            cls.TYPE = entry.name
            REGISTRY[entry.name] = cls
    return REGISTRY


def lookup(kind: str, scene_dir: Path, where: str) -> type[ForceModel]:
    """The class for a scene's ``vibro.<instance>.plugin`` value.

    kind: a registered name (``electromagnet``), ``package.module:Class``, or
    ``path/to/file.py:Class`` relative to the scene's folder.
    """
    if kind in registered():
        return REGISTRY[kind]
    module_name, colon, attr = kind.partition(":")
    if not colon:
        raise SceneError(
            f"{where}: unknown force model {kind!r}; registered: {', '.join(sorted(REGISTRY))}"
            " (or give module:Class / file.py:Class)"
        )
    try:
        if module_name.endswith(".py"):
            path = (scene_dir / module_name).resolve()
            spec = importlib.util.spec_from_file_location(path.stem, path)
            if spec is None or not path.is_file():
                raise FileNotFoundError(path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
        else:
            module = importlib.import_module(module_name)
        cls = getattr(module, attr)
    except (ImportError, FileNotFoundError, AttributeError) as exc:
        raise SceneError(f"{where}: cannot load force model {kind!r}: {exc}") from None
    if not (isinstance(cls, type) and issubclass(cls, ForceModel)):
        raise SceneError(f"{where}: {kind!r} is not a ForceModel subclass")
    return cls
