"""Matches of a tournament: the two sides of a scenario, who plays whom, and each outcome.

A tournament plays every pair of controllers on a two-sided game scenario over seeds, on
both starting sides. It is an experiment of ``mode: tournament`` (:func:`arena.batch.plan`
makes one cell per match; :func:`arena.batch.tournament` plays one from Python), so matches
run in the batch's isolated workers and every finished match is on disk at once.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from ..config.scenario import ScenarioSpec, load_scenario
from ..errors import ConfigError
from ..game import competitor_map

if TYPE_CHECKING:  # pragma: no cover
    from ..recording import RunResult
    from ..sim import Simulation

__all__ = ["tournament_sides", "tournament_matches", "match_outcome", "scenario_controllers"]


def _sides(scenario: ScenarioSpec) -> dict[str, list[int]]:
    """Competitor name -> indices of its robots, in file order (as the game scores them)."""
    game = scenario.sections.get("game")
    scoring = game.scoring if game is not None else "auto"
    of = competitor_map([(r.name, r.team) for r in scenario.robots], scoring)
    out: dict[str, list[int]] = {}
    for i, r in enumerate(scenario.robots):
        out.setdefault(of[r.name], []).append(i)
    return out


def tournament_sides(scenario: ScenarioSpec, file: str | None = None) -> list[list[int]]:
    """The robot indices of a tournament's two sides: its first two competitors.

    Raises:
        ConfigError: the scenario has no game (nothing decides a match) or fewer than two
            competitors (robots, or teams).
    """
    if scenario.sections.get("game") is None:
        raise ConfigError("the scenario has no game section: a tournament needs a winner", file=file,
                          key="game")
    sides = _sides(scenario)
    if len(sides) < 2:
        raise ConfigError("a tournament needs a scenario with two competitors (robots or teams); "
                          f"it has {len(sides)}: {', '.join(sides) or 'none'}", file=file, key="robots")
    return list(sides.values())[:2]


def tournament_matches(names: Sequence[str], seeds: Sequence[int], swap: bool = True) -> list[tuple[int, str, str]]:
    """Every pair of ``names`` over ``seeds`` (and both side orders when ``swap``), as
    ``(seed, a, b)`` with ``a`` on the first side, in play order.

    >>> tournament_matches(["x", "y", "z"], [1], swap=False)
    [(1, 'x', 'y'), (1, 'x', 'z'), (1, 'y', 'z')]
    >>> tournament_matches(["x", "y"], [1, 2])
    [(1, 'x', 'y'), (1, 'y', 'x'), (2, 'x', 'y'), (2, 'y', 'x')]
    """
    out = []
    for a, b in itertools.combinations(names, 2):
        for seed in seeds:
            out += [(int(seed), x, y) for x, y in ([(a, b), (b, a)] if swap else [(a, b)])]
    return out


def match_outcome(sim: "Simulation", result: "RunResult", names: Sequence[str]) -> dict[str, Any]:
    """A finished match as a tournament row: ``a``, ``b`` (``names``, on the first and second
    side), ``a_side``, ``b_side``, ``winner`` (a name or ``"draw"``), ``reason``, ``score_a``,
    ``score_b``, ``sim_time``."""
    sides = list(_sides(sim.scenario))
    game = sim.sections.get("game")
    winner_side = game.winner if game is not None else None
    winner = names[sides.index(winner_side)] if winner_side in sides[:2] else "draw"
    return {
        "a": names[0], "b": names[1], "a_side": sides[0], "b_side": sides[1],
        "winner": winner, "reason": game.reason if game is not None else "",
        "score_a": result.scores.get(sides[0], 0.0), "score_b": result.scores.get(sides[1], 0.0),
        "sim_time": result.sim_time,
    }


def scenario_controllers(scenario: str | Path) -> dict[str, Any]:
    """The distinct controllers of a scenario's robots, named by class (``{name: spec}``)."""
    out: dict[str, Any] = {}
    for r in load_scenario(scenario).robots:
        if r.controller is None:
            continue
        spec: dict[str, Any] = {"class": r.controller.ref, "params": dict(r.controller.params)}
        if r.controller.rate is not None:
            spec["rate"] = r.controller.rate
        if spec in out.values():
            continue
        name = spec["class"].rpartition(":")[2]
        n, base = 2, name
        while name in out:
            name, n = f"{base}{n}", n + 1
        out[name] = spec
    return out
