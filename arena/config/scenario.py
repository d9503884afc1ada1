"""Scenario, world and robot-model files: schema, includes and ``--set`` overrides.

The pipeline (DESIGN §2): read the YAML with line numbers → resolve includes (``world:``
and ``model:`` given as paths, relative to the file naming them) → apply ``--set``
overrides → validate against the schema (defaults filled, ``_deg`` → radians). The result
is a plain nested dict; :func:`arena.load` then builds the world and robots from it.

>>> cfg = load_scenario_text('''
... world: {size: [4, 3]}
... robots:
...   - name: r1
...     pose: [1, 1, 90]
...     model: {shape: {type: circle, radius: 0.2},
...             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
... ''', overrides={"max_time": "5"})
>>> cfg["max_time"], cfg["dt"], round(cfg["robots"][0]["pose"][2], 4)
(5.0, 0.01, 1.5708)
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Sequence

from ..errors import ConfigError
from .defaults import DEFAULTS
from .maps import MAP_SCHEMA
from .registry import DRIVES, SECTIONS, SENSORS, SHAPES
from .schema import (Bool, Ctx, Either, Field, FilePath, KeywordArgs, ListOf, Mapping, Number, Pose, Str, Typed,
                     Vec, describe)
from .yamlio import YDict, YList, load_file, loads

__all__ = ["scenario_schema", "robot_model_schema", "world_schema", "load_scenario", "load_scenario_text",
           "resolve_includes", "apply_overrides", "parse_override", "parse_overrides", "ShapeOf",
           "PLACEMENT_KEYS"]


def _check_model(out: dict, ctx: Ctx) -> None:
    seen: dict[str, int] = {}
    counts: dict[str, int] = {}
    for i, sensor in enumerate(out["sensors"]):
        if sensor["name"] is None:
            counts[sensor["type"]] = counts.get(sensor["type"], 0) + 1
            n = counts[sensor["type"]]
            sensor["name"] = sensor["type"] if n == 1 else f"{sensor['type']}{n}"
        if sensor["name"] in seen:
            raise Ctx(ctx.file, f"{ctx.path}.sensors[{i}].name", ctx.line).error(
                f"duplicate sensor name {sensor['name']!r} (also sensors[{seen[sensor['name']]}])")
        seen[sensor["name"]] = i


# shapes ---------------------------------------------------------------------------------------

#: the keys that place a shape in the world; a robot's shape sits on its body origin
PLACEMENT_KEYS = ("center", "heading_deg")


def _shape_schemas(extra: dict[str, Field], body: bool = False) -> dict[str, Mapping]:
    """Each registered shape's schema plus ``extra`` keys (an obstacle's or a zone's); in a
    robot's ``body`` frame without the placement keys."""
    out = {}
    for name, schema in SHAPES.schemas().items():
        fields = {k: f for k, f in schema.fields.items() if not (body and k in PLACEMENT_KEYS)}
        out[name] = Mapping({**fields, **extra}, name=schema.name, check_extra=schema.check_extra)
    return out


class ShapeOf(Typed):
    """A mapping with a shape ``type`` and its keys (and ``extra`` ones), validated against
    the registered shapes; the result carries the :class:`~arena.shapes.Shape` under
    ``shape`` (or is that shape, for ``bare`` robot shapes, which must be convex)."""

    def __init__(self, extra: dict[str, Field], what: str, body: bool = False) -> None:
        super().__init__(lambda: _shape_schemas(extra, body), what)
        self.body = body

    def check(self, value: Any, ctx: Ctx) -> Any:
        out = super().check(value, ctx)
        shape = SHAPES.get(out["type"]).from_config(out)
        if self.body:
            if not shape.convex:
                raise ctx.error(f"a robot's {out['type']} must be convex")
            return shape
        out["shape"] = shape
        return out


OBSTACLE_FIELDS = {
    "name": Field(Str(), None, "name reported in events"),
    "tag": Field(Str(), None, "tag used by game rules"),
    "friction": Field(Number(ge=0), DEFAULTS["obstacle_friction"], "contact friction"),
    "movable": Field(Bool(), False, "a dynamic body robots can push"),
    "mass": Field(Number(gt=0), DEFAULTS["movable_mass"], "[kg], movable only"),
    "floor_friction": Field(Number(ge=0), DEFAULTS["movable_floor_friction"],
                            "Coulomb coefficient against the floor, movable only"),
}
ZONE_FIELDS = {
    "name": Field(Str(), doc="zone name used in events and game rules"),
    "tag": Field(Str(), None, "tag used by game rules"),
}


# schemas --------------------------------------------------------------------------------------

def robot_model_schema() -> Mapping:
    return Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "shape": Field(ShapeOf({}, "robot shape", body=True)),
        "mass": Field(Number(gt=0), DEFAULTS["robot_mass"], "[kg]"),
        "friction": Field(Number(ge=0), DEFAULTS["robot_friction"]),
        "max_accel": Field(Number(gt=0), DEFAULTS["max_accel"],
                           "[m/s^2] bound of the control-body force (mass x max_accel)"),
        "max_angular_accel": Field(Number(gt=0), DEFAULTS["max_angular_accel"], "[rad/s^2]"),
        "drive": Field(Typed(DRIVES.schemas, "drive type")),
        "sensors": Field(ListOf(Typed(SENSORS.schemas, "sensor type")), []),
        "color": Field(Str(), None),
    }, name="robot model", check_extra=_check_model)


_controller_schema = Either((
    Mapping({"class": Field(Str()), "params": Field(KeywordArgs(), {}),
             "rate": Field(Number(gt=0), None)}),
    Str(),
), "'module:Class' or {class: 'module:Class', params: {...}}")


def world_schema() -> Mapping:
    return Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "size": Field(Vec(2, Number(gt=0)), doc="[w, h] m; lower-left corner at (0, 0)"),
        "border": Field(Bool(), DEFAULTS["border"]),
        "border_thickness": Field(Number(gt=0), DEFAULTS["border_thickness"]),
        "map": Field(Either((FilePath(), MAP_SCHEMA), "a path to a ROS map YAML or an inline map"), None),
        "obstacles": Field(ListOf(ShapeOf(OBSTACLE_FIELDS, "obstacle type")), []),
        "zones": Field(ListOf(ShapeOf(ZONE_FIELDS, "zone type")), []),
    }, name="world")


def _robot_entry_schema() -> Mapping:
    return Mapping({
        "name": Field(Str(), None, "defaults to r1, r2, ..."),
        "model": Field(robot_model_schema()),
        "pose": Field(Pose(), doc="[x, y, heading_deg]"),
        "goal": Field(Vec(2), None),
        "controller": Field(_controller_schema, None),
        "team": Field(Str(), None),
        "color": Field(Str(), None),
    }, name="robot")


def scenario_schema() -> Mapping:
    """The scenario schema, composed from what is registered: drives, sensors, shapes and the
    sections services add (``game``: :data:`arena.config.registry.SECTIONS`)."""
    return Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "seed": Field(Number(integer=True, ge=0), DEFAULTS["seed"]),
        "dt": Field(Number(gt=0, le=0.1), DEFAULTS["dt"], "[s] physics step"),
        "max_time": Field(Number(gt=0), DEFAULTS["max_time"], "[s]"),
        "goal_tolerance": Field(Number(gt=0), DEFAULTS["goal_tolerance"], "[m]"),
        "world": Field(world_schema()),
        "robots": Field(ListOf(_robot_entry_schema()), []),
        "record": Field(Mapping({
            "rate": Field(Number(gt=0), DEFAULTS["record_rate"], "[Hz] trajectory samples"),
            "max_points": Field(Number(integer=True, ge=16), DEFAULTS["record_max_points"]),
            "sensors": Field(Bool(), False, "record every sensor reading"),
        }), {"rate": DEFAULTS["record_rate"], "max_points": DEFAULTS["record_max_points"], "sensors": False}),
        **{name: Field(schema, None) for name, schema in SECTIONS.schemas().items()},
    }, name="scenario")


# includes ---------------------------------------------------------------------------------------

def _load_ref(container: Any, key: Any, path_text: Any, what: str, ctx_path: str,
              chain: tuple[str, ...] = ()) -> Any:
    file = getattr(container, "file", None)
    line = container.line_of(key) if hasattr(container, "line_of") else None
    if not isinstance(path_text, str) or not path_text:
        raise ConfigError(f"expected a path to a {what} file or an inline mapping", file=file,
                          key=ctx_path, line=line, found=repr(path_text))
    path = Path(path_text)
    if not path.is_absolute():
        base = Path(file).parent if file and not file.startswith("<") else Path.cwd()
        path = base / path
    if "\0" not in path_text and any(_same_file(path, f) for f in chain):
        raise ConfigError("include cycle: " + " -> ".join([*chain, str(path)]), file=file, key=ctx_path,
                          line=line)
    doc = load_file(path, named_by=(file, ctx_path, line))
    if not isinstance(doc, dict):
        raise ConfigError(f"a {what} file must hold a mapping", file=str(path))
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
        inc = _load_ref(doc, "world", world, "world", "world", chain)
        # a scenario file names its world under `world:`; a world file is the world itself
        if "world" in inc:
            inc = resolve_includes(inc, depth=depth + 1, chain=chain)["world"]
        doc["world"] = inc
    robots = doc.get("robots")
    if isinstance(robots, list):
        for i, robot in enumerate(robots):
            if isinstance(robot, dict) and isinstance(robot.get("model"), str):
                robot["model"] = _load_ref(robot, "model", robot["model"], "robot model",
                                           f"robots[{i}].model")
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
                raise ConfigError(f"cannot set {tok!r} inside a {type(node).__name__}",
                                  key=f"--set {key}")
    return doc


# entry points ---------------------------------------------------------------------------------

def _finish(doc: Any, file: str | None, overrides: dict[str, Any] | None) -> dict[str, Any]:
    if doc is None:
        raise ConfigError("the file is empty", file=file)
    if not isinstance(doc, dict):
        raise ConfigError("a scenario file must hold a mapping", file=file, found=describe(doc))
    doc = resolve_includes(doc)
    try:
        doc = apply_overrides(doc, overrides)
    except ConfigError as exc:   # name the scenario the override was meant for
        if exc.file is not None:
            raise
        raise ConfigError(exc.message, file=file, key=exc.key, line=exc.line, found=exc.found) from None
    cfg = scenario_schema().check(doc, Ctx(file=file))
    names: dict[str, int] = {}
    for i, robot in enumerate(cfg["robots"]):
        if robot["name"] is None:
            robot["name"] = f"r{i + 1}"
        if robot["name"] in names:
            line = doc["robots"].line_of(i) if isinstance(doc.get("robots"), YList) else None
            raise ConfigError(f"duplicate robot name {robot['name']!r} (also robots[{names[robot['name']]}])",
                              file=file, key=f"robots[{i}].name", line=line)
        names[robot["name"]] = i
        if robot["model"]["name"] is None:
            robot["model"]["name"] = robot["name"]
    if cfg["name"] is None:
        cfg["name"] = Path(file).stem if file and not file.startswith("<") else "scenario"
    cfg["_file"] = file
    cfg["_lines"] = _robot_lines(doc)
    cfg["_controller_lines"] = _robot_lines(doc, "controller")
    return cfg


def _robot_lines(doc: Any, key: str = "pose") -> list[int | None]:
    robots = doc.get("robots") if isinstance(doc, dict) else None
    if isinstance(robots, YList):
        return [r.line_of(key) if isinstance(r, YDict) else robots.line_of(i) for i, r in enumerate(robots)]
    return []


def load_scenario(path: str | Path, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Read, resolve, override and validate a scenario file; returns the config dict."""
    path = Path(path)
    return _finish(load_file(path), str(path), overrides)


def load_scenario_text(text: str, overrides: dict[str, Any] | None = None,
                       file: str = "<string>") -> dict[str, Any]:
    """Like :func:`load_scenario` for YAML text (relative paths resolve against the cwd)."""
    return _finish(loads(text, file=file), file, overrides)
