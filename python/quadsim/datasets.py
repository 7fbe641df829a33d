"""Readers of public real-flight datasets into quadsim's flight-log CSV (``quadsim.replay``,
``quadsim replay``; docs/validation.md).

- :func:`idsia_flight_log`: a flight of the IDSIA nano-drone system-identification benchmark
  (Busetto et al., "Nonlinear System Identification for a Nano-drone Benchmark", Control
  Engineering Practice 172 (2026) 106871; its raw Parquet files, a Crazyflie 2.1 Brushless at
  100 Hz with eRPM motor telemetry). The data have no license: read them from your own copy, do
  not redistribute them.
- :func:`nanobench_flight_log`: a flight of NanoBench (Ullah & Baca, arXiv 2603.09908;
  ``syediu/nanobench-iros2026``, BSD-3): a Crazyflie 2.1 at 100 Hz under Vicon, with its motors'
  PWM commands and the battery voltage, the commands turned into rotor speeds through a
  :class:`PwmThrustMap` (a motor model: PWM duty and battery voltage → thrust, with a first-order
  lag). :func:`fit_pwm_thrust_map` identifies that map from training flights.

Needs ``pandas`` and ``pyarrow`` (``pip install pandas pyarrow``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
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
    as ``w1``…``w4``, the order of ``models/crazyflie21_brushless.urdf``), spikes replaced, over
    the longest run of samples above ``min_altitude_m`` (the replay is ground-free: a flight that
    lands and takes off again keeps its longest flight), the time from 0. Returns what it did: ``samples``, ``spikes`` (motor readings replaced), ``dropped``
    (samples outside the airborne span), ``sample_period_s``."""
    pd = _pandas()
    frame = pd.read_parquet(parquet)
    motors = [f"m{i}_erpm" for i in range(1, 5)]
    missing = [c for c in ["t", *_STATE, *motors] if c not in frame.columns]
    if missing:
        raise ValueError(f"{os.fspath(parquet)}: no column {', '.join(missing)}: not an IDSIA benchmark flight")
    clean = _despiked(frame[motors])
    run = _longest_run((frame["z"] > min_altitude_m).to_numpy())
    if run is None or run[1] == run[0]:
        raise ValueError(f"{os.fspath(parquet)}: fewer than 2 samples above {min_altitude_m} m")
    first, last = run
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


#: The largest PWM command of a Crazyflie motor (16 bits).
CRAZYFLIE_PWM_MAX = 65535.0
#: NanoBench's PWM columns are resampled onto the Vicon clock and overshoot [0, 65535] a little
#: around steps and at saturation (by up to 5.8 % of the range in flight in the snapshot's flights; after the
#: motors' log ends they are extrapolated far below 0, on the ground): a reading in flight outside
#: the range by less than this fraction of it is clipped into it; one farther out is no PWM
#: command (one flight of the snapshot logs ~9 times the range) and refused.
NANOBENCH_PWM_SLACK = 0.1
_NANOBENCH_STATE = ["t", "px", "py", "pz", "qx", "qy", "qz", "qw", "vx", "vy", "vz"]
_NANOBENCH_RATES = ["wx_vicon", "wy_vicon", "wz_vicon"]
_NANOBENCH_MOTORS = [f"motor_motor_m{i}" for i in range(1, 5)]
_NANOBENCH_VBAT = "pwr_pm_vbat"


@dataclass(frozen=True)
class PwmThrustMap:
    """A motor model for PWM-commanded rotors: each rotor's thrust, N, from its duty ``u`` (PWM /
    65535, in [0, 1]) and the battery voltage ``V`` (volts),
    ``T = c0 + c_u·u + c_uu·u² + c_uv·u·V``, the duty first passed through a first-order lag of
    ``time_constant_s`` (0: none). Each coefficient may carry its standard error (``std_errors``,
    same keys) when it was identified."""

    c0: float
    c_u: float
    c_uu: float
    c_uv: float = 0.0
    time_constant_s: float = 0.0
    std_errors: Dict[str, float] = field(default_factory=dict)
    source: str = ""

    @staticmethod
    def published_crazyflie21() -> "PwmThrustMap":
        """The Crazyflie 2.x map of gym-pybullet-drones (``DSLPIDControl``: rotor speed
        ``0.2685·PWM + 4070.3`` rpm, from Förster's identification of the Crazyflie 2.0) with its
        ``cf2x.urdf``'s ``kf = 3.16e-10`` N/rpm²: thrust ``kf·rpm²`` written as a polynomial in the
        duty; no voltage, no lag."""
        kf, a, b = 3.16e-10, 0.2685 * CRAZYFLIE_PWM_MAX, 4070.3
        return PwmThrustMap(
            c0=kf * b * b,
            c_u=2 * kf * a * b,
            c_uu=kf * a * a,
            source="gym-pybullet-drones DSLPIDControl (0.2685 PWM + 4070.3 rpm) and cf2x.urdf kf",
        )

    def as_dict(self) -> Dict[str, Any]:
        """The map as a JSON-ready dict (the form :meth:`from_dict` reads)."""
        return {
            "c0": self.c0,
            "c_u": self.c_u,
            "c_uu": self.c_uu,
            "c_uv": self.c_uv,
            "time_constant_s": self.time_constant_s,
            "std_errors": dict(self.std_errors),
            "source": self.source,
        }

    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> "PwmThrustMap":
        """The map of a JSON file in :meth:`as_dict`'s form (``models/crazyflie21_nanobench_pwm_map.json``)."""
        import json

        with open(path) as f:
            return PwmThrustMap.from_dict(json.load(f))

    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "PwmThrustMap":
        """The map :meth:`as_dict` wrote."""
        return PwmThrustMap(
            c0=float(d["c0"]),
            c_u=float(d["c_u"]),
            c_uu=float(d["c_uu"]),
            c_uv=float(d.get("c_uv", 0.0)),
            time_constant_s=float(d.get("time_constant_s", 0.0)),
            std_errors={k: float(v) for k, v in d.get("std_errors", {}).items()},
            source=str(d.get("source", "")),
        )

    def lagged(self, duty: Any, period_s: float) -> Any:
        """``duty`` (samples × rotors) through the map's first-order lag (exact for a command held
        over each sample), starting at the first sample."""
        import numpy as np

        duty = np.asarray(duty, dtype=float)
        if self.time_constant_s <= 0.0:
            return duty
        keep = math.exp(-period_s / self.time_constant_s)
        out = np.empty_like(duty)
        out[0] = duty[0]
        for k in range(1, len(duty)):
            out[k] = keep * out[k - 1] + (1.0 - keep) * duty[k]
        return out

    def thrust_n(self, duty: Any, vbat: Any) -> Any:
        """Each rotor's thrust, N, for duties already lagged (samples × rotors) and the battery
        voltage per sample."""
        import numpy as np

        u = np.asarray(duty, dtype=float)
        v = np.asarray(vbat, dtype=float).reshape(-1, 1)
        return self.c0 + self.c_u * u + self.c_uu * u * u + self.c_uv * u * v


def _nanobench_frame(path: Any) -> Any:
    """A NanoBench CSV, checked: every needed column, finite numbers, a positive battery voltage,
    increasing time (the PWM's range is checked in flight: :func:`_nanobench_airborne`)."""
    import numpy as np

    pd = _pandas()
    name = os.fspath(path)
    frame = pd.read_csv(path)
    needed = [*_NANOBENCH_STATE, *_NANOBENCH_RATES, *_NANOBENCH_MOTORS, _NANOBENCH_VBAT]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise ValueError(f"{name}: no column {', '.join(missing)}: not a NanoBench flight")
    frame = frame[needed].copy()
    for column in needed:
        values = frame[column].to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if column == _NANOBENCH_VBAT:
            bad |= values <= 0.0
            allowed = "a battery voltage > 0 V"
        else:
            allowed = "a finite number"
        if bad.any():
            row = int(np.nonzero(bad)[0][0])
            raise ValueError(
                f"{name}: line {row + 2}, column {column}: {float(values[row])!r}; allowed: {allowed}"
            )
    if not (np.diff(frame["t"].to_numpy()) > 0).all():
        raise ValueError(f"{name}: column t: the time does not increase; allowed: increasing times")
    return frame


def _uniform(frame: Any, period_s: float) -> Any:
    """``frame`` interpolated linearly onto a uniform grid of ``period_s`` from its first time
    (the logs drop a sample now and then); the quaternion kept in one hemisphere, renormalised."""
    import numpy as np

    pd = _pandas()
    t = frame["t"].to_numpy() - frame["t"].iloc[0]
    grid = np.arange(0.0, t[-1] + 0.5 * period_s, period_s)
    q = frame[["qw", "qx", "qy", "qz"]].to_numpy(dtype=float, copy=True)
    flips = np.cumprod(np.where(np.sum(q[1:] * q[:-1], axis=1) < 0.0, -1.0, 1.0))
    q[1:] *= flips[:, None]
    out = {c: np.interp(grid, t, frame[c].to_numpy()) for c in frame.columns if c not in ("t", "qw", "qx", "qy", "qz")}
    qi = np.stack([np.interp(grid, t, q[:, i]) for i in range(4)], axis=1)
    qi /= np.linalg.norm(qi, axis=1, keepdims=True)
    for i, c in enumerate(["qw", "qx", "qy", "qz"]):
        out[c] = qi[:, i]
    out["t"] = grid
    return pd.DataFrame(out)


def _world_to_body(q_wxyz: Any, vectors_world: Any) -> Any:
    """Each world-frame vector in its sample's body frame (``Rᵀ v``)."""
    import numpy as np

    w, x, y, z = (q_wxyz[:, i] for i in range(4))
    r = np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )
    return np.einsum("nji,nj->ni", r, vectors_world)


#: A run of at least this many samples of a NanoBench file over which every motor's PWM changes
#: at a constant rate (second differences under :data:`NANOBENCH_LINEAR_PWM`) is the dataset
#: filling a gap in the motors' log (or running past its end) by a straight line, not a command.
NANOBENCH_EXTRAPOLATED_RUN = 10
#: PWM units: second differences below this are a straight line.
NANOBENCH_LINEAR_PWM = 1.0


def _motors_logged(read: Any) -> Any:
    """Per row of the file: whether its motor readings were logged, not drawn as a straight line
    through a gap (a run of :data:`NANOBENCH_EXTRAPOLATED_RUN` rows or more)."""
    import numpy as np

    motors = read[_NANOBENCH_MOTORS].to_numpy(dtype=float)
    logged = np.ones(len(motors), dtype=bool)
    if len(motors) < 3:
        return logged
    straight = ~(np.abs(np.diff(motors, n=2, axis=0)) > NANOBENCH_LINEAR_PWM).any(axis=1)
    # Row k + 1 is straight when its second difference (rows k .. k + 2) is.
    run = 0
    for k, flat in enumerate(straight):
        run = run + 1 if flat else 0
        if run >= NANOBENCH_EXTRAPOLATED_RUN:
            logged[k + 2 - run : k + 3] = False
    return logged


def _longest_run(mask: Any) -> Any:
    """The first and last index of the longest run of ``True`` in ``mask`` (``None`` if none)."""
    best, start = None, None
    for k, on in enumerate(list(mask) + [False]):
        if on and start is None:
            start = k
        elif not on and start is not None:
            if best is None or k - start > best[1] - best[0] + 1:
                best = (start, k - 1)
            start = None
    return best


def _check_pwm_in_flight(path: Any, read: Any, first_s: float, last_s: float) -> None:
    """Refuses a PWM reading between ``first_s`` and ``last_s`` (from the file's start) farther
    than :data:`NANOBENCH_PWM_SLACK` outside [0, 65535], with its line and column."""
    import numpy as np

    t = read["t"].to_numpy() - read["t"].iloc[0]
    rows = (t >= first_s) & (t <= last_s)
    slack = NANOBENCH_PWM_SLACK * CRAZYFLIE_PWM_MAX
    for column in _NANOBENCH_MOTORS:
        values = read[column].to_numpy(dtype=float)
        bad = rows & ((values < -slack) | (values > CRAZYFLIE_PWM_MAX + slack))
        if bad.any():
            row = int(np.nonzero(bad)[0][0])
            raise ValueError(
                f"{os.fspath(path)}: line {row + 2}, column {column}: {float(values[row])!r} in "
                f"flight; allowed: a PWM command in [0, 65535] (less than {slack:.0f} outside it: "
                "clipped)"
            )


def _nanobench_airborne(path: Any, period_s: float, min_altitude_m: float) -> Any:
    """A NanoBench flight on a uniform grid and the first and last sample of its longest run
    above ``min_altitude_m`` with every motor commanded and logged (some files fill gaps in the
    motors' log, or run past its end, with straight lines: :func:`_motors_logged`); the PWM
    clipped into [0, 65535] (``attrs["clipped"]``: how many readings of the span were)."""
    import numpy as np

    read = _nanobench_frame(path)
    frame = _uniform(read, period_s)
    duty = frame[_NANOBENCH_MOTORS].to_numpy() / CRAZYFLIE_PWM_MAX
    t_read = read["t"].to_numpy() - read["t"].iloc[0]
    gaps = (~_motors_logged(read)).astype(float)
    logged = np.interp(frame["t"].to_numpy(), t_read, gaps) == 0.0
    flying = (frame["pz"] > min_altitude_m).to_numpy() & (duty.min(axis=1) > 0.0) & logged
    run = _longest_run(flying)
    if run is None or run[1] == run[0]:
        raise ValueError(f"{os.fspath(path)}: fewer than 2 samples above {min_altitude_m} m with the motors on")
    first, last = run
    _check_pwm_in_flight(path, read, frame["t"].iloc[first] - period_s, frame["t"].iloc[last] + period_s)
    motors = frame[_NANOBENCH_MOTORS].to_numpy(dtype=float, copy=True)
    span = motors[first : last + 1]
    frame.attrs["clipped"] = int(((span < 0.0) | (span > CRAZYFLIE_PWM_MAX)).sum())
    frame[_NANOBENCH_MOTORS] = motors.clip(0.0, CRAZYFLIE_PWM_MAX)
    return frame, first, last


def nanobench_flight_log(
    nanobench_csv: Union[str, "os.PathLike[str]"],
    csv: Union[str, "os.PathLike[str]"],
    thrust_map: PwmThrustMap,
    thrust_constant: float,
    min_altitude_m: float = 0.2,
    period_s: float = 0.01,
) -> Dict[str, Any]:
    """Writes the NanoBench flight ``nanobench_csv`` as a flight-log CSV at ``csv``: the Vicon
    position, velocity and attitude, the Vicon angular velocity turned into body rates, and each
    motor's PWM command (``motor_motor_m1``…``m4`` as ``w1``…``w4``, the Crazyflie's order: front
    right, rear right, rear left, front left) with the battery voltage through ``thrust_map`` into
    a thrust and then the rotor speed ``√(T / thrust_constant)`` (``thrust_constant``: the replayed
    vehicle's ``k_f``, N/(rad/s)², so that the vehicle flies the map's thrust). The flight is
    interpolated onto a uniform ``period_s`` grid (its log drops samples) and cut to the span
    above ``min_altitude_m`` with the motors on. A PWM reading a little outside [0, 65535] (within
    :data:`NANOBENCH_PWM_SLACK` of the range: the dataset's resampling overshoots) is clipped into
    it. Refused, with the file, line and column: a missing column, a PWM farther out, a voltage
    ≤ 0. Returns ``samples``, ``dropped`` (outside the airborne span, after resampling),
    ``clipped`` (PWM readings clipped) and ``sample_period_s``."""
    import numpy as np

    if not thrust_constant > 0.0:
        raise ValueError(f"thrust_constant {thrust_constant!r}; allowed: > 0 N/(rad/s)²")
    frame, first, last = _nanobench_airborne(nanobench_csv, period_s, min_altitude_m)
    duty = thrust_map.lagged(frame[_NANOBENCH_MOTORS].to_numpy() / CRAZYFLIE_PWM_MAX, period_s)
    thrust = thrust_map.thrust_n(duty, frame[_NANOBENCH_VBAT].to_numpy())
    speeds = np.sqrt(np.maximum(thrust, 0.0) / thrust_constant)
    q = frame[["qw", "qx", "qy", "qz"]].to_numpy()
    rates = _world_to_body(q, frame[_NANOBENCH_RATES].to_numpy())
    span = slice(first, last + 1)
    pd = _pandas()
    out = pd.DataFrame(
        {
            "t": np.arange(last + 1 - first) * period_s,
            "x": frame["px"].to_numpy()[span],
            "y": frame["py"].to_numpy()[span],
            "z": frame["pz"].to_numpy()[span],
            "vx": frame["vx"].to_numpy()[span],
            "vy": frame["vy"].to_numpy()[span],
            "vz": frame["vz"].to_numpy()[span],
            "qw": q[span, 0],
            "qx": q[span, 1],
            "qy": q[span, 2],
            "qz": q[span, 3],
            "wx": rates[span, 0],
            "wy": rates[span, 1],
            "wz": rates[span, 2],
        }
    )
    for i in range(4):
        out[f"w{i + 1}"] = speeds[span, i]
    out.to_csv(csv, index=False)
    return {
        "samples": len(out),
        "dropped": len(frame) - len(out),
        "clipped": frame.attrs["clipped"],
        "sample_period_s": period_s,
    }


def _least_squares(a: Any, y: Any, names: Any) -> Any:
    """``a c = y`` by least squares (columns scaled to unit norm): the values, their standard
    errors ``σ √(AᵀA)⁻¹`` and the residual; values that always act together (a normal matrix
    singular to 1e-12) refused by name."""
    import numpy as np

    scale = np.linalg.norm(a, axis=0)
    if (scale <= 0).any():
        never = [n for n, v in zip(names, scale) if v <= 0]
        raise ValueError(f"the flights cannot identify {', '.join(never)}: it never acts in them")
    scaled = a / scale
    _, singular, vt = np.linalg.svd(scaled, full_matrices=False)
    if singular[-1] < 1e-6 * singular[0]:
        together = [n for n, v in zip(names, vt[-1]) if abs(v) > 0.1]
        raise ValueError(
            f"the flights cannot identify {', '.join(together)}: they always act together in "
            "them; allowed: flights that tell them apart (vary the thrust and the battery voltage)"
        )
    coef_scaled, *_ = np.linalg.lstsq(scaled, y, rcond=None)
    coef = coef_scaled / scale
    resid = y - a @ coef
    sigma = math.sqrt(float(resid @ resid) / (len(y) - len(names)))
    std = sigma * np.sqrt(np.diag(np.linalg.inv(scaled.T @ scaled))) / scale
    return coef, std, resid


def fit_pwm_thrust_map(
    nanobench_csvs: Any,
    mass_kg: float,
    time_constants_s: Any = (0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1, 0.15),
    voltage: bool = True,
    min_altitude_m: float = 0.2,
    period_s: float = 0.01,
) -> Dict[str, Any]:
    """Identifies a :class:`PwmThrustMap` from NanoBench training flights by linear least squares
    on the vertical force in the body frame: ``m (Rᵀ(v̇ + g e_z))_z = Σ_i T(u_i, V)`` over every
    airborne sample interval (``v̇`` the Vicon velocity's forward difference over the interval,
    the command of its first sample held over it, as the replay does), for each motor time
    constant of ``time_constants_s`` in turn; the map of the smallest residual wins, its
    coefficients with their standard errors ``σ √(AᵀA)⁻¹``. ``voltage=False`` fits the map
    without the battery-voltage term. Refused: fewer samples than coefficients, or an
    ill-conditioned fit (a coefficient whose relative standard error exceeds 10 %, named).
    Returns ``map`` (the winner), ``residual_rms_n``, ``r_squared``, ``samples`` and
    ``by_time_constant`` (each tried τ with its residual)."""
    import numpy as np

    if not mass_kg > 0.0:
        raise ValueError(f"mass_kg {mass_kg!r}; allowed: > 0 kg")
    flights = []
    for path in nanobench_csvs:
        frame, first, last = _nanobench_airborne(path, period_s, min_altitude_m)
        q = frame[["qw", "qx", "qy", "qz"]].to_numpy()
        v = frame[["vx", "vy", "vz"]].to_numpy()
        # Over [t_k, t_k+1], the command of sample k held: the forward difference.
        accel = np.zeros_like(v)
        accel[:-1] = (v[1:] - v[:-1]) / period_s
        accel[:, 2] += 9.80665
        force_z = mass_kg * _world_to_body(q, accel)[:, 2]
        rows = np.arange(first, min(last + 1, len(frame) - 1))
        flights.append((frame[_NANOBENCH_MOTORS].to_numpy() / CRAZYFLIE_PWM_MAX, frame[_NANOBENCH_VBAT].to_numpy(), force_z, rows))
    names = ["c0", "c_u", "c_uu"] + (["c_uv"] if voltage else [])
    tried = []
    best = None
    for tau in time_constants_s:
        shape = PwmThrustMap(0.0, 0.0, 0.0, time_constant_s=float(tau))
        a_rows, y_rows = [], []
        for duty, vbat, force_z, rows in flights:
            u = shape.lagged(duty, period_s)[rows]
            cols = [np.full(len(rows), 4.0), u.sum(axis=1), (u * u).sum(axis=1)]
            if voltage:
                cols.append((u * vbat[rows, None]).sum(axis=1))
            a_rows.append(np.stack(cols, axis=1))
            y_rows.append(force_z[rows])
        a, y = np.vstack(a_rows), np.concatenate(y_rows)
        if len(y) <= len(names):
            raise ValueError(f"{len(y)} airborne samples; allowed: more than {len(names)}")
        coef, std, resid = _least_squares(a, y, names)
        tried.append({"time_constant_s": float(tau), "residual_rms_n": float(np.sqrt(np.mean(resid**2)))})
        if best is None or tried[-1]["residual_rms_n"] < best[0]:
            best = (tried[-1]["residual_rms_n"], float(tau), coef, std, float(1 - resid.var() / y.var()), len(y))
    _, tau, coef, std, r2, samples = best
    loose = [f"{n} ({c:.4g} ± {s:.2g})" for n, c, s in zip(names, coef, std) if abs(s) > 0.1 * abs(c)]
    if loose:
        raise ValueError(
            f"the flights cannot identify {', '.join(loose)}; allowed: flights that excite them "
            "(relative standard error at most 10 %: vary the thrust and the battery voltage)"
        )
    values = dict(zip(names, (float(c) for c in coef)))
    thrust_map = PwmThrustMap(
        c0=values["c0"],
        c_u=values["c_u"],
        c_uu=values["c_uu"],
        c_uv=values.get("c_uv", 0.0),
        time_constant_s=tau,
        std_errors=dict(zip(names, (float(s) for s in std))),
        source=f"fit_pwm_thrust_map of {len(flights)} NanoBench flight(s), mass {mass_kg} kg",
    )
    return {
        "map": thrust_map,
        "residual_rms_n": best[0],
        "r_squared": r2,
        "samples": samples,
        "by_time_constant": tried,
    }
