"""Shared pieces of the book's exercises: build a one-robot scenario, run it, fit a circle.

Every exercise script in this folder uses :func:`scenario` and :func:`run` so each stays a
few lines of the book's own numbers. Worlds have no border: the book's robots start at or
around the origin, on the edge of the world rectangle.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, Callable

import numpy as np
import yaml

import arena
from arena.controller import FunctionController
from arena.drives.limits import LimitWarning


def scenario(drive: dict[str, Any], pose=(0.0, 0.0, 0.0), max_time: float = 10.0, dt: float = 0.01,
             size=(20.0, 20.0), radius: float = 0.2, name: str = "book", **robot: Any) -> str:
    """YAML of one robot (``drive``, a circle of ``radius``) at ``pose`` (x, y, heading [rad])."""
    doc = {"name": name, "max_time": max_time, "dt": dt, "record": {"rate": 1.0 / dt},
           "world": {"size": list(size), "border": False},
           "robots": [{"name": "r1", "pose": [pose[0], pose[1], math.degrees(pose[2])],
                       "model": {"shape": {"type": "circle", "radius": radius}, "drive": drive}, **robot}]}
    return yaml.safe_dump(doc, sort_keys=False)


def run(text: str, command: Callable[[arena.Observation], Any] | None = None, seed: int | None = None,
        quiet: bool = True) -> arena.RobotResult:
    """Run the scenario (``command(obs)`` as the controller, if given); the robot's result."""
    sim = arena.load_text(text, seed=seed)
    if command is not None:
        sim.attach_controller(sim.robots[0], FunctionController(command))
    with warnings.catch_warnings():
        if quiet:
            warnings.simplefilter("ignore", LimitWarning)
        return sim.run().robots["r1"]


def fit_circle(xy: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle through points (Kåsa fit): centre x, centre y, radius."""
    x, y = xy[:, 0], xy[:, 1]
    a = np.column_stack([2 * x, 2 * y, np.ones_like(x)])
    cx, cy, c = np.linalg.lstsq(a, x * x + y * y, rcond=None)[0]
    return float(cx), float(cy), float(math.sqrt(c + cx * cx + cy * cy))


def report(rows: list[tuple[str, float, float]], title: str) -> None:
    """Print ``(quantity, book, arena)`` rows with their relative difference."""
    print(title)
    for name, book, got in rows:
        rel = abs(got - book) / abs(book) if book else abs(got - book)
        print(f"  {name:<28} book {book:>14.9g}   arena {got:>14.9g}   rel. diff {rel:.2e}")
