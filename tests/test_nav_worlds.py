"""The generated navigation worlds of worlds/nav/ (McGough §4.3-4.5)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import arena

REPO = Path(__file__).resolve().parent.parent
NAV = REPO / "worlds" / "nav"


def _generator():
    spec = importlib.util.spec_from_file_location("nav_generate", NAV / "generate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


GEN = _generator()
FILES = GEN.render_all()


def test_committed_files_equal_the_generator_output():
    """Every world (and the maze bitmap) is what worlds/nav/generate.py writes."""
    from PIL import Image
    import io
    for path, data in FILES.items():
        assert path.is_file(), f"{path} is missing: run python worlds/nav/generate.py"
        if path.suffix == ".png":   # compare pixels, not PNG encoder bytes
            got = np.asarray(Image.open(path))
            want = np.asarray(Image.open(io.BytesIO(data)))
            assert np.array_equal(got, want), path
        else:
            assert path.read_bytes() == data, f"{path} differs from the generator's output"


def test_generator_is_deterministic():
    assert GEN.render_all().keys() == FILES.keys()
    assert GEN.open_field(7) == GEN.open_field(7)
    assert GEN.open_field(7) != GEN.open_field(8)


@pytest.mark.parametrize("path", sorted(p for p in FILES if p.suffix == ".yaml" and p.parent == NAV),
                         ids=lambda p: p.stem)
def test_world_loads_and_documents_its_expectation(path):
    text = path.read_text()
    assert "McGough" in text and "Expected" in text, f"{path.name}: say which figure and what to expect"
    sim = arena.load(path)
    robot = sim.robots[0]
    assert robot.goal is not None and robot.controller is not None


def test_open_fields_have_convex_separated_obstacles():
    """§4.3.5 comparison fields: convex obstacles, gaps ≥ 0.6 m, start and goal free."""
    from shapely.geometry import Polygon
    for seed in range(1, GEN.N_OPEN + 1):
        sim = arena.load(NAV / f"open_{seed:02d}.yaml")
        polys = [Polygon(o.shape.points) for o in sim.scenario.world.obstacles]
        assert len(polys) >= 4
        for i, p in enumerate(polys):
            assert p.convex_hull.area - p.area < 1e-9
            for q in polys[i + 1:]:
                assert p.distance(q) >= 0.6 - 1e-9


def test_maze_has_an_island_next_to_the_start():
    """§4.5, Fig. 4.50: a wall component that does not touch the outer wall."""
    cells = GEN.maze_cells()
    # label 4-connected wall components
    h, w = cells.shape
    label = np.zeros((h, w), dtype=int)
    n = 0
    for y in range(h):
        for x in range(w):
            if cells[y, x] and not label[y, x]:
                n += 1
                stack = [(y, x)]
                label[y, x] = n
                while stack:
                    cy, cx = stack.pop()
                    for ny, nx in ((cy + 1, cx), (cy - 1, cx), (cy, cx + 1), (cy, cx - 1)):
                        if 0 <= ny < h and 0 <= nx < w and cells[ny, nx] and not label[ny, nx]:
                            label[ny, nx] = n
                            stack.append((ny, nx))
    border = set(label[0]) | set(label[-1]) | set(label[:, 0]) | set(label[:, -1])
    islands = set(range(1, n + 1)) - border
    assert islands, "the maze needs a wall block not joined to the outer wall"
    sim = arena.load(NAV / "maze.yaml")
    x, y, _ = sim.robots[0].pose
    iy = h - 1 - int(y / GEN.RES)
    ix = int(x / GEN.RES)
    above = label[max(0, iy - 12):iy, ix]     # the wall the robot faces (north)
    assert set(above[above > 0]) & islands
