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

__all__ = ["QuadsimEnv", "QuadsimVectorEnv", "register_environments", "ENV_IDS"]

#: The registered environment ids and their worlds.
ENV_IDS = {
    "quadsim/Hover-v0": "hover",
    "quadsim/PaperCase1-v0": "paper_case1",
    "quadsim/Forest-v0": "forest",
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
    if path in ("hover", "paper_case1", "forest"):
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
        self.observation_space, self.action_space = _spaces(self._env, self._env.action_len)
        self.render_mode = render_mode
        self.action_kind = self._env.action_kind
        self.max_episode_steps = self._env.max_episode_steps
        self._seeded = False
        self._trail: List[Tuple[float, float]] = []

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
        return obs, {}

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
            self._trail.append((position[0], position[1]))
        return obs, reward, terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        """With ``render_mode="rgb_array"``: a top-down view (400 x 400 x 3, uint8) of the
        obstacles (grey), the vehicle's trail (blue), the vehicle and the reference (red)."""
        if self.render_mode is None:
            return None
        position, reference, circles = self._env.scene()
        return _top_down(position, reference, circles, self._trail)


def _top_down(
    position: Sequence[float],
    reference: Sequence[float],
    circles: Sequence[Tuple[float, float, float]],
    trail: Sequence[Tuple[float, float]],
    size: int = 400,
) -> np.ndarray:
    xs = [position[0], reference[0]] + [c[0] for c in circles] + [p[0] for p in trail]
    ys = [position[1], reference[1]] + [c[1] for c in circles] + [p[1] for p in trail]
    cx, cy = (min(xs) + max(xs)) / 2.0, (min(ys) + max(ys)) / 2.0
    half = max(max(xs) - min(xs), max(ys) - min(ys), 2.0) / 2.0 + 1.0
    scale = size / (2.0 * half)
    image = np.full((size, size, 3), 255, dtype=np.uint8)
    rows, cols = np.mgrid[0:size, 0:size]
    wx = cx + (cols + 0.5 - size / 2.0) / scale
    wy = cy - (rows + 0.5 - size / 2.0) / scale

    def disc(x: float, y: float, r: float, color: Tuple[int, int, int]) -> None:
        image[(wx - x) ** 2 + (wy - y) ** 2 <= r * r] = color

    for x, y, r in circles:
        disc(x, y, r, (150, 150, 160))
    for x, y in trail:
        disc(x, y, 1.5 / scale, (40, 90, 220))
    disc(reference[0], reference[1], 4.0 / scale, (220, 40, 40))
    disc(position[0], position[1], 5.0 / scale, (20, 60, 200))
    return image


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
        self.single_observation_space, self.single_action_space = _spaces(
            self._vec, self._vec.action_len
        )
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
        return self._vec.reset(seeds), {}

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        actions = np.ascontiguousarray(actions, dtype=np.float64).reshape(
            self.num_envs, -1
        )
        obs, rewards, terminated, truncated, cost, margin = self._vec.step(actions)
        return obs, rewards, terminated, truncated, {"cost": cost, "funnel_margin": margin}


def register_environments() -> None:
    """Registers ``quadsim/Hover-v0``, ``quadsim/PaperCase1-v0`` and ``quadsim/Forest-v0``
    (done on ``import quadsim``)."""
    for env_id, world in ENV_IDS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="quadsim.gym:QuadsimEnv",
            vector_entry_point="quadsim.gym:QuadsimVectorEnv",
            kwargs={"world": world},
        )
