"""Plain text tables for the terminal.

>>> print_table(("robot", "status"), [("r1", "reached_goal"), ("r22", "timeout")])
robot  status
-----  ------------
r1     reached_goal
r22    timeout
"""

from __future__ import annotations

import sys
from typing import Sequence, TextIO

__all__ = ["print_table"]


def print_table(header: Sequence[str], rows: Sequence[Sequence[str]], file: TextIO | None = None) -> None:
    """Print a plain aligned text table."""
    file = file or sys.stdout
    widths = [max(len(str(c)) for c in col) for col in zip(header, *rows)]
    print("  ".join(str(h).ljust(w) for h, w in zip(header, widths)).rstrip(), file=file)
    print("  ".join("-" * w for w in widths), file=file)
    for row in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip(), file=file)
