"""The typed scenario: specs with their source, written back and read again, and every check
made when a file is loaded (so a scenario that loads also builds).

Round trip: every shipped scenario is loaded, written with :func:`arena.config.write_scenario`
(one self-contained file) and loaded again; the two specs are equal and their runs are bit
for bit the same.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import arena
from arena.config import (DriveSpec, ScenarioSpec, SensorSpec, load_scenario, load_scenario_text, scenario_to_yaml,
                          write_scenario)
from arena.errors import ConfigError

REPO = Path(__file__).resolve().parent.parent
SCENARIOS = sorted(p for p in (REPO / "worlds").rglob("*.yaml")
                   if isinstance(doc := yaml.safe_load(p.read_text()), dict) and "world" in doc)

BOT = ("{shape: {type: circle, radius: 0.2}, "
       "drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}")


def test_the_shipped_scenarios_are_found():
    names = {p.relative_to(REPO).as_posix() for p in SCENARIOS}
    assert {"worlds/demo.yaml", "worlds/games/sumo.yaml", "worlds/nav/maze.yaml"} <= names
    assert not any("experiments" in n for n in names)


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.relative_to(REPO).as_posix())
def test_load_write_load_gives_the_same_scenario(path, tmp_path):
    spec = load_scenario(path)
    again = load_scenario(write_scenario(spec, tmp_path / "written.yaml"))
    assert again == spec
    assert again.to_dict() == spec.to_dict()


@pytest.mark.parametrize("rel, max_time", [("worlds/demo.yaml", 4.0), ("worlds/bitmap_room.yaml", 4.0),
                                           ("worlds/games/pucks.yaml", None), ("worlds/drives/ackermann_figure8.yaml", 4.0),
                                           ("worlds/drives/fws_six_step.yaml", 4.0)])
def test_a_written_scenario_runs_bit_for_bit_as_the_original(rel, max_time, tmp_path):
    spec = load_scenario(REPO / rel, {"max_time": max_time} if max_time else None)
    written = write_scenario(spec, tmp_path / "w.yaml")
    a, b = arena.Simulation(spec, seed=3).run(), arena.Simulation(load_scenario(written), seed=3).run()
    assert a.to_dict(wall_time=False) == b.to_dict(wall_time=False)
    for name in a.robots:
        assert a.robots[name].trajectory.tobytes() == b.robots[name].trajectory.tobytes()


def test_specs_know_where_they_were_read(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent(f"""\
        world:
          size: [4, 3]
          obstacles:
            - {{type: rect, center: [3, 2], size: [0.2, 0.4]}}
        robots:
          - name: a
            pose: [1, 1, 0]
            model: {BOT}
            controller: controllers.basic_motion:Constant
    """))
    spec = load_scenario(path)
    robot = spec.robots[0]
    assert (robot.source.file, robot.source.key, robot.source.line) == (str(path), "robots[0]", 6)
    assert robot.source.child("pose").line == 7 and robot.controller.source.line == 9
    assert spec.world.obstacles[0].source.key == "world.obstacles[0]" and spec.world.obstacles[0].source.line == 4
    assert robot.model.drive.source.key == "robots[0].model.drive"


def test_drive_and_sensor_specs_read_as_mappings():
    spec = load_scenario_text("""
world: {size: [4, 3]}
robots:
  - pose: [1, 1, 0]
    model: {shape: {type: circle, radius: 0.2}, sensors: [{type: lidar, fov_deg: 180}, {type: pose}],
             drive: {type: ackermann, wheel_radius: 0.05, track: 0.2, wheelbase: 0.3}}
""")
    model = spec.robots[0].model
    assert isinstance(model.drive, DriveSpec) and model.drive["type"] == "ackermann"
    assert model.drive["max_steer"] == pytest.approx(math.radians(35))       # the default, in radians
    assert dict(model.drive)["wheelbase"] == 0.3 and "max_steer_deg" not in model.drive
    lidar = model.sensors[0]
    assert isinstance(lidar, SensorSpec) and lidar["type"] == "lidar" and lidar.name == "lidar"
    assert lidar["fov"] == pytest.approx(math.pi)
    assert model.drive.to_dict() == {"type": "ackermann", "wheel_radius": 0.05, "track": 0.2, "wheelbase": 0.3}
    assert lidar.to_dict()["fov_deg"] == pytest.approx(180.0)
    with pytest.raises(TypeError):
        model.drive.params["wheelbase"] = 1.0      # read-only


def test_a_spec_is_frozen():
    spec = load_scenario(REPO / "worlds/demo.yaml")
    with pytest.raises(AttributeError):
        spec.robots[0].name = "other"  # type: ignore[misc]
    changed = spec.with_robot(0, controller=None)
    assert changed.robots[0].controller is None and spec.robots[0].controller is not None


def test_a_simulation_takes_a_mapping_in_the_form_of_the_files():
    spec = load_scenario(REPO / "worlds/demo.yaml", {"max_time": 1.0})
    from_dict = arena.Simulation(yaml.safe_load(scenario_to_yaml(spec)))
    assert isinstance(from_dict.scenario, ScenarioSpec) and from_dict.scenario == spec


# every check at load ------------------------------------------------------------------------------

def _scenario(robots: str, world: str = "{size: [4, 3]}", game: str = "") -> str:
    return f"world: {world}\nrobots:\n{robots}" + (f"game:\n{game}" if game else "")


@pytest.mark.parametrize("text, key, message", [
    (_scenario(f"  - {{pose: [5, 1, 0], model: {BOT}}}\n"), "robots[0].pose", "outside the world"),
    (_scenario(f"  - {{pose: [0.1, 1, 0], model: {BOT}}}\n"), "robots[0].pose", "overlaps the border"),
    (_scenario(f"  - {{pose: [1, 1, 0], model: {BOT}}}\n  - {{pose: [1.3, 1, 0], model: {BOT}}}\n"),
     "robots[1].pose", "overlaps robot 'r1'"),
    (_scenario(f"  - {{pose: [1, 1, 0], model: {BOT}}}\n",
               world="{size: [4, 3], zones: [{name: pad, type: circle, center: [3, 2], radius: 0.3}]}",
               game="  triggers: [{on_enter: pda, score: 1}]\n"), "game.triggers[0].on_enter", "no zone named 'pda'"),
    (_scenario(f"  - {{pose: [1, 1, 0], model: {BOT}}}\n",
               world="{size: [4, 3], zones: [{name: pad, type: circle, center: [1, 1], radius: 0.3}]}",
               game="  end: [{type: reach_zone, zone: pad}]\n"), "game.end[0].zone", "met before the match starts"),
])
def test_scenario_checks_are_made_at_load(text, key, message):
    with pytest.raises(ConfigError) as info:
        load_scenario_text(text)
    assert info.value.key == key and message in str(info.value)


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-1, 5), y=st.floats(-1, 4), r=st.floats(0.05, 1.0), ox=st.floats(0, 4), oy=st.floats(0, 3),
       orad=st.floats(0.05, 1.0), border=st.booleans())
def test_a_scenario_that_loads_builds(x, y, r, ox, oy, orad, border):
    """Whatever the placement, either loading refuses the file or the simulation builds."""
    text = f"""
world: {{size: [4, 3], border: {str(border).lower()}, obstacles: [{{type: circle, center: [{ox}, {oy}], radius: {orad}}}]}}
robots:
  - {{pose: [{x}, {y}, 0], model: {{shape: {{type: circle, radius: {r}}},
      drive: {{type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}}}}
"""
    try:
        spec = load_scenario_text(text)
    except ConfigError:
        return
    sim = arena.Simulation(spec)
    robot = sim.robots[0]
    assert sim.world.is_free(x, y, robot.radius) and (robot.start.x, robot.start.y) == (x, y)
