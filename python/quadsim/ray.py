"""Monte Carlo sweeps as Ray tasks: ``quadsim sweep``'s shards run on whatever cluster
``ray.init()`` connected to, and come back row for row as the command-line tool writes them.

Ray is optional: ``pip install "quadsim[ray]"`` (from the repository: ``pip install
"./python[ray]"``).
"""

from __future__ import annotations

import csv
import io
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _quadsim

__all__ = ["sweep", "sweep_csv"]


def _ray() -> Any:
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "quadsim.ray needs Ray: pip install \"quadsim[ray]\" (from the repository: "
            "pip install \"./python[ray]\")"
        ) from e
    return ray


def _vary(vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]]) -> List[str]:
    if isinstance(vary, Mapping):
        return [f"{key}={float(lo)!r}..{float(hi)!r}" for key, (lo, hi) in vary.items()]
    return [str(v) for v in vary]


def _shard(world: str, samples: int, seed: int, vary: List[str], k: int, n: int, threads: int) -> str:
    return _quadsim.sweep_csv(world, samples, seed, vary, (k, n), threads)


def sweep_csv(
    world: Union[str, "os.PathLike[str]"],
    samples: int,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]],
    seed: int = 1,
    shards: Optional[int] = None,
    threads_per_shard: int = 1,
) -> str:
    """The sweep's CSV text, equal to ``quadsim sweep <world> --samples ... --seed ... --vary ...
    --csv``'s: the shards (default: one per CPU Ray sees) flown as Ray tasks and merged.

    ``vary`` maps a key (``initial.position.x``, ``wind.y``, ``mass_scale``, ...; the CLI's) to a
    ``(lo, hi)`` range, or is a list of ``"KEY=LO..HI"`` strings."""
    ray = _ray()
    if not ray.is_initialized():
        ray.init()
    if shards is None:
        shards = max(1, int(ray.available_resources().get("CPU", 1)))
    task = ray.remote(num_cpus=threads_per_shard)(_shard)
    keys = _vary(vary)
    world = os.fspath(world)
    texts = ray.get(
        [
            task.remote(world, int(samples), int(seed), keys, k, int(shards), int(threads_per_shard))
            for k in range(1, shards + 1)
        ]
    )
    header: Optional[List[str]] = None
    rows: List[List[str]] = []
    for text in texts:
        reader = csv.reader(io.StringIO(text))
        h = next(reader)
        header = header or h
        rows.extend(reader)
    rows.sort(key=lambda r: int(r[0]))
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header or [])
    writer.writerows(rows)
    return out.getvalue()


def sweep(
    world: Union[str, "os.PathLike[str]"],
    samples: int,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]],
    seed: int = 1,
    shards: Optional[int] = None,
    threads_per_shard: int = 1,
) -> List[Dict[str, str]]:
    """The sweep's rows (one dict per sample, the CSV's fields as text): see :func:`sweep_csv`."""
    text = sweep_csv(world, samples, vary, seed, shards, threads_per_shard)
    return list(csv.DictReader(io.StringIO(text)))
