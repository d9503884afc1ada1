"""Range sensors read in groups (arena.sensors.range.RangeSensor, SensingFrame.reading): every
range sensor due in a step is cast in one batch per class and ray count, with noise and range
limits applied to all at once. The readings must be bit for bit those of reading each sensor
alone, with the noise drawn from each sensor's own generator in the same order, and exact
against geometry with a known answer."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given, settings, strategies as st

import arena
from arena.sensors.range import IR, Lidar, RangeSensor, Sonar

MODEL = {"shape": {"type": "circle", "radius": 0.2},
         "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1}}


def _noise(rng: np.random.Generator) -> dict[str, Any]:
    kind = int(rng.integers(0, 4))
    return {"sigma": [0.0, 0.02, 0.05, 0.0][kind], "proportional": bool(rng.random() < 0.5),
            "dropout": [0.0, 0.0, 0.1, 0.3][kind]}


def _sensor(rng: np.random.Generator, i: int) -> dict[str, Any]:
    kind = rng.choice(["lidar", "lidar", "sonar", "ir"])
    rate = float(rng.choice([10.0, 20.0, 50.0]))
    mount = [float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-90, 90))]
    base = {"name": f"s{i}", "type": str(kind), "rate": rate, "mount": mount, "noise": _noise(rng)}
    if kind == "lidar":
        beams = int(rng.choice([1, 7, 36, 90]))
        return {**base, "beams": beams, "fov_deg": float(rng.choice([360.0, 180.0, 45.0])),
                "range": [float(rng.uniform(0.01, 0.3)), float(rng.uniform(1.0, 8.0))]}
    if kind == "sonar":
        return {**base, "count": int(rng.integers(1, 5)), "end_deg": float(rng.uniform(0, 300)),
                "rays": int(rng.integers(1, 6)), "ring_radius": float(rng.choice([0.0, 0.1])),
                "max_incidence_deg": float(rng.uniform(20, 90)), "range": [0.03, float(rng.uniform(1.0, 5.0))]}
    return {**base, "output": str(rng.choice(["distance", "voltage"])), "resolution": float(rng.choice([0.0, 0.01])),
            "servo_deg": float(rng.uniform(-60, 60))}


def random_scene(seed: int, n_robots: int) -> arena.Simulation:
    """Robots with random range sensors (kinds, sizes, rates, noise, limits) among random
    rects and circles in a 12 x 10 m room."""
    rng = np.random.default_rng(seed)
    spots = np.array([(0.6 + 1.1 * (i % 10), 0.6 + 1.1 * (i // 10)) for i in range(n_robots)])
    obstacles = []
    for _ in range(int(rng.integers(0, 12))):
        c = rng.uniform([0.5, 0.5], [11.5, 9.5])
        size = float(rng.uniform(0.1, 0.5))        # a circle's radius, half a rect's side
        if np.min(np.hypot(*(spots - c).T)) < 0.2 + 1.5 * size + 0.05:
            continue                               # clear of every robot
        centre = [float(c[0]), float(c[1])]
        obstacles.append({"type": "circle", "center": centre, "radius": size} if rng.random() < 0.5
                         else {"type": "rect", "center": centre, "size": [2 * size, 2 * size],
                               "heading_deg": float(rng.uniform(0, 90))})
    robots = []
    for i, (x, y) in enumerate(spots):
        sensors = [_sensor(rng, k) for k in range(int(rng.integers(1, 4)))]
        robots.append({"name": f"r{i}", "pose": [float(x), float(y), float(rng.uniform(-180, 180))],
                       "model": {**MODEL, "sensors": sensors}})
    doc = {"seed": seed, "dt": 0.01, "world": {"size": [12.0, 10.0], "obstacles": obstacles}, "robots": robots}
    return arena.load_text(yaml.safe_dump(doc))


def _fields(reading: Any) -> dict[str, Any]:
    return {k: v for k, v in reading._asdict().items() if k != "servo"}


def _assert_same(a: Any, b: Any, what: str) -> None:
    fa, fb = _fields(a), _fields(b)
    assert fa.keys() == fb.keys(), what
    for k in fa:
        if isinstance(fa[k], np.ndarray) or isinstance(fb[k], np.ndarray):
            np.testing.assert_array_equal(fa[k], fb[k], err_msg=f"{what}.{k}")
        else:
            assert fa[k] == fb[k], f"{what}.{k}"


def _old_noise(ranges: np.ndarray, noise: dict[str, Any], rng: np.random.Generator) -> np.ndarray:
    """The range noise as a single sensor applied it before sensors were read in groups."""
    out = np.array(ranges, dtype=np.float64)
    sigma = noise["sigma"]
    if sigma > 0.0:
        scale = sigma * out if noise["proportional"] else sigma
        z = rng.standard_normal(out.shape)
        finite = np.isfinite(out)
        with np.errstate(invalid="ignore"):
            out[finite] = (out + z * scale)[finite] if np.ndim(scale) else out[finite] + z[finite] * scale
    if noise["dropout"] > 0.0:
        out[rng.random(out.shape) < noise["dropout"]] = np.inf
    return out


def _lidar_alone(frame: Any, sensor: Lidar) -> np.ndarray:
    """A lidar's ranges from its own rays cast alone, its own noise, its limits (the old path)."""
    origins, directions = sensor.rays(frame)
    hits = frame.cast(origins, directions, sensor.range_max, sensor.index)
    out = _old_noise(hits.ranges, sensor.noise, sensor.rng)
    finite = np.isfinite(out)
    out[finite] = np.maximum(out[finite], sensor.range_min)
    out[out > sensor.range_max] = np.inf
    return out


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n_robots=st.integers(1, 30), steps=st.integers(0, 12))
def test_grouped_readings_are_those_of_each_sensor_alone(seed, n_robots, steps):
    """On random scenes, the readings of a step's batch equal, bit for bit, those of reading
    each sensor alone (a group of one) from the same generator state; a lidar's equal the
    old single-sensor path (its rays cast alone, the noise drawn as before)."""
    sim = random_scene(seed, n_robots)
    for _ in range(steps):
        sim.step()
    frame = sim.frame
    frame.update(frame.t, 0, frame.poses)          # step 0: every sensor is due
    sensors = [s for r in sim.robots for s in r.sensors if isinstance(s, RangeSensor)]
    states = [s.rng.bit_generator.state for s in sensors]
    batched = [frame.reading(s) for s in sensors]
    assert not frame._readings                    # every batched reading served once
    for s, state in zip(sensors, states):
        s.rng.bit_generator.state = state
    alone = [frame._read([s])[0] for s in sensors]
    for s, a, b in zip(sensors, batched, alone):
        _assert_same(a, b, f"{s.robot.name}.{s.name}")
    for s, state, b in zip(sensors, states, batched):
        if isinstance(s, Lidar):
            s.rng.bit_generator.state = state
            np.testing.assert_array_equal(b.ranges, _lidar_alone(frame, s), err_msg=s.name)


def test_the_generators_advance_as_sampling_each_alone_does():
    """After a batch, each sensor's generator is where sampling it alone leaves it: the next
    draws agree."""
    sim = random_scene(7, 12)
    frame = sim.frame
    sensors = [s for r in sim.robots for s in r.sensors if isinstance(s, RangeSensor)]
    frame.update(frame.t, 0, frame.poses)
    states = [s.rng.bit_generator.state for s in sensors]
    for s in sensors:
        frame.reading(s)
    after_batch = [s.rng.random() for s in sensors]
    for s, state in zip(sensors, states):
        s.rng.bit_generator.state = state
        frame._read([s])
    assert after_batch == [s.rng.random() for s in sensors]


def test_batched_lidars_among_robots_are_exact():
    """Many lidar robots on a grid in a room: every beam reads the nearest of the walls and
    the other robots' circles along it, by the closed forms (slab distance; the ray-circle
    root t = -b - sqrt(b² - c)), for every robot of the one batch."""
    n, r = 25, 0.2
    robots = []
    rng = np.random.default_rng(3)
    for i in range(n):
        pose = [1.0 + 2.0 * (i % 5) + float(rng.uniform(-0.3, 0.3)), 1.0 + 2.0 * (i // 5) + float(rng.uniform(-0.3, 0.3)),
                float(rng.uniform(-180, 180))]
        robots.append({"name": f"r{i}", "pose": pose, "model": {
            **MODEL, "shape": {"type": "circle", "radius": r},
            "sensors": [{"name": "lidar", "type": "lidar", "beams": 72, "range": [0.01, 30.0]}]}})
    sim = arena.load_text(yaml.safe_dump({"world": {"size": [10.0, 10.0]}, "robots": robots}))
    poses = np.array(sim.frame.poses)
    for i, robot in enumerate(sim.robots):
        scan = robot.sensors[0].reading
        x, y, th = poses[i]
        ang = th + scan.angle_min + scan.angle_increment * np.arange(len(scan.ranges))
        dx, dy = np.cos(ang), np.sin(ang)
        with np.errstate(divide="ignore"):
            tx = np.where(dx > 0, (10.0 - x) / dx, np.where(dx < 0, -x / dx, np.inf))
            ty = np.where(dy > 0, (10.0 - y) / dy, np.where(dy < 0, -y / dy, np.inf))
        best = np.minimum(tx, ty)
        for j in range(n):
            if j == i:
                continue
            fx, fy = x - poses[j, 0], y - poses[j, 1]
            b = fx * dx + fy * dy
            disc = b * b - (fx * fx + fy * fy - r * r)
            with np.errstate(invalid="ignore"):
                t = np.where(disc >= 0, -b - np.sqrt(disc), np.inf)
            best = np.minimum(best, np.where(t >= 0, t, np.inf))
        np.testing.assert_allclose(scan.ranges, best, rtol=0, atol=1e-9, err_msg=robot.name)


@pytest.mark.parametrize("cls", [Lidar, Sonar, IR])
def test_every_range_sensor_reads_through_the_group_mechanism(cls):
    """Lidar, sonar and IR share one mechanism: their sample is the frame's reading, their
    finish of one sample is the group's of one row."""
    assert cls.sample is RangeSensor.sample and cls.readings_of.__func__ is RangeSensor.readings_of.__func__
    assert cls.finish is RangeSensor.finish
