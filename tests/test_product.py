"""arena as a product: shipped files by short name, ``arena list``/``init``/``--version``, one
spelling and parser per shared option, the notebook API, the examples and the notebook.

The wheel itself (built, installed in a fresh venv outside the checkout, run from there) is
tests/test_wheel.py.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import arena
from arena.cli import build_parser, main
from arena.cli.listing import LISTS, listing
from arena.config import resources
from arena.config.registry import DRIVES, SENSORS
from arena.controller import controller_ref, load_controller, shipped_controllers
from arena.errors import ConfigError, ControllerError
from arena.geometry import angle_diff, wrap_angle

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = REPO / "examples"


# ------------------------------------------------------------------------------ short names

@pytest.mark.parametrize("kind", ["worlds", "robots", "maps", "experiments"])
def test_every_shipped_file_resolves_by_its_short_name(kind):
    names = resources.shipped_names(kind)
    assert names, kind
    for name in names:
        path = resources.resolve(name, kind, base_dir="/nonexistent")
        assert path.is_file() and path.resolve() == (resources.shipped_dir(kind) / f"{name}.yaml").resolve()


def test_shipped_folders_are_the_repository_ones_in_a_checkout():
    assert resources.shipped_dir("worlds") == REPO / "worlds"
    assert resources.shipped_dir("maps") == REPO / "assets" / "maps"
    assert "demo" in resources.shipped_names("worlds")
    assert not any(n.startswith("experiments/") for n in resources.shipped_names("worlds"))


def test_a_local_file_wins_over_a_shipped_one(tmp_path, diff_model):
    (tmp_path / "nav_lidar.yaml").write_text(json.dumps(diff_model()))
    assert resources.resolve("nav_lidar", "robots", tmp_path) == tmp_path / "nav_lidar.yaml"
    assert resources.resolve("nav_lidar.yaml", "robots", tmp_path) == tmp_path / "nav_lidar.yaml"
    other = tmp_path / "elsewhere"
    other.mkdir()
    assert resources.resolve("nav_lidar", "robots", other) == resources.shipped_dir("robots") / "nav_lidar.yaml"


def test_a_repository_style_path_is_found_from_anywhere(tmp_path):
    assert resources.resolve("worlds/demo.yaml", "worlds", tmp_path) == resources.data_root() / "worlds/demo.yaml"
    assert resources.resolve("robots/nav_lidar.yaml", "robots", tmp_path).name == "nav_lidar.yaml"


def test_parent_and_absolute_paths_are_never_looked_up_among_the_shipped(tmp_path):
    with pytest.raises(ConfigError) as info:
        resources.resolve("../robots/nav_lidar.yaml", "robots", tmp_path / "sub", file="s.yaml", key="robots[0].model")
    assert str(resources.shipped_dir("robots")) not in info.value.message
    with pytest.raises(ConfigError) as info:
        resources.resolve(str(tmp_path / "gone.yaml"), "worlds")
    assert str(info.value) == f"{tmp_path / 'gone.yaml'}: file not found"


def test_not_found_says_where_it_looked_and_suggests_a_name(write_yaml, tmp_path):
    path = write_yaml("s.yaml", "world: {size: [4, 3]}\nrobots:\n  - pose: [1, 1, 0]\n    model: nav_lidr\n")
    with pytest.raises(ConfigError) as info:
        arena.load(path)
    err = info.value
    assert (err.file, err.line, err.key) == (str(path), 4, "robots[0].model")
    for looked in (tmp_path / "nav_lidr", tmp_path / "nav_lidr.yaml", resources.shipped_dir("robots") / "nav_lidr.yaml"):
        assert str(looked) in err.message
    assert "did you mean 'nav_lidar'?" in err.message and "arena list robots" in err.message


def test_a_scenario_names_shipped_world_model_map_and_controller_by_short_name(write_yaml):
    path = write_yaml("s.yaml", """
world: nav/open_01
robots:
  - {name: a, pose: [1, 5, 0], goal: [13, 5], model: nav_lidar, controller: tangent_bug}
""")
    sim = arena.load(path)
    assert sim.world.size == (14.0, 10.0) and len(sim.world.static_polygons) == 9
    assert type(sim.robot("a").controller).__name__ == "TangentBug"
    assert [s.name for s in sim.robot("a").sensors] == ["bump", "lidar", "pose"]
    room = arena.load({"world": {"size": [8, 6], "map": "room"}})
    assert room.world.bitmap is not None and room.world.bitmap.resolution == pytest.approx(0.05)


def test_an_override_may_name_a_shipped_model(repo):
    sim = arena.load("nav/easy", overrides={"robots[0].model": "nav_lidar"})
    assert "lidar" in [s.name for s in sim.robots[0].sensors]


def test_load_takes_a_short_name_a_path_text_a_dict_and_a_spec(repo):
    by_name = arena.load("demo", overrides={"max_time": 0.5}).run()
    by_path = arena.load(repo / "worlds" / "demo.yaml", overrides={"max_time": 0.5}).run()
    text = (repo / "worlds" / "demo.yaml").read_text().replace("../robots/nav_bump.yaml", "nav_bump")
    by_text = arena.load(text, overrides={"max_time": 0.5}).run()
    spec = arena.load("demo").scenario
    by_dict = arena.load(spec.to_dict(), overrides={"max_time": 0.5}).run()
    for other in (by_path, by_text, by_dict):
        assert np.array_equal(other.robots["r1"].trajectory, by_name.robots["r1"].trajectory)
    assert arena.load(spec).scenario is spec
    with pytest.raises(TypeError):
        arena.load(42)


# ------------------------------------------------------------------------------ controllers

def test_controller_short_names_and_the_old_repository_module_names():
    assert controller_ref("bug2") == "arena.controllers.bug2:Bug2"
    assert type(load_controller("controllers.bug2:Bug2")).__module__ == "arena.controllers.bug2"
    assert type(load_controller("games:SumoCharger", {"center": [0, 0], "ring_radius": 1})).__name__ == "SumoCharger"
    names = shipped_controllers()
    assert {"bug1", "bug2", "tangent_bug", "wavefront", "basic_motion:Figure8"} <= set(names)
    for name, cls in names.items():    # every listed name loads the class it lists
        assert cls.__module__.startswith("arena.controllers.")
        assert controller_ref(name).partition(":")[0] == cls.__module__ or ":" in name


def test_an_unknown_controller_short_name_suggests_one():
    with pytest.raises(ControllerError, match=r"no shipped controller 'bugg2' \(did you mean 'bug2'\?\)"):
        load_controller("bugg2")


class _Forward(arena.Controller):
    def __init__(self, v: float = 0.3) -> None:
        self.v = v
        self.steps = 0

    def step(self, obs):
        self.steps += 1
        return arena.Twist(self.v)


def _python_scenario(controller=None) -> dict:
    robot = {"name": "r1", "pose": (1.0, 1.5, 0.0), "model": "nav_bump"}
    if controller is not None:
        robot["controller"] = controller
    return {"max_time": 1.0, "world": {"size": [4, 3]}, "robots": [robot]}


@pytest.mark.parametrize("make", [
    lambda: _Forward(),                                   # an object: used as it is
    lambda: _Forward,                                     # a class: built with params
    lambda: {"class": _Forward, "params": {"v": 0.3}},
    lambda: (lambda obs: arena.Twist(0.3)),               # a function step(obs)
])
def test_python_built_configs_take_controller_objects_classes_and_functions(make):
    controller = make()
    sim = arena.load(_python_scenario(controller))
    if isinstance(controller, arena.Controller):
        assert sim.robot("r1").controller is controller
    result = sim.run()
    assert result.robots["r1"].final_pose[0] == pytest.approx(1.3, abs=0.05)
    if isinstance(controller, arena.Controller):
        assert controller.steps == 100


def test_a_python_controller_writes_back_as_its_import_name():
    spec = arena.load(_python_scenario(_Forward)).scenario
    assert spec.to_dict()["robots"][0]["controller"] == f"{__name__}:_Forward"


def test_a_controller_object_refuses_params():
    with pytest.raises(ConfigError, match="takes no params"):
        arena.load(_python_scenario({"class": _Forward(), "params": {"v": 1}}))


def test_attach_controller_by_name_with_any_form():
    sim = arena.load(_python_scenario())
    forward = sim.attach_controller("r1", _Forward, params={"v": 0.2})
    assert sim.robot("r1").controller is forward and forward.v == 0.2
    sim.run()
    assert sim.robot("r1").pose[0] == pytest.approx(1.2, abs=0.05)
    assert sim.observation("r1")["pose"][0] == pytest.approx(sim.robot("r1").pose[0], abs=1e-6)


# ------------------------------------------------------------------------------ angles

@pytest.mark.parametrize("seed", range(5))
def test_wrap_angle_on_arrays_equals_wrapping_each_element(seed):
    values = np.random.default_rng(seed).uniform(-50, 50, size=200)
    values[:4] = [-math.pi, math.pi, 3 * math.pi, 0.0]
    wrapped = wrap_angle(values)
    assert wrapped.shape == values.shape
    assert np.array_equal(wrapped, [wrap_angle(float(v)) for v in values])   # bit for bit
    assert np.all((wrapped > -math.pi) & (wrapped <= math.pi))
    assert np.allclose(np.cos(wrapped), np.cos(values)) and np.allclose(np.sin(wrapped), np.sin(values))
    assert wrap_angle(values.reshape(20, 10)).shape == (20, 10)
    assert isinstance(wrap_angle(np.float64(4.0)), float) and isinstance(wrap_angle(4), float)


def test_angle_diff_is_the_short_way_round():
    assert angle_diff(math.radians(10), math.radians(350)) == pytest.approx(math.radians(20))
    a = np.array([0.1, 3.1, -3.1])
    assert np.allclose(angle_diff(a, -a), wrap_angle(2 * a))


# ------------------------------------------------------------------------------ the command line

def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def test_every_option_of_every_command_has_help():
    parser = build_parser()
    missing = []
    for name, sub in {"arena": parser, **_subparsers(parser)}.items():
        for action in sub._actions:
            if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
                continue
            if action.help is argparse.SUPPRESS:      # a hidden old spelling
                continue
            if not (action.help or "").strip():
                missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")
    assert not missing, "options without help: " + ", ".join(missing)


def test_shared_options_have_one_spelling_and_one_parser():
    seen: dict[str, tuple] = {}
    clashes = []
    for name, sub in _subparsers(build_parser()).items():
        for action in sub._actions:
            for option in action.option_strings:
                if option in ("-h", "--help"):
                    continue
                parse = (type(action).__name__, getattr(action.type, "__qualname__", action.type), action.nargs)
                if option in seen and seen[option][0] != parse:
                    clashes.append(f"{option}: {name} {parse} vs {seen[option][1]} {seen[option][0]}")
                seen.setdefault(option, (parse, name))
    assert not clashes, "\n".join(clashes)
    assert "--processes" in seen and "--workers" in seen


@pytest.mark.parametrize("words, seeds", [(["1-10"], list(range(1, 11))), (["1,3,5"], [1, 3, 5]),
                                          (["1", "2", "3"], [1, 2, 3]), (["0-2,7", "9"], [0, 1, 2, 7, 9])])
@pytest.mark.parametrize("command", [["compare", "x.yaml", "--controllers", "bug2"], ["tournament", "x.yaml"],
                                     ["batch", "x.yaml"]])
def test_seeds_are_written_the_same_way_everywhere(command, words, seeds):
    args = build_parser().parse_args([*command, "--seeds", *words])
    assert args.seeds == seeds


@pytest.mark.parametrize("bad", ["3-1", "a", "-1", "1,1"])
def test_bad_seeds_name_the_option(bad, capsys):
    with pytest.raises(SystemExit) as info:
        build_parser().parse_args(["compare", "x.yaml", "--controllers", "bug2", "--seeds", bad])
    assert info.value.code == 2
    assert "argument --seeds" in capsys.readouterr().err


def test_old_processes_spelling_is_workers():
    assert build_parser().parse_args(["batch", "x.yaml", "--processes", "3"]).workers == 3


def test_bare_arena_prints_help_and_version(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "usage: arena" in out and "arena run demo" in out
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0 and capsys.readouterr().out.strip() == f"arena {arena.__version__}"


@pytest.mark.parametrize("kind", list(LISTS))
def test_list_names_everything_with_a_description(kind, capsys):
    rows = listing(kind)
    assert rows and all(name and text for name, text in rows), [r for r in rows if not r[1]]
    assert main(["list", kind]) == 0
    out = capsys.readouterr().out
    for name, _ in rows:
        assert name in out
    if kind == "drives":
        assert [n for n, _ in rows] == DRIVES.names()
    if kind == "sensors":
        assert [n for n, _ in rows] == SENSORS.names()
    if kind == "robots":
        assert set(n for n, _ in rows) == {p.stem for p in (REPO / "robots").glob("*.yaml")}


def test_list_without_a_kind_counts_each(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert f"robots       {len(listing('robots'))}" in out


def test_init_writes_files_that_run_as_they_are(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["init", "mine"]) == 0
    assert sorted(p.name for p in (tmp_path / "mine").iterdir()) == ["my_controller.py", "robot.yaml", "scenario.yaml"]
    assert main(["run", "mine/scenario.yaml", "--out", "mine/result.json"]) == 0
    result = json.loads((tmp_path / "mine" / "result.json").read_text())
    assert result["robots"]["r1"]["status"] == "reached_goal"
    assert result["robots"]["r1"]["collisions"] == 0
    capsys.readouterr()
    assert main(["init", "mine"]) == 2                              # never overwrites
    assert "--force" in capsys.readouterr().err
    assert main(["init", "mine", "--force"]) == 0


@pytest.mark.parametrize("seed", range(4))
def test_the_starter_controller_goes_round_obstacles_it_was_not_written_for(seed, tmp_path):
    """The starter world with its wall moved and resized at random: the robot still arrives."""
    from arena.cli.init import write_starter
    write_starter(tmp_path)
    rng = np.random.default_rng(seed)
    wall = {"type": "rect", "center": [float(rng.uniform(3, 5)), float(rng.uniform(1.5, 3.5))],
            "size": [float(rng.uniform(0.3, 1.0)), float(rng.uniform(0.8, 2.2))]}
    result = arena.load(tmp_path / "scenario.yaml", overrides={"world.obstacles[0]": wall}).run()
    assert result.robots["r1"].status == "reached_goal", wall


def test_compare_errors_name_the_command_line(capsys, tmp_path):
    assert main(["compare", "nav/nope", "--controllers", "bug2", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "<" not in err and "SCENARIO [0]: scenario file not found: " in err
    assert main(["compare", "nav/easy", "--controllers", "bugg2", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "<" not in err and "--controllers bugg2" in err and "did you mean 'bug2'" in err
    assert main(["compare", "nav/easy", "--controllers", "bug2", "--model", "nav_lidr",
                 "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "<" not in err and "--model: robot model file not found" in err


def test_tournament_contestant_errors_name_the_option(capsys, tmp_path):
    assert main(["tournament", "games/sumo", "-c", "a={class: [", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "<--controller" not in err and err.startswith("arena: error: --controller a: ")


def test_quiet_batch_still_says_where_the_results_went(capsys, tmp_path):
    out = tmp_path / "o"
    assert main(["compare", "nav/free", "--controllers", "goto_pid", "--workers", "1", "--quiet",
                 "--max-time", "5", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.strip() == f"report: {out / 'report.md'}"
    assert (out / "report.md").is_file()


def test_view_without_a_window_driver_says_so_and_exits_2(monkeypatch, capsys):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    assert main(["view", "demo"]) == 2
    err = capsys.readouterr().err
    assert "SDL_VIDEODRIVER=dummy" in err and "--screenshot" in err


def test_install_hint_matches_how_arena_is_installed(monkeypatch, tmp_path):
    monkeypatch.chdir(REPO)
    assert resources.install_command("view") == "pip install -e '.[view]'"      # this checkout
    monkeypatch.chdir(tmp_path)
    assert resources.install_command("view") == f"pip install -e '{REPO}[view]'"
    monkeypatch.setattr(resources, "data_root", resources.package_dir)          # as in a wheel
    assert resources.install_command("view") == "pip install 'arena-robotics[view]'"


# ------------------------------------------------------------------------------ examples

def _example(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_every_example_has_main_and_a_main_guard():
    for path in EXAMPLES.glob("*.py"):
        text = path.read_text()
        assert "def main(" in text and 'if __name__ == "__main__":' in text, path.name


def test_example_first_controller(capsys):
    result = _example("first_controller").main()
    assert result.robots["r1"].status == "reached_goal"


@pytest.mark.parametrize("world", ["nav/open_01", "nav/open_14", "nav/comb_5"])
def test_example_lidar_controller(world, capsys):
    result = _example("lidar_controller").main(world)
    assert result.robots["r1"].status == "reached_goal" and result.robots["r1"].collisions == 0


def test_example_batch_comparison(tmp_path, capsys):
    rows = _example("batch_comparison").main(str(tmp_path / "out"), workers=1)
    assert len(rows) == 8 and all(r["status"] == "reached_goal" for r in rows)
    assert (tmp_path / "out" / "report.md").is_file()
    bug1 = [r["metrics"]["path_length"] for r in rows if r["controller"] == "bug1"]
    bug2 = [r["metrics"]["path_length"] for r in rows if r["controller"] == "bug2"]
    assert sum(bug1) > sum(bug2)    # McGough §4.3: Bug 1 circumnavigates every obstacle it meets


def test_example_game(capsys):
    shipped, yours = _example("game").main()
    for result in (shipped, yours):
        assert result.ranking and set(result.scores) == {"east", "west"}


def test_example_gym_loop(capsys):
    pytest.importorskip("gymnasium")
    gains, best = _example("gym_loop").main(candidates=3)
    assert best > 5.0      # metres of progress towards the goal 10 m away


def test_quickstart_notebook_runs(monkeypatch, tmp_path):
    """Every code cell of examples/quickstart.ipynb, in order, in one namespace (as a kernel would)."""
    monkeypatch.chdir(tmp_path)
    notebook = json.loads((EXAMPLES / "quickstart.ipynb").read_text())
    assert notebook["nbformat"] == 4
    cells = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    assert len(cells) >= 5 and all(not c["outputs"] for c in cells)     # stored without outputs
    namespace: dict = {}
    for i, cell in enumerate(cells):
        exec(compile("".join(cell["source"]), f"quickstart.ipynb[{i}]", "exec"), namespace)
    assert namespace["result"].robots["r1"].status == "reached_goal"
    assert namespace["sim"].robots[0].status == "reached_goal"
