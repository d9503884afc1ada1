"""Options that several ``arena`` commands share: one spelling, one parser, one help text each.

>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_seeds(p)
>>> p.parse_args(["--seeds", "1-3", "7,9", "11"]).seeds
[1, 2, 3, 7, 9, 11]
"""

from __future__ import annotations

import argparse
import math
from typing import Any, Callable, Sequence

from ..batch.schema import experiment_schema
from ..config.schema import Ctx
from ..errors import ConfigError

__all__ = ["add_seed", "add_seeds", "add_workers", "add_set", "add_max_time", "add_scenario", "parse_seeds",
           "seconds", "SEEDS_HELP"]

SEEDS_HELP = "seeds: a range 1-10, a list 1,3,5, or several values 1 2 3 (mixed freely)"


def parse_seeds(values: Sequence[str] | str, option: str = "--seeds") -> list[int]:
    """Seeds as written on the command line (``["1-3", "7,9"]``), parsed as an experiment's
    ``seeds:`` (ranges inclusive, no duplicates); a bad one names ``option``.

    >>> parse_seeds(["0-2", "5"])
    [0, 1, 2, 5]
    """
    text = values if isinstance(values, str) else ",".join(v.strip(", ") for v in values)
    spec = experiment_schema().fields["seeds"].spec
    return spec.check(text, Ctx(path=option))


class _SeedsAction(argparse.Action):
    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        try:
            setattr(namespace, self.dest, parse_seeds(values, option_string or self.dest))
        except ConfigError as exc:
            raise argparse.ArgumentError(self, exc.message + (f", found {exc.found}" if exc.found else "")) from None


def add_seeds(p: argparse.ArgumentParser, default: list[int] | None = None, help: str | None = None) -> None:
    """``--seeds 1-10`` / ``--seeds 1,3,5`` / ``--seeds 1 2 3`` (all mixed as well)."""
    p.add_argument("--seeds", nargs="+", action=_SeedsAction, default=default, metavar="SEEDS",
                   help=help or SEEDS_HELP + (f" (default: {','.join(map(str, default))})" if default else ""))


def add_seed(p: argparse.ArgumentParser | argparse._ArgumentGroup, help: str = "override the scenario's seed") -> None:
    """``--seed N``: one run's seed."""
    p.add_argument("--seed", type=_seed, default=None, metavar="N", help=help)


def _integer(minimum: int, what: str) -> Callable[[str], int]:
    """An argparse type: an integer >= ``minimum``, else the error ``expected {what} >= minimum``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {what} >= {minimum}, got {text!r}") from None
        return value
    return parse


_seed = _integer(0, "an integer seed")
_workers = _integer(1, "a number of worker processes")


def add_workers(p: argparse.ArgumentParser) -> None:
    """``--workers N`` (``--processes`` is its old spelling, kept hidden)."""
    p.add_argument("--workers", type=_workers, default=None, metavar="N",
                   help="worker processes (default: one per core)")
    p.add_argument("--processes", type=_workers, dest="workers", help=argparse.SUPPRESS)


def add_set(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """``--set KEY=VALUE`` (repeatable): override a scenario key."""
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario key, e.g. robots[0].pose=[1,2,0] (repeatable)")


def add_max_time(p: argparse.ArgumentParser, what: str = "run") -> None:
    """``--max-time SECONDS``: simulated time."""
    p.add_argument("--max-time", type=seconds, default=None, metavar="SECONDS",
                   help=f"simulated seconds per {what} (default: the scenario's max_time)")


def seconds(text: str) -> float:
    """An argparse type: a finite number of seconds > 0 (``--max-time``, ``--wall-limit``).

    >>> seconds("2.5")
    2.5
    """
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0 < value < math.inf:
        raise argparse.ArgumentTypeError(f"expected a number of seconds > 0, got {text!r}")
    return value


def add_scenario(p: argparse.ArgumentParser, help: str = "") -> None:
    """The positional ``SCENARIO``: a file or a shipped scenario's short name."""
    p.add_argument("scenario", metavar="SCENARIO",
                   help=help or "scenario: a YAML file, or a shipped one by name (demo, nav/open_01; "
                                "`arena list worlds`)")
