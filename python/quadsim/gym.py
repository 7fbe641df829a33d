"""gymnasium environments of quadsim worlds.

One ``step`` is one control period of the world. The **observation** (``float64``) is, in order:
the position error ``p - p_ref`` (world frame, m, 3), the velocity error (world, m/s, 3), the
attitude as the body-to-world rotation matrix (row-major, 9), the body rates (rad/s, 3) and, when
the world has a range finder, its beams (m). It is the true state.

The **action** is in ``[-1, 1]`` and mapped to the vehicle's limits, ``0`` being hover:

* ``"rotor_thrusts"``: one number per rotor (-1 its least thrust, 0 its share of the hover
  thrust, +1 its most);
* ``"thrust_torque"``: collective thrust (-1 least, 0 hover, +1 most) and body torques about x,
  y, z (+-1 the most the rotor layout makes about that axis);
* ``"residual"``: four numbers added to the world's own controller's command in thrust-torque
  form, scaled by ``residual_scale`` (0.25) of those ranges: a policy learns on top of a certified
  controller.

The **reward** of a step is ``-1.0 * |e_p| - 0.1 * |e_v| - 0.01 * mean(a**2)``, and ``-100`` more
on the step that ends in a crash (weights: ``reward_weights=(tracking, velocity, effort,
crash)``). ``terminated`` on a collision, a non-finite state or command, or a fly-away;
``truncated`` at the world's duration. ``info["cost"]`` is 1 on a step whose true position error
is outside the funnel of the world's funnel controller (the safety-gymnasium convention for
constrained RL), 0 otherwise and without a funnel; ``info["funnel_margin"]`` is ``B_i(t) - |e_i|``
per axis (inf without a funnel).

``reset(seed=...)`` moves the world's initial position by a uniform draw in +-``initial_spread_m``
(0.1 m) per axis: the same seed gives bit-identical episodes.

**Seeing**: in a world with a depth camera (``quadsim/ForestDepth-v0``) the observation is a
``Dict`` of ``state`` (the vector above) and ``depth`` (the camera's latest image, height x width,
``float32``, metres along the optical axis, clipped to ``[0, max_depth_m]``: beyond range and
dropped pixels read the maximum, nearer than the minimum reads 0); with ``lidar=True`` and a
lidar in the world, ``lidar`` too (channels x samples, its ranges, clipped the same way). The
image is the one taken at the camera's rate, so it may be up to a camera period old.
``depth=False`` leaves the image out; ``flatten=True`` makes the observation one ``float64``
vector, the state then the image row by row (then the lidar). The vector environment returns the
same ``Dict`` with each entry batched (one array of N images, written by the engine in one pass).
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, SupportsFloat, Tuple, Union

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _quadsim
from .render import SceneRenderer, trail_point

__all__ = ["QuadsimEnv", "QuadsimVectorEnv", "register_environments", "ENV_IDS"]

#: The registered environment ids and their worlds.
ENV_IDS = {
    "quadsim/Hover-v0": "hover",
    "quadsim/PaperCase1-v0": "paper_case1",
    "quadsim/Forest-v0": "forest",
    "quadsim/ForestDepth-v0": "forest_depth",
}



def _float(x: Optional[float]) -> Optional[float]:
    # None: the Rust engine's default (EnvOptions::default, the one place the defaults live).
    return None if x is None else float(x)


def _scenario(world: Any) -> "_quadsim.Scenario":
    from . import Scenario, world_path

    if isinstance(world, Scenario):
        return world._inner
    if isinstance(world, _quadsim.Scenario):
        return world
    path = os.fspath(world)
    from . import WORLDS

    if path in WORLDS:
        path = world_path(path)
    return _quadsim.Scenario.load(path)


def _spaces(env: Any, action_len: int) -> Tuple[spaces.Box, spaces.Box]:
    obs_len = env.observation_len
    low = np.full(obs_len, -np.inf)
    high = np.full(obs_len, np.inf)
    beams = obs_len - 18
    if beams > 0:
        low[18:] = 0.0
        high[18:] = env.max_range_m
    observation = spaces.Box(low=low, high=high, dtype=np.float64)
    action = spaces.Box(low=-1.0, high=1.0, shape=(action_len,), dtype=np.float64)
    return observation, action


class _Observation:
    """How an environment's observation is made of its state and its images."""

    def __init__(self, engine: Any, state: spaces.Box, depth: Optional[bool], lidar: bool, flatten: bool) -> None:
        layout = engine.images
        self.depth = layout["depth"] if depth in (None, True) else None
        if depth is True and self.depth is None:
            raise ValueError("depth=True: the world has no depth camera ([[sensors]] type = \"depth_camera\")")
        self.lidar = layout["lidar"] if lidar else None
        if lidar and self.lidar is None:
            raise ValueError("lidar=True: the world has no lidar ([[sensors]] type = \"lidar\")")
        self.flatten = flatten
        self.images = self.depth is not None or self.lidar is not None
        parts: Dict[str, spaces.Space] = {"state": state}
        for key, sensor in (("depth", self.depth), ("lidar", self.lidar)):
            if sensor is not None:
                _, rows, cols, max_m = sensor
                parts[key] = spaces.Box(0.0, float(max_m), shape=(rows, cols), dtype=np.float32)
        if not self.images:
            self.space: spaces.Space = state
        elif flatten:
            low = np.concatenate([parts[k].low.ravel().astype(np.float64) for k in parts])
            high = np.concatenate([parts[k].high.ravel().astype(np.float64) for k in parts])
            self.space = spaces.Box(low=low, high=high, dtype=np.float64)
        else:
            self.space = spaces.Dict(parts)

    def make(self, state: np.ndarray, images: Tuple[Any, Any]) -> Any:
        """The observation of ``state`` and ``images`` (``read_images()``'s pair)."""
        if not self.images:
            return state
        parts = {"state": state}
        if self.depth is not None:
            parts["depth"] = images[0]
        if self.lidar is not None:
            parts["lidar"] = images[1]
        if self.flatten:
            batched = state.ndim == 2
            rows = state.shape[0] if batched else None
            pieces = [
                v.reshape(rows, -1) if batched else v.reshape(-1) for v in parts.values()
            ]
            return np.concatenate(pieces, axis=-1).astype(np.float64)
        return parts


class QuadsimEnv(gymnasium.Env):
    """A quadsim world as a gymnasium environment (see the module's documentation)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        world: Any = "hover",
        action: Optional[str] = None,
        backend: Optional[str] = None,
        render_mode: Optional[str] = None,
        initial_spread_m: Optional[float] = None,
        residual_scale: Optional[float] = None,
        reward_weights: Optional[Tuple[float, float, float, float]] = None,
        depth: Optional[bool] = None,
        lidar: bool = False,
        flatten: bool = False,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: allowed: None, 'rgb_array'")
        self._scenario = _scenario(world)
        self._env = _quadsim.Env(
            self._scenario,
            action,
            backend,
            _float(initial_spread_m),
            _float(residual_scale),
            None if reward_weights is None else tuple(float(w) for w in reward_weights),
        )
        state_space, self.action_space = _spaces(self._env, self._env.action_len)
        self._observation = _Observation(self._env, state_space, depth, lidar, flatten)
        self.observation_space = self._observation.space
        self.render_mode = render_mode
        self.action_kind = self._env.action_kind
        self.max_episode_steps = self._env.max_episode_steps
        self._seeded = False
        self._trail: List[List[float]] = []
        self._renderer: Optional[SceneRenderer] = None

    def _observe(self, state: np.ndarray) -> Any:
        if not self._observation.images:
            return state
        return self._observation.make(state, self._env.read_images())

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            rust_seed: Optional[int] = int(seed) % (1 << 64)
        elif not self._seeded:
            rust_seed = int(self.np_random.integers(0, 1 << 63))
        else:
            rust_seed = None
        self._seeded = True
        obs = self._env.reset(rust_seed)
        self._trail = []
        if self._renderer is not None:
            self._renderer.reset()
        if self.render_mode is not None:
            position, _, _ = self._env.scene()
            self._trail.append(trail_point(position))
        return self._observe(obs), {}

    def step(
        self, action: Any
    ) -> Tuple[np.ndarray, SupportsFloat, bool, bool, Dict[str, Any]]:
        obs, reward, terminated, truncated, cost, margin, outcome = self._env.step(
            np.ascontiguousarray(action, dtype=np.float64).reshape(-1)
        )
        info: Dict[str, Any] = {"cost": cost, "funnel_margin": np.array(margin)}
        if outcome is not None:
            info["outcome"] = outcome
        if self.render_mode is not None:
            position, _, _ = self._env.scene()
            self._trail.append(trail_point(position))
        return self._observe(obs), reward, terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """With ``render_mode="rgb_array"``: the world from above and from the side, to scale,
        with the obstacles, the reference path in its funnel tube, the trail, the vehicle, the
        reference and, with a depth camera, its latest image (see :mod:`quadsim.render`)."""
        if self.render_mode is None:
            return None
        if self._renderer is None:
            obstacles, path = self._env.scene_static()
            camera = self._env.images["depth"]
            self._renderer = SceneRenderer(
                obstacles,
                path,
                None if camera is None else (camera[1], camera[2]),
                None if camera is None else camera[3],
            )
        position, reference, _ = self._env.scene()
        depth = self._env.read_images()[0] if self._renderer.depth_shape else None
        return self._renderer.frame(position, reference, self._trail, depth)


class QuadsimVectorEnv(VectorEnv):
    """``num_envs`` environments of one world stepped in one call into Rust, with the GIL
    released, across the machine's cores, with gymnasium 1.x's next-step autoreset. Environment
    ``i`` of a reset with ``seed`` is seeded ``seed + i`` and flies bit for bit as a
    :class:`QuadsimEnv` reset with that seed. ``info`` holds ``cost`` and ``funnel_margin`` as
    arrays."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        world: Any = "hover",
        num_envs: int = 1,
        action: Optional[str] = None,
        backend: Optional[str] = None,
        initial_spread_m: Optional[float] = None,
        residual_scale: Optional[float] = None,
        reward_weights: Optional[Tuple[float, float, float, float]] = None,
        depth: Optional[bool] = None,
        lidar: bool = False,
        flatten: bool = False,
    ) -> None:
        self._scenario = _scenario(world)
        self._vec = _quadsim.VecEnv(
            self._scenario,
            int(num_envs),
            action,
            backend,
            _float(initial_spread_m),
            _float(residual_scale),
            None if reward_weights is None else tuple(float(w) for w in reward_weights),
        )
        self.num_envs = int(num_envs)
        state_space, self.single_action_space = _spaces(self._vec, self._vec.action_len)
        self._observation = _Observation(self._vec, state_space, depth, lidar, flatten)
        self.single_observation_space = self._observation.space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self._seeded = False

    def reset(
        self,
        *,
        seed: Optional[Union[int, Sequence[int]]] = None,
        options: Optional[Dict[str, Any]] = None,
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        if seed is None and not self._seeded:
            seed = int(np.random.SeedSequence().generate_state(1, dtype=np.uint64)[0] >> 1)
        if seed is None:
            seeds = None
        elif isinstance(seed, (int, np.integer)):
            seeds = [(int(seed) + i) % (1 << 64) for i in range(self.num_envs)]
        else:
            seeds = [int(s) % (1 << 64) for s in seed]
        self._seeded = True
        return self._observe(self._vec.reset(seeds)), {}

    def _observe(self, state: np.ndarray) -> Any:
        if not self._observation.images:
            return state
        return self._observation.make(state, self._vec.read_images())

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        actions = np.ascontiguousarray(actions, dtype=np.float64).reshape(
            self.num_envs, -1
        )
        obs, rewards, terminated, truncated, cost, margin = self._vec.step(actions)
        return (
            self._observe(obs),
            rewards,
            terminated,
            truncated,
            {"cost": cost, "funnel_margin": margin},
        )


def register_environments() -> None:
    """Registers ``quadsim/Hover-v0``, ``quadsim/PaperCase1-v0``, ``quadsim/Forest-v0`` and
    ``quadsim/ForestDepth-v0`` (done on ``import quadsim``)."""
    for env_id, world in ENV_IDS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="quadsim.gym:QuadsimEnv",
            vector_entry_point="quadsim.gym:QuadsimVectorEnv",
            kwargs={"world": world},
        )
