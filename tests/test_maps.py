"""Bitmap maps in ROS map_server semantics (DESIGN §4; McGough §3.14: white free, dark occupied).

Each test builds a tiny PNG in tmp_path whose occupied cells and world segments are
known by hand.
"""

from __future__ import annotations

import numpy as np

from arena.config.schema import Ctx
from arena.config.maps import MAP_SCHEMA, load_bitmap_map
from arena.grid import OccupancyGrid, grid_boundary_segments, grid_rectangles

FREE, BLACK = 254, 0


def _load(write_png, write_yaml, pixels, **keys):
    write_png("m.png", np.asarray(pixels, dtype=np.uint8))
    path = write_yaml("m.yaml", {"image": "m.png", "resolution": keys.pop("resolution", 1.0), **keys})
    return load_bitmap_map(path, Ctx())


def _segment_set(segs: np.ndarray) -> set[tuple[float, ...]]:
    """Segments as undirected, rounded tuples (independent of direction and order)."""
    out = set()
    for x0, y0, x1, y1 in np.round(segs, 9).tolist():
        out.add(tuple(sorted([(x0, y0), (x1, y1)])))
    return out


def test_threshold_boundaries_follow_map_server(write_png, write_yaml):
    """p = (255 − v)/255; free iff p < free_thresh, occupied iff p > occupied_thresh, else
    unknown, which arena treats as occupied (strict comparisons, as map_server)."""
    values = [0, 89, 90, 150, 204, 205, 206, 230, 254, 255]
    grid = _load(write_png, write_yaml, [values])
    p = (255 - np.array(values)) / 255
    assert grid.cells[0].tolist() == (p >= 0.196).tolist()
    assert grid.cells[0].tolist() == [True] * 6 + [False] * 4   # 205 -> p = 0.19608: unknown
    strict = _load(write_png, write_yaml, [values], free_thresh=0.05, occupied_thresh=0.9)
    assert strict.cells[0].tolist() == (p >= 0.05).tolist()
    assert strict.cells[0].tolist() == [True] * 8 + [False] * 2


def test_negate_inverts_the_occupancy(write_png, write_yaml):
    """negate: 1 gives p = v/255 (black free, white occupied)."""
    values = [[0, 30, 128, 254]]
    plain = _load(write_png, write_yaml, values)
    negated = _load(write_png, write_yaml, values, negate=1)
    assert plain.cells[0].tolist() == [True, True, True, False]
    assert negated.cells[0].tolist() == [False, False, True, True]


def test_row_zero_is_the_top_and_origin_is_the_lower_left_pixel(write_png, write_yaml):
    """Image row 0 is the largest y; origin is the world position of the lower-left pixel."""
    pixels = np.full((3, 4), FREE)
    pixels[0, 0] = BLACK          # top-left pixel
    pixels[2, 3] = BLACK          # bottom-right pixel
    grid = _load(write_png, write_yaml, pixels, resolution=0.5, origin=[1.0, 2.0, 0.0])
    assert grid.shape == (3, 4)
    assert grid.extent == (1.0, 3.0, 2.0, 3.5)
    assert np.argwhere(grid.cells).tolist() == [[0, 3], [2, 0]]   # grid row 0 = bottom
    assert grid.is_occupied_xy(1.25, 3.25) and grid.is_occupied_xy(2.75, 2.25)
    assert not grid.is_occupied_xy(1.25, 2.25) and not grid.is_occupied_xy(2.75, 3.25)
    assert grid.is_occupied_xy(0.9, 2.5)            # outside the image counts as occupied
    assert grid.cell_of(1.25, 3.25) == (2, 0)
    assert grid.center_of(2, 0) == (1.25, 3.25)
    segs = _segment_set(grid_boundary_segments(grid))
    square = lambda x0, y0, s: {((x0, y0), (x0 + s, y0)), ((x0, y0 + s), (x0 + s, y0 + s)),
                                ((x0, y0), (x0, y0 + s)), ((x0 + s, y0), (x0 + s, y0 + s))}
    assert segs == square(1.0, 3.0, 0.5) | square(2.5, 2.0, 0.5)


def test_a_straight_wall_is_one_long_segment_per_face(write_png, write_yaml):
    """Collinear pixel edges merge; a 1-pixel wall of 5 pixels has 4 faces."""
    pixels = np.full((5, 7), FREE)
    pixels[1:6, 3] = BLACK   # a vertical wall, column 3, rows 1-4 (touches the bottom edge)
    grid = _load(write_png, write_yaml, pixels, resolution=0.1)
    segs = _segment_set(grid_boundary_segments(grid))
    assert segs == {((0.3, 0.0), (0.3, 0.4)), ((0.4, 0.0), (0.4, 0.4)),
                    ((0.3, 0.0), (0.4, 0.0)), ((0.3, 0.4), (0.4, 0.4))}
    assert grid_rectangles(grid.cells).tolist() == [[3, 0, 4, 4]]


def test_grid_rectangles_cover_exactly_the_occupied_cells():
    """The physics boxes cover every occupied cell once and no free cell."""
    rng = np.random.default_rng(4)
    cells = rng.random((23, 31)) < 0.35
    cover = np.zeros(cells.shape, dtype=int)
    for ix0, iy0, ix1, iy1 in grid_rectangles(cells).tolist():
        cover[iy0:iy1, ix0:ix1] += 1
    assert (cover == cells.astype(int)).all()


def test_colour_image_uses_the_mean_of_the_channels(write_png, write_yaml):
    """map_server averages the colour channels (not luminance): (255, 150, 255) has mean 220,
    p = 0.137 < 0.196, so it is free although its luminance (193) would not be."""
    pixels = np.zeros((1, 3, 3), dtype=np.uint8)
    pixels[0, 0] = (255, 150, 255)   # mean 220 -> free
    pixels[0, 1] = (255, 0, 0)       # mean 85 -> p = 0.667 > 0.65 -> occupied
    pixels[0, 2] = (254, 254, 254)
    grid = _load(write_png, write_yaml, pixels)
    assert grid.cells[0].tolist() == [False, True, False]


def test_transparent_pixels_are_unknown(write_png, write_yaml):
    pixels = np.full((1, 2, 4), 254, dtype=np.uint8)
    pixels[0, 1, 3] = 0                 # fully transparent white
    grid = _load(write_png, write_yaml, pixels)
    assert grid.cells[0].tolist() == [False, True]


def test_inline_map_resolves_image_relative_to_the_naming_file(write_png, write_yaml, tmp_path):
    write_png("maps/tiny.png", np.array([[BLACK, FREE]]))
    path = write_yaml("maps/tiny.yaml", {"image": "tiny.png", "resolution": 0.25})
    spec = MAP_SCHEMA.check({"image": "maps/tiny.png", "resolution": 0.25},
                            Ctx(file=str(tmp_path / "scenario.yaml")))
    a, b = load_bitmap_map(spec, Ctx()), load_bitmap_map(path, Ctx())
    assert a.cells.tolist() == b.cells.tolist() == [[True, False]]
    assert a.resolution == b.resolution == 0.25


def test_shipped_room_map(repo):
    """assets/maps/room.yaml: 8 m x 6 m, 10 cm walls, inner wall at x = 4 m up to y = 4 m."""
    grid = load_bitmap_map(repo / "assets/maps/room.yaml", Ctx())
    assert grid.extent == (0.0, 8.0, 0.0, 6.0)
    assert grid.is_occupied_xy(0.05, 3.0) and grid.is_occupied_xy(4.0, 2.0)
    assert grid.is_occupied_xy(6.2, 1.2)                # the grey (unknown) patch
    assert not grid.is_occupied_xy(4.0, 5.0)            # the door above the inner wall
    assert not grid.is_occupied_xy(2.0, 2.0)
    thin = load_bitmap_map(repo / "assets/maps/thin_wall.yaml", Ctx())
    assert thin.cells.sum(axis=1).tolist() == [1] * thin.shape[0]   # one pixel per row


def test_inflated_grows_by_a_disk():
    cells = np.zeros((9, 9), dtype=bool)
    cells[4, 4] = True
    grown = OccupancyGrid(cells, 0.1, (0.0, 0.0)).inflated(0.2).cells
    ys, xs = np.nonzero(grown)
    assert ((ys - 4) ** 2 + (xs - 4) ** 2 <= 4).all()
    assert grown.sum() == 13   # lattice points within radius 2
