"""YAML configuration: strict schema, includes, overrides, units, and the plugin registries."""

from .defaults import DEFAULTS
from .registry import DRIVES, SECTIONS, SENSORS, SHAPES, Registry
from .scenario import (apply_overrides, load_scenario, load_scenario_text, parse_override, parse_overrides,
                       robot_model_schema, scenario_schema)
from .schema import Ctx
from .yamlio import load_file, loads

__all__ = ["DEFAULTS", "Ctx", "load_file", "loads", "load_scenario", "load_scenario_text",
           "apply_overrides", "parse_override", "parse_overrides", "robot_model_schema", "scenario_schema",
           "Registry", "DRIVES", "SENSORS", "SHAPES", "SECTIONS"]
