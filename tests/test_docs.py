"""The documentation site: the key reference pages are generated from the registered schemas
(so every drive, sensor and shape and each of their keys is there), the command-line page
from the parser, and ``mkdocs build --strict`` passes (slow; needs the ``docs`` extra)."""

from __future__ import annotations

import importlib.util
import os
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

from arena.config.registry import DRIVES, SENSORS, SHAPES
from arena.config.robot import robot_model_schema

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def pages() -> dict[str, str]:
    return runpy.run_path(str(REPO / "docs" / "reference" / "gen_pages.py"), run_name="gen_pages")["pages"]()


@pytest.mark.parametrize("registry, page", [(DRIVES, "drives"), (SENSORS, "sensors"), (SHAPES, "shapes")])
def test_every_registered_type_and_key_is_on_its_page(pages, registry, page):
    text = pages[f"reference/keys/{page}.md"]
    for name in registry.names():
        assert f"## `{name}`" in text
        section = text.split(f"## `{name}`", 1)[1].split("\n## ", 1)[0]
        for key in (registry.schemas().get(name).fields if registry.schemas().get(name) else ()):
            assert f"| `{key}` |" in section, (name, key)


def test_model_and_cli_pages_follow_the_code(pages):
    robot = pages["reference/keys/robot.md"]
    for key in robot_model_schema().spec.fields:
        assert f"| `{key}` |" in robot
    cli = pages["reference/cli.md"]
    for command in ("run", "list", "init", "compare", "tournament", "batch", "view"):
        assert f"## `arena {command}`" in cli
    assert "--seeds SEEDS [SEEDS ...]" in cli


def test_every_page_in_the_nav_exists_or_is_generated(pages):
    import yaml

    # the nav only: the rest of mkdocs.yml may hold tags plain YAML does not read
    nav = yaml.safe_load("nav:" + (REPO / "mkdocs.yml").read_text().split("\nnav:", 1)[1])["nav"]

    def paths(items):
        for item in items:
            for value in item.values():
                yield from (paths(value) if isinstance(value, list) else [value])

    for path in paths(nav):
        assert (REPO / "docs" / path).is_file() or path in pages, path


@pytest.mark.slow
def test_the_site_builds_strictly(tmp_path):
    if importlib.util.find_spec("mkdocs") is None or importlib.util.find_spec("mkdocstrings") is None:
        pytest.skip("the docs extra is not installed (pip install -e '.[docs]')")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1", "DISABLE_MKDOCS_2_WARNING": "true"}
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(tmp_path / "site")],
                          cwd=REPO, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "site" / "reference" / "keys" / "sensors" / "index.html").is_file()
    assert not (tmp_path / "site" / "reference" / "gen_pages.py").exists()
