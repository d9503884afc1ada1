"""The view's visual language under SDL's dummy driver: beams in their robot's colour,
finished robots without sensors, trails above beams, the HUD's font, the scale bar, the
marker key, layer switches (keys and ``--layers``), videos from ``arena view --video``."""

from __future__ import annotations

import numpy as np
import pytest

pygame = pytest.importorskip("pygame")

import arena  # noqa: E402
from arena import cli  # noqa: E402
from arena.draw import (BEAM_ALPHA, EVENT_STYLES, HUD_FONT_PX, Layers, beam_color, hud_lines, key_entries,  # noqa: E402
                        length_label, nice_length, resolve_color, robot_color)
from arena.view import LAYER_KEYS, Renderer, ViewApp  # noqa: E402
from arena.view.canvas import font  # noqa: E402
from arena.view.renderer import SCALE_BAR_PX  # noqa: E402

LIDAR = "{name: lidar, type: lidar, beams: 8, fov_deg: 360, range: [0.05, 20]}"


def _model(sensors: str = LIDAR) -> str:
    return ("{shape: {type: circle, radius: 0.15}, drive: {type: differential, wheel_radius: 0.05, "
            f"axle_half_length: 0.1}}, sensors: [{sensors}]}}")


def two_lidar_robots(seed: int = 0) -> arena.Simulation:
    """r1 at (1, 1) and r2 at (5, 3) in an empty 6 x 4 box, each with an 8-beam lidar."""
    return arena.load_text(f"""
world: {{size: [6, 4]}}
robots:
  - {{name: r1, pose: [1, 1, 0], model: {_model()}}}
  - {{name: r2, pose: [5, 3, 0], model: {_model()}}}
""", seed=seed)


def px(surface, camera, x, y):
    sx, sy = camera.to_screen(x, y)
    return np.array(surface.get_at((int(round(sx)), int(round(sy)))))[:3].astype(int)


def blend(color: str, under: str, alpha: int = BEAM_ALPHA) -> np.ndarray:
    c, u = np.array(resolve_color(color)[:3]), np.array(resolve_color(under)[:3])
    return (c * alpha + u * (255 - alpha)) / 255.0


def only(**on) -> Layers:
    layers = Layers.parse(",".join(k for k, v in on.items() if v) or "map")
    return layers


def test_each_robots_beams_are_drawn_in_its_own_colour_translucent():
    """Beam 2 of 8 (body 90°) of r1 runs from (1, 1) up to the wall at y = 4; r2's beam 6
    (270°) from (5, 3) down to y = 0. Half-way, each pixel is its robot's colour blended over
    the floor at the beam opacity, and the two differ."""
    sim = two_lidar_robots()
    sim.step()
    r = Renderer(sim, (600, 400), layers=only(sensors=True))
    surf = r.render()
    c1, c2 = robot_color(sim.robots[0]), robot_color(sim.robots[1])
    a = px(surf, r.camera, 1.0, 2.5)
    b = px(surf, r.camera, 5.0, 1.5)
    assert np.abs(a - blend(c1, "free")).max() <= 2
    assert np.abs(b - blend(c2, "free")).max() <= 2
    assert np.abs(a - b).max() > 40                      # whose rays are whose
    assert resolve_color(beam_color(c1))[3] == BEAM_ALPHA < 255
    assert tuple(px(surf, r.camera, 3.0, 2.0)) == resolve_color("free")[:3]   # no beam here


def test_a_finished_robot_draws_no_sensors():
    sim = two_lidar_robots()
    sim.step()
    sim.finish(sim.robots[0], "done")
    r = Renderer(sim, (600, 400), layers=only(sensors=True))
    surf = r.render()
    assert tuple(px(surf, r.camera, 1.0, 2.5)) == resolve_color("free")[:3]      # r1's beam gone
    assert np.abs(px(surf, r.camera, 5.0, 1.5) - blend(robot_color(sim.robots[1]), "free")).max() <= 2


def test_trails_are_drawn_over_the_beams():
    """r1 drives east along y = 1; its lidar's beam 4 (180°) lies back along the trail: the
    trail's pixels show the robot's opaque colour, not the translucent beam over it."""
    sim = arena.load_text(f"""
world: {{size: [6, 4]}}
robots:
  - name: r1
    pose: [1, 1, 0]
    model: {_model(LIDAR + ", {name: pose, type: pose}")}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
""")
    while sim.t < 2.0:
        sim.step()
    x = sim.robots[0].pose[0]
    assert x > 1.5
    r = Renderer(sim, (600, 400), layers=only(sensors=True, trails=True))
    surf = r.render()
    color = resolve_color(robot_color(sim.robots[0]))[:3]
    assert tuple(px(surf, r.camera, 1.25, 1.0)) == color           # trail and beam: the trail shows
    assert np.abs(px(surf, r.camera, 0.5, 1.0) - blend(robot_color(sim.robots[0]), "free")).max() <= 2  # beam only


def test_hud_text_is_at_least_14_px_and_readable():
    sim = two_lidar_robots()
    r = Renderer(sim, (600, 400))
    assert HUD_FONT_PX >= 14
    f = font(HUD_FONT_PX, r.cache)
    assert f.get_height() >= 14
    # the ink of a lower-case "t" (the letter that read as "1"): taller than 8 px, and a cross bar
    glyph = pygame.surfarray.array3d(f.render("t", True, (255, 255, 255), (0, 0, 0)))[..., 0]
    rows = np.flatnonzero(glyph.max(axis=0) > 128)
    assert rows[-1] - rows[0] + 1 >= 9
    assert glyph.shape[0] >= 5 and (glyph > 128).sum(axis=0).max() >= 4   # the bar spans several columns
    surf = r.render(hud=hud_lines(sim))
    panel = np.array(surf.get_at((10, 10)))[:3]
    assert tuple(panel) != resolve_color("free")[:3]     # the HUD panel is there, top left


def test_scale_bar_is_a_round_length_at_the_bottom_right():
    sim = two_lidar_robots()
    r = Renderer(sim, (600, 400), layers=only(scale=True))
    surf = r.render()
    metres = nice_length(SCALE_BAR_PX / r.camera.scale)
    bar = round(metres * r.camera.scale)
    white = resolve_color("hud_text")[:3]
    rows = pygame.surfarray.array3d(surf)   # (x, y, 3)
    hits = np.argwhere(np.all(rows == white, axis=2))
    bottom_right = hits[(hits[:, 0] > 600 - SCALE_BAR_PX - 80) & (hits[:, 1] > 400 - 40)]
    assert len(bottom_right)
    ys, counts = np.unique(bottom_right[:, 1], return_counts=True)
    assert counts.max() == pytest.approx(bar + 1, abs=3)   # the bar's row: its length in pixels
    assert length_label(metres) in ("1 m", "2 m", "50 cm", "5 m")


def test_help_shows_the_key_of_every_marker():
    sim = two_lidar_robots()
    app = ViewApp(sim, size=(960, 720))
    app.tick(0.0)
    before = pygame.surfarray.array3d(app.renderer.surface).copy()
    app.handle_event(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_h, mod=0))
    app.tick(0.0)
    after = pygame.surfarray.array3d(app.renderer.surface)
    assert (before != after).any(axis=2).mean() > 0.1
    labels = [label for label, *_ in key_entries(sim)]
    assert {m.label for m in EVENT_STYLES.values() if m.marker} <= set(labels)
    assert {"trail", "lidar beams", "planned path", "goal"} <= set(labels)
    card = app.renderer._key_surface(__import__("arena.view.canvas", fromlist=["PygameCanvas"]).PygameCanvas(
        app.renderer.surface, app.renderer.camera, app.renderer.cache))
    assert card.get_height() >= (len(labels) + 1) * HUD_FONT_PX   # one line of legible text per entry


def test_layer_keys_and_layers_option_switch_layers(tmp_path, capsys):
    sim = two_lidar_robots()
    app = ViewApp(sim, size=(320, 240))
    from arena.draw import LAYER_NAMES
    assert sorted(LAYER_KEYS.values()) == sorted(LAYER_NAMES)          # a key for every layer
    for name, layer in LAYER_KEYS.items():
        before = getattr(app.renderer.layers, layer)
        app.handle_event(pygame.event.Event(pygame.KEYDOWN, key=getattr(pygame, f"K_{name}"), mod=0))
        assert getattr(app.renderer.layers, layer) is (not before), name
    scenario = tmp_path / "two.yaml"
    scenario.write_text(f"""
world: {{size: [6, 4]}}
robots:
  - {{name: r1, pose: [1, 1, 0], model: {_model()}}}
""")
    out = tmp_path / "shot.png"
    assert cli.main(["view", str(scenario), "--screenshot", str(out), "--size", "300x200", "--layers", "map"]) == 0
    shot = pygame.surfarray.array3d(pygame.image.load(str(out)))
    robot = np.array(resolve_color(robot_color(sim.robots[0]))[:3])
    assert not np.all(shot == robot, axis=2).any()       # robots off: none of its colour
    assert cli.main(["view", str(scenario), "--screenshot", str(out), "--layers", "trials"]) == 2
    assert "unknown layer 'trials' (did you mean 'trails'?)" in capsys.readouterr().err


def test_view_video_records_the_run_off_screen(tmp_path, capsys):
    from PIL import Image
    scenario = tmp_path / "go.yaml"
    scenario.write_text(f"""
max_time: 2
world: {{size: [6, 4]}}
robots:
  - name: r1
    pose: [1, 1, 0]
    model: {_model(LIDAR)}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.3}}}}
""")
    out = tmp_path / "v.gif"
    assert cli.main(["view", str(scenario), "--video", str(out), "--fps", "5", "--size", "240x160",
                     "--layers=-hud", "--max-rays", "4"]) == 0
    assert "video:" in capsys.readouterr().out
    with Image.open(out) as gif:
        assert gif.n_frames == 11 and gif.size == (240, 160)
    # after the first frame, each frame's control block names index 255 transparent ("unchanged")
    data = out.read_bytes()
    assert data.count(b"!\xf9\x04\x04") == 1 and data.count(b"!\xf9\x04\x05") == 10


def test_run_and_view_record_the_same_video_from_the_same_options(tmp_path, capsys):
    """``arena view --video`` takes ``arena run --video``'s options, ``--follow`` too, and the
    two commands write the same file byte for byte; an unknown robot to follow is an input error."""
    scenario = tmp_path / "go.yaml"
    scenario.write_text(f"""
max_time: 1.5
world: {{size: [6, 4]}}
robots:
  - {{name: r1, pose: [1, 1, 0], model: {_model(LIDAR)},
     controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.3}}}}}}
  - {{name: r2, pose: [5, 3, 180], model: {_model(LIDAR)}}}
""")
    options = ["--fps", "4", "--size", "200x150", "--layers=-trails,+grid", "--max-rays", "3", "--follow", "r2"]
    files = []
    for command in ("run", "view"):
        files.append(tmp_path / f"{command}.gif")
        assert cli.main([command, str(scenario), "--video", str(files[-1]), *options]) == 0
    assert files[0].read_bytes() == files[1].read_bytes()
    unfollowed = tmp_path / "plain.gif"
    assert cli.main(["run", str(scenario), "--video", str(unfollowed), *options[:-2]]) == 0
    assert unfollowed.read_bytes() != files[0].read_bytes()     # following moves the camera
    capsys.readouterr()
    assert cli.main(["run", str(scenario), "--video", str(tmp_path / "x.gif"), "--follow", "r9"]) == 2
    assert "no robot named 'r9'" in capsys.readouterr().err
