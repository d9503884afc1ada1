"""Who competes and how they stand: competitors, scores, who is out, and the ranking.

A *competitor* is a team, or a robot without a team when the game scores by robot
(``scoring: robots``, or ``auto`` with no team in the scenario).

>>> board = Scoreboard(competitor_map([("r1", "red"), ("r2", "red"), ("r3", None)], "auto"))
>>> board.competitors
['red', 'r3']
>>> board.scores["r3"] += 2.0
>>> board.out["r1"] = 1.5
>>> board.leader(), board.standing(), board.ranking()
('r3', ['red', 'r3'], ['r3', 'red'])
"""

from __future__ import annotations

import math
from typing import Iterable

__all__ = ["competitor_map", "Scoreboard"]


def competitor_map(robots: Iterable[tuple[str, str | None]], scoring: str = "auto") -> dict[str, str]:
    """Robot name -> its competitor, for ``(name, team)`` pairs in file order.

    >>> competitor_map([("a", "x"), ("b", None)], "robots")
    {'a': 'a', 'b': 'b'}
    """
    robots = list(robots)
    by_team = scoring == "teams" or (scoring == "auto" and any(team for _, team in robots))
    return {name: (team or name) if by_team else name for name, team in robots}


class Scoreboard:
    """Scores of the competitors (in file order), the robots that are out (name -> time) and
    the winner once the match is decided."""

    def __init__(self, competitor_of: dict[str, str]) -> None:
        self.competitor_of = competitor_of
        self.competitors: list[str] = list(dict.fromkeys(competitor_of.values()))
        self.scores: dict[str, float] = {c: 0.0 for c in self.competitors}
        self.out: dict[str, float] = {}
        self.winner: str | None = None

    def recipients(self, to: str) -> list[str]:
        """The competitors ``to`` names: ``all``, a robot (its competitor) or a competitor."""
        return self.competitors if to == "all" else [self.competitor_of.get(to, to)]

    def standing(self) -> list[str]:
        """Competitors with a robot still in, in file order."""
        alive = {c for name, c in self.competitor_of.items() if name not in self.out}
        return [c for c in self.competitors if c in alive]

    def leader(self, standing: bool = False) -> str | None:
        """The unique best competitor by score (among those still in, if asked), else None."""
        pool = self.standing() if standing else self.competitors
        if len(pool) == 1:
            return pool[0]
        if not pool:
            return None
        best = max(self.scores[c] for c in pool)
        top = [c for c in pool if self.scores[c] == best]
        return top[0] if len(top) == 1 else None

    def ranking(self) -> list[str]:
        """Competitors best first: the winner, then those still in, by score, later-out first."""
        standing = set(self.standing())

        def key(item: tuple[int, str]):
            i, c = item
            outs = [t for name, t in self.out.items() if self.competitor_of[name] == c]
            return (c != self.winner or self.winner is None, c not in standing, -self.scores.get(c, 0.0),
                    -max(outs, default=math.inf), i)
        return [c for _, c in sorted(enumerate(self.competitors), key=key)]
