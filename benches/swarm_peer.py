"""Many drones in one world, quadsim beside crazyflow, in one run.

quadsim: ``quadsim bench <world> --swarm N,…`` — N vehicles of the world (the paper's quadrotor
under its funnel controller and both UIOs, Table 1 disturbances) hovering on a 2.5 m grid in one
rapier world with every collider live and the ground, contacts detected every step, at 1 kHz;
beside it the contact-free fleet of the same vehicles. crazyflow (``pip install crazyflow``, JAX on
the CPU): ``Sim(n_worlds=1, n_drones=N, device="cpu")`` stepped one physics step at a time with its
defaults (first-principles dynamics, attitude control, 500 Hz). The work of a step differs — a
closed loop with observers and contacts against crazyflow's controller and dynamics — so the
figures say what each simulator delivers per drone and second, not which is faster at the same
model.

    python benches/swarm_peer.py --quadsim target/fastest/quadsim [--quick]

Build the tool with the figures' profile first: ``cargo build --profile fastest -p quadsim-cli``.
Prints one JSON object: per N, quadsim's µs per vehicle-step (swarm and fleet) and crazyflow's µs
per drone-step, and each one's drone-steps per second.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import subprocess
import sys
import time

SIZES = (10, 100, 1000)


def quadsim(binary: str, world: str, sizes, steps: int, repeat: int):
    out = subprocess.run(
        [binary, "bench", world, "--steps", str(steps), "--repeat", str(repeat), "--json",
         "--swarm", ",".join(str(n) for n in sizes)],
        check=True, capture_output=True, text=True,
    ).stdout
    rows = json.loads(out)["swarm"]
    return [
        {
            "drones": r["vehicles"],
            "swarm_us_per_drone_step": r["contacts_on_us_per_vehicle_step"],
            "fleet_us_per_drone_step": r["fleet_us_per_vehicle_step"],
            "swarm_drone_steps_per_s": 1e6 / r["contacts_on_us_per_vehicle_step"],
        }
        for r in rows
    ]


def crazyflow(n: int, calls: int, repeat: int):
    try:
        with contextlib.redirect_stdout(sys.stderr):
            import crazyflow as cf
            from crazyflow.sim import Sim
    except ImportError:
        return None
    import jax

    sim = Sim(n_worlds=1, n_drones=n, device="cpu")
    sim.reset()
    sim.step(1)  # compiles
    jax.block_until_ready(sim.data)
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(calls):
            sim.step(1)
        jax.block_until_ready(sim.data)
        best = min(best, (time.perf_counter() - start) / calls)
    return {
        "version": getattr(cf, "__version__", "unknown"),
        "drones": n,
        "us_per_drone_step": best / n * 1e6,
        "drone_steps_per_s": n / best,
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quadsim", default=os.path.join("target", "fastest", "quadsim"))
    parser.add_argument("--world", default=os.path.join("worlds", "paper_case1.toml"))
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    args = parser.parse_args()
    scale = 10 if args.quick else 1
    result = {
        "cores": os.cpu_count(),
        "quadsim": quadsim(args.quadsim, args.world, SIZES, 20000 // scale, 3),
        "crazyflow": [c for c in (crazyflow(n, max(5, 2000 // scale), 3) for n in SIZES) if c],
    }
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
