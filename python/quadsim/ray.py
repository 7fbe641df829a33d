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


def _shard(
    world: str, samples: int, seed: int, vary: List[str], k: int, n: int, threads: int, skip: List[int]
) -> str:
    return _quadsim.sweep_csv(world, samples, seed, vary, (k, n), threads, skip)


def sweep_csv(
    world: Union[str, "os.PathLike[str]"],
    samples: int,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]],
    seed: int = 1,
    shards: Optional[int] = None,
    threads_per_shard: int = 1,
    csv_path: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> str:
    """The sweep's CSV text, equal to ``quadsim sweep <world> --samples ... --seed ... --vary ...
    --csv``'s: the shards (default: one per CPU Ray sees) flown as Ray tasks and merged.

    ``vary`` maps a key (``initial.position.x``, ``wind.y``, ``mass_scale``, ...; the CLI's) to a
    ``(lo, hi)`` range, or is a list of ``"KEY=LO..HI"`` strings.

    With ``csv_path``, each shard's rows are added to that file as the shard finishes, and the
    samples the file already holds (a sweep killed half-way) are not flown again: the file ends
    as an uninterrupted sweep's, in sample order (what ``quadsim sweep --csv ... --resume``
    does)."""
    ray = _ray()
    if not ray.is_initialized():
        ray.init()
    if shards is None:
        shards = max(1, int(ray.available_resources().get("CPU", 1)))
    task = ray.remote(num_cpus=threads_per_shard)(_shard)
    keys = _vary(vary)
    world = os.fspath(world)
    path = None if csv_path is None else os.fspath(csv_path)
    # The resume and the merge are Rust's (``quadsim sweep --resume`` and ``quadsim merge``):
    # the complete rows of a partial file, and the shards' rows merged with them in sample order.
    texts: List[str] = []
    names: List[str] = []
    skip: List[int] = []
    if path is not None:
        held, skip = _quadsim.sweep_resumable(path, world, keys)
        texts.append(held)
        names.append(path)
    pending = [
        task.remote(
            world, int(samples), int(seed), keys, k, int(shards), int(threads_per_shard), skip
        )
        for k in range(1, shards + 1)
    ]
    merged = texts[0] if texts else ""
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        texts.append(ray.get(done[0]))
        names.append(f"shard {len(names) + 1}")
        merged = _quadsim.sweep_merge(texts, names, path if path is not None else "the merged sweep")
        if path is not None:
            with open(path, "w", newline="") as f:
                f.write(merged)
    return merged


def sweep(
    world: Union[str, "os.PathLike[str]"],
    samples: int,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]],
    seed: int = 1,
    shards: Optional[int] = None,
    threads_per_shard: int = 1,
    csv_path: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> List[Dict[str, str]]:
    """The sweep's rows (one dict per sample, the CSV's fields as text): see :func:`sweep_csv`."""
    text = sweep_csv(world, samples, vary, seed, shards, threads_per_shard, csv_path)
    return list(csv.DictReader(io.StringIO(text)))
