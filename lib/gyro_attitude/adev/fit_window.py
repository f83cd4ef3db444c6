"""The fit window of an Allan curve, found from the data: above the sensor's own filter.

No IEEE Std 952 term lies under the white-noise line: quantization, bias instability, random
walks and Gauss-Markov terms only add Allan variance. A sensor's anti-aliasing or decimation
filter removes it: below a few of its time constants sigma(tau) sqrt(tau) sits under its
white-noise plateau (a real ADIS16405 at 100 Hz: 22 % under it at 0.01 s), and there a fit of
the terms' sum is pulled off the points where their edf is largest. The window therefore starts
where sigma(tau) sqrt(tau) has come up to its plateau:

1. the plateau is read at tau*, where the curve is closest to the white-noise slope -1/2 (the
   smallest |local slope + 1/2|, the local slope the weighted fit over one decade of
   characterise's slope lines) within the longest run of taus whose local slope is within
   PLATEAU_SLOPE_TOLERANCE of -1/2 (the earliest of equal runs);
2. going down from tau*, the window keeps each tau while ln(sigma sqrt(tau)) lies within
   PLATEAU_Z standard deviations of its value at tau* (the std of the difference bounded by
   sqrt(sd_i^2 + sd*^2), sd the std of ln ADEV, half of ln_avar_sd of the point's edf). A tau
   under that is the filter's; a tau above it is kept only when sigma sqrt(tau) keeps rising
   (within the same noise) to the first tau, as a quantization makes it, and is a ripple when
   it falls back somewhere below (a filter's ringing, a periodic component). The window starts
   at the tau above the first tau that is neither. Below a ripple, the tau above the first
   that lies under the plateau is where the window would start were the ripple part of the
   curve (FitWindow.ripple_start_s): a model with a sinusoid may describe it
   (adev.model_reading).

A curve with no white-noise run (no local slope near -1/2) is fitted from its first tau, and that
is said. The window ends at the curve's last tau.

Or from the bandwidth the user gives (bandwidth_window). A single-pole low-pass of -3 dB
bandwidth B on white rate noise of density N (|H(f)|^2 = 1 / (1 + (f / B)^2)) leaves the Allan
variance (IEEE Std 952, Eq. C.2: sigma^2(tau) = 4 int_0^inf S(f) sin^4(pi f tau) / (pi f tau)^2
df) short of N^2 / tau by the fraction

    r(tau) = 4 / (pi^2 tau) int_0^inf sin^4(pi f tau) / (f^2 + B^2) df
           = (3 - 4 exp(-x) + exp(-2 x)) / (2 x),    x = 2 pi B tau,

from sin^4 = (3 - 4 cos 2u + cos 4u) / 8 and int_0^inf cos(b f) / (f^2 + B^2) df =
pi exp(-b B) / (2 B); r -> 1 as tau -> 0 and r ~ 3 / (4 pi B tau) for B tau >> 1. The window
starts at the first tau where the ADEV deficit 1 - sqrt(1 - r) is at most
BANDWIDTH_ADEV_DEFICIT (1 %: r = 0.0199, tau = 12.0 / B). The model is a continuous-time
single pole; a sensor whose filter is steeper (a FIR, a decimation) is held down less long, one
with a lower effective bandwidth than printed longer, which the data-found window sees and this
one does not.

API
---
PLATEAU_SLOPE_TOLERANCE, PLATEAU_Z, BANDWIDTH_ADEV_DEFICIT
    The rules.
FitWindow, find_fit_window
    The window with its reason in words.
filter_avar_deficit, bandwidth_window
    The single-pole filter's Allan-variance deficit, and the window it leaves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import check_positive

__all__ = ["PLATEAU_SLOPE_TOLERANCE", "PLATEAU_Z", "BANDWIDTH_ADEV_DEFICIT", "FitWindow",
           "find_fit_window", "filter_avar_deficit", "bandwidth_window"]

# the white-noise run: local slope within this of -1/2 (half the spacing of the terms' slopes,
# as characterise.SLOPE_TOLERANCE)
PLATEAU_SLOPE_TOLERANCE = 0.25
# a tau is under the plateau when ln(sigma sqrt(tau)) is this many standard deviations of the
# difference below the plateau's value (three: a white-noise record crosses it at about one tau
# in a thousand, a filter's deficit grows without bound toward the shortest tau)
PLATEAU_Z = 3.0
# the bandwidth's window starts where a single-pole filter holds the ADEV this fraction under
# its white-noise value (1 %: a tenth of the 10 % a one-sigma interval of a few hundred edf is)
BANDWIDTH_ADEV_DEFICIT = 0.01


@dataclass(frozen=True)
class FitWindow:
    """The averaging times a fit uses, and why.

    Attributes
    ----------
    window_s : (float, float)
        Its shortest and longest tau, s.
    plateau_tau_s : float
        tau* (nan when the curve has no white-noise run).
    plateau : float
        sigma(tau*) sqrt(tau*), deg/s/sqrt(Hz) (nan likewise).
    deficit : float
        At the curve's first tau: 1 - sigma sqrt(tau) / plateau (how far under it the filter
        holds the curve there; nan likewise).
    source : str
        "data" (found), "given" (fit_window_s), "bandwidth" (bandwidth_window), "no plateau"
        (the whole curve).
    reason : str
        In words.
    ripple_start_s : float
        When the window starts above a ripple: where it would start were the ripple part of
        the curve (the tau above the first under the plateau, below the ripple), for a model
        with a sinusoid to try (model_reading); nan otherwise.
    """

    window_s: tuple
    plateau_tau_s: float
    plateau: float
    deficit: float
    source: str
    reason: str
    ripple_start_s: float = float("nan")


def find_fit_window(taus_s, adev_dps, edf, local_slopes) -> FitWindow:
    """The window above the sensor's filter (module docstring).

    Parameters
    ----------
    taus_s, adev_dps, edf, local_slopes : array_like, shape (n_taus,)
        Averaging times (s), ADEV (deg/s), its edf (white-noise edf is enough) and the curve's
        local log-log slope at each tau.

    Returns
    -------
    FitWindow

    Examples
    --------
    White noise of density 0.04 (deg/s)/sqrt(Hz) whose shortest taus a filter holds 10-20 %
    low: the window starts above them.

    >>> import numpy as np
    >>> from gyro_attitude.adev.fit_window import find_fit_window
    >>> t = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0])
    >>> adev = 0.04 / np.sqrt(t) * np.array([0.8, 0.9] + [1.0] * 8)
    >>> slopes = np.array([-0.3, -0.4, -0.48] + [-0.5] * 7)
    >>> w = find_fit_window(t, adev, np.full(t.size, 1e4), slopes)
    >>> w.window_s
    (0.05, 10.0)
    """
    from scipy.special import polygamma
    t = np.asarray(taus_s, dtype=float)
    a = np.asarray(adev_dps, dtype=float)
    e = np.asarray(edf, dtype=float)
    s = np.asarray(local_slopes, dtype=float)
    if not (t.shape == a.shape == e.shape == s.shape) or t.ndim != 1 or t.size < 2:
        raise ValueError("taus_s, adev_dps, edf, local_slopes: must be 1-D arrays of one length "
                         f">= 2, got shapes {t.shape}, {a.shape}, {e.shape}, {s.shape}")
    whole = (float(t[0]), float(t[-1]))
    near = np.abs(s + 0.5) <= PLATEAU_SLOPE_TOLERANCE
    if not near.any():
        return FitWindow(whole, float("nan"), float("nan"), float("nan"), "no plateau",
                         f"the curve has no white-noise run (no local slope within "
                         f"{PLATEAU_SLOPE_TOLERANCE:g} of -1/2): fitted from its first tau, "
                         f"{t[0]:.3g} s")
    edges = np.flatnonzero(np.diff(np.concatenate([[0], near.astype(int), [0]])))
    i0, i1 = max(zip(edges[::2], edges[1::2]), key=lambda r: (r[1] - r[0], -r[0]))
    run = np.arange(i0, i1)
    star = int(run[np.argmin(np.abs(s[run] + 0.5))])
    ln_y = np.log(a) + 0.5 * np.log(t)
    sd = 0.5 * np.sqrt(polygamma(1, e / 2.0))
    dev = ln_y - ln_y[star]
    thr = PLATEAU_Z * np.sqrt(sd ** 2 + sd[star] ** 2)
    # a rise toward the shortest taus that keeps rising (within noise) to the first tau is a
    # quantization's; a rise that falls back is a ripple no term describes
    step_thr = PLATEAU_Z * np.sqrt(sd[:-1] ** 2 + sd[1:] ** 2)
    falls = np.concatenate([(ln_y[:-1] - ln_y[1:]) < -step_thr, [False]])
    # falls toward shorter taus at or below each i (one between i and i + 1 would have cut
    # the window at i + 1 already)
    falls_below = np.cumsum(falls)
    start, why = 0, ""
    for i in range(star, -1, -1):
        if dev[i] < -thr[i]:
            start, why = i + 1, "under"
            break
        if dev[i] > thr[i] and falls_below[i] > 0:
            start, why = i + 1, "ripple"
            break
    plateau = float(math.exp(ln_y[star]))
    deficit = float(1.0 - math.exp(ln_y[0]) / plateau)
    lo = float(t[start])
    ripple_start = float("nan")
    if why == "ripple":
        under = [i for i in range(start - 1, -1, -1) if dev[i] < -thr[i]]
        ripple_start = float(t[under[0] + 1 if under else 0])
    if start == 0:
        reason = (f"sigma*sqrt(tau) is on its white-noise plateau ({plateau:.4g} deg/s/sqrt(Hz) "
                  f"at {t[star]:.3g} s) down to the first tau, {t[0]:.3g} s: the whole curve")
    else:
        below = (f"below, it sits under it ({100 * deficit:.0f} % under at {t[0]:.3g} s): the "
                 f"sensor's filter" if why == "under" else
                 f"below, it rises above it and falls back ({100 * dev[start - 1]:+.0f} % at "
                 f"{t[start - 1]:.3g} s): a ripple (the sensor's filter or a periodic "
                 f"component)")
        reason = (f"from {lo:.3g} s, where sigma*sqrt(tau) is on its white-noise plateau "
                  f"({plateau:.4g} deg/s/sqrt(Hz) at {t[star]:.3g} s, within {PLATEAU_Z:g} "
                  f"standard deviations); {below}, which no noise term describes")
    return FitWindow((lo, whole[1]), float(t[star]), plateau, deficit, "data", reason,
                     ripple_start)


def filter_avar_deficit(tau_s, bandwidth_hz: float) -> np.ndarray:
    """The fraction of white noise's Allan variance a single-pole filter removes at tau.

    r(tau) = (3 - 4 exp(-x) + exp(-2 x)) / (2 x), x = 2 pi bandwidth_hz tau (module
    docstring): the filtered AVAR is (1 - r) N^2 / tau.

    Parameters
    ----------
    tau_s : array_like, shape (n,)
        Averaging times, s (> 0).
    bandwidth_hz : float
        The filter's -3 dB bandwidth, Hz (> 0).

    Returns
    -------
    ndarray, shape (n,)

    Examples
    --------
    >>> from gyro_attitude.adev.fit_window import filter_avar_deficit
    >>> [round(float(r), 4) for r in filter_avar_deficit([0.001, 0.01, 1.0], 10.0)]
    [0.9987, 0.9157, 0.0239]
    """
    b = check_positive("bandwidth_hz", bandwidth_hz)
    t = np.atleast_1d(np.asarray(tau_s, dtype=float))
    if not np.all(np.isfinite(t) & (t > 0)):
        raise ValueError(f"tau_s: must be finite averaging times > 0 s, got {tau_s!r}")
    x = 2.0 * math.pi * b * t
    # 3 - 4 e^-x + e^-2x = (1 - e^-x)(3 - e^-x), exact to the last bit near x = 0
    em = -np.expm1(-x)
    return em * (2.0 + em) / (2.0 * x)


def bandwidth_window(taus_s, bandwidth_hz: float,
                     deficit: float = BANDWIDTH_ADEV_DEFICIT) -> FitWindow:
    """The window above a single-pole filter of the given bandwidth (module docstring).

    Parameters
    ----------
    taus_s : array_like, shape (n_taus,)
        The curve's averaging times, s.
    bandwidth_hz : float
        The sensor's -3 dB bandwidth, Hz, as its datasheet prints it.
    deficit : float
        The ADEV deficit allowed at the window's start, in (0, 1).

    Returns
    -------
    FitWindow
        From the first tau at or above tau_min, where 1 - sqrt(1 - r(tau_min)) = deficit, to
        the last; source "bandwidth".

    Raises
    ------
    ValueError
        Naming bandwidth_hz or deficit out of range, or when fewer than two taus lie above
        tau_min.

    Examples
    --------
    A 10 Hz single pole holds the ADEV 1 % low at 1.2 s (12.0 / B):

    >>> import numpy as np
    >>> from gyro_attitude.adev.fit_window import bandwidth_window
    >>> w = bandwidth_window(np.logspace(-2, 3, 51), 10.0)
    >>> [round(v, 4) for v in w.window_s], w.source
    ([1.2589, 1000.0], 'bandwidth')
    """
    from scipy.optimize import brentq
    b = check_positive("bandwidth_hz", bandwidth_hz)
    if not (isinstance(deficit, (int, float)) and 0 < deficit < 1):
        raise ValueError(f"deficit: must be in (0, 1), got {deficit!r}")
    t = np.asarray(taus_s, dtype=float)
    r_max = 1.0 - (1.0 - float(deficit)) ** 2
    # r falls from 1 to 0 as x = 2 pi B tau grows; r(x) = r_max lies in x in (0, 2 / r_max]
    x = brentq(lambda v: float(filter_avar_deficit(v / (2 * math.pi * b), b)[0]) - r_max,
               1e-9, 2.0 / r_max, xtol=1e-12, rtol=1e-13)
    tau_min = x / (2.0 * math.pi * b)
    sel = t >= tau_min * (1 - 1e-12)
    if sel.sum() < 2:
        raise ValueError(f"bandwidth_hz: a single pole at {b:g} Hz holds the ADEV "
                         f"{100 * deficit:g} % low up to {tau_min:.3g} s, which leaves fewer "
                         f"than 2 of the curve's averaging times (the last {t[-1]:.4g} s)")
    w = (float(t[sel][0]), float(t[-1]))
    nan = float("nan")
    return FitWindow(w, nan, nan, nan, "bandwidth",
                     f"from {w[0]:.3g} s: above {tau_min:.3g} s, where a single-pole filter at "
                     f"the {b:g} Hz bandwidth given holds the ADEV {100 * deficit:g} % under its "
                     "white-noise value (r = (3 - 4 exp(-x) + exp(-2x)) / 2x, x = 2 pi B tau)")
