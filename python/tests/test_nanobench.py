"""``quadsim.datasets`` on NanoBench: the committed subset (tests/data/nanobench, BSD-3) read
through a PWM map into flight logs and replayed by quadsim, its errors those recorded in the
repository; a PWM map recovered from a flight it flew; bad files refused by line and column."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

pd = pytest.importorskip("pandas")

import quadsim  # noqa: E402
from quadsim import datasets  # noqa: E402
from conftest import REPO  # noqa: E402

SUBSET = REPO / "tests" / "data" / "nanobench"
VEHICLE = REPO / "models" / "crazyflie21.urdf"
#: The vehicle's k_f, N/(rad/s)² (models/crazyflie21.urdf).
THRUST_CONSTANT = 2.8816e-8
MAPS = {
    "published": lambda: datasets.PwmThrustMap.published_crazyflie21(),
    "identified": lambda: datasets.PwmThrustMap.load(REPO / "models" / "crazyflie21_nanobench_pwm_map.json"),
}
KEYS = ["position_m", "velocity_m_s", "orientation_rad", "rates_rad_s"]


def replayed(flight: str, which: str, tmp_path) -> dict:
    """The subset's ``flight`` through map ``which``, replayed 50 samples ahead: the errors at
    horizons 1, 10, 25 and 50."""
    log = tmp_path / f"{flight}_{which}.csv"
    datasets.nanobench_flight_log(SUBSET / f"{flight}.csv", log, MAPS[which](), THRUST_CONSTANT)
    report = quadsim.replay(VEHICLE, log, horizon=50)["report"]
    return {str(h["horizon"]): {k: h[k] for k in KEYS} for h in report["horizons"] if h["horizon"] in (1, 10, 25, 50)}


def test_the_subset_replays_to_the_errors_recorded_in_the_repository(tmp_path):
    recorded = json.loads((SUBSET / "replay_errors.json").read_text())
    for flight, maps in recorded["flights"].items():
        for which, horizons in maps.items():
            got = replayed(flight, which, tmp_path)
            for h, errors in horizons.items():
                for k in KEYS:
                    assert got[h][k] == pytest.approx(errors[k], rel=1e-6), (flight, which, h, k)
        # The identified map (with the battery voltage and the motor lag) predicts the motion of
        # these test flights far better than the published one, which lifts a NanoBench
        # Crazyflie 1.7 times its weight at its hover commands.
        assert maps["identified"]["10"]["velocity_m_s"] < maps["published"]["10"]["velocity_m_s"] / 3


def nanobench_like(
    path, thrust_map: datasets.PwmThrustMap, mass_kg: float, seconds: float = 20.0, battery: bool = True
) -> None:
    """A level flight, up and down only, that ``thrust_map`` flies: four duties swinging around
    hover at their own frequencies, the battery running down from 4.1 to 3.5 V (held at 4.1 V without ``battery``); integrated at
    1 kHz, logged at 100 Hz in NanoBench's columns."""
    fine = 0.001
    n = int(seconds / fine)
    t = np.arange(n) * fine
    duty = np.stack([0.78 + 0.08 * np.sin(2 * math.pi * f * t + p) for f, p in ((0.7, 0), (1.3, 1), (1.9, 2), (0.4, 3))], 1)
    vbat = 4.1 - (0.6 * t / seconds + 0.02 * np.sin(2 * math.pi * 0.9 * t) if battery else 0.0 * t)
    # The map's lag, at the logging rate: each logged duty held over its 10 ms.
    logged = duty[::10]
    lagged = np.repeat(thrust_map.lagged(logged, 0.01), 10, axis=0)[:n]
    thrust = thrust_map.thrust_n(lagged, np.repeat(vbat[::10], 10)[:n]).sum(axis=1)
    accel = thrust / mass_kg - 9.80665
    vz = np.concatenate([[0.0], np.cumsum(accel[:-1]) * fine])
    z = 1000.0 + np.concatenate([[0.0], np.cumsum(vz[:-1]) * fine])
    k = slice(0, n, 10)
    zeros = np.zeros(len(t[k]))
    frame = {"t": 1.7e9 + t[k], "px": zeros, "py": zeros, "pz": z[k], "qx": zeros, "qy": zeros, "qz": zeros, "qw": zeros + 1.0}
    frame.update({"vx": zeros, "vy": zeros, "vz": vz[k], "wx_vicon": zeros, "wy_vicon": zeros, "wz_vicon": zeros})
    for i in range(4):
        frame[f"motor_motor_m{i + 1}"] = logged[:, i] * 65535
    frame["pwr_pm_vbat"] = vbat[k]
    pd.DataFrame(frame).to_csv(path, index=False)


def test_a_pwm_map_comes_back_from_a_flight_it_flew(tmp_path):
    truth = datasets.PwmThrustMap(c0=-0.06, c_u=0.16, c_uu=-0.077, c_uv=0.0158, time_constant_s=0.03)
    flights = []
    for n in range(2):
        path = tmp_path / f"flight{n}.csv"
        nanobench_like(path, truth, 0.027, seconds=15.0 + 5 * n)
        flights.append(path)
    fitted = datasets.fit_pwm_thrust_map(flights, 0.027)
    found = fitted["map"]
    assert found.time_constant_s == pytest.approx(0.03)
    for u, v in ((0.7, 4.0), (0.78, 3.8), (0.86, 3.5)):
        want = truth.thrust_n([[u]], [v])[0, 0]
        assert found.thrust_n([[u]], [v])[0, 0] == pytest.approx(want, rel=0.01), (u, v)
    assert fitted["r_squared"] > 0.99
    # At one battery voltage the voltage's term and the duty's cannot be told apart: refused.
    steady = tmp_path / "steady.csv"
    nanobench_like(steady, truth, 0.027, battery=False)
    with pytest.raises(ValueError, match=r"the flights cannot identify .*c_uv"):
        datasets.fit_pwm_thrust_map([steady], 0.027)


def test_a_flight_whose_motors_stop_being_logged_is_cut_and_bad_pwm_refused(tmp_path):
    truth = datasets.PwmThrustMap.load(REPO / "models" / "crazyflie21_nanobench_pwm_map.json")
    path = tmp_path / "flight.csv"
    nanobench_like(path, truth, 0.027, seconds=6.0)
    frame = pd.read_csv(path)
    # The last two seconds drawn as a straight line, as NanoBench fills a motor log that ended.
    tail = frame.index >= 400
    for i in range(1, 5):
        c = f"motor_motor_m{i}"
        start = frame.loc[399, c]
        frame.loc[tail, c] = start + 150.0 * (frame.index[tail] - 399)
    frame.to_csv(path, index=False)
    out = tmp_path / "log.csv"
    done = datasets.nanobench_flight_log(path, out, truth, THRUST_CONSTANT)
    assert done["samples"] <= 400 and done["samples"] > 390, done
    # A PWM in flight far outside [0, 65535]: refused with its line and column.
    frame.loc[100, "motor_motor_m3"] = 9 * 65535.0
    frame.to_csv(path, index=False)
    with pytest.raises(ValueError, match=r"line 102, column motor_motor_m3: 589815.0 in flight; allowed: a PWM command in \[0, 65535\]"):
        datasets.nanobench_flight_log(path, out, truth, THRUST_CONSTANT)
    frame.drop(columns=["pwr_pm_vbat"]).to_csv(path, index=False)
    with pytest.raises(ValueError, match="no column pwr_pm_vbat: not a NanoBench flight"):
        datasets.nanobench_flight_log(path, out, truth, THRUST_CONSTANT)
