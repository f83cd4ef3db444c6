"""Closed-form twins of the simulated errors, for constant-rate runs.

With constant true rate omega_i on the roll axis and constant a_r, Eq. 1 gives a constant measured
rate on every axis, so both attitudes are exact rotations about fixed axes and the errors have
closed forms:

first order (small errors, errors on the roll axis only)
    roll error(t) = -[(omega_i + S a_r + B)(1 + dK/K) - omega_i] t
                  = -[B (1+k) + S a_r (1+k) + omega_i k] t,      k = dK/K (sources off -> 0)
exact (noise-free, every axis disturbed as the model does)
    error = euler(exp(omega_i t)) - euler(exp(omega_meas t)), omega_meas from Eq. 1 with the
    saturation of the model, wrapped to (-180, 180].
noise (sigma the per-sample std, fs the sample rate, rectangular integration)
    std of the integrated angle after n = t fs samples: sigma sqrt(n) / fs = sigma sqrt(t / fs),
    times (1 + k) when the scale factor is on; = N sqrt(t) under the default "sqrt_fs".

API
---
bias_error_deg, accel_error_deg, scale_factor_error_deg
    The first-order terms, each alone (as the paper isolates them).
first_order_error_deg
    Their sum with cross terms, for any set of sources.
exact_constant_error_deg
    The exact noise-free Euler error of a constant-rate run, all three channels.
noise_angle_std_deg
    Standard deviation of the noise-only attitude error versus time.
time_to_reach_s
    When a first-order error with noise band first reaches a threshold.
"""

from __future__ import annotations

import numpy as np

from . import attitude
from .sensors import (Conventions, ErrorSources, GyroSpec, accel_sensitivity_rps_per_ms2,
                      bias_rps, noise_sigma_rps, resolve_gyro, scale_factor_error)
from .units import DEG, RAD

__all__ = ["bias_error_deg", "accel_error_deg", "scale_factor_error_deg",
           "first_order_error_deg", "exact_constant_error_deg", "noise_angle_std_deg",
           "time_to_reach_s"]


def _k(spec, sources, conventions):
    return scale_factor_error(spec, conventions) if sources.scale_factor else 0.0


def bias_error_deg(gyro, t_s, conventions: Conventions = Conventions()) -> np.ndarray:
    """Roll error from the bias alone, -B t, deg (broadcast over t_s)."""
    spec = resolve_gyro(gyro)
    return -bias_rps(spec, conventions) * RAD * np.asarray(t_s, dtype=float)


def accel_error_deg(gyro, accel_ms2, t_s, conventions: Conventions = Conventions()) -> np.ndarray:
    """Roll error from the acceleration sensitivity alone, -S a_r t, deg."""
    spec = resolve_gyro(gyro)
    return (-accel_sensitivity_rps_per_ms2(spec, conventions) * RAD
            * np.asarray(accel_ms2, dtype=float) * np.asarray(t_s, dtype=float))


def scale_factor_error_deg(gyro, rate_dps, t_s,
                           conventions: Conventions = Conventions()) -> np.ndarray:
    """Roll error from the scale-factor error alone, -omega_i (dK/K) t, deg."""
    spec = resolve_gyro(gyro)
    return (-scale_factor_error(spec, conventions) * np.asarray(rate_dps, dtype=float)
            * np.asarray(t_s, dtype=float))


def first_order_error_deg(gyro, rate_dps, accel_ms2, t_s,
                          sources: ErrorSources = ErrorSources(),
                          conventions: Conventions = Conventions()) -> np.ndarray:
    """-[(S a_r + B)(1 + k) + omega_i k] t for the deterministic sources that are on, deg.

    Noise has zero mean and adds nothing here; see noise_angle_std_deg. Arguments broadcast.
    """
    spec = resolve_gyro(gyro)
    k = _k(spec, sources, conventions)
    drift = 0.0
    if sources.bias:
        drift = drift + bias_rps(spec, conventions) * RAD
    if sources.accel:
        drift = drift + accel_sensitivity_rps_per_ms2(spec, conventions) * RAD \
            * np.asarray(accel_ms2, dtype=float)
    drift = drift * (1.0 + k) + np.asarray(rate_dps, dtype=float) * k
    return -drift * np.asarray(t_s, dtype=float)


def exact_constant_error_deg(gyro, rate_dps, accel_ms2, t_s,
                             sources: ErrorSources = ErrorSources(),
                             conventions: Conventions = Conventions()) -> np.ndarray:
    """Exact noise-free Euler error of a constant-rate run, deg.

    Parameters
    ----------
    rate_dps : float or array_like, shape (..., 3)
        Constant true rate (a scalar is on the roll axis).
    accel_ms2 : float
    t_s : array_like, shape (n_times,)

    Returns
    -------
    ndarray, shape (..., n_times, 3): roll, pitch, yaw error, wrapped to (-180, 180].
    """
    spec = resolve_gyro(gyro)
    r = np.asarray(rate_dps, dtype=float)
    if r.ndim == 0:
        r = np.array([float(r), 0.0, 0.0])
    w = np.array(r * DEG, dtype=float)
    k = _k(spec, sources, conventions)
    offset = 0.0
    if sources.bias:
        offset = offset + bias_rps(spec, conventions)
    if sources.accel:
        offset = offset + accel_sensitivity_rps_per_ms2(spec, conventions) * float(accel_ms2)
    meas = (w + offset) * (1.0 + k)
    clean_axes = [a for a in range(3) if a not in conventions.disturbed_axes]
    meas[..., clean_axes] = w[..., clean_axes]
    if conventions.saturate:
        lim = spec.range_dps * DEG
        meas = np.clip(meas, -lim, lim)
    t = np.asarray(t_s, dtype=float)
    clean = attitude.quat_to_euler(attitude.exact_quaternion(w, t))
    dist = attitude.quat_to_euler(attitude.exact_quaternion(meas, t))
    return attitude.wrap_deg((clean - dist) * RAD)


def noise_angle_std_deg(gyro, t_s, fs_hz: float, conventions: Conventions = Conventions(),
                        scale_factor: bool = False) -> np.ndarray:
    """Standard deviation of the noise-only angle error at times t_s, deg.

    sigma * sqrt(t / fs) with sigma the per-sample std of the chosen noise convention (exact for
    the rectangular integration at t = whole samples; band limiting is not accounted for).
    """
    spec = resolve_gyro(gyro)
    k = scale_factor_error(spec, conventions) if scale_factor else 0.0
    sigma = noise_sigma_rps(spec, fs_hz, conventions)
    return sigma * RAD * np.sqrt(np.asarray(t_s, dtype=float) / fs_hz) * (1.0 + k)


def time_to_reach_s(threshold_deg: float, drift_dps: float, noise_arw_dps_rthz: float = 0.0,
                    n_sigma: float = 0.0) -> float:
    """First t > 0 with |drift| t + n_sigma * ARW * sqrt(t) >= threshold (inf if never).

    Parameters
    ----------
    threshold_deg : float
        Attitude error to reach, deg (> 0).
    drift_dps : float
        Deterministic drift rate, deg/s.
    noise_arw_dps_rthz : float
        Angle random walk (N sqrt(fs) / sqrt(fs) = N under "sqrt_fs"), deg/sqrt(s).
    n_sigma : float
        How many noise standard deviations to add (0: drift only).
    """
    if not (np.isfinite(threshold_deg) and threshold_deg > 0):
        raise ValueError(f"threshold_deg: must be > 0, got {threshold_deg!r}")
    a = abs(drift_dps)
    b = n_sigma * noise_arw_dps_rthz
    if a == 0 and b == 0:
        return float("inf")
    if a == 0:
        return (threshold_deg / b) ** 2
    # a x^2 + b x - thr = 0 with x = sqrt(t)
    x = (-b + np.sqrt(b * b + 4 * a * threshold_deg)) / (2 * a)
    return float(x * x)
