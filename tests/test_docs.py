"""The documentation site: the key reference pages are generated from the registered schemas
(so every drive, sensor and shape and each of their keys is there), the command-line page
from the parser, and ``mkdocs build --strict`` passes (slow; needs the ``docs`` extra)."""

from __future__ import annotations

import importlib.util
import math
import os
import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

from arena.config.registry import BEHAVIORS, DRIVES, SENSORS, SHAPES
from arena.config.robot import robot_model_schema

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def pages() -> dict[str, str]:
    return runpy.run_path(str(REPO / "docs" / "reference" / "gen_pages.py"), run_name="gen_pages")["pages"]()


@pytest.mark.parametrize("registry, page", [(DRIVES, "drives"), (SENSORS, "sensors"), (SHAPES, "shapes"),
                                            (BEHAVIORS, "behaviors")])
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


# ------------------------------------------------------------------------------ the pages

def _markdown_pages() -> list[Path]:
    """The hand-written pages: the README and docs/ (not the generated bug-comparison report)."""
    return [REPO / "README.md", *sorted(p for p in (REPO / "docs").rglob("*.md") if "bug_comparison" not in p.parts)]


def _outside_code(text: str) -> str:
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


@pytest.mark.parametrize("page", _markdown_pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_no_page_repeats_a_heading_or_cites_files_outside_the_repository(page):
    text = _outside_code(page.read_text())
    headings = [h.strip().lower() for h in re.findall(r"^#{1,6} (.*)$", text, flags=re.M)]
    assert len(headings) == len(set(headings)), sorted(h for h in headings if headings.count(h) > 1)
    assert "DESIGN.md" not in text and "/work/" not in text


@pytest.mark.parametrize("page", _markdown_pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_resolves(page, pages):
    for target in re.findall(r"\]\(([^)\s]+)\)", _outside_code(page.read_text())):
        if target.startswith(("http://", "https://", "#", "mailto:")):
            continue
        path = (page.parent / target.split("#", 1)[0]).resolve()
        generated = path.relative_to(REPO / "docs").as_posix() in pages if path.is_relative_to(REPO / "docs") else False
        assert path.exists() or generated, (target, page)
        if page.parent != REPO:        # a site page links only inside the site
            assert path.is_relative_to(REPO / "docs"), (target, page)


def test_the_readme_is_a_front_page():
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) < 150
    assert text.index("make run") < text.index("make test") < text.index("\n## ")
    for page in ("docs/quickstart.md", "docs/tutorials/", "docs/architecture.md", "docs/guide/"):
        assert f"]({page}" in text, page


def test_the_readme_first_controller_reaches_its_goal(capsys, monkeypatch, tmp_path):
    block = re.search(r"## A first controller.*?```python\n(.*?)```", (REPO / "README.md").read_text(), flags=re.S)
    code = block.group(1)
    assert len(code.splitlines()) <= 20
    monkeypatch.chdir(tmp_path)          # shipped files by name, from any directory
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    status, seconds, _, metres, _ = capsys.readouterr().out.split()
    assert status == "reached_goal" and 0 < float(seconds) < 30 and float(metres) >= math.dist((1, 1), (5, 3)) - 0.1  # within goal_tolerance


def test_snippets_name_files_that_exist():
    for page in (REPO / "docs").rglob("*.md"):
        for name in re.findall(r'^--8<-- "([^"]+)"', page.read_text(), flags=re.M):
            assert (REPO / name).is_file(), (page, name)
