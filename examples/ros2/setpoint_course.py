#!/usr/bin/env python3
"""A ROS 2 planner for quadsim, in rclpy: it flies a course through position set-points
(``geometry_msgs/PoseStamped`` in ``odom`` on ``cmd_pose``), which the world's own controller —
the funnel controller in ``worlds/gates.toml`` — tracks.

The course is the world file's waypoints (``[trajectory] points``), each leg flown with a
quintic (minimum-jerk) profile that starts and ends at rest, at ``--speed`` on average, facing
along the leg. Each ``nav_msgs/Odometry`` quadsim publishes is answered with the set-point of
its stamp: in lockstep quadsim waits for exactly that stamp.

    quadsim ros2 worlds/gates.toml --input pose &
    python3 examples/ros2/setpoint_course.py worlds/gates.toml
"""

import argparse
import math
import sys
import tomllib

import numpy as np
import rclpy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy


class Course:
    """Waypoints flown leg by leg, each with a quintic profile from rest to rest."""

    def __init__(self, points, speed_m_s, start_s=1.0):
        self.points = [np.asarray(p, dtype=float) for p in points]
        self.start_s = start_s
        self.durations = [
            max(np.linalg.norm(b - a) / speed_m_s, 1e-3) for a, b in zip(self.points, self.points[1:])
        ]

    @property
    def end_s(self):
        return self.start_s + sum(self.durations)

    def sample(self, t_s):
        """(position, yaw) at ``t_s``."""
        t = t_s - self.start_s
        for a, b, d in zip(self.points, self.points[1:], self.durations):
            if t <= d:
                tau = max(t, 0.0) / d
                s = tau**3 * (10 - 15 * tau + 6 * tau * tau)
                return a + s * (b - a), math.atan2(b[1] - a[1], b[0] - a[0])
            t -= d
        a, b = self.points[-2], self.points[-1]
        return b, math.atan2(b[1] - a[1], b[0] - a[0])


class SetpointPlanner(Node):
    """Answers each odometry with the course's set-point at its stamp."""

    def __init__(self, namespace, course, context=None):
        super().__init__(
            "setpoint_planner",
            namespace=namespace,
            context=context,
            parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)],
        )
        self.course = course
        reliable = QoSProfile(
            reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10
        )
        self.publisher = self.create_publisher(PoseStamped, "cmd_pose", reliable)
        self.subscription = self.create_subscription(Odometry, "odom", self.on_odometry, reliable)

    def on_odometry(self, odometry):
        t = odometry.header.stamp.sec + odometry.header.stamp.nanosec * 1e-9
        position, yaw = self.course.sample(t)
        message = PoseStamped()
        message.header.stamp = odometry.header.stamp
        message.header.frame_id = odometry.header.frame_id
        message.pose.position.x, message.pose.position.y, message.pose.position.z = (
            float(v) for v in position
        )
        message.pose.orientation.z = math.sin(yaw / 2)
        message.pose.orientation.w = math.cos(yaw / 2)
        self.publisher.publish(message)


def course_of_world(path, speed_m_s):
    """The course through the waypoints of the world file at ``path``."""
    with open(path, "rb") as f:
        world = tomllib.load(f)
    return Course(world["trajectory"]["points"], speed_m_s)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("world", help="a world file with [trajectory] points (worlds/gates.toml)")
    parser.add_argument("--namespace", default="quad")
    parser.add_argument("--speed", type=float, default=1.2, metavar="M_S")
    args = parser.parse_args(argv)
    rclpy.init()
    node = SetpointPlanner(args.namespace, course_of_world(args.world, args.speed))
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
