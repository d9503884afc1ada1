"""Episode variation for the envs: ``reset(seed, options)`` changes starts, goals and worlds.

``options`` is a mapping in the form of the scenario files (poses ``[x, y, heading_deg]``):

- ``robots: {name: {pose: [x, y, deg], goal: [x, y], goals: [[x, y], ...]}}`` for any robot;
- ``pose``, ``goal``, ``goals`` alone apply to the env's own robot (the Gymnasium agent);
- ``generate: {...}`` replaces keys of the world's ``generate:`` section (obstacles drawn
  from the episode's seed, :mod:`arena.config.generate`) or adds one.

Every option is checked as the file's keys are, and the episode's robots as a file's robots
are (inside the world, off obstacles and each other): a bad option is a ``ConfigError``
naming ``options`` and the key. A key arena does not know is left alone with a warning
(wrappers and test harnesses pass options of their own).

>>> import arena
>>> spec = arena.config.load_scenario("worlds/games/race.yaml")
>>> new = episode_spec(spec, {"goal": [7, 4], "robots": {"r2": {"pose": [1.25, 1, 90]}}}, robot="r1")
>>> new.robot("r1").goal, spec.robot("r1").goal, new.robot("r2").pose.x
((7.0, 4.0), (7.2, 5.0), 1.25)
"""

from __future__ import annotations

import difflib
import warnings
from dataclasses import replace
from types import MappingProxyType
from typing import Any, Mapping

from .config.checks import check_placement
from .config.generate import GENERATE_SCHEMA, GenerateSpec
from .config.registry import SECTIONS
from .config.scenario import ScenarioSpec
from .config.schema import Ctx, Field, KeywordArgs, ListOf, Mapping as MappingSpec, Pose as PoseSpec, Vec
from .errors import ConfigError
from .geometry import Pose

__all__ = ["episode_spec", "OPTIONS"]

_ROBOT = MappingSpec({
    "pose": Field(PoseSpec(), None, "[x, y, heading_deg]"),
    "goal": Field(Vec(2), None, "[x, y]"),
    "goals": Field(ListOf(Vec(2), min_len=1), None, "[[x, y], ...] reached in order"),
}, name="robot options")

#: the keys ``reset(options=...)`` accepts
OPTIONS = MappingSpec({
    **_ROBOT.fields,
    "robots": Field(KeywordArgs(), None, "robot name -> {pose, goal, goals}"),
    "generate": Field(KeywordArgs(), None, "keys of the world's generate: section"),
}, name="reset options")


def _changes(values: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if values.get("pose") is not None:
        out["pose"] = Pose(*values["pose"])
    if values.get("goal") is not None and values.get("goals") is not None:
        raise ConfigError("give either goal or goals", key="options")
    if values.get("goal") is not None:
        out["goal"], out["goals"] = values["goal"], None
    if values.get("goals") is not None:
        out["goal"], out["goals"] = None, tuple(values["goals"])
    return out


def drawn(spec: ScenarioSpec, seed: int) -> ScenarioSpec:
    """``spec`` with the sections that draw the scenario for a seed (``randomize:``) applied
    for ``seed`` and removed, as :class:`~arena.sim.Simulation` would apply them first."""
    prepared = {}
    for name, section in spec.sections.items():
        prepare = getattr(SECTIONS.get(name), "prepare", None)
        if prepare is not None:
            spec = prepare(section, spec, seed)
            prepared[name] = True
    if not prepared:
        return spec
    return replace(spec, sections=MappingProxyType({k: v for k, v in spec.sections.items() if k not in prepared}))


def episode_spec(spec: ScenarioSpec, options: Mapping[str, Any] | None, robot: str | None = None,
                 seed: int | None = None) -> ScenarioSpec:
    """The scenario of one episode: ``spec`` with ``options`` applied (``robot`` is the
    robot that ``pose``/``goal``/``goals`` alone refer to). With ``seed``, a start or goal
    given in the options wins over one a ``randomize:`` section draws: the section is drawn
    for ``seed`` first (:func:`drawn`), then the options applied."""
    if not options:
        return spec
    ctx = Ctx(file="<reset options>", path="options")
    for key in options:
        if key not in OPTIONS.fields:
            hint = difflib.get_close_matches(str(key), list(OPTIONS.fields), n=1)
            warnings.warn(f"reset option {key!r} is not arena's: ignored" + (f" (did you mean {hint[0]!r}?)" if hint
                          else f"; arena's are {', '.join(OPTIONS.fields)}"), stacklevel=3)
    checked = OPTIONS.check({k: v for k, v in options.items() if k in OPTIONS.fields}, ctx)
    per_robot: dict[str, dict[str, Any]] = {}
    own = {k: checked[k] for k in ("pose", "goal", "goals") if checked[k] is not None}
    if own:
        if robot is None:
            raise ctx.error("pose, goal and goals alone need the env's own robot: give robots: {name: {...}}")
        per_robot[robot] = _changes(own)
    names = [r.name for r in spec.robots]
    for name, values in (checked["robots"] or {}).items():
        if name not in names:
            raise ctx.child("robots", {}).error(f"no robot named {name!r}; the scenario has: {', '.join(names)}")
        more = _ROBOT.check(values, Ctx(file=ctx.file, path=f"options.robots.{name}"))
        per_robot.setdefault(name, {}).update(_changes({k: v for k, v in more.items() if v is not None}))
    if per_robot and seed is not None:
        spec = drawn(spec, seed)
    for name, changes in per_robot.items():
        spec = spec.with_robot(names.index(name), **changes)
    if checked["generate"] is not None:
        base = spec.world.generate.to_dict() if spec.world.generate is not None else {}
        gen: GenerateSpec = GENERATE_SCHEMA.check({**base, **checked["generate"]},
                                                  Ctx(file=ctx.file, path="options.generate"))
        spec = replace(spec, world=replace(spec.world, generate=gen))
    if per_robot:
        check_placement(spec.world, spec.robots)
    return spec
