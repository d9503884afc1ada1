"""Plugin registries: what a scenario file may name, and who implements it.

Each registry maps a name as it appears in a file (a drive's ``type``, a sensor's ``type``, a
shape's ``type``, a top-level scenario section such as ``game``, an ``arena`` sub-command) to
the class that implements it and, for file formats, the schema of its keys. Plugins register
themselves with a decorator where they are defined; the scenario schema is composed from what
is registered (:func:`arena.config.scenario.scenario_schema`), so this layer never imports the
plugins, and a new drive, sensor or shape is one new module.

>>> reg = Registry("drive")
>>> @reg.register("toy", schema=None)
... class Toy: pass
>>> reg.get("toy") is Toy, Toy.type_name, reg.names()
(True, 'toy', ['toy'])
>>> reg.register("toy")(Toy)
Traceback (most recent call last):
...
ValueError: drive type 'toy' is already registered
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

from .schema import Mapping

__all__ = ["Registry", "DRIVES", "SENSORS", "SHAPES", "SECTIONS", "BEHAVIORS"]

T = TypeVar("T")


class Registry:
    """Maps a type name to a plugin class and its YAML schema; refuses duplicates."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._classes: dict[str, Any] = {}
        self._schemas: dict[str, Mapping] = {}

    def register(self, name: str, schema: Mapping | None = None) -> Callable[[T], T]:
        """A class decorator registering the class under ``name`` (with its schema)."""
        def decorate(cls: T) -> T:
            if name in self._classes:
                raise ValueError(f"{self.kind} type {name!r} is already registered")
            self._classes[name] = cls
            if schema is not None:
                self._schemas[name] = schema
            setattr(cls, "type_name", name)
            return cls
        return decorate

    def get(self, name: str) -> Any:
        return self._classes[name]

    def __contains__(self, name: str) -> bool:
        return name in self._classes

    def schemas(self) -> dict[str, Mapping]:
        return self._schemas

    def names(self) -> list[str]:
        return sorted(self._classes)


#: drive systems by ``model.drive.type`` (:mod:`arena.drives`)
DRIVES = Registry("drive")
#: sensors by ``model.sensors[i].type`` (:mod:`arena.sensors`)
SENSORS = Registry("sensor")
#: shapes of obstacles, zones and robots by their ``type`` (:mod:`arena.shapes`)
SHAPES = Registry("shape")
#: behaviours that move an obstacle or a robot without a controller, by ``behavior.type``
#: (:mod:`arena.behaviors`)
BEHAVIORS = Registry("behavior")
#: top-level scenario sections that a service adds, by their key (``game``: :mod:`arena.game`);
#: the class is built as ``cls(section, sim)`` for a simulation whose scenario has the section
SECTIONS = Registry("scenario section")
