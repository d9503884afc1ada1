"""The ``game:`` section of a scenario: arena zone, scoring, triggers, timers, end conditions
and penalties (every key is documented in the README's game section).

Each trigger, timer and end condition remembers its key path and line (``_where``), so a rule
that names something the scenario lacks is reported where it stands.
"""

from __future__ import annotations

from ..config.schema import Bool, Ctx, Field, ListOf, Mapping, Number, Str, Typed

__all__ = ["GAME_SCHEMA", "END_SCHEMAS", "TRIGGER_SCHEMA", "TIMER_SCHEMA", "PENALTY_SCHEMA",
           "COLLISION_KINDS", "ZONE_KEYS"]

#: what a trigger's zone is named by: exactly one of these keys
ZONE_KEYS = ("on_enter", "on_exit", "on_stay")

COLLISION_KINDS = ("wall", "obstacle", "map", "robot", "movable")


def _keep_line(out: dict, ctx: Ctx) -> None:
    """Remember the item's key path and line so a rule's semantic errors can point at it."""
    out["_where"] = (ctx.path, ctx.line)


def _check_trigger(out: dict, ctx: Ctx) -> None:
    kinds = [k for k in ZONE_KEYS if out[k] is not None]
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
