"""The noise model checked by Allan deviation (issue 5), as IEEE practice reads a gyro.

IEEE Std 952-1997 (single-axis interferometric fiber optic gyros), Annex C "Allan variance
method", and IEEE Std 1431-2004 (Coriolis vibratory gyros) identify a gyro's noise terms from the
Allan deviation (ADEV) of its output recorded at rest: white rate noise, whose coefficient is the
angle random walk N, shows as a slope of -1/2 on a log-log plot, and N is read off that line at
tau = 1 s (sigma(tau) = N / sqrt(tau)); bias instability shows as a flat floor of height
sqrt(2 ln 2 / pi) B_inst = 0.664 B_inst; rate random walk as a slope of +1/2.

Here the gyro model of Eq. 1 (sensors.measure) is put through the same procedure: a stationary
record (zero true rate, zero acceleration) is generated, its overlapping ADEV computed with
allantools (Riley & Howe, NIST SP 1065, eq. 11), and N read back and compared with Table 1.

What the model can and cannot show. Eq. 1's bias B is a constant. A constant rate integrates to a
linear angle ramp, which the second difference x[n+2m] - 2 x[n+m] + x[n] of the Allan variance
annihilates: a constant bias does not appear in the ADEV at all (``bias_invisibility`` computes
this, by two routes). Eq. 1 has no bias instability, so with its constant bias and white noise
the ADEV follows the -1/2 line down indefinitely. ``bias_floor_reference_dps`` gives the height
at which a bias-instability floor equal to the datasheet bias would sit, as a reference only.

Statistics. Confidence intervals use the equivalent degrees of freedom (edf) of the overlapping
estimate by Greenhall's algorithm (allantools.edf_greenhall; Greenhall & Riley 2003) for white
rate noise (alpha = 0, the model's noise type, known here rather than identified) and the
chi-square interval of NIST SP 1065 eq. 45 (allantools.confidence_interval). The relative
standard deviation of ln ADEV is 1/sqrt(2 edf) (for white rate noise edf ~ 1.5 T / tau, Lesage &
Audoin 1973).

Units: SI inside; rates in deg/s and densities in (deg/s)/sqrt(Hz) at the boundary, with the unit
in the name.

API
---
BIAS_INSTABILITY_FACTOR, ONE_SIGMA_CI, THREE_SIGMA_CI, DEFAULT_TAU_RANGE_S, DEFAULT_SOURCES
    Constants: the flicker-floor factor 0.664, confidence levels, the -1/2 fit window, and the
    error sources of a stationary record (bias + noise).
stationary_output
    The gyro's output at rest, deg/s, shape (n_samples,) or (n_samples, 3).
log_taus
    Averaging times about 10 per decade, whole multiples of 1/fs, including tau = 1 s.
AdevCurve, overlapping_adev
    Overlapping ADEV of a rate record (allantools.oadev, data_type="freq"), with edf and CI.
noise_density_from_adev, readback_sigma_bound
    N from the -1/2 line at tau = 1 s (slope fixed), and a bound on its relative std.
adev_slope, slope_sigma_bound
    The log-log slope over a window (free fit), and a bound on its std.
readback_tolerance
    Relative tolerance for the read-back: the chi-square CI of ADEV(tau = 1 s) for the record.
convention_factor, expected_noise_density_dps_per_rtHz
    What the read-back should be under a noise convention: N times sigma / (N sqrt(fs)).
bias_floor_reference_dps, floor_crossing_tau_s, bias_invisibility
    The constant bias: where a bias-instability floor of that size would sit, where the -1/2 line
    crosses it, and the computed proof that the constant cancels.
GyroCheck, check_gyro
    The whole check for one gyro.
check_rows, check_markdown
    Result rows (quantity, value, unit) and the computed "what we see" text.
plot_adev
    The log-log ADEV figure of several gyros in the house style.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

import allantools
import numpy as np

from .experiment import n_samples
from .sensors import (Conventions, ErrorSources, GyroSpec, _check_open_unit, _check_positive,
                      bias_rps, measure, noise_sigma_rps, resolve_gyro, scale_factor_error)
from .units import DEG, RAD

__all__ = [
    "BIAS_INSTABILITY_FACTOR", "ONE_SIGMA_CI", "THREE_SIGMA_CI", "DEFAULT_TAU_RANGE_S",
    "DEFAULT_SOURCES", "stationary_output", "log_taus", "AdevCurve", "overlapping_adev",
    "noise_density_from_adev", "readback_sigma_bound", "adev_slope", "slope_sigma_bound",
    "readback_tolerance", "convention_factor", "expected_noise_density_dps_per_rtHz",
    "bias_floor_reference_dps", "floor_crossing_tau_s", "bias_invisibility", "GyroCheck",
    "check_gyro", "check_rows", "check_markdown", "plot_adev",
]

# IEEE 952-1997 Annex C: flicker rate noise of coefficient B gives a flat ADEV of
# B * sqrt(2 ln 2 / pi) for tau well above 1 / f_cutoff.
BIAS_INSTABILITY_FACTOR = math.sqrt(2.0 * math.log(2.0) / math.pi)
ONE_SIGMA_CI = math.erf(1.0 / math.sqrt(2.0))      # 0.6827
THREE_SIGMA_CI = math.erf(3.0 / math.sqrt(2.0))    # 0.9973
# Read N from one decade either side of tau = 1 s: IEEE practice reads the -1/2 line at 1 s.
DEFAULT_TAU_RANGE_S = (0.1, 10.0)
DEFAULT_SOURCES = ErrorSources.only("bias", "noise")
# Stable32's "stop ratio" for the overlapping ADEV: the longest tau is a quarter of the record.
_MAX_FRACTION = 0.25
_WHITE_RATE_ALPHA = 0   # frequency-PSD exponent of white rate ("white FM") noise


# --------------------------------------------------------------------------- the record

def stationary_output(gyro: "str | GyroSpec | Mapping", duration_s: float, fs_hz: float,
                      conventions: Conventions = Conventions(), seed: "int | None" = 0,
                      sources: ErrorSources = DEFAULT_SOURCES,
                      axis: "int | None" = 0) -> np.ndarray:
    """The gyro's output at rest: zero true rate, zero acceleration, through sensors.measure.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
        A Table 1 name ("MEMS", "FOG", "laser") or a custom spec.
    duration_s : float
        Record length, s; duration_s * fs_hz must be a whole number of samples.
    fs_hz : float
        Sample rate, Hz.
    conventions : sensors.Conventions
    seed : int
        Noise seed (required when ``sources.noise`` is on).
    sources : sensors.ErrorSources
        Default bias + noise (acceleration and scale factor are irrelevant or off at rest).
    axis : {0, 1, 2} or None
        The axis returned (0 roll); None returns all three.

    Returns
    -------
    ndarray, shape (n_samples,) or (n_samples, 3)
        Output rate, deg/s.
    """
    spec = resolve_gyro(gyro)
    n = n_samples(duration_s, fs_hz)
    if axis is not None and axis not in (0, 1, 2):
        raise ValueError(f"axis: must be 0, 1, 2 or None, got {axis!r}")
    if not isinstance(sources, ErrorSources):
        raise ValueError(f"sources: must be a sensors.ErrorSources, got {type(sources).__name__}")
    if not isinstance(conventions, Conventions):
        raise ValueError(f"conventions: must be a sensors.Conventions, got "
                         f"{type(conventions).__name__}")
    if sources.noise and seed is None:
        raise ValueError("seed: an integer seed is needed when the noise source is on")
    out_rps = measure(spec, np.zeros((n, 3)), 0.0, fs_hz, sources=sources,
                      conventions=conventions, rng=seed)
    out_dps = out_rps * RAD
    return out_dps if axis is None else out_dps[:, axis]


def log_taus(duration_s: float, fs_hz: float, per_decade: int = 10,
             max_fraction: float = _MAX_FRACTION) -> np.ndarray:
    """Averaging times on a log grid that contains tau = 1 s, s.

    tau_k = 10**(k / per_decade) s rounded to a whole number m of samples (m >= 1), up to
    ``max_fraction`` of the record (default 1/4, Stable32's stop ratio for the overlapping ADEV),
    duplicates removed.

    Returns
    -------
    ndarray, shape (n_taus,)
        m / fs_hz for the distinct m, increasing.
    """
    n = n_samples(duration_s, fs_hz)
    if not isinstance(per_decade, (int, np.integer)) or per_decade < 1:
        raise ValueError(f"per_decade: must be a positive integer, got {per_decade!r}")
    if not (np.isfinite(max_fraction) and 0 < max_fraction < 0.5):
        raise ValueError(f"max_fraction: must be in (0, 0.5), got {max_fraction!r}")
    t_lo, t_hi = 1.0 / fs_hz, max_fraction * n / fs_hz
    if t_hi < t_lo:
        raise ValueError(f"duration_s: a record of {n} samples has no usable averaging time")
    k = np.arange(math.floor(per_decade * math.log10(t_lo)),
                  math.ceil(per_decade * math.log10(t_hi)) + 1)
    m = np.unique(np.round(10.0 ** (k / per_decade) * fs_hz))
    m = m[(m >= 1) & (m <= max_fraction * n)]
    return m / fs_hz


# --------------------------------------------------------------------------- the ADEV

@dataclass(frozen=True)
class AdevCurve:
    """An overlapping Allan deviation with its statistics.

    Attributes
    ----------
    taus_s : ndarray, shape (n_taus,)
        Averaging times, s.
    adev_dps : ndarray, shape (n_taus,) or (n_taus, n_columns)
        Overlapping ADEV, deg/s (one column per input column).
    edf : ndarray, shape (n_taus,)
        Equivalent degrees of freedom (Greenhall, overlapping, for noise type ``alpha``).
    ci_low_dps, ci_high_dps : ndarray, the shape of adev_dps
        Chi-square confidence interval at level ``ci`` (NIST SP 1065 eq. 45).
    ci : float
    alpha : int
        Frequency-PSD exponent assumed for the edf (0: white rate noise).
    n_samples : int
    fs_hz : float
    """

    taus_s: np.ndarray
    adev_dps: np.ndarray
    edf: np.ndarray
    ci_low_dps: np.ndarray
    ci_high_dps: np.ndarray
    ci: float
    alpha: int
    n_samples: int
    fs_hz: float

    def index(self, tau_s: float) -> int:
        """Index of ``tau_s`` in taus_s (must be on the grid, to 1e-9 relative)."""
        i = int(np.argmin(np.abs(self.taus_s - tau_s)))
        if abs(self.taus_s[i] - tau_s) > 1e-9 * tau_s:
            raise ValueError(f"tau_s: {tau_s!r} s is not one of the curve's averaging times")
        return i


def _as_rate(rate_dps) -> np.ndarray:
    r = np.asarray(rate_dps, dtype=float)
    if r.ndim not in (1, 2) or r.shape[0] < 3:
        raise ValueError(f"rate_dps: must have shape (n_samples,) or (n_samples, n_columns) "
                         f"with n_samples >= 3, got {r.shape}")
    if not np.all(np.isfinite(r)):
        raise ValueError("rate_dps: must be finite")
    return r


def _check_ci(ci) -> float:
    return _check_open_unit("ci", ci)


def _averaging_factors(taus_s, fs_hz: float, n: int) -> np.ndarray:
    t = np.asarray(taus_s, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise ValueError("taus_s: must be a non-empty 1-D array of positive averaging times")
    m = np.round(t * fs_hz)
    if np.any(np.abs(m - t * fs_hz) > 1e-6 * np.maximum(1.0, m)) or np.any(m < 1):
        raise ValueError(f"taus_s: must be whole multiples of 1/fs_hz = {1.0 / fs_hz:g} s")
    if np.any(np.diff(m) <= 0):
        raise ValueError("taus_s: must be strictly increasing")
    if m[-1] >= n / 2:
        raise ValueError(f"taus_s: the longest usable averaging time for {n} samples is "
                         f"< {n / 2 / fs_hz:g} s, got {t[-1]:g} s")
    return m.astype(int)


def overlapping_adev(rate_dps, fs_hz: float, taus_s=None, ci: float = ONE_SIGMA_CI,
                     alpha: int = _WHITE_RATE_ALPHA) -> AdevCurve:
    """Overlapping Allan deviation of a rate record, with edf and confidence interval.

    Wraps ``allantools.oadev(..., data_type="freq")`` column by column (the rate plays the part
    of the fractional frequency: ADEV is linear in the data, so the unit passes through).
    Note that allantools subtracts the record's mean before integrating (for precision), so a
    constant offset is removed here by construction; ``bias_invisibility`` shows by a second
    route, with the offset kept, that it would cancel anyway.

    Parameters
    ----------
    rate_dps : array_like, shape (n_samples,) or (n_samples, n_columns)
        Rate samples, deg/s.
    fs_hz : float
        Sample rate, Hz.
    taus_s : array_like, shape (n_taus,), optional
        Averaging times, s, whole multiples of 1/fs_hz, increasing, below half the record.
        Default ``log_taus`` of the record.
    ci : float
        Confidence level of the interval (default one sigma, 0.683).
    alpha : int
        Noise type for the edf, the exponent of the frequency PSD (0 white rate noise).

    Returns
    -------
    AdevCurve
    """
    r = _as_rate(rate_dps)
    _check_positive("fs_hz", fs_hz)
    ci = _check_ci(ci)
    if alpha not in (-2, -1, 0, 1, 2):
        raise ValueError(f"alpha: must be an integer noise type in -2..2, got {alpha!r}")
    n = r.shape[0]
    if taus_s is None:
        taus_s = log_taus(n / fs_hz, fs_hz)
    m = _averaging_factors(taus_s, fs_hz, n)
    taus = m / fs_hz
    cols = r.reshape(n, -1) * DEG
    adev = np.empty((m.size, cols.shape[1]))
    for j in range(cols.shape[1]):
        t_out, dev, _, _ = allantools.oadev(cols[:, j], rate=fs_hz, data_type="freq", taus=taus)
        if t_out.shape != taus.shape or not np.allclose(t_out, taus, rtol=1e-12):
            raise RuntimeError("allantools.oadev returned other averaging times than asked for")
        adev[:, j] = dev
    # n rate samples integrate to n + 1 phase (angle) samples
    edf = np.array([allantools.edf_greenhall(alpha=alpha, d=2, m=int(mj), N=n + 1,
                                             overlapping=True) for mj in m])
    lo_f, hi_f = np.array([allantools.confidence_interval(1.0, e, ci=ci) for e in edf]).T
    adev_dps = adev * RAD
    if r.ndim == 1:
        adev_dps = adev_dps[:, 0]
    shape = (-1,) + (1,) * (adev_dps.ndim - 1)
    return AdevCurve(taus_s=taus, adev_dps=adev_dps, edf=edf,
                     ci_low_dps=adev_dps * lo_f.reshape(shape),
                     ci_high_dps=adev_dps * hi_f.reshape(shape), ci=ci, alpha=int(alpha),
                     n_samples=n, fs_hz=float(fs_hz))


# --------------------------------------------------------------------------- reading it

def _window(taus_s, tau_range_s, min_points: int, adev=None, edf=None):
    t = np.asarray(taus_s, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise ValueError("taus_s: must be a non-empty 1-D array of positive averaging times")
    try:
        lo, hi = (float(v) for v in tau_range_s)
    except (TypeError, ValueError):
        raise ValueError(f"tau_range_s: must be a pair (tau_min_s, tau_max_s), got "
                         f"{tau_range_s!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"tau_range_s: must satisfy 0 < tau_min_s < tau_max_s, got "
                         f"{tau_range_s!r}")
    sel = (t >= lo * (1 - 1e-12)) & (t <= hi * (1 + 1e-12))
    if sel.sum() < min_points:
        raise ValueError(f"tau_range_s: needs at least {min_points} averaging times in "
                         f"[{lo:g}, {hi:g}] s, found {int(sel.sum())}")
    out = [np.log(t[sel])]
    if adev is not None:
        a = np.asarray(adev, dtype=float)
        if a.shape != t.shape:
            raise ValueError(f"adev_dps: must have the shape of taus_s {t.shape}, got {a.shape}")
        if not np.all(np.isfinite(a[sel])) or np.any(a[sel] <= 0):
            raise ValueError("adev_dps: must be finite and > 0 in the fit window")
        out.append(np.log(a[sel]))
    if edf is not None:
        e = np.asarray(edf, dtype=float)
        if e.shape != t.shape:
            raise ValueError(f"edf: must have the shape of taus_s {t.shape}, got {e.shape}")
        if not np.all(np.isfinite(e[sel])) or np.any(e[sel] <= 0):
            raise ValueError("edf: must be finite and > 0 in the fit window")
        out.append(e[sel])
    return out


def _density_coeffs(w: np.ndarray) -> np.ndarray:
    # ln N = sum_i a_i (ln adev_i + 0.5 ln tau_i), a_i = w_i / sum w
    return w / w.sum()


def _slope_coeffs(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    # weighted least-squares slope = sum_i c_i ln adev_i
    xbar = np.sum(w * x) / w.sum()
    sxx = np.sum(w * (x - xbar) ** 2)
    return w * (x - xbar) / sxx


def noise_density_from_adev(taus_s, adev_dps, tau_range_s=DEFAULT_TAU_RANGE_S,
                            edf=None) -> float:
    """The density N read from the -1/2 line at tau = 1 s, (deg/s)/sqrt(Hz).

    Fits ln adev = ln N - 1/2 ln tau (slope fixed at -1/2, white rate noise) over the averaging
    times in ``tau_range_s``: ln N = weighted mean of ln adev + 1/2 ln tau, weighted by ``edf``
    (inverse variance of ln adev, 2 edf) when given, else equally. sigma(1 s) = N: for the
    "sqrt_fs" noise convention this is Table 1's density; for others it is N times
    ``convention_factor``.

    Parameters
    ----------
    taus_s : array_like, shape (n_taus,)
    adev_dps : array_like, shape (n_taus,)
        ADEV, deg/s.
    tau_range_s : (float, float)
        The white-noise window, s (default one decade either side of 1 s).
    edf : array_like, shape (n_taus,), optional

    Returns
    -------
    float
        N, (deg/s)/sqrt(Hz).
    """
    parsed = _window(taus_s, tau_range_s, 1, adev=adev_dps, edf=edf)
    x, y = parsed[0], parsed[1]
    w = parsed[2] if edf is not None else np.ones_like(x)
    # SI inside: N in (rad/s)/sqrt(Hz), back to deg at the boundary
    ln_n_rad = np.sum(_density_coeffs(w) * (y + np.log(DEG) + 0.5 * x))
    return float(np.exp(ln_n_rad) * RAD)


def readback_sigma_bound(taus_s, edf, tau_range_s=DEFAULT_TAU_RANGE_S,
                         weighted: bool = True) -> float:
    """Upper bound on the relative standard deviation of ``noise_density_from_adev``.

    The read-back is a linear combination sum a_i ln adev_i of correlated estimates; by
    Minkowski's inequality its std is at most sum |a_i| sd_i, with sd_i = 1/sqrt(2 edf_i) the std
    of ln adev_i. The bound needs no assumption about the correlation between averaging times.

    Parameters
    ----------
    taus_s, edf : array_like, shape (n_taus,)
    tau_range_s : (float, float)
    weighted : bool
        True if the read-back was weighted by edf (pass edf to it), False if equally.

    Returns
    -------
    float
        Bound on std(ln N) ~ std(N) / N.
    """
    x, e = _window(taus_s, tau_range_s, 1, edf=edf)
    w = e if weighted else np.ones_like(x)
    return float(np.sum(np.abs(_density_coeffs(w)) / np.sqrt(2.0 * e)))


def adev_slope(taus_s, adev_dps, tau_range_s=DEFAULT_TAU_RANGE_S, edf=None) -> float:
    """The log-log slope d ln adev / d ln tau over ``tau_range_s`` (free straight-line fit).

    Weighted least squares with weights ``edf`` when given, else equal. White rate noise gives
    -1/2, bias instability 0, rate random walk +1/2 (IEEE 952 Annex C).

    Parameters
    ----------
    taus_s, adev_dps : array_like, shape (n_taus,)
    tau_range_s : (float, float)
    edf : array_like, shape (n_taus,), optional

    Returns
    -------
    float
    """
    parsed = _window(taus_s, tau_range_s, 2, adev=adev_dps, edf=edf)
    x, y = parsed[0], parsed[1]
    w = parsed[2] if edf is not None else np.ones_like(x)
    return float(np.sum(_slope_coeffs(x, w) * y))


def slope_sigma_bound(taus_s, edf, tau_range_s=DEFAULT_TAU_RANGE_S,
                      weighted: bool = True) -> float:
    """Upper bound on the std of ``adev_slope``: sum |c_i| / sqrt(2 edf_i) (Minkowski).

    Parameters
    ----------
    taus_s, edf : array_like, shape (n_taus,)
    tau_range_s : (float, float)
    weighted : bool
        As the slope was fitted (with edf weights or equally).
    """
    x, e = _window(taus_s, tau_range_s, 2, edf=edf)
    w = e if weighted else np.ones_like(x)
    return float(np.sum(np.abs(_slope_coeffs(x, w)) / np.sqrt(2.0 * e)))


def readback_tolerance(curve: AdevCurve, tau_s: float = 1.0,
                       ci: float = THREE_SIGMA_CI) -> float:
    """Relative tolerance for the read-back N: the ADEV's confidence interval at ``tau_s``.

    The larger relative side of allantools.confidence_interval(1, edf(tau_s), ci), the
    chi-square interval of the true ADEV given the estimate, with Greenhall's edf for the
    record's length. At the default ci (3 sigma, 99.73 %) this is about 3 / sqrt(2 edf). The
    edf-weighted read-back over a window at and around tau_s has a std no larger than the ADEV at
    tau_s (``readback_sigma_bound`` bounds it), so the tolerance is conservative.

    Returns
    -------
    float
        max(1 - low, high - 1) of the relative interval.
    """
    if not isinstance(curve, AdevCurve):
        raise ValueError(f"curve: must be an AdevCurve, got {type(curve).__name__}")
    ci = _check_ci(ci)
    e = curve.edf[curve.index(tau_s)]
    lo, hi = allantools.confidence_interval(1.0, e, ci=ci)
    return float(max(1.0 - lo, hi - 1.0))


# --------------------------------------------------------------------------- the conventions

def convention_factor(gyro: "str | GyroSpec | Mapping", fs_hz: float,
                      conventions: Conventions = Conventions(),
                      sources: ErrorSources = DEFAULT_SOURCES) -> float:
    """Read-back density / Table 1 density under a noise convention (and the scale factor).

    ADEV(1 s) of discrete white noise of per-sample std sigma at rate fs is sigma / sqrt(fs), so
    the read-back is N x sigma / (N sqrt(fs)) x (1 + dK/K if the scale-factor error is on):
    1 for "sqrt_fs", 1/sqrt(2) for "sqrt_half_fs", sqrt(BW/fs) for "sqrt_bandwidth",
    1/sqrt(fs) (fs in Hz) for "density_as_sigma"; 0 when the noise is off. A band limit
    (``conventions.bandlimit``) changes the ADEV only at tau of the order of 1/(2 pi BW), not at
    1 s, and is ignored here.
    """
    spec = resolve_gyro(gyro)
    _check_positive("fs_hz", fs_hz)
    if not sources.noise or spec.noise_density_dps_per_rtHz == 0:
        return 0.0
    f = noise_sigma_rps(spec, fs_hz, conventions) / (
        spec.noise_density_dps_per_rtHz * DEG * math.sqrt(fs_hz))
    if sources.scale_factor:
        f *= 1.0 + scale_factor_error(spec, conventions)
    return float(f)


def expected_noise_density_dps_per_rtHz(gyro: "str | GyroSpec | Mapping", fs_hz: float,
                                        conventions: Conventions = Conventions(),
                                        sources: ErrorSources = DEFAULT_SOURCES) -> float:
    """What the read-back should give: Table 1's N times ``convention_factor``."""
    spec = resolve_gyro(gyro)
    return spec.noise_density_dps_per_rtHz * convention_factor(spec, fs_hz, conventions, sources)


# --------------------------------------------------------------------------- the bias

def bias_floor_reference_dps(gyro: "str | GyroSpec | Mapping",
                             conventions: Conventions = Conventions()) -> float:
    """Height of a bias-instability floor equal to the datasheet bias, deg/s (a reference).

    0.664 x |B| (IEEE 952 Annex C), with B the Table 1 bias in deg/s under the span convention.
    Eq. 1 has no bias instability: its constant B is a turn-on bias, which the ADEV cannot see.
    """
    spec = resolve_gyro(gyro)
    return float(BIAS_INSTABILITY_FACTOR * abs(bias_rps(spec, conventions)) * RAD)


def floor_crossing_tau_s(noise_density_dps_per_rtHz: float, floor_dps: float) -> float:
    """The tau at which N / sqrt(tau) equals ``floor_dps``: (N / floor)^2, s."""
    _check_positive("noise_density_dps_per_rtHz", noise_density_dps_per_rtHz)
    _check_positive("floor_dps", floor_dps)
    return float((noise_density_dps_per_rtHz / floor_dps) ** 2)


@dataclass(frozen=True)
class BiasInvisibility:
    """The computed statement that a constant bias does not show in the ADEV.

    Attributes
    ----------
    bias_dps : float
        The bias in the record, deg/s.
    max_rel_diff_mean_removed : float
        max |ADEV(output - its mean) / ADEV(noise alone) - 1| over the taus.
    max_rel_diff_angle_kept : float
        The same for the ADEV of the integrated angle with the bias kept (allantools' phase
        route, which removes nothing): the constant cancels in the second difference itself.
    bias_only_adev_max_dps : float
        max ADEV of a bias-only record (angle route), deg/s: round-off of a ramp.
    """

    bias_dps: float
    max_rel_diff_mean_removed: float
    max_rel_diff_angle_kept: float
    bias_only_adev_max_dps: float


def _oadev_angle_dps(rate_dps: np.ndarray, fs_hz: float, taus_s: np.ndarray) -> np.ndarray:
    # the angle a rate-integrating gyro would give, offset included, fed as phase
    angle_rad = np.concatenate([[0.0], np.cumsum(rate_dps * DEG)]) / fs_hz
    t, dev, _, _ = allantools.oadev(angle_rad, rate=fs_hz, data_type="phase", taus=taus_s)
    if t.shape != np.shape(taus_s):
        raise RuntimeError("allantools.oadev returned other averaging times than asked for")
    return dev * RAD


def bias_invisibility(gyro: "str | GyroSpec | Mapping", duration_s: float, fs_hz: float,
                      taus_s=None, conventions: Conventions = Conventions(),
                      seed: int = 0, axis: int = 0) -> BiasInvisibility:
    """Show, by computation, that Eq. 1's constant bias is absent from the ADEV.

    Three records with the same seed, hence the same noise: bias + noise, noise alone, bias
    alone. Compared: the ADEV of the mean-removed bias + noise output, and the ADEV of its
    integrated angle with the bias kept, each against the ADEV of the noise alone.

    Returns
    -------
    BiasInvisibility
    """
    spec = resolve_gyro(gyro)
    with_bias = stationary_output(spec, duration_s, fs_hz, conventions, seed,
                                  ErrorSources.only("bias", "noise"), axis)
    noise_only = stationary_output(spec, duration_s, fs_hz, conventions, seed,
                                   ErrorSources.only("noise"), axis)
    bias_only = stationary_output(spec, duration_s, fs_hz, conventions, seed,
                                  ErrorSources.only("bias"), axis)
    if taus_s is None:
        taus_s = log_taus(duration_s, fs_hz)
    ref = overlapping_adev(noise_only, fs_hz, taus_s).adev_dps
    removed = overlapping_adev(with_bias - with_bias.mean(), fs_hz, taus_s).adev_dps
    kept = _oadev_angle_dps(with_bias, fs_hz, np.asarray(taus_s, dtype=float))
    only = _oadev_angle_dps(bias_only, fs_hz, np.asarray(taus_s, dtype=float))
    return BiasInvisibility(bias_dps=float(bias_rps(spec, conventions) * RAD),
                            max_rel_diff_mean_removed=float(np.max(np.abs(removed / ref - 1))),
                            max_rel_diff_angle_kept=float(np.max(np.abs(kept / ref - 1))),
                            bias_only_adev_max_dps=float(np.max(only)))


# --------------------------------------------------------------------------- the whole check

@dataclass(frozen=True)
class GyroCheck:
    """The Allan-deviation check of one gyro.

    Attributes
    ----------
    name : str
    curve : AdevCurve
        ADEV of the output with the bias in it (one axis).
    curve_mean_removed : AdevCurve
        ADEV of the same output, mean removed.
    table1_dps_per_rtHz, expected_dps_per_rtHz, readback_dps_per_rtHz : float
        Table 1's N, N x convention factor, and the read-back.
    convention_factor : float
    rel_error : float
        readback / expected - 1.
    tolerance : float
        readback_tolerance at tau = 1 s, 3 sigma.
    rel_sigma_bound : float
        Bound on the read-back's relative std (readback_sigma_bound).
    adev_1s_dps, edf_1s : float
    slope, slope_sigma_bound : float
        Free log-log slope over the window and a bound on its std.
    bias_floor_reference_dps, floor_crossing_tau_s : float
        0.664 |B|, and where the read-back -1/2 line crosses it.
    bias : BiasInvisibility
    tau_range_s : tuple
    max_abs_z : float
        max over all taus of |ln(ADEV / (expected N / sqrt(tau)))| sqrt(2 edf): the worst
        deviation from the white-noise line in units of the ADEV's own std.
    slope_long, slope_long_sigma_bound : float
        The slope from the top of the fit window to the longest tau (a floor would give 0),
        and a bound on its std; nan if fewer than two taus lie there.
    """

    name: str
    curve: AdevCurve
    curve_mean_removed: AdevCurve
    table1_dps_per_rtHz: float
    expected_dps_per_rtHz: float
    readback_dps_per_rtHz: float
    convention_factor: float
    rel_error: float
    tolerance: float
    rel_sigma_bound: float
    adev_1s_dps: float
    edf_1s: float
    slope: float
    slope_sigma_bound: float
    bias_floor_reference_dps: float
    floor_crossing_tau_s: float
    bias: BiasInvisibility
    tau_range_s: tuple = field(default=DEFAULT_TAU_RANGE_S)
    max_abs_z: float = float("nan")
    slope_long: float = float("nan")
    slope_long_sigma_bound: float = float("nan")

    @property
    def within_tolerance(self) -> bool:
        return abs(self.rel_error) <= self.tolerance


def check_gyro(gyro: "str | GyroSpec | Mapping", duration_s: float, fs_hz: float,
               conventions: Conventions = Conventions(), seed: int = 0,
               sources: ErrorSources = DEFAULT_SOURCES, taus_s=None,
               tau_range_s=DEFAULT_TAU_RANGE_S, axis: int = 0) -> GyroCheck:
    """Record the gyro at rest, compute its ADEV, read N back, and check the bias.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
    duration_s, fs_hz : float
    conventions : sensors.Conventions
    seed : int
    sources : sensors.ErrorSources
        Must include the noise.
    taus_s : array_like, optional
        Default ``log_taus``; must contain 1 s.
    tau_range_s : (float, float)
        The -1/2 fit window.
    axis : {0, 1, 2}

    Returns
    -------
    GyroCheck
    """
    spec = resolve_gyro(gyro)
    if not isinstance(sources, ErrorSources) or not sources.noise:
        raise ValueError("sources: the noise source must be on to read a density back")
    if axis not in (0, 1, 2):
        raise ValueError(f"axis: must be 0, 1 or 2, got {axis!r}")
    rate = stationary_output(spec, duration_s, fs_hz, conventions, seed, sources, axis)
    if taus_s is None:
        taus_s = log_taus(duration_s, fs_hz)
    curve = overlapping_adev(rate, fs_hz, taus_s)
    removed = overlapping_adev(rate - rate.mean(), fs_hz, taus_s)
    i1 = curve.index(1.0)
    readback = noise_density_from_adev(curve.taus_s, curve.adev_dps, tau_range_s, curve.edf)
    expected = expected_noise_density_dps_per_rtHz(spec, fs_hz, conventions, sources)
    floor = bias_floor_reference_dps(spec, conventions)
    z = np.log(curve.adev_dps * np.sqrt(curve.taus_s) / expected) * np.sqrt(2.0 * curve.edf)
    long_range = (float(tau_range_s[1]), float(curve.taus_s[-1]))
    if np.sum(curve.taus_s >= long_range[0] * (1 - 1e-12)) >= 2:
        slope_long = adev_slope(curve.taus_s, curve.adev_dps, long_range, curve.edf)
        slope_long_bound = slope_sigma_bound(curve.taus_s, curve.edf, long_range)
    else:
        slope_long = slope_long_bound = float("nan")
    return GyroCheck(
        name=spec.name, curve=curve, curve_mean_removed=removed,
        table1_dps_per_rtHz=spec.noise_density_dps_per_rtHz, expected_dps_per_rtHz=expected,
        readback_dps_per_rtHz=readback,
        convention_factor=convention_factor(spec, fs_hz, conventions, sources),
        rel_error=readback / expected - 1.0, tolerance=readback_tolerance(curve, 1.0),
        rel_sigma_bound=readback_sigma_bound(curve.taus_s, curve.edf, tau_range_s),
        adev_1s_dps=float(curve.adev_dps[i1]), edf_1s=float(curve.edf[i1]),
        slope=adev_slope(curve.taus_s, curve.adev_dps, tau_range_s, curve.edf),
        slope_sigma_bound=slope_sigma_bound(curve.taus_s, curve.edf, tau_range_s),
        bias_floor_reference_dps=floor,
        floor_crossing_tau_s=(floor_crossing_tau_s(readback, floor) if floor > 0
                              else float("inf")),
        bias=bias_invisibility(spec, duration_s, fs_hz, curve.taus_s, conventions, seed, axis),
        tau_range_s=tuple(float(v) for v in tau_range_s), max_abs_z=float(np.max(np.abs(z))),
        slope_long=slope_long, slope_long_sigma_bound=slope_long_bound)


def check_rows(checks: Iterable[GyroCheck]) -> list[dict]:
    """Result rows (quantity, value, unit) of the checks, ids allan.<gyro>.<what>."""
    dens = "(deg/s)/sqrt(Hz)"
    rows = []
    for c in checks:
        p = f"allan.{c.name.lower()}"
        rows += [
            dict(quantity=f"{p}.noise_density_table1", value=c.table1_dps_per_rtHz, unit=dens),
            dict(quantity=f"{p}.convention_factor", value=c.convention_factor, unit="1"),
            dict(quantity=f"{p}.noise_density_expected", value=c.expected_dps_per_rtHz,
                 unit=dens),
            dict(quantity=f"{p}.noise_density_readback", value=c.readback_dps_per_rtHz,
                 unit=dens),
            dict(quantity=f"{p}.readback_rel_error", value=c.rel_error, unit="1"),
            dict(quantity=f"{p}.readback_tolerance", value=c.tolerance, unit="1"),
            dict(quantity=f"{p}.readback_rel_sigma_bound", value=c.rel_sigma_bound, unit="1"),
            dict(quantity=f"{p}.readback_within_tolerance", value=float(c.within_tolerance),
                 unit="1"),
            dict(quantity=f"{p}.adev_1s", value=c.adev_1s_dps, unit="deg/s"),
            dict(quantity=f"{p}.edf_1s", value=c.edf_1s, unit="1"),
            dict(quantity=f"{p}.slope", value=c.slope, unit="1"),
            dict(quantity=f"{p}.slope_sigma_bound", value=c.slope_sigma_bound, unit="1"),
            dict(quantity=f"{p}.slope_long", value=c.slope_long, unit="1"),
            dict(quantity=f"{p}.slope_long_sigma_bound", value=c.slope_long_sigma_bound,
                 unit="1"),
            dict(quantity=f"{p}.max_abs_z", value=c.max_abs_z, unit="1"),
            dict(quantity=f"{p}.bias", value=c.bias.bias_dps, unit="deg/s"),
            dict(quantity=f"{p}.bias_floor_reference", value=c.bias_floor_reference_dps,
                 unit="deg/s"),
            dict(quantity=f"{p}.bias_floor_crossing_tau", value=c.floor_crossing_tau_s,
                 unit="s"),
            dict(quantity=f"{p}.bias_mean_removed_max_rel_diff",
                 value=c.bias.max_rel_diff_mean_removed, unit="1"),
            dict(quantity=f"{p}.bias_kept_max_rel_diff", value=c.bias.max_rel_diff_angle_kept,
                 unit="1"),
            dict(quantity=f"{p}.bias_only_adev_max", value=c.bias.bias_only_adev_max_dps,
                 unit="deg/s"),
        ]
    return rows


def check_markdown(checks: Sequence[GyroCheck]) -> str:
    """The "what we see" text, every number computed from the checks."""
    checks = list(checks)
    lines = []
    for c in checks:
        verdict = "within" if c.within_tolerance else "**outside**"
        conv = ("" if abs(c.convention_factor - 1) < 1e-12 else
                f" (Table 1's N = {c.table1_dps_per_rtHz:.4g} times the convention factor "
                f"{c.convention_factor:.4g})")
        lines.append(
            f"- **{c.name}**: read-back N = **{c.readback_dps_per_rtHz:.4g}** (deg/s)/sqrt(Hz), "
            f"expected {c.expected_dps_per_rtHz:.4g}{conv}; relative error "
            f"{c.rel_error:+.2%}, {verdict} the tolerance +-{c.tolerance:.2%} (3-sigma "
            f"chi-square interval of ADEV(1 s), Greenhall edf = {c.edf_1s:.0f}; the fit's own "
            f"relative std is at most {c.rel_sigma_bound:.2%}). Slope over "
            f"{c.tau_range_s[0]:g}-{c.tau_range_s[1]:g} s: {c.slope:.4f} "
            f"(std at most {c.slope_sigma_bound:.4f}; white rate noise: -0.5); from "
            f"{c.tau_range_s[1]:g} s to {c.curve.taus_s[-1]:.3g} s: {c.slope_long:.3f} (std at "
            f"most {c.slope_long_sigma_bound:.3f}; a floor would give 0). Every ADEV point lies "
            f"within {c.max_abs_z:.1f} sigma of N / sqrt(tau).")
    lines.append("")
    lines.append("**The constant bias.** ")
    for c in checks:
        b = c.bias
        t_c, taus = c.floor_crossing_tau_s, c.curve.taus_s
        where = (f"the read-back -1/2 line crosses it at tau = {t_c:.3g} s" if np.isfinite(t_c)
                 else "there is no bias")
        if np.isfinite(t_c) and t_c < taus[0]:
            where += (f", below the shortest tau computed ({taus[0]:g} s): the whole curve lies "
                      "below this level")
        elif np.isfinite(t_c) and t_c > taus[-1]:
            where += f", beyond the longest tau computed ({taus[-1]:.3g} s)"
        lines.append(
            f"- {c.name}: B = {b.bias_dps:.4g} deg/s in the record. ADEV of the mean-removed "
            f"output vs the noise alone: max relative difference {b.max_rel_diff_mean_removed:.1e};"
            f" ADEV of the integrated angle with B kept: {b.max_rel_diff_angle_kept:.1e}; "
            f"a bias-only record has ADEV at most {b.bias_only_adev_max_dps:.1e} deg/s "
            f"(round-off). A bias-instability floor equal to B would sit at 0.664 B = "
            f"{c.bias_floor_reference_dps:.3g} deg/s; {where}.")
    lines.append("")
    invisible = all(c.bias.max_rel_diff_angle_kept < 1e-6 for c in checks)
    no_floor = all(abs(c.slope_long + 0.5) <= 3 * c.slope_long_sigma_bound
                   and abs(c.slope_long) > 3 * c.slope_long_sigma_bound for c in checks
                   if np.isfinite(c.slope_long))
    lines.append(
        ("So the constant bias of Eq. 1 is invisible to the Allan deviation (it cancels in the "
         "second difference, to round-off)" if invisible else
         "**The bias is not invisible to round-off here** (see the differences above)")
        + (", and beyond the fit window the slope stays within 3 sigma of -1/2 and more than "
           "3 sigma from 0: no floor. " if no_floor else
           ". **Beyond the fit window the slope departs from -1/2 or is not clear of 0.** ")
        + "The dotted levels are where a real gyro's curve would flatten if its bias "
        "instability equalled the datasheet bias; Eq. 1 has no bias instability, so the model "
        "cannot show one.")
    return "\n".join(lines)


def plot_adev(checks: Sequence[GyroCheck], title: str, colours: Mapping[str, str] | None = None):
    """Log-log ADEV of several gyros in the house style.

    Per gyro: the ADEV of the output (bias in it) with its one-sigma chi-square band; the ADEV of
    the mean-removed output as open circles; Table 1's line N / sqrt(tau) dashed, with N marked
    at tau = 1 s (plotting.mark_published); the 0.664 B reference level dotted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from .plotting import GYRO_COLOURS, OKABE_ITO, PUBLISHED_STYLE, mark_published

    colours = dict(GYRO_COLOURS, **(colours or {}))
    fig, ax = plt.subplots(figsize=(8.6, 5.4))
    t_all = np.concatenate([c.curve.taus_s for c in checks])
    t_line = np.array([t_all.min(), t_all.max()])
    gyro_handles = []
    for i, c in enumerate(checks):
        col = colours.get(c.name, OKABE_ITO["black"])
        cv = c.curve
        ax.fill_between(cv.taus_s, cv.ci_low_dps, cv.ci_high_dps, color=col, alpha=0.2, lw=0)
        (h,) = ax.plot(cv.taus_s, cv.adev_dps, color=col, lw=1.6)
        gyro_handles.append((h, f"{c.name}: read-back N = {c.readback_dps_per_rtHz:.4g}, "
                                f"Table 1 N = {c.table1_dps_per_rtHz:.4g} "
                                r"(deg/s)/$\sqrt{\mathrm{Hz}}$"))
        ax.plot(c.curve_mean_removed.taus_s[::2], c.curve_mean_removed.adev_dps[::2], "o",
                mfc="none", mec=col, ms=4.5, mew=0.9)
        ax.plot(t_line, c.expected_dps_per_rtHz / np.sqrt(t_line), color=col, lw=0.9, ls="--")
        mark_published(ax, 1.0, c.table1_dps_per_rtHz, None)
        if c.bias_floor_reference_dps > 0:
            ax.axhline(c.bias_floor_reference_dps, color=col, lw=1.0, ls=":")
            ax.annotate(f"0.664 B, {c.name}", (t_line[0], c.bias_floor_reference_dps),
                        textcoords="offset points", xytext=(2, 3), ha="left", fontsize=7.5,
                        color=col)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"averaging time $\tau$ [s]")
    ax.set_ylabel(r"Allan deviation $\sigma(\tau)$ [deg/s]")
    ax.axvspan(*checks[0].tau_range_s, color=OKABE_ITO["yellow"], alpha=0.12, lw=0)
    style = [
        (Line2D([], [], color="grey", lw=1.6), "overlapping ADEV of the output, bias in it"),
        (Line2D([], [], color="grey", lw=6, alpha=0.3), r"$\pm 1\sigma$ (Greenhall edf)"),
        (Line2D([], [], color="grey", marker="o", mfc="none", ls="none", ms=4.5),
         "same output, mean removed"),
        (Line2D([], [], color="grey", lw=0.9, ls="--"), r"$N/\sqrt{\tau}$, Table 1 density"),
        (Line2D([], [], **PUBLISHED_STYLE), r"Table 1 N at $\tau$ = 1 s"),
        (Line2D([], [], color="grey", lw=1.0, ls=":"),
         "0.664 B: a bias-instability floor = datasheet bias\n(reference; not in Eq. 1)"),
        (Line2D([], [], color=OKABE_ITO["yellow"], lw=6, alpha=0.3), "-1/2 fit window"),
    ]
    leg1 = ax.legend(*zip(*gyro_handles), loc="lower left", fontsize=7.5)
    ax.add_artist(leg1)
    ax.legend(*zip(*style), loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5)
    ax.set_title(title, loc="left")
    fig.tight_layout()
    return fig
