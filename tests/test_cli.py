"""The ``arena`` command line: exit codes 0 / 1 / 2 (DESIGN §3), --help everywhere, --plot."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from arena.cli import build_parser, main


@pytest.fixture
def scenario(write_yaml, diff_model) -> Path:
    doc = {"name": "cli", "max_time": 2.0, "world": {"size": [4, 3]},
           "robots": [{"name": "r1", "pose": [1, 1, 0], "goal": [3.5, 2.5], "model": diff_model(),
                       "controller": {"class": "controllers.basic_motion:Constant", "params": {"v": 0.4}}}]}
    return write_yaml("s.yaml", doc)


@pytest.fixture
def raising(write_yaml, diff_model) -> Path:
    write_yaml("boom.py", "import arena\n\ndef step(obs):\n    raise RuntimeError('boom at %.2f' % obs.t)\n")
    doc = {"max_time": 1.0, "world": {"size": [4, 3]}, "robots": [
        {"name": "bad", "pose": [1, 1, 0], "model": diff_model(), "controller": "boom.py:step"},
        {"name": "ok", "pose": [3, 2, 0], "model": diff_model()}]}
    return write_yaml("raise.yaml", doc)


def test_run_exits_0_and_prints_a_summary(scenario, capsys, tmp_path):
    out = tmp_path / "out/res.json"
    assert main(["run", str(scenario), "--out", str(out), "--seed", "4"]) == 0
    text = capsys.readouterr().out
    assert "cli  seed 4" in text and "r1" in text and "timeout" in text
    data = json.loads(out.read_text())
    assert data["seed"] == 4 and data["robots"]["r1"]["status"] == "timeout"
    assert data["robots"]["r1"]["trajectory_file"] == "res.trajectories.csv"
    assert (tmp_path / "out/res.trajectories.csv").read_text().startswith("robot,t,x,y,theta\n")


def test_run_max_time_and_set(scenario, capsys, tmp_path):
    out = tmp_path / "res.json"
    assert main(["run", str(scenario), "--max-time", "0.5", "--set", "robots[0].pose=[2, 2, 90]",
                 "--set", "robots.r1.controller.params.v=0.2", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["sim_time"] == 0.5
    x, y, th = data["robots"]["r1"]["final_pose"]
    assert x == pytest.approx(2.0, abs=1e-6) and y == pytest.approx(2.0 + 0.2 * 0.5, abs=0.01)



def test_set_a_robot_model_to_a_file_as_the_scenario_would(scenario, write_yaml, diff_model, tmp_path, capsys):
    """``--set robots[0].model=models/m.yaml`` reads the file, relative to the scenario as the
    same path written in it would be (McGough's exercises swap robots this way)."""
    write_yaml("models/m.yaml", diff_model(max_wheel_speed=4.0))
    out = tmp_path / "res.json"
    assert main(["run", str(scenario), "--max-time", "1", "--set", "robots[0].model=models/m.yaml",
                 "--set", "robots[0].controller.params.v=1.0", "--out", str(out)]) == 0
    x = json.loads(out.read_text())["robots"]["r1"]["final_pose"][0]
    assert x == pytest.approx(1.0 + 4.0 * 0.05, abs=0.02)     # capped by the file's wheel speed
    assert main(["run", str(scenario), "--max-time", "1", "--set", "robots[0].model=models/none.yaml"]) == 2
    assert "models/none.yaml" in capsys.readouterr().err


def test_the_summary_wraps_headings(write_yaml, diff_model, tmp_path, capsys):
    """A robot that spins 2.6 turns ends at 2.6 * 360° = 936°: printed as -144°, kept whole in JSON."""
    doc = {"max_time": 2.0, "world": {"size": [4, 3]},
           "robots": [{"name": "r1", "pose": [2, 1.5, 0], "model": diff_model(),
                       "controller": {"class": "controllers.basic_motion:Constant",
                                      "params": {"omega": 2.6 * math.pi}}}]}
    out = tmp_path / "spin.json"
    assert main(["run", str(write_yaml("spin.yaml", doc)), "--out", str(out)]) == 0
    theta = json.loads(out.read_text())["robots"]["r1"]["final_pose"][2]
    assert theta > 2 * math.pi
    wrapped = math.degrees(math.atan2(math.sin(theta), math.cos(theta)))
    assert -180 < wrapped < 0 and f"{wrapped:.0f}°)" in capsys.readouterr().out

def test_run_exits_1_when_a_controller_raised(raising, capsys):
    assert main(["run", str(raising)]) == 1
    captured = capsys.readouterr()
    assert "error" in captured.out and "timeout" in captured.out     # the other robot went on
    assert "controller of bad raised in step(): RuntimeError: boom at 0.00" in captured.err


@pytest.mark.parametrize("args, message", [
    (["run", "{dir}/missing.yaml"], "file not found"),
    (["run", "{dir}/bad.yaml"], "did you mean 'max_time'?"),
    (["run", "{dir}/s.yaml", "--set", "robots[0].pose"], "expected key.path=value"),
    (["run", "{dir}/s.yaml", "--set", "robots[7].pose=[1, 1, 0]"], "no item '7'"),
    (["run", "{dir}/s.yaml", "--set", "robots[0].controller.class=nosuch_mod:X"], "cannot import"),
], ids=["missing", "unknown-key", "set-syntax", "set-index", "controller"])
def test_run_exits_2_on_bad_input(scenario, write_yaml, tmp_path, capsys, args, message):
    write_yaml("bad.yaml", "max_tim: 3\nworld: {size: [4, 3]}\n")
    assert main([a.format(dir=tmp_path) for a in args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("arena: error: ") and message in err
    assert args[1].format(dir=tmp_path) in err                      # names the file
    assert len(err.strip().splitlines()) <= 2                        # one or two lines


@pytest.mark.parametrize("option", ["--max-time", "--wall-limit"])
@pytest.mark.parametrize("value", ["0", "-1", "inf", "nan", "abc"])
def test_seconds_options_take_a_finite_positive_number(scenario, capsys, option, value):
    with pytest.raises(SystemExit) as exit_info:
        main(["run", str(scenario), option, value])
    assert exit_info.value.code == 2
    assert f"argument {option}: expected a number of seconds > 0, got {value!r}" in capsys.readouterr().err


def test_validate_exit_codes(scenario, write_yaml, repo, capsys):
    bad = write_yaml("bad.yaml", "world: {size: [4, -3]}\n")
    model = repo / "robots/diff_bump.yaml"
    assert main(["validate", str(scenario), str(model)]) == 0
    assert capsys.readouterr().out.count("ok ") == 2
    assert main(["validate", str(scenario), str(bad)]) == 2
    out = capsys.readouterr().out
    assert f"ok     {scenario}" in out and f"error  {bad}:1: world.size[1]" in out
    assert main(["validate", str(repo / "worlds/bitmap_room.yaml"), str(repo / "worlds/demo.yaml")]) == 0


def test_validate_a_bad_robot_model(write_yaml, capsys):
    model = write_yaml("robots/m.yaml", "shape: {type: circle, radius: 0.1}\n"
                                        "drive: {type: differential, wheel_radius: 0.05}\n")
    assert main(["validate", str(model)]) == 2
    assert "drive: missing required key 'axle_half_length'" in capsys.readouterr().out


def test_run_plot_writes_a_png(scenario, tmp_path, capsys):
    picture = tmp_path / "pics/run.png"
    assert main(["run", str(scenario), "--plot", str(picture)]) == 0
    data = picture.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def _commands() -> list[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sorted(sub.choices)


@pytest.mark.parametrize("command", [None, *_commands()])
def test_help_on_every_command(command, capsys):
    with pytest.raises(SystemExit) as info:
        main(([command] if command else []) + ["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: arena" + (f" {command}" if command else ""))


def test_core_commands_exist():
    assert {"run", "validate", "bench"} <= set(_commands())


def test_console_script_runs_the_bitmap_room(repo, tmp_path):
    """The shipped bitmap world runs end to end through the installed `arena` entry point."""
    exe = Path(sys.executable).with_name("arena")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "arena.cli"]
    out = tmp_path / "room.json"
    proc = subprocess.run(cmd + ["run", str(repo / "worlds/bitmap_room.yaml"), "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(out.read_text())
    assert data["robots"]["r1"]["status"] == "reached_goal"
    assert data["robots"]["r1"]["collisions"] == 0


def _doc_block(text: str, lang: str, contains: str) -> str:
    import re
    for block in re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S):
        if contains in block:
            return block
    raise AssertionError(f"no {lang} block with {contains!r}")


def test_guide_controller_example_runs_as_documented(repo, tmp_path, capsys):
    """The guide's controller example gives the output printed there."""
    doc = (repo / "docs" / "guide" / "scenarios.md").read_text()
    (tmp_path / "worlds").mkdir()
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots/diff_bump.yaml").write_text((repo / "robots/diff_bump.yaml").read_text())
    (tmp_path / "worlds/my_bot.py").write_text(_doc_block(doc, "python", "class GoToGoal"))
    (tmp_path / "worlds/go.yaml").write_text(_doc_block(doc, "yaml", "# go.yaml"))
    expected = _doc_block(doc, "text", "$ arena run go.yaml").splitlines()
    assert main(["run", str(tmp_path / "worlds/go.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split("wall")[0] == expected[1].split("wall")[0]
    assert [line.split() for line in out[1:4]] == [line.split() for line in expected[2:5]]
