"""quadsim on ROS 2, against the real thing: rclpy (ROS 2 Kilted from PyPI's wheels, Fast DDS)
on one side, ``quadsim ros2`` (RustDDS) on the other, over loopback. One ROS domain per test.

Skipped where rclpy is not installed (tests/run.sh installs the pinned wheels)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Imu  # noqa: E402

from conftest import REPO, quadsim_cli  # noqa: E402

sys.path.insert(0, str(REPO / "examples" / "ros2"))
from wrench_controller import WrenchController, rotation_from_quaternion  # noqa: E402

RELIABLE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)

# One domain per test (RustDDS and Fast DDS both probe a handful of participants per domain).
_DOMAINS = iter(range(110, 200))


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class Flight:
    """``quadsim ros2`` in a subprocess and rclpy nodes in this process, on a fresh domain."""

    def __init__(self, tmp_path: Path, world: str, *args: str):
        self.domain = next(_DOMAINS)
        self.out = tmp_path / "run"
        env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.process = subprocess.Popen(
            [quadsim_cli(), "ros2", str(REPO / "worlds" / world), "--out", str(self.out), "--json", "--quiet", *args],
            cwd=REPO,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )

    def add(self, node):
        self.executor.add_node(node)
        return node

    def fly(self, timeout_s: float = 240.0) -> dict:
        """Spins the nodes until quadsim ends; its summary."""
        deadline = time.monotonic() + timeout_s
        try:
            while self.process.poll() is None and time.monotonic() < deadline:
                self.executor.spin_once(timeout_sec=0.01)
            if self.process.poll() is None:
                self.process.kill()
                pytest.fail(f"quadsim ros2 did not end within {timeout_s} s")
            stdout, stderr = self.process.communicate()
        finally:
            self.executor.shutdown()
            rclpy.try_shutdown(context=self.context)
        assert self.process.returncode == 0, stderr
        return json.loads(stdout)


class Recorder:
    """Keeps what a node receives: /clock, odom, imu."""

    def __init__(self, node, namespace: str = "/quad"):
        self.clock, self.odom, self.imu = [], [], []
        node.create_subscription(Clock, "/clock", lambda m: self.clock.append(stamp_ns(m.clock)), RELIABLE)
        node.create_subscription(Odometry, f"{namespace}/odom", self.odom.append, RELIABLE)
        node.create_subscription(Imu, f"{namespace}/imu", self.imu.append, qos_profile_sensor_data)


def make_controller(flight: Flight, cls=WrenchController, target=(0.0, 0.0, 1.0), yaw=0.0):
    node = cls.__new__(cls)
    WrenchController.__init__(node, "quad", list(target), yaw, 2.0, [0.16, 0.16, 0.32], context=flight.context)
    return flight.add(node)


def test_an_rclpy_controller_flies_hover_in_lockstep_with_clock_frames_and_imu_right(tmp_path):
    flight = Flight(tmp_path, "hover.toml", "--input", "wrench", "--rate-hz", "100", "--duration-s", "20")
    # A yaw to turn to: the odometry's twist in base_link then differs from the world velocity.
    make_controller(flight, yaw=1.0)
    recorder = Recorder(flight.add(rclpy.create_node("recorder", context=flight.context)))
    summary = flight.fly()
    assert summary["run"]["outcome"] == "completed", summary["run"]["outcome_message"]
    assert summary["ros2"]["exchanges"] == 2000
    # The clock: strictly increasing, and every state message stamped with one of its times.
    clock = recorder.clock
    assert len(clock) == 2000 and all(b > a for a, b in zip(clock, clock[1:]))
    assert clock[0] == 0 and clock[-1] == 19_990_000_000
    odom = recorder.odom
    assert [stamp_ns(m.header.stamp) for m in odom] == clock
    assert {m.header.frame_id for m in odom} == {"odom"}
    assert {m.child_frame_id for m in odom} == {"base_link"}
    # The twist is in base_link: turned by the attitude into the world, it is the position's rate.
    positions = np.array([[m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z] for m in odom])
    world_velocity = np.array(
        [
            rotation_from_quaternion(
                m.pose.pose.orientation.x, m.pose.pose.orientation.y, m.pose.pose.orientation.z, m.pose.pose.orientation.w
            )
            @ np.array([m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z])
            for m in odom
        ]
    )
    rate = np.diff(positions, axis=0) / 0.01
    mid = 0.5 * (world_velocity[1:] + world_velocity[:-1])
    assert np.max(np.abs(rate[:500] - mid[:500])) < 0.02, np.max(np.abs(rate[:500] - mid[:500]))
    # The yaw turned (else body and world frames would coincide and the check above prove nothing).
    q = odom[-1].pose.pose.orientation
    assert abs(2 * math.atan2(q.z, q.w) - 1.0) < 0.05
    # Hover: under 5 cm RMS after 5 s.
    after = positions[500:] - np.array([0.0, 0.0, 1.0])
    rms = float(np.sqrt(np.mean(np.sum(after**2, axis=1))))
    assert rms < 0.05, rms
    # The IMU: in base_link, the specific force +g up at hover (REP 145).
    imu = recorder.imu
    assert len(imu) > 1500 and {m.header.frame_id for m in imu} == {"base_link"}
    az = np.mean([m.linear_acceleration.z for m in imu[-500:]])
    assert abs(az - 9.80665) < 0.2, az


class GoesSilent(WrenchController):
    """Answers until t = 1 s of sim time, then nothing."""

    def command(self, odometry):
        if stamp_ns(odometry.header.stamp) >= 1_000_000_000:
            return None
        return super().command(odometry)


def test_a_node_that_stops_answering_ends_the_run_node_silent_with_its_log_finished(tmp_path):
    flight = Flight(tmp_path, "hover.toml", "--rate-hz", "100", "--timeout-s", "1", "--duration-s", "5")
    make_controller(flight, GoesSilent)
    summary = flight.fly()
    outcome = summary["run"]["outcome_detail"]
    assert outcome["type"] == "node_silent", outcome
    assert outcome["time_s"] == pytest.approx(1.0)
    assert outcome["topic"] == "/quad/cmd_wrench"
    assert 1.0 <= outcome["waited_s"] < 3.0
    # The log is finished (its summary section written): readable to the end.
    from mcap.reader import make_reader

    with open(flight.out / "run.mcap", "rb") as f:
        reader = make_reader(f)
        assert reader.get_summary() is not None
        states = sum(1 for _ in reader.iter_messages(topics=["/vehicle/state"]))
        logs = [m.data for _, _, m in reader.iter_messages(topics=["/log"])]
    assert states >= 500, states  # 1 s logged at 500 Hz
    assert any(b"node_silent" in d for d in logs), logs


class Misbehaves(WrenchController):
    """At t = 0.5 s first a command in the wrong frame, then the right one; at 1 s a NaN."""

    def command(self, odometry):
        message = super().command(odometry)
        t = stamp_ns(odometry.header.stamp)
        if t == 500_000_000:
            wrong = WrenchStamped()
            wrong.header.stamp = odometry.header.stamp
            wrong.header.frame_id = "odom"
            wrong.wrench = message.wrench
            self.publisher.publish(wrong)
        if t == 1_000_000_000:
            message.wrench.force.z = float("nan")
        return message


def test_a_wrong_frame_is_refused_and_a_nan_ends_the_run_non_finite(tmp_path):
    flight = Flight(tmp_path, "hover.toml", "--rate-hz", "100", "--duration-s", "3")
    make_controller(flight, Misbehaves)
    summary = flight.fly()
    ros2 = summary["ros2"]
    assert ros2["refused"] == 1, ros2
    assert "frame_id `odom` refused" in ros2["last_refusal"] and "t = 0.500 s" in ros2["last_refusal"]
    outcome = summary["run"]["outcome_detail"]
    assert outcome["type"] == "non_finite" and outcome["time_s"] == pytest.approx(1.0), outcome
    assert "ROS 2 wrench" in outcome["what"]
