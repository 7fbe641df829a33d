"""Readers of public real-flight datasets into quadsim's flight-log CSV (``quadsim.replay``,
``quadsim replay``; docs/validation.md).

- :func:`idsia_flight_log`: a flight of the IDSIA nano-drone system-identification benchmark
  (Busetto et al., "Nonlinear System Identification for a Nano-drone Benchmark", Control
  Engineering Practice 172 (2026) 106871; its raw Parquet files, a Crazyflie 2.1 Brushless at
  100 Hz with eRPM motor telemetry). The data have no license: read them from your own copy, do
  not redistribute them.

Needs ``pandas`` and ``pyarrow`` (``pip install pandas pyarrow``).
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, Union

#: eRPM of the benchmark's motor telemetry per rad/s of rotor speed (6 · 60 / 2π: the benchmark's
#: own conversion).
IDSIA_ERPM_PER_RAD_S = 6 * 60 / (2 * math.pi)
#: A jump between two samples larger than this (eRPM) is a telemetry spike.
IDSIA_SPIKE_JUMP_ERPM = 1e5
#: A reading larger than this (eRPM) cannot be a rotor's.
IDSIA_MAX_ERPM = 3e5

_STATE = ["x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "wx", "wy", "wz"]


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - exercised without pandas only
        raise ImportError("quadsim.datasets needs pandas and pyarrow: pip install pandas pyarrow") from e
    return pandas


def _despiked(motors: Any) -> Any:
    """The motor readings with every spike replaced by the next good reading (the last good one
    at the end): a jump over :data:`IDSIA_SPIKE_JUMP_ERPM` between samples ``k`` and ``k + 1``
    marks samples ``k − 1`` to ``k + 1``; a reading over :data:`IDSIA_MAX_ERPM` or a missing one
    marks itself."""
    import numpy as np

    values = motors.to_numpy(dtype=float).copy()
    bad = ~np.isfinite(values) | (np.abs(values) > IDSIA_MAX_ERPM)
    jumps = np.abs(np.diff(values, axis=0)) > IDSIA_SPIKE_JUMP_ERPM
    for row, col in zip(*np.nonzero(jumps)):
        bad[max(row - 1, 0) : row + 2, col] = True
    values[bad] = np.nan
    cleaned = motors.__class__(values, columns=motors.columns).bfill().ffill()
    cleaned.attrs["spikes"] = int(bad.sum())
    return cleaned


def idsia_flight_log(
    parquet: Union[str, "os.PathLike[str]"],
    csv: Union[str, "os.PathLike[str]"],
    min_altitude_m: float = 0.2,
) -> Dict[str, Any]:
    """Writes the IDSIA flight ``parquet`` as a flight-log CSV at ``csv``: the onboard state
    (position, world velocity, attitude, body rates) and the motors' speeds in rad/s (``m1``…``m4``
    as ``w1``…``w4``, the order of ``models/crazyflie21_brushless.urdf``), spikes replaced, from
    the first to the last sample above ``min_altitude_m`` (the replay is ground-free), the time
    from 0. Returns what it did: ``samples``, ``spikes`` (motor readings replaced), ``dropped``
    (samples outside the airborne span), ``sample_period_s``."""
    pd = _pandas()
    frame = pd.read_parquet(parquet)
    motors = [f"m{i}_erpm" for i in range(1, 5)]
    missing = [c for c in ["t", *_STATE, *motors] if c not in frame.columns]
    if missing:
        raise ValueError(f"{os.fspath(parquet)}: no column {', '.join(missing)}: not an IDSIA benchmark flight")
    clean = _despiked(frame[motors])
    airborne = (frame["z"] > min_altitude_m).to_numpy().nonzero()[0]
    if len(airborne) < 2:
        raise ValueError(f"{os.fspath(parquet)}: fewer than 2 samples above {min_altitude_m} m")
    first, last = int(airborne[0]), int(airborne[-1])
    span = slice(first, last + 1)
    period = float(frame["t"].diff().median())
    out = frame.loc[frame.index[span], _STATE].reset_index(drop=True)
    for i, column in enumerate(motors, start=1):
        out[f"w{i}"] = clean[column].to_numpy()[span] / IDSIA_ERPM_PER_RAD_S
    out.insert(0, "t", [k * period for k in range(len(out))])
    out.to_csv(csv, index=False)
    return {
        "samples": len(out),
        "spikes": clean.attrs["spikes"],
        "dropped": len(frame) - len(out),
        "sample_period_s": period,
    }
