"""Readings reach the controller by sensor name and, with ``record: {sensors: true}``, the
recorded run (JSON, inf written as a string): every reading in its record form and
sampling order, streamed to JSON, at the cost of its numbers."""

from __future__ import annotations

import json
import tracemalloc

import numpy as np
import yaml

import arena
from arena.recording import SensorLog, _finite
from arena.sensors.readings import Bump, Encoders, Scan

DOC = {
    "dt": 0.01, "max_time": 0.5, "record": {"sensors": True},
    "world": {"size": [4, 4]},
    "robots": [{"name": "r1", "pose": [1, 2, 0],
                "model": {"shape": {"type": "circle", "radius": 0.15},
                          "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                          "sensors": [{"name": "front", "type": "lidar", "beams": 3, "fov_deg": 180,
                                       "range": [0.05, 2.5]},
                                      {"name": "bump", "type": "bump_ring"},
                                      {"name": "enc", "type": "encoders"}]}}],
}


def test_observation_by_name_and_recorded_run(tmp_path):
    seen = []

    def step(obs):
        seen.append((obs["front"], obs["bump"], obs["enc"]))
        return arena.Twist(0.2)

    sim = arena.load_text(yaml.safe_dump(DOC))
    sim.attach_controller(sim.robots[0], arena.controller.FunctionController(step))
    result = sim.run()
    scan, bump, enc = seen[-1]
    assert isinstance(scan, Scan) and isinstance(bump, Bump) and isinstance(enc, Encoders)
    assert np.isinf(scan.ranges[1]) and abs(scan.ranges[0] - 2.0) < 1e-9   # ahead: wall 2.9 m away
    lidar = [e for e in result.sensors if e["sensor"] == "front"]
    assert [e["t"] for e in lidar] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]      # 10 Hz from t = 0
    assert sum(e["sensor"] == "enc" for e in result.sensors) == 51        # every step
    path = result.to_json(tmp_path / "run.json", trajectories=False)
    data = json.loads(path.read_text())
    first = data["sensors"][0]
    assert first["robot"] == "r1" and first["sensor"] == "front"
    assert first["reading"]["ranges"][1] == "inf"
    assert abs(first["reading"]["ranges"][0] - 2.0) < 1e-9


def test_not_recorded_by_default():
    doc = dict(DOC, record={})
    result = arena.load_text(yaml.safe_dump(doc)).run()
    assert result.sensors == [] and "sensors" not in result.to_dict()


# --- the sensor log: content, order, JSON, memory ---------------------------------------------------

ALL = [{"name": "pose", "type": "pose"},
       {"name": "lidar", "type": "lidar", "beams": 7, "fov_deg": 270, "range": [0.05, 3.0], "rate": 10,
        "noise": {"sigma": 0.01, "dropout": 0.1}},
       {"name": "bump", "type": "bump_ring", "count": 4, "start_deg": 0, "end_deg": 270},
       {"name": "sonar", "type": "sonar", "count": 2, "start_deg": 0, "end_deg": 90, "rate": 20},
       {"name": "ir", "type": "ir", "output": "voltage"},
       {"name": "enc", "type": "encoders"}, {"name": "gps", "type": "gps", "rate": 5, "probability": 0.5},
       {"name": "compass", "type": "compass"}, {"name": "imu", "type": "imu"},
       {"name": "objects", "type": "objects"}]


def _all_sensors_run(max_time: float = 1.5):
    robots = [{"name": f"r{i}", "pose": [0.5 + i, 2.0, 90.0 * i],
               "model": {"shape": {"type": "circle", "radius": 0.15},
                         "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                         "sensors": ALL},
               "controller": {"class": "controllers.basic_motion:Constant", "params": {"v": 0.4, "omega": 0.3}}}
              for i in range(3)]
    doc = {"dt": 0.02, "max_time": max_time, "seed": 4, "record": {"sensors": True},
           "world": {"size": [4, 4], "obstacles": [{"type": "circle", "center": [2.0, 3.2], "radius": 0.3,
                                                    "movable": True, "mass": 0.3}]},
           "robots": robots}
    return arena.load_text(yaml.safe_dump(doc))


def test_sensor_log_holds_every_reading_in_record_form_and_order():
    """Each entry equals what ``Sensor.record`` gave at the sample (observed by a hook on
    every sensor), in sampling order: robots, then their sensors, step by step."""
    sim = _all_sensors_run()
    expected = []
    for robot in sim.robots:   # the first readings, taken while loading
        for sensor in robot.sensors:
            expected.append({"t": 0.0, "robot": robot.name, "sensor": sensor.name,
                             "reading": sensor.record(sensor.reading)})
    add = sim.sensor_log.add

    def spy(robot, sensor, t):
        expected.append({"t": t, "robot": robot, "sensor": sensor.name, "reading": sensor.record(sensor.reading)})
        add(robot, sensor, t)
    sim.sensor_log.add = spy
    result = sim.run()
    log = result.sensors
    assert len(log) == len(expected) > 500
    assert json.dumps(list(log)) == json.dumps(expected)              # same values, types, key order
    same = lambda a, b: json.dumps(a) == json.dumps(b)   # noqa: E731  (NaN fixes: NaN != NaN)
    assert same(log[0], expected[0]) and same(log[-1], expected[-1]) and same(log[3:9], expected[3:9])
    picks = np.random.default_rng(0).integers(0, len(log), 25)
    assert all(same(log[int(i)], expected[int(i)]) for i in picks)
    n = len(log)
    sim.max_time += 1.0
    sim.step()                                                          # a snapshot does not grow
    assert len(log) == n and len(sim.result().sensors) > n


def test_json_streams_the_log_as_one_document(tmp_path):
    """``to_json`` writes exactly the text ``json.dumps`` of the whole result would."""
    result = _all_sensors_run(0.5).run()
    path = result.to_json(tmp_path / "run.json", trajectories=False)
    assert path.read_text() == json.dumps(_finite(result.to_dict()), indent=1) + "\n"
    with_traj = json.loads(result.to_json(tmp_path / "t.json").read_text())
    assert with_traj["sensors"] == json.loads(path.read_text())["sensors"]
    assert with_traj["robots"]["r0"]["trajectory_file"] == "t.trajectories.csv"


def test_sensor_log_keeps_readings_whose_fields_change_type():
    """A (custom) sensor whose readings change type, shape or fields is logged as given."""
    from arena.sensors.base import Sensor

    class Odd(Sensor):
        pass
    odd = Odd("odd", {}, None)
    values = [1.5, 2.5, None, np.arange(3.0), np.arange(4.0), np.int64(3), True, (1, "a"), (1, "a"),
              {"a": 1.0}, {"a": np.array([1, 2])}, {"b": 2}, "text", np.float32(0.25)]
    log = SensorLog()
    expected = []
    for k, v in enumerate(values):
        odd.reading = v
        log.add("r", odd, 0.1 * k)
        expected.append({"t": 0.1 * k, "robot": "r", "sensor": "odd", "reading": odd.record(v)})
    got = list(log.snapshot())
    assert json.dumps(_finite(got)) == json.dumps(_finite(expected))


def test_recorded_sensors_cost_their_payload_not_python_objects():
    """A long recorded run (a 180-beam lidar at 3 Hz and a pose sensor at 20 Hz): the
    memory allocated between minute 2 and minute 20 is the readings' raw numbers (float64
    ranges, scalars, time and order) within 15 % and one storage chunk: flat per reading."""
    doc = {"dt": 0.05, "max_time": 1200.0, "record": {"rate": 1, "max_points": 100, "sensors": True},
           "world": {"size": [10, 10]},
           "robots": [{"name": "r1", "pose": [5, 4, 0],
                       "model": {"shape": {"type": "circle", "radius": 0.15},
                                 "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                                 "sensors": [{"name": "lidar", "type": "lidar", "beams": 180, "rate": 3,
                                              "range": [0.05, 8.0]},
                                             {"name": "pose", "type": "pose", "rate": 20}]}}]}
    sim = arena.load_text(yaml.safe_dump(doc))
    sim.attach_controller(sim.robot("r1"), arena.load_controller(lambda obs: arena.Twist(0.5, 0.5)))
    for _ in range(int(120 / sim.dt)):
        sim.step()
    n0 = len(sim.sensor_log)
    tracemalloc.start()
    try:
        before, _ = tracemalloc.get_traced_memory()
        sim.run()
        after, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    scans = round(1080 * 20 / 7)              # 3 Hz at dt 0.05: every 7 steps
    poses = 1080 * 20
    assert len(sim.sensor_log) - n0 == scans + poses
    raw = scans * (180 * 8 + 4 * 8 + 16) + poses * (3 * 8 + 16)
    grew = after - before
    assert 0.95 * raw <= grew <= 1.15 * raw + 1.1 * 2 ** 20, (grew, raw)
