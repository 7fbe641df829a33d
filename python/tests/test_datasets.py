"""``quadsim.datasets``: an IDSIA benchmark flight (made up here, in its columns) read into a flight
log — eRPM to rad/s, spikes replaced, the airborne span kept — that ``quadsim.replay`` flies."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

import quadsim  # noqa: E402
from quadsim import datasets  # noqa: E402
from conftest import REPO  # noqa: E402


def idsia_like(path: Path) -> None:
    """12 samples at 100 Hz: two on the ground, eight hovering at 1 m, two landed; m2 has a spike
    at sample 5."""
    n = 12
    hover_erpm = 100_000.0
    rows = {"t": [19.7 + 0.01 * k for k in range(n)]}
    for c in ["x", "y", "vx", "vy", "vz", "qx", "qy", "qz", "wx", "wy", "wz"]:
        rows[c] = [0.0] * n
    rows["qw"] = [1.0] * n
    rows["z"] = [0.05, 0.05] + [1.0] * 8 + [0.05, 0.05]
    for m in range(1, 5):
        rows[f"m{m}_erpm"] = [hover_erpm] * n
    rows["m2_erpm"][5] = 450_000.0
    rows["x_mocap"] = [0.0] * n  # another column, ignored
    pd.DataFrame(rows).to_parquet(path)


def test_an_idsia_flight_becomes_a_flight_log_that_replays(tmp_path):
    parquet = tmp_path / "melon_like.parquet"
    idsia_like(parquet)
    out = tmp_path / "flight.csv"
    done = datasets.idsia_flight_log(parquet, out)
    assert done["samples"] == 8 and done["dropped"] == 4
    assert done["sample_period_s"] == pytest.approx(0.01)
    # The jumps into the spike (samples 4 → 5) and out of it (5 → 6), each with the sample before
    # and after: m2's samples 3 to 6 replaced.
    assert done["spikes"] == 4
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0])[:8] == ["t", "x", "y", "z", "vx", "vy", "vz", "qw"]
    assert float(rows[-1]["t"]) == pytest.approx(0.07)
    hover_rad_s = 100_000.0 * 2 * math.pi / 360
    assert {round(float(r[f"w{m}"]), 9) for r in rows for m in range(1, 5)} == {round(hover_rad_s, 9)}
    report = quadsim.replay(REPO / "models" / "crazyflie21_brushless.urdf", out, horizon=3)["report"]
    assert report["windows"] == 5
    # At ~1745 rad/s the published thrust constant lifts 0.045 kg with 2 % to spare: it climbs
    # a little in 30 ms, no more.
    assert 0.0 < report["horizons"][-1]["position_m"] < 0.01


def test_a_file_that_is_not_an_idsia_flight_is_refused(tmp_path):
    parquet = tmp_path / "other.parquet"
    pd.DataFrame({"t": [0.0, 0.01], "x": [0.0, 0.0]}).to_parquet(parquet)
    with pytest.raises(ValueError, match="no column y, z, vx"):
        datasets.idsia_flight_log(parquet, tmp_path / "out.csv")


def test_a_flight_that_lands_and_takes_off_again_keeps_its_longest_flight(tmp_path):
    parquet = tmp_path / "two_hops.parquet"
    idsia_like(parquet)
    frame = pd.read_parquet(parquet)
    # Up for samples 2–4, down for 5–6, up again for 7–9 … and the spike at 5 on the ground.
    frame["z"] = [0.05, 0.05, 1.0, 1.0, 1.0, 0.05, 0.05, 1.0, 1.0, 1.0, 1.0, 0.05]
    frame.to_parquet(parquet)
    out = tmp_path / "flight.csv"
    done = datasets.idsia_flight_log(parquet, out)
    assert done["samples"] == 4 and done["dropped"] == 8
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert {float(r["z"]) for r in rows} == {1.0}
