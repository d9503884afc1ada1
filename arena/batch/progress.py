"""Progress of a batch: a rich bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time

from .cell import FAILED_STATUSES

__all__: list[str] = []


class _Progress:
    """A rich progress bar on a terminal; plain lines otherwise."""

    def __init__(self, total: int, done: int, quiet: bool = False) -> None:
        self.total, self.done, self.failed = total, done, 0
        self.start = time.monotonic()
        self.started_at = done
        self.quiet = quiet
        self.bar = None
        if not quiet and sys.stdout.isatty():
            try:
                from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                           TimeElapsedColumn, TimeRemainingColumn)
            except ImportError:
                pass
            else:
                self.bar = Progress(TextColumn("[bold]batch"), BarColumn(), MofNCompleteColumn(),
                                    TextColumn("failures [red]{task.fields[failed]}"), TimeElapsedColumn(),
                                    TextColumn("left"), TimeRemainingColumn())
                self.bar.start()
                self.task = self.bar.add_task("batch", total=total, completed=done, failed=0)

    def log(self, text: str) -> None:
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.console.print(text, markup=False, highlight=False)
        else:
            print(text, flush=True)

    def update(self, row: dict) -> None:
        self.done += 1
        if row["status"] in FAILED_STATUSES:
            self.failed += 1
        if self.bar is not None:
            self.bar.update(self.task, advance=1, failed=self.failed)
            if row["status"] in FAILED_STATUSES:
                from rich.markup import escape
                self.bar.console.print(f"[red]{row['status']}[/red] {escape(row['id'])}: "
                                       f"{escape(str(row.get('error')))}")
            return
        if self.quiet:
            return
        elapsed = time.monotonic() - self.start
        n = self.done - self.started_at
        left = elapsed / n * (self.total - self.done) if n else 0.0
        width = len(str(self.total))
        extra = f" - {row.get('error')}" if row["status"] in FAILED_STATUSES else ""
        print(f"[{self.done:>{width}}/{self.total}] {row['scenario']} {row['controller']} seed {row['seed']}: "
              f"{row['status']}{extra}  (failures {self.failed}, left {_hms(left)})", flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def _hms(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
