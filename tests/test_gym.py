"""The Gymnasium environment (arena/gym.py): spaces, checker, determinism, rewards, ends."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import arena  # noqa: E402
import arena.gym  # noqa: E402
from arena.errors import ConfigError  # noqa: E402
from arena.gym import ArenaEnv, make_vector_env  # noqa: E402
from arena.spaces import drive_limits  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

DIFF = "{type: differential, wheel_radius: 0.05, axle_half_length: 0.15, max_wheel_speed: 20}"
MECANUM = "{type: mecanum, wheel_radius: 0.05, half_wheelbase: 0.15, half_track: 0.1, max_wheel_speed: 20}"


def write_scenario(tmp_path, drive: str = DIFF, sensors: str = "[{type: pose}]", game: str = "",
                   zones: str = "", max_time: float = 30, opponent: bool = False):
    other = """
  - name: other
    pose: [4, 4, 180]
    model: {shape: {type: circle, radius: 0.15}, drive: %s, sensors: [{type: pose}]}
    controller: {class: "controllers.basic_motion:Constant", params: {v: 0.2, omega: 0.3}}
""" % DIFF if opponent else ""
    text = f"""
name: gym-test
max_time: {max_time}
world:
  size: [5, 5]
  obstacles: [{{type: rect, center: [2.5, 4], size: [1, 0.3]}}]
  zones: [{zones}]
robots:
  - name: agent
    pose: [1, 1, 0]
    model: {{shape: {{type: circle, radius: 0.15}}, drive: {drive}, sensors: {sensors}}}
{other}
{game}
"""
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return str(path)


def lidar_available() -> bool:
    from arena.sensors import SENSORS
    return "lidar" in SENSORS.names()


LIDAR = "[{type: pose}, {type: lidar, beams: 16, range: [0.05, 4], noise: {sigma: 0.01}}]"


@pytest.mark.parametrize("drive", ["differential", "mecanum"])
def test_check_env_passes(drive, tmp_path):
    from arena.drives import DRIVES
    if drive not in DRIVES.names():
        pytest.skip(f"the {drive} drive is not registered")
    sensors = LIDAR if lidar_available() else "[{type: pose}]"
    path = write_scenario(tmp_path, DIFF if drive == "differential" else MECANUM, sensors, opponent=True)
    for action in ("twist", "wheels"):
        env = ArenaEnv(path, action=action)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # pygame's own deprecation noise when rendering
            check_env(env, skip_render_check=True)
        env.close()


ALL_SENSORS = {
    "pose": "{type: pose}", "lidar": "{type: lidar, beams: 8}",
    "bump_ring": "{type: bump_ring, count: 4, start_deg: 0, end_deg: 270}", "encoders": "{type: encoders}",
    "gps": "{type: gps, rate: 100}", "compass": "{type: compass}", "imu": "{type: imu}",
    "sonar": "{type: sonar, count: 3, start_deg: -30, end_deg: 30}", "ir": "{type: ir}",
    "objects": "{type: objects}",
}


def test_every_sensor_type_gets_an_observation_space(tmp_path):
    from arena.sensors import SENSORS
    have = [spec for name, spec in ALL_SENSORS.items() if name in SENSORS.names()]
    env = ArenaEnv(write_scenario(tmp_path, sensors="[" + ", ".join(have) + "]", opponent=True))
    assert len(env.observation_space.spaces) == len(have)
    if "bump_ring" in SENSORS.names():
        assert env.observation_space["bump_ring"] == gymnasium.spaces.MultiBinary(4)
    check_env(env, skip_render_check=True)
    for _ in range(50):
        obs, *_ = env.step(env.action_space.sample())
        assert obs in env.observation_space


def test_gym_make_with_defaults_uses_first_robot_all_sensors_twist_and_score():
    env = gymnasium.make("arena/Scenario-v0", scenario="worlds/games/race.yaml")
    obs, info = env.reset(seed=3)
    inner = env.unwrapped
    assert inner.robot_name == "r1" and set(obs) == {s.name for s in inner.sim.robot("r1").sensors}
    assert env.action_space.shape == (2,) and inner.action_kind == "twist"
    assert info["scores"] == {"r1": 0.0, "r2": 0.0}
    env.close()


def test_twist_limits_follow_the_drives_kinematics():
    """Top speeds from the IK: differential v = rφ̇max, ω = rφ̇max/L (McGough §3.12);
    Mecanum v = vy = rφ̇max, ω = rφ̇max/(L1 + L2) (McGough §5.4, eq. 5.6)."""
    from arena.drives import DRIVES
    diff = DRIVES.get("differential")({"wheel_radius": 0.05, "axle_half_length": 0.15,
                                       "max_wheel_speed": 20.0, "max_wheel_accel": math.inf})
    limits = drive_limits(diff)
    assert limits == pytest.approx({"v": 1.0, "omega": 1.0 / 0.15})
    if "mecanum" not in DRIVES.names():
        pytest.skip("the mecanum drive is not registered")
    mec = DRIVES.get("mecanum")({"wheel_radius": 0.05, "half_wheelbase": 0.15, "half_track": 0.1,
                                 "max_wheel_speed": 20.0, "max_wheel_accel": math.inf})
    assert drive_limits(mec) == pytest.approx({"v": 1.0, "omega": 1.0 / 0.25, "vy": 1.0})


def test_actions_move_the_robot_as_the_kinematics_say(tmp_path):
    """Full forward for 1 s (10 steps) moves a 1 m/s differential robot ≈ 1 m along x;
    full sideways on a Mecanum robot moves it ≈ 1 m along y with the heading unchanged."""
    env = ArenaEnv(write_scenario(tmp_path))
    env.reset(seed=0)
    for _ in range(10):
        obs, *_ = env.step(np.array([1.0, 0.0], dtype=np.float32))
    assert obs["pose"][0] == pytest.approx(2.0, abs=0.03) and obs["pose"][1] == pytest.approx(1.0, abs=1e-3)
    from arena.drives import DRIVES
    if "mecanum" not in DRIVES.names():
        pytest.skip("the mecanum drive is not registered")
    env = ArenaEnv(write_scenario(tmp_path, MECANUM))
    env.reset(seed=0)
    assert env.action_space.shape == (3,)
    for _ in range(10):
        obs, *_ = env.step(np.array([0.0, 0.0, 1.0], dtype=np.float32))
    assert obs["pose"][1] == pytest.approx(2.0, abs=0.03) and obs["pose"][0] == pytest.approx(1.0, abs=1e-3)
    assert obs["pose"][2] == pytest.approx(0.0, abs=1e-3)
    wheels = ArenaEnv(write_scenario(tmp_path, MECANUM), action="wheels")
    assert wheels.action_space.shape == (4,)


def rollout(env, seed: int, steps: int = 40):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(7)
    out = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
        out.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            break
    return out


def _same(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return bool(np.array_equal(a, b))


def test_same_seed_same_episode(tmp_path):
    sensors = LIDAR if lidar_available() else "[{type: pose}]"
    path = write_scenario(tmp_path, sensors=sensors, opponent=True)
    a, b = ArenaEnv(path), ArenaEnv(path)
    assert _same(rollout(a, 5), rollout(b, 5))
    assert _same(rollout(a, 5), rollout(a, 5))   # reset really resets
    if lidar_available():   # the lidar's noise stream is spawned from the seed
        assert not _same(rollout(a, 5)[0], rollout(a, 6)[0])


def test_random_rollout_of_1000_steps(tmp_path):
    env = gymnasium.make("arena/Scenario-v0", scenario="worlds/games/race.yaml")
    env.reset(seed=0)
    env.action_space.seed(0)
    episodes = 0
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert obs in env.observation_space and np.isfinite(reward)
        if terminated or truncated:
            episodes += 1
            env.reset()
    env.close()


def test_reward_is_the_score_change_and_reach_zone_terminates(tmp_path):
    """Straight ahead at 1 m/s the agent's centre reaches the zone at x = 2 after ≈ 1 s: the
    step that enters it is rewarded 1 (the trigger's score) and ends the episode."""
    path = write_scenario(tmp_path, zones="{name: goal, type: rect, center: [2.5, 1], size: [1, 1]}",
                          game="game: {triggers: [{on_enter: goal, score: 1}], end: [{type: reach_zone, zone: goal}]}")
    env = ArenaEnv(path)
    env.reset(seed=0)
    rewards, ends = [], []
    for _ in range(30):
        _, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
        rewards.append(reward)
        ends.append((terminated, truncated))
        if terminated or truncated:
            break
    assert sum(rewards) == 1.0 and rewards[-1] == 1.0
    assert ends[-1] == (True, False) and len(rewards) in (10, 11)
    assert info["winner"] == "agent" and info["status"] == "reached_goal"


def test_time_limit_truncates_and_custom_reward(tmp_path):
    path = write_scenario(tmp_path, game="game: {end: [{type: time_limit, time: 1.0}]}")
    env = ArenaEnv(path, reward=lambda sim, robot: -robot.pose[0])
    env.reset(seed=0)
    for k in range(10):
        _, reward, terminated, truncated, _ = env.step(np.zeros(2))
        assert reward == pytest.approx(-1.0)
    assert (terminated, truncated) == (False, True) and k == 9


def test_scenario_max_time_truncates_without_a_game(tmp_path):
    env = ArenaEnv(write_scenario(tmp_path, max_time=0.5))
    env.reset(seed=0)
    ends = [env.step(np.zeros(2))[2:4] for _ in range(5)]
    assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def test_bad_arguments_are_named(tmp_path):
    path = write_scenario(tmp_path)
    with pytest.raises(ConfigError, match="no robot named 'nobody'"):
        ArenaEnv(path, robot="nobody")
    with pytest.raises(ConfigError, match="has no sensor named 'lidar'"):
        ArenaEnv(path, observation=["lidar"])
    with pytest.raises(ValueError, match="action must be 'twist' or 'wheels'"):
        ArenaEnv(path, action="torque")


def test_objects_observation_has_a_fixed_shape():
    env = ArenaEnv("worlds/games/pucks.yaml")
    obs, _ = env.reset(seed=0)
    assert obs["objects"].shape == (7, 3)   # 6 pucks, then the other robot
    assert obs in env.observation_space


def test_render_rgb_array(tmp_path, monkeypatch):
    pytest.importorskip("pygame")
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    monkeypatch.setenv("SDL_AUDIODRIVER", "dummy")
    env = ArenaEnv(write_scenario(tmp_path), render_mode="rgb_array", render_size=(120, 100))
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (100, 120, 3) and frame.dtype == np.uint8 and frame.std() > 0
    env.step(np.array([1.0, 0.0]))
    assert not np.array_equal(env.render(), frame)   # the robot moved
    env.reset(seed=1)
    assert env.render().shape == (100, 120, 3)


def test_vector_env_over_two_processes(tmp_path):
    path = write_scenario(tmp_path, opponent=True)
    envs = make_vector_env(path, 2, asynchronous=True)
    try:
        obs, _ = envs.reset(seed=[1, 1])
        assert obs["pose"].shape == (2, 3)
        actions = np.array([[1.0, 0.0], [1.0, 0.0]], dtype=np.float32)
        for _ in range(5):
            obs, reward, terminated, truncated, _ = envs.step(actions)
        np.testing.assert_array_equal(obs["pose"][0], obs["pose"][1])   # same seed, same actions
        assert obs["pose"][0][0] == pytest.approx(1.5, abs=0.03)
    finally:
        envs.close()
    single = ArenaEnv(path)
    single.reset(seed=1)
    for _ in range(5):
        o, *_ = single.step(np.array([1.0, 0.0]))
    np.testing.assert_array_equal(o["pose"], obs["pose"][0])
