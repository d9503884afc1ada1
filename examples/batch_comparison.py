"""A batch comparison: Bug 1 against Bug 2 on shipped worlds, over seeds, in parallel.

The same as ``arena compare nav/easy nav/comb_2 --controllers bug1,bug2 --seeds 1-2``: an
experiment is the grid scenarios x controllers x seeds; every cell runs in its own worker
process and appends a row to ``OUT/results.jsonl``; the report (``OUT/report.md``, a summary
table and plots) is written from those rows. ``worlds/experiments/bug_comparison.yaml`` is
the book's full comparison as an experiment file (``arena batch bug_comparison``).

Run it: ``python examples/batch_comparison.py [OUT]``
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from arena.batch import experiment_from_parts, run_batch
from arena.report import print_table, write_report


def main(out: str | None = None, workers: int = 2) -> list[dict]:
    out = out or str(Path(tempfile.mkdtemp(prefix="arena-compare-")))
    experiment = experiment_from_parts(["nav/easy", "nav/comb_2"], ["bug1", "bug2"], seeds="1-2", max_time=300)
    outcome = run_batch(experiment, out, workers=workers, quiet=True)
    rows = outcome.rows
    print_table(("scenario", "controller", "seed", "status", "path [m]", "time [s]"),
                [(r["scenario"], r["controller"], str(r["seed"]), r["status"],
                  f"{r['metrics'].get('path_length') or 0:.1f}", f"{r['metrics'].get('time_to_goal') or 0:.1f}")
                 for r in rows])
    write_report(out, plots=False, quiet=True)
    print(f"\n{len(rows)} runs; results and report in {out}")
    return rows


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
