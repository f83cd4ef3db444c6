"""The error experiment of the paper's Fig. 4, and the rate profiles that drive it.

The same true rate profile is integrated twice by Savage's algorithm: directly, and after
passing through the gyro model of Eq. 1. The attitude error is clean minus disturbed, per Euler
channel, wrapped to (-180, 180] degrees ("the difference between the attitude angles calculated
in these two ways", Section 4).

API
---
DEFAULT_FS_HZ, DEFAULT_MINOR_STEPS
    Defaults for what the paper does not state (sample rate, minor steps per update).
n_samples, sample_times
    Sample count and sample mid-times of a run.
constant_profile, step_profile, piecewise_linear_profile, successive_axes_profile
    True rate profiles, deg/s, shape (n_samples, 3) (the Signal Builder's role).
run_options
    Keyword arguments for simulate from a notebook's flat parameters, validated at once.
ErrorRun
    Result of one experiment: times, clean and disturbed Euler angles, error.
simulate
    Run the experiment for a batch of profiles.
source_breakdown
    The paper's Figs. 5-10: one error source at a time, then all together.
model_output
    The paper's Fig. 3: the gyro model's output for a constant input.
rate_sweep, accel_sweep
    The paper's Figs. 11-17: roll error over time for a range of input rates or accelerations.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from . import attitude
from .sensors import (Conventions, ErrorSources, GyroSpec, _check_positive, measure,
                      resolve_gyro)
from .units import DEG, RAD

# 1 kHz: twice the widest bandwidth in Table 1 (laser, 500 Hz), so every gyro's band is
# representable; 10 s then gives the 10,000 samples per run of the benchmark.
DEFAULT_FS_HZ = 1000.0
# Four minor steps per attitude update (Savage's multi-sample coning, 250 Hz updates at 1 kHz).
DEFAULT_MINOR_STEPS = 4

__all__ = [
    "DEFAULT_FS_HZ", "DEFAULT_MINOR_STEPS", "n_samples", "sample_times", "constant_profile",
    "step_profile", "piecewise_linear_profile", "successive_axes_profile", "ErrorRun",
    "simulate", "source_breakdown", "rate_sweep", "accel_sweep", "BREAKDOWN_SOURCES",
    "model_output", "run_options",
]


def n_samples(duration_s: float, fs_hz: float) -> int:
    """round(duration * fs), checked to be a positive integer count."""
    _check_positive("duration_s", duration_s)
    _check_positive("fs_hz", fs_hz)
    n = int(round(duration_s * fs_hz))
    if n < 1 or abs(n - duration_s * fs_hz) > 1e-6 * max(1.0, n):
        raise ValueError(f"duration_s: duration_s * fs_hz must be a whole number of samples, "
                         f"got {duration_s} s * {fs_hz} Hz")
    return n


def sample_times(duration_s: float, fs_hz: float) -> np.ndarray:
    """Mid-times (k + 1/2) / fs of the samples, s, shape (n_samples,).

    A sample is the mean rate over its interval (a rate-integrating gyro); sampling a
    piecewise-linear profile at the mid-times gives the exact angle increments when its knots
    fall on sample boundaries (multiples of 1/fs).
    """
    return (np.arange(n_samples(duration_s, fs_hz)) + 0.5) / fs_hz


def _rates3(rate_dps, name="rate_dps") -> np.ndarray:
    r = np.asarray(rate_dps, dtype=float)
    if r.ndim == 0:
        r = np.array([float(r), 0.0, 0.0])
    if r.shape[-1] != 3 or not np.all(np.isfinite(r)):
        raise ValueError(f"{name}: must be finite with last dimension 3 (roll, pitch, yaw "
                         f"axes), got shape {r.shape}")
    return r


def constant_profile(rate_dps, duration_s: float, fs_hz: float = DEFAULT_FS_HZ) -> np.ndarray:
    """A constant body rate.

    Parameters
    ----------
    rate_dps : float or array_like, shape (3,)
        A scalar is a roll-axis rate.

    Returns
    -------
    ndarray, shape (n_samples, 3), deg/s
    """
    r = _rates3(rate_dps)
    return np.broadcast_to(r, (n_samples(duration_s, fs_hz), 3)).copy()


def step_profile(times_s: Sequence[float], rates_dps, duration_s: float,
                 fs_hz: float = DEFAULT_FS_HZ) -> np.ndarray:
    """Piecewise-constant rates: rates_dps[i] from times_s[i] until the next time.

    Parameters
    ----------
    times_s : array_like, shape (k,)
        Increasing switching times, the first 0.
    rates_dps : array_like, shape (k, 3)

    Returns
    -------
    ndarray, shape (n_samples, 3), deg/s
    """
    t_k, r_k = _knots(times_s, rates_dps)
    idx = np.searchsorted(t_k, sample_times(duration_s, fs_hz), side="right") - 1
    return r_k[idx]


def piecewise_linear_profile(times_s: Sequence[float], rates_dps, duration_s: float,
                             fs_hz: float = DEFAULT_FS_HZ) -> np.ndarray:
    """Rates linearly interpolated between knots (held constant after the last one).

    Parameters
    ----------
    times_s : array_like, shape (k,)
        Increasing knot times, the first 0.
    rates_dps : array_like, shape (k, 3)

    Returns
    -------
    ndarray, shape (n_samples, 3), deg/s
    """
    t_k, r_k = _knots(times_s, rates_dps)
    t = sample_times(duration_s, fs_hz)
    return np.stack([np.interp(t, t_k, r_k[:, i]) for i in range(3)], axis=-1)


def _knots(times_s, rates_dps):
    t_k = np.asarray(times_s, dtype=float)
    r_k = _rates3(rates_dps)
    if t_k.ndim != 1 or r_k.shape != (t_k.size, 3) or t_k.size == 0:
        raise ValueError(f"rates_dps: must have shape (len(times_s), 3), got {r_k.shape} for "
                         f"{t_k.size} times")
    if t_k[0] != 0 or np.any(np.diff(t_k) <= 0) or not np.all(np.isfinite(t_k)):
        raise ValueError("times_s: must start at 0 and increase strictly")
    return t_k, r_k


def successive_axes_profile(rate_dps: float, axis_duration_s: float,
                            fs_hz: float = DEFAULT_FS_HZ,
                            axes: Sequence[int] = (0, 1, 2)) -> np.ndarray:
    """One axis at a time: rate_dps on axes[0] for axis_duration_s, then on axes[1], ...

    The paper's way of keeping the three attitude channels apart ("successive non-null angular
    speed signals on the three inputs", Section 4).

    Returns
    -------
    ndarray, shape (len(axes) * n_samples(axis_duration_s), 3), deg/s
    """
    n = n_samples(axis_duration_s, fs_hz)
    if not np.isfinite(rate_dps):
        raise ValueError(f"rate_dps: must be finite, got {rate_dps!r}")
    out = np.zeros((n * len(axes), 3))
    for i, ax in enumerate(axes):
        if ax not in (0, 1, 2):
            raise ValueError(f"axes: each must be 0, 1 or 2 (roll, pitch, yaw), got {ax!r}")
        out[i * n:(i + 1) * n, ax] = rate_dps
    return out


@dataclass(frozen=True)
class ErrorRun:
    """One experiment (or a batch of them).

    Attributes
    ----------
    t_s : ndarray, shape (n_updates + 1,)
        Attitude update times, s, starting at 0.
    clean_deg, disturbed_deg : ndarray, shape (..., n_updates + 1, 3)
        Roll, pitch, yaw from the true and from the measured rates, deg.
    error_deg : ndarray, shape (..., n_updates + 1, 3)
        clean - disturbed, wrapped to (-180, 180] deg.
    measured_dps : ndarray, shape (..., n_samples, 3) or None
        The gyro output, deg/s, when asked for.
    settings : dict
        What produced it (gyro, sources, conventions, fs, minor steps, order, coning, seed).
    """

    t_s: np.ndarray
    clean_deg: np.ndarray
    disturbed_deg: np.ndarray
    error_deg: np.ndarray
    measured_dps: np.ndarray | None = None
    settings: dict = field(default_factory=dict)

    @property
    def roll_error_deg(self) -> np.ndarray:
        """error_deg[..., 0], shape (..., n_updates + 1)."""
        return self.error_deg[..., 0]

    @property
    def final_roll_error_deg(self) -> np.ndarray:
        """Roll error at the end of the run, shape (...)."""
        return self.error_deg[..., -1, 0]


def simulate(gyro: "str | GyroSpec | Mapping", rate_dps: np.ndarray,
             accel_ms2: "float | np.ndarray" = 0.0, fs_hz: float = DEFAULT_FS_HZ,
             sources: ErrorSources = ErrorSources(), conventions: Conventions = Conventions(),
             minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
             coning: bool = True, seed: "int | np.random.Generator | None" = 0,
             keep_measured: bool = False) -> ErrorRun:
    """The experiment of Fig. 4 for a batch of rate profiles.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
        "MEMS", "FOG", "laser", a custom spec, or its fields.
    rate_dps : ndarray, shape (..., n_samples, 3)
        True body rates at the sample mid-times, deg/s.
    accel_ms2 : float or ndarray broadcastable to (..., n_samples)
        Resultant acceleration a_r, m/s^2.
    fs_hz : float
        Gyro sample rate = minor-step rate, Hz.
    sources, conventions
        See gyro_attitude.sensors.
    minor_steps, order, coning
        See gyro_attitude.attitude.integrate. n_samples must be a multiple of minor_steps.
    seed : int or numpy Generator
        Noise seed. Same seed, same numbers.
    keep_measured : bool
        Also return the gyro output.

    Returns
    -------
    ErrorRun
    """
    spec = resolve_gyro(gyro)
    _check_positive("fs_hz", fs_hz)
    rate = np.asarray(rate_dps, dtype=float)
    if rate.ndim < 2 or rate.shape[-1] != 3:
        raise ValueError(f"rate_dps: must have shape (..., n_samples, 3), got {rate.shape}")
    if not np.all(np.isfinite(rate)):
        raise ValueError("rate_dps: must be finite")
    dt = 1.0 / fs_hz
    rate_rps = rate * DEG
    measured = measure(spec, rate_rps, accel_ms2, fs_hz, sources, conventions, seed)
    q_dist = attitude.integrate(measured * dt, minor_steps, order, coning)
    lead = rate.shape[:-2]
    flat = rate.reshape((-1,) + rate.shape[-2:])
    if flat.shape[0] > 1 and np.array_equal(flat, np.broadcast_to(flat[:1], flat.shape)):
        # every run has the same true profile (noise ensembles): integrate it once
        q_one = attitude.integrate(flat[0] * DEG * dt, minor_steps, order, coning)
        q_clean = np.broadcast_to(q_one, lead + q_one.shape)
        clean = np.broadcast_to(attitude.quat_to_euler(q_one) * RAD, lead + q_one.shape[:-1]
                                + (3,))
    else:
        q_clean = attitude.integrate(rate_rps * dt, minor_steps, order, coning)
        clean = attitude.quat_to_euler(q_clean) * RAD
    dist = attitude.quat_to_euler(q_dist) * RAD
    t = np.arange(q_clean.shape[-2]) * minor_steps * dt
    settings = dict(gyro=spec.name, sources=sources, conventions=conventions, fs_hz=fs_hz,
                    minor_steps=minor_steps, order=order, coning=coning, seed=seed)
    return ErrorRun(t, clean, dist, attitude.wrap_deg(clean - dist),
                    measured * RAD if keep_measured else None, settings)


# The paper's Figs. 5-10 panels: each source alone, then all (scale factor from Fig. 8 on).
BREAKDOWN_SOURCES = {
    "bias": ErrorSources.only("bias"),
    "accel": ErrorSources.only("accel"),
    "noise": ErrorSources.only("noise"),
    "scale_factor": ErrorSources.only("scale_factor"),
    "all": ErrorSources(),
}


def source_breakdown(gyro, rate_dps, accel_ms2: float, duration_s: float,
                     fs_hz: float = DEFAULT_FS_HZ, include_scale_factor: bool = True,
                     n_realisations: int = 1, **kwargs) -> dict[str, ErrorRun]:
    """Each error source alone and all together, for one constant rate (Figs. 5-10).

    Parameters
    ----------
    gyro
        As in simulate.
    rate_dps : float or array_like, shape (3,)
        Constant true rate (a scalar is on the roll axis).
    accel_ms2 : float
    duration_s : float
    include_scale_factor : bool
        Figs. 5-7 show bias, acceleration, noise and all errors; Figs. 8-10 add the scale factor
        alone. In both the "all" run has every source on (Eq. 1 complete).
    n_realisations : int
        Noise realisations (leading batch axis of the noisy runs); the same seed gives the
        "noise" and the "all" runs the same noise.
    **kwargs
        Passed to simulate (conventions, minor_steps, order, coning, seed).

    Returns
    -------
    dict of ErrorRun, keyed "bias", "accel", "noise", ["scale_factor",] "all".
    """
    if isinstance(n_realisations, bool) or not isinstance(n_realisations, (int, np.integer)) \
            or n_realisations < 1:
        raise ValueError(f"n_realisations: must be an integer >= 1, got {n_realisations!r}")
    profile = constant_profile(rate_dps, duration_s, fs_hz)
    out = {}
    for key, src in BREAKDOWN_SOURCES.items():
        if key == "scale_factor" and not include_scale_factor:
            continue
        prof = profile if not src.noise else np.broadcast_to(profile, (n_realisations,)
                                                             + profile.shape)
        out[key] = simulate(gyro, prof, accel_ms2, fs_hz, sources=src, **kwargs)
    return out


def rate_sweep(gyro, rates_dps, accel_ms2: float, duration_s: float,
               fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
               axis: int = 0, **kwargs) -> ErrorRun:
    """Runs at each constant input rate on one axis (Figs. 11-16), as one batch.

    Parameters
    ----------
    rates_dps : array_like, shape (n_rates,)
    axis : int
        0 roll (the paper's channel), 1 pitch, 2 yaw.

    Returns
    -------
    ErrorRun with batch shape (n_rates,).
    """
    rates = np.asarray(rates_dps, dtype=float)
    if rates.ndim != 1 or not np.all(np.isfinite(rates)):
        raise ValueError(f"rates_dps: must be a finite 1-D array, got shape {rates.shape}")
    if axis not in (0, 1, 2):
        raise ValueError(f"axis: must be 0, 1 or 2, got {axis!r}")
    n = n_samples(duration_s, fs_hz)
    profile = np.zeros((rates.size, n, 3))
    profile[:, :, axis] = rates[:, None]
    return simulate(gyro, profile, accel_ms2, fs_hz, sources=sources, **kwargs)


def accel_sweep(gyro, accels_ms2, rate_dps: float, duration_s: float,
                fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
                **kwargs) -> ErrorRun:
    """Runs at each constant acceleration, with a constant roll rate (Fig. 17), as one batch.

    Parameters
    ----------
    accels_ms2 : array_like, shape (n_accels,)

    Returns
    -------
    ErrorRun with batch shape (n_accels,).
    """
    acc = np.asarray(accels_ms2, dtype=float)
    if acc.ndim != 1 or not np.all(np.isfinite(acc)):
        raise ValueError(f"accels_ms2: must be a finite 1-D array, got shape {acc.shape}")
    profile = np.broadcast_to(constant_profile(rate_dps, duration_s, fs_hz),
                              (acc.size, n_samples(duration_s, fs_hz), 3))
    return simulate(gyro, profile, acc[:, None], fs_hz, sources=sources, **kwargs)


def model_output(gyro, rate_dps, accel_ms2: float, duration_s: float,
                 fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
                 conventions: Conventions = Conventions(),
                 seed: "int | np.random.Generator | None" = 0):
    """The gyro model's output for a constant true rate (Fig. 3).

    Returns
    -------
    t_s : ndarray, shape (n_samples,)
        Sample mid-times.
    input_dps, output_dps : ndarray, shape (n_samples, 3)
        True and measured rates, deg/s.
    """
    spec = resolve_gyro(gyro)
    profile = constant_profile(rate_dps, duration_s, fs_hz)
    out = measure(spec, profile * DEG, accel_ms2, fs_hz, sources, conventions, seed) * RAD
    return sample_times(duration_s, fs_hz), profile, out


def run_options(span: str = "full", bias_fraction: float = 1.0,
                scale_factor_fraction: float = 1.0, accel_sensitivity_fraction: float = 1.0,
                noise: str = "sqrt_fs", saturate: bool = True, bandlimit: bool = False,
                disturbed_axes=(0, 1, 2), minor_steps: int = DEFAULT_MINOR_STEPS, taylor_order: int | None = None,
                coning: bool = True, seed: int = 0) -> dict:
    """Keyword arguments for simulate() and the sweeps, from flat (papermill) parameters.

    Everything is validated here, so a notebook with an impossible value stops in its first
    cell after the parameters, with a ValueError naming the parameter.

    Returns
    -------
    dict with keys conventions, minor_steps, order, coning, seed.
    """
    conv = Conventions(span=span, bias_fraction=bias_fraction,
                       scale_factor_fraction=scale_factor_fraction,
                       accel_sensitivity_fraction=accel_sensitivity_fraction, noise=noise,
                       saturate=bool(saturate), bandlimit=bool(bandlimit),
                       disturbed_axes=tuple(disturbed_axes))
    if isinstance(minor_steps, bool) or not isinstance(minor_steps, (int, np.integer)) \
            or minor_steps < 1:
        raise ValueError(f"minor_steps: must be an integer >= 1, got {minor_steps!r}")
    if taylor_order is not None:
        attitude.quaternion_increments(np.zeros(3), taylor_order)  # validates the order
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: must be an integer >= 0, got {seed!r}")
    return dict(conventions=conv, minor_steps=int(minor_steps), order=taylor_order,
                coning=bool(coning), seed=int(seed))
