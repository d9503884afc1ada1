"""The key reference pages, generated from the registered schemas at every docs build.

``mkdocs build`` runs this file (the ``gen-files`` plugin, mkdocs.yml): it writes
``reference/keys/*.md`` from the schemas the loader validates with (the scenario, world,
robot and model, every registered drive, sensor and shape, maps, experiments, the game
section) and ``reference/cli.md`` from the command line's parser, so the pages cannot drift
from what arena accepts. ``pages()`` returns the same text without mkdocs (the tests read it).
"""

from __future__ import annotations

import argparse
import math
from typing import Any, Iterator

import arena  # noqa: F401  (registers the plugins and the game section)
from arena.batch.schema import experiment_schema
from arena.cli import build_parser
from arena.cli.listing import listing
from arena.config.maps import MAP_SCHEMA
from arena.config.registry import BEHAVIORS, DRIVES, SECTIONS, SENSORS, SHAPES
from arena.config.robot import robot_model_schema, robot_schema
from arena.config.scenario import scenario_schema
from arena.config.schema import REQUIRED, Either, Field, ListOf, Mapping, Spec, Typed
from arena.config.specs import Build
from arena.config.world import OBSTACLE_FIELDS, ZONE_FIELDS, world_schema

__all__ = ["pages", "key_rows", "keys_table"]


def _unwrap(spec: Spec) -> Spec:
    while isinstance(spec, Build):
        spec = spec.spec
    return spec


def _default(field: Field) -> str:
    if field.default is REQUIRED:
        return "**required**"
    value = field.default
    if value is None:
        return "—"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    if hasattr(value, "to_dict"):
        value = value.to_dict()
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, (list, tuple)) and not value:
        return "`[]`"
    if isinstance(value, dict) and not value:
        return "`{}`"
    text = repr(value) if isinstance(value, str) else str(list(value) if isinstance(value, tuple) else value)
    return f"`{text}`"


def _expected(spec: Spec) -> str:
    spec = _unwrap(spec)
    if isinstance(spec, Typed):
        return "a mapping with a `type` (" + ", ".join(f"`{t}`" for t in sorted(spec.registry())) + ")"
    if isinstance(spec, Mapping):
        return "a mapping (keys below)"
    if isinstance(spec, ListOf) and isinstance(_unwrap(spec.item), Typed):
        return "a list of " + _expected(spec.item).replace("a mapping", "mappings", 1)
    if isinstance(spec, ListOf) and isinstance(_unwrap(spec.item), Mapping):
        return "a list of mappings (keys below)"
    if isinstance(spec, Either):
        return " or ".join(_expected(o) for o in spec.options)
    return str(spec.expected)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def key_rows(spec: Spec, prefix: str = "", stop: dict[str, str] | None = None) -> Iterator[tuple[str, str, str, str]]:
    """``(key path, expected, default, doc)`` of every key of ``spec``, nested keys with
    their path (``record.rate``, ``robots[].pose``); the keys of a path in ``stop`` are not
    listed (its value, a page's name, is added to the doc: "keys: ...")."""
    stop = stop or {}
    spec = _unwrap(spec)
    if isinstance(spec, Either):
        for option in spec.options:
            if isinstance(_unwrap(option), (Mapping, ListOf)):
                yield from key_rows(option, prefix, stop)
        return
    if isinstance(spec, ListOf):
        yield from key_rows(spec.item, prefix + "[]", stop)
        return
    if not isinstance(spec, Mapping):
        return
    for key in spec.fields:
        field = spec._field(key)
        path = f"{prefix}.{key}" if prefix else key
        if path in stop:
            yield path, _expected(field.spec).replace(" (keys below)", ""), _default(field), \
                (field.doc + "; " if field.doc else "") + f"keys: {stop[path]}"
            continue
        yield path, _expected(field.spec), _default(field), field.doc
        inner = _unwrap(field.spec)
        if isinstance(inner, (Mapping, ListOf, Either)) and not isinstance(inner, Typed):
            yield from key_rows(inner, path, stop)


def keys_table(spec: Spec, prefix: str = "", stop: dict[str, str] | None = None) -> str:
    """A markdown table of :func:`key_rows`."""
    rows = list(key_rows(spec, prefix, stop))
    lines = ["| key | expected | default | meaning |", "|---|---|---|---|"]
    lines += [f"| `{k}` | {_cell(e)} | {_cell(d)} | {_cell(doc)} |" for k, e, d, doc in rows]
    return "\n".join(lines)


def _registry_page(title: str, intro: str, registry: Any, kind: str, where: str) -> str:
    out = [f"# {title}", "", intro, ""]
    described = dict(listing(kind))
    for name in registry.names():
        out += [f"## `{name}`", "", described.get(name, ""), "", f"`{where}: {{type: {name}, ...}}`", ""]
        schema = registry.schemas().get(name)
        out += [keys_table(schema) if schema is not None else "No keys besides `type`.", ""]
    return "\n".join(out)


_GENERATED = "<!-- generated from the registered schemas by docs/reference/gen_pages.py: do not edit -->"


def _cli_page() -> str:
    parser = build_parser()
    out = ["# Command line", "", _GENERATED, "",
           "Every command and option, as `arena COMMAND --help` prints them.", "",
           "```text", parser.format_help().rstrip(), "```", ""]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out += [f"## `arena {name}`", "", "```text", sub.format_help().rstrip(), "```", ""]
    return "\n".join(out)


def pages() -> dict[str, str]:
    """The generated pages: path (relative to the docs folder) → markdown."""
    head = [_GENERATED, ""]
    scenario = "\n".join(["# Scenario keys", *head,
                          "The top level of a scenario file (SI units; a key ending in `_deg` is in degrees). "
                          "`world:` and `robots[].model:` may also be a path or a shipped file's short name.", "",
                          keys_table(scenario_schema(), stop={"world": "[World keys](world.md)",
                                                              "robots": "[Robot keys](robot.md)",
                                                              **{name: "[Scenario sections](sections.md)"
                                                                 for name in SECTIONS.names()}}), ""])
    sections = ["# Scenario sections", *head,
                "Top-level sections that services add to a scenario (registered in "
                "`arena.config.registry.SECTIONS`).", ""]
    for name, schema in SECTIONS.schemas().items():
        sections += [f"## `{name}:`", "", keys_table(schema, name), ""]
    world = "\n".join(["# World keys", *head, keys_table(world_schema(), stop={"map": "below"}), "",
                       "## Obstacles (`obstacles[]`)", "",
                       "A shape (its `type` and keys: [Shape keys](shapes.md)) and these keys:", "",
                       keys_table(Mapping(OBSTACLE_FIELDS)), "",
                       "## Zones (`zones[]`)", "",
                       "A shape (its `type` and keys: [Shape keys](shapes.md)) and these keys:", "",
                       keys_table(Mapping(ZONE_FIELDS)), "",
                       "## Bitmap maps (`world.map`)", "",
                       "A path to a ROS map_server YAML (or a shipped map's short name), or these keys inline:", "",
                       keys_table(MAP_SCHEMA), ""])
    robot = "\n".join(["# Robot keys", *head, "## A scenario's robot (`robots[]`)", "",
                       keys_table(robot_schema(), stop={"model": "below"}), "",
                       "## A robot model (`robots[].model`, or a robot file)", "",
                       "A path, a shipped model's short name (`arena list robots`), or these keys. "
                       "The drive's and the sensors' keys: [Drive keys](drives.md), [Sensor keys](sensors.md).", "",
                       keys_table(robot_model_schema()), ""])
    experiment = "\n".join(["# Experiment keys", *head, "An experiment file (`arena batch FILE`).", "",
                            keys_table(experiment_schema()), ""])
    return {
        "reference/keys/scenario.md": scenario,
        "reference/keys/sections.md": "\n".join(sections),
        "reference/keys/world.md": world,
        "reference/keys/robot.md": robot,
        "reference/keys/drives.md": _registry_page(
            "Drive keys", _GENERATED + "\n\nEvery registered drive type and its keys (`arena list drives`).",
            DRIVES, "drives", "drive"),
        "reference/keys/sensors.md": _registry_page(
            "Sensor keys", _GENERATED + "\n\nEvery registered sensor type and its keys (`arena list sensors`).",
            SENSORS, "sensors", "sensors[]"),
        "reference/keys/shapes.md": _registry_page(
            "Shape keys", _GENERATED + "\n\nThe shapes of obstacles, zones and robots (`arena list shapes`).",
            SHAPES, "shapes", "obstacles[]"),
        "reference/keys/behaviors.md": _registry_page(
            "Behaviour keys", _GENERATED + "\n\nWhat moves an obstacle, or a robot instead of a controller "
            "(`arena list behaviors`).", BEHAVIORS, "behaviors", "behavior"),
        "reference/keys/experiment.md": experiment,
        "reference/cli.md": _cli_page(),
    }


def _write_with_gen_files() -> None:
    import mkdocs_gen_files   # noqa: PLC0415  (only inside a docs build)

    for path, text in pages().items():
        with mkdocs_gen_files.open(path, "w") as fh:
            fh.write(text)


if __name__ in ("__main__", "<run_path>"):
    _write_with_gen_files()
