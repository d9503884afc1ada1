"""Scenario loading: includes, overrides, units, defaults, and one test per class of bad input.

Every bad input must raise :class:`arena.ConfigError` naming the file, the key path and what
was expected (DESIGN §3).
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import arena
from arena import ConfigError
from arena.config import DEFAULTS, load_scenario, load_scenario_text, parse_override

MODEL = ("{shape: {type: circle, radius: 0.15}, drive: {type: differential, wheel_radius: 0.05, "
         "axle_half_length: 0.1}, sensors: [{type: pose}]}")


def scenario(robots: str = "", world: str = "world: {size: [4, 3]}", head: str = "") -> str:
    """A small scenario text; ``robots`` is the YAML list body (already indented by 2)."""
    text = head + "\n" + world + "\n"
    if robots:
        text += "robots:\n" + robots
    return text


ROBOT = f"  - name: r1\n    pose: [1, 1, 0]\n    model: {MODEL}\n"


def load_error(write_yaml, text: str, name: str = "s.yaml", **kwargs) -> ConfigError:
    path = write_yaml(name, textwrap.dedent(text))
    with pytest.raises(ConfigError) as info:
        arena.load(path, **kwargs)
    err = info.value
    assert err.file is not None and str(err).startswith(err.file)
    return err


# defaults, units, includes, overrides ---------------------------------------------------------

def test_defaults_fill_in():
    spec = load_scenario_text(scenario(ROBOT))
    for key in ("seed", "dt", "max_time", "goal_tolerance"):
        assert getattr(spec, key) == DEFAULTS[key]
    assert spec.world.border is True and spec.world.obstacles == ()
    assert spec.robots[0].model.mass == DEFAULTS["robot_mass"]
    assert spec.robots[0].model.drive["max_wheel_speed"] == 20.0
    assert spec.name == "scenario"


def test_name_defaults_to_file_stem_and_robot_names_number(write_yaml):
    robots = ROBOT.replace("name: r1\n    ", "") + ROBOT.replace("name: r1\n    ", "").replace("[1, 1, 0]", "[3, 2, 0]")
    spec = load_scenario(write_yaml("comb-7.yaml", scenario(robots)))
    assert spec.name == "comb-7"
    assert [r.name for r in spec.robots] == ["r1", "r2"]
    assert [r.model.sensors[0].name for r in spec.robots] == ["pose", "pose"]


def test_deg_keys_become_radians_without_suffix():
    text = scenario(ROBOT.replace("[1, 1, 0]", "[1, 1, 90]"),
                    world="world: {size: [4, 3], obstacles: "
                          "[{type: rect, center: [3, 2], size: [0.2, 0.4], heading_deg: 45}]}")
    spec = load_scenario_text(text)
    assert spec.robots[0].pose == (1.0, 1.0, pytest.approx(math.pi / 2))
    obstacle = spec.world.obstacles[0]
    assert obstacle.shape.heading == pytest.approx(math.pi / 4)
    assert obstacle.to_dict()["heading_deg"] == pytest.approx(45.0)    # written back in degrees


def test_includes_resolve_relative_to_the_including_file(write_yaml, write_png, tmp_path, monkeypatch):
    """world: path, model: path and map: path (a ROS map YAML), each relative to its own file."""
    write_png("assets/maps/box.png", np.array([[0, 254, 254, 254]] * 2, dtype=np.uint8))
    write_yaml("assets/maps/box.yaml", "image: box.png\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n")
    write_yaml("worlds/shared/room.yaml", "size: [2, 1]\nmap: ../../assets/maps/box.yaml\n")
    write_yaml("robots/bot.yaml", "name: bot\nshape: {type: circle, radius: 0.15}\n"
                                  "drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}\n")
    path = write_yaml("worlds/s.yaml", textwrap.dedent("""
        world: shared/room.yaml
        robots:
          - {name: a, pose: [1.5, 0.5, 0], model: ../robots/bot.yaml}
    """))
    monkeypatch.chdir(tmp_path / "assets")     # the cwd must not matter
    sim = arena.load(path)
    assert sim.world.size == (2.0, 1.0)
    assert sim.world.bitmap is not None and sim.world.bitmap.cells.tolist() == [[True, False, False, False]] * 2
    assert sim.robots[0].model.name == "bot"
    assert sim.robots[0].drive.r == 0.05


def test_world_include_may_name_a_scenario_file(write_yaml):
    """A scenario can reuse another scenario's world (``world: other-scenario.yaml``)."""
    write_yaml("a.yaml", scenario(ROBOT, world="world: {size: [7, 5]}"))
    spec = load_scenario(write_yaml("b.yaml", "world: a.yaml\n"))
    assert spec.world.size == (7.0, 5.0) and spec.robots == ()


def test_set_overrides(write_yaml):
    """--set paths: robots[0].pose, robots.r1.goal (by name), max_time; values parsed as YAML."""
    two = ROBOT + ROBOT.replace("r1", "r2").replace("[1, 1, 0]", "[3, 2, 0]")
    path = write_yaml("s.yaml", scenario(two))
    overrides = dict(parse_override(s) for s in
                     ["robots[0].pose=[2, 1.5, 180]", "robots.r2.goal=[0.5, 0.5]", "max_time=12",
                      "world.obstacles=[{type: circle, center: [3.5, 0.5], radius: 0.2}]"])
    spec = load_scenario(path, overrides)
    assert spec.robots[0].pose == (2.0, 1.5, pytest.approx(math.pi))
    assert spec.robots[1].goal == (0.5, 0.5) and spec.robots[0].goal is None
    assert spec.max_time == 12.0
    assert spec.world.obstacles[0].shape.radius == 0.2
    sim = arena.load(path, overrides={"robots[-1].pose": "[3, 1, 0]"})
    assert sim.robots[1].start == (3.0, 1.0, 0.0)


def test_set_override_of_an_unset_nested_key(write_yaml):
    spec = load_scenario(write_yaml("s.yaml", scenario(ROBOT)), {"record.rate": 5})
    assert spec.record.rate == 5.0 and spec.record.max_points == DEFAULTS["record_max_points"]


# bad input: one test per class ----------------------------------------------------------------

def test_unknown_key_suggests_the_right_one(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT, head="max_tme: 5"))
    assert err.key == "max_tme" and err.line == 1
    assert "did you mean 'max_time'?" in str(err)


def test_unknown_key_in_an_included_model_names_the_model_file(write_yaml, tmp_path):
    write_yaml("robots/m.yaml", "shape: {type: circle, radius: 0.1}\n"
                                "drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1,\n"
                                "        max_wheel_sped: 3}\n")
    err = load_error(write_yaml, scenario("  - {pose: [1, 1, 0], model: robots/m.yaml}\n"))
    assert err.file == str(tmp_path / "robots/m.yaml")
    assert err.key == "robots[0].model.drive.max_wheel_sped" and err.line == 3
    assert "did you mean 'max_wheel_speed'?" in str(err)


def test_unknown_type_suggests_the_right_one(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT.replace("type: differential", "type: diferential")))
    assert err.key == "robots[0].model.drive.type" and "did you mean 'differential'?" in str(err)
    err = load_error(write_yaml, scenario(ROBOT, world="world: {size: [4, 3], obstacles: [{type: rectangle}]}"))
    assert err.key == "world.obstacles[0].type" and "did you mean 'rect'?" in str(err)


@pytest.mark.parametrize("head, key, expected", [
    ("dt: fast", "dt", "expected a number"),
    ("seed: 1.5", "seed", "expected an integer"),
    ("seed: true", "seed", "expected an integer"),
    ("name: [a, b]", "name", "expected a string"),
    ("record: 5", "record", "expected a mapping"),
], ids=["dt", "seed-float", "seed-bool", "name", "record"])
def test_wrong_types(write_yaml, head, key, expected):
    err = load_error(write_yaml, scenario(ROBOT, head=head))
    assert err.key == key and expected in str(err) and err.line == 1


def test_wrong_types_nested(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT.replace("[1, 1, 0]", "[1, one, 0]")))
    assert err.key == "robots[0].pose[1]" and "expected a number >= -10 km and <= 10 km, found 'one'" in str(err)
    err = load_error(write_yaml, scenario(ROBOT.replace("[1, 1, 0]", "here")))
    assert err.key == "robots[0].pose" and "[x, y, heading_deg]" in str(err)
    err = load_error(write_yaml, scenario(ROBOT, world="world: {size: [4, 3], border: yes please}"))
    assert err.key == "world.border" and "true or false" in str(err)


def test_missing_required_keys(write_yaml):
    err = load_error(write_yaml, "robots: []\n")
    assert err.key is None and "missing required key 'world'" in str(err) and err.line == 1
    err = load_error(write_yaml, scenario(ROBOT.replace("    pose: [1, 1, 0]\n", "")))
    assert err.key == "robots[0]" and "missing required key 'pose'" in str(err)
    err = load_error(write_yaml, scenario(ROBOT.replace("wheel_radius: 0.05, ", "")))
    assert err.key == "robots[0].model.drive" and "'wheel_radius'" in str(err)


@pytest.mark.parametrize("head, key, expected", [
    ("dt: .nan", "dt", "finite"),
    ("max_time: .inf", "max_time", "finite"),
    ("dt: -0.01", "dt", "out of range: expected a number >= 0.1 ms and <= 0.1 s, found -0.01 s"),
    ("dt: 0.5", "dt", "<= 0.1"),
    ("goal_tolerance: 0", "goal_tolerance", ">= 0.1 mm and <= 1 km, found 0 m"),
    ("seed: -1", "seed", ">= 0"),
], ids=["nan", "inf", "negative", "too-big", "zero", "negative-seed"])
def test_non_finite_and_out_of_range_numbers(write_yaml, head, key, expected):
    err = load_error(write_yaml, scenario(ROBOT, head=head))
    assert err.key == key and expected in str(err)


def test_out_of_range_nested(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT.replace("radius: 0.15", "radius: -0.15")))
    assert err.key == "robots[0].model.shape.radius" and ">= 1 mm and <= 100 m, found -0.15 m" in str(err)
    err = load_error(write_yaml, scenario(ROBOT, world="world: {size: [0, 3]}"))
    assert err.key == "world.size[0]"


def test_missing_files(write_yaml, tmp_path):
    err = load_error(write_yaml, scenario("  - {pose: [1, 1, 0], model: robots/gone.yaml}\n"))
    assert err.key == "robots[0].model" and f"file not found: {tmp_path / 'robots/gone.yaml'}" in str(err)
    err = load_error(write_yaml, "world: gone.yaml\n")
    assert err.key == "world" and "file not found" in str(err)
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: maps/gone.yaml}"))
    assert err.key == "world.map" and "file not found" in str(err) and err.line == 2
    write_yaml("maps/m.yaml", "image: nope.png\nresolution: 0.05\n")
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: maps/m.yaml}"))
    assert err.file == str(tmp_path / "maps/m.yaml") and err.key == "image" and "file not found" in str(err)
    with pytest.raises(ConfigError, match="file not found"):
        arena.load(tmp_path / "no-such-scenario.yaml")


def test_an_image_that_is_not_an_image(write_yaml, tmp_path):
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps/fake.png").write_text("this is not a PNG\n")
    write_yaml("maps/m.yaml", "image: fake.png\nresolution: 0.05\n")
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: maps/m.yaml}"))
    assert err.file == str(tmp_path / "maps/m.yaml") and err.key == "image"
    assert "not a readable image" in str(err) and "fake.png" in str(err)
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: {image: maps/fake.png, resolution: 0.1}}"))
    assert err.key == "world.map.image" and "not a readable image" in str(err)


def test_bad_map_parameters(write_yaml, write_png):
    write_png("maps/ok.png", np.full((2, 2), 254, dtype=np.uint8))
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: {image: maps/ok.png, resolution: 0.1, "
                                                "free_thresh: 0.7, occupied_thresh: 0.6}}"))
    assert err.key == "world.map.free_thresh" and "free_thresh < occupied_thresh" in str(err)
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: {image: maps/ok.png, resolution: 0.1, "
                                                "negate: 2}}"))
    assert err.key == "world.map.negate"
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], map: {image: maps/ok.png, resolution: 0.1, "
                                                "mode: raw}}"))
    assert err.key == "world.map.mode" and "'trinary', 'scale'" in str(err)


def test_robot_inside_an_obstacle_or_outside_the_world(write_yaml):
    world = "world: {size: [4, 3], obstacles: [{type: circle, center: [1.2, 1], radius: 0.3}]}"
    err = load_error(write_yaml, scenario(ROBOT, world=world))
    assert err.key == "robots[0].pose" and err.line == 5 and "at (1, 1) overlaps obstacle 'obstacle0'" in str(err)
    err = load_error(write_yaml, scenario(ROBOT.replace("[1, 1, 0]", "[5, 1, 0]")))
    assert err.key == "robots[0].pose" and "outside the world" in str(err)
    err = load_error(write_yaml, scenario(ROBOT.replace("[1, 1, 0]", "[0.1, 1, 0]")))
    assert "at (0.1, 1) overlaps the border" in str(err)
    two = ROBOT + ROBOT.replace("r1", "r2").replace("[1, 1, 0]", "[1.2, 1, 0]")
    err = load_error(write_yaml, scenario(two))
    assert err.key == "robots[1].pose" and "overlaps robot 'r1'" in str(err)


def test_robot_inside_a_bitmap_wall(write_yaml, write_png):
    pixels = np.full((6, 8), 254, dtype=np.uint8)
    pixels[:, 2] = 0                    # a wall at x = 1.0 - 1.5
    write_png("m.png", pixels)
    err = load_error(write_yaml, scenario(ROBOT.replace("[1, 1, 0]", "[1.3, 1.5, 0]"),
                                          world="world: {size: [4, 3], map: {image: m.png, resolution: 0.5}}"))
    assert err.key == "robots[0].pose" and "overlaps an occupied cell of the map" in str(err)


def test_robot_on_a_movable_obstacle(write_yaml):
    world = ("world: {size: [4, 3], obstacles: [{type: circle, center: [3, 2], radius: 0.2},\n"
             "  {name: crate, type: rect, center: [1.1, 1], size: [0.4, 0.4], movable: true}]}")
    err = load_error(write_yaml, scenario(ROBOT, world=world))
    assert err.key == "robots[0].pose" and err.line is not None
    assert "at (1, 1) overlaps movable obstacle 'crate'" in str(err)


def test_duplicate_robot_names(write_yaml):
    two = ROBOT + ROBOT.replace("[1, 1, 0]", "[3, 2, 0]")
    err = load_error(write_yaml, scenario(two))
    assert err.key == "robots[1].name" and "duplicate robot name 'r1'" in str(err) and err.line == 7


def test_duplicate_sensor_names_and_yaml_keys(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT.replace("[{type: pose}]", "[{type: pose}, {type: pose, name: pose}]")))
    assert err.key == "robots[0].model.sensors[1].name" and "duplicate sensor name" in str(err)
    err = load_error(write_yaml, "dt: 0.01\ndt: 0.02\nworld: {size: [1, 1]}\n")
    assert err.line == 2 and "duplicate key 'dt'" in str(err)


@pytest.mark.parametrize("text, line", [
    ("world: {size: [4, 3]\nrobots: []\n", 2),
    ("world:\n  size: [4, 3]\n   bad: 1\n", 3),
    ("world: [1, 2\n", 2),
    ("name: 'unclosed\nworld: 1\n", 3),   # PyYAML marks the end of the stream
], ids=["unclosed-brace", "indent", "unclosed-bracket", "unclosed-quote"])
def test_malformed_yaml(write_yaml, text, line):
    err = load_error(write_yaml, text)
    assert "malformed YAML" in str(err) and err.line == line


def test_empty_and_non_mapping_files(write_yaml):
    assert "empty" in str(load_error(write_yaml, "# nothing\n"))
    assert "must hold a mapping" in str(load_error(write_yaml, "- 1\n- 2\n"))
    write_yaml("w.yaml", "- just a list\n")
    err = load_error(write_yaml, "world: w.yaml\n")
    assert "must hold a mapping" in str(err) and err.file.endswith("w.yaml")


@pytest.mark.parametrize("item, expected", [
    ("robots[0].pose", "expected key.path=value"),
    ("=3", "expected key.path=value"),
    ("max_time=[1,", "malformed YAML"),
], ids=["no-equals", "no-key", "bad-value"])
def test_bad_set_syntax(item, expected):
    with pytest.raises(ConfigError, match=expected) as info:
        parse_override(item)
    assert "--set" in str(info.value)


@pytest.mark.parametrize("override, key, expected", [
    ({"robots[3].pose": "[1, 1, 0]"}, "--set robots[3].pose", "no item '3'"),
    ({"robots.r9.goal": "[1, 1]"}, "--set robots.r9.goal", "no item 'r9'"),
    ({"world.size[0].x": "1"}, "--set world.size[0].x", "cannot set 'x' inside 4: it is not a mapping or a list"),
    ({"dt.x": "1"}, "dt", "expected a number"),
    ({"max_time": "soon"}, "max_time", "expected a number"),
    ({"robots[0].pose": "[1, 1, 0, 0]"}, "robots[0].pose", "[x, y, heading_deg]"),
    ({"max_tim": "3"}, "max_tim", "did you mean 'max_time'"),
], ids=["index", "name", "into-scalar", "scalar-made-mapping", "value-type", "value-shape", "unknown-key"])
def test_bad_set_override(write_yaml, override, key, expected):
    err = load_error(write_yaml, scenario(ROBOT), overrides=override)
    assert err.key == key and expected in str(err)


@pytest.mark.parametrize("ref, expected", [
    ("nosuchmodule_xyz:Bot", "cannot import controller module 'nosuchmodule_xyz'"),
    ("controllers.basic_motion:Constnt", "did you mean 'Constant'?"),
    ("controllers.basic_motion", "must be 'module:Class'"),
    ("ctl/missing.py:Bot", "controller file not found"),
    ("ctl/broken.py:Bot", "importing"),
    ("ctl/notctl.py:Thing", "not an arena.Controller subclass"),
    (":0", "must be 'module:Class'"),                  # found by a random --set: was a ValueError
    ("controllers.basic_motion:", "must be 'module:Class'"),
    (".relative:Bot", "cannot import controller module '.relative'"),
], ids=["module", "attribute", "no-colon", "file", "syntax-error", "not-a-controller", "no-module", "no-class",
        "relative"])
def test_controller_that_cannot_be_imported(write_yaml, ref, expected):
    write_yaml("ctl/broken.py", "def oops(:\n")
    write_yaml("ctl/notctl.py", "class Thing:\n    pass\n")
    err = load_error(write_yaml, scenario(ROBOT + f"    controller: {{class: '{ref}'}}\n"))
    assert err.key == "robots[0].controller" and err.line == 7 and expected in str(err)


def test_controller_with_bad_params(write_yaml):
    err = load_error(write_yaml, scenario(ROBOT + "    controller: {class: 'controllers.basic_motion:Constant', "
                                                  "params: {speed: 1}}\n"))
    # the params are checked against Constant's signature: the key path names the parameter
    assert err.key == "robots[0].controller.params.speed" and err.line is not None
    assert "unknown parameter 'speed' of Constant" in str(err) and "it takes: v, omega, vy" in str(err)
    err = load_error(write_yaml, scenario(ROBOT + "    controller: 42\n"))
    assert err.key == "robots[0].controller" and "'module:Class'" in str(err)


def test_controller_missing_a_sensor_fails_at_load(write_yaml):
    """DESIGN §5: a controller that needs a sensor the robot lacks fails at load time."""
    err = load_error(write_yaml, scenario(ROBOT.replace("sensors: [{type: pose}]", "sensors: []")
                                          + "    goal: [3, 2]\n    controller: controllers.goto_pid:GotoPID\n"))
    assert err.key == "robots[0].controller" and "no pose sensor" in str(err)


def test_bad_polygons(write_yaml):
    err = load_error(write_yaml, scenario(world="world: {size: [4, 3], obstacles: "
                                                "[{type: polygon, points: [[0, 0], [1, 1], [1, 0], [0, 1]]}]}"))
    assert err.key == "world.obstacles[0]" and "self-intersections" in str(err)
    err = load_error(write_yaml, scenario(ROBOT.replace("{type: circle, radius: 0.15}",
                                                        "{type: polygon, points: [[0, 0], [1, 0], [0.2, 0.2], [0, 1]]}")))
    assert err.key == "robots[0].model.shape" and "convex" in str(err)


def test_nothing_is_half_loaded(write_yaml):
    """A scenario either loads whole or not at all: the second robot's error leaves no Simulation."""
    two = ROBOT + ROBOT.replace("r1", "r2").replace("[1, 1, 0]", "[9, 9, 0]")
    path = write_yaml("s.yaml", scenario(two))
    with pytest.raises(ConfigError, match="outside the world"):
        arena.load(path)
    assert arena.load(path, overrides={"robots.r2.pose": [3, 2, 0]}).robots[1].name == "r2"
