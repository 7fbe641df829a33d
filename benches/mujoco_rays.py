"""The peer figure beside `quadsim bench`'s "one depth image": MuJoCo's own ray caster
(``mujoco.mj_multiRay``, the C function behind its rangefinders) casting the 64 x 48 rays of
``worlds/forest_depth.toml``'s camera into the same forest — its 60 trunks as MuJoCo cylinders and
the ground as a plane — from the poses quadsim's camera took them from along the flight, timed
image by image (the fastest of 5 per pose, the median over the poses). Also checks that both
see the same: the share of pixels whose depths agree within the camera's noise. A benchmark, not
a test; needs ``pip install mujoco`` and the quadsim package.

    python benches/mujoco_rays.py
"""

import json
import time

import mujoco
import numpy as np

import quadsim
from quadsim.gym import QuadsimEnv

POSES = 150


def quat_to_matrix(w, x, y, z):
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def main():
    world = quadsim.world_path("forest_depth")
    obstacles, _ = QuadsimEnv(world, backend="model")._env.scene_static()
    geoms = ['<geom type="plane" size="100 100 0.1"/>']
    for kind, p in obstacles:
        assert kind == "circle"
        x, y, r, z0, z1 = p
        geoms.append(
            f'<geom type="cylinder" pos="{x} {y} {0.5 * (z0 + z1)}" size="{r} {0.5 * (z1 - z0)}"/>'
        )
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody>" + "".join(geoms) + "</worldbody></mujoco>"
    )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    # The camera of forest_depth.toml: 64 x 48, 90°, 5 cm ahead, pitched 10° down, 20 m.
    width, height, fx, max_depth = 64, 48, 32.0, 20.0
    cx, cy = (width - 1) / 2, (height - 1) / 2
    u, v = np.meshgrid(np.arange(width), np.arange(height))
    optical = np.stack([(u - cx) / fx, (v - cy) / fx, np.ones_like(u, dtype=float)], -1).reshape(-1, 3)
    optical_to_link = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], dtype=float)
    mount = rpy_matrix(0.0, 0.1745, 0.0)
    sim = quadsim.Scenario.load(world).simulation(backend="model")
    times, agree = [], []
    geomid = np.zeros(width * height, dtype=np.int32)
    dist = np.zeros(width * height)
    for k in range(POSES):
        state = sim.state
        r_body = quat_to_matrix(*state["attitude_quat"])
        origin = state["position_world"] + r_body @ np.array([0.05, 0.0, 0.0])
        directions = optical @ (r_body @ mount @ optical_to_link).T
        lengths = np.linalg.norm(directions, axis=1)
        unit = np.ascontiguousarray((directions / lengths[:, None]).reshape(-1))
        cutoff = max_depth * lengths.max()
        best = np.inf
        for _ in range(5):
            start = time.perf_counter()
            mujoco.mj_multiRay(model, data, origin, unit, None, 1, -1, geomid, dist, None, width * height, cutoff)
            best = min(best, time.perf_counter() - start)
        times.append(best * 1e6)
        depth = np.where(geomid >= 0, dist / lengths, np.inf)
        depth = np.where(depth > max_depth, np.inf, depth)
        sim.step()  # quadsim's camera renders the pose `state` at this step's start
        ours = sim.sensors["front"].reshape(-1)
        seen = ~np.isnan(ours)
        both_far = np.isinf(ours) & np.isinf(depth)
        with np.errstate(invalid="ignore"):
            close = np.abs(ours - depth) <= 0.05 * np.minimum(ours, depth) + 1e-3
        agree.append(np.mean((both_far | close)[seen]))
        for _ in range(32):
            sim.step()
    print(
        json.dumps(
            {
                "mujoco": mujoco.__version__,
                "rays": width * height,
                "obstacles": len(obstacles) + 1,
                "poses": POSES,
                "mj_multiRay_us_per_image_median": float(np.median(times)),
                "share_of_pixels_agreeing_with_quadsim": float(np.mean(agree)),
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
