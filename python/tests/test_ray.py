"""Ray sweeps: the shards as Ray tasks give the rows of ``quadsim sweep``."""

from __future__ import annotations

import os

import pytest

from conftest import run_cli

if os.environ.get("QUADSIM_TEST_RAY", "1") == "0":
    pytest.skip("QUADSIM_TEST_RAY=0: the Ray sweep is not tested", allow_module_level=True)


def test_ray_rows_equal_the_clis(short_world, tmp_path):
    import ray as ray_module

    import quadsim.ray

    path = short_world("paper_case1", 2.0)
    csv_path = tmp_path / "cli.csv"
    run_cli(
        "sweep", str(path), "--samples", "6", "--seed", "42",
        "--vary", "initial.position.x=-2.5..-1.5", "--vary", "mass_scale=0.9..1.1",
        "--csv", str(csv_path), "--threads", "2",
    )
    ray_module.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        text = quadsim.ray.sweep_csv(
            path, samples=6, seed=42,
            vary={"initial.position.x": (-2.5, -1.5), "mass_scale": (0.9, 1.1)},
            shards=3,
        )
        rows = quadsim.ray.sweep(
            path, samples=6, seed=42, vary=["initial.position.x=-2.5..-1.5", "mass_scale=0.9..1.1"],
            shards=2,
        )
        # A sweep killed half-way: three rows and the start of a fourth, out of order.
        full = csv_path.read_text()
        lines = full.splitlines(keepends=True)
        partial = tmp_path / "partial.csv"
        partial.write_text(lines[0] + lines[3] + lines[1] + lines[5] + lines[2][:20])
        resumed = quadsim.ray.sweep_csv(
            path, samples=6, seed=42,
            vary={"initial.position.x": (-2.5, -1.5), "mass_scale": (0.9, 1.1)},
            shards=2, csv_path=partial,
        )
    finally:
        ray_module.shutdown()
    assert text == full
    assert resumed == full and partial.read_text() == full
    assert len(rows) == 6 and [r["sample"] for r in rows] == [str(i) for i in range(6)]
