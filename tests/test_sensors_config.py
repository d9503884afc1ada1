"""Bad sensor input is a ConfigError naming the file, the key path and what was expected."""

from __future__ import annotations

import pytest
import yaml

import arena
from arena.errors import ConfigError


def load_with(sensors, write_yaml):
    path = write_yaml("robot_world.yaml", {
        "world": {"size": [4, 4]},
        "robots": [{"name": "r1", "pose": [2, 2, 0],
                    "model": {"shape": {"type": "circle", "radius": 0.15},
                              "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                              "sensors": sensors}}]})
    return arena.load(path)


@pytest.mark.parametrize("sensor, key, message", [
    ({"type": "lidar", "beams": 0}, "sensors[0].beams", "expected an integer > 0"),
    ({"type": "lidar", "beams": -5}, "sensors[0].beams", "expected an integer > 0"),
    ({"type": "lidar", "beams": 2.5}, "sensors[0].beams", "expected an integer"),
    ({"type": "lidar", "fov_deg": 400}, "sensors[0].fov_deg", "fov_deg <= 360"),
    ({"type": "lidar", "range": [5, 1]}, "sensors[0].range", "min < max"),
    ({"type": "lidar", "range": [1, 1]}, "sensors[0].range", "min < max"),
    ({"type": "sonar", "range": [2, 0.5]}, "sensors[0].range", "min < max"),
    ({"type": "ir", "range": [0.8, 0.1]}, "sensors[0].range", "min < max"),
    ({"type": "sonar", "cone_deg": 0}, "sensors[0].cone_deg", "> 0"),
    ({"type": "sonar", "max_incidence_deg": 120}, "sensors[0].max_incidence_deg", "<= 90"),
    ({"type": "bump_ring", "count": 0}, "sensors[0].count", "> 0"),
    ({"type": "bump_ring", "start_deg": 90, "end_deg": 0}, "sensors[0].end_deg", "start_deg <= end_deg"),
    ({"type": "lidar", "noise": {"dropout": 1.5}}, "sensors[0].noise.dropout", "<= 1"),
    ({"type": "lidar", "noise": {"sigm": 0.1}}, "sensors[0].noise.sigm", "did you mean 'sigma'"),
    ({"type": "gps", "probability": -0.1}, "sensors[0].probability", ">= 0"),
    ({"type": "ir", "output": "volts"}, "sensors[0].output", "did you mean 'voltage'"),
    ({"type": "lidr"}, "sensors[0].type", "unknown sensor type 'lidr' (did you mean 'lidar'?)"),
    ({"type": "lidar", "rate": 0}, "sensors[0].rate", ">= 0.001 Hz and <= 10 kHz, found 0 Hz"),
])
def test_bad_sensor_config(sensor, key, message, write_yaml):
    with pytest.raises(ConfigError) as info:
        load_with([sensor], write_yaml)
    err = info.value
    assert err.file and err.file.endswith("robot_world.yaml")
    assert err.key and err.key.endswith(key), err.key
    assert message in str(err)


def test_duplicate_sensor_names(write_yaml):
    with pytest.raises(ConfigError, match=r"sensors\[1\]\.name: duplicate sensor name 'front'"):
        load_with([{"name": "front", "type": "lidar"}, {"name": "front", "type": "sonar"}], write_yaml)


def test_unnamed_sensors_are_numbered(write_yaml):
    sim = load_with([{"type": "sonar"}, {"type": "sonar"}, {"type": "bump_ring"}], write_yaml)
    assert [s.name for s in sim.robots[0].sensors] == ["sonar", "sonar2", "bump_ring"]


def test_shipped_robot_models_load(repo):
    """The robots/ models carry the book's demo sensor sets (§22.5-22.6) and validate."""
    from arena.config.scenario import robot_model_schema
    from arena.config.schema import Ctx
    expect = {"diff_bump.yaml": {"pose", "bump_ring"},
              "diff_gps.yaml": {"pose", "gps", "encoders", "compass"},
              "diff_lidar_touch.yaml": {"pose", "lidar", "bump_ring", "encoders"},
              "diff_sonar_ir.yaml": {"pose", "sonar", "ir", "bump_ring"}}
    for name, types in expect.items():
        path = repo / "robots" / name
        model = robot_model_schema().check(yaml.safe_load(path.read_text()), Ctx(file=str(path)))
        assert types <= {s["type"] for s in model.sensors}, name
        assert "pose" in {s["name"] for s in model.sensors}
