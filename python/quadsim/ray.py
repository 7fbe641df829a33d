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


def _complete_rows(path: str) -> Tuple[Optional[List[str]], List[List[str]]]:
    """The header and the complete rows of a partial sweep CSV (a row cut short by a killed
    sweep is left out: it is flown again)."""
    if not os.path.exists(path):
        return None, []
    with open(path, newline="") as f:
        text = f.read()
    text = text[: text.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    rows: List[List[str]] = []
    try:
        for row in reader:
            if header is None or len(row) != len(header):
                break
            rows.append(row)
    except csv.Error:
        pass
    return header, rows


def _write(path: str, header: List[str], rows: List[List[str]]) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(sorted(rows, key=lambda r: int(r[0])))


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
    header: Optional[List[str]] = None
    rows: List[List[str]] = []
    if path is not None:
        header, rows = _complete_rows(path)
    skip = sorted({int(r[0]) for r in rows})
    pending = [
        task.remote(
            world, int(samples), int(seed), keys, k, int(shards), int(threads_per_shard), skip
        )
        for k in range(1, shards + 1)
    ]
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        reader = csv.reader(io.StringIO(ray.get(done[0])))
        h = next(reader)
        if header is not None and h != header:
            raise ValueError(f"{path}: its header is not this sweep's: {','.join(header)}")
        header = h
        rows.extend(reader)
        if path is not None:
            _write(path, header, rows)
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
    csv_path: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> List[Dict[str, str]]:
    """The sweep's rows (one dict per sample, the CSV's fields as text): see :func:`sweep_csv`."""
    text = sweep_csv(world, samples, vary, seed, shards, threads_per_shard, csv_path)
    return list(csv.DictReader(io.StringIO(text)))
