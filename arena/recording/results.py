"""The outcome of a run: :class:`RobotResult` per robot and the :class:`RunResult`, written
as JSON (DESIGN §5's layout; the sensor log streamed to the file entry by entry, so writing
never holds it as Python objects) with the trajectories as CSV beside it."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..geometry import wrap_angle

__all__ = ["RobotResult", "RunResult"]


@dataclass
class RobotResult:
    status: str
    time_to_goal: float | None
    path_length: float
    collisions: int
    final_pose: tuple[float, float, float]
    trajectory: np.ndarray = field(repr=False)
    reason: str = ""
    error: str | None = None
    score: float | None = None
    #: names of the trajectory's columns: t, x, y, theta, then the drive's ``state_columns``
    trajectory_columns: tuple[str, ...] = ("t", "x", "y", "theta")
    #: a robot with several goals: ``((x, y), time reached or None)`` per goal, in order
    goals: tuple[tuple[tuple[float, float], float | None], ...] = ()
    #: steps on which some limit cut the robot's command (:mod:`arena.drives.limits`) ...
    clipped_steps: int = 0
    #: ... each limit that acted: ``{limit: {"steps", "excess", "unit"}}`` (its largest excess)
    max_excess: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: the steps the robot's drive ran
    driven_steps: int = 0

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "status": self.status,
            "time_to_goal": self.time_to_goal,
            "path_length": self.path_length,
            "collisions": self.collisions,
            "final_pose": list(self.final_pose),
        }
        if self.reason:
            out["reason"] = self.reason
        if self.error:
            out["error"] = self.error
        if self.score is not None:
            out["score"] = self.score
        if self.goals:
            out["goals"] = [{"goal": [float(g[0]), float(g[1])], "t": t} for g, t in self.goals]
        if self.clipped_steps:   # like reason and error: written when there is something to say
            out["clipped_steps"] = self.clipped_steps
            out["driven_steps"] = self.driven_steps
            out["max_excess"] = {k: dict(v) for k, v in self.max_excess.items()}
        return out

    def clipped_text(self) -> str:
        """``-``, or the share of limited steps and the limit that acted most (for tables)."""
        if not self.clipped_steps:
            return "-"
        name, worst = max(self.max_excess.items(), key=lambda kv: kv[1]["steps"])
        share = 100.0 * self.clipped_steps / max(self.driven_steps, 1)
        return f"{share:.1f} % {name} +{worst['excess']:.3g} {worst['unit']}"


@dataclass
class RunResult:
    """Outcome of one run. ``to_json`` writes DESIGN §5's layout; ``wall_time`` is the only
    field that differs between two runs of the same scenario and seed."""

    scenario: str
    seed: int
    sim_time: float
    wall_time: float
    steps: int
    robots: dict[str, RobotResult]
    events: list[dict[str, Any]]
    scores: dict[str, float]
    ranking: list[str] = field(default_factory=list)
    #: record: {sensors: true}: every reading (a :class:`SensorRecords`, or a list of entries)
    sensors: Sequence[dict[str, Any]] = field(default_factory=list)
    #: robot name -> its deviation from a reference curve (``arena run --reference``;
    #: :meth:`arena.report.Reference.deviation`): file, max_deviation, mean_deviation [m], ...
    reference: dict[str, dict[str, Any]] = field(default_factory=dict)

    def to_dict(self, wall_time: bool = True) -> dict[str, Any]:
        """The result as plain data (the sensor log, if any, as a list of entries)."""
        return self._dict(wall_time, list(self.sensors))

    def _dict(self, wall_time: bool, sensors: Any) -> dict[str, Any]:
        out: dict[str, Any] = {
            "scenario": self.scenario,
            "seed": self.seed,
            "sim_time": self.sim_time,
            "steps": self.steps,
            "robots": {name: r.to_dict() for name, r in self.robots.items()},
            "events": self.events,
            "scores": self.scores,
        }
        if self.ranking:
            out["ranking"] = self.ranking
        if self.sensors:
            out["sensors"] = sensors
        if self.reference:
            out["reference"] = self.reference
        if wall_time:
            out["wall_time"] = self.wall_time
        return out

    def to_json(self, path: str | Path, trajectories: bool = True) -> Path:
        """Write the result; trajectories go to ``<stem>.trajectories.csv`` beside it."""
        path = Path(path)
        # the sensor log is streamed in place of a marker: the same text as json.dumps of
        # the whole result, without the whole log as Python objects
        marker = "\x00sensors\x00"
        data = self._dict(True, marker)
        if trajectories:
            traj_path = path.with_name(path.stem + ".trajectories.csv")
            self.trajectories_to_csv(traj_path)
            for name in data["robots"]:
                data["robots"][name]["trajectory_file"] = traj_path.name
        text = json.dumps(_finite(data), indent=1)
        if "sensors" not in data:
            path.write_text(text + "\n")
            return path
        head, tail = text.split(json.dumps(marker), 1)
        with open(path, "w") as fh:
            fh.write(head + "[")
            sep = "\n  "
            for entry in self.sensors:   # one level deeper than the top-level keys (indent 1)
                fh.write(sep + json.dumps(_finite(entry), indent=1).replace("\n", "\n  "))
                sep = ",\n  "
            fh.write("\n ]" + tail + "\n")
        return path

    def trajectories_to_csv(self, path: str | Path) -> None:
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(["robot", "t", "x", "y", "theta"])
            for name, r in self.robots.items():
                for row in r.trajectory:
                    writer.writerow([name, *(repr(float(v)) for v in row[:4])])

    def summary_rows(self) -> list[tuple[str, ...]]:
        """One row per robot for the run summary: status, time to goal, path length, collisions
        and final pose, its heading wrapped to (-180°, 180°] (``final_pose`` keeps the heading
        as integrated, turns included)."""
        rows = []
        for name, r in self.robots.items():
            ttg = "-" if r.time_to_goal is None else f"{r.time_to_goal:.2f}"
            rows.append((name, r.status, ttg, f"{r.path_length:.2f}", str(r.collisions),
                         "({:.2f}, {:.2f}, {:.0f}°)".format(r.final_pose[0], r.final_pose[1],
                                                            math.degrees(wrap_angle(r.final_pose[2]))),
                         r.clipped_text()))

        return rows


def _finite(obj: Any) -> Any:
    """JSON has no inf/nan: write them as strings so the file stays standard JSON."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _finite(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj
