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

# Fast DDS with a receive buffer for large data (docs/ros2.md, "Large messages"): Fast DDS reads
# its profiles once, when this process makes its first participant, so it is set for the module.
os.environ["FASTDDS_DEFAULT_PROFILES_FILE"] = str(
    Path(__file__).resolve().parents[2] / "docs" / "ros2" / "fastdds-large-data.xml"
)
rclpy = pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PoseStamped, TwistStamped, WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import (  # noqa: E402
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import CameraInfo, Image, Imu, PointCloud2, Range  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
import rclpy.node  # noqa: E402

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
    # No IMU in this world: the truth, its covariances marked unknown.
    assert imu[-1].linear_acceleration_covariance[0] == -1.0


def test_a_swarm_flies_one_rclpy_controller_per_vehicle_each_under_its_namespace(tmp_path):
    flight = Flight(tmp_path, "swarms/formation.toml", "--input", "wrench", "--rate-hz", "100", "--duration-s", "4")
    starts = {"q0": (0.0, 0.0, 2.0), "q1": (2.5, 0.0, 2.0), "q2": (0.0, 2.5, 2.0), "q3": (2.5, 2.5, 2.0)}
    # Each node holds its own vehicle where it starts, but q1's climbs half a metre: only the
    # node under q1's namespace can move q1.
    targets = {n: np.array(p) + (np.array([0.0, 0.0, 0.5]) if n == "q1" else 0.0) for n, p in starts.items()}
    for name, target in targets.items():
        node = WrenchController(name, list(target), 0.0, 2.0, [0.16, 0.16, 0.32], context=flight.context)
        flight.add(node)
    recorders = {}
    listener = flight.add(rclpy.create_node("recorder", context=flight.context))
    for name in starts:
        recorders[name] = Recorder(listener, f"/{name}") if name != "q0" else None
    clock_and_q0 = Recorder(listener, "/q0")
    summary = flight.fly()
    rows = {v["name"]: v for v in summary["run"]["vehicles"]}
    assert all(r["outcome_detail"]["type"] == "completed" for r in rows.values()), rows
    # The run's certificate is of the world's own controllers, not of the nodes.
    assert summary["run"]["separation_certified"] is False
    for name, target in targets.items():
        assert summary["ros2"][name]["exchanges"] == 400, summary["ros2"][name]
        final = np.array(rows[name]["final_position_world"])
        assert np.linalg.norm(final - target) < 0.05, (name, final)
    # One clock for the swarm: strictly increasing, never repeated by the other vehicles.
    clock = clock_and_q0.clock
    assert len(clock) == 400 and all(b > a for a, b in zip(clock, clock[1:]))
    for name, recorder in {**recorders, "q0": clock_and_q0}.items():
        odom = recorder.odom
        assert len(odom) == 400, name
        assert {m.header.frame_id for m in odom} == {"odom"}
        assert {m.child_frame_id for m in odom} == {f"{name}/base_link"}
        assert {m.header.frame_id for m in recorder.imu} == {f"{name}/base_link"}
    # The swarm's one log has every vehicle under its name.
    from mcap.reader import make_reader

    with open(flight.out / "run.mcap", "rb") as f:
        topics = {c.topic for c in make_reader(f).get_summary().channels.values()}
    assert {f"/{n}/vehicle/state" for n in starts} <= topics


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


def test_the_funnel_controller_flies_rclpy_position_setpoints_through_the_gates(tmp_path):
    from setpoint_course import SetpointPlanner, course_of_world

    flight = Flight(tmp_path, "gates.toml", "--input", "pose")
    course = course_of_world(REPO / "worlds" / "gates.toml", 1.2)
    flight.add(SetpointPlanner("quad", course, context=flight.context))
    summary = flight.fly()
    run = summary["run"]
    assert run["outcome"] == "completed", run["outcome_message"]
    assert run["controller"] == "funnel"
    # Set-points at 50 Hz (the default for set-points): 33 s of them.
    assert summary["ros2"]["exchanges"] == 1650
    assert run["contacts"] == []
    # Inside the funnel's final width (0.15 m) all the way, and at the course's last waypoint.
    assert run["max_position_error_m"] < 0.15, run["max_position_error_m"]
    assert np.linalg.norm(np.array(run["final_position_world"]) - course.points[-1]) < 0.05


class HoldsStill(rclpy.node.Node):
    """Answers each odometry with its own pose as the set-point (the world's controller holds)."""

    def __init__(self, context):
        super().__init__("holds_still", namespace="quad", context=context)
        self.publisher = self.create_publisher(PoseStamped, "cmd_pose", RELIABLE)
        self.create_subscription(Odometry, "odom", self.answer, RELIABLE)

    def answer(self, odometry):
        message = PoseStamped()
        message.header = odometry.header
        message.pose = odometry.pose.pose
        self.publisher.publish(message)


def vision_world(tmp_path: Path, width: int, height: int, channels: int, samples: int) -> Path:
    """forest_vision.toml with its camera and lidar resized, both at 5 Hz."""
    text = (REPO / "worlds" / "forest_vision.toml").read_text()
    for old, new in (
        ("width = 64", f"width = {width}"),
        ("height = 48", f"height = {height}"),
        ("channels = 16", f"channels = {channels}"),
        ("samples = 360", f"samples = {samples}"),
        ("vertical_fov_deg = [-15.0, 15.0]", "vertical_fov_deg = [-45.0, 5.0]"),
        ("rate_hz = 30.0", "rate_hz = 5.0"),
        ("rate_hz = 10.0", "rate_hz = 5.0"),
        ('"../models/', f'"{REPO}/models/'),
    ):
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "vision.toml"
    path.write_text(text)
    return path


def test_a_depth_image_and_a_lidar_cloud_of_a_megabyte_arrive_whole(tmp_path):
    world = vision_world(tmp_path, 640, 480, 128, 2048)
    flight = Flight(tmp_path, str(world), "--input", "pose", "--duration-s", "2")
    listener = flight.add(HoldsStill(flight.context))
    images, clouds, infos, diagnostics = [], [], [], []
    large = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=5)
    listener.create_subscription(Image, "front/depth", images.append, large)
    listener.create_subscription(CameraInfo, "front/camera_info", infos.append, large)
    listener.create_subscription(PointCloud2, "top/points", clouds.append, large)
    listener.create_subscription(DiagnosticArray, "diagnostics", diagnostics.append, RELIABLE)
    markers, ranges, odom = [], [], []
    latched = QoSProfile(
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
        history=HistoryPolicy.KEEP_LAST,
        depth=1,
    )
    listener.create_subscription(MarkerArray, "/obstacles", markers.append, latched)
    listener.create_subscription(Range, "range_3", ranges.append, qos_profile_sensor_data)
    listener.create_subscription(Odometry, "odom", odom.append, RELIABLE)
    summary = flight.fly()
    assert summary["run"]["outcome"] == "completed", summary["run"]["outcome_message"]
    # 2 s at 5 Hz: images and scans at t = 0, 0.2, …, 1.8 s, every one whole.
    assert [stamp_ns(m.header.stamp) for m in images] == [k * 200_000_000 for k in range(10)]
    image = images[-1]
    assert (image.width, image.height, image.encoding, image.step) == (640, 480, "32FC1", 2560)
    assert len(image.data) == 640 * 480 * 4 >= 1_000_000
    assert image.header.frame_id == "front_optical"
    depth = np.frombuffer(bytes(image.data), dtype="<f4").reshape(480, 640)
    # REP 117: +inf where nothing is within the camera's range, NaN where a pixel dropped out.
    seen = depth[np.isfinite(depth)]
    assert seen.size > 0.5 * depth.size and np.all((seen > 0.05) & (seen < 21.0))
    assert np.isposinf(depth).any() and np.isnan(depth).any()
    assert len(infos) == 10 and infos[0].k[0] == pytest.approx(320.0)
    assert len(clouds) == 10
    cloud = clouds[-1]
    assert cloud.header.frame_id == "base_link" and cloud.point_step == 12
    assert len(cloud.data) == 12 * cloud.width >= 1_000_000
    points = np.frombuffer(bytes(cloud.data), dtype="<f4").reshape(-1, 3)
    assert np.all(np.linalg.norm(points, axis=1) <= 30.5)
    # The world's obstacles, latched: the ground and 60 trees (cylinders, named).
    assert len(markers) == 1 and len(markers[0].markers) == 61
    ground, tree = markers[0].markers[0], markers[0].markers[1]
    assert (ground.type, tree.type, tree.text, tree.header.frame_id) == (1, 3, "tree[0]", "odom")
    # The range finder's downward beam reads the height above the ground (the truth).
    assert len(ranges) >= 90 and ranges[-1].header.frame_id == "range_3"
    assert ranges[-1].range == pytest.approx(odom[-1].pose.pose.position.z, abs=1e-3)
    # The run's state: diagnostics at 10 Hz, and the outcome last.
    assert len(diagnostics) >= 20
    last = diagnostics[-1].status[0]
    assert last.name == "quadsim/outcome" and last.level == b"\x00"  # OK
    assert {v.key: v.value for v in last.values}["outcome"] == "completed"


def test_a_cyclone_dds_reader_gets_tf_and_the_latched_tf_static(tmp_path):
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    from cyclone_tf import TFMessage

    world = vision_world(tmp_path, 64, 48, 16, 360)
    flight = Flight(tmp_path, str(world), "--input", "pose", "--duration-s", "1")
    participant = DomainParticipant(flight.domain)
    tf = DataReader(
        participant, Topic(participant, "rt/tf", TFMessage), qos=Qos(Policy.Reliability.Reliable(1), Policy.History.KeepLast(100))
    )
    latched = Qos(Policy.Reliability.Reliable(1), Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
    tf_static = DataReader(participant, Topic(participant, "rt/tf_static", TFMessage), qos=latched)
    flight.add(HoldsStill(flight.context))
    transforms, statics = [], []

    def take():
        transforms.extend(s for s in tf.take(N=100) if isinstance(s, TFMessage))
        statics.extend(s for s in tf_static.take(N=10) if isinstance(s, TFMessage))

    timer = threading.Thread(target=lambda: [take() or time.sleep(0.002) for _ in iter(lambda: flight.process.poll() is None, False)])
    timer.start()
    flight.fly()
    timer.join()
    take()
    # 1 s at 50 Hz (set-points' default rate): odom → base_link at every exchange, in order.
    stamps = [t.transforms[0].header.stamp.sec * 10**9 + t.transforms[0].header.stamp.nanosec for t in transforms]
    assert stamps == [k * 20_000_000 for k in range(50)]
    first = transforms[0].transforms[0]
    assert (first.header.frame_id, first.child_frame_id) == ("odom", "base_link")
    assert first.transform.translation.z == pytest.approx(1.5)
    # The sensors' frames, latched: the camera's mount and its optical frame, the lidar's.
    frames = {(t.header.frame_id, t.child_frame_id): t.transform for t in statics[-1].transforms}
    beams = {("base_link", f"range_{i}") for i in range(4)}
    assert set(frames) == {("base_link", "front"), ("front", "front_optical"), ("base_link", "top")} | beams
    # The range finder's beam 3 looks down: its frame's x axis turned onto −z (a quarter turn
    # about y).
    down = frames[("base_link", "range_3")].rotation
    assert (down.x, down.y, down.z, down.w) == pytest.approx((0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)))
    optical = frames[("front", "front_optical")].rotation
    assert (optical.x, optical.y, optical.z, optical.w) == pytest.approx((-0.5, 0.5, -0.5, 0.5))
    assert frames[("base_link", "top")].translation.z == pytest.approx(0.08)


def test_the_bag_of_forest_vision_reads_back_in_rosbags_with_every_topic(tmp_path):
    """``quadsim run --bag``: no ROS 2 node, the same topics recorded; read by ``rosbags``."""
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader

    out = tmp_path / "run"
    subprocess.run(
        [quadsim_cli(), "run", str(REPO / "worlds" / "forest_vision.toml"), "--bag", "--out", str(out), "--no-plots", "--quiet"],
        check=True,
        cwd=REPO,
        capture_output=True,
    )
    # The protobuf log of the same run: its image and scan counts are the bag's.
    with open(out / "run.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    logged = {c.topic: summary.statistics.channel_message_counts.get(i, 0) for i, c in summary.channels.items()}
    # 25 s, the state at 100 Hz (t = 0 to 25 s), diagnostics at 10 Hz and the outcome.
    expected = {
        "/clock": ("rosgraph_msgs/msg/Clock", 2501),
        "/quad/odom": ("nav_msgs/msg/Odometry", 2501),
        "/quad/pose": ("geometry_msgs/msg/PoseStamped", 2501),
        "/quad/imu": ("sensor_msgs/msg/Imu", 2501),
        "/tf": ("tf2_msgs/msg/TFMessage", 2501),
        "/quad/rotor_speeds": ("std_msgs/msg/Float64MultiArray", 2501),
        "/quad/diagnostics": ("diagnostic_msgs/msg/DiagnosticArray", 252),
        # The range finder's frames at the first state, the camera's and the lidar's as they
        # first report.
        "/tf_static": ("tf2_msgs/msg/TFMessage", 3),
        "/obstacles": ("visualization_msgs/msg/MarkerArray", 1),
        **{f"/quad/range_{i}": ("sensor_msgs/msg/Range", 2501) for i in range(4)},
        "/quad/front/depth": ("sensor_msgs/msg/Image", logged["/camera/front/depth"]),
        "/quad/front/camera_info": ("sensor_msgs/msg/CameraInfo", logged["/camera/front/calibration"]),
        "/quad/top/points": ("sensor_msgs/msg/PointCloud2", logged["/lidar/top"]),
    }
    counted = {}
    with AnyReader([out / "bag"]) as reader:
        assert {c.topic: (c.msgtype, c.msgcount) for c in reader.connections} == expected
        for connection, timestamp, raw in reader.messages():
            message = reader.deserialize(raw, connection.msgtype)
            counted[connection.topic] = counted.get(connection.topic, 0) + 1
            if connection.topic == "/quad/odom":
                # Each message's log time is its stamp (sim time).
                assert timestamp == message.header.stamp.sec * 10**9 + message.header.stamp.nanosec
                last_odom = message
            if connection.topic == "/quad/imu":
                last_imu = message
            if connection.topic == "/quad/front/depth":
                assert (message.width, message.height, message.encoding) == (64, 48, "32FC1")
    assert counted == {topic: count for topic, (_, count) in expected.items()}
    assert last_odom.child_frame_id == "base_link" and last_odom.header.frame_id == "odom"
    # The sensors' IMU in the world's suite: +g up on average, in base_link.
    assert abs(last_imu.linear_acceleration.z - 9.8) < 1.5 and last_imu.header.frame_id == "base_link"
    # Foxglove's reader for ROS 2 MCAP (mcap-ros2-support) decodes every message too.
    from mcap_ros2.decoder import DecoderFactory

    with open(out / "bag" / "bag_0.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        assert [m.name for m in reader.iter_metadata()] == ["rosbag2"]
        decoded = {}
        for _, channel, _, _ in reader.iter_decoded_messages():
            decoded[channel.topic] = decoded.get(channel.topic, 0) + 1
    assert decoded == counted
    # The run's end position, the same in the bag as in the run's summary.
    final = json.loads((out / "summary.json").read_text())["final_position_world"]
    p = last_odom.pose.pose.position
    assert (p.x, p.y, p.z) == pytest.approx(tuple(final), abs=0.05)


def test_a_swarms_bag_holds_every_vehicle_under_its_namespace_and_one_clock(tmp_path):
    """``quadsim run <swarm> --bag``: one bag, read by ``rosbags``."""
    from rosbags.highlevel import AnyReader

    out = tmp_path / "run"
    world = REPO / "worlds" / "swarms" / "cross.toml"
    subprocess.run([quadsim_cli(), "run", str(world), "--bag", "--out", str(out), "--quiet"], check=True, cwd=REPO, capture_output=True)
    rows = {v["name"]: v for v in json.loads((out / "summary.json").read_text())["vehicles"]}
    names = ["east", "north", "bystander"]
    with AnyReader([out / "bag"]) as reader:
        topics = {c.topic: c.msgcount for c in reader.connections}
        odom = {n: [] for n in names}
        clock, frames = [], set()
        for connection, _, raw in reader.messages():
            message = reader.deserialize(raw, connection.msgtype)
            if connection.topic == "/clock":
                clock.append(message.clock.sec * 10**9 + message.clock.nanosec)
            elif connection.topic == "/tf":
                frames |= {(t.header.frame_id, t.child_frame_id) for t in message.transforms}
            elif connection.topic.endswith("/odom"):
                odom[connection.topic.split("/")[1]].append(message)
    for name in names:
        assert f"/{name}/odom" in topics and f"/{name}/diagnostics" in topics
        assert {m.child_frame_id for m in odom[name]} == {f"{name}/base_link"}
        # Each vehicle's last state in the bag is where its run ended.
        p = odom[name][-1].pose.pose.position
        assert (p.x, p.y, p.z) == pytest.approx(tuple(rows[name]["final_position_world"]), abs=0.05)
    assert frames == {("odom", f"{n}/base_link") for n in names}
    # The two that collided drop out early; the bystander's states go on to the end, and so does
    # the one clock: strictly increasing, once per state time, whoever still flies records it.
    assert len(odom["bystander"]) > len(odom["east"]) + 100
    assert all(b > a for a, b in zip(clock, clock[1:]))
    assert len(clock) == len(odom["bystander"]) and topics["/obstacles"] == 1


class RotorSpeeds(rclpy.node.Node):
    """Answers each odometry with all four rotors at 2 % over the iris's hover speed."""

    def __init__(self, context, speed_rad_s):
        super().__init__("rotor_speeds", namespace="quad", context=context)
        self.speed = speed_rad_s
        self.publisher = self.create_publisher(Float64MultiArray, "cmd_rotor_speeds", RELIABLE)
        self.create_subscription(Odometry, "odom", self.answer, RELIABLE)
        self.odom, self.speeds = [], []
        self.create_subscription(Float64MultiArray, "rotor_speeds", lambda m: self.speeds.append(list(m.data)), qos_profile_sensor_data)

    def answer(self, odometry):
        self.odom.append(odometry)
        self.publisher.publish(Float64MultiArray(data=[self.speed] * 4))


def test_rotor_speeds_fly_through_the_motor_model(tmp_path):
    import re

    urdf = (REPO / "models" / "iris.urdf").read_text()
    mass = float(re.search(r'<mass value="([0-9.]+)"', urdf).group(1))
    k_f = float(re.search(r'motor_constant="([0-9.e-]+)"', urdf).group(1))
    hover = math.sqrt(mass * 9.80665 / 4 / k_f)
    flight = Flight(tmp_path, "iris_hover.toml", "--input", "rotor_speeds", "--rate-hz", "250", "--duration-s", "1")
    node = flight.add(RotorSpeeds(flight.context, 1.02 * hover))
    summary = flight.fly()
    assert summary["run"]["outcome"] == "completed", summary["run"]["outcome_message"]
    # The motors spun up to the command (spin-up 12.5 ms), and 4 % more thrust lifted the vehicle:
    # 0.04 g for about a second, z up by about 0.2 m.
    assert node.speeds[-1] == pytest.approx([1.02 * hover] * 4, rel=1e-3)
    rise = node.odom[-1].pose.pose.position.z - node.odom[0].pose.pose.position.z
    assert 0.1 < rise < 0.25, rise


class Velocity(rclpy.node.Node):
    """0.5 m/s east in odom for 2 s, then a stop."""

    def __init__(self, context):
        super().__init__("velocity", namespace="quad", context=context)
        self.publisher = self.create_publisher(TwistStamped, "cmd_vel", RELIABLE)
        self.create_subscription(Odometry, "odom", self.answer, RELIABLE)

    def answer(self, odometry):
        message = TwistStamped()
        message.header = odometry.header
        message.twist.linear.x = 0.5 if stamp_ns(odometry.header.stamp) < 2_000_000_000 else 0.0
        self.publisher.publish(message)


def test_velocity_setpoints_move_the_world_controllers_reference(tmp_path):
    flight = Flight(tmp_path, "hover.toml", "--input", "velocity", "--duration-s", "6")
    flight.add(Velocity(flight.context))
    summary = flight.fly()
    run = summary["run"]
    assert run["outcome"] == "completed", run["outcome_message"]
    assert run["controller"] == "geometric"
    # From the start (0.5, −0.3, 0.6) m, 2 s at 0.5 m/s east: 1 m further, then held.
    assert run["final_position_world"] == pytest.approx([1.5, -0.3, 0.6], abs=0.03)


def test_without_lockstep_nobody_is_waited_for(tmp_path):
    out = tmp_path / "fast"
    common = ["--input", "pose", "--duration-s", "1", "--json", "--quiet", "--domain-id", str(next(_DOMAINS))]
    fast = json.loads(
        subprocess.run(
            [quadsim_cli(), "ros2", str(REPO / "worlds" / "hover.toml"), "--clock", "fast", "--out", str(out), *common],
            check=True, capture_output=True, text=True, cwd=REPO,
        ).stdout
    )
    # No node: the world's controller holds the start, every exchange published, none awaited.
    assert fast["run"]["outcome"] == "completed" and fast["ros2"]["exchanges"] == 50
    assert fast["run"]["final_position_error_m"] < 1e-3
    real = json.loads(
        subprocess.run(
            [quadsim_cli(), "ros2", str(REPO / "worlds" / "hover.toml"), "--clock", "real_time", "--no-log", *common],
            check=True, capture_output=True, text=True, cwd=REPO,
        ).stdout
    )
    # Real time: a second of flight takes a second of wall clock.
    assert real["ros2"]["wall_s"] >= 0.98 and fast["ros2"]["wall_s"] < real["ros2"]["wall_s"]


def test_bad_ros2_options_are_refused_with_what_is_allowed():
    for args, message in (
        (["--input", "thrust"], "--input thrust: allowed: wrench, rotor_speeds, pose, velocity"),
        (["--clock", "slow"], "--clock slow: allowed: lockstep, real_time, fast"),
        (["--rate-hz", "333"], "ros2 rate_hz = 333 Hz (physics at 1000 Hz): positive, at most the physics rate"),
        (["--input", "rotor_speeds"], "rotor speeds need a vehicle whose rotors have a motor model"),
    ):
        done = subprocess.run(
            [quadsim_cli(), "ros2", str(REPO / "worlds" / "hover.toml"), "--no-log", "--domain-id", "231", *args],
            capture_output=True, text=True, cwd=REPO,
        )
        assert done.returncode == 2, (args, done.stderr)
        assert message in done.stderr, done.stderr


def test_the_imu_models_readings_carry_covariances_from_its_noise(tmp_path):
    """hover_sensors' ADIS16448 (the RotorS/PX4 defaults) sampled at 1 kHz: per axis N² f_s + σ_b²."""
    from rosbags.highlevel import AnyReader

    out = tmp_path / "run"
    subprocess.run(
        [quadsim_cli(), "run", str(REPO / "worlds" / "hover_sensors.toml"), "--bag", "--out", str(out), "--no-plots", "--quiet"],
        check=True, cwd=REPO, capture_output=True,
    )
    gyro = 3.39198e-4**2 * 1000 + math.radians(0.5) ** 2
    accel = 4e-3**2 * 1000 + (0.020 * 9.8) ** 2  # 20 mg as the model takes it
    with AnyReader([out / "bag"]) as reader:
        imu = [
            reader.deserialize(raw, c.msgtype)
            for c, _, raw in reader.messages(connections=[c for c in reader.connections if c.topic == "/quad/imu"])
        ]
    last = imu[-1]
    assert np.allclose(last.angular_velocity_covariance, np.diag([gyro] * 3).ravel(), rtol=1e-9)
    assert np.allclose(last.linear_acceleration_covariance, np.diag([accel] * 3).ravel(), rtol=1e-9)
    # The model's readings, not the truth: noisy about +g up.
    accel_z = np.array([m.linear_acceleration.z for m in imu[200:]])
    assert abs(accel_z.mean() - 9.80665) < 0.3 and accel_z.std() > 0.01
