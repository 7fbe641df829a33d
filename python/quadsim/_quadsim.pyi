"""Type stubs of the Rust extension module ``quadsim._quadsim`` (use the ``quadsim`` layer)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Command = Union[Dict[str, Any], Sequence[float]]
"""``{"thrust_n": T, "torque_body": [x, y, z]}``, ``{"rotor_thrusts_n": [...]}`` or four
numbers (thrust N, torque x, y, z N·m)."""

def is_swarm_world(path: Union[str, PathLike[str]]) -> bool:
    """Whether the world file at ``path`` has ``[[vehicles]]``."""

class SwarmWorld:
    """A swarm world file (``[[vehicles]]``), loaded and checked."""

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> SwarmWorld: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def vehicles(self) -> List[str]: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def physics_rate_hz(self) -> float: ...
    @property
    def obstacles(self) -> int: ...
    def run(self, log_dir: Optional[str] = None) -> Dict[str, Any]: ...
    def separation(self, step_s: float = 0.01) -> Dict[str, Any]: ...

class SwarmEnv:
    """A swarm world as a multi-agent environment (use ``quadsim.pettingzoo``)."""

    def __init__(
        self, world: SwarmWorld, action: Optional[str] = None, initial_spread_m: Optional[float] = None
    ) -> None: ...
    @property
    def agents(self) -> List[str]: ...
    def observation_len(self, i: int) -> int: ...
    def action_len(self, i: int) -> int: ...
    @property
    def max_episode_steps(self) -> int: ...
    def reset(self, seed: Optional[int] = None) -> List[npt.NDArray[np.float64]]: ...
    def step(
        self, actions: List[Optional[List[float]]]
    ) -> List[Optional[Tuple[npt.NDArray[np.float64], float, bool, bool, Optional[str]]]]: ...

class Scenario:
    """A world file, loaded and checked."""

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def physics_rate_hz(self) -> float: ...
    @property
    def control_rate_hz(self) -> float: ...
    @property
    def backend(self) -> str: ...
    @property
    def controller(self) -> str: ...
    @property
    def obstacles(self) -> int: ...
    def run(
        self,
        backend: Optional[str] = None,
        log_dir: Optional[str] = None,
        controller: Any = None,
    ) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]: ...
    def simulation(self, controller: Any = None, backend: Optional[str] = None) -> Simulation: ...

class Simulation:
    """A run stepped one control period at a time."""

    def reset(self, seed: Optional[int] = None) -> None: ...
    def step(self, command: Optional[Command] = None) -> bool: ...
    def run(self) -> Dict[str, Any]: ...
    @property
    def time_s(self) -> float: ...
    @property
    def state(self) -> Dict[str, Any]: ...
    @property
    def outcome(self) -> Optional[Dict[str, Any]]: ...
    @property
    def telemetry(self) -> Dict[str, float]: ...
    @property
    def sensors(self) -> Dict[str, npt.NDArray[np.float32]]: ...
    def lidar_points(self, name: str) -> Optional[npt.NDArray[np.float32]]: ...
    @property
    def controller(self) -> str: ...

class Env:
    """One world as an environment (wrapped by ``quadsim.gym.QuadsimEnv``)."""

    def __init__(
        self,
        scenario: Scenario,
        action: str = "thrust_torque",
        backend: Optional[str] = None,
        initial_spread_m: float = 0.1,
        residual_scale: float = 0.25,
        reward: Tuple[float, float, float, float] = (1.0, 0.1, 0.01, 100.0),
    ) -> None: ...
    def reset(self, seed: Optional[int] = None) -> npt.NDArray[np.float64]: ...
    def step(
        self, action: npt.NDArray[np.float64]
    ) -> Tuple[
        npt.NDArray[np.float64], float, bool, bool, float, Tuple[float, float, float], Optional[str]
    ]: ...
    def scene(
        self,
    ) -> Tuple[List[float], List[float], List[Tuple[float, float, float]]]: ...
    @property
    def observation_len(self) -> int: ...
    @property
    def action_len(self) -> int: ...
    @property
    def beams(self) -> int: ...
    @property
    def max_range_m(self) -> Optional[float]: ...
    @property
    def max_episode_steps(self) -> int: ...
    @property
    def time_s(self) -> float: ...
    @property
    def images(self) -> Dict[str, Optional[Tuple[str, int, int, float]]]: ...
    def read_images(
        self,
    ) -> Tuple[Optional[npt.NDArray[np.float32]], Optional[npt.NDArray[np.float32]]]: ...
    def scene_static(
        self,
    ) -> Tuple[List[Tuple[str, List[float]]], List[List[float]]]: ...

class VecEnv:
    """``num_envs`` environments stepped together (wrapped by ``quadsim.gym.QuadsimVectorEnv``)."""

    def __init__(
        self,
        scenario: Scenario,
        num_envs: int,
        action: str = "thrust_torque",
        backend: Optional[str] = None,
        initial_spread_m: float = 0.1,
        residual_scale: float = 0.25,
        reward: Tuple[float, float, float, float] = (1.0, 0.1, 0.01, 100.0),
    ) -> None: ...
    def reset(self, seeds: Optional[List[int]] = None) -> npt.NDArray[np.float64]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
    ]: ...
    @property
    def max_range_m(self) -> Optional[float]: ...
    @property
    def images(self) -> Dict[str, Optional[Tuple[str, int, int, float]]]: ...
    def read_images(
        self,
    ) -> Tuple[Optional[npt.NDArray[np.float32]], Optional[npt.NDArray[np.float32]]]: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def observation_len(self) -> int: ...
    @property
    def action_len(self) -> int: ...

def sweep_csv(
    world: Union[str, PathLike[str]],
    samples: int,
    seed: int,
    vary: List[str],
    shard: Tuple[int, int] = (1, 1),
    threads: Optional[int] = None,
    skip: List[int] = ...,
) -> str: ...

def sweep_resumable(
    path: Union[str, PathLike[str]],
    world: Union[str, PathLike[str]],
    vary: List[str],
) -> Tuple[str, List[int]]: ...
def sweep_merge(texts: List[str], names: List[str], merged: Union[str, PathLike[str]]) -> str: ...
def replay_json(
    vehicle: Union[str, PathLike[str]],
    log: Union[str, PathLike[str]],
    horizon: int = 50,
    backend: str = "rapier",
    physics_rate_hz: float = 1000.0,
) -> str:
    """``quadsim replay --json``'s object as JSON text (see ``quadsim.replay``)."""
