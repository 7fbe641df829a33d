"""quadsim: quadrotors on the rapier physics engine, from Python.

>>> import quadsim
>>> scenario = quadsim.Scenario.load(quadsim.world_path("hover"))
>>> run = scenario.run(backend="model")
>>> run.summary["outcome"]
'completed'

* :class:`Scenario` -- a world file, loaded and checked; :meth:`Scenario.run` flies it (the
  summary of ``quadsim run --json`` and the recording as numpy arrays),
  :meth:`Scenario.simulation` gives a run to step, with a Python controller if you like.
* :mod:`quadsim.gym` -- gymnasium environments (registered: ``quadsim/Hover-v0``,
  ``quadsim/PaperCase1-v0``, ``quadsim/Forest-v0``, ``quadsim/ForestDepth-v0``) and a vector
  environment; :attr:`Simulation.sensors` holds a run's depth images and lidar scans.
* :mod:`quadsim.ray` -- Monte Carlo sweeps as Ray tasks, row for row those of ``quadsim sweep``.
* :class:`SwarmScenario` -- what :meth:`Scenario.load` gives for a world of several vehicles;
  :mod:`quadsim.pettingzoo` -- a swarm world as a PettingZoo parallel environment.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _quadsim
from .errors import QuadsimError, WorldError

__version__ = _quadsim.__version__

__all__ = [
    "Scenario",
    "SwarmScenario",
    "Run",
    "Simulation",
    "WorldError",
    "QuadsimError",
    "world_path",
    "replay",
    "WORLDS",
]

_HERE = os.path.dirname(os.path.abspath(__file__))

#: The worlds shipped with the package (copies of the repository's ``worlds/``).
WORLDS = ("hover", "paper_case1", "forest", "forest_depth")


def world_path(name: str) -> str:
    """The path of a world shipped with the package: ``hover``, ``paper_case1``, ``forest`` or
    ``forest_depth`` (the forest with a depth camera)."""
    if name not in WORLDS:
        raise ValueError(f"world {name!r}: allowed: {', '.join(WORLDS)}")
    return os.path.join(_HERE, "worlds", f"{name}.toml")


def replay(
    vehicle: Union[str, "os.PathLike[str]"],
    log: Union[str, "os.PathLike[str]"],
    horizon: int = 50,
    backend: str = "rapier",
    physics_rate_hz: float = 1000.0,
) -> Dict[str, Any]:
    """A logged flight's rotor speeds flown open loop by quadsim's physics from every logged state,
    ``horizon`` samples ahead: ``quadsim replay --json``'s object (``report["horizons"]``: the
    mean position, velocity, orientation and body-rate errors at each horizon). ``vehicle`` is a
    URDF or a world file; ``log`` a flight log CSV (``t, x, y, z, vx, vy, vz, qw, qx, qy, qz, wx,
    wy, wz, w1 … wN``; docs/validation.md)."""
    import json

    text = _quadsim.replay_json(os.fspath(vehicle), os.fspath(log), horizon, backend, physics_rate_hz)
    return json.loads(text)


@dataclass(frozen=True)
class Run:
    """A flown world.

    ``summary`` is the dict ``quadsim run --json`` prints (outcome, errors, the paper's metrics,
    ...); ``recording`` maps ``t``, ``position_world``, ``velocity_world``, ``attitude_quat``
    (w, x, y, z), ``rates_body``, ``reference_position``, ``error``, ``command`` (thrust N,
    torque N·m), ``rotor_thrusts``, ``disturbance_true``, ``disturbance_estimate`` and
    ``funnel_bound`` to numpy arrays, one row per physics step.
    """

    summary: Dict[str, Any]
    recording: Dict[str, np.ndarray]


Simulation = _quadsim.Simulation


class Scenario:
    """A world file, loaded and checked (a :class:`WorldError` names the file, line and key of
    what is wrong)."""

    def __init__(self, inner: "_quadsim.Scenario") -> None:
        self._inner = inner

    @classmethod
    def load(cls, path: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """Loads the world file at ``path`` (a world with ``[[vehicles]]`` is a
        :class:`SwarmScenario`)."""
        if _quadsim.is_swarm_world(os.fspath(path)):
            return SwarmScenario(_quadsim.SwarmWorld.load(os.fspath(path)))
        return cls(_quadsim.Scenario.load(os.fspath(path)))

    @property
    def name(self) -> str:
        return self._inner.name

    @property
    def path(self) -> str:
        return str(self._inner.path)

    @property
    def duration_s(self) -> float:
        return self._inner.duration_s

    @property
    def physics_rate_hz(self) -> float:
        return self._inner.physics_rate_hz

    @property
    def control_rate_hz(self) -> float:
        return self._inner.control_rate_hz

    @property
    def backend(self) -> str:
        return self._inner.backend

    @property
    def controller(self) -> str:
        """The name of the world's own controller."""
        return self._inner.controller

    def run(
        self,
        backend: Optional[str] = None,
        log_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
        controller: Any = None,
    ) -> Run:
        """Flies the world (and its variants) to the end on ``backend`` (``"rapier"`` or
        ``"model"``; default: the world's). With ``log_dir``, the MCAP log ``run.mcap`` is written
        there. With ``controller`` (an object with ``update(observation) -> command``), that
        controller flies instead of the world's; an exception it raises ends the run (its log
        finished) and is raised here."""
        summary, recording = self._inner.run(
            backend, None if log_dir is None else os.fspath(log_dir), controller
        )
        return Run(summary=summary, recording=recording)

    def simulation(self, controller: Any = None, backend: Optional[str] = None) -> "Simulation":
        """A run to step one control period at a time (:class:`Simulation`)."""
        return self._inner.simulation(controller, backend)

    def __repr__(self) -> str:
        return f"Scenario({self.path!r})"


class SwarmScenario(Scenario):
    """A world of several vehicles (``[[vehicles]]``, ``worlds/swarms/``), loaded and checked: what
    :meth:`Scenario.load` returns for one. :meth:`run` flies it as ``quadsim run`` does; its
    summary has a row per vehicle (``summary["vehicles"]``), every contact with both parties, the
    smallest separation and the certified margin."""

    def __init__(self, inner: "_quadsim.SwarmWorld") -> None:  # type: ignore[override]
        self._inner = inner  # type: ignore[assignment]

    @property
    def vehicles(self) -> list:
        """The vehicles' names, in order."""
        return list(self._inner.vehicles)

    @property
    def control_rate_hz(self) -> float:
        raise QuadsimError(f"{self.path}: each vehicle of a swarm has its own control rate")

    @property
    def backend(self) -> str:
        return "rapier"

    @property
    def controller(self) -> str:
        raise QuadsimError(f"{self.path}: each vehicle of a swarm has its own controller")

    def run(  # type: ignore[override]
        self,
        backend: Optional[str] = None,
        log_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
        controller: Any = None,
    ) -> Run:
        """Flies every vehicle to its end (on rapier: a swarm has no other backend); with
        ``log_dir``, the swarm's MCAP log ``run.mcap`` there (every vehicle under its name:
        ``/<name>/vehicle/state``, frame ``<name>/base_link``). The recording is empty: the log
        holds the steps."""
        if backend not in (None, "rapier"):
            raise QuadsimError(f"{self.path}: backend {backend!r}: allowed for a swarm: 'rapier'")
        if controller is not None:
            raise QuadsimError(f"{self.path}: controller: a swarm's vehicles fly their own controllers")
        summary = self._inner.run(None if log_dir is None else os.fspath(log_dir))
        return Run(summary=summary, recording={})

    def separation(self, step_s: float = 0.01) -> Dict[str, Any]:
        """The separation certificate (``quadsim check``'s): every pair's smallest margin, m, and
        the first violation (``None``: certified)."""
        return self._inner.separation(step_s)

    def simulation(self, controller: Any = None, backend: Optional[str] = None) -> "Simulation":
        raise QuadsimError(f"{self.path}: a swarm world is flown whole: SwarmScenario.run")

    def __repr__(self) -> str:
        return f"SwarmScenario({self.path!r})"


from . import gym as _gym  # noqa: E402  (registers the environments)

_gym.register_environments()
