"""The drive demo scenarios of ``worlds/drives/`` run headless and do what they claim
(McGough §5.4.3 Mecanum, §5.4.4 Ackermann, §13.5 DDD, §13.6 FWS)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import arena
from arena.cli import main
from arena.controllers.drive_demos import Script, parse_step

WORLDS = ("mecanum_square", "ackermann_figure8", "ackermann_three_point", "ddd_free_pivots",
          "ddd_locked_pivots", "fws_spin", "fws_six_step")


def run(repo, name):
    sim = arena.load(repo / "worlds" / "drives" / f"{name}.yaml")
    states: list[dict] = []
    sim.on_step(lambda s: states.append(s.robots[0].drive.state()))
    result = sim.run()
    return sim, result, next(iter(result.robots.values())), states


def test_every_demo_runs_with_the_cli(repo, capsys):
    for name in WORLDS:
        assert main(["run", str(repo / "worlds" / "drives" / f"{name}.yaml")]) == 0
    assert capsys.readouterr().out.count(" done ") == len(WORLDS)


def test_mecanum_square_keeps_its_heading_then_spins(repo):
    _, _, r, _ = run(repo, "mecanum_square")
    traj = r.trajectory
    square = traj[traj[:, 0] <= 16.0]
    assert np.abs(square[:, 3]).max() < 1e-9                       # no turning on the square
    corner = square[np.argmin(np.abs(square[:, 0] - 8.0))]           # after forward and left
    assert corner[1:3] == pytest.approx([3.0, 3.0], abs=0.01)
    assert r.final_pose[:2] == pytest.approx((2.0, 2.0), abs=0.01)
    assert r.final_pose[2] == pytest.approx(math.tau, abs=0.01)


def test_ackermann_figure8_closes_and_three_point_turn_reverses(repo):
    _, _, r, states = run(repo, "ackermann_figure8")
    assert r.final_pose[:2] == pytest.approx((4.0, 3.0), abs=0.05)
    assert all(s["twist_feasible"] for s in states)
    assert max(abs(s["steer"]) for s in states) < math.radians(35)
    _, _, r, states = run(repo, "ackermann_three_point")
    assert math.cos(r.final_pose[2]) == pytest.approx(-1.0, abs=1e-3)     # facing the other way
    speeds = [s["wheel_speeds"][0] for s in states]
    assert min(speeds) < 0 < max(speeds)                                  # it backed up


def test_ddd_demos_free_pods_steer_and_locked_pods_circle(repo):
    _, _, r, states = run(repo, "ddd_free_pivots")
    alphas = [s["alpha"] for s in states]
    betas = [s["beta"] for s in states]
    assert max(map(abs, alphas)) > 0.3 and max(map(abs, betas)) > 0.3    # the pods turned
    assert r.path_length > 1.0
    sim, result, r, states = run(repo, "ddd_locked_pivots")
    locked = [s for s in states if s["front"] == "locked"]
    assert locked and max(s["slip"] for s in locked) < 1e-9
    ev = [e for e in result.events if e["type"] == "pods_locked"][0]
    traj = r.trajectory[r.trajectory[:, 0] > ev["t"] + 0.5]
    centre = traj[:, 1:3].mean(axis=0)
    radius = np.hypot(*(traj[:, 1:3] - centre).T).mean()
    assert radius == pytest.approx(0.25 / math.tan(math.radians(20)), rel=0.02)


def test_fws_demos_spin_in_place_and_turn_without_stopping(repo):
    _, _, r, states = run(repo, "fws_spin")
    assert np.hypot(r.trajectory[:, 1] - 2.0, r.trajectory[:, 2] - 2.0).max() < 1e-3
    assert r.final_pose[2] > math.tau
    sim, result, r, states = run(repo, "fws_six_step")
    steps = [e["step"] for e in result.events if e["type"] == "brake_step"]
    assert steps == [1, 2, 3, 4, 5, 6] * 2
    traj = r.trajectory
    speed = np.hypot(*np.diff(traj[:, 1:3], axis=0).T) / np.diff(traj[:, 0])
    assert speed[traj[1:, 0] > 0.5].min() > 0.15                # never a full stop (0.3 m/s cruise)
    heading = traj[-1, 3] - traj[0, 3]
    assert heading > 0.5                                         # it turned left
    assert max(s["slip"] for s in states) < 0.02 * 0.3          # slips a little while re-aiming
    assert max(s["slip"] for s in states[-50:]) < 1e-4           # straight again: (almost) no slip


def test_script_steps_are_validated():
    with pytest.raises(arena.ControllerError, match="Script step 0 needs a 'duration'"):
        Script([{"twist": {"v": 1}}])
    with pytest.raises(arena.ControllerError, match="exactly one of twist"):
        parse_step({"duration": 1, "twist": {"v": 1}, "fws": {}}, 0)
    with pytest.raises(arena.ControllerError, match="ackermann keys are speed, steer_deg"):
        parse_step({"duration": 1, "ackermann": {"speed": 1, "steer": 0.3}}, 0)
