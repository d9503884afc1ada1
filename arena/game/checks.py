"""The game's checks before a match: every rule names what the scenario has, and every end
condition can be met and is not met at the start.

:func:`check_game` reads the rules against a :class:`Setting` (robots, objects, zones and
obstacles as the scenario places them) and raises :class:`~arena.errors.ConfigError` at the
rule's key path and line.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Any, Iterable

from ..config.specs import Source
from ..errors import ConfigError
from ..world import Zone
from .schema import GameSpec
from .scoring import competitor_map

__all__ = ["Setting", "check_game", "matches"]


@dataclass(frozen=True)
class Setting:
    """What a game's rules are checked against: the scenario around them at the start."""

    file: str | None
    robots: list[tuple[str, str | None, tuple[float, float]]]    # name, team, start (x, y)
    objects: list[tuple[str, str | None, tuple[float, float]]]   # movable objects: name, tag, centre
    zones: dict[str, Zone]
    obstacles: Any            # shapely geometry of the static obstacles (the map's cells too)
    border: bool
    size: tuple[float, float]
    max_time: float


def matches(rule: Any, name: str, team: str | None) -> bool:
    """Whether a rule's ``robot`` and ``team`` keys (unset: any) select this robot."""
    return ((rule.robot is None or rule.robot == name)
            and (rule.team is None or rule.team == team))


class _Checker:
    def __init__(self, game: GameSpec, setting: Setting) -> None:
        self.game = game
        self.s = setting
        self.competitor_of = competitor_map([(n, t) for n, t, _ in setting.robots], game.scoring)
        self.competitors = set(self.competitor_of.values())
        self.teams = {t for _, t, _ in setting.robots if t}
        self.tags = {tag for _, tag, _ in setting.objects if tag}

    def error(self, where: Source, key: str | None, message: str, found: Any = None) -> ConfigError:
        full = where.key or "game"
        if key:
            full += f".{key}"
        return ConfigError(message, file=where.file, key=full, line=where.line,
                           found=None if found is None else repr(found))

    def name(self, where, key: str, value: str | None, known: Iterable[str], what: str) -> None:
        known = set(known)
        if value is None or value in known:
            return
        hint = difflib.get_close_matches(value, sorted(known), n=1)
        raise self.error(where, key, f"no {what} named {value!r}"
                         + (f" (did you mean {hint[0]!r}?)" if hint else "")
                         + f"; the scenario has: {', '.join(sorted(known)) or 'none'}", value)

    def recipient(self, where, to: str | None, allow: set[str]) -> None:
        if to is not None:
            known = set(self.competitor_of) | self.competitors | allow
            self.name(where, "to", to, known, "robot, team or keyword")

    def references(self) -> None:
        game, zones, robots = self.game, self.s.zones, [n for n, _, _ in self.s.robots]
        for trig in game.triggers:
            where = trig.source
            self.name(where, f"on_{trig.on}", trig.zone, zones, "zone")
            self.name(where, "robot", trig.robot, robots, "robot")
            self.name(where, "team", trig.team, self.teams, "team")
            self.name(where, "tag", trig.tag, self.tags, "movable-object tag")
            self.recipient(where, trig.to, {"self"} if trig.tag is None else {"last_touch"})
        for timer in game.timers:
            self.recipient(timer.source, timer.to, {"all"})
        for end in game.end:
            where = end.source
            if end.zone is not None:
                self.name(where, "zone", end.zone, zones, "zone")
            self.name(where, "robot", end.robot, robots, "robot")
            self.name(where, "team", end.team, self.teams, "team")
            if end.type == "all_in_zone":
                self.name(where, "tag", end.tag, self.tags, "movable-object tag")
            if end.type == "score" and end.who is not None:
                self.name(where, "who", end.who, self.competitors, "competitor (robot or team)")

    def arena(self) -> bool:
        """Whether robots can leave the arena (a zone bounds play, or the world has no border)."""
        game = self.game
        if game.arena:
            self.name(game.source, "arena", game.arena, self.s.zones, "zone")
            zone = self.s.zones[game.arena]
            for name, _, (x, y) in self.s.robots:
                if not zone.contains(x, y):
                    raise self.error(game.source, "arena", f"robot {name!r} starts outside the arena "
                                                           f"zone {game.arena!r}", game.arena)
            return True
        return not self.s.border

    def ends(self, bounded: bool) -> None:
        game, s = self.game, self.s
        for end in game.end:
            where, kind = end.source, end.type
            if end.zone is not None:
                zone = s.zones[end.zone]
                free = zone.geometry.difference(s.obstacles)
                if free.is_empty or free.area <= 0:
                    raise self.error(where, "zone", f"can never be met: zone {end.zone!r} lies "
                                                    "entirely inside obstacles")
            if kind == "reach_zone":
                for name, team, (x, y) in s.robots:
                    if matches(end, name, team) and zone.contains(x, y):
                        raise self.error(where, "zone", f"met before the match starts: robot {name!r} "
                                                        f"starts inside zone {end.zone!r}")
            elif kind == "all_in_zone":
                objs = [xy for _, tag, xy in s.objects if tag == end.tag]
                if all(zone.contains(x, y) for x, y in objs):
                    raise self.error(where, "zone", f"met before the match starts: every {end.tag!r} "
                                                    f"object starts inside zone {end.zone!r}")
            elif kind in ("leaves_arena", "last_standing"):
                eliminating = kind == "last_standing" and any(t.eliminate for t in game.triggers)
                if not bounded and not eliminating:
                    raise self.error(where, "type", "can never be met: the world has a border and the "
                                                    "game no `arena` zone, so no robot can leave the arena"
                                                    + (" (and no trigger eliminates)" if kind == "last_standing" else ""))
                if kind == "last_standing" and len(self.competitors) < 2:
                    raise self.error(where, "type", "can never be met: needs at least two competitors")
            elif kind == "time_limit":
                if end.time > s.max_time + 1e-9:
                    raise self.error(where, "time", f"can never be met: the scenario's max_time "
                                                    f"({s.max_time:g} s) ends the run first", end.time)
            elif kind == "score":
                if end.threshold <= 0:
                    raise self.error(where, "threshold", "met before the match starts: scores start at 0",
                                     end.threshold)
                if not [t for t in (*game.triggers, *game.timers) if t.score > 0]:
                    raise self.error(where, "threshold", "can never be met: no trigger or timer awards "
                                                         "positive points", end.threshold)


def check_game(game: GameSpec, setting: Setting) -> None:
    """Check a ``game:`` section against its scenario (raises ConfigError)."""
    checker = _Checker(game, setting)
    checker.references()
    checker.ends(checker.arena())
