"""Tournaments through the batch machinery (``mode: tournament``; arena/batch, arena/report).

Every pair of an experiment's controllers meets on each seed from both starting sides, each
match a batch run; the rows must be the outcomes each match gives when it is run directly,
and the report the table :func:`arena.report.tournament_table` makes of them.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import arena
from arena.batch import (load_experiment, match_outcome, plan, read_results, run_batch, tournament_matches,
                         tournament_sides)
from arena.config import load_scenario
from arena.errors import ConfigError
from arena.report import tournament_table, write_report

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SUMO = ROOT / "worlds" / "games" / "sumo.yaml"
SLOW = HERE / "batch_controllers.py"
ARENA = [sys.executable, "-m", "arena.cli"]
RING = {"center": [2.5, 2.5], "ring_radius": 1.5}
SUMO_CONTROLLERS = {"charger": {"class": "controllers.games:SumoCharger", "params": RING},
                    "dodger": {"class": "controllers.games:SumoDodger", "params": RING}}
MATCH_KEYS = ("a", "b", "seed", "a_side", "b_side", "winner", "reason", "score_a", "score_b")

BOT = """{shape: {type: circle, radius: 0.15},
          drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.12},
          sensors: [{name: pose, type: pose}]}"""


def duel(path: Path, robots: list[tuple[str, str | None]], max_time: float = 3.0) -> Path:
    """A small game scenario: robots (name, team) in a row, a time limit and nothing else."""
    lines = [f"name: {path.stem}", f"max_time: {max_time}", "world: {size: [6, 3]}", "robots:"]
    for i, (name, team) in enumerate(robots):
        lines += [f"  - name: {name}", f"    pose: [{1 + 1.2 * i}, 1.5, 0]", f"    model: {BOT}",
                  '    controller: "controllers.basic_motion:Constant"']
        if team:
            lines.append(f"    team: {team}")
    lines += ["game:", f"  end: [{{type: time_limit, time: {max_time}}}]"]
    path.write_text("\n".join(lines) + "\n")
    return path


def experiment(path: Path, body: str) -> Path:
    path.write_text(body.lstrip())
    return path


def direct_matches(scenario: Path, controllers: dict, seeds: list[int]) -> list[dict]:
    """Every match run here, one after the other (``arena.load`` and the game's outcome): what
    the batch's isolated workers must agree with."""
    sides = tournament_sides(load_scenario(scenario))
    rows = []
    for seed, a, b in tournament_matches(list(controllers), seeds):
        overrides = {f"robots[{i}].controller": controllers[name] for name, robots in zip((a, b), sides) for i in robots}
        sim = arena.load(scenario, seed=seed, overrides=overrides)
        rows.append({"seed": seed, **match_outcome(sim, sim.run(), (a, b))})
    return rows


def sumo_experiment(tmp_path: Path, seeds: str = "[1, 2]") -> Path:
    ctrl = "\n".join(f"  {n}: {json.dumps(spec)}" for n, spec in SUMO_CONTROLLERS.items())
    return experiment(tmp_path / "sumo_t.yaml", f"""
mode: tournament
scenarios: [{SUMO}]
controllers:
{ctrl}
seeds: {seeds}
trajectories: none
""")


def test_batch_tournament_rows_winners_and_table_match_arena_game(tmp_path):
    """2 controllers x 2 seeds x 2 side orders = 4 matches through `arena batch`: the same
    matches, winners and scores as each match run directly, and its table in the report."""
    exp = sumo_experiment(tmp_path)
    out = tmp_path / "out"
    proc = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "2"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows = read_results(out)
    assert len(rows) == 4
    expected = direct_matches(SUMO, SUMO_CONTROLLERS, [1, 2])
    assert len(expected) == 4

    def key(r):
        return tuple(r[k] for k in MATCH_KEYS)
    assert sorted(map(key, rows)) == sorted(map(key, expected))
    assert {(r["a"], r["b"]) for r in rows} == {("charger", "dodger"), ("dodger", "charger")}
    assert all(r["status"] in ("done", "timeout") for r in rows)
    header, table = tournament_table(expected)
    # printed at the end of the batch, and in report.md and summary.csv
    assert "tournament on sumo" in proc.stdout and "win_rate" in proc.stdout
    md = (out / "report.md").read_text()
    assert "## Tournament: sumo" in md
    for line in table:
        assert "| " + " | ".join(line) + " |" in md
    csv_lines = (out / "summary.csv").read_text().splitlines()
    assert csv_lines[0] == ",".join(("scenario",) + header)
    assert csv_lines[1:] == [",".join(("sumo",) + line) for line in table]
    # the results.csv names both players, their sides and the outcome of each match
    head = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert {"a", "b", "a_side", "b_side", "winner", "score_a", "score_b", "status", "seed"} <= set(head)
    # arena report DIR prints the same table again
    again = subprocess.run(ARENA + ["report", str(out), "--no-plots"], capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert all(line[0] in again.stdout for line in table)


def test_plan_expands_pairs_seeds_and_side_orders_onto_team_sides(tmp_path):
    """3 controllers: 3 pairs x 2 seeds x 2 orders = 12 matches; with teams the first team
    (file order) is side a and each controller drives every robot of its side."""
    duel(tmp_path / "teams.yaml", [("r0", "red"), ("r1", "blue"), ("r2", "red")])
    exp = load_experiment(experiment(tmp_path / "t.yaml", """
mode: tournament
scenarios: [teams.yaml]
controllers:
  x: {class: "controllers.basic_motion:Constant", params: {v: 0.1}}
  y: {class: "controllers.basic_motion:Constant", params: {v: 0.2}}
  z: {class: "controllers.basic_motion:Constant", params: {v: 0.3}}
seeds: [4, 5]
"""))
    cells = plan(exp)
    assert len(cells) == 12 and len({c.id for c in cells}) == 12
    assert [(c.seed, *c.match) for c in cells[:4]] == [(4, "x", "y"), (4, "y", "x"), (5, "x", "y"), (5, "y", "x")]
    assert {c.match for c in cells} == {(a, b) for a in "xyz" for b in "xyz" if a != b}
    for c in cells:
        v = {a: exp.controllers[a].params["v"] for a in c.match}
        a, b = c.match
        assert c.overrides["robots[0].controller"]["params"]["v"] == v[a]
        assert c.overrides["robots[2].controller"]["params"]["v"] == v[a]
        assert c.overrides["robots[1].controller"]["params"]["v"] == v[b]


def test_resume_after_a_kill_does_not_duplicate(tmp_path):
    duel(tmp_path / "duel.yaml", [("left", None), ("right", None)])
    exp = experiment(tmp_path / "slow.yaml", f"""
mode: tournament
scenarios: [duel.yaml]
controllers:
  slow: {{class: "{SLOW}:Slow", params: {{nap: 0.01}}}}
  slower: {{class: "{SLOW}:Slow", params: {{v: 0.2, nap: 0.012}}}}
seeds: 1-4
trajectories: none
""")
    out = tmp_path / "killed"
    proc = subprocess.Popen(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "1", "--no-report"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    jsonl = out / "results.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if jsonl.exists() and jsonl.read_text().count("\n") >= 2:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    partial = read_results(out)
    assert 2 <= len(partial) < 8, err
    resumed = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out), "--workers", "2", "--resume"],
                             capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(partial)} of 8 runs already recorded" in resumed.stdout
    ids = [json.loads(x)["id"] for x in jsonl.read_text().splitlines()]
    assert len(ids) == len(set(ids)) == 8
    rows = read_results(out)
    assert sorted((r["seed"], r["a"], r["b"]) for r in rows) == sorted(
        (s, a, b) for s in range(1, 5) for a, b in (("slow", "slower"), ("slower", "slow")))
    clean = tmp_path / "clean"
    run_batch(load_experiment(exp), clean, workers=2, quiet=True)
    strip = sorted((r["id"], r["winner"], r["score_a"], r["score_b"], r["status"]) for r in read_results(clean))
    assert sorted((r["id"], r["winner"], r["score_a"], r["score_b"], r["status"]) for r in rows) == strip
    md = (out / "report.md").read_text()
    assert "| slow | 8 |" in md and "| slower | 8 |" in md


@pytest.mark.parametrize("body, key, text", [
    ("mode: tournamnt\nscenarios: [duel.yaml]", "mode", "did you mean 'tournament'"),
    ("mode: tournament\nscenarios: [duel.yaml, solo.yaml]", "scenarios[1]", "two competitors"),
    ("mode: tournament\nscenarios: [nogame.yaml]", "scenarios[0]", "no game section"),
])
def test_bad_tournament_fails_before_any_run_with_file_and_key(tmp_path, body, key, text):
    duel(tmp_path / "duel.yaml", [("left", None), ("right", None)])
    duel(tmp_path / "solo.yaml", [("alone", None)])
    nogame = duel(tmp_path / "nogame.yaml", [("left", None), ("right", None)])
    nogame.write_text(nogame.read_text().split("game:")[0])
    exp = experiment(tmp_path / "bad.yaml", body + """
controllers: {p: "controllers.basic_motion:Constant", q: {class: "controllers.basic_motion:Constant", params: {v: 1}}}
""")
    with pytest.raises(ConfigError) as info:
        load_experiment(exp)
    assert info.value.file == str(exp) and info.value.key == key and text in str(info.value)
    out = tmp_path / "out"
    proc = subprocess.run(ARENA + ["batch", str(exp), "--out", str(out)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and f"{exp}:" in proc.stderr and key in proc.stderr
    assert not out.exists()


def test_one_controller_is_not_a_tournament(tmp_path):
    duel(tmp_path / "duel.yaml", [("left", None), ("right", None)])
    exp = experiment(tmp_path / "one.yaml", 'mode: tournament\nscenarios: [duel.yaml]\n'
                                            'controllers: {p: "controllers.basic_motion:Constant"}\n')
    with pytest.raises(ConfigError, match="at least two controllers") as info:
        load_experiment(exp)
    assert info.value.key == "controllers"


def test_shipped_sumo_tournament_plans_every_pair_both_sides():
    exp = load_experiment(ROOT / "worlds" / "experiments" / "sumo_tournament.yaml")
    n = len(exp.controllers)
    assert exp.mode == "tournament" and n >= 2
    cells = plan(exp)
    assert len(cells) == n * (n - 1) * len(exp.seeds)
    assert all(c.scenario == "sumo" for c in cells)


def test_a_match_whose_controller_raises_is_failed_not_a_draw(tmp_path):
    """The side that raised makes the whole match an `error` row, left out of the table."""
    duel(tmp_path / "duel.yaml", [("left", None), ("right", None)])
    exp = load_experiment(experiment(tmp_path / "raise.yaml", f"""
mode: tournament
scenarios: [duel.yaml]
controllers:
  ok: {{class: "controllers.basic_motion:Constant", params: {{v: 0.2}}}}
  ok2: {{class: "controllers.basic_motion:Constant", params: {{v: 0.3}}}}
  raiser: "{SLOW}:Raiser"
seeds: [1]
trajectories: none
"""))
    out = tmp_path / "out"
    outcome = run_batch(exp, out, workers=2, quiet=True)
    write_report(out, quiet=True)
    rows = {r["controller"]: r for r in outcome.rows}
    assert len(rows) == 6 and outcome.failed == 4
    for name, row in rows.items():
        assert (row["status"] == "error") == ("raiser" in name), row
        assert ("boom" in (row["error"] or "")) == ("raiser" in name)
    table = (out / "report.md").read_text().split("## Tournament: duel")[1].split("## Matches")[0]
    assert "| ok | 2 | 0 | 2 | 0 |" in table and "| raiser |" not in table   # two draws, no raiser line
    assert "4 matches failed" in table


def test_sweep_multiplies_the_matches_and_reaches_both_sides(tmp_path):
    duel(tmp_path / "duel.yaml", [("left", None), ("right", None)])
    exp = load_experiment(experiment(tmp_path / "sw.yaml", """
mode: tournament
scenarios: [duel.yaml]
controllers: {p: "controllers.basic_motion:Constant", q: "controllers.basic_motion:Constant"}
seeds: [1, 2]
sweep: {controller.params.v: [0.1, 0.4], max_time: [3, 4]}
"""))
    cells = plan(exp)
    assert len(cells) == 2 * 2 * 2 * 2 and len({c.id for c in cells}) == len(cells)
    for c in cells:
        sweep = dict(c.sweep)
        assert c.overrides["max_time"] == sweep["max_time"]
        assert {c.overrides[f"robots[{i}].controller"]["params"]["v"] for i in (0, 1)} == {sweep["controller.params.v"]}
