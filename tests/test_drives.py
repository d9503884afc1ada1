"""Drive classes in the simulator (McGough §5.4, §13.5–13.6): limits, state, pure kinematics.

Each drive is run through the real simulation loop (pymunk control body) and compared with
its own kinematics integrated exactly; bad YAML and bad commands give clear errors.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
import yaml

import arena
from arena.config.schema import Ctx
from arena.controller import FunctionController
from arena.drives import DRIVES, AckermannCommand, DDDCommand, FWSCommand, MecanumWheels
from arena.drives.memo import Memo
from arena.errors import ConfigError, ControllerError
from arena.kinematics import general_fk, integrate_twist

MODELS: dict[str, dict[str, Any]] = {
    "differential": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15,
                     "max_wheel_speed": 20},
    "mecanum": {"type": "mecanum", "wheel_radius": 0.05, "half_wheelbase": 0.2, "half_track": 0.15,
                "max_wheel_speed": 20},
    "ackermann": {"type": "ackermann", "wheel_radius": 0.05, "track": 0.3, "wheelbase": 0.4,
                  "max_wheel_speed": 20, "max_steer_deg": 35, "max_steer_rate_deg": 120},
    "ddd": {"type": "ddd", "wheel_radius": 0.05, "pod_half_axle": 0.15, "pod_offset": 0.25,
            "max_wheel_speed": 20},
    "fws": {"type": "fws", "wheel_radius": 0.05, "half_wheelbase": 0.2, "half_track": 0.2,
            "axle_half_length": 0.06, "max_wheel_speed": 20},
}


def make_drive(kind: str, **over: Any):
    params = dict(MODELS[kind], **over)
    params.pop("type")
    return DRIVES.get(kind)(DRIVES.schemas()[kind].check(params, Ctx(file="test.yaml")))


def scenario(drive: dict[str, Any], pose=(10.0, 10.0, 0.0), max_time: float = 10.0, size=(20, 20),
             dt: float = 0.01) -> str:
    doc = {
        "max_time": max_time, "dt": dt, "world": {"size": list(size)},
        "record": {"rate": 100},
        "robots": [{"name": "r1", "pose": [pose[0], pose[1], math.degrees(pose[2])],
                    "model": {"shape": {"type": "circle", "radius": 0.2}, "mass": 2.0, "drive": drive,
                              "sensors": [{"name": "pose", "type": "pose"}]}}],
    }
    return yaml.safe_dump(doc, sort_keys=False)


def run_with(kind: str, command: Callable[[float, dict], Any], max_time: float = 10.0, **drive_over: Any):
    """Run the drive in the simulator with ``command(t, obs.drive)`` every step."""
    drive = dict(MODELS[kind], **drive_over)
    sim = arena.load_text(scenario(drive, max_time=max_time))
    seen: list[dict] = []

    def step(obs):
        seen.append(obs.drive)
        return command(obs.t, obs.drive)

    sim.attach_controller(sim.robots[0], FunctionController(step))
    return sim, sim.run(), seen


# ------------------------------------------------------------------------------------------
# the registry and bad input
# ------------------------------------------------------------------------------------------

def test_every_drive_type_is_registered():
    assert {"differential", "mecanum", "ackermann", "ddd", "fws"} <= set(DRIVES.names())


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_declared_motion_matches_the_kinematics(kind):
    # holonomic: a pure sideways twist is driven at once; car: it cannot turn in place
    drive = make_drive(kind)
    assert drive.motion in ("holonomic", "car", "differential")
    sideways = drive.body_twist(drive.twist_to_wheels(arena.Twist(0.0, 0.0, 1.0)))
    assert (drive.motion == "holonomic") == (abs(sideways[1] - 1.0) < 1e-9)
    drive.twist_to_wheels(arena.Twist(0.0, 1.0))
    assert (drive.motion == "car") == (not drive.twist_feasible)


def bad_model(drive: dict[str, Any]) -> str:
    return scenario(drive)


def test_unknown_drive_type_names_the_key_and_a_suggestion():
    with pytest.raises(ConfigError, match=r"robots\[0\]\.model\.drive\.type: unknown drive type 'mecanun' "
                                          r"\(did you mean 'mecanum'\?\)"):
        arena.load_text(bad_model(dict(MODELS["mecanum"], type="mecanun")))


@pytest.mark.parametrize("kind,key", [("mecanum", "half_track"), ("ackermann", "wheelbase"),
                                      ("ddd", "pod_offset"), ("fws", "axle_half_length")])
def test_missing_geometry_names_the_key(kind, key):
    drive = dict(MODELS[kind])
    del drive[key]
    with pytest.raises(ConfigError, match=rf"robots\[0\]\.model\.drive: missing required key '{key}'"):
        arena.load_text(bad_model(drive))


@pytest.mark.parametrize("kind", ["mecanum", "ackermann", "ddd", "fws"])
def test_negative_radius_names_the_key(kind):
    with pytest.raises(ConfigError, match=r"drive\.wheel_radius: out of range: expected a number >= 1 mm and <= 10 m, found -0\.05 m"):
        arena.load_text(bad_model(dict(MODELS[kind], wheel_radius=-0.05)))


def test_steering_limit_over_90_degrees_is_refused():
    with pytest.raises(ConfigError, match=r"drive\.max_steer_deg: out of range: expected a number > 0 and < 90"):
        arena.load_text(bad_model(dict(MODELS["ackermann"], max_steer_deg=95)))
    # 80° is legal for the bicycle, but this wide short car's inner wheel would pass 90°
    with pytest.raises(ConfigError, match=r"max_steer_deg 80 turns the inner wheel past 90 deg"):
        arena.load_text(bad_model(dict(MODELS["ackermann"], max_steer_deg=80, track=1.0)))


@pytest.mark.parametrize("kind,command,match", [
    ("mecanum", (1.0, 2.0, 3.0), r"mecanum drive expects arena.Twist or MecanumWheels\(fl, fr, bl, br\), got \(1.0, 2.0, 3.0\)"),
    ("mecanum", arena.Wheels(1.0, 2.0), r"mecanum drive expects .* got Wheels\(right=1.0, left=2.0\)"),
    ("ackermann", MecanumWheels(1, 2, 3, 4), r"ackermann drive expects arena.Twist or AckermannCommand\(speed, steer\)"),
    ("ddd", FWSCommand(1, 2, 3, 4), r"ddd drive expects arena.Twist or DDDCommand"),
    ("ddd", DDDCommand(1, 2, 3, 4, front="loose"), r"DDDCommand.front must be 'locked' or 'free'.*'loose'"),
    ("fws", FWSCommand(1, 2, 3, 4, brakes=("locked", "free")), r"FWSCommand.brakes must be .*four"),
    ("fws", FWSCommand(1, 2, 3, 4, brakes=["locked", "free", "x", None]), r"FWSCommand.brakes\[2\] must be"),
    ("differential", MecanumWheels(1, 2, 3, 4), r"differential drive expects arena.Twist or Wheels"),
])
def test_wrong_wheel_command_names_the_command(kind, command, match):
    with pytest.raises(ControllerError, match=match):
        make_drive(kind).command(command)


def test_wrong_command_in_a_run_ends_the_robot_with_the_message():
    sim, result, _ = run_with("ackermann", lambda t, d: MecanumWheels(1, 2, 3, 4), max_time=0.1)
    r = result.robots["r1"]
    assert r.status == "error" and "AckermannCommand(speed, steer)" in r.error


# ------------------------------------------------------------------------------------------
# every drive against its own pure kinematics (free space)
# ------------------------------------------------------------------------------------------

def _commands(kind: str) -> Callable[[float, dict], Any]:
    if kind == "differential":
        return lambda t, d: arena.Wheels(10 + 4 * math.sin(t), 10 - 3 * math.cos(0.7 * t))
    if kind == "mecanum":
        return lambda t, d: MecanumWheels(8 + 3 * math.sin(t), 9, 7 - 2 * math.cos(t), 8 + math.sin(0.5 * t))
    if kind == "ackermann":
        return lambda t, d: AckermannCommand(10 + 2 * math.sin(0.5 * t), 0.5 * math.sin(0.8 * t))
    if kind == "ddd":
        return lambda t, d: arena.Twist(0.4, 0.3 * math.sin(0.5 * t), 0.1 * math.cos(0.3 * t))
    return lambda t, d: arena.Twist(0.3, 0.25 if t > 3 else 0.0)     # fws: drive, then stop-align-go


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_drive_in_the_simulator_follows_its_pure_kinematics(kind):
    """Over 10 s the simulated pose stays within 1 % of the distance travelled of the drive's
    own kinematics integrated exactly (same commands, same drive state machine)."""
    cmd = _commands(kind)
    sim, result, _ = run_with(kind, cmd, max_time=10.0)
    r = result.robots["r1"]
    assert r.status == "timeout"
    ref = make_drive(kind)
    pose, dist, t, dt = (10.0, 10.0, 0.0), 0.0, 0.0, sim.dt
    for k in range(sim.steps):
        ref.command(cmd(t, ref.state()))
        twist = ref.update(dt)
        new = integrate_twist(pose, twist, dt)
        dist += math.hypot(new[0] - pose[0], new[1] - pose[1])
        pose, t = new, (k + 1) * dt
    err = math.hypot(r.final_pose[0] - pose[0], r.final_pose[1] - pose[1])
    assert dist > 2.0
    assert err < 0.01 * dist, (kind, err, dist)
    assert abs(math.remainder(r.final_pose[2] - pose[2], math.tau)) < 0.01 * dist


# ------------------------------------------------------------------------------------------
# Mecanum
# ------------------------------------------------------------------------------------------

def test_mecanum_slides_sideways_without_turning_and_reports_slip():
    sim, result, seen = run_with("mecanum", lambda t, d: arena.Twist(0.0, 0.0, 0.4), max_time=2.0)
    x, y, th = result.robots["r1"].final_pose
    assert abs(x - 10.0) < 1e-6 and y - 10.0 == pytest.approx(0.8, rel=0.01) and abs(th) < 1e-9
    drive = make_drive("mecanum")
    drive.command(MecanumWheels(10, 10, 0, 0))           # front pair only: the wheels fight
    drive.update(0.01)
    assert drive.state()["slip"] == pytest.approx(general_fk(*drive.wheel_model())[1], abs=1e-12)
    assert drive.state()["slip"] > 0.1


def test_wheel_speed_limit_scales_all_wheels_together():
    drive = make_drive("mecanum", max_wheel_speed=10)
    drive.command(arena.Twist(2.0, 0.0, 1.0))            # asks for 60 rad/s
    vx, vy, w = drive.update(0.01)
    assert max(abs(drive.wheel_speeds)) == pytest.approx(10.0)
    assert vy / vx == pytest.approx(0.5)                  # direction kept


# ------------------------------------------------------------------------------------------
# Ackermann
# ------------------------------------------------------------------------------------------

def _fit_circle(xy: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle (Kåsa fit): centre and radius."""
    x, y = xy[:, 0], xy[:, 1]
    a = np.column_stack([2 * x, 2 * y, np.ones_like(x)])
    cx, cy, c = np.linalg.lstsq(a, x * x + y * y, rcond=None)[0]
    return cx, cy, math.sqrt(c + cx * cx + cy * cy)


@pytest.mark.parametrize("rear_x", [0.0, -0.2])
def test_ackermann_constant_steer_drives_the_predicted_circle(rear_x):
    """§5.4.4: the body origin circles at hypot(L2/tan θS, offset) within 1 %."""
    steer = math.radians(25)
    sim, result, _ = run_with("ackermann", lambda t, d: AckermannCommand(12.0, steer), max_time=8.0,
                              rear_axle_x=rear_x)
    traj = result.robots["r1"].trajectory
    _, _, radius = _fit_circle(traj[traj[:, 0] > 1.0][:, 1:3])
    drive = make_drive("ackermann", rear_axle_x=rear_x)
    from arena.kinematics import ackermann_turn_radius
    predicted = ackermann_turn_radius(0.4, steer, offset=-rear_x)
    assert radius == pytest.approx(predicted, rel=0.01)
    assert drive.min_turn_radius() == pytest.approx(ackermann_turn_radius(0.4, math.radians(35), -rear_x))


def test_ackermann_steering_is_rate_limited_and_clipped():
    drive = make_drive("ackermann", max_steer_rate_deg=100)
    drive.command(AckermannCommand(5.0, math.radians(80)))     # beyond the 35° limit
    for _ in range(10):
        drive.update(0.01)
    assert drive.steer == pytest.approx(math.radians(10), abs=1e-12)      # 100 °/s for 0.1 s
    for _ in range(100):
        drive.update(0.01)
    assert drive.steer == pytest.approx(math.radians(35), abs=1e-12)
    assert drive.state()["steer"] == drive.steer
    left, right = drive.state()["wheel_angles_front"]
    assert left > drive.steer > right > 0


def test_ackermann_asked_to_spin_gets_its_best_feasible_motion():
    sim, result, seen = run_with("ackermann", lambda t, d: arena.Twist(0.0, 1.0), max_time=3.0)
    assert seen[-1]["twist_feasible"] is False
    drive = sim.robots[0].drive
    vx, vy, w = drive.velocity
    assert vx > 0 and w > 0                                        # creeps forward, turning left
    assert w / vx == pytest.approx(math.tan(math.radians(35)) / 0.4, rel=1e-9)   # tightest circle
    assert result.robots["r1"].path_length > 0.1


def test_ackermann_feasible_twist_is_driven_exactly():
    drive = make_drive("ackermann", max_steer_rate_deg=float("inf"))
    drive.command(arena.Twist(0.5, 0.6))
    assert drive.twist_feasible
    assert drive.update(0.01) == pytest.approx((0.5, 0.0, 0.6), abs=1e-12)


# ------------------------------------------------------------------------------------------
# DDD
# ------------------------------------------------------------------------------------------

def test_ddd_pods_turn_with_free_pivots_and_not_with_locked_ones():
    """§13.5: α̇ = (V_A − V_B)/(2L) relative to the world; locked pivots hold the pods."""
    for brake in ("free", "locked"):
        drive = make_drive("ddd")
        drive.command(DDDCommand(6.0, -6.0, 0.0, 0.0, front=brake, rear="locked"))
        for _ in range(50):
            drive.update(0.01)
        state = drive.state()
        if brake == "free":
            # the front pod spins on its pivot: 2·0.3 m/s / (2·0.15 m) = 2 rad/s for 0.5 s
            assert state["alpha"] == pytest.approx(1.0, abs=1e-9)
            assert drive.velocity == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
            assert state["slip"] < 1e-12
        else:
            assert state["alpha"] == 0.0
            assert state["slip"] > 0.1                  # the locked wheels fight the body
        assert state["beta"] == 0.0 and state["front"] == brake and state["rear"] == "locked"


def test_ddd_twist_command_steers_the_pods_and_converges():
    drive = make_drive("ddd")
    for _ in range(400):
        drive.command(arena.Twist(0.3, 0.4, 0.1)) if _ == 0 else None
        drive.update(0.01)
    assert drive.velocity == pytest.approx((0.3, 0.1, 0.4), abs=1e-5)
    assert drive.state()["front"] == "free" and drive.state()["slip"] < 1e-5
    assert drive.alpha == pytest.approx(math.atan2(0.1 + 0.4 * 0.25, 0.3), abs=1e-5)


# ------------------------------------------------------------------------------------------
# FWS
# ------------------------------------------------------------------------------------------

def test_fws_rotates_in_place_without_translation():
    """§13.6: axles at ±45° (square layout), one full turn, drift under 1 mm."""
    sim, result, seen = run_with("fws", lambda t, d: arena.Twist(0.0, 1.0), max_time=9.0)
    traj = result.robots["r1"].trajectory
    spinning = [i for i, s in enumerate(seen) if not s["aligning"] and s["brakes"] == ["locked"] * 4]
    assert spinning, "the drive never finished aligning"
    t0 = spinning[0] * sim.dt
    assert np.degrees(seen[-1]["axles"]) == pytest.approx([-45, 45, 45, -45], abs=0.05)
    th0 = np.interp(t0, traj[:, 0], traj[:, 3])
    assert traj[-1, 3] - th0 > math.tau                 # at least one full turn after aligning
    drift = np.hypot(traj[:, 1] - 10.0, traj[:, 2] - 10.0).max()
    assert drift < 1e-3


def test_fws_free_axle_swings_and_locked_axle_holds():
    drive = make_drive("fws")
    # body at rest (other wheels still, locked); FL free: its wheel turns the axle about the hinge
    drive.command(FWSCommand(-3.0, 0.0, 0.0, 0.0, brakes=["free", "locked", "locked", "locked"]))
    for _ in range(20):
        drive.update(0.01)
    # V = -side·L·rate with side +1 (left): rate = 3·0.05/0.06 = 2.5 rad/s for 0.2 s
    assert drive.axles[0] == pytest.approx(0.5, abs=1e-9)
    assert drive.axles[1:] == [0.0, 0.0, 0.0]
    assert drive.velocity == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    drive.command(FWSCommand(-3.0, 0.0, 0.0, 0.0, brakes="locked"))
    drive.update(0.01)
    assert drive.axles[0] == pytest.approx(0.5, abs=1e-9) and drive.state()["slip"] > 0.05


def test_fws_axle_limit_makes_spin_infeasible():
    drive = make_drive("fws", max_axle_deg=30)
    drive.command(arena.Twist(0.0, 1.0))
    assert drive.twist_feasible is False


# ------------------------------------------------------------------------------------------
# drive state in observations and recordings
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind,keys", [("mecanum", {"slip"}), ("ackermann", {"steer", "slip"}),
                                       ("ddd", {"alpha", "beta", "front", "rear", "slip"}),
                                       ("fws", {"axles", "brakes", "slip"})])
def test_drive_state_is_in_the_observation(kind, keys):
    _, _, seen = run_with(kind, lambda t, d: arena.Twist(0.2, 0.1), max_time=0.05)
    assert keys <= set(seen[-1]) and "wheel_speeds" in seen[-1]


@pytest.mark.parametrize("kind,columns", [
    ("differential", ()), ("mecanum", ("slip",)), ("ackermann", ("steer",)), ("ddd", ("alpha", "beta", "slip")),
    ("fws", ("axle_fl", "axle_fr", "axle_rl", "axle_rr", "slip"))])
def test_drive_state_is_recorded_in_the_trajectory(kind, columns):
    sim, result, seen = run_with(kind, lambda t, d: arena.Twist(0.3, 0.4), max_time=1.0)
    r = result.robots["r1"]
    assert r.trajectory_columns == ("t", "x", "y", "theta", *columns)
    assert r.trajectory.shape[1] == 4 + len(columns)
    final = sim.robots[0].drive.state()
    for j, name in enumerate(columns, start=4):
        value = final["axles"][["axle_fl", "axle_fr", "axle_rl", "axle_rr"].index(name)] \
            if name.startswith("axle_") else final[name]
        assert r.trajectory[-1, j] == pytest.approx(value, abs=1e-12)


@pytest.mark.parametrize("kind", ["mecanum", "ackermann", "ddd", "fws"])
def test_each_drive_is_an_instance_of_the_general_model(kind):
    """The drive's own twist and slip equal the general least-squares model of its wheels."""
    drive = make_drive(kind)
    cmd = _commands(kind)
    for k in range(150):
        drive.command(cmd(k * 0.01, drive.state()))
        drive.update(0.01)
        xi, slip = general_fk(*drive.wheel_model())
        if kind in ("ddd", "fws"):      # the twist was computed with the step's starting angles
            continue
        assert xi == pytest.approx(drive.velocity, abs=1e-9)
        assert slip == pytest.approx(drive.slip(), abs=1e-9)
    # with the state frozen (no update in between) DDD and FWS agree too
    xi, slip = general_fk(*drive.wheel_model())
    assert xi == pytest.approx(drive.body_twist(drive.wheel_speeds), abs=1e-9)


def _wheel_command(kind: str, a: float, b: float, free: bool) -> Any:
    brake = "free" if free else "locked"
    return {"differential": lambda: arena.Wheels(a, b), "mecanum": lambda: MecanumWheels(a, b, b, a),
            "ackermann": lambda: AckermannCommand(a, b / 4), "ddd": lambda: DDDCommand(a, b, b, a, brake, brake),
            "fws": lambda: FWSCommand(a, b, a, b, brake)}[kind]()


@pytest.mark.parametrize("kind", sorted(MODELS))
@settings(max_examples=25, deadline=None)
@given(commands=st.lists(st.tuples(st.booleans(), st.floats(-0.6, 0.6), st.floats(-1.5, 1.5), st.floats(-0.3, 0.3),
                                   st.booleans(), st.integers(1, 40)), min_size=1, max_size=6))
def test_memoisation_never_changes_a_result(kind, commands):
    """A drive whose memos are emptied before every step moves bit for bit as one that keeps
    them: a memo only skips computations whose key (inputs and state_key) is unchanged.
    Twists and wheel-level commands (free brakes: pods and axles swing while speeds hold)."""
    kept, fresh = make_drive(kind), make_drive(kind)
    for is_twist, v, omega, vy, free, steps in commands:
        command = arena.Twist(v, omega, vy) if is_twist else _wheel_command(kind, 10 * v, 4 * omega, free)
        for drive in (kept, fresh):
            drive.command(command)
        for _ in range(steps):
            for memo in vars(fresh).values():
                if isinstance(memo, Memo):
                    memo.clear()
            fresh._commanded = fresh._last_target = fresh._last_command = None
            if hasattr(fresh, "_ls"):
                fresh._ls = type(fresh._ls)()
            a, b = kept.update(0.01), fresh.update(0.01)
            assert [x.hex() for x in a] == [x.hex() for x in b]
            assert kept.state_key() == fresh.state_key() and kept.state_row() == fresh.state_row()


@pytest.mark.parametrize("kind", sorted(MODELS))
def test_the_contract_is_pure(kind):
    """targets() of one command and twist() of one set of speeds give the same answer twice,
    and twist() leaves the drive's state as it was."""
    drive = make_drive(kind)
    for _ in range(50):
        drive.command(arena.Twist(0.3, 0.5, 0.1))
        drive.update(0.01)
    key = drive.state_key()
    speeds = list(drive.wheel_speeds)
    assert drive.twist(speeds) == drive.twist(speeds) and drive.state_key() == key
    first = drive.targets(arena.Twist(0.2, -0.4))
    assert drive.targets(arena.Twist(0.2, -0.4)) == first
