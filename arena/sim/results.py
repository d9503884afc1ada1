"""What a run keeps and gives back: trajectory samples, the sensor log, the limit
warnings and the :class:`~arena.recording.RunResult`."""

from __future__ import annotations

import warnings
from typing import Any

from ..drives.limits import LimitWarning
from ..recording import RobotResult, RunResult
from ..robot import Robot

__all__ = ["Results"]


class Results:
    """The :class:`~arena.sim.Simulation`'s recording and result."""

    def warn_limits(self) -> None:
        """Warn (:class:`~arena.drives.limits.LimitWarning`, once per robot and run) about each
        robot whose commands were limited on more than 1 % of its steps, naming the limits."""
        for robot in self.robots:
            text = robot.drive.limits.warning(robot.name)
            if text is not None and robot.name not in self._warned:
                self._warned.add(robot.name)
                warnings.warn(LimitWarning(text), stacklevel=3)

    def result(self) -> RunResult:
        robots = {}
        for r in self.robots:
            robots[r.name] = RobotResult(
                status=r.status, time_to_goal=r.time_to_goal, path_length=r.path_length,
                collisions=r.collisions, final_pose=tuple(float(v) for v in r.pose),
                trajectory=self.trajectories[r.name].array(), reason=r.reason, error=r.error,
                score=self.scores.get(r.name), trajectory_columns=("t", "x", "y", "theta", *r.drive.state_columns),
                goals=tuple(zip(r.goals, r.goal_times)) if len(r.goals) > 1 else (),
                clipped_steps=r.drive.limits.clipped_steps, max_excess=r.drive.limits.summary(),
                driven_steps=r.drive.limits.steps)
        return RunResult(scenario=self.name, seed=self.seed, sim_time=round(self.t, 9),
                         wall_time=self.wall_time, steps=self.steps, robots=robots,
                         events=list(self.events), scores=dict(self.scores), ranking=list(self.ranking),
                         sensors=self.sensor_log.snapshot() if self.sensor_log is not None else [])

    # internals ----------------------------------------------------------------------------
    def _log_reading(self, robot: Robot, sensor: Any) -> None:
        self.sensor_log.add(robot.name, sensor, round(self.t, 9))  # type: ignore[union-attr]

    def _record(self, robot: Robot, pose: tuple[float, float, float] | None = None) -> None:
        """Add the trajectory sample of ``robot`` (at ``pose``: its pose now, given by a
        caller that has read it) when this step is one of its sampling steps."""
        trajectory = self.trajectories[robot.name]
        if self.steps % trajectory.every:   # not a sample step: skip reading the pose (hot path)
            return
        x, y, th = robot.pose if pose is None else pose
        extra = robot.drive.state_row()   # drive state columns (steer, pod angles...), often none
        trajectory.maybe_add(self.steps, (self.t, x, y, th, *extra) if extra else (self.t, x, y, th))
