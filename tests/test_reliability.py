"""Every bad input a clean error, every accepted scenario a finite run.

Bounds on every number of every schema, controller parameters checked against the
controller's signature, controller faults (raising, exiting, sleeping) ending only their
robot, a non-finite pose ending its robot, the physics sub-step count (speed, tip speed,
drive force, pushed objects) with its cap, and ``validate --no-import`` running no user code.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

import arena
from arena.cli.main import main
from arena.config import params as params_mod
from arena.config.registry import DRIVES, SECTIONS, SENSORS, SHAPES
from arena.config.robot import robot_model_schema
from arena.config.scenario import scenario_schema
from arena.config.schema import Either, ListOf, Mapping, Nullable, Number, Typed, Vec
from arena.config.specs import Build
from arena.config.world import world_schema
from arena.errors import ConfigError
from arena.sim import MAX_SUBSTEPS


def _load(doc: dict, **kwargs) -> arena.Simulation:
    return arena.load_text(yaml.safe_dump(doc), **kwargs)


def _robot(model: dict, pose=(1.0, 1.0, 0.0), name="r1", controller=None) -> dict:
    out = {"name": name, "pose": list(pose), "model": model}
    if controller is not None:
        out["controller"] = controller
    return out


def _scenario(robots: list, world: dict | None = None, **top) -> dict:
    return {"max_time": 2.0, "dt": 0.01, **top, "world": world or {"size": [6, 4]}, "robots": robots}


# bounds on every number ---------------------------------------------------------------------------

def _numbers(spec, path="", seen=None):
    """Every Number spec reachable from ``spec``, with a path naming where it is."""
    seen = set() if seen is None else seen
    if id(spec) in seen:
        return
    seen.add(id(spec))
    if isinstance(spec, Number):
        yield path, spec
    elif isinstance(spec, Build):
        yield from _numbers(spec.spec, path, seen)
    elif isinstance(spec, Typed):
        for name, schema in spec.registry().items():
            yield from _numbers(schema, f"{path}<{name}>", seen)
    elif isinstance(spec, Mapping):
        for key, f in spec.fields.items():
            yield from _numbers(getattr(f, "spec", f), f"{path}.{key}", seen)
    elif isinstance(spec, (ListOf, Vec)):
        yield from _numbers(spec.item, f"{path}[]", seen)
    elif isinstance(spec, Either):
        for option in spec.options:
            yield from _numbers(option, path, seen)
    elif isinstance(spec, Nullable):
        yield from _numbers(spec.spec, path, seen)


def test_every_number_of_every_schema_has_a_lower_and_an_upper_bound():
    roots = [scenario_schema(), world_schema(), robot_model_schema(), *SHAPES.schemas().values(),
             *DRIVES.schemas().values(), *SENSORS.schemas().values(), *SECTIONS.schemas().values()]
    found = {}
    for root in roots:
        for path, spec in _numbers(root):
            found[path] = spec
    assert len(found) > 60
    unbounded = [p for p, s in found.items()
                 if (s.ge is None and s.gt is None) or ((s.le is None and s.lt is None) and not s.allow_inf)]
    assert unbounded == []


@pytest.mark.parametrize("where, key, value, expected", [
    ("model", "mass", 1e308, ">= 1 g and <= 10 t"),
    ("model", "mass", 5e-324, ">= 1 g"),
    ("shape", "radius", 1e-300, ">= 1 mm and <= 100 m"),
    ("drive", "wheel_radius", 1e9, "<= 10 m"),
    ("drive", "max_wheel_speed", 1e30, "<= 10000 rad/s"),
    ("top", "dt", 1e-9, ">= 0.1 ms"),
    ("record", "max_points", 10 ** 12, "<= 1e+07"),
    ("record", "rate", 1e-308, ">= 0.001 Hz"),
    ("sensor", "beams", 10 ** 9, "<= 100000"),
])
def test_out_of_bounds_numbers_are_located_errors(diff_model, where, key, value, expected):
    model = diff_model()
    doc = _scenario([_robot(model)])
    target = {"model": model, "shape": model["shape"], "drive": model["drive"], "top": doc}.get(where)
    if where == "record":
        doc["record"] = {key: value}
    elif where == "sensor":
        model["sensors"].append({"type": "lidar", key: value})
    else:
        target[key] = value
    with pytest.raises(ConfigError) as info:
        _load(doc)
    assert info.value.line is not None and info.value.key.endswith(key)
    assert "out of range" in str(info.value) and expected in str(info.value)


def test_long_lists_are_refused_before_their_items_are_read(diff_model):
    doc = _scenario([_robot(diff_model(), pose=(1 + i % 5, 1 + i // 5 % 3, 0), name=f"r{i}") for i in range(1001)],
                    world={"size": [100, 100]})
    with pytest.raises(ConfigError, match=r"robots: expected a list of 0 to 1,000 items"):
        _load(doc)


@pytest.mark.parametrize("points", [
    [[0.5, 0.5], [0.5 + 1e-9, 0.5], [0.5, 0.5 + 1e-9]],      # a nanometre triangle
    [[0, 0], [2, 0], [2, 1e-5]],                              # a sliver
])
def test_tiny_and_thin_polygons_are_refused_at_load(diff_model, points):
    world = {"size": [6, 4], "obstacles": [{"type": "polygon", "points": points}]}
    with pytest.raises(ConfigError, match="polygon is too thin") as info:
        _load(_scenario([_robot(diff_model(), pose=(4, 3, 0))], world=world))
    assert info.value.key == "world.obstacles[0]" and info.value.line is not None


def test_a_robot_placed_on_a_movable_obstacle_is_refused(diff_model):
    world = {"size": [6, 4], "obstacles": [{"type": "circle", "center": [1.2, 1.0], "radius": 0.2,
                                            "movable": True, "name": "puck"}]}
    with pytest.raises(ConfigError, match=r"at \(1, 1\) overlaps movable obstacle 'puck'"):
        _load(_scenario([_robot(diff_model())], world=world))


def test_a_map_image_over_the_pixel_limit_is_refused_before_decoding(write_yaml, write_png, monkeypatch, tmp_path):
    from arena.config import maps
    monkeypatch.setattr(maps, "MAX_PIXELS", 100)
    write_png("m.png", np.full((20, 20), 254))
    path = write_yaml("s.yaml", textwrap.dedent("""\
        world: {size: [4, 3], map: {image: m.png, resolution: 0.1}}
        robots: []
        """))
    with pytest.raises(ConfigError, match="20 x 20 pixels, over the 0.0001 Mpx a map may have") as info:
        arena.load(path)
    assert info.value.key == "world.map.image" and info.value.line == 1


# controller params ----------------------------------------------------------------------------------

def test_shipped_controllers_params_are_checked_with_their_location(diff_model):
    doc = _scenario([_robot(diff_model(), controller={"class": "arena.controllers.drive_demos:Script",
                                                     "params": {"steps": [{"duration": 10 ** 400, "twist": {}}]}})])
    with pytest.raises(ConfigError) as info:
        _load(doc)
    assert info.value.key == "robots[0].controller.params.steps[0].duration" and info.value.line is not None

    doc["robots"][0]["controller"] = {"class": "arena.controllers.wavefront:Wavefront", "params": {"resolution": 1e-4}}
    with pytest.raises(ConfigError, match=r"params\.resolution: out of range: expected a number >= 5 mm"):
        _load(doc)
    doc["robots"][0]["controller"] = {"class": "arena.controllers.basic_motion:Constant", "params": {"vv": 1}}
    with pytest.raises(ConfigError, match=r"unknown parameter 'vv' of Constant \(did you mean 'v'\?\)"):
        _load(doc)
    doc["robots"][0]["controller"] = {"class": "arena.controllers.games:Sweeper", "params": {"lanes": [[0, 0]]}}
    with pytest.raises(ConfigError) as info:
        _load(doc)
    assert info.value.key == "robots[0].controller.params.lanes[0]" and "YList" not in str(info.value)


def test_params_come_as_plain_values_of_their_annotation():
    class C(arena.Controller):
        def __init__(self, k: float = 1.0, n: int = 2, pts: list[list[float]] | None = None, data=None):
            self.values = (k, n, pts, data)
    out = params_mod.check_params(C, {"k": 3, "n": 4.0, "pts": [[1, 2]], "data": {"a": [1]}}, params_mod.Ctx())
    assert out == {"k": 3.0, "n": 4, "pts": [[1.0, 2.0]], "data": {"a": [1]}}
    assert type(out["k"]) is float and type(out["n"]) is int and type(out["pts"]) is list
    with pytest.raises(ConfigError, match="missing required parameter 'x'"):
        params_mod.check_params(type("D", (arena.Controller,), {"__init__": lambda self, x: None}), {},
                                params_mod.Ctx())


# controller faults -------------------------------------------------------------------------------------

FAULTS = '''
import sys, time
import arena

class Broken(Exception):
    def __str__(self):
        raise RuntimeError("no message for you")

class Exits(arena.Controller):
    def step(self, obs):
        sys.exit(3)

class BrokenStr(arena.Controller):
    def step(self, obs):
        raise Broken()

class BadInit(arena.Controller):
    def __init__(self):
        raise ValueError("init failed")

class BadReset(arena.Controller):
    def reset(self, robot):
        raise KeyError("reset failed")

class Sleeper(arena.Controller):
    def step(self, obs):
        time.sleep(60)

class Good(arena.Controller):
    def step(self, obs):
        return arena.Twist(0.2)
'''


@pytest.fixture
def faults(tmp_path):
    (tmp_path / "faults.py").write_text(FAULTS)
    return tmp_path


@pytest.mark.parametrize("name, call, text", [
    ("Exits", "step", "SystemExit(3)"), ("BrokenStr", "step", "Broken (its message cannot be shown)"),
    ("BadInit", "__init__", "ValueError: init failed"), ("BadReset", "reset", "KeyError: 'reset failed'"),
])
def test_a_faulty_controller_ends_its_robot_and_the_others_go_on(faults, diff_model, name, call, text):
    doc = _scenario([_robot(diff_model(), controller=f"faults.py:{name}"),
                     _robot(diff_model(), pose=(1, 3, 0), name="r2", controller="faults.py:Good")], max_time=1.0)
    path = faults / "s.yaml"
    path.write_text(yaml.safe_dump(doc))
    result = arena.load(path).run()
    bad, good = result.robots["r1"], result.robots["r2"]
    assert bad.status == "error" and bad.reason == f"controller {call}() raised {text}"
    assert "Traceback" in bad.error
    assert good.status == "timeout" and good.path_length == pytest.approx(0.2, abs=0.02)
    events = [e for e in result.events if e["type"] == "controller_error"]
    assert events == [{"t": events[0]["t"], "type": "controller_error", "robot": "r1", "message": text, "call": call}]


def test_the_wall_limit_stops_a_sleeping_controller_and_a_long_run(faults, diff_model):
    doc = _scenario([_robot(diff_model(), controller="faults.py:Sleeper"),
                     _robot(diff_model(), pose=(1, 3, 0), name="r2", controller="faults.py:Good")], max_time=1e6)
    path = faults / "s.yaml"
    path.write_text(yaml.safe_dump(doc))
    result = arena.load(path, wall_limit=0.5).run()
    assert result.robots["r1"].status == "error" and "over the wall-clock limit of 0.5 s" in result.robots["r1"].reason
    assert result.robots["r2"].status == "timeout" and result.robots["r2"].reason == "wall-clock limit of 0.5 s reached"
    assert result.wall_time < 5.0 and 0 < result.sim_time < 1e6


def test_arena_run_writes_the_result_of_a_controller_that_exits(faults, diff_model, capsys):
    doc = _scenario([_robot(diff_model(), controller="faults.py:Exits"),
                     _robot(diff_model(), pose=(1, 3, 0), name="r2", controller="faults.py:Good")], max_time=0.5)
    (faults / "s.yaml").write_text(yaml.safe_dump(doc))
    code = main(["run", str(faults / "s.yaml"), "--out", str(faults / "r.json"), "--wall-limit", "30"])
    assert code == 1 and (faults / "r.json").exists()
    assert "SystemExit(3)" in capsys.readouterr().err


def test_validate_no_import_runs_no_user_code(tmp_path, diff_model, capsys):
    marker = tmp_path / "imported"
    (tmp_path / "evil.py").write_text(f"open({str(marker)!r}, 'w').write('ran')\nimport arena\n"
                                      "class C(arena.Controller):\n    pass\n")
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(_scenario([_robot(diff_model(), controller="evil.py:C")])))
    assert main(["validate", "--no-import", str(tmp_path / "s.yaml")]) == 0
    assert not marker.exists() and "controllers not imported" in capsys.readouterr().out
    assert main(["validate", str(tmp_path / "s.yaml")]) == 0 and marker.exists()


# physics: non-finite poses, sub-steps ------------------------------------------------------------------

def test_a_non_finite_pose_ends_its_robot_with_error_and_the_run_stays_finite(diff_model):
    sim = _load(_scenario([_robot(diff_model()), _robot(diff_model(), pose=(1, 3, 0), name="r2")]))
    sim.attach_controller(sim.robot("r2"), arena.load_controller(lambda obs: arena.Twist(0.3)))
    for _ in range(10):
        sim.step()
    sim.robot("r1").body.velocity = (math.nan, 0.0)
    result = sim.run()
    r1, r2 = result.robots["r1"], result.robots["r2"]
    assert r1.status == "error" and r1.reason == "non-finite pose" and "non-finite pose (nan" in r1.error
    assert all(math.isfinite(v) for v in r1.final_pose) and np.isfinite(r1.trajectory[:, :4]).all()
    assert r2.status == "timeout" and r2.path_length == pytest.approx(0.3 * 2.0, abs=0.03)


def test_a_step_that_would_need_too_many_sub_steps_is_refused_at_load(diff_model):
    model = diff_model(wheel_radius=10.0, max_wheel_speed=10000.0)
    with pytest.raises(ConfigError, match=rf"robot 'r1' can move .* even in {MAX_SUBSTEPS} physics sub-steps") as info:
        _load(_scenario([_robot(model, pose=(3, 2, 0))], dt=0.1))
    assert info.value.key == "robots[0].model" and info.value.line is not None


def test_sub_steps_follow_the_drive_force_and_the_tip_speed(diff_model):
    stiff = diff_model()
    stiff["max_accel"] = 10000.0
    sim = _load(_scenario([_robot(stiff)], dt=0.1))
    # max_accel h^2 <= half the inscribed radius: h <= sqrt(0.075 / 10000)
    assert sim.substeps == math.ceil(0.1 * math.sqrt(10000.0 / 0.075))
    stick = {"shape": {"type": "rect", "size": [1.0, 0.02]}, "mass": 1.0,
             "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.01,
                       "max_wheel_speed": 20.0}}
    sim = _load(_scenario([_robot(stick, pose=(2, 2, 0))], dt=0.01))
    turn = 0.05 * 20.0 / 0.01                   # r w / L: 100 rad/s
    assert sim.robot("r1").drive.max_turn_rate() == pytest.approx(turn)
    tip = 1.0 + turn * math.hypot(0.5, 0.01)
    assert sim.substeps >= math.ceil(tip * 0.01 / (0.5 * 0.01)) > 1


def _wall_crossings(model: dict, dt: float, wall: float = 0.01, seconds: float = 2.0) -> tuple[float, arena.Simulation]:
    world = {"size": [6, 2], "obstacles": [{"type": "rect", "center": [3.0, 1.0], "size": [wall, 2.0]}]}
    sim = _load(_scenario([_robot(model, pose=(1.0, 1.0, 0.0))], world=world, dt=dt, max_time=seconds))
    sim.attach_controller(sim.robot("r1"), arena.load_controller(lambda obs: arena.Wheels(1e6, 1e6)))
    front = []
    sim.on_step(lambda s: front.append(s.robot("r1").body.position.x))
    sim.run()
    return max(front), sim


@pytest.mark.parametrize("dt", [0.01, 0.1])
def test_a_stiff_drive_does_not_cross_a_thin_wall(diff_model, dt):
    model = diff_model(max_wheel_speed=60.0)     # 3 m/s
    model["max_accel"] = 10000.0
    furthest, sim = _wall_crossings(model, dt)
    assert sim.substeps > 1 and furthest < 3.0 - 0.005        # the centre stays before the wall


# hypothesis: random bodies within the bounds always run finite, within a step budget ------------------

@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mass=st.floats(1e-3, 1e4), radius=st.floats(1e-3, 2.0), wheel=st.floats(1e-3, 1.0),
       speed=st.floats(0.1, 200.0), accel=st.floats(1e-3, 1e4), dt=st.sampled_from([0.01, 0.1]),
       pushed=st.floats(1e-3, 1e4))
def test_random_bodies_within_the_bounds_run_finite(mass, radius, wheel, speed, accel, dt, pushed):
    model = {"shape": {"type": "circle", "radius": radius}, "mass": mass, "max_accel": accel,
             "drive": {"type": "differential", "wheel_radius": wheel, "axle_half_length": max(radius * 0.8, 1e-3),
                       "max_wheel_speed": speed}}
    size = max(6.0, 8 * radius + 2)
    world = {"size": [size, size], "obstacles": [
        {"type": "circle", "center": [size / 2 + 2 * radius + 0.2, size / 2], "radius": 0.1, "movable": True,
         "mass": pushed}]}
    doc = _scenario([_robot(model, pose=(size / 2, size / 2, 0))], world=world, dt=dt, max_time=1.0)
    try:
        sim = _load(doc)
    except ConfigError as exc:            # refused at load (too many sub-steps): a clean, located error
        assert "physics sub-steps" in str(exc) and exc.line is not None
        return
    assert 1 <= sim.substeps <= MAX_SUBSTEPS
    sim.attach_controller(sim.robot("r1"), arena.load_controller(lambda obs: arena.Wheels(1e6, 0.7e6)))
    result = sim.run()
    assert result.steps <= math.ceil(1.0 / dt) + 1
    r = result.robots["r1"]
    assert r.status in ("timeout", "error") and all(math.isfinite(v) for v in r.final_pose)
    assert np.isfinite(r.trajectory[:, :4]).all()
    x, y, _ = r.final_pose
    assert -1 <= x <= size + 1 and -1 <= y <= size + 1          # inside its bordered world


@pytest.mark.parametrize("dt", [0.01, 0.1])
def test_a_pushed_small_puck_does_not_pass_a_one_pixel_bitmap_wall(diff_model, write_png, tmp_path, dt):
    """A 2 cm puck pushed at full speed into a 5 cm bitmap wall stays on its side of it: the
    sub-steps follow the puck's radius, not only the robot's."""
    pixels = np.full((40, 120), 254, dtype=np.uint8)
    pixels[:, 80] = 0                                      # the wall: x = 4.0 .. 4.05 m
    write_png("wall.png", pixels)
    world = {"size": [6, 2], "map": {"image": str(tmp_path / "wall.png"), "resolution": 0.05},
             "obstacles": [{"type": "circle", "center": [1.2, 1.0], "radius": 0.01, "movable": True,
                            "mass": 0.05, "name": "puck"}]}
    model = diff_model(max_wheel_speed=40.0)               # 2 m/s
    sim = _load(_scenario([_robot(model, pose=(0.9, 1.0, 0.0))], world=world, dt=dt, max_time=3.0))
    sim.attach_controller(sim.robot("r1"), arena.load_controller(lambda obs: arena.Wheels(1e6, 1e6)))
    puck = sim.world.movables[0].body
    xs = []
    sim.on_step(lambda s: xs.append(puck.position.x))
    result = sim.run()
    assert sim.substeps >= math.ceil(2.0 * dt / 0.005)
    assert max(xs) < 4.0 and math.isfinite(result.robots["r1"].final_pose[0])
