#!/usr/bin/env python3
"""A ROS 2 controller for quadsim, in rclpy: it flies the vehicle itself, through the paper's
input (collective thrust and body torques, ``geometry_msgs/WrenchStamped`` in ``base_link``).

Each ``nav_msgs/Odometry`` quadsim publishes (pose in ``odom``, twist in ``base_link``) is
answered with one wrench stamped with the odometry's own stamp: in lockstep quadsim waits for
exactly that stamp. The control law is a geometric controller on SO(3) (Lee et al. 2010): a
position PD with gravity feed-forward gives the force vector, its projection on the body z
axis the thrust, and the attitude that points body z along it (at the set-point's yaw) the
attitude error the torques act on.

    quadsim ros2 worlds/hover.toml --input wrench --rate-hz 100 &
    python3 examples/ros2/wrench_controller.py --target 0 0 1

The node runs on sim time (``use_sim_time``: it follows quadsim's ``/clock``).
"""

import argparse
import math
import sys

import numpy as np
import rclpy
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy

GRAVITY_M_S2 = 9.80665


def rotation_from_quaternion(x, y, z, w):
    """The rotation matrix (body to world) of a unit quaternion."""
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def vee(m):
    """The vector of a skew-symmetric matrix."""
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


class GeometricLaw:
    """Position PD and SO(3) attitude PD: (state) -> (thrust N, torque N·m in the body frame)."""

    def __init__(self, mass_kg, inertia_kg_m2, kp=4.0, kd=3.0, k_r=8.0, k_w=3.2):
        self.mass_kg = mass_kg
        self.inertia = np.asarray(inertia_kg_m2, dtype=float)
        self.kp, self.kd, self.k_r, self.k_w = kp, kd, k_r, k_w

    def wrench(self, position_world, velocity_body, rates_body, rotation, target_world, yaw_rad):
        velocity_world = rotation @ velocity_body
        force_world = self.mass_kg * (
            self.kp * (target_world - position_world)
            - self.kd * velocity_world
            + np.array([0.0, 0.0, GRAVITY_M_S2])
        )
        thrust_n = float(force_world @ rotation[:, 2])
        z_d = force_world / np.linalg.norm(force_world)
        x_c = np.array([math.cos(yaw_rad), math.sin(yaw_rad), 0.0])
        y_d = np.cross(z_d, x_c)
        y_d /= np.linalg.norm(y_d)
        r_d = np.column_stack([np.cross(y_d, z_d), y_d, z_d])
        e_r = 0.5 * vee(r_d.T @ rotation - rotation.T @ r_d)
        torque = -self.k_r * e_r - self.k_w * rates_body + np.cross(
            rates_body, self.inertia * rates_body
        )
        return thrust_n, torque


class WrenchController(Node):
    """Answers each odometry with the wrench of :class:`GeometricLaw`, stamped alike."""

    def __init__(self, namespace, target_world, yaw_rad, mass_kg, inertia, context=None):
        super().__init__(
            "wrench_controller",
            namespace=namespace,
            context=context,
            parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)],
        )
        self.law = GeometricLaw(mass_kg, inertia)
        self.target_world = np.asarray(target_world, dtype=float)
        self.yaw_rad = yaw_rad
        reliable = QoSProfile(
            reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10
        )
        self.publisher = self.create_publisher(WrenchStamped, "cmd_wrench", reliable)
        self.subscription = self.create_subscription(Odometry, "odom", self.on_odometry, reliable)
        self.answered = 0

    def command(self, odometry):
        """The wrench answering ``odometry`` (a subclass may change it)."""
        p = odometry.pose.pose.position
        q = odometry.pose.pose.orientation
        v = odometry.twist.twist.linear
        w = odometry.twist.twist.angular
        thrust_n, torque = self.law.wrench(
            np.array([p.x, p.y, p.z]),
            np.array([v.x, v.y, v.z]),
            np.array([w.x, w.y, w.z]),
            rotation_from_quaternion(q.x, q.y, q.z, q.w),
            self.target_world,
            self.yaw_rad,
        )
        message = WrenchStamped()
        message.header.stamp = odometry.header.stamp
        message.header.frame_id = odometry.child_frame_id
        message.wrench.force.z = thrust_n
        message.wrench.torque.x, message.wrench.torque.y, message.wrench.torque.z = (
            float(t) for t in torque
        )
        return message

    def on_odometry(self, odometry):
        message = self.command(odometry)
        if message is not None:
            self.publisher.publish(message)
            self.answered += 1


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--namespace", default="quad")
    parser.add_argument("--target", nargs=3, type=float, default=[0.0, 0.0, 1.0], metavar="M")
    parser.add_argument("--yaw", type=float, default=0.0, metavar="RAD")
    # The paper's quadrotor (models/paper_quad.urdf).
    parser.add_argument("--mass", type=float, default=2.0, metavar="KG")
    parser.add_argument("--inertia", nargs=3, type=float, default=[0.16, 0.16, 0.32])
    args = parser.parse_args(argv)
    rclpy.init()
    node = WrenchController(args.namespace, args.target, args.yaw, args.mass, args.inertia)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
