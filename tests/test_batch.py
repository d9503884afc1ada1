"""Batch experiments (arena/batch.py): grids, isolation of bad runs, crash-safe resume, bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import arena
from arena.batch import (FAILED_STATUSES, controller_ref, experiment_from_parts, load_experiment, plan,
                         read_results, run_batch)
from arena.errors import ConfigError

HERE = Path(__file__).resolve().parent
BAD = HERE / "batch_controllers.py"
ARENA = [sys.executable, "-m", "arena.cli"]

MODEL = """{shape: {type: circle, radius: 0.18}, mass: 4.0,
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15, max_wheel_speed: 20},
            sensors: [{name: pose, type: pose}]}"""


def scenario(path: Path, *, obstacle: bool, max_time: float = 20.0, goal=(5.0, 3.0)) -> Path:
    obstacles = "[{type: rect, center: [3, 1.6], size: [0.4, 1.8]}]" if obstacle else "[]"
    path.write_text(f"""
max_time: {max_time}
world: {{size: [6, 4], obstacles: {obstacles}}}
robots:
  - name: r1
    model: {MODEL}
    pose: [1, 1, 0]
    goal: [{goal[0]}, {goal[1]}]
""")
    return path


def experiment(path: Path, body: str) -> Path:
    path.write_text(body)
    return path


@pytest.fixture
def grid(tmp_path):
    """2 scenarios x 2 controllers x 3 seeds (GotoPID reaches its goal; Constant times out)."""
    scenario(tmp_path / "open.yaml", obstacle=False)
    scenario(tmp_path / "wall.yaml", obstacle=True)
    return experiment(tmp_path / "exp.yaml", """
name: small
scenarios: ["*.yaml"]
controllers:
  pid: {class: "controllers.goto_pid:GotoPID", params: {speed: 0.5}}
  const: {class: "controllers.basic_motion:Constant", params: {v: 0.3, omega: 0.2}}
seeds: 1-3
max_time: 15
metrics: [status, time_to_goal, path_length, collisions, final_pose, events.collision]
""")


def _strip(rows):
    return sorted(({k: v for k, v in r.items() if k != "wall_time"} for r in rows), key=lambda r: r["id"])


def _check_against_single_runs(out: Path, exp_path: Path, rows: list[dict]) -> None:
    cells = {c.id: c for c in plan(load_experiment(exp_path))}
    assert len(rows) == 12 and {r["id"] for r in rows} == set(cells)
    for row in rows:
        cell = cells[row["id"]]
        single = arena.load(cell.scenario_path, seed=cell.seed, overrides=cell.overrides).run()
        stored = json.loads((out / "runs" / f"{row['id']}.json").read_text())["result"]
        assert stored == json.loads(json.dumps(single.to_dict(wall_time=False)))
        r = single.robots["r1"]
        assert row["status"] == r.status
        assert row["metrics"]["path_length"] == r.path_length
        assert row["metrics"]["time_to_goal"] == r.time_to_goal
        assert row["metrics"]["collisions"] == r.collisions
        assert row["metrics"]["events.collision"] == sum(e["type"] == "collision" for e in single.events)
        assert row["metrics"]["final_pose"] == list(r.final_pose)
        assert (row["scenario"], row["controller"], row["seed"]) == (cell.scenario, cell.controller, cell.seed)


def test_grid_rows_equal_single_runs(grid, tmp_path):
    out = tmp_path / "out"
    outcome = run_batch(load_experiment(grid), out, workers=2, quiet=True)
    rows = read_results(out)
    assert outcome.total == outcome.ran == 12 and outcome.failed == 0
    _check_against_single_runs(out, grid, rows)
    statuses = {(r["controller"], r["status"]) for r in rows}
    assert ("pid", "reached_goal") in statuses and ("const", "timeout") in statuses
    # the file is in grid order and has one line per row; the CSV has a header + 12 lines
    lines = (out / "results.jsonl").read_text().splitlines()
    assert [json.loads(x)["id"] for x in lines] == [c.id for c in plan(load_experiment(grid))]
    assert len((out / "results.csv").read_text().splitlines()) == 13
    npz = out / rows[0]["trajectory_file"]
    assert npz.exists()


def test_command_of_a_cell_repeats_it(grid, tmp_path):
    """The `command` stored with a run is an `arena run` that gives the same result."""
    out = tmp_path / "out"
    cells = plan(load_experiment(grid))
    sub = experiment_from_parts([cells[1].scenario_path], ["controllers.goto_pid:GotoPID"], seeds=[2],
                                max_time=15)
    run_batch(sub, out, workers=1, quiet=True)
    row = read_results(out)[0]
    doc = json.loads((out / "runs" / f"{row['id']}.json").read_text())
    argv = doc["command"].split(" ", 2)
    assert argv[:2] == ["arena", "run"]
    import shlex
    args = shlex.split(doc["command"])[2:] + ["--out", str(tmp_path / "single.json")]
    proc = subprocess.run(ARENA + ["run", *args], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    single = json.loads((tmp_path / "single.json").read_text())
    single.pop("wall_time")
    for robot in single["robots"].values():
        robot.pop("trajectory_file")
    assert single == doc["result"]


def test_dask_engine_same_rows(grid, tmp_path):
    """The same grid on a 2-worker Dask LocalCluster (127.0.0.1): the same rows and files."""
    pytest.importorskip("distributed")
    local, dask = tmp_path / "local", tmp_path / "dask"
    exp = load_experiment(grid)
    run_batch(exp, local, workers=2, quiet=True)
    outcome = run_batch(exp, dask, workers=2, engine="dask", quiet=True)
    assert outcome.ran == 12 and outcome.failed == 0
    rows = read_results(dask)
    assert _strip(rows) == _strip(read_results(local))
    assert (dask / "results.jsonl").read_text().count("\n") == 12
    for row in rows:
        assert ((dask / "runs" / f"{row['id']}.json").read_text()
                == (local / "runs" / f"{row['id']}.json").read_text())
    _check_against_single_runs(dask, grid, rows)


def test_dask_scheduler_with_worker_processes_same_rows(grid, tmp_path):
    """``--scheduler``: a cluster of separate worker processes on 127.0.0.1, as on several
    machines (``dask scheduler`` + ``dask worker``): the same rows as the local engine."""
    distributed = pytest.importorskip("distributed")
    local, dask = tmp_path / "local", tmp_path / "dask"
    exp = load_experiment(grid)
    run_batch(exp, local, workers=2, quiet=True)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        outcome = run_batch(exp, dask, workers=2, engine="dask", scheduler=cluster.scheduler_address,
                            quiet=True)
    assert outcome.ran == 12 and outcome.failed == 0
    assert _strip(read_results(dask)) == _strip(read_results(local))


@pytest.mark.parametrize("start", ["fork", "spawn"])
def test_raise_hang_and_exit_are_recorded_and_the_batch_goes_on(tmp_path, start):
    """Workers forked from the (warm) CLI process, or spawned cold: the same isolation."""
    scenario(tmp_path / "open.yaml", obstacle=False, max_time=3)
    exp = experiment(tmp_path / "exp.yaml", f"""
scenarios: [open.yaml]
controllers:
  ok: {{class: "controllers.basic_motion:Constant", params: {{v: 0.2}}}}
  raises: "{BAD}:Raiser"
  hangs: "{BAD}:Forever"
  exits: "{BAD}:Exiter"
seeds: [1, 2]
time_limit: 2
""")
    out = tmp_path / "out"
    env = dict(os.environ, ARENA_BATCH_START=start)
    proc = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "2", "--no-report"],
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 1, proc.stderr       # some runs failed; the batch completed
    assert "8 runs in" in proc.stdout and "6 failed" in proc.stdout
    rows = {(r["controller"], r["seed"]): r for r in read_results(out)}
    assert len(rows) == 8
    for seed in (1, 2):
        assert rows["ok", seed]["status"] == "timeout" and rows["ok", seed]["error"] is None
        assert rows["ok", seed]["metrics"]["path_length"] == pytest.approx(0.6, abs=0.05)
        assert rows["raises", seed]["status"] == "error"
        assert "RuntimeError: boom" in rows["raises", seed]["error"]
        assert rows["hangs", seed]["status"] == "wall_timeout"
        assert "wall-clock limit of 2 s" in rows["hangs", seed]["error"]
        assert rows["exits", seed]["status"] == "crashed"
        assert "exit code 3" in rows["exits", seed]["error"]
    assert set(FAILED_STATUSES) == {r["status"] for r in rows.values()} - {"timeout"}


def test_resume_skips_recorded_runs_and_repairs_a_torn_line(grid, tmp_path):
    out = tmp_path / "out"
    exp = load_experiment(grid)
    run_batch(exp, out, workers=2, quiet=True)
    full = _strip(read_results(out))
    lines = (out / "results.jsonl").read_text().splitlines(keepends=True)
    # as if killed mid-write: 5 whole rows and half of the 6th
    (out / "results.jsonl").write_text("".join(lines[:5]) + lines[5][: len(lines[5]) // 2])
    with pytest.raises(ConfigError, match="--resume"):
        run_batch(exp, out, workers=2, quiet=True)
    outcome = run_batch(exp, out, workers=2, resume=True, quiet=True)
    assert (outcome.skipped, outcome.ran) == (5, 7)
    assert _strip(read_results(out)) == full
    assert len((out / "results.jsonl").read_text().splitlines()) == 12
    again = run_batch(exp, out, workers=2, resume=True, quiet=True)
    assert again.ran == 0 and again.skipped == 12


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_kill_part_way_then_resume_equals_uninterrupted(tmp_path, sig):
    scenario(tmp_path / "open.yaml", obstacle=False, max_time=4)
    exp = experiment(tmp_path / "exp.yaml", f"""
scenarios: [open.yaml]
controllers:
  slow: {{class: "{BAD}:Slow", params: {{nap: 0.006}}}}
  slower: {{class: "{BAD}:Slow", params: {{v: 0.2, nap: 0.008}}}}
seeds: 1-8
""")
    out = tmp_path / "killed"
    proc = subprocess.Popen(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "2", "--no-report"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    jsonl = out / "results.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if jsonl.exists() and jsonl.read_text().count("\n") >= 3:
            break
        time.sleep(0.02)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    partial = read_results(out)
    assert 3 <= len(partial) < 16, err
    assert "--resume" in err
    resumed = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "2", "--resume",
                                      "--no-report"], capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(partial)} of 16 runs already recorded" in resumed.stdout
    ids = [json.loads(x)["id"] for x in jsonl.read_text().splitlines()]
    assert len(ids) == len(set(ids)) == 16
    clean = tmp_path / "clean"
    run_batch(load_experiment(exp), clean, workers=2, quiet=True)
    assert _strip(read_results(out)) == _strip(read_results(clean))


# ---------------------------------------------------------------------------- bad input

def _bad(tmp_path, body: str) -> ConfigError:
    scenario(tmp_path / "open.yaml", obstacle=False)
    exp = experiment(tmp_path / "bad.yaml", body)
    with pytest.raises(ConfigError) as info:
        load_experiment(exp)
    assert info.value.file == str(exp)
    return info.value


def test_missing_scenario_names_file_key_and_line(tmp_path):
    err = _bad(tmp_path, """
scenarios:
  - open.yaml
  - nowhere.yaml
controllers: {c: controllers.basic_motion:Constant}
""")
    assert (err.key, err.line) == ("scenarios[1]", 4)
    assert "scenario file not found" in err.message and "nowhere.yaml" in err.message


def test_glob_matching_nothing(tmp_path):
    err = _bad(tmp_path, "scenarios: ['comb-*.yaml']\ncontrollers: {c: controllers.basic_motion:Constant}\n")
    assert err.key == "scenarios[0]" and "no scenario file matches" in err.message


def test_unknown_controller_names_key_path(tmp_path):
    err = _bad(tmp_path, """
scenarios: [open.yaml]
controllers:
  ok: controllers.basic_motion:Constant
  bug9: {class: "controllers.bug9:Bug9"}
""")
    assert (err.key, err.line) == ("controllers.bug9", 5)
    assert "cannot import controller module 'controllers.bug9'" in err.message


def test_controller_that_cannot_drive_the_robot_fails_at_load(tmp_path):
    err = _bad(tmp_path, """
scenarios: [open.yaml]
controllers:
  pid: {class: controllers.goto_pid:GotoPID, params: {pose_sensor: lidar}}
""")
    assert (err.key, err.line) == ("controllers.pid", 4)
    assert "cannot drive open.yaml" in err.message and "no sensor named 'lidar'" in err.message


def test_bad_controller_params_and_sweep(tmp_path):
    err = _bad(tmp_path, """
scenarios: [open.yaml]
controllers: {c: {class: controllers.basic_motion:Constant, params: {speed: 1}}}
""")
    assert err.key == "controllers.c" and "bad params" in err.message
    err = _bad(tmp_path, """
scenarios: [open.yaml]
controllers: {c: controllers.goto_pid:GotoPID}
sweep: {controller.params.sped: [0.1, 0.2]}
""")
    assert err.key == "sweep.controller.params.sped[0]" and "sped" in err.message
    err = _bad(tmp_path, """
scenarios: [open.yaml]
controllers: {c: controllers.goto_pid:GotoPID}
sweep: {max_time: [10, -1]}
""")
    assert err.key == "sweep.max_time[1]" and "max_time" in err.message


@pytest.mark.parametrize("body, key, text", [
    ("seeds: 5-2", "seeds", "range like '1-10'"),
    ("seeds: [1, 1]", "seeds", "duplicate seeds [1]"),
    ("metrics: [status, path_lenght]", "metrics[1]", "did you mean 'path_length'"),
    ("apply_to: everyone", "apply_to", "'first', 'all'"),
    ("time_limt: 3", "time_limt", "did you mean 'time_limit'"),
])
def test_bad_keys(tmp_path, body, key, text):
    err = _bad(tmp_path, f"scenarios: [open.yaml]\ncontrollers: {{c: controllers.basic_motion:Constant}}\n{body}\n")
    assert err.key == key and text in str(err)


def test_cli_bad_experiment_fails_before_any_run(tmp_path):
    scenario(tmp_path / "open.yaml", obstacle=False)
    exp = experiment(tmp_path / "bad.yaml", "scenarios: [open.yaml, gone.yaml]\ncontrollers: {c: controllers.basic_motion:Constant}\n")
    out = tmp_path / "out"
    proc = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert f"{exp}:1: scenarios[1]: scenario file not found" in proc.stderr
    assert not out.exists()
    val = subprocess.run(ARENA + ["validate", str(exp)], capture_output=True, text=True, timeout=60)
    assert val.returncode == 2 and "scenarios[1]" in val.stdout


# ---------------------------------------------------------------------------- the grid

def test_plan_order_sweeps_and_apply_to(tmp_path):
    scenario(tmp_path / "open.yaml", obstacle=False)
    two = tmp_path / "two.yaml"
    two.write_text((tmp_path / "open.yaml").read_text() + f"""
  - name: r2
    model: {MODEL}
    pose: [1, 3, 0]
    goal: [5, 3.5]
""")
    exp = load_experiment(experiment(tmp_path / "e.yaml", """
scenarios: [open.yaml, {file: two.yaml, params: {robots: 2}}]
controllers: {pid: controllers.goto_pid:GotoPID}
seeds: [4, 5]
sweep: {controller.params.speed: [0.2, 0.4], max_time: [5, 10]}
apply_to: all
"""))
    cells = plan(exp)
    assert len(cells) == 2 * 1 * 4 * 2 and len({c.id for c in cells}) == 16
    first = cells[0]
    assert (first.scenario, first.seed, dict(first.sweep)) == ("open", 4, {"controller.params.speed": 0.2, "max_time": 5})
    assert first.overrides == {"max_time": 5, "robots[0].controller": {
        "class": "controllers.goto_pid:GotoPID", "params": {"speed": 0.2}}}
    last = cells[-1]
    assert dict(last.params) == {"robots": 2, "controller.params.speed": 0.4, "max_time": 10}
    assert set(last.overrides) == {"max_time", "robots[0].controller", "robots[1].controller"}
    # identity is (scenario file, controller name, seed, sweep values): stable across loads
    assert [c.id for c in plan(load_experiment(tmp_path / "e.yaml"))] == [c.id for c in cells]


def test_controller_short_names():
    assert controller_ref("goto_pid") == "arena.controllers.goto_pid:GotoPID"
    assert controller_ref("bug1") == "arena.controllers.bug1:Bug1"
    assert controller_ref("bug2") == "arena.controllers.bug2:Bug2"
    assert controller_ref("tangent_bug") == "arena.controllers.tangent_bug:TangentBug"
    assert controller_ref("my.pkg:Thing") == "my.pkg:Thing"


def test_compare_cli(tmp_path):
    a = scenario(tmp_path / "a.yaml", obstacle=False)
    b = scenario(tmp_path / "b.yaml", obstacle=True)
    out = tmp_path / "cmp"
    proc = subprocess.run(ARENA + ["compare", str(a), str(b), "--controllers",
                                   "goto_pid,controllers.basic_motion:Constant", "--seeds", "1-2",
                                   "--max-time", "10", "--out", str(out), "--workers", "2"],
                          capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr
    rows = read_results(out)
    assert len(rows) == 8
    assert {r["controller"] for r in rows} == {"goto_pid", "Constant"}
    assert "[8/8]" in proc.stdout       # plain progress lines when stdout is not a terminal
    assert (out / "report.md").exists() and (out / "trajectories.png").exists()


def test_params_from_file_names(tmp_path):
    for n in (1, 3, 6):
        scenario(tmp_path / f"comb-{n}.yaml", obstacle=n > 1)
    scenario(tmp_path / "open-field.yaml", obstacle=False)
    exp = experiment(tmp_path / "e.yaml", """
scenarios:
  - {file: "comb-*.yaml", params_from_name: 'comb-(?P<teeth>\\d+)'}
  - {file: open-field.yaml, params: {teeth: 0}}
controllers: {c: controllers.basic_motion:Constant}
""")
    got = [(c.scenario, dict(c.params)) for c in plan(load_experiment(exp))]
    assert got == [("comb-1", {"teeth": 1}), ("comb-3", {"teeth": 3}), ("comb-6", {"teeth": 6}),
                   ("open-field", {"teeth": 0})]
    exp.write_text(exp.read_text().replace("(?P<teeth>\\d+)", "(\\d+)"))
    with pytest.raises(ConfigError, match="named groups") as info:
        load_experiment(exp)
    assert info.value.key == "scenarios[0]"


def test_controller_with_its_own_robot_model(tmp_path):
    """`model:` puts the controller on another robot (a controller that needs a sensor the
    scenario's robot lacks): without it the experiment is refused at load."""
    scenario(tmp_path / "open.yaml", obstacle=False)
    (tmp_path / "big.yaml").write_text("""
shape: {type: circle, radius: 0.3}
drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.25}
sensors: [{name: where, type: pose}]
""")
    body = """
scenarios: [open.yaml]
controllers:
  pid: {class: controllers.goto_pid:GotoPID, params: {pose_sensor: where}%s}
"""
    with pytest.raises(ConfigError, match="no sensor named 'where'"):
        load_experiment(experiment(tmp_path / "e.yaml", body % ""))
    exp = load_experiment(experiment(tmp_path / "e.yaml", body % ", model: big.yaml"))
    cell = plan(exp)[0]
    assert cell.overrides["robots[0].model"]["shape"] == {"type": "circle", "radius": 0.3}
    sim = arena.load(cell.scenario_path, seed=cell.seed, overrides=cell.overrides)
    assert sim.robots[0].radius == 0.3 and [s.name for s in sim.robots[0].sensors] == ["where"]
    with pytest.raises(ConfigError, match="file not found") as info:
        load_experiment(experiment(tmp_path / "e.yaml", body % ", model: nowhere.yaml"))
    assert info.value.key == "controllers.pid.model"


def test_shipped_experiments_validate():
    """worlds/experiments/*.yaml load whole; the book's comparison (McGough §4.4) has its
    comb family with `teeth` from the file names and tangent bug on the lidar robot."""
    files = sorted((HERE.parent / "worlds" / "experiments").glob("*.yaml"))
    loaded = {path.name: load_experiment(path) for path in files}
    exp = loaded["bug_comparison.yaml"]
    assert set(exp.controllers) >= {"bug1", "bug2", "bug3", "tangent_bug"}
    cells = plan(exp)
    combs = {c.scenario: dict(c.params)["teeth"] for c in cells if c.group == "combs"}
    assert len(combs) >= 3 and all(name.endswith(str(n)) for name, n in combs.items())
    tangent = next(c for c in cells if c.controller == "tangent_bug")
    sensors = [s["type"] for s in tangent.overrides["robots[0].model"]["sensors"]]
    assert "lidar" in sensors


def test_set_overrides_every_run_and_names_the_cells(tmp_path):
    """`set:` puts the same --set style values on every run (and is part of each cell's id);
    a value no scenario accepts fails at load, at the `set` key."""
    scenario(tmp_path / "open.yaml", obstacle=False)
    body = """
scenarios: [open.yaml]
controllers: {const: {class: "controllers.basic_motion:Constant", params: {v: 0.3}}}
seeds: [1, 2]
"""
    plain = plan(load_experiment(experiment(tmp_path / "plain.yaml", body)))
    fixed = plan(load_experiment(experiment(tmp_path / "set.yaml", body + 'set: {"robots[0].goal": [2, 1], max_time: 3}\n')))
    assert [c.overrides["robots[0].goal"] for c in fixed] == [[2, 1], [2, 1]]
    assert all(c.overrides["max_time"] == 3 for c in fixed) and "max_time" not in plain[0].overrides
    assert {c.id for c in fixed}.isdisjoint({c.id for c in plain})
    run = arena.load(fixed[0].scenario_path, seed=fixed[0].seed, overrides=fixed[0].overrides).run()
    assert run.sim_time == pytest.approx(3.0)
    with pytest.raises(ConfigError, match=r"set: does not fit .*open.yaml.*max_time"):
        load_experiment(experiment(tmp_path / "bad.yaml", body + "set: {max_time: -1}\n"))
