"""YAML configuration: strict schema, includes, overrides, units, the plugin registries, and
the typed scenario loading gives (:mod:`.specs`, :mod:`.world`, :mod:`.robot`, :mod:`.scenario`)."""

from .defaults import DEFAULTS
from .registry import DRIVES, SECTIONS, SENSORS, SHAPES, Registry
from .robot import ControllerRef, DriveSpec, ModelSpec, RobotSpec, SensorSpec, robot_model_schema
from .scenario import (RecordSpec, ScenarioSpec, apply_overrides, load_scenario, load_scenario_text, parse_override,
                       parse_overrides, scenario_from_dict, scenario_schema)
from .schema import Ctx
from .specs import Source
from .world import MapSpec, ObstacleSpec, WorldSpec, ZoneSpec, world_schema
from .writer import scenario_to_yaml, write_scenario
from .yamlio import load_file, loads

__all__ = ["DEFAULTS", "Ctx", "load_file", "loads", "load_scenario", "load_scenario_text", "scenario_from_dict",
           "apply_overrides", "parse_override", "parse_overrides", "robot_model_schema", "scenario_schema",
           "world_schema", "Registry", "DRIVES", "SENSORS", "SHAPES", "SECTIONS", "Source", "ScenarioSpec",
           "WorldSpec", "ObstacleSpec", "ZoneSpec", "MapSpec", "RobotSpec", "ModelSpec", "DriveSpec", "SensorSpec",
           "ControllerRef", "RecordSpec", "write_scenario", "scenario_to_yaml"]
