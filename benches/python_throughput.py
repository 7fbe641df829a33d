"""Throughput of the Python face, printed as JSON (a benchmark, not a test).

    python benches/python_throughput.py [--quick]

* ``single_env``: one ``QuadsimEnv.step`` (Python, gymnasium's API) against the Rust
  environment's own step (``_quadsim.Env.step``, the same world, the same action), both per
  control period; the difference is the Python layer's cost.
* ``vector_env``: ``QuadsimVectorEnv.step`` at N = 1, 100, 1000 on the model and rapier backends:
  environment steps/s and physics steps/s (one control period of the world is
  physics_rate/control_rate physics steps).
* ``depth_vector_env``: ``QuadsimVectorEnv.step`` on ``forest_depth`` (a 64 x 48 depth camera at
  30 Hz, the observation a ``Dict`` with the batch of N images) at N = 100: environment steps/s
  and the camera's images rendered per second across the N vehicles (a control period of 2 ms
  renders a new image in 2/33 of the periods), against the same world without the image in the
  observation (``depth=False``: the camera still renders; the difference is the batch of images).
* ``crazyflow``: the same figures for crazyflow (JAX, CPU) when it is installed, in the same run.

Measure a release build (``pip install ./python``); a test build (``--profile dev``) is slower.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time

import numpy as np

import quadsim
from quadsim import _quadsim
from quadsim.gym import QuadsimEnv, QuadsimVectorEnv


def best_of(repeat, f):
    times = []
    for _ in range(repeat):
        times.append(f())
    return min(times)


def per_call(f, calls):
    start = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - start) / calls


def single_env(world, calls, repeat):
    env = QuadsimEnv(world, backend="model", initial_spread_m=0.0)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape)
    steps = [0]

    def python_step():
        steps[0] += 1
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()

    raw = env._env

    def rust_step():
        r = raw.step(action)
        if r[2] or r[3]:
            raw.reset(None)

    python_s = best_of(repeat, lambda: per_call(python_step, calls))
    rust_s = best_of(repeat, lambda: per_call(rust_step, calls))
    return {
        "world": world,
        "python_step_us": python_s * 1e6,
        "rust_env_step_us": rust_s * 1e6,
        "python_overhead_us": (python_s - rust_s) * 1e6,
    }


def vector_env(world, backend, n, calls, repeat):
    s = quadsim.Scenario.load(quadsim.world_path(world))
    physics_per_step = round(s.physics_rate_hz / s.control_rate_hz)
    env = QuadsimVectorEnv(world, num_envs=n, backend=backend)
    env.reset(seed=0)
    actions = np.zeros(env.action_space.shape)
    seconds = best_of(repeat, lambda: per_call(lambda: env.step(actions), calls))
    return {
        "world": world,
        "backend": backend,
        "num_envs": n,
        "env_steps_per_s": n / seconds,
        "physics_steps_per_s": n * physics_per_step / seconds,
        "us_per_world_step": seconds / (n * physics_per_step) * 1e6,
    }


def depth_vector_env(n, calls, repeat):
    s = quadsim.Scenario.load(quadsim.world_path("forest_depth"))
    physics_per_step = round(s.physics_rate_hz / s.control_rate_hz)
    out = {"world": "forest_depth", "backend": "model", "num_envs": n}
    for key, depth in (("with_images", True), ("without_images", False)):
        env = QuadsimVectorEnv("forest_depth", num_envs=n, backend="model", action="residual", depth=depth)
        env.reset(seed=0)
        actions = np.zeros(env.action_space.shape)
        seconds = best_of(repeat, lambda: per_call(lambda: env.step(actions), calls))
        out[key] = {
            "env_steps_per_s": n / seconds,
            "us_per_world_step": seconds / (n * physics_per_step) * 1e6,
        }
    # The camera renders every 33 physics steps (30 Hz at 1 kHz, rounded).
    out["images_rendered_per_s"] = out["with_images"]["env_steps_per_s"] * physics_per_step / 33
    out["images_observed_per_s"] = out["with_images"]["env_steps_per_s"]
    return out


def crazyflow(n, calls, repeat):
    try:
        # crazyflow's import prints to stdout (optional back-ends it did not find): keep the
        # JSON on stdout clean.
        with contextlib.redirect_stdout(sys.stderr):
            import crazyflow
            from crazyflow.sim import Sim
    except ImportError:
        return None
    import jax

    sim = Sim(n_worlds=n, device="cpu")
    sim.reset()
    sim.step(1)  # compiles
    jax.block_until_ready(sim.data)

    def timed():
        start = time.perf_counter()
        for _ in range(calls):
            sim.step(1)
        jax.block_until_ready(sim.data)
        return (time.perf_counter() - start) / calls

    seconds = best_of(repeat, timed)
    return {
        "version": crazyflow.__version__ if hasattr(crazyflow, "__version__") else "0.4.0",
        "num_envs": n,
        "physics_steps_per_s": n / seconds,
        "us_per_world_step": seconds / n * 1e6,
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="fewer calls (a smoke run)")
    args = parser.parse_args()
    scale = 10 if args.quick else 1
    out = {
        "cores": os.cpu_count(),
        "single_env": single_env("hover", 20000 // scale, 5),
        "vector_env": [],
        "depth_vector_env": None,
        "crazyflow": [],
    }
    for backend in ("model", "rapier"):
        for n in (1, 100, 1000):
            calls = max(5, (20000 // n) // scale)
            out["vector_env"].append(vector_env("hover", backend, n, calls, 3))
    out["depth_vector_env"] = depth_vector_env(100, max(5, 200 // scale), 3)
    for n in (1, 100, 1000):
        c = crazyflow(n, max(5, (2000 // n) // scale), 3)
        if c is not None:
            out["crazyflow"].append(c)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
