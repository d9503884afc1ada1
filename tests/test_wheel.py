"""The distribution: the sdist holds what the tests need, the wheel installs only under
``arena`` with the shipped data, and an installed wheel works outside the checkout.

One slow test: it builds the sdist and, from it, the wheel (``python -m build``), installs the
wheel into a fresh venv in a temporary directory (dependencies from the pip cache or the
package index) and runs ``arena`` from a directory that is not the checkout.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from arena._version import __version__

REPO = Path(__file__).resolve().parent.parent

#: repository folders the sdist must hold whole (the tests read them)
SDIST_FOLDERS = ("arena", "controllers", "worlds", "robots", "assets", "tests", "examples", "benchmarks", "docs")


def _tracked(folder: str) -> list[str]:
    out = subprocess.run(["git", "-C", str(REPO), "ls-files", "--", folder], capture_output=True, text=True)
    return [line for line in out.stdout.splitlines() if line]


def _run(args: list, cwd: Path, env: dict, timeout: float = 900) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{' '.join(map(str, args))} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def dist(tmp_path_factory) -> Path:
    if importlib.util.find_spec("build") is None:
        pytest.skip("the 'build' package is not installed (pip install -e '.[dev]')")
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
    out = tmp_path_factory.mktemp("dist")
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    _run([sys.executable, "-m", "build", "--outdir", out, REPO], cwd=out, env=env)
    return out


def _version() -> str:
    return __version__


@pytest.mark.slow
def test_the_wheel_installs_and_runs_outside_the_checkout(dist, tmp_path):
    sdists, wheels = sorted(dist.glob("*.tar.gz")), sorted(dist.glob("*.whl"))
    assert len(sdists) == 1 and len(wheels) == 1
    assert wheels[0].name.startswith("arena_robotics-")

    # the sdist: every tracked file of the folders the tests read, the license, the build files
    with tarfile.open(sdists[0]) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    assert {"LICENSE", "pyproject.toml", "setup.py", "MANIFEST.in", "README.md", "Makefile"} <= names
    missing = [f for folder in SDIST_FOLDERS for f in _tracked(folder) if f not in names]
    assert not missing, f"the sdist lacks {missing[:10]}"

    # the wheel: one top-level package, the controllers and the data inside it
    with zipfile.ZipFile(wheels[0]) as whl:
        files = whl.namelist()
    tops = {f.split("/", 1)[0] for f in files}
    assert "arena" in tops and [t for t in tops if t != "arena"] == [f"arena_robotics-{_version()}.dist-info"]
    for needed in ("arena/controllers/bug2.py", "arena/worlds/demo.yaml", "arena/worlds/nav/open_01.yaml",
                   "arena/robots/nav_lidar.yaml", "arena/assets/maps/room.yaml", "arena/assets/maps/room.png",
                   "arena/worlds/experiments/bug_comparison.yaml"):
        assert needed in files, needed
    assert any(f.endswith(".dist-info/licenses/LICENSE") for f in files)
    assert not any("__pycache__" in f for f in files)

    # a fresh venv, outside the checkout
    venv = tmp_path / "venv"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env.update(SDL_VIDEODRIVER="dummy", MPLBACKEND="Agg", PYTHONWARNINGS="ignore")
    _run([sys.executable, "-m", "venv", venv], cwd=tmp_path, env=env)
    _run([venv / "bin" / "python", "-m", "pip", "install", "--quiet", wheels[0]], cwd=tmp_path, env=env)
    work = tmp_path / "work"
    work.mkdir()
    arena_cmd = venv / "bin" / "arena"

    run = _run([arena_cmd, "run", "demo", "--max-time", "5"], cwd=work, env=env)
    assert "demo  seed 1  t=5.00s" in run.stdout
    listed = _run([arena_cmd, "list", "robots"], cwd=work, env=env).stdout
    assert "nav_lidar" in listed and "diff_bump" in listed
    assert _run([arena_cmd, "--version"], cwd=work, env=env).stdout.startswith("arena ")
    (work / "mine.yaml").write_text("world: nav/open_01\nmax_time: 3\nrobots:\n"
                                    "  - {pose: [1, 5, 0], goal: [13, 5], model: nav_lidar, controller: tangent_bug}\n")
    mine = _run([arena_cmd, "run", "mine.yaml"], cwd=work, env=env).stdout
    assert "mine  seed 0  t=3.00s" in mine
    _run([arena_cmd, "init", "starter"], cwd=work, env=env)      # the starter files run as they are
    assert "reached_goal" in _run([arena_cmd, "run", "starter/scenario.yaml"], cwd=work, env=env).stdout
    old_style = _run([arena_cmd, "run", "worlds/nav/maze.yaml", "--max-time", "2"], cwd=work, env=env).stdout
    assert "maze" in old_style
    probe = _run([venv / "bin" / "python", "-c",
                  "import importlib.util, arena, arena.controllers.bug2 as b; "
                  "print(importlib.util.find_spec('controllers') is None, arena.__file__)"], cwd=work, env=env)
    no_top_level, where = probe.stdout.split()
    assert no_top_level == "True" and str(REPO) not in where
    missing = subprocess.run([str(arena_cmd), "run", "mine.yaml", "--set", "robots[0].model=nav_lidr"], cwd=work,
                             env=env, capture_output=True, text=True)
    assert missing.returncode == 2
    assert "did you mean 'nav_lidar'" in missing.stderr and str(work / "nav_lidr.yaml") in missing.stderr
    assert "pip install 'arena-robotics[view]'" in subprocess.run(
        [str(venv / "bin" / "python"), "-c", "from arena.config.resources import install_command as i; print(i('view'))"],
        cwd=work, env=env, capture_output=True, text=True).stdout
    shutil.rmtree(venv)
