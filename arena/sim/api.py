"""The run API: :func:`load` and :func:`load_text` build a :class:`~arena.sim.Simulation`."""

from __future__ import annotations

import gc
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

from ..config.scenario import ScenarioSpec, load_scenario, load_scenario_text, scenario_from_dict
from .simulation import Simulation

__all__ = ["load", "load_text"]


@contextmanager
def _gc_paused() -> Iterator[None]:
    """No cyclic garbage collection while a scenario loads: reading and checking a large
    file makes hundreds of thousands of objects that all live on, and every full collection
    on the way walks them all again (half of the loading time of 10,000 obstacles). Nothing
    loaded depends on it; the collector runs again as soon as the load ends."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _is_yaml_text(text: str) -> bool:
    """Whether a string given to :func:`load` is YAML text rather than a path or a name."""
    return "\n" in text or ": " in text or text.lstrip().startswith("{")


def load(source: str | Path | dict[str, Any] | ScenarioSpec, seed: int | None = None,
         overrides: dict[str, Any] | None = None, wall_limit: float | None = None,
         controllers: bool = True) -> Simulation:
    """A :class:`Simulation` of a scenario, ready to :meth:`~Simulation.step` or
    :meth:`~Simulation.run` (raises ConfigError on bad input, naming file, line and key).

    ``source`` is a scenario file's path, a shipped scenario's short name (``"demo"``,
    ``"nav/open_01"``: ``arena list worlds``), YAML text (a string with a newline or a
    ``key: value``), a dict in the form of the files, or a :class:`ScenarioSpec`. In a dict a
    robot's ``controller`` may be a Controller object or class, or a function ``step(obs)``.
    ``overrides`` set keys as ``--set`` does (``{"robots[0].pose": [1, 2, 0]}``); ``seed``
    replaces the scenario's. ``wall_limit`` [s] bounds the wall-clock time of each controller
    call and of the run (:mod:`arena.guard`); ``controllers=False`` imports and builds no
    controller, so no user code runs (``arena validate --no-import``).

    >>> import arena
    >>> arena.load("demo", overrides={"max_time": 1}).run().sim_time
    1.0
    >>> sim = arena.load({"world": {"size": [4, 3]}, "robots": [{"pose": [1, 1.5, 0], "model": "nav_lidar",
    ...                   "controller": lambda obs: arena.Twist(0.4)}], "max_time": 1})
    >>> round(sim.run().robots["r1"].final_pose[0], 1)
    1.4
    """
    with _gc_paused():
        return _load(source, seed, overrides, wall_limit, controllers)


def _load(source: Any, seed: int | None, overrides: dict[str, Any] | None, wall_limit: float | None,
          controllers: bool) -> Simulation:
    if isinstance(source, ScenarioSpec):
        if overrides:
            raise TypeError("overrides apply when a scenario is read: give load() the file, text or dict")
        return Simulation(source, seed, wall_limit=wall_limit, controllers=controllers)
    if isinstance(source, dict):
        return Simulation(scenario_from_dict(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)
    if isinstance(source, str) and _is_yaml_text(source):
        return Simulation(load_scenario_text(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)
    if not isinstance(source, (str, Path)):
        raise TypeError(f"load() takes a path, a shipped scenario's name, YAML text, a dict or a ScenarioSpec, "
                        f"not {type(source).__name__}")
    return Simulation(load_scenario(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)


def load_text(text: str, seed: int | None = None, overrides: dict[str, Any] | None = None,
              file: str = "<string>") -> Simulation:
    """Like :func:`load` for YAML text."""
    with _gc_paused():
        return Simulation(load_scenario_text(text, overrides, file=file), seed)
