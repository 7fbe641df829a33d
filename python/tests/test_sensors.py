"""A run's depth images and lidar scans from Python: ``Simulation.sensors``."""

from __future__ import annotations

import numpy as np

import quadsim
from conftest import REPO


def test_sensors_hold_the_latest_image_and_scan_by_name():
    scenario = quadsim.Scenario.load(str(REPO / "worlds" / "forest_vision.toml"))
    sim = scenario.simulation(backend="model")
    sensors = sim.sensors
    assert set(sensors) == {"front", "top"}
    depth, ranges = sensors["front"], sensors["top"]
    assert depth.shape == (48, 64) and depth.dtype == np.float32
    assert ranges.shape == (16, 360) and ranges.dtype == np.float32
    # REP 118: sky beyond 20 m reads +inf; the ground ahead is a few metres down the view.
    assert np.isposinf(depth).any() and np.nanmin(depth) < 5.0
    points = sim.lidar_points("top")
    assert points.shape == (int(np.isfinite(ranges).sum()), 3)
    assert sim.lidar_points("nothing") is None
    for _ in range(40):
        sim.step()
    # 40 ms later the camera (every 33 steps) has taken a new image.
    assert not np.array_equal(sim.sensors["front"], depth, equal_nan=True)


def test_a_world_without_ray_sensors_has_none():
    sim = quadsim.Scenario.load(quadsim.world_path("forest")).simulation(backend="model")
    assert sim.sensors == {}
