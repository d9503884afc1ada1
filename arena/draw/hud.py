"""The head-up display's text (time, speed, one line per robot: status, score, hits) and the
key of the picture's lines and markers."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .style import EVENT_STYLES, GOAL_MARK, beam_color, event_mark, legible_on, robot_color, series_color

if TYPE_CHECKING:  # pragma: no cover
    from ..sim import Simulation

__all__ = ["hud_lines", "key_entries"]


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
        lines.append((text, legible_on(robot_color(robot), "hud_bg")))
    others = {k: v for k, v in sim.scores.items() if k not in sim.robot_by_name}   # team scores
    if others:
        lines.append(("scores: " + ", ".join(f"{k} {v:g}" for k, v in others.items()), "hud_text"))
    if len(sim.ranking) > 1:
        lines.append(("ranking: " + " > ".join(sim.ranking), "hud_text"))
    return lines


def key_entries(sim: "Simulation | None" = None) -> list[tuple[str, str, str, int]]:
    """The key of a picture: ``(label, glyph, colour, size)`` per line kind and event marker.

    ``glyph`` is a marker kind (:data:`~arena.draw.style.MARKER_KINDS`) or ``"line"``,
    ``"dashed"``, ``"beam"``; lines take the first robot's colour (each robot has its own).

    >>> [label for label, *_ in key_entries()][:5]
    ['trail', 'lidar beams', 'planned path', 'm-line', 'goal']
    """
    color = robot_color(sim.robots[0]) if sim is not None and sim.robots else series_color(0)
    entries = [("trail", "line", color, 2), ("lidar beams", "beam", beam_color(color), 1),
               ("planned path", "dashed", color, 2), ("m-line", "dashed", event_mark("m_line").color, 1),
               ("goal", GOAL_MARK.marker, color, GOAL_MARK.size)]
    seen = set()
    for mark in EVENT_STYLES.values():
        if mark.marker and mark.label not in seen:
            seen.add(mark.label)
            entries.append((mark.label, mark.marker, mark.color, mark.size))
    other = event_mark("other_event")
    entries.append(("other event", other.marker, other.color, other.size))
    return entries
