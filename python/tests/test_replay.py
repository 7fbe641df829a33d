"""``quadsim.replay``: a flight log replayed open loop, the multi-step errors — the same as the
command line's, and a free fall replayed as it falls."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import quadsim
from conftest import REPO, run_cli

G = 9.80665


def free_fall_log(path: Path, samples: int = 60, dt: float = 0.01) -> None:
    """The iris falling from rest at 50 m, its rotors stopped: x = x0 − g t² / 2 (no drag at rest,
    a little as it speeds up)."""
    rows = ["t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,w1,w2,w3,w4"]
    for k in range(samples):
        t = k * dt
        rows.append(f"{t},0,0,{50 - 0.5 * G * t * t},0,0,{-G * t},1,0,0,0,0,0,0,0,0,0,0")
    path.write_text("\n".join(rows) + "\n")


def test_a_free_fall_replays_as_it_falls_and_matches_the_command_line(tmp_path):
    log = tmp_path / "fall.csv"
    free_fall_log(log)
    vehicle = REPO / "models" / "iris.urdf"
    got = quadsim.replay(vehicle, log, horizon=10)
    report = got["report"]
    assert report["windows"] == 50 and len(report["horizons"]) == 10
    first, last = report["horizons"][0], report["horizons"][-1]
    # One sample of free fall: off by the drag of a falling iris only (under a millimetre).
    assert first["position_m"] < 1e-3 and first["orientation_rad"] < 1e-9
    assert last["position_m"] > first["position_m"]
    cli = json.loads(run_cli("replay", str(vehicle), str(log), "--horizon", "10", "--json"))
    assert cli["report"] == report
    with pytest.raises(quadsim.QuadsimError, match="a rotor without a motor model"):
        quadsim.replay(REPO / "models" / "paper_quad.urdf", log)
    with pytest.raises(quadsim.QuadsimError, match="backend \"fast\""):
        quadsim.replay(vehicle, log, backend="fast")
