"""Fuzz arena's loader and simulation with mutated shipped scenarios (``make fuzz``).

Each case (:func:`fuzz.mutate.make_case`: one shipped scenario, one mutation) is written to
its own directory and run in a child process forked from this warm one, under a wall-clock
limit and a memory limit. What must happen is a ConfigError naming the file and line, or a
run of a few simulated seconds ending with finite poses; the script prints the counts by
outcome, then the failures grouped by where they were raised (the innermost frame of
arena's code; for a hang, where it was when the limit struck), with one example each, and
writes every case's outcome to ``OUT/results.jsonl``. The same ``--seed`` gives the same
cases: ``--case N --keep`` writes case N again, runs it and keeps its directory.

Usage: ``python tests/fuzz/fuzz_scenarios.py [--cases 10000] [--jobs 2] [--seed 1] [--timeout 10]
[--kinds k1,k2] [--out out/fuzz] [--case N] [--keep] [--recheck OUT/results.jsonl]``

``--recheck`` runs the failed cases of an earlier run again, one at a time, and prints each
one's wall-clock and CPU seconds: on a loaded machine a case that waited for the processor
past the limit tells itself apart from one that computes (or blocks) forever.
"""

from __future__ import annotations

import argparse
import collections
import faulthandler
import json
import os
import re
import resource
import shutil
import signal
import sys
import time
from pathlib import Path
from typing import Iterable

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # tests/, for the fuzz package

from fuzz.mutate import GOOD, KINDS, REPO, RUN_SECONDS, bomb_png, make_case, run_case  # noqa: E402

MEMORY_LIMIT = 2 * 2 ** 30      # [bytes] of address space a case may add to this process's


def _warm_up() -> None:
    """Import what the cases use, once, before forking (a forked child starts warm), and run
    every shipped scenario a few steps: that compiles the ray caster's numba kernels here,
    once, instead of in each child (on a loaded machine a compile alone can outlast a case's
    time limit)."""
    import importlib

    import arena
    for module in sorted((REPO / "controllers").glob("*.py")):
        importlib.import_module(f"arena.controllers.{module.stem}")   # as the scenarios name them
    from fuzz.mutate import SOURCES
    for source in SOURCES:
        try:
            sim = arena.load(REPO / source)
            for _ in range(3):
                sim.step()
        except Exception:  # noqa: BLE001 - a warm-up only
            pass


def _vm_size() -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def _child(seed: int, index: int, kinds: tuple[str, ...], dest: Path, shared: Path, timeout: float) -> None:
    """In the forked child: write the case, run it, leave result.json (or hang.txt); never returns."""
    code = 0
    try:
        devnull = os.open(os.devnull, os.O_RDWR)
        for fd in (0, 1, 2):
            os.dup2(devnull, fd)
        limit = _vm_size() + MEMORY_LIMIT
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        dest.mkdir(parents=True, exist_ok=True)
        case = make_case(seed, index, kinds)
        path = case.write(dest, shared)
        (dest / "case.json").write_text(json.dumps({"source": case.source, "kind": case.kind, "detail": case.detail}))
        hang = open(dest / "hang.txt", "w")
        (dest / "started").touch()      # the clock starts now: writing a huge case is not the case's time
        faulthandler.dump_traceback_later(timeout, exit=True, file=hang)
        start, cpu = time.perf_counter(), time.process_time()
        result = run_case(path, case)
        result["seconds"] = round(time.perf_counter() - start, 3)
        result["cpu"] = round(time.process_time() - cpu, 3)     # on a loaded machine, far below seconds
        faulthandler.cancel_dump_traceback_later()
        (dest / "result.json").write_text(json.dumps(result))
    except BaseException:  # noqa: BLE001 - a failure of the harness itself
        code = 3
    finally:
        os._exit(code)


_FRAME = re.compile(r'File "([^"]+)", line (\d+) in (\S+)')


def _hang_site(dest: Path) -> str:
    try:
        text = (dest / "hang.txt").read_text()
    except OSError:
        return "?"
    frames = _FRAME.findall(text.split("\n\n")[0])      # the first thread: the one that ran the case
    for file, line, func in frames:                     # most recent call first
        if "/arena/" in file or "/controllers/" in file:
            rel = "arena/" + file.split("/arena/", 1)[1] if "/arena/" in file else file.split("/")[-1]
            return f"{rel}:{line} {func}"
    return f"{frames[0][0].split('/')[-1]}:{frames[0][1]} {frames[0][2]}" if frames else "?"


def _collect(pid: int, status: int, index: int, dest: Path, started: float, timeout: float) -> dict:
    elapsed = time.monotonic() - started
    result_file = dest / "result.json"
    if result_file.exists():
        return json.loads(result_file.read_text())
    hang = dest / "hang.txt"
    if hang.exists() and hang.stat().st_size:
        return {"outcome": "hang", "site": _hang_site(dest), "message": f"over {timeout:g} s", "seconds": elapsed}
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        if sig == signal.SIGKILL and elapsed >= timeout:
            return {"outcome": "hang", "site": "?", "message": f"killed after {elapsed:.0f} s", "seconds": elapsed}
        return {"outcome": "died", "site": signal.Signals(sig).name, "message": f"killed by {signal.Signals(sig).name}",
                "seconds": elapsed}
    return {"outcome": "died", "site": f"exit {os.waitstatus_to_exitcode(status)}", "message": "no result",
            "seconds": elapsed}


def run(cases: Iterable[int], seed: int, kinds: tuple[str, ...], jobs: int, timeout: float, out: Path,
        keep: bool = False, quiet: bool = False) -> list[dict]:
    """Run the cases ``cases`` of fuzz run ``seed``; return their rows (also in ``out/results.jsonl``)."""
    _warm_up()
    shared = out / "shared"
    if "png_bomb" in kinds:
        bomb_png(shared)
    work = out / "cases"
    work.mkdir(parents=True, exist_ok=True)
    rows: list[dict] = []
    running: dict[int, tuple[int, Path, float]] = {}
    todo = iter(cases)
    more = True
    start = time.monotonic()
    with open(out / "results.jsonl", "w", encoding="utf-8") as log:
        while more or running:
            while more and len(running) < jobs:
                index = next(todo, None)
                if index is None:
                    more = False
                    break
                dest = work / str(index)
                shutil.rmtree(dest, ignore_errors=True)
                sys.stdout.flush()
                pid = os.fork()
                if pid == 0:  # pragma: no cover - the child
                    _child(seed, index, kinds, dest, shared, timeout)
                running[pid] = (index, dest, time.monotonic())
            if not running:       # the last case was collected and none is left to start
                continue
            pid, status = os.waitpid(-1, os.WNOHANG)
            if pid == 0:
                now = time.monotonic()
                for child, (index, dest, started) in list(running.items()):
                    clock = dest / "started"
                    began = clock.stat().st_mtime - time.time() + now if clock.exists() else started + 60
                    if now - began > timeout + 5:      # past faulthandler's own exit: kill it
                        os.kill(child, signal.SIGKILL)
                time.sleep(0.005)
                continue
            index, dest, started = running.pop(pid)
            row = _collect(pid, status, index, dest, started, timeout)
            try:
                meta = json.loads((dest / "case.json").read_text())
            except (OSError, ValueError):    # the child died writing the case: make it again here
                case = make_case(seed, index, kinds)
                meta = {"source": case.source, "kind": case.kind, "detail": case.detail}
            row = {"index": index, **meta, **row}
            rows.append(row)
            log.write(json.dumps(row) + "\n")
            log.flush()
            if not keep:
                shutil.rmtree(dest, ignore_errors=True)
            if not quiet and len(rows) % 250 == 0:
                bad = sum(r["outcome"] not in GOOD for r in rows)
                print(f"  {len(rows):6d} cases, {bad} failures, {time.monotonic() - start:6.0f} s", flush=True)
    return rows


def report(rows: list[dict], top: int = 60) -> str:
    """Counts by outcome, failures by kind, and the failures grouped by where they were raised."""
    lines = [f"{len(rows)} cases"]
    counts = collections.Counter(r["outcome"] for r in rows)
    lines.append("\noutcome                      cases")
    for outcome in (*GOOD, "config_error_unlocated", "config_error_bad_text", "traceback", "hang", "nonfinite",
                    "died"):
        lines.append(f"  {outcome:26s} {counts.get(outcome, 0):6d}" + ("   (as it must be)" if outcome in GOOD else ""))
    keyless = sum(1 for r in rows if r["outcome"] == "config_error" and not r.get("keyed"))
    lines.append(f"  (config errors with file and line but no key path: {keyless})")
    failures = [r for r in rows if r["outcome"] not in GOOD]
    lines.append(f"\nfailures: {len(failures)} ({100 * len(failures) / max(1, len(rows)):.1f} %)")
    by_kind = collections.Counter(r["kind"] for r in failures)
    total_kind = collections.Counter(r["kind"] for r in rows)
    lines.append("\nkind                      failures / cases")
    for kind in sorted(total_kind):
        lines.append(f"  {kind:24s} {by_kind.get(kind, 0):5d} / {total_kind[kind]}")
    groups: dict[tuple, list[dict]] = collections.defaultdict(list)
    for r in failures:
        what = r.get("type", "") if r["outcome"] == "traceback" else ""
        groups[(r["outcome"], what, r.get("site", "?"))].append(r)
    lines.append("\nfailures by raise site (outcome, exception, site: count; an example)")
    for (outcome, what, site), group in sorted(groups.items(), key=lambda kv: -len(kv[1]))[:top]:
        ex = group[0]
        kinds = ", ".join(f"{k} {n}" for k, n in collections.Counter(r["kind"] for r in group).most_common(3))
        lines.append(f"  {outcome} {what} {site}: {len(group)}   [{kinds}]")
        lines.append(f"      e.g. case {ex['index']}: {ex['source']}: {ex['detail']}")
        lines.append(f"      -> {ex.get('message', '')[:200]}")
    if len(groups) > top:
        lines.append(f"  ... and {len(groups) - top} more sites")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--first", type=int, default=0, help="index of the first case")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--timeout", type=float, default=10.0, help="wall-clock seconds per case")
    parser.add_argument("--kinds", default=None, help=f"comma-separated subset of: {', '.join(KINDS)}")
    parser.add_argument("--out", default="out/fuzz")
    parser.add_argument("--case", type=int, default=None, help="run this one case and keep its directory")
    parser.add_argument("--keep", action="store_true", help="keep every case's directory")
    parser.add_argument("--recheck", default=None, metavar="RESULTS",
                        help="run again, one at a time, the failed cases of this results.jsonl (with --timeout) "
                             "and print each one's outcome, wall-clock and CPU seconds")
    args = parser.parse_args(argv)
    kinds = tuple(args.kinds.split(",")) if args.kinds else KINDS
    unknown = set(kinds) - set(KINDS)
    if unknown:
        parser.error(f"unknown kinds: {', '.join(sorted(unknown))}")
    out = Path(args.out).resolve()
    if args.recheck is not None:
        old = {r["index"]: r for r in map(json.loads, Path(args.recheck).read_text().splitlines())}
        failed = sorted(i for i, r in old.items() if r["outcome"] not in GOOD)
        rows = run(failed, args.seed, kinds, 1, args.timeout, out, quiet=True)
        for r in rows:
            before = old[r["index"]]
            print(f"case {r['index']:5d} {r['kind']:18s} {before['outcome']:>11s} -> {r['outcome']:11s} "
                  f"wall {r.get('seconds', 0):7.1f} s  cpu {r.get('cpu', float('nan')):6.1f} s  {r['source']}: "
                  f"{r['detail']}")
        return 0 if all(r["outcome"] in GOOD for r in rows) else 1
    if args.case is not None:
        rows = run(range(args.case, args.case + 1), args.seed, kinds, 1, args.timeout, out, keep=True, quiet=True)
        print(json.dumps(rows[0], indent=1))
        print(f"files: {out / 'cases' / str(args.case)}")
        return 0 if rows[0]["outcome"] in GOOD else 1
    print(f"fuzz: {args.cases} cases of seed {args.seed}, {args.jobs} jobs, {args.timeout:g} s each, "
          f"{RUN_SECONDS:g} simulated s per run -> {out}/results.jsonl", flush=True)
    start = time.monotonic()
    rows = run(range(args.first, args.first + args.cases), args.seed, kinds, args.jobs, args.timeout, out,
               keep=args.keep)
    text = report(rows)
    (out / "report.txt").write_text(text + "\n")
    print(text)
    print(f"\n{time.monotonic() - start:.0f} s; report: {out / 'report.txt'}")
    return 0 if all(r["outcome"] in GOOD for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
