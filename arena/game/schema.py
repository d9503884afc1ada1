"""The ``game:`` section of a scenario and its typed spec: arena zone, scoring, triggers,
timers, end conditions and penalties (every key is documented in the README's game section).

The schema builds a :class:`GameSpec` as it validates; each trigger, timer and end condition
knows where it was read (``source``), so a rule that names something the scenario lacks is
reported where it stands.

>>> from arena.config.schema import Ctx
>>> spec = GAME_SCHEMA.check({"triggers": [{"on_enter": "pad", "score": 1}],
...                           "end": [{"type": "time_limit", "time": 30}]}, Ctx(path="game"))
>>> t = spec.triggers[0]
>>> (t.zone, t.on, t.score, t.source.key), spec.end[0].time
(('pad', 'enter', 1.0, 'game.triggers[0]'), 30.0)
>>> spec.to_dict()
{'triggers': [{'on_enter': 'pad', 'score': 1.0}], 'end': [{'type': 'time_limit', 'time': 30.0}]}
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..config.schema import Bool, Ctx, Field, ListOf, Mapping, Number, Str, Typed
from ..config.specs import Build, Source, dump, spec_dict

__all__ = ["GAME_SCHEMA", "END_SCHEMAS", "TRIGGER_SCHEMA", "TIMER_SCHEMA", "PENALTY_SCHEMA",
           "COLLISION_KINDS", "ZONE_KEYS", "GameSpec", "TriggerSpec", "TimerSpec", "EndSpec", "PenaltySpec"]

#: what a trigger's zone is named by: exactly one of these keys
ZONE_KEYS = ("on_enter", "on_exit", "on_stay")

COLLISION_KINDS = ("wall", "obstacle", "map", "robot", "movable")


def _check_trigger(out: dict, ctx: Ctx) -> None:
    kinds = [k for k in ZONE_KEYS if out[k] is not None]
    if len(kinds) != 1:
        raise ctx.error("a trigger needs exactly one of on_enter, on_exit, on_stay (the zone name)"
                        + (f"; found {', '.join(kinds)}" if kinds else ""))
    if out["tag"] is not None and (out["robot"] is not None or out["team"] is not None):
        raise ctx.error("a trigger is for a robot (robot/team) or for tagged objects (tag), not both")


def _check_timer(out: dict, ctx: Ctx) -> None:
    if (out["at"] is None) == (out["every"] is None):
        raise ctx.error("a timer needs exactly one of 'at' or 'every' [s]")
    if out["score"] != 0 and out["to"] is None:
        raise ctx.error("a timer that scores needs 'to' (a robot, a team or 'all')")


TRIGGER_SCHEMA = Mapping({
    "name": Field(Str(), None, "reported in events; default trigger<i>"),
    "on_enter": Field(Str(), None, "zone: fires once each time the subject's centre enters it"),
    "on_exit": Field(Str(), None, "zone: fires once each time the subject's centre leaves it"),
    "on_stay": Field(Str(), None, "zone: fires every `every` seconds the subject stays inside"),
    "robot": Field(Str(), None, "only this robot (default: any robot, unless `tag` is given)"),
    "team": Field(Str(), None, "only robots of this team"),
    "tag": Field(Str(), None, "movable objects with this tag instead of robots"),
    "every": Field(Number(ge="1 ms", le="1000 h"), 1.0, "[s] period of on_stay"),
    "score": Field(Number(ge=-1e12, le=1e12), 0.0, "points added (negative: taken) when the trigger fires"),
    "to": Field(Str(), None, "who scores: 'self' (robots' default), 'last_touch' (objects' "
                             "default: the robot that last touched it), a robot or a team"),
    "once": Field(Bool(), False, "fire at most once per robot or object over the match"),
    "eliminate": Field(Bool(), False, "the robot that fires it is out of the match"),
}, name="trigger", check_extra=_check_trigger)

TIMER_SCHEMA = Mapping({
    "name": Field(Str(), None),
    "at": Field(Number(ge=0, le="1000 h"), None, "[s] fire once at this time"),
    "every": Field(Number(ge="1 ms", le="1000 h"), None, "[s] fire periodically"),
    "score": Field(Number(ge=-1e12, le=1e12), 0.0),
    "to": Field(Str(), None, "a robot, a team, or 'all'"),
}, name="timer", check_extra=_check_timer)

_subject = {"robot": Field(Str(), None, "default: any robot"), "team": Field(Str(), None)}

END_SCHEMAS: dict[str, Mapping] = {
    "reach_zone": Mapping({"zone": Field(Str()), **_subject}),
    "all_in_zone": Mapping({"tag": Field(Str()), "zone": Field(Str())}),
    "leaves_arena": Mapping(dict(_subject)),
    "last_standing": Mapping({}),
    "time_limit": Mapping({"time": Field(Number(gt=0, le="1000 h"), doc="[s]")}),
    "score": Mapping({"threshold": Field(Number(ge=-1e12, le=1e12)), "who": Field(Str(), None, "default: any competitor")}),
}

PENALTY_SCHEMA = Mapping({
    "collision": Field(Number(ge=0, le=1e12), 0.0, "points taken per contact begin"),
    "collision_with": Field(ListOf(Str(COLLISION_KINDS)), ["wall", "obstacle", "map"],
                            "what a penalised contact is with"),
    "leave_arena": Field(Number(ge=0, le=1e12), 0.0, "points taken when a robot leaves the arena"),
}, name="penalties")

@dataclass(frozen=True)
class TriggerSpec:
    """A rule firing when a robot (or a tagged object) enters, leaves or stays in a zone."""

    on_enter: str | None = None
    on_exit: str | None = None
    on_stay: str | None = None
    name: str | None = None
    robot: str | None = None
    team: str | None = None
    tag: str | None = None
    every: float = 1.0
    score: float = 0.0
    to: str | None = None
    once: bool = False
    eliminate: bool = False
    source: Source = field(default_factory=Source, compare=False)

    @property
    def zone(self) -> str:
        """The zone it watches (its ``on_enter``, ``on_exit`` or ``on_stay``)."""
        return next(z for z in (self.on_enter, self.on_exit, self.on_stay) if z is not None)

    @property
    def on(self) -> str:
        """``"enter"``, ``"exit"`` or ``"stay"``."""
        return "enter" if self.on_enter is not None else "exit" if self.on_exit is not None else "stay"

    def to_dict(self) -> dict[str, Any]:
        return spec_dict(self, TRIGGER_SCHEMA)


@dataclass(frozen=True)
class TimerSpec:
    """A rule firing at a time, or every so often."""

    name: str | None = None
    at: float | None = None
    every: float | None = None
    score: float = 0.0
    to: str | None = None
    source: Source = field(default_factory=Source, compare=False)

    def to_dict(self) -> dict[str, Any]:
        return spec_dict(self, TIMER_SCHEMA)


@dataclass(frozen=True)
class EndSpec:
    """An end condition: its ``type`` and the keys that type has (the others stay None)."""

    type: str
    zone: str | None = None
    robot: str | None = None
    team: str | None = None
    tag: str | None = None
    time: float | None = None
    threshold: float | None = None
    who: str | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "EndSpec":
        return cls(source=source, **checked)

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.type, **spec_dict(self, END_SCHEMAS[self.type], skip=("type",))}


@dataclass(frozen=True)
class PenaltySpec:
    """Points taken for contacts (with what) and for leaving the arena."""

    collision: float = 0.0
    collision_with: tuple[str, ...] = ("wall", "obstacle", "map")
    leave_arena: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dump(PENALTY_SCHEMA, {"collision": self.collision, "collision_with": list(self.collision_with),
                                     "leave_arena": self.leave_arena})


@dataclass(frozen=True)
class GameSpec:
    """The rules of a match."""

    arena: str | None = None
    scoring: str = "auto"
    triggers: tuple[TriggerSpec, ...] = ()
    timers: tuple[TimerSpec, ...] = ()
    end: tuple[EndSpec, ...] = ()
    penalties: PenaltySpec = field(default_factory=PenaltySpec)
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "GameSpec":
        return cls(arena=checked["arena"], scoring=checked["scoring"], triggers=tuple(checked["triggers"]),
                   timers=tuple(checked["timers"]), end=tuple(checked["end"]), penalties=checked["penalties"],
                   source=source)

    def to_dict(self) -> dict[str, Any]:
        out = spec_dict(self, _GAME, skip=("penalties",))
        penalties = self.penalties.to_dict()
        if penalties:
            out["penalties"] = penalties
        return out


def _build(cls: type) -> Any:
    return lambda checked, source: cls(source=source, **checked)


TRIGGER_SPEC = Build(TRIGGER_SCHEMA, _build(TriggerSpec))
TIMER_SPEC = Build(TIMER_SCHEMA, _build(TimerSpec))
PENALTY_SPEC = Build(PENALTY_SCHEMA, lambda c, s: PenaltySpec(c["collision"], tuple(c["collision_with"]),
                                                               c["leave_arena"]))

_GAME = Mapping({
    "arena": Field(Str(), None, "zone bounding play: a robot whose centre leaves it is out "
                                "(default: the world rectangle)"),
    "scoring": Field(Str(("auto", "teams", "robots")), "auto",
                     "auto: by team when any robot has a `team`, else by robot"),
    "triggers": Field(ListOf(TRIGGER_SPEC, max_len=1_000), []),
    "timers": Field(ListOf(TIMER_SPEC, max_len=1_000), []),
    "end": Field(ListOf(Build(Typed(lambda: END_SCHEMAS, "end condition"), EndSpec.build)), []),
    "penalties": Field(PENALTY_SPEC, PenaltySpec()),
}, name="game")

#: the ``game:`` section: a :class:`GameSpec`
GAME_SCHEMA = Build(_GAME, GameSpec.build)
