"""Force models by name: built-ins, ``module:Class`` or ``file.py:Class``."""

from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path

from vibro.plugins.base import ForceModel
from vibro.errors import SceneError

REGISTRY: dict[str, type[ForceModel]] = {}


def register(name: str):
    """Class decorator: make a force model available to scenes as ``name``."""

    def decorate(cls: type[ForceModel]) -> type[ForceModel]:
        REGISTRY[name] = cls
        cls.TYPE = name
        return cls

    return decorate


def lookup(kind: str, scene_dir: Path, where: str) -> type[ForceModel]:
    """The class for a scene's ``vibro.<instance>.plugin`` value.

    kind: a registered name (``electromagnet``), ``package.module:Class``, or
    ``path/to/file.py:Class`` relative to the scene's folder.
    """
    if kind in REGISTRY:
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
