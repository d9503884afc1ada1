"""Writing a scenario back to YAML: :func:`write_scenario`, the inverse of loading.

The file holds what the scenario's specs write (``to_dict()``: the keys of the files, angles
in degrees, included worlds and robot models inline, defaults left out), so loading it gives
the same scenario again.

>>> from arena.config import load_scenario_text
>>> spec = load_scenario_text('''
... world: {size: [4, 3]}
... robots:
...   - {pose: [1, 1, 90], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
>>> load_scenario_text(scenario_to_yaml(spec)) == spec
True
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from .scenario import ScenarioSpec

__all__ = ["scenario_to_yaml", "write_scenario"]


def _yaml_ready(value: Any) -> Any:
    """Plain lists, dicts and scalars (tuples as lists, numpy scalars as Python numbers)."""
    if isinstance(value, dict):
        return {k: _yaml_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_yaml_ready(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    if isinstance(value, float) and math.isinf(value):
        return value     # yaml writes .inf, which reads back as inf
    return value


def scenario_to_yaml(spec: ScenarioSpec) -> str:
    """The scenario as the YAML text of one self-contained file."""
    return yaml.safe_dump(_yaml_ready(spec.to_dict()), sort_keys=False, default_flow_style=None, width=100)


def write_scenario(spec: ScenarioSpec, path: str | Path) -> Path:
    """Write the scenario to ``path`` (one file: included worlds and models written inline)."""
    path = Path(path)
    path.write_text(scenario_to_yaml(spec), encoding="utf-8")
    return path
