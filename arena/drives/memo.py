"""The drives' one cache: the last result of a pure computation, for the key it was asked for.

A drive's state often holds still for many steps (brakes locked, steering settled, a
controller holding its command), and then so do its kinematics: a :class:`Memo` of the
last key and result skips the computation while the key is unchanged. Keys are compared
bit for bit (:func:`same_state`), so a cached result is always the one the computation
would give.

>>> memo = Memo()
>>> memo((1.0,), str.upper, "twist"), memo((1.0,), str.upper, "other"), memo((2.0,), str.upper, "new")
('TWIST', 'TWIST', 'NEW')
"""

from __future__ import annotations

import math
from typing import Any, Callable

__all__ = ["Memo", "same_state"]


def same_state(a: tuple, b: tuple | None) -> bool:
    """Whether two state tuples are equal bit for bit (the check of a memo key).

    ``==`` calls 0.0 and -0.0 equal, and results can tell them apart (``atan2``, the sign of a
    recorded zero), so zeros also compare their signs. Keep bools and strings in a nested
    tuple: ``False == 0.0`` would send the check down its slower path.

    >>> same_state((1.0, 0.0, ("locked",)), (1.0, 0.0, ("locked",))), same_state((0.0,), (-0.0,))
    (True, False)
    """
    if b is None or a != b:
        return False
    if 0.0 not in a:
        return True
    for x, y in zip(a, b):
        if x is not y and x == 0.0 and math.copysign(1.0, x) != math.copysign(1.0, y):
            return False
    return True


class Memo:
    """The result of a computation for the last key it was asked for."""

    __slots__ = ("key", "value")

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.value: Any = None

    def __call__(self, key: tuple, compute: Callable[..., Any], *args: Any) -> Any:
        """The stored value if ``key`` is the stored key, else ``compute(*args)`` (stored for
        ``key``). The key must hold everything the result depends on."""
        if same_state(key, self.key):
            return self.value
        self.value = compute(*args)
        self.key = key
        return self.value

    def clear(self) -> None:
        self.key = self.value = None
