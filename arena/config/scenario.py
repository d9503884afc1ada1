"""Scenario files: schema, includes, ``--set`` overrides, and the typed scenario they give.

The pipeline: read the YAML with line numbers → resolve includes (``world:`` and ``model:``
given as paths, relative to the file naming them, or as short names of shipped files:
:mod:`.resources`) → apply ``--set`` overrides → validate
against the schema composed from what is registered (drives, sensors, shapes, and the
sections services add, such as ``game:``), which builds the typed specs as it goes (defaults
filled, ``_deg`` → radians) → check the scenario as a whole (:mod:`.checks`: robots placed in
free space, the sections' own rules). The result is a :class:`ScenarioSpec`; a file that
loads builds a simulation (only a controller's own code can still fail then).

>>> spec = load_scenario_text('''
... world: {size: [4, 3]}
... robots:
...   - name: r1
...     pose: [1, 1, 90]
...     model: {shape: {type: circle, radius: 0.2},
...             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
... ''', overrides={"max_time": "5"})
>>> spec.max_time, spec.dt, round(spec.robots[0].pose.theta, 4)
(5.0, 0.01, 1.5708)
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any, Sequence

from ..errors import ConfigError
from .checks import check_behaviors, check_placement, check_sections
from .defaults import DEFAULTS
from .registry import SECTIONS
from .resources import resolve
from .robot import RobotSpec, robot_model_schema, robot_schema
from .schema import INT_LIMIT, Bool, Ctx, Field, ListOf, Mapping, Number, Str, describe
from .specs import Build, Source, dump, spec_dict
from .world import WorldSpec, world_schema
from .yamlio import YDict, load_file, loads

__all__ = ["ScenarioSpec", "RecordSpec", "scenario_schema", "robot_model_schema", "world_schema", "load_scenario",
           "load_scenario_text", "scenario_from_dict", "resolve_includes", "apply_overrides", "parse_override",
           "parse_overrides"]


@dataclass(frozen=True)
class RecordSpec:
    """What a run records: trajectory samples [Hz], their bound, and every sensor reading."""

    rate: float = DEFAULTS["record_rate"]
    max_points: int = DEFAULTS["record_max_points"]
    sensors: bool = False

    @classmethod
    def build(cls, checked: dict, source: Source) -> "RecordSpec":
        return cls(checked["rate"], checked["max_points"], checked["sensors"])

    def to_dict(self) -> dict[str, Any]:
        return spec_dict(self, _RECORD)


_RECORD = Mapping({
    "rate": Field(Number(ge=1e-3, le="10 kHz"), DEFAULTS["record_rate"], "[Hz] trajectory samples"),
    "max_points": Field(Number(integer=True, ge=16, le=10_000_000), DEFAULTS["record_max_points"]),
    "sensors": Field(Bool(), False, "record every sensor reading"),
}, name="record")


@dataclass(frozen=True, eq=False)
class ScenarioSpec:
    """A validated scenario: settings, world, robots, what to record, and the sections that
    services add (``sections["game"]``), each in the form its service's schema gives."""

    name: str
    world: WorldSpec
    robots: tuple[RobotSpec, ...] = ()
    seed: int = DEFAULTS["seed"]
    dt: float = DEFAULTS["dt"]
    max_time: float = DEFAULTS["max_time"]
    goal_tolerance: float = DEFAULTS["goal_tolerance"]
    record: RecordSpec = field(default_factory=RecordSpec)
    sections: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    description: str | None = None
    source: Source = field(default_factory=Source)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "ScenarioSpec":
        sections = {name: checked[name] for name in SECTIONS.names() if checked.get(name) is not None}
        return cls(name=checked["name"], world=checked["world"], robots=tuple(checked["robots"]),
                   seed=checked["seed"], dt=checked["dt"], max_time=checked["max_time"],
                   goal_tolerance=checked["goal_tolerance"], record=checked["record"],
                   sections=MappingProxyType(sections), description=checked["description"], source=source)

    @property
    def file(self) -> str | None:
        """The scenario's file (None for text)."""
        return None if self.source.file is None or self.source.file.startswith("<") else self.source.file

    @property
    def base_dir(self) -> Path:
        """The directory the scenario's relative paths are read from."""
        return Ctx(file=self.source.file).base_dir

    def robot(self, name: str) -> RobotSpec:
        """The robot called ``name``."""
        return next(r for r in self.robots if r.name == name)

    def with_robot(self, index: int, **changes: Any) -> "ScenarioSpec":
        """A copy with robot ``index`` changed (``controller=None``, ``pose=...``)."""
        robots = list(self.robots)
        robots[index] = replace(robots[index], **changes)
        return replace(self, robots=tuple(robots))

    def to_dict(self) -> dict[str, Any]:
        values = {"name": self.name, "description": self.description, "seed": self.seed, "dt": self.dt,
                  "max_time": self.max_time, "goal_tolerance": self.goal_tolerance, "world": self.world,
                  "robots": self.robots, "record": self.record, **self.sections}
        return dump(scenario_schema(), values)

    def __eq__(self, other: object) -> bool:
        keys = ("name", "world", "robots", "seed", "dt", "max_time", "goal_tolerance", "record", "description")
        return isinstance(other, ScenarioSpec) and all(getattr(self, k) == getattr(other, k) for k in keys) and (
            dict(self.sections) == dict(other.sections))

    __hash__ = None  # type: ignore[assignment]


def scenario_schema() -> Build:
    """The scenario schema, composed from what is registered: drives, sensors, shapes and the
    sections services add (``game``: :data:`arena.config.registry.SECTIONS`)."""
    return Build(Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "seed": Field(Number(integer=True, ge=0, le=INT_LIMIT), DEFAULTS["seed"]),
        "dt": Field(Number(ge="0.1 ms", le="0.1 s"), DEFAULTS["dt"], "[s] physics step"),
        "max_time": Field(Number(gt=0, le="1e9 s"), DEFAULTS["max_time"], "[s]"),
        "goal_tolerance": Field(Number(ge="0.1 mm", le="1 km"), DEFAULTS["goal_tolerance"], "[m]"),
        "world": Field(world_schema()),
        "robots": Field(ListOf(robot_schema(), max_len=MAX_ROBOTS), []),
        "record": Field(Build(_RECORD, RecordSpec.build), RecordSpec()),
        **{name: Field(schema, None) for name, schema in SECTIONS.schemas().items()},
    }, name="scenario"), ScenarioSpec.build)


# includes ---------------------------------------------------------------------------------------

#: robots a scenario may have (a swarm of a thousand; more is refused before any is read)
MAX_ROBOTS = 1_000

def _load_ref(container: Any, key: Any, path_text: Any, what: str, ctx_path: str,
              chain: tuple[str, ...] = (), kind: str = "worlds") -> Any:
    file = getattr(container, "file", None)
    line = container.line_of(key) if hasattr(container, "line_of") else None
    if not isinstance(path_text, str) or not path_text:
        raise ConfigError(f"expected a path to a {what} file or an inline mapping", file=file,
                          key=ctx_path, line=line, found=repr(path_text))
    base = Path(file).parent if file and not file.startswith("<") else Path.cwd()
    path = resolve(path_text, kind, base, file=file, key=ctx_path, line=line)
    if "\0" not in path_text and any(_same_file(path, f) for f in chain):
        raise ConfigError("include cycle: " + " -> ".join([*chain, str(path)]), file=file, key=ctx_path,
                          line=line)
    doc = load_file(path, named_by=(file, ctx_path, line))
    if not isinstance(doc, dict):
        raise ConfigError(f"a {what} file must hold a mapping", file=str(path), line=getattr(doc, "line", None) or 1)
    return doc


def _same_file(a: Path, b: str) -> bool:
    try:
        return a.resolve() == Path(b).resolve()
    except (OSError, RuntimeError):   # a symlink loop: not a file we have read
        return False


def resolve_includes(doc: Any, *, depth: int = 0, chain: tuple[str, ...] = ()) -> Any:
    """Replace ``world: path`` and ``robots[i].model: path`` with the files' contents.

    ``chain`` holds the files that included this one (named in an include cycle's error).
    """
    if not isinstance(doc, dict):
        return doc
    here = getattr(doc, "file", None)
    chain = (*chain, here) if here and not here.startswith("<") else chain
    if depth > 8:
        raise ConfigError("includes nested deeper than 8 files: " + " -> ".join(chain), file=here)
    world = doc.get("world")
    if isinstance(world, str):
        inc = _load_ref(doc, "world", world, "world", "world", chain, kind="worlds")
        # a scenario file names its world under `world:`; a world file is the world itself
        if "world" in inc:
            inc = resolve_includes(inc, depth=depth + 1, chain=chain)["world"]
        doc["world"] = inc
    robots = doc.get("robots")
    if isinstance(robots, list) and len(robots) <= MAX_ROBOTS:   # a longer list is refused unread
        read: dict[tuple[Any, str], Any] = {}   # a model file many robots name is read once
        for i, robot in enumerate(robots):
            if isinstance(robot, dict) and isinstance(robot.get("model"), str):
                key = (getattr(robot, "file", None), robot["model"])
                if key not in read:
                    read[key] = _load_ref(robot, "model", robot["model"], "robot model", f"robots[{i}].model",
                                          kind="robots")
                # each robot its own copy: an override of one robot's model changes only it
                robot["model"] = copy.deepcopy(read[key])
    return doc


# overrides --------------------------------------------------------------------------------------

_TOKEN = re.compile(r"([^.\[\]]+)|\[([^\]]+)\]")


def parse_override(text: str) -> tuple[str, Any]:
    """``"robots[0].pose=[1, 2, 0]"`` → ``("robots[0].pose", [1, 2, 0])`` (value parsed as YAML)."""
    if "=" not in text:
        raise ConfigError("expected key.path=value", key=f"--set {text}")
    key, _, value = text.partition("=")
    key = key.strip()
    if not key:
        raise ConfigError("expected key.path=value", key=f"--set {text}")
    return key, loads(value, file=f"<--set {key}>") if value.strip() else None


def parse_overrides(items: Sequence[str] | None) -> dict[str, Any]:
    """``["a.b=1", ...]`` (the command line's ``--set`` options) as an overrides dict.

    >>> parse_overrides(["max_time=5", "robots[0].goal=[1, 2]"])
    {'max_time': 5, 'robots[0].goal': [1, 2]}
    """
    out: dict[str, Any] = {}
    for item in items or []:
        key, value = parse_override(item)
        out[key] = value
    return out


def _tokens(key: str) -> list[str]:
    out = []
    for m in _TOKEN.finditer(key):
        out.append(m.group(1) if m.group(1) is not None else m.group(2))
    return out


def apply_overrides(doc: Any, overrides: dict[str, Any] | None) -> Any:
    """Set each ``key.path`` (``robots[0].pose``, ``robots.r1.goal``) to its value in ``doc``."""
    for key, value in (overrides or {}).items():
        if isinstance(value, str):
            value = loads(value, file=f"<--set {key}>")
        tokens = _tokens(key)
        if not tokens:
            raise ConfigError("empty override key", key=f"--set {key}")
        node = doc
        for i, tok in enumerate(tokens):
            last = i == len(tokens) - 1
            if isinstance(node, list):
                index = None
                if tok.lstrip("-").isdigit():
                    index = int(tok)
                else:  # a robot (or anything named) by its name
                    for j, item in enumerate(node):
                        if isinstance(item, dict) and item.get("name") == tok:
                            index = j
                if index is None or not -len(node) <= index < len(node):
                    raise ConfigError(f"no item {tok!r} in this list ({len(node)} items)",
                                      key=f"--set {key}")
                if last:
                    node[index] = value
                else:
                    node = node[index]
            elif isinstance(node, dict):
                if last:
                    node[tok] = value
                else:
                    if tok not in node or node[tok] is None:
                        node[tok] = YDict()
                    node = node[tok]
            else:
                raise ConfigError(f"cannot set {tok!r} inside {describe(node)}: it is not a mapping or a list",
                                  key=f"--set {key}")
    return doc


# entry points ---------------------------------------------------------------------------------

def _finish(doc: Any, file: str | None, overrides: dict[str, Any] | None) -> ScenarioSpec:
    if doc is None:
        raise ConfigError("the file is empty", file=file)
    if not isinstance(doc, dict):
        raise ConfigError("a scenario file must hold a mapping", file=file, line=getattr(doc, "line", None) or 1,
                          found=describe(doc))
    doc = resolve_includes(doc)
    try:
        doc = apply_overrides(doc, overrides)
    except ConfigError as exc:   # name the scenario the override was meant for
        if exc.file is not None:
            raise
        raise ConfigError(exc.message, file=file, key=exc.key, line=exc.line, found=exc.found) from None
    if overrides:   # an override may name a file (``robots[0].model=robots/r.yaml``): read it as the
        doc = resolve_includes(doc)   # same path in the scenario would be (relative to the scenario)
    spec: ScenarioSpec = scenario_schema().check(doc, Ctx(file=file))
    robots, names = [], {}
    for i, robot in enumerate(spec.robots):
        name = robot.name if robot.name is not None else f"r{i + 1}"
        if name in names:
            raise robot.source.child("name").error(f"duplicate robot name {name!r} (also robots[{names[name]}])")
        names[name] = i
        model = robot.model if robot.model.name is not None else replace(robot.model, name=name)
        robots.append(replace(robot, name=name, model=model))
    name = spec.name if spec.name is not None else (
        Path(file).stem if file and not file.startswith("<") else "scenario")
    spec = replace(spec, name=name, robots=tuple(robots))
    check_placement(spec.world, spec.robots)
    check_behaviors(spec)
    check_sections(spec.sections, spec)
    return spec


def load_scenario(path: str | Path, overrides: dict[str, Any] | None = None) -> ScenarioSpec:
    """Read, resolve, override, validate and check a scenario file: a path, or a shipped
    scenario's short name (``demo``, ``nav/open_01``: :mod:`arena.config.resources`)."""
    path = resolve(path, "worlds")
    return _finish(load_file(path), str(path), overrides)


def load_scenario_text(text: str, overrides: dict[str, Any] | None = None,
                       file: str = "<string>") -> ScenarioSpec:
    """Like :func:`load_scenario` for YAML text (relative paths resolve against the cwd)."""
    return _finish(loads(text, file=file), file, overrides)


def _copy_plain(value: Any) -> Any:
    """A copy of the mappings and lists of ``value``; anything else (a controller object given
    in Python) is kept as it is, not copied."""
    if isinstance(value, (dict, list)):
        out = copy.copy(value)    # a YDict/YList keeps its file and lines
        for key in (out.keys() if isinstance(out, dict) else range(len(out))):
            out[key] = _copy_plain(out[key])
        return out
    if isinstance(value, tuple):   # (x, y, heading) from Python: a list, as a file gives it
        return [_copy_plain(v) for v in value]
    return value


def scenario_from_dict(doc: dict[str, Any], overrides: dict[str, Any] | None = None,
                       file: str = "<dict>") -> ScenarioSpec:
    """Like :func:`load_scenario` for a mapping in the form of the files (``spec.to_dict()``);
    a robot's ``controller`` (or its ``class``) may also be a Controller object or class, or a
    function ``step(obs)``: the object itself is used, not a copy."""
    return _finish(_copy_plain(doc), file, overrides)
