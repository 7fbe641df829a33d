"""Runs from Python: the CLI's summary, the recording, stepping, Python controllers."""

from __future__ import annotations

import json

import numpy as np
import pytest

import quadsim
from conftest import run_cli

# Fields that depend on the wall clock or on where the files went.
VOLATILE = {"wall_time_s", "real_time_factor", "log", "files"}


def test_the_summary_is_the_clis_json(short_world):
    path = short_world("paper_case1", 3.0)
    run = quadsim.Scenario.load(path).run(backend="model")
    cli = json.loads(run_cli("run", str(path), "--json", "--no-log", "--backend", "model"))
    ours = {k: v for k, v in run.summary.items() if k not in VOLATILE}
    theirs = {k: v for k, v in cli.items() if k not in VOLATILE}
    assert ours == theirs
    assert run.summary["outcome"] == "completed"


def test_the_recording_holds_every_step_as_arrays(short_world):
    path = short_world("paper_case1", 1.0)
    run = quadsim.Scenario.load(path).run(backend="model")
    rec = run.recording
    n = 1001
    assert rec["t"].shape == (n,)
    for key, cols in [
        ("position_world", 3),
        ("velocity_world", 3),
        ("attitude_quat", 4),
        ("rates_body", 3),
        ("reference_position", 3),
        ("error", 3),
        ("command", 4),
        ("rotor_thrusts", 4),
        ("disturbance_true", 3),
        ("disturbance_estimate", 3),
        ("funnel_bound", 3),
    ]:
        assert rec[key].shape == (n, cols), key
    np.testing.assert_array_equal(rec["error"], rec["position_world"] - rec["reference_position"])
    assert np.allclose(np.linalg.norm(rec["attitude_quat"], axis=1), 1.0)
    # The funnel controller reports its bound and its estimate; the error stays inside.
    assert np.all(np.abs(rec["error"]) < rec["funnel_bound"])
    assert np.isfinite(rec["disturbance_estimate"]).all()
    assert run.summary["final_position_error_m"] == pytest.approx(
        np.linalg.norm(rec["error"][-1]), rel=1e-12
    )


class PythonGeometric:
    """The Rust geometric controller (crates/quadsim-control/src/geometric.rs, default gains)
    written again in numpy."""

    name = "python-geometric"

    def reset(self, vehicle):
        self.m = vehicle["mass_kg"]
        self.J = np.array(vehicle["inertia_body"])
        self.g = vehicle["gravity_m_s2"]
        self.drag = np.array(vehicle["linear_drag_per_s"])

    def update(self, o):
        kx, kv, kr, kw, tilt = 6.0, 4.5, 150.0, 24.0, 0.7
        e_p = o["position_world"] - o["reference_position"]
        e_v = o["velocity_world"] - o["reference_velocity"]
        a = -kx * e_p - kv * e_v + o["reference_acceleration"] + np.array([0, 0, self.g])
        a = a + self.drag * o["velocity_world"]
        a[2] = max(a[2], 0.2 * self.g)
        horizontal = np.hypot(a[0], a[1])
        limit = a[2] * np.tan(tilt)
        if horizontal > limit:
            a[:2] *= limit / horizontal
        w, x, y, z = o["attitude_quat"]
        R = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
            ]
        )
        thrust = self.m * a @ R[:, 2]
        b3 = a / np.linalg.norm(a)
        yaw = o["reference_yaw_rad"]
        b2 = np.cross(b3, [np.cos(yaw), np.sin(yaw), 0.0])
        b2 /= np.linalg.norm(b2)
        b1 = np.cross(b2, b3)
        Rd = np.column_stack([b1, b2, b3])
        E = Rd.T @ R - R.T @ Rd
        e_r = 0.5 * np.array([E[2, 1], E[0, 2], E[1, 0]])
        w_d = R.T @ Rd @ np.array([0.0, 0.0, o["reference_yaw_rate_rad_s"]])
        omega = o["rates_body"]
        torque = self.J @ (-kr * e_r - kw * (omega - w_d)) + np.cross(omega, self.J @ omega)
        return {"thrust_n": thrust, "torque_body": torque}


def test_a_python_controller_reproduces_the_rust_hover(short_world):
    path = short_world("hover", 5.0)
    scenario = quadsim.Scenario.load(path)
    assert scenario.controller == "geometric"
    rust = scenario.run(backend="model").recording
    python = scenario.run(backend="model", controller=PythonGeometric())
    assert python.summary["controller"] == "python-geometric"
    ours = python.recording["position_world"]
    assert ours.shape == rust["position_world"].shape
    # The same law in another language: the same flight to rounding.
    assert np.max(np.abs(ours - rust["position_world"])) < 1e-9
    assert np.linalg.norm(rust["error"][-1]) < 0.05


class Raising:
    def __init__(self, at_s):
        self.at_s = at_s

    def update(self, o):
        if o["time_s"] >= self.at_s:
            raise ZeroDivisionError("the controller's own bug")
        return [o["reference_position"][2] * 0 + 19.62, 0.0, 0.0, 0.0]


def test_a_controller_that_raises_ends_the_run_with_its_traceback_and_a_finished_log(
    short_world, tmp_path
):
    path = short_world("hover", 2.0)
    scenario = quadsim.Scenario.load(path)
    with pytest.raises(ZeroDivisionError, match="own bug") as caught:
        scenario.run(backend="model", log_dir=tmp_path / "log", controller=Raising(0.5))
    assert any(frame.name == "update" for frame in caught.traceback)
    log = (tmp_path / "log" / "run.mcap").read_bytes()
    # A finished MCAP file ends with its magic.
    assert log.endswith(b"\x89MCAP0\r\n")
    # Stepping: the same exception from step(), the outcome typed.
    sim = scenario.simulation(controller=Raising(0.1), backend="model")
    with pytest.raises(ZeroDivisionError):
        while sim.step():
            pass
    assert sim.outcome["type"] == "non_finite"
    assert sim.outcome["time_s"] == pytest.approx(0.1)


def test_stepping_with_commands_and_reset(short_world):
    scenario = quadsim.Scenario.load(short_world("hover", 0.5))
    sim = scenario.simulation(backend="model")
    start = sim.state["position_world"].copy()
    # Full thrust for 100 control periods: the vehicle climbs.
    for _ in range(100):
        assert sim.step({"thrust_n": 40.0, "torque_body": [0.0, 0.0, 0.0]})
    assert sim.time_s == pytest.approx(100 / scenario.control_rate_hz)
    assert sim.state["position_world"][2] > start[2] + 0.02
    # Its own controller for the rest.
    assert sim.run()["type"] == "completed"
    assert sim.step() is False
    sim.reset()
    assert sim.time_s == 0.0
    np.testing.assert_array_equal(sim.state["position_world"], start)
    # The world's controller reports the error it saw at its update, under the shared key.
    before = sim.state
    sim.step()
    e_x = before["position_world"][0] - before["reference_position"][0]
    assert e_x != 0.0 and sim.telemetry["error_x_m"] == e_x
    with pytest.raises(ValueError):
        sim.step([1.0, 2.0])
