"""The head-up display's text: time, speed, and one line per robot (status, score, hits)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .style import robot_color, shade

if TYPE_CHECKING:  # pragma: no cover
    from ..sim import Simulation

__all__ = ["hud_lines"]


def hud_lines(sim: "Simulation", *, rtf: float | None = None, warp: float | None = None,
              paused: bool = False, selected: str | None = None, fps: float | None = None,
              teleop: bool = False) -> list[tuple[str, str]]:
    """The HUD as ``(text, colour)`` lines: time, speed, then one line per robot.

    >>> import arena
    >>> sim = arena.load_text('''
    ... world: {size: [4, 3]}
    ... robots:
    ...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
    ...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
    ... ''')
    >>> [text for text, _ in hud_lines(sim, warp=1.0, paused=True, selected="r1")]
    ['t = 0.00 s  x1  PAUSED', '> r1  running']
    """
    head = f"t = {sim.t:.2f} s"
    if warp is not None:
        head += "  x" + ("max" if math.isinf(warp) else f"{warp:g}")
    if rtf is not None:
        head += f"  (real {rtf:.2f}x)"
    if fps is not None:
        head += f"  {fps:.0f} fps"
    if paused:
        head += "  PAUSED"
    if not sim.running:
        head += "  FINISHED"
    lines = [(head, "hud_text")]
    for robot in sim.robots:
        mark = ">" if robot.name == selected else " "
        text = f"{mark} {robot.name}  {robot.status}"
        if robot.name in sim.scores:
            text += f"  score {sim.scores[robot.name]:g}"
        if robot.collisions:
            text += f"  hits {robot.collisions}"
        if robot.name in sim.teleop or (teleop and robot.name == selected):
            text += "  [teleop]"
        lines.append((text, shade(robot_color(robot), 1.35)))
    others = {k: v for k, v in sim.scores.items() if k not in sim.robot_by_name}   # team scores
    if others:
        lines.append(("scores: " + ", ".join(f"{k} {v:g}" for k, v in others.items()), "hud_text"))
    if len(sim.ranking) > 1:
        lines.append(("ranking: " + " > ".join(sim.ranking), "hud_text"))
    return lines
