#!/usr/bin/env python3
"""Lockstep with a ROS 2 node, measured: ``quadsim ros2 worlds/hover.toml --input wrench`` flown
by the Rust example node (``crates/quadsim-ros2/examples/rust_controller.rs``) and by the rclpy
one (``examples/ros2/wrench_controller.py``), one after the other in this run, each at the same
exchange rate: control periods per second and the round trip (observation published → its
command taken) at p50 and p99. Prints a JSON report on stdout.

    cargo build -p quadsim-cli --features quadsim-cli/ros2 -p quadsim-ros2 --example rust_controller
    target/python-venv/bin/python benches/ros2_lockstep.py [--rate-hz 500] [--duration-s 10]

It needs rclpy (python/tests/requirements-ros2.txt). Each flight uses a domain of its own.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def binary(name, profile):
    path = REPO / "target" / profile / name
    if not path.is_file():
        sys.exit(f"{path}: build it first (see this script's docstring)")
    return str(path)


def fly(node_command, domain, args, profile):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    node = subprocess.Popen(node_command, env=env, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        done = subprocess.run(
            [
                binary("quadsim", profile),
                "ros2",
                "worlds/hover.toml",
                "--input",
                "wrench",
                "--rate-hz",
                str(args.rate_hz),
                "--duration-s",
                str(args.duration_s),
                "--no-log",
                "--json",
                "--quiet",
            ],
            env=env,
            cwd=REPO,
            check=True,
            capture_output=True,
            text=True,
        )
    finally:
        node.terminate()
        node.wait(timeout=10)
    summary = json.loads(done.stdout)
    ros2 = summary["ros2"]
    return {
        "outcome": summary["run"]["outcome"],
        "exchanges": ros2["exchanges"],
        "periods_per_s": round(ros2["periods_per_s"], 1),
        "round_trip_p50_ms": ros2["round_trip_p50_ms"],
        "round_trip_p99_ms": ros2["round_trip_p99_ms"],
        "final_position_error_m": summary["run"]["final_position_error_m"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rate-hz", type=float, default=500.0)
    parser.add_argument("--duration-s", type=float, default=10.0)
    parser.add_argument("--profile", default="debug", help="the cargo profile's folder in target/")
    args = parser.parse_args()
    report = {
        "world": "worlds/hover.toml",
        "rate_hz": args.rate_hz,
        "duration_s": args.duration_s,
        "rust": fly([binary("examples/rust_controller", args.profile)], 201, args, args.profile),
        "rclpy": fly([sys.executable, "examples/ros2/wrench_controller.py"], 202, args, args.profile),
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
