"""A swarm world as a PettingZoo parallel environment: one agent per vehicle.

>>> from quadsim.pettingzoo import parallel_env
>>> env = parallel_env("formation")
>>> observations, infos = env.reset(seed=0)
>>> sorted(observations)
['q0', 'q1', 'q2', 'q3']

Each agent's action is its vehicle's command normalised to [-1, 1] (thrust and body torques,
as :class:`quadsim.gym.QuadsimEnv`'s ``thrust_torque`` action, or another action kind); its observation is the single
vehicle's (position error, velocity error, attitude, body rates, …, range-finder beams) followed,
for every other vehicle in the swarm's order, by its position and velocity relative to this one
(world frame, m and m/s; zeros once that vehicle has left). Each agent's reward is the single
vehicle's (tracking, velocity, effort, crash). A contact ends the agents in it (``terminated``,
``infos[agent]["outcome"]`` names it: ``vehicle_collision``, ``collision``); what it does to the
others is the world's ``[swarm] on_contact`` (``stop``: they are truncated).

Worlds: ``parallel_env(world)`` takes a path to a swarm world file, or the name of one shipped with
the package (``formation``, ``cross``).
"""

from __future__ import annotations

import functools
import os
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from . import _quadsim

_HERE = os.path.dirname(os.path.abspath(__file__))

#: The swarm worlds shipped with the package (copies of the repository's ``worlds/swarms/``).
SWARM_WORLDS = ("formation", "cross")


def swarm_world_path(name: str) -> str:
    """The path of a swarm world shipped with the package."""
    if name not in SWARM_WORLDS:
        raise ValueError(f"swarm world {name!r}: allowed: {', '.join(SWARM_WORLDS)}")
    return os.path.join(_HERE, "worlds", "swarms", f"{name}.toml")


class QuadsimParallelEnv(ParallelEnv):
    """A swarm world's vehicles as the agents of one PettingZoo parallel environment."""

    metadata = {"name": "quadsim_swarm_v0", "render_modes": []}

    def __init__(
        self,
        world: str,
        action: Optional[str] = None,
        initial_spread_m: Optional[float] = None,
    ) -> None:
        path = swarm_world_path(world) if world in SWARM_WORLDS else os.fspath(world)
        self._world = _quadsim.SwarmWorld.load(path)
        self._engine = _quadsim.SwarmEnv(
            self._world, action, None if initial_spread_m is None else float(initial_spread_m)
        )
        self.possible_agents: List[str] = list(self._engine.agents)
        self.agents: List[str] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.render_mode = None
        self.max_episode_steps = self._engine.max_episode_steps

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        n = self._engine.observation_len(self._index[agent])
        return spaces.Box(low=-np.inf, high=np.inf, shape=(n,), dtype=np.float64)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Box:
        n = self._engine.action_len(self._index[agent])
        return spaces.Box(low=-1.0, high=1.0, shape=(n,), dtype=np.float64)

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, np.ndarray], Dict[str, Dict[str, Any]]]:
        observations = self._engine.reset(seed)
        self.agents = list(self.possible_agents)
        return (
            {a: observations[self._index[a]] for a in self.agents},
            {a: {} for a in self.agents},
        )

    def step(self, actions: Dict[str, np.ndarray]) -> Tuple[
        Dict[str, np.ndarray],
        Dict[str, float],
        Dict[str, bool],
        Dict[str, bool],
        Dict[str, Dict[str, Any]],
    ]:
        unknown = [a for a in actions if a not in self.agents]
        if unknown:
            raise ValueError(f"actions for {unknown}: allowed: the agents still acting {self.agents}")
        per_agent = [None] * len(self.possible_agents)
        for agent in self.agents:
            action = actions.get(agent)
            per_agent[self._index[agent]] = (
                None if action is None else [float(x) for x in np.asarray(action).ravel()]
            )
        results = self._engine.step(per_agent)
        observations, rewards, terminations, truncations, infos = {}, {}, {}, {}, {}
        for agent in self.agents:
            result = results[self._index[agent]]
            if result is None:
                continue
            obs, reward, terminated, truncated, outcome = result
            observations[agent] = obs
            rewards[agent] = float(reward)
            terminations[agent] = bool(terminated)
            truncations[agent] = bool(truncated)
            infos[agent] = {} if outcome is None else {"outcome": outcome}
        self.agents = [a for a in self.agents if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

    def render(self) -> None:
        return None

    def close(self) -> None:
        pass


def parallel_env(
    world: str = "formation",
    action: Optional[str] = None,
    initial_spread_m: Optional[float] = None,
) -> QuadsimParallelEnv:
    """The parallel environment of a swarm world (a shipped one's name or a path). ``action``:
    ``"thrust_torque"`` (default), ``"rotor_thrusts"`` or ``"residual"`` (a correction to each
    vehicle's own controller), as :class:`quadsim.gym.QuadsimEnv`'s; ``initial_spread_m``: how far
    each vehicle's start is moved at random per axis on reset (default 0.1 m)."""
    return QuadsimParallelEnv(world, action, initial_spread_m)
