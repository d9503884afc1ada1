"""A match's rules at run time: tracked zones, triggers, timers, eliminations, end conditions.

The :class:`Game` is the ``game:`` section's registered plugin: the simulation builds it for a
scenario with that section, and it follows the run only through the simulation's public hooks
(:meth:`~arena.sim.Simulation.on_contact`, :meth:`~arena.sim.Simulation.on_step`) and methods
(``emit``, ``finish``, ``stop``).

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
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..config.registry import SECTIONS
from ..shapes import Rect
from ..world import Zone
from .checks import Setting, check_game, matches
from .schema import GAME_SCHEMA, GameSpec, TriggerSpec
from .scoring import Scoreboard, competitor_map

if TYPE_CHECKING:  # pragma: no cover
    from ..config.scenario import ScenarioSpec
    from ..robot import Robot
    from ..sim import Simulation

__all__ = ["Game", "setting_of"]


@dataclass
class _Subject:
    """A robot or a tagged object whose zone membership the game tracks."""

    kind: str            # "robot" or "object"
    name: str
    tag: str | None      # a robot's team, an object's tag
    body: Any
    robot: "Robot | None" = None
    inside: set[str] = field(default_factory=set)
    stay_steps: dict[int, int] = field(default_factory=dict)   # trigger index -> steps inside
    last_touch: str | None = None   # objects: the robot that last began a contact with it
    out: bool = False
    triggers: list[tuple[int, dict[str, Any]]] = field(default_factory=list)  # those that apply to it
    stays: bool = False             # some on_stay trigger applies: check every step


def setting_of(scenario: "ScenarioSpec") -> Setting:
    """The :class:`~arena.game.checks.Setting` of a scenario: what its robots, objects and
    zones are at the start."""
    world = scenario.world
    zones = {}
    for z in world.zones:
        zones[z.name] = Zone(z.name, z.tag, z.shape.geometry(), z.shape)
    return Setting(
        file=scenario.source.file,
        robots=[(r.name, r.team, (r.pose.x, r.pose.y)) for r in scenario.robots],
        objects=[(o.name, o.tag, o.shape.centred()[0]) for o in world.movable_obstacles],
        zones=zones, obstacles=world.obstacle_geometry, border=world.border, size=world.size,
        max_time=scenario.max_time)


@SECTIONS.register("game", GAME_SCHEMA)
class Game:
    """The rules of one match, bound to its :class:`~arena.sim.Simulation`.

    Attributes after the match: ``over`` (bool), ``reason`` (text), ``winner`` (competitor
    name, or None for a draw), ``truncated`` (ended by a ``time_limit``), ``out`` (robot
    name -> time it left the arena or was eliminated); ``board`` keeps the scores.

    Its rules were checked against the scenario when it was loaded (:meth:`check`).
    """

    @classmethod
    def check(cls, game: GameSpec, scenario: "ScenarioSpec") -> None:
        """The load-time check of the section (:func:`~arena.game.checks.check_game`).

        Raises:
            ConfigError: a rule names a zone, robot, team or tag the scenario lacks, or an
                end condition can never be met (or is met before the match starts).
        """
        check_game(game, setting_of(scenario))

    def __init__(self, spec: GameSpec, sim: "Simulation") -> None:
        self.spec = spec
        self.dt = sim.dt
        world = sim.world
        self.robots = list(sim.robots)
        self.board = Scoreboard(competitor_map([(r.name, r.team) for r in self.robots], spec.scoring))
        self.competitor_of = self.board.competitor_of
        self.competitors = self.board.competitors
        self.scores = self.board.scores
        self.out = self.board.out
        self.penalties = spec.penalties
        self.over = False
        self.truncated = False
        self.reason = ""
        self._contacts: list[tuple[str, str, str]] = []   # (robot, kind, name) since the last step
        self._dirty = True
        zones = {z.name: z for z in world.zones}
        self.arena: Zone | None = zones[spec.arena] if spec.arena else None
        if self.arena is None and not world.border:   # the world rectangle bounds play
            (w, h), (x0, y0) = world.size, world.origin
            bounds = Rect((x0 + w / 2, y0 + h / 2), (w, h))
            self.arena = Zone("arena", None, bounds.geometry(), bounds)
        tracked = {t.zone for t in spec.triggers}
        tracked |= {e.zone for e in spec.end if e.zone is not None}
        self.regions = {name: zones[name] for name in sorted(tracked)}
        tags_used = {t.tag for t in spec.triggers if t.tag}
        tags_used |= {e.tag for e in spec.end if e.type == "all_in_zone"}
        self.subjects: list[_Subject] = [_Subject("robot", r.name, r.team, r.body, robot=r) for r in self.robots]
        self.subjects += [_Subject("object", m.name, m.tag, m.body) for m in world.movables if m.tag in tags_used]
        self._by_object = {s.name: s for s in self.subjects if s.kind == "object"}
        for s in self.subjects:
            s.inside = self._zones_of(s)
            s.triggers = [(i, t) for i, t in enumerate(spec.triggers) if self._applies(t, s)]
            s.stays = any(t.on_stay is not None for _, t in s.triggers)
        self._fired_once: set[tuple[int, str]] = set()
        self._timer_next = [t.at if t.at is not None else t.every for t in spec.timers]
        sim.scores = self.scores
        sim.ranking = self.board.ranking()
        sim.on_contact(self._on_contact)
        sim.on_step(self.after_step)

    @property
    def winner(self) -> str | None:
        return self.board.winner

    def ranking(self) -> list[str]:
        """Competitors best first (:meth:`~arena.game.scoring.Scoreboard.ranking`)."""
        return self.board.ranking()

    # per step -------------------------------------------------------------------------------
    def _zones_of(self, s: _Subject) -> set[str]:
        x, y = s.body.position
        return {name for name, region in self.regions.items() if region.contains(x, y)}

    def _on_contact(self, sim: "Simulation", robot: "Robot", kind: str, name: str) -> None:
        if not self.over:
            self._contacts.append((robot.name, kind, name))

    def after_step(self, sim: "Simulation") -> None:
        """Advance the rules by one physics step (the simulation's ``on_step`` hook)."""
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
                    self._eliminate(sim, s, "left the arena", self.penalties.leave_arena)
                    continue
            if self.regions:
                self._update_zones(sim, s)
        if self._timer_next:
            self._run_timers(sim)
        self._check_end(sim)
        if self._dirty:
            sim.ranking = self.board.ranking()
            self._dirty = False

    def _apply_contacts(self, sim: "Simulation") -> None:
        penalty, kinds = self.penalties.collision, self.penalties.collision_with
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
            if trig.on_enter is not None:
                if trig.on_enter in now and trig.on_enter not in before:
                    self._fire(sim, i, trig, s, "enter", trig.on_enter)
            elif trig.on_exit is not None:
                if trig.on_exit in before and trig.on_exit not in now:
                    self._fire(sim, i, trig, s, "exit", trig.on_exit)
            elif trig.on_stay in now:
                n = s.stay_steps.get(i, 0) + 1
                s.stay_steps[i] = n
                if n % max(1, int(round(trig.every / self.dt))) == 0:
                    self._fire(sim, i, trig, s, "stay", trig.on_stay)
            else:
                s.stay_steps.pop(i, None)
        s.inside = now

    @staticmethod
    def _applies(trig: TriggerSpec, s: _Subject) -> bool:
        if trig.tag is not None:
            return s.kind == "object" and s.tag == trig.tag
        return s.kind == "robot" and matches(trig, s.name, s.tag)

    def _fire(self, sim: "Simulation", i: int, trig: TriggerSpec, s: _Subject, on: str, zone: str) -> None:
        if trig.once:
            if (i, s.name) in self._fired_once:
                return
            self._fired_once.add((i, s.name))
        name = trig.name or f"trigger{i}"
        who = {"robot": s.name} if s.kind == "robot" else {"object": s.name}
        sim.emit("trigger", name=name, on=on, zone=zone, **who)
        if trig.score:
            to = self._recipient(trig.to, s)
            if to is not None:
                self._score(sim, to, trig.score, name, **who)
        if trig.eliminate and s.kind == "robot":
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
        for c in self.board.recipients(to):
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
        for i, timer in enumerate(self.spec.timers):
            due = self._timer_next[i]
            if due is None or sim.t < due - 1e-9:
                continue
            name = timer.name or f"timer{i}"
            sim.emit("timer", name=name)
            if timer.score:
                self._score(sim, timer.to, timer.score, name)
            self._timer_next[i] = None if timer.every is None else due + timer.every

    # end conditions ---------------------------------------------------------------------------
    def _robot_subjects(self, rule: dict[str, Any]) -> list[_Subject]:
        return [s for s in self.subjects if s.kind == "robot" and matches(rule, s.name, s.tag)]

    def _check_end(self, sim: "Simulation") -> None:
        board = self.board
        for end in self.spec.end:
            kind = end.type
            if kind == "reach_zone":
                for s in self._robot_subjects(end):
                    if not s.out and end.zone in s.inside:
                        if s.robot is not None and s.robot.status in ("running", "reached_goal"):
                            if s.robot.running:
                                s.robot.time_to_goal = sim.t
                                sim.finish(s.robot, "reached_goal", f"reached zone {end.zone!r}")
                        return self._end(sim, f"{s.name} reached {end.zone}", self.competitor_of[s.name])
            elif kind == "all_in_zone":
                objs = [s for s in self.subjects if s.kind == "object" and s.tag == end.tag]
                if all(end.zone in s.inside for s in objs):
                    return self._end(sim, f"every {end.tag} is in {end.zone}", board.leader())
            elif kind == "leaves_arena":
                gone = [s for s in self._robot_subjects(end) if s.out]
                if gone:
                    return self._end(sim, f"{gone[0].name} left the arena", board.leader(standing=True))
            elif kind == "last_standing":
                standing = board.standing()
                if len(standing) <= 1:
                    return self._end(sim, "last standing", standing[0] if standing else None)
            elif kind == "time_limit":
                if sim.t >= end.time - 1e-9:
                    self.truncated = True
                    return self._end(sim, "time limit", board.leader(), status="timeout")
            elif kind == "score":
                who = [end.who] if end.who else self.competitors
                hit = [c for c in who if self.scores[c] >= end.threshold - 1e-12]
                if hit:
                    return self._end(sim, f"{hit[0]} reached {end.threshold:g} points", hit[0])

    def _end(self, sim: "Simulation", reason: str, winner: str | None, status: str = "done") -> None:
        self.over = True
        self.reason = reason
        self.board.winner = winner
        sim.stop()
        for robot in self.robots:
            if robot.running:
                sim.finish(robot, status, f"match over: {reason}")
        sim.ranking = self.board.ranking()
        self._dirty = False
        sim.emit("match_end", reason=reason, winner=winner, ranking=list(sim.ranking),
                 scores=dict(self.scores))
