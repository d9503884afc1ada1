"""Loading pauses Python's cyclic garbage collector (arena.sim.api): the collector's state
after a load is what it was before, whether the load succeeds or fails, and what is loaded
is the same either way."""

from __future__ import annotations

import gc

import pytest

import arena
from arena.config.scenario import load_scenario_text
from arena.errors import ConfigError
from arena.sim import Simulation
from arena.sim.api import _gc_paused

TEXT = """
world: {size: [4, 3], obstacles: [{type: rect, center: [3, 1.5], size: [0.4, 0.4]}]}
robots: [{pose: [1, 1.5, 0], model: nav_lidar}]
max_time: 0.5
"""


@pytest.mark.parametrize("enabled", [True, False])
def test_the_collector_is_left_as_it_was(enabled):
    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        arena.load_text(TEXT)
        assert gc.isenabled() is enabled
        with pytest.raises(ConfigError):
            arena.load_text(TEXT.replace("size: [4, 3]", "size: [4, -3]"))
        assert gc.isenabled() is enabled
        arena.load({"world": {"size": [4, 3]}, "robots": [{"pose": [1, 1.5, 0], "model": "nav_lidar"}]})
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()


def test_the_collector_is_paused_while_loading():
    seen = []
    with _gc_paused():
        seen.append(gc.isenabled())
    assert seen == [False]


def test_a_load_is_the_same_with_the_collector_running():
    a = arena.load_text(TEXT).run()
    b = Simulation(load_scenario_text(TEXT)).run()       # loaded with the collector on
    assert a.robots["r1"].final_pose == b.robots["r1"].final_pose
