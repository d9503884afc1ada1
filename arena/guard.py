"""Guarding a run against its controllers: a wall-clock limit on a call, and the text of
whatever a controller raised.

A controller is user code: it may raise anything (``SystemExit`` too, or an exception whose
``__str__`` itself raises), sleep or loop forever. The simulation calls it inside
:func:`time_limit` when a wall-clock limit is set (``arena run --wall-limit``), and turns what
it raised into that robot's ``error`` with :func:`fault_text`, so the other robots go on and
the result is written.

>>> class Broken(Exception):
...     def __str__(self):
...         raise RuntimeError("no")
>>> fault_text(Broken())[0]
'Broken (its message cannot be shown)'
>>> import time
>>> try:
...     with time_limit(0.05):
...         time.sleep(5)
... except WallClockExceeded as exc:
...     print(exc)
over the wall-clock limit of 0.05 s
"""

from __future__ import annotations

import signal
import threading
import traceback
from contextlib import contextmanager
from typing import Iterator

__all__ = ["WallClockExceeded", "time_limit", "fault_text"]


class WallClockExceeded(BaseException):
    """Raised into a controller call that ran past its wall-clock limit (a BaseException, so
    a controller's own ``except Exception`` does not swallow it)."""


@contextmanager
def time_limit(seconds: float | None, limit: float | None = None) -> Iterator[None]:
    """Raise :class:`WallClockExceeded` in the code run inside if it takes over ``seconds``
    of wall-clock time (``None``: no limit; ``limit``: the limit to name in the message when
    ``seconds`` is what is left of it). It uses ``SIGALRM``, so it limits only in the main
    thread of a POSIX process; elsewhere it does not limit."""
    if (seconds is None or not hasattr(signal, "setitimer")
            or threading.current_thread() is not threading.main_thread()):
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise WallClockExceeded(f"over the wall-clock limit of {limit if limit is not None else seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, max(float(seconds), 1e-4))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _safe_str(exc: BaseException) -> str:
    try:
        return str(exc)
    except Exception:  # noqa: BLE001 - a user's __str__ may raise anything
        return ""


def fault_text(exc: BaseException) -> tuple[str, str]:
    """``(summary, traceback)`` of an exception: ``"ValueError: bad"`` and the formatted
    traceback, both safe when the exception's ``__str__`` raises."""
    message = _safe_str(exc)
    name = type(exc).__name__
    if isinstance(exc, SystemExit):
        summary = f"SystemExit({exc.code!r})" if _safe_repr(exc.code) else "SystemExit"
    elif message:
        summary = f"{name}: {message}"
    else:
        try:
            str(exc)
            summary = name
        except Exception:  # noqa: BLE001
            summary = f"{name} (its message cannot be shown)"
    try:
        text = "".join(traceback.format_exception(exc)).strip()
    except Exception:  # noqa: BLE001
        text = summary
    return summary, text


def _safe_repr(value: object) -> bool:
    try:
        repr(value)
        return True
    except Exception:  # noqa: BLE001
        return False
