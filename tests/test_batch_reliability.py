"""Batch reliability: crashed runs retried, workers that die with the batch, bounded pre-run checks."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from arena.batch import load_experiment, read_results, run_batch
from arena.batch.worker import WorkerProcess, exception_text

HERE = Path(__file__).resolve().parent
BAD = HERE / "batch_controllers.py"
ARENA = [sys.executable, "-m", "arena.cli"]
linux_only = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")

SCENARIO = """
max_time: {max_time}
world: {{size: [6, 4]}}
robots:
  - name: r1
    pose: [1, 1, 0]
    model: {{shape: {{type: circle, radius: 0.18}},
             drive: {{type: differential, wheel_radius: 0.05, axle_half_length: 0.15}},
             sensors: [{{name: pose, type: pose}}]}}
"""


def _experiment(tmp_path: Path, controllers: str, *, seeds: str = "[1, 2]", time_limit: float = 60,
                max_time: float = 1.0) -> Path:
    (tmp_path / "open.yaml").write_text(SCENARIO.format(max_time=max_time))
    exp = tmp_path / "exp.yaml"
    exp.write_text(f"scenarios: [open.yaml]\ncontrollers:\n{textwrap.indent(controllers.strip(), '  ')}\n"
                   f"seeds: {seeds}\ntime_limit: {time_limit}\n")
    return exp


def _rows(out: Path) -> dict:
    return {(r["controller"], r["seed"]): r for r in read_results(out)}


# ----------------------------------------------------------------------------- crashed runs

def test_resume_runs_crashed_cells_again_up_to_the_bound(tmp_path):
    exp = load_experiment(_experiment(tmp_path, f'exits: "{BAD}:Exiter"\nok: controllers.basic_motion:Constant'))
    out = tmp_path / "out"
    first = run_batch(exp, out, workers=2, quiet=True, retry_crashed=0)
    rows = _rows(out)
    assert first.ran == 4 and [rows["exits", s]["status"] for s in (1, 2)] == ["crashed", "crashed"]
    assert rows["exits", 1]["crashes"] == 1 and "exit code 3" in rows["exits", 1]["error"]
    assert "crashes" not in rows["ok", 1]
    # --resume --retry-crashed 0: a crashed cell has had its one attempt
    again = run_batch(exp, out, workers=2, resume=True, quiet=True, retry_crashed=0)
    assert (again.ran, again.skipped) == (0, 4)
    # --retry-crashed 2: two more attempts each, then they stay crashed and are skipped
    retried = run_batch(exp, out, workers=2, resume=True, quiet=True, retry_crashed=2)
    assert (retried.ran, retried.skipped) == (2, 2)
    assert [_rows(out)["exits", s]["crashes"] for s in (1, 2)] == [3, 3]
    assert run_batch(exp, out, workers=2, resume=True, quiet=True, retry_crashed=2).ran == 0
    assert len(read_results(out)) == 4 and _rows(out)["ok", 2]["status"] == "timeout"


def test_a_run_that_crashed_once_succeeds_on_retry(tmp_path):
    marker = tmp_path / "crashed-once"
    exp_path = _experiment(tmp_path, f'once: {{class: "{BAD}:CrashOnce", params: {{marker: "{marker}"}}}}',
                           seeds="[1]")
    out = tmp_path / "out"
    proc = subprocess.run(ARENA + ["batch", str(exp_path), "--out", str(out), "--no-report", "--retry-crashed", "0"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1 and _rows(out)["once", 1]["status"] == "crashed"
    assert marker.exists()
    proc = subprocess.run(ARENA + ["batch", str(exp_path), "--out", str(out), "--no-report", "--resume"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "1 crashed runs run again" in proc.stdout
    row = _rows(out)["once", 1]
    assert row["status"] == "timeout" and row["crashes"] == 1 and row["metrics"]["path_length"] > 0.1
    # in one batch: the default retry runs it again at once
    marker.unlink()
    outcome = run_batch(load_experiment(exp_path), tmp_path / "out2", quiet=True)
    row = _rows(tmp_path / "out2")["once", 1]
    assert outcome.failed == 0 and row["status"] == "timeout" and row["crashes"] == 1


def test_bad_retry_count_is_a_usage_error(tmp_path):
    exp = _experiment(tmp_path, "ok: controllers.basic_motion:Constant")
    proc = subprocess.run(ARENA + ["batch", str(exp), "--out", str(tmp_path / "o"), "--retry-crashed", "-1"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "--retry-crashed" in proc.stderr


def test_an_unprintable_exception_is_an_error_row_not_a_crash(tmp_path):
    exp = load_experiment(_experiment(tmp_path, f'broken: "{BAD}:BrokenError"', seeds="[1]"))
    run_batch(exp, tmp_path / "out", workers=1, quiet=True)
    row = _rows(tmp_path / "out")["broken", 1]
    assert row["status"] == "error" and row["error"]


def test_exception_text_survives_a_broken_str():
    class Broken(Exception):
        def __str__(self):
            raise RuntimeError("no")

    assert exception_text(Broken()) == "Broken: <the exception's message could not be read>"
    assert exception_text(ValueError("x")) == "ValueError: x" and exception_text(KeyError()) == "KeyError"


# ------------------------------------------------------------------------- pre-run checks

def test_a_raising_reset_fails_its_cells_not_the_batch(tmp_path):
    exp_path = _experiment(tmp_path, f'ok: controllers.basic_motion:Constant\nbad: "{BAD}:ResetRaises"')
    exp = load_experiment(exp_path)
    assert len(exp.check_failures) == 1
    failure = exp.check_failures[0]
    assert (failure["controller"], failure["status"], failure["key"]) == ("bad", "error", "controllers.bad")
    assert "ValueError: no map for me" in failure["error"] and failure["line"] == 4
    out = tmp_path / "out"
    proc = subprocess.run(ARENA + ["batch", str(exp_path), "--out", str(out), "--no-report"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1, proc.stderr
    rows = _rows(out)
    assert len(rows) == 4 and "pre-run check failed" in proc.stderr + proc.stdout
    for seed in (1, 2):
        assert rows["ok", seed]["status"] == "timeout"
        assert rows["bad", seed]["status"] == "error"
        assert "pre-run check failed" in rows["bad", seed]["error"] and "no map for me" in rows["bad", seed]["error"]
    val = subprocess.run(ARENA + ["validate", str(exp_path)], capture_output=True, text=True, timeout=120)
    assert val.returncode == 2 and f"{exp_path}:4: controllers.bad: pre-run check failed" in val.stdout


def test_a_sleeping_reset_is_bounded(tmp_path):
    exp_path = _experiment(tmp_path, f'ok: controllers.basic_motion:Constant\nsleepy: "{BAD}:ResetSleeps"',
                           time_limit=3)
    start = time.monotonic()
    exp = load_experiment(exp_path)
    assert time.monotonic() - start < 60            # an hour's sleep, cut at the 3 s limit
    assert [(f["controller"], f["status"]) for f in exp.check_failures] == [("sleepy", "wall_timeout")]
    outcome = run_batch(exp, tmp_path / "out", workers=2, quiet=True)
    rows = _rows(tmp_path / "out")
    assert outcome.failed == 2 and rows["sleepy", 1]["status"] == "wall_timeout"
    assert rows["ok", 1]["status"] == "timeout"
    val = subprocess.run(ARENA + ["validate", str(exp_path)], capture_output=True, text=True, timeout=120)
    assert val.returncode == 2 and "wall-clock limit" in val.stdout


def test_previous_results_survive_a_failing_check(tmp_path):
    exp_path = _experiment(tmp_path, "ok: controllers.basic_motion:Constant")
    out = tmp_path / "out"
    run_batch(load_experiment(exp_path), out, quiet=True)
    before = read_results(out)
    exp_path.write_text(exp_path.read_text().replace("ok: controllers.basic_motion:Constant",
                                                     f'ok: controllers.basic_motion:Constant\n  bad: "{BAD}:ResetRaises"'))
    outcome = run_batch(load_experiment(exp_path), out, resume=True, quiet=True)
    assert (outcome.skipped, outcome.ran) == (2, 2)
    after = {r["id"]: r for r in read_results(out)}
    assert all(after[r["id"]] == r for r in before)


# ---------------------------------------------------------------------- workers die with it

def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")     # a zombie has ended (PID 1 may not reap it at once)


def _wait_gone(pids: list[int], timeout: float = 15.0) -> list[int]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        left = [p for p in pids if _alive(p)]
        if not left:
            return []
        time.sleep(0.05)
    return [p for p in pids if _alive(p)]


@linux_only
@pytest.mark.parametrize("start", ["fork", "spawn"])
def test_kill_9_of_the_batch_takes_its_workers_along(tmp_path, start):
    exp = _experiment(tmp_path, f'hangs: "{BAD}:Forever"', seeds="1-4", time_limit=600, max_time=5)
    env = dict(os.environ, ARENA_BATCH_START=start)
    log = tmp_path / "batch.log"
    with open(log, "w") as fh:
        proc = subprocess.Popen(ARENA + ["batch", str(exp), "--out", str(tmp_path / "out"), "--workers", "2",
                                         "--no-report"], stdout=fh, stderr=subprocess.STDOUT, env=env)
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 90
        # the pre-run checks' workers come and go; the runs start after the batch says so
        while time.monotonic() < deadline and "runs on 2 local workers" not in log.read_text():
            time.sleep(0.05)
        while time.monotonic() < deadline and len(workers) < 2:
            workers = [p for p in _children(proc.pid) if _alive(p)]
            time.sleep(0.1)
        assert len(workers) == 2, "the batch did not start its two workers: " + log.read_text()
        time.sleep(1.0)                         # both are inside Forever.step by now
        assert all(_alive(p) for p in workers)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        assert _wait_gone(workers) == []
    finally:
        if proc.poll() is None:
            proc.kill()
        for pid in workers:     # never leave a busy orphan behind when the test fails
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


@linux_only
@pytest.mark.parametrize("use_prctl", [True, False], ids=["prctl", "watch"])
def test_die_with_parent(tmp_path, use_prctl):
    """A middle process starts a busy child that calls die_with_parent, then dies: the child follows."""
    script = tmp_path / "middle.py"
    script.write_text(textwrap.dedent(f"""
        import os, sys
        from arena.batch.worker import die_with_parent
        parent = os.getpid()
        pid = os.fork()
        if pid == 0:
            die_with_parent(parent, use_prctl={use_prctl}, interval=0.1)
            while True:
                pass
        print(pid, flush=True)
        os.kill(os.getpid(), 9)
    """))
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    child = int(proc.stdout.split()[0])
    try:
        assert _wait_gone([child]) == []
    finally:
        if _alive(child):
            os.kill(child, signal.SIGKILL)


def test_worker_process_reports_alive_and_its_directory():
    wp = WorkerProcess()
    try:
        assert not wp.alive() and wp.cwd == os.getcwd()
        wp._start()
        assert wp.alive()
    finally:
        wp.close()
    assert not wp.alive()
