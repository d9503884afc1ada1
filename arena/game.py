"""The game layer: zones with triggers, scores, timers, end conditions, teams and penalties.

A scenario's ``game:`` section (schema :data:`GAME_SCHEMA`, registered with the section) is
turned into a :class:`Game` by :class:`~arena.sim.Simulation`; the game then follows every
physics step through the simulation's hooks. The game tracks which tracked zone each robot centre and each tagged movable object
centre is in, fires triggers on entry, exit and stay, keeps ``sim.scores`` (one entry per
*competitor*: a team, or a robot without a team) and ``sim.ranking`` (competitors best
first), records its events in ``sim.events`` and ends the match (``sim.stop()``) when an
end condition is met.

>>> import arena
>>> sim = arena.load_text('''
... max_time: 5
... world:
...   size: [4, 2]
...   zones: [{name: goal, type: rect, center: [3, 1], size: [0.4, 2]}]
... robots:
...   - name: r1
...     pose: [1, 1, 0]
...     model: {shape: {type: circle, radius: 0.1},
...             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
...     controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}}
... game:
...   triggers: [{on_enter: goal, score: 1}]
...   end: [{type: reach_zone, zone: goal}]
... ''')
>>> result = sim.run()
>>> result.scores, result.ranking, result.robots["r1"].status
({'r1': 1.0}, ['r1'], 'reached_goal')

Tournaments (every pair of controllers over seeds, both starting sides) are run by
:func:`tournament` and summarised by :func:`tournament_table`; from a shell:
``arena tournament worlds/games/sumo.yaml --seeds 1 2``.
"""

from __future__ import annotations

import difflib
import itertools
import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from .config.registry import SECTIONS
from .config.scenario import load_scenario
from .config.schema import Bool, Ctx, Field, ListOf, Mapping, Number, Str, Typed
from .errors import ConfigError
from .shapes import Rect
from .sim import load
from .world import Zone

if TYPE_CHECKING:  # pragma: no cover
    from .robot import Robot
    from .sim import Simulation

__all__ = ["GAME_SCHEMA", "END_SCHEMAS", "Game", "tournament", "tournament_table", "tournament_matches",
           "tournament_sides", "match_outcome", "scenario_controllers"]

COLLISION_KINDS = ("wall", "obstacle", "map", "robot", "movable")


# schema ---------------------------------------------------------------------------------------

def _keep_line(out: dict, ctx: Ctx) -> None:
    """Remember the item's key path and line so semantic errors in Game can point at it."""
    out["_where"] = (ctx.path, ctx.line)


def _check_trigger(out: dict, ctx: Ctx) -> None:
    kinds = [k for k in ("on_enter", "on_exit", "on_stay") if out[k] is not None]
    if len(kinds) != 1:
        raise ctx.error("a trigger needs exactly one of on_enter, on_exit, on_stay (the zone name)"
                        + (f"; found {', '.join(kinds)}" if kinds else ""))
    if out["tag"] is not None and (out["robot"] is not None or out["team"] is not None):
        raise ctx.error("a trigger is for a robot (robot/team) or for tagged objects (tag), not both")
    _keep_line(out, ctx)


def _check_timer(out: dict, ctx: Ctx) -> None:
    if (out["at"] is None) == (out["every"] is None):
        raise ctx.error("a timer needs exactly one of 'at' or 'every' [s]")
    if out["score"] != 0 and out["to"] is None:
        raise ctx.error("a timer that scores needs 'to' (a robot, a team or 'all')")
    _keep_line(out, ctx)


TRIGGER_SCHEMA = Mapping({
    "name": Field(Str(), None, "reported in events; default trigger<i>"),
    "on_enter": Field(Str(), None, "zone: fires once each time the subject's centre enters it"),
    "on_exit": Field(Str(), None, "zone: fires once each time the subject's centre leaves it"),
    "on_stay": Field(Str(), None, "zone: fires every `every` seconds the subject stays inside"),
    "robot": Field(Str(), None, "only this robot (default: any robot, unless `tag` is given)"),
    "team": Field(Str(), None, "only robots of this team"),
    "tag": Field(Str(), None, "movable objects with this tag instead of robots"),
    "every": Field(Number(gt=0), 1.0, "[s] period of on_stay"),
    "score": Field(Number(), 0.0, "points added (negative: taken) when the trigger fires"),
    "to": Field(Str(), None, "who scores: 'self' (robots' default), 'last_touch' (objects' "
                             "default: the robot that last touched it), a robot or a team"),
    "once": Field(Bool(), False, "fire at most once per robot or object over the match"),
    "eliminate": Field(Bool(), False, "the robot that fires it is out of the match"),
}, name="trigger", check_extra=_check_trigger)

TIMER_SCHEMA = Mapping({
    "name": Field(Str(), None),
    "at": Field(Number(ge=0), None, "[s] fire once at this time"),
    "every": Field(Number(gt=0), None, "[s] fire periodically"),
    "score": Field(Number(), 0.0),
    "to": Field(Str(), None, "a robot, a team, or 'all'"),
}, name="timer", check_extra=_check_timer)

_subject = {"robot": Field(Str(), None, "default: any robot"), "team": Field(Str(), None)}

END_SCHEMAS: dict[str, Mapping] = {
    "reach_zone": Mapping({"zone": Field(Str()), **_subject}, check_extra=_keep_line),
    "all_in_zone": Mapping({"tag": Field(Str()), "zone": Field(Str())}, check_extra=_keep_line),
    "leaves_arena": Mapping(dict(_subject), check_extra=_keep_line),
    "last_standing": Mapping({}, check_extra=_keep_line),
    "time_limit": Mapping({"time": Field(Number(gt=0), doc="[s]")}, check_extra=_keep_line),
    "score": Mapping({"threshold": Field(Number()), "who": Field(Str(), None, "default: any competitor")},
                     check_extra=_keep_line),
}

PENALTY_SCHEMA = Mapping({
    "collision": Field(Number(ge=0), 0.0, "points taken per contact begin"),
    "collision_with": Field(ListOf(Str(COLLISION_KINDS)), ["wall", "obstacle", "map"],
                            "what a penalised contact is with"),
    "leave_arena": Field(Number(ge=0), 0.0, "points taken when a robot leaves the arena"),
}, name="penalties")

GAME_SCHEMA = Mapping({
    "arena": Field(Str(), None, "zone bounding play: a robot whose centre leaves it is out "
                                "(default: the world rectangle)"),
    "scoring": Field(Str(("auto", "teams", "robots")), "auto",
                     "auto: by team when any robot has a `team`, else by robot"),
    "triggers": Field(ListOf(TRIGGER_SCHEMA), []),
    "timers": Field(ListOf(TIMER_SCHEMA), []),
    "end": Field(ListOf(Typed(lambda: END_SCHEMAS, "end condition")), []),
    "penalties": Field(PENALTY_SCHEMA, {"collision": 0.0, "collision_with": ["wall", "obstacle", "map"],
                                        "leave_arena": 0.0}),
}, name="game", check_extra=_keep_line)


# runtime --------------------------------------------------------------------------------------

@dataclass
class _Subject:
    """A robot or a tagged object whose zone membership the game tracks."""

    kind: str            # "robot" or "object"
    name: str
    tag: str | None
    body: Any
    robot: "Robot | None" = None
    inside: set[str] = field(default_factory=set)
    stay_steps: dict[int, int] = field(default_factory=dict)   # trigger index -> steps inside
    last_touch: str | None = None   # objects: the robot that last began a contact with it
    out: bool = False
    triggers: list[tuple[int, dict[str, Any]]] = field(default_factory=list)  # those that apply to it
    stays: bool = False             # some on_stay trigger applies: check every step


@SECTIONS.register("game", GAME_SCHEMA)
class Game:
    """The rules of one match, bound to its :class:`~arena.sim.Simulation`.

    Built by the simulation for a scenario with a ``game:`` section (this class is that
    section's registered plugin); it observes the run through the simulation's public hooks:
    :meth:`~arena.sim.Simulation.on_contact` (penalties, who last touched an object) and
    :meth:`~arena.sim.Simulation.on_step` (zones, timers, end conditions).

    Attributes after the match: ``over`` (bool), ``reason`` (text), ``winner`` (competitor
    name, or None for a draw), ``truncated`` (ended by a ``time_limit``), ``out`` (robot
    name -> time it left the arena or was eliminated).

    Raises:
        ConfigError: a rule names a zone, robot, team or tag the scenario lacks, or an end
            condition can never be met (or is met before the match starts).
    """

    def __init__(self, cfg: dict[str, Any], sim: "Simulation") -> None:
        self.cfg = cfg
        self.file = sim.file
        self.dt = sim.dt
        world = sim.world
        self.robots = list(sim.robots)
        self.zones: dict[str, Zone] = {z.name: z for z in world.zones}
        teams_used = any(r.team for r in self.robots)
        by_team = cfg["scoring"] == "teams" or (cfg["scoring"] == "auto" and teams_used)
        self.competitor_of: dict[str, str] = {
            r.name: (r.team or r.name) if by_team else r.name for r in self.robots}
        self.competitors: list[str] = list(dict.fromkeys(self.competitor_of.values()))
        self.teams = {r.team for r in self.robots if r.team}
        self.tags = {m.tag for m in world.movables if m.tag}
        self.penalties = cfg["penalties"]
        self.over = False
        self.truncated = False
        self.reason = ""
        self.winner: str | None = None
        self.out: dict[str, float] = {}
        self._contacts: list[tuple[str, str, str]] = []   # (robot, kind, name) since the last step
        self._dirty = True

        self._validate_refs(world)
        self.arena = self._region_of(cfg["arena"], "arena") if cfg["arena"] else None
        if self.arena is not None:
            for r in self.robots:
                if not self.arena.contains(*r.body.position):
                    raise self._error(cfg["_where"], "arena", f"robot {r.name!r} starts outside the arena "
                                                              f"zone {cfg['arena']!r}", cfg["arena"])
        if self.arena is None and not world.border:
            w, h = world.size
            bounds = Rect((w / 2, h / 2), (w, h))
            self.arena = Zone("arena", None, bounds.geometry(), bounds)
        tracked = {t[k] for t in cfg["triggers"] for k in ("on_enter", "on_exit", "on_stay") if t[k]}
        tracked |= {e["zone"] for e in cfg["end"] if "zone" in e}
        self.regions = {name: self.zones[name] for name in sorted(tracked)}
        tags_used = {t["tag"] for t in cfg["triggers"] if t["tag"]}
        tags_used |= {e["tag"] for e in cfg["end"] if e["type"] == "all_in_zone"}
        self.subjects: list[_Subject] = [_Subject("robot", r.name, r.team, r.body, robot=r) for r in self.robots]
        self.subjects += [_Subject("object", m.name, m.tag, m.body) for m in world.movables if m.tag in tags_used]
        self._by_object = {s.name: s for s in self.subjects if s.kind == "object"}
        for s in self.subjects:
            s.inside = self._zones_of(s)
            s.triggers = [(i, t) for i, t in enumerate(cfg["triggers"]) if self._applies(t, s)]
            s.stays = any(t["on_stay"] is not None for _, t in s.triggers)
        self._fired_once: set[tuple[int, str]] = set()
        self._timer_next = [t["at"] if t["at"] is not None else t["every"] for t in cfg["timers"]]
        self._check_ends(world, sim)
        self.scores: dict[str, float] = {c: 0.0 for c in self.competitors}
        sim.scores = self.scores
        sim.ranking = self.ranking()
        sim.on_contact(self._on_contact)
        sim.on_step(self.after_step)

    # load-time checks -----------------------------------------------------------------------
    def _error(self, where: tuple[str, int | None] | str, key: str | None, message: str,
               found: Any = None) -> ConfigError:
        path, line = (where, None) if isinstance(where, str) else where
        full = f"game.{path}" if path and not path.startswith("game") else (path or "game")
        if key:
            full += f".{key}"
        return ConfigError(message, file=self.file, key=full, line=line,
                           found=None if found is None else repr(found))

    def _name_check(self, where, key: str, value: str | None, known, what: str) -> None:
        if value is None or value in known:
            return
        hint = difflib.get_close_matches(value, sorted(known), n=1)
        raise self._error(where, key, f"no {what} named {value!r}"
                          + (f" (did you mean {hint[0]!r}?)" if hint else "")
                          + f"; the scenario has: {', '.join(sorted(known)) or 'none'}", value)

    def _region_of(self, name: str, key: str) -> "Zone":
        self._name_check(self.cfg["_where"], key, name, self.zones, "zone")
        return self.zones[name]

    def _validate_refs(self, world) -> None:
        robots = {r.name for r in self.robots}
        for trig in self.cfg["triggers"]:
            where = trig["_where"]
            kind = next(k for k in ("on_enter", "on_exit", "on_stay") if trig[k] is not None)
            self._name_check(where, kind, trig[kind], self.zones, "zone")
            self._name_check(where, "robot", trig["robot"], robots, "robot")
            self._name_check(where, "team", trig["team"], self.teams, "team")
            self._name_check(where, "tag", trig["tag"], self.tags, "movable-object tag")
            self._check_to(where, trig["to"], allow={"self"} if trig["tag"] is None else {"last_touch"})
        for timer in self.cfg["timers"]:
            self._check_to(timer["_where"], timer["to"], allow={"all"})
        for end in self.cfg["end"]:
            where = end["_where"]
            if "zone" in end:
                self._name_check(where, "zone", end["zone"], self.zones, "zone")
            self._name_check(where, "robot", end.get("robot"), robots, "robot")
            self._name_check(where, "team", end.get("team"), self.teams, "team")
            if end["type"] == "all_in_zone":
                self._name_check(where, "tag", end["tag"], self.tags, "movable-object tag")
            if end["type"] == "score" and end["who"] is not None:
                self._name_check(where, "who", end["who"], set(self.competitors), "competitor (robot or team)")

    def _check_to(self, where, to: str | None, allow: set[str]) -> None:
        if to is None:
            return
        known = set(self.competitor_of) | set(self.competitors) | allow
        self._name_check(where, "to", to, known, "robot, team or keyword")

    def _check_ends(self, world, sim: "Simulation") -> None:
        for end in self.cfg["end"]:
            where, kind = end["_where"], end["type"]
            if "zone" in end:
                free = self.zones[end["zone"]].geometry.difference(world.obstacle_geometry)
                if free.is_empty or free.area <= 0:
                    raise self._error(where, "zone", f"can never be met: zone {end['zone']!r} lies "
                                                     "entirely inside obstacles")
            if kind == "reach_zone":
                for s in self._robot_subjects(end):
                    if end["zone"] in s.inside:
                        raise self._error(where, "zone", f"met before the match starts: robot {s.name!r} "
                                                         f"starts inside zone {end['zone']!r}")
            elif kind == "all_in_zone":
                objs = [s for s in self.subjects if s.kind == "object" and s.tag == end["tag"]]
                if all(end["zone"] in s.inside for s in objs):
                    raise self._error(where, "zone", f"met before the match starts: every {end['tag']!r} "
                                                     f"object starts inside zone {end['zone']!r}")
            elif kind in ("leaves_arena", "last_standing"):
                eliminating = kind == "last_standing" and any(t["eliminate"] for t in self.cfg["triggers"])
                if self.arena is None and not eliminating:
                    raise self._error(where, "type", "can never be met: the world has a border and the "
                                                     "game no `arena` zone, so no robot can leave the arena"
                                                     + (" (and no trigger eliminates)" if kind == "last_standing" else ""))
                if kind == "last_standing" and len(self.competitors) < 2:
                    raise self._error(where, "type", "can never be met: needs at least two competitors")
            elif kind == "time_limit":
                if end["time"] > sim.max_time + 1e-9:
                    raise self._error(where, "time", f"can never be met: the scenario's max_time "
                                                     f"({sim.max_time:g} s) ends the run first", end["time"])
            elif kind == "score":
                if end["threshold"] <= 0:
                    raise self._error(where, "threshold", "met before the match starts: scores start at 0",
                                      end["threshold"])
                sources = [t for t in self.cfg["triggers"] + self.cfg["timers"] if t["score"] > 0]
                if not sources:
                    raise self._error(where, "threshold", "can never be met: no trigger or timer awards "
                                                          "positive points", end["threshold"])

    def _robot_subjects(self, rule: dict[str, Any]) -> list[_Subject]:
        return [s for s in self.subjects if s.kind == "robot" and self._robot_matches(rule, s)]

    @staticmethod
    def _robot_matches(rule: dict[str, Any], s: _Subject) -> bool:
        return ((rule.get("robot") is None or rule["robot"] == s.name)
                and (rule.get("team") is None or rule["team"] == s.tag))

    # per-step -------------------------------------------------------------------------------
    def _zones_of(self, s: _Subject) -> set[str]:
        x, y = s.body.position
        return {name for name, region in self.regions.items() if region.contains(x, y)}

    def _on_contact(self, sim: "Simulation", robot: "Robot", kind: str, name: str) -> None:
        if not self.over:
            self._contacts.append((robot.name, kind, name))

    def after_step(self, sim: "Simulation") -> None:
        """Advance the rules by one physics step (called by the simulation)."""
        if self.over:
            return
        if self._contacts:
            self._apply_contacts(sim)
        for s in self.subjects:
            if s.out:
                continue
            if s.kind == "robot" and self.arena is not None:
                x, y = s.body.position
                if not self.arena.contains(x, y):
                    self._eliminate(sim, s, "left the arena", self.penalties["leave_arena"])
                    continue
            if self.regions:
                self._update_zones(sim, s)
        if self._timer_next:
            self._run_timers(sim)
        self._check_end(sim)
        if self._dirty:
            sim.ranking = self.ranking()
            self._dirty = False

    def _apply_contacts(self, sim: "Simulation") -> None:
        penalty, kinds = self.penalties["collision"], self.penalties["collision_with"]
        contacts, self._contacts = self._contacts, []
        for robot, kind, name in contacts:
            if kind == "movable" and name in self._by_object:
                self._by_object[name].last_touch = robot
            if penalty and kind in kinds:
                self._score(sim, self.competitor_of[robot], -penalty, "collision", robot=robot)

    def _update_zones(self, sim: "Simulation", s: _Subject) -> None:
        now = self._zones_of(s)
        before = s.inside
        if now == before and not s.stays:
            return
        if s.kind == "object" and now != before:
            for zone in sorted(now - before):
                sim.emit("object_enter", object=s.name, tag=s.tag, zone=zone)
            for zone in sorted(before - now):
                sim.emit("object_exit", object=s.name, tag=s.tag, zone=zone)
        for i, trig in s.triggers:
            if trig["on_enter"] is not None:
                if trig["on_enter"] in now and trig["on_enter"] not in before:
                    self._fire(sim, i, trig, s, "enter", trig["on_enter"])
            elif trig["on_exit"] is not None:
                if trig["on_exit"] in before and trig["on_exit"] not in now:
                    self._fire(sim, i, trig, s, "exit", trig["on_exit"])
            elif trig["on_stay"] in now:
                n = s.stay_steps.get(i, 0) + 1
                s.stay_steps[i] = n
                if n % max(1, int(round(trig["every"] / self.dt))) == 0:
                    self._fire(sim, i, trig, s, "stay", trig["on_stay"])
            else:
                s.stay_steps.pop(i, None)
        s.inside = now

    def _applies(self, trig: dict[str, Any], s: _Subject) -> bool:
        if trig["tag"] is not None:
            return s.kind == "object" and s.tag == trig["tag"]
        return s.kind == "robot" and self._robot_matches(trig, s)

    def _fire(self, sim: "Simulation", i: int, trig: dict[str, Any], s: _Subject, on: str, zone: str) -> None:
        if trig["once"]:
            if (i, s.name) in self._fired_once:
                return
            self._fired_once.add((i, s.name))
        name = trig["name"] or f"trigger{i}"
        who = {"robot": s.name} if s.kind == "robot" else {"object": s.name}
        sim.emit("trigger", name=name, on=on, zone=zone, **who)
        if trig["score"]:
            to = self._recipient(trig["to"], s)
            if to is not None:
                self._score(sim, to, trig["score"], name, **who)
        if trig["eliminate"] and s.kind == "robot":
            self._eliminate(sim, s, f"eliminated by {name}", 0.0)

    def _recipient(self, to: str | None, s: _Subject) -> str | None:
        if to is None:
            to = "self" if s.kind == "robot" else "last_touch"
        if to == "self":
            return self.competitor_of[s.name]
        if to == "last_touch":
            return self.competitor_of[s.last_touch] if s.last_touch else None
        return self.competitor_of.get(to, to)

    def _score(self, sim: "Simulation", to: str, points: float, reason: str, **data: Any) -> None:
        targets = self.competitors if to == "all" else [self.competitor_of.get(to, to)]
        for c in targets:
            self.scores[c] += points
            # "change", not "points": arena.draw draws any event with "points" as a polyline
            sim.emit("score", to=c, change=points, total=self.scores[c], reason=reason, **data)
        self._dirty = True

    def _eliminate(self, sim: "Simulation", s: _Subject, reason: str, penalty: float) -> None:
        s.out = True
        self.out[s.name] = sim.t
        sim.emit("out", robot=s.name, reason=reason)
        if penalty:
            self._score(sim, self.competitor_of[s.name], -penalty, reason, robot=s.name)
        if s.robot is not None and s.robot.running:
            sim.finish(s.robot, "done", reason)
        self._dirty = True

    def _run_timers(self, sim: "Simulation") -> None:
        for i, timer in enumerate(self.cfg["timers"]):
            due = self._timer_next[i]
            if due is None or sim.t < due - 1e-9:
                continue
            name = timer["name"] or f"timer{i}"
            sim.emit("timer", name=name)
            if timer["score"]:
                self._score(sim, timer["to"], timer["score"], name)
            self._timer_next[i] = None if timer["every"] is None else due + timer["every"]

    # end conditions ---------------------------------------------------------------------------
    def _check_end(self, sim: "Simulation") -> None:
        for end in self.cfg["end"]:
            kind = end["type"]
            if kind == "reach_zone":
                for s in self._robot_subjects(end):
                    if not s.out and end["zone"] in s.inside:
                        if s.robot is not None and s.robot.status in ("running", "reached_goal"):
                            if s.robot.running:
                                s.robot.time_to_goal = sim.t
                                sim.finish(s.robot, "reached_goal", f"reached zone {end['zone']!r}")
                        return self._end(sim, f"{s.name} reached {end['zone']}", self.competitor_of[s.name])
            elif kind == "all_in_zone":
                objs = [s for s in self.subjects if s.kind == "object" and s.tag == end["tag"]]
                if all(end["zone"] in s.inside for s in objs):
                    return self._end(sim, f"every {end['tag']} is in {end['zone']}", self._leader())
            elif kind == "leaves_arena":
                gone = [s for s in self._robot_subjects(end) if s.out]
                if gone:
                    return self._end(sim, f"{gone[0].name} left the arena", self._leader(standing=True))
            elif kind == "last_standing":
                standing = self._standing()
                if len(standing) <= 1:
                    return self._end(sim, "last standing", standing[0] if standing else None)
            elif kind == "time_limit":
                if sim.t >= end["time"] - 1e-9:
                    self.truncated = True
                    return self._end(sim, "time limit", self._leader(), status="timeout")
            elif kind == "score":
                who = [end["who"]] if end["who"] else self.competitors
                hit = [c for c in who if self.scores[c] >= end["threshold"] - 1e-12]
                if hit:
                    return self._end(sim, f"{hit[0]} reached {end['threshold']:g} points", hit[0])

    def _standing(self) -> list[str]:
        alive = {self.competitor_of[s.name] for s in self.subjects if s.kind == "robot" and not s.out}
        return [c for c in self.competitors if c in alive]

    def _leader(self, standing: bool = False) -> str | None:
        """The unique best competitor by score (among those still in, if asked), else None."""
        pool = self._standing() if standing else self.competitors
        if len(pool) == 1:
            return pool[0]
        if not pool:
            return None
        best = max(self.scores[c] for c in pool)
        top = [c for c in pool if self.scores[c] == best]
        return top[0] if len(top) == 1 else None

    def _end(self, sim: "Simulation", reason: str, winner: str | None, status: str = "done") -> None:
        self.over = True
        self.reason = reason
        self.winner = winner
        sim.stop()
        for robot in self.robots:
            if robot.running:
                sim.finish(robot, status, f"match over: {reason}")
        sim.ranking = self.ranking()
        self._dirty = False
        sim.emit("match_end", reason=reason, winner=winner, ranking=list(sim.ranking),
                 scores=dict(self.scores))

    def ranking(self) -> list[str]:
        """Competitors best first: the winner, then those still in, by score, later-out first."""
        standing = set(self._standing())

        def key(item: tuple[int, str]):
            i, c = item
            outs = [t for name, t in self.out.items() if self.competitor_of[name] == c]
            return (c != self.winner or self.winner is None, c not in standing, -self.scores.get(c, 0.0),
                    -max(outs, default=math.inf), i)
        return [c for _, c in sorted(enumerate(self.competitors), key=key)]


# tournaments ------------------------------------------------------------------------------------

def _sides(cfg: dict[str, Any]) -> dict[str, list[int]]:
    """Competitor name -> indices of its robots, in file order (as the game scores them)."""
    game = cfg.get("game") or {}
    by_team = game.get("scoring") == "teams" or (game.get("scoring", "auto") == "auto"
                                                  and any(r.get("team") for r in cfg["robots"]))
    out: dict[str, list[int]] = {}
    for i, r in enumerate(cfg["robots"]):
        out.setdefault((r.get("team") or r["name"]) if by_team else r["name"], []).append(i)
    return out


def scenario_controllers(scenario: str | Path) -> dict[str, Any]:
    """The distinct controllers of a scenario's robots, named by class (``{name: spec}``)."""
    cfg = load_scenario(scenario)
    out: dict[str, Any] = {}
    for r in cfg["robots"]:
        spec = r.get("controller")
        if spec is None:
            continue
        spec = {"class": spec, "params": {}} if isinstance(spec, str) else {k: v for k, v in spec.items() if v is not None}
        if spec in out.values():
            continue
        name = spec["class"].rpartition(":")[2]
        n, base = 2, name
        while name in out:
            name, n = f"{base}{n}", n + 1
        out[name] = spec
    return out


def tournament_sides(cfg: dict[str, Any], file: str | None = None) -> list[list[int]]:
    """The robot indices of a tournament's two sides: its first two competitors.

    Raises:
        ConfigError: the scenario has fewer than two competitors (robots, or teams).
    """
    sides = _sides(cfg)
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


def match_outcome(sim: "Simulation", result: Any, names: Sequence[str]) -> dict[str, Any]:
    """A finished match as a tournament row: ``a``, ``b`` (``names``, on the first and second
    side), ``a_side``, ``b_side``, ``winner`` (a name or ``"draw"``), ``reason``, ``score_a``,
    ``score_b``, ``sim_time``."""
    sides = list(_sides(sim.cfg))
    game = sim.sections.get("game")
    winner_side = game.winner if game is not None else None
    winner = names[sides.index(winner_side)] if winner_side in sides[:2] else "draw"
    return {
        "a": names[0], "b": names[1], "a_side": sides[0], "b_side": sides[1],
        "winner": winner, "reason": game.reason if game is not None else "",
        "score_a": result.scores.get(sides[0], 0.0), "score_b": result.scores.get(sides[1], 0.0),
        "sim_time": result.sim_time,
    }


def _play(job: tuple) -> dict[str, Any]:
    scenario, seed, names, specs, side_robots, overrides = job
    extra = dict(overrides or {})
    for spec, robots in zip(specs, side_robots):
        for i in robots:
            extra[f"robots[{i}].controller"] = spec
    sim = load(scenario, seed=seed, overrides=extra)
    return {"seed": seed, **match_outcome(sim, sim.run(), names)}


def tournament(scenario: str | Path, controllers: dict[str, Any] | None, seeds: Sequence[int], *,
               swap: bool = True, overrides: dict[str, Any] | None = None,
               processes: int = 1) -> list[dict[str, Any]]:
    """Play every pair of controllers on a two-sided scenario, over seeds and both sides.

    Args:
        scenario: a scenario file with a game and at least two competitors (robots, or
            teams when robots have ``team``); the first two are the sides.
        controllers: ``{name: spec}`` with spec ``"module:Class"`` or ``{class, params}``;
            None takes the distinct controllers of the scenario's robots.
        seeds: one match per seed (and per side order when ``swap``).
        swap: also play each pair with the sides exchanged.
        overrides: ``--set``-style overrides applied to every match.
        processes: worker processes (1: in this process).

    Returns:
        One row per match: ``a``, ``b`` (controller names; ``a`` plays ``a_side``),
        ``seed``, ``a_side``, ``b_side``, ``winner`` (a controller name or ``"draw"``),
        ``reason``, ``score_a``, ``score_b``, ``sim_time``.
    """
    side_robots = tournament_sides(load_scenario(scenario, overrides), str(scenario))
    controllers = controllers if controllers is not None else scenario_controllers(scenario)
    if len(controllers) < 2:
        raise ConfigError(f"a tournament needs at least two controllers, got {len(controllers)}",
                          file=str(scenario))
    jobs = [(str(scenario), seed, (x, y), (controllers[x], controllers[y]), side_robots, overrides)
            for seed, x, y in tournament_matches(list(controllers), seeds, swap)]
    if processes > 1:
        with ProcessPoolExecutor(processes) as pool:
            return list(pool.map(_play, jobs))
    return [_play(job) for job in jobs]


def tournament_table(rows: Sequence[dict[str, Any]]) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """Per controller: matches, wins, draws, losses, win rate and mean score; best first.

    >>> rows = [{"a": "x", "b": "y", "winner": "x", "score_a": 2.0, "score_b": 0.0},
    ...         {"a": "y", "b": "x", "winner": "draw", "score_a": 1.0, "score_b": 1.0}]
    >>> header, table = tournament_table(rows)
    >>> table[0][:5]
    ('x', '2', '1', '1', '0')
    """
    stats: dict[str, list[float]] = {}
    for row in rows:
        for me, score in ((row["a"], row["score_a"]), (row["b"], row["score_b"])):
            s = stats.setdefault(me, [0, 0, 0, 0, 0.0])
            s[0] += 1
            s[4] += score
            if row["winner"] == me:
                s[1] += 1
            elif row["winner"] == "draw":
                s[2] += 1
            else:
                s[3] += 1
    order = sorted(stats, key=lambda n: (-(stats[n][1] + 0.5 * stats[n][2]) / stats[n][0], n))
    header = ("controller", "matches", "wins", "draws", "losses", "win_rate", "mean_score")
    table = [(n, str(int(s[0])), str(int(s[1])), str(int(s[2])), str(int(s[3])),
              f"{s[1] / s[0]:.2f}", f"{s[4] / s[0]:.2f}") for n, s in ((n, stats[n]) for n in order)]
    return header, table
