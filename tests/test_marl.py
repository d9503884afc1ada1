"""The multi-agent API (arena/pettingzoo.py) and episode variation in both envs.

PettingZoo's own checkers on the three games (parallel and AEC forms, seeding), the Gym
checker on an env whose ``reset(options=...)`` moves the goal, the same seed giving the same
episode in both APIs, reward presets, ``render_fps``, the ``play`` key map, and bad options.
"""

from __future__ import annotations

import copy
import math
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
pettingzoo = pytest.importorskip("pettingzoo")

from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test  # noqa: E402

from arena.config import load_scenario  # noqa: E402
from arena.errors import ConfigError  # noqa: E402
from arena.gym import ArenaEnv  # noqa: E402
from arena.pettingzoo import ArenaParallelEnv, aec_env  # noqa: E402
from arena.rewards import make_reward  # noqa: E402

GAMES = ["worlds/games/sumo.yaml", "worlds/games/pucks.yaml", "worlds/games/race.yaml"]

GOAL_SCENARIO = """
name: goal-test
max_time: 20
world: {size: [6, 4], obstacles: [{type: rect, center: [3, 3.5], size: [1, 0.2]}]}
robots:
  - name: agent
    pose: [1, 1, 0]
    goal: [5, 1]
    model: {shape: {type: circle, radius: 0.15},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1, max_wheel_speed: 20},
            sensors: [{type: pose}]}
"""


@pytest.fixture
def goal_file(tmp_path):
    path = tmp_path / "goal.yaml"
    path.write_text(GOAL_SCENARIO)
    return str(path)


@pytest.mark.parametrize("game", GAMES)
def test_pettingzoo_parallel_and_aec_api(game):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # the checkers' own advice (agent names, an unknown option)
        parallel_api_test(ArenaParallelEnv(game), num_cycles=200)
        api_test(aec_env(game), num_cycles=100)
        parallel_seed_test(lambda: ArenaParallelEnv(game), num_cycles=30)


def four_robot_sumo(teams: bool) -> dict:
    """Sumo with two more robots (north, south), in teams red (east, north) and blue."""
    spec = load_scenario("worlds/games/sumo.yaml").to_dict()
    north = {**copy.deepcopy(spec["robots"][0]), "name": "north", "pose": [2.5, 3.3, -90]}
    south = {**copy.deepcopy(spec["robots"][1]), "name": "south", "pose": [2.5, 1.7, 90]}
    spec["robots"] += [north, south]
    if teams:
        for robot, team in zip(spec["robots"], ["red", "blue", "red", "blue"]):
            robot["team"] = team
    spec["game"]["end"] = [{"type": "last_standing"}, {"type": "time_limit", "time": 30}]
    return spec


def test_teams_are_agents_with_dict_spaces():
    env = ArenaParallelEnv(four_robot_sumo(teams=True), agents="teams")
    assert env.possible_agents == ["red", "blue"]
    assert list(env.action_space("red").spaces) == ["east", "north"]
    obs, _ = env.reset(seed=3)
    assert list(obs["blue"]) == ["west", "south"] and env.observation_space("blue").contains(obs["blue"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        parallel_api_test(ArenaParallelEnv(four_robot_sumo(teams=True), agents="teams"), num_cycles=100)
        parallel_api_test(ArenaParallelEnv(four_robot_sumo(teams=False)), num_cycles=100)


def test_an_eliminated_robot_leaves_the_agents():
    """Sumo: drive one robot out of the ring; it and then the match end, and the env's
    ``agents`` empties after that step."""
    env = ArenaParallelEnv("worlds/games/sumo.yaml")
    env.reset(seed=0)
    for _ in range(200):
        actions = {"east": np.array([1.0, 0.0]), "west": np.array([0.0, 0.0])}   # east drives west...
        obs, rewards, terminated, truncated, infos = env.step({a: actions[a] for a in env.agents})
        if not env.agents:
            break
    assert env.agents == []
    assert terminated == {"east": True, "west": True} and truncated == {"east": False, "west": False}
    assert rewards["east"] != 0.0 or rewards["west"] != 0.0   # someone left the ring: a penalty
    assert infos["east"]["reason"]


class GoalPerEpisode(gymnasium.Wrapper):
    """A new goal every episode, drawn from the reset's seed, through ``reset(options=...)``."""

    def reset(self, *, seed=None, options=None):
        rng = np.random.default_rng(seed)
        goal = [float(rng.uniform(2.0, 5.5)), float(rng.uniform(0.5, 2.5))]
        return self.env.reset(seed=seed, options={**(options or {}), "goal": goal})


def test_gym_check_env_with_options_that_move_the_goal(goal_file):
    env = ArenaEnv(goal_file, observation=["pose", "goal"], reward=["progress_to_goal", "reach_goal"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env, skip_render_check=True)
        check_env(GoalPerEpisode(ArenaEnv(goal_file, observation=["pose", "goal"])), skip_render_check=True)
    obs, _ = env.reset(seed=1)
    assert obs["goal"].tolist() == [5.0, 1.0]
    obs, _ = env.reset(seed=1, options={"goal": [1, 3]})
    assert env.sim.robot("agent").goal == (1.0, 3.0) and obs["goal"].tolist() == [1.0, 3.0]
    goals = {tuple(GoalPerEpisode(env).reset(seed=s)[0]["goal"].tolist()) for s in range(5)}
    assert len(goals) == 5 and all(env.observation_space["goal"].contains(np.array(g, np.float32)) for g in goals)
    # drive straight up at the new goal: progress is the distance covered towards it
    obs, reward, *_ = env.step(np.array([1.0, 0.0]))   # heading 0: moving along x first
    env.reset(seed=1, options={"goal": [1, 3], "pose": [1, 1, 90]})
    total = 0.0
    for _ in range(200):
        obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0]))
        total += reward
        if terminated or truncated:
            break
    assert info["status"] == "reached_goal"
    assert total == pytest.approx(2.0 + 1.0, abs=0.12)   # 2 m of progress (to within the tolerance) + 1 goal


def test_same_seed_same_episode_in_both_apis(goal_file):
    def gym_run(seed):
        env = ArenaEnv("worlds/games/sumo.yaml", robot="east")
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out = [obs["pose"]]
        for _ in range(30):
            obs, r, te, tr, _ = env.step(env.action_space.sample())
            out.append(obs["pose"])
        return np.array(out)

    def pz_run(seed):
        env = ArenaParallelEnv("worlds/games/sumo.yaml")
        for a in env.possible_agents:
            env.action_space(a).seed(seed)
        obs, _ = env.reset(seed=seed)
        out = [obs["east"]["pose"]]
        for _ in range(30):
            obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
            out.append(obs["east"]["pose"])
        return np.array(out)
    assert np.array_equal(gym_run(4), gym_run(4))
    assert np.array_equal(pz_run(4), pz_run(4))
    assert not np.array_equal(pz_run(4), pz_run(5))


SEEDED_SCENARIO = """
name: seeded
max_time: 20
world:
  size: [6, 4]
  generate: {count: 6, shapes: {rect: 1, circle: 1}, size: [0.3, 0.6], clearance: 0.3}
  obstacles: [{type: circle, center: [3, 3], radius: 0.2, behavior: {type: wander, speed: 0.3}}]
robots:
  - name: agent
    pose: [1, 1, 0]
    goal: [5, 1]
    model: {shape: {type: circle, radius: 0.15},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1, max_wheel_speed: 20},
            sensors: [{type: pose}, {type: lidar, beams: 36, range: [0.05, 5], noise: {sigma: 0.02}}]}
"""


def test_one_seed_is_one_episode_across_the_gym_and_pettingzoo_apis(tmp_path):
    """A scenario whose every part depends on the seed (a generated world, a wandering
    obstacle, lidar noise), one robot: the Gym env and the PettingZoo env given the same seed,
    options and actions give bit-identical observations and rewards; another seed differs."""
    path = tmp_path / "seeded.yaml"
    path.write_text(SEEDED_SCENARIO)
    actions = np.random.default_rng(0).uniform(-1, 1, (40, 2)).astype(np.float32)
    options = {"goal": [5, 3]}

    def gym_run(seed):
        env = ArenaEnv(path, observation=["pose", "lidar", "goal"])
        obs, _ = env.reset(seed=seed, options=options)
        out, rewards = [obs], []
        for a in actions:
            obs, r, *_ = env.step(a)
            out.append(obs)
            rewards.append(r)
        return out, rewards

    def pz_run(seed):
        env = ArenaParallelEnv(path, observation=["pose", "lidar", "goal"])
        obs, _ = env.reset(seed=seed, options={"robots": {"agent": options}})
        out, rewards = [obs["agent"]], []
        for a in actions:
            obs, r, *_ = env.step({"agent": a})
            out.append(obs["agent"])
            rewards.append(r["agent"])
        return out, rewards

    (g_obs, g_rew), (p_obs, p_rew) = gym_run(7), pz_run(7)
    assert len(g_obs) == len(p_obs) == len(actions) + 1
    for g, p in zip(g_obs, p_obs):
        assert g.keys() == p.keys() and all(np.array_equal(g[k], p[k]) for k in g)
    assert g_rew == p_rew and any(g_rew)
    assert p_obs[0]["goal"].tolist() == [5.0, 3.0]
    other, _ = pz_run(8)
    assert not np.array_equal(other[0]["lidar"], p_obs[0]["lidar"])


def test_reset_options_are_checked():
    env = ArenaEnv("worlds/games/race.yaml")
    with pytest.raises(ConfigError, match=r"options.pose: expected a pose"):
        env.reset(options={"pose": "north"})
    r1 = env.sim.robot("r1").start
    with pytest.raises(ConfigError, match="robot 'r2' overlaps robot 'r1'"):
        env.reset(options={"robots": {"r2": {"pose": [r1.x, r1.y, 0]}}})
    with pytest.raises(ConfigError, match="outside the world"):
        env.reset(options={"pose": [-1, 1, 0]})
    with pytest.raises(ConfigError, match="no robot named 'r9'"):
        env.reset(options={"robots": {"r9": {"pose": [1, 1, 0]}}})
    with pytest.warns(UserWarning, match="'goals_' is not arena's.*did you mean 'goals'"):
        env.reset(options={"goals_": [[1, 1]]})


def test_render_fps_follows_the_control_period_and_keys_drive(goal_file):
    env = ArenaEnv(goal_file, control_period=0.05)
    assert env.metadata["render_fps"] == pytest.approx(20.0)
    assert ArenaParallelEnv("worlds/games/sumo.yaml", control_period=0.2).metadata["render_fps"] == pytest.approx(5.0)
    keys = env.get_keys_to_action()
    assert keys[(ord("w"),)].tolist() == [1.0, 0.0]
    assert keys[(ord("a"), ord("w"))].tolist() == [1.0, 1.0]
    assert (ord("s"), ord("w")) not in keys
    assert all(env.action_space.contains(a) for a in keys.values())


def test_reward_presets():
    env = ArenaEnv(GOAL_SCENARIO_FILE := _write(GOAL_SCENARIO.replace("goal: [5, 1]", "goals: [[2, 1], [3, 1]]")),
                   reward={"collision_penalty": 2.0, "reach_goal": 1.0})
    env.reset(seed=0)
    total, rewards = 0.0, []
    for _ in range(120):
        obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0]))
        rewards.append(reward)
        if terminated:
            break
    assert info["status"] == "reached_goal"
    assert sorted(r for r in rewards if r) == [1.0, 1.0]   # each goal once, no contact
    assert make_reward(None, env.sim, env.sim.robot("agent")).weights == {"progress_to_goal": 1.0, "reach_goal": 1.0}
    with pytest.raises(ValueError, match="unknown reward preset 'speed'"):
        make_reward("speed")
    del GOAL_SCENARIO_FILE


def _write(text: str) -> str:
    import tempfile
    handle = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
    handle.write(text)
    handle.close()
    return handle.name


def test_rgb_render_of_the_parallel_env():
    pytest.importorskip("pygame")
    env = ArenaParallelEnv("worlds/games/sumo.yaml", render_mode="rgb_array", render_size=(96, 64))
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (64, 96, 3) and frame.dtype == np.uint8 and frame.std() > 0
    assert env.state().shape == (2, 3) and math.isfinite(float(env.state().sum()))


def test_positions_are_observed_unclipped_in_a_world_far_from_the_origin(tmp_path):
    """A world whose rectangle starts at (100, -50): pose and goal observations keep their
    world coordinates (the bounds follow the world's corners, not only its size)."""
    path = tmp_path / "far.yaml"
    path.write_text(GOAL_SCENARIO.replace("size: [6, 4]", "origin: [100, -50], size: [6, 4]")
                    .replace("center: [3, 3.5]", "center: [103, -46.5]").replace("pose: [1, 1, 0]", "pose: [101, -49, 0]")
                    .replace("goal: [5, 1]", "goal: [105, -49]"))
    env = ArenaEnv(str(path), observation=["pose", "goal"])
    obs, _ = env.reset(seed=0)
    assert obs["pose"].tolist() == [101.0, -49.0, 0.0] and obs["goal"].tolist() == [105.0, -49.0]
    assert env.observation_space.contains(obs)


def test_reset_options_win_over_a_randomize_section(tmp_path):
    """A scenario that draws start and goal per seed (``randomize:``): a goal given in the
    options replaces the drawn goal, and the start is still the one drawn for that seed."""
    path = tmp_path / "randomized.yaml"
    path.write_text(GOAL_SCENARIO.replace("robots:", "randomize: {start: [0.5, 0.5, 2.5, 2.5], goal: [3.5, 0.5, 5.5, 2.5]}\nrobots:"))
    env = ArenaEnv(str(path), observation=["pose", "goal"])
    drawn = [env.reset(seed=s)[0] for s in (3, 4)]
    assert drawn[0]["goal"].tolist() != drawn[1]["goal"].tolist()   # the section draws per seed
    obs, _ = env.reset(seed=3, options={"goal": [1, 3]})
    assert obs["goal"].tolist() == [1.0, 3.0] and env.sim.robot("agent").goal == (1.0, 3.0)
    assert np.array_equal(obs["pose"], drawn[0]["pose"])
    pz = ArenaParallelEnv(str(path), observation=["pose", "goal"])
    obs, _ = pz.reset(seed=3, options={"robots": {"agent": {"pose": [1, 1, 90]}}})
    assert obs["agent"]["pose"].tolist() == pytest.approx([1.0, 1.0, math.pi / 2])
    assert np.array_equal(obs["agent"]["goal"], drawn[0]["goal"])   # the drawn goal stays
