"""Reading an Allan deviation: the heights of lines of known shape, and its free slope.

Gyro-agnostic: the shapes come from the caller (adev.terms for IEEE 952's terms, the gyro
model's own for model_adev_check).

    fixed-slope fit         weighted least squares on ln sigma^2 of a sum of known shapes,
                            c_j^2 s_j(tau), weights and mean offsets from the edf
                            (adev.curve.ln_avar_offset, ln_avar_sd); each coefficient's relative
                            std bounded by Minkowski's inequality, sum_i |a_i| sd_i, whatever
                            the correlation of the points
    free slope              the weighted log-log slope over a window, and a bound on its std

API
---
SLOPE_TAU_RANGE_S
    The default window of a slope or fit: one decade either side of tau = 1 s.
as_taus, tau_window
    Averaging times checked; the points of a curve inside a window, checked.
TermFit, fit_terms
    Coefficients of known shapes read from an ADEV, with the bound on each one's relative std.
adev_slope, slope_sigma_bound
    The log-log slope over a window (free fit), and a bound on its std.
local_slopes
    The log-log slope at each tau, over a decade around it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..units import DEG, RAD
from .curve import ln_avar_offset, ln_avar_sd

__all__ = ["SLOPE_TAU_RANGE_S", "as_taus", "tau_window", "TermFit", "fit_terms", "adev_slope",
           "slope_sigma_bound", "local_slopes"]


def _special():
    from scipy import special
    return special


# one decade either side of tau = 1 s: the default window of a slope or a fit
SLOPE_TAU_RANGE_S = (0.1, 10.0)


def as_taus(taus_s) -> np.ndarray:
    """Averaging times as an array, checked: non-empty, 1-D, finite and positive, s.

    Raises
    ------
    ValueError
        Naming taus_s.

    Examples
    --------
    >>> as_taus([0.1, 1.0]).tolist()
    [0.1, 1.0]
    """
    t = np.asarray(taus_s, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise ValueError("taus_s: must be a non-empty 1-D array of positive averaging times")
    return t


def tau_window(taus_s, tau_range_s, min_points: int, adev=None, edf=None):
    """The averaging times inside a window, and the curves given beside them, checked.

    Parameters
    ----------
    taus_s : array_like, shape (n_taus,)
    tau_range_s : (float, float)
        The window (tau_min_s, tau_max_s), 0 < tau_min_s < tau_max_s, ends included.
    min_points : int
        The fewest averaging times the window must hold.
    adev, edf : array_like, shape (n_taus,), optional
        Checked to have the shape of taus_s and to be finite and > 0 in the window.

    Returns
    -------
    list
        [selection (ndarray of bool, shape (n_taus,))] followed by adev and edf as arrays, those
        given.

    Raises
    ------
    ValueError
        Naming tau_range_s, adev_dps or edf.

    Examples
    --------
    >>> sel, edf = tau_window([0.1, 1.0, 10.0, 100.0], (0.5, 20.0), 2, edf=[9.0, 9.0, 9.0, 9.0])
    >>> sel.tolist(), edf.tolist()
    ([False, True, True, False], [9.0, 9.0, 9.0, 9.0])
    """
    t = as_taus(taus_s)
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
    out = [sel]
    for name, values in (("adev_dps", adev), ("edf", edf)):
        if values is None:
            continue
        v = np.asarray(values, dtype=float)
        if v.shape != t.shape:
            raise ValueError(f"{name}: must have the shape of taus_s {t.shape}, got {v.shape}")
        if not np.all(np.isfinite(v[sel])) or np.any(v[sel] <= 0):
            raise ValueError(f"{name}: must be finite and > 0 in the fit window")
        out.append(v)
    return out


@dataclass(frozen=True)
class TermFit:
    """Coefficients read back from an ADEV by the fixed-slope fit (module docstring).

    Attributes
    ----------
    coefficients : dict term -> float
        Read-back coefficients, TERM_UNITS.
    rel_sigma_bound : dict term -> float
        Bound on each coefficient's relative standard deviation (Minkowski, first order).
    tau_range_s : (float, float)
        The window actually used (its shortest and longest averaging time), s.
    n_points : int
        Averaging times in the window.
    """

    coefficients: dict
    rel_sigma_bound: dict
    tau_range_s: tuple
    n_points: int


def fit_terms(taus_s, adev_dps, edf, shapes: Mapping[str, np.ndarray],
              tau_range_s=SLOPE_TAU_RANGE_S, held: Mapping[str, tuple] | None = None) -> TermFit:
    """Read the terms' coefficients from an ADEV: fixed slopes, heights fitted.

    Minimises sum_i w_i (ln adev_i^2 - o_i - ln(sum_j c_j^2 s_j(tau_i) + h_i))^2 over the
    window, with o_i = ln_avar_offset(edf_i), w_i = 1 / ln_avar_sd(edf_i)^2 and h_i the Allan
    variance of the held terms, for c_j > 0 (Levenberg-damped Gauss-Newton in ln c_j^2,
    started from a non-negative linear fit of the variances). With one term and nothing held
    this is the closed-form weighted mean ln c^2 = sum w_i (ln adev_i^2 - o_i - ln s_i) / sum w_i.

    Parameters
    ----------
    taus_s, adev_dps, edf : array_like, shape (n_taus,)
        Averaging times (s), ADEV (deg/s) and its edf.
    shapes : mapping term -> array_like, shape (n_taus,)
        term_avar_shapes of the terms to fit (at least one).
    tau_range_s : (float, float)
        The window, s.
    held : mapping term -> (coefficient, shape), optional
        Terms in the record that the window cannot resolve, held at the given coefficient
        (TERM_UNITS) with their shape (n_taus,).

    Returns
    -------
    TermFit

    Examples
    --------
    A -1/2 line of height N = 0.01 at 1 s read back (edf so large that the estimate is the curve):

    >>> import numpy as np
    >>> from gyro_attitude.adev.curve import log_taus
    >>> taus = log_taus(1000.0, 10.0)
    >>> fit = fit_terms(taus, 0.01 / np.sqrt(taus), np.full(taus.size, 1e6),
    ...                 {"angle_random_walk": 1.0 / taus}, (0.1, 10.0))
    >>> round(fit.coefficients["angle_random_walk"], 6), fit.n_points
    (0.01, 18)
    """
    terms = list(shapes)
    held = dict(held or {})
    if not terms or not all(isinstance(t, str) for t in terms + list(held)):
        raise ValueError(f"shapes: must map one or more term names to their shapes, "
                         f"got {terms!r}")
    sel, a, e = tau_window(taus_s, tau_range_s, len(terms), adev=adev_dps, edf=edf)
    t = np.asarray(taus_s, dtype=float)[sel]
    s = np.stack([np.asarray(shapes[term], dtype=float)[sel] for term in terms], axis=-1)
    if s.shape != (t.size, len(terms)) or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("shapes: must be finite and > 0 at every averaging time of the window")
    # SI inside: ln of the Allan variance in (rad/s)^2 (shapes are per coefficient^2, so the
    # same whatever the angle unit)
    y = 2.0 * np.log(a[sel] * DEG) - ln_avar_offset(e[sel])
    sd = ln_avar_sd(e[sel])
    w = 1.0 / sd ** 2
    ln_s = np.log(s)
    h = np.zeros(t.size)
    for coef, shape in held.values():
        h = h + (float(coef) * DEG) ** 2 * np.asarray(shape, dtype=float)[sel]
    ln_h = np.log(h) if np.any(h > 0) else None
    if len(terms) == 1 and ln_h is None:
        p = np.array([np.sum(w * (y - ln_s[:, 0])) / np.sum(w)])
    else:
        p = _gauss_newton(y, w, ln_s, ln_h)
    # sensitivity of the fitted ln c_j^2 to the data ln adev_i^2: (J^T W J)^-1 J^T W
    jac = _jacobian(ln_s, p, ln_h)
    sens = np.linalg.pinv(jac.T @ (w[:, None] * jac)) @ (jac * w[:, None]).T
    # ln c = p / 2: half the bound on std(p)
    bound = 0.5 * np.abs(sens) @ sd
    coeffs = np.exp(0.5 * p) * RAD
    return TermFit(coefficients={term: float(c) for term, c in zip(terms, coeffs)},
                   rel_sigma_bound={term: float(b) for term, b in zip(terms, bound)},
                   tau_range_s=(float(t[0]), float(t[-1])), n_points=int(t.size))


def _log_model(ln_s: np.ndarray, p: np.ndarray, ln_h) -> np.ndarray:
    z = ln_s + p
    if ln_h is not None:
        z = np.concatenate([z, ln_h[:, None]], axis=1)
    return z


def _jacobian(ln_s: np.ndarray, p: np.ndarray, ln_h) -> np.ndarray:
    """d ln(sum_j e^(ln s_j + p_j) + h) / d p_j, shape (n_points, n_terms)."""
    return _special().softmax(_log_model(ln_s, p, ln_h), axis=1)[:, :ln_s.shape[1]]


def _gauss_newton(y: np.ndarray, w: np.ndarray, ln_s: np.ndarray, ln_h=None,
                  max_iter: int = 200) -> np.ndarray:
    """argmin_p sum w (y - ln(sum_j exp(ln_s_j + p_j) + h))^2, Levenberg-damped Gauss-Newton."""
    from scipy.optimize import nnls
    v = np.exp(y)
    # start: non-negative least squares of the variances (held part removed), relative weights
    rest = v - (np.exp(ln_h) if ln_h is not None else 0.0)
    c0, _ = nnls(np.exp(ln_s) / v[:, None], np.maximum(rest, 0.0) / v)
    scale = np.max(v[:, None] / np.exp(ln_s), axis=0)
    p = np.log(np.clip(c0, 1e-8 * scale, None))
    lo, hi = p - 60.0, p + 60.0   # e^60: far beyond any datasheet error, keeps exp() finite

    def cost(q):
        r = y - _special().logsumexp(_log_model(ln_s, q, ln_h), axis=1)
        c = float(np.sum(w * r * r))
        return (c if np.isfinite(c) else math.inf), r

    c, r = cost(p)
    lam = 1e-3
    for _ in range(max_iter):
        jac = _jacobian(ln_s, p, ln_h)
        hess = jac.T @ (w[:, None] * jac)
        g = jac.T @ (w * r)
        while True:
            damped = hess + lam * np.diag(np.diag(hess) + 1e-300)
            step = np.linalg.lstsq(damped, g, rcond=None)[0]
            trial = np.clip(p + step, lo, hi)
            c_new, r_new = cost(trial)
            if c_new <= c:
                break
            lam *= 10.0
            if lam > 1e12:
                return p
        step, p = trial - p, trial
        converged = c - c_new <= 1e-14 * max(c, 1e-300) and np.max(np.abs(step)) < 1e-10
        c, r = c_new, r_new
        lam = max(lam / 10.0, 1e-12)
        if converged:
            break
    return p


def _slope_coeffs(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    # weighted least-squares slope = sum_i c_i ln adev_i
    xbar = np.sum(w * x) / w.sum()
    sxx = np.sum(w * (x - xbar) ** 2)
    return w * (x - xbar) / sxx


def adev_slope(taus_s, adev_dps, tau_range_s=SLOPE_TAU_RANGE_S, edf=None,
               estimate: bool = True) -> float:
    """The log-log slope d ln adev / d ln tau over ``tau_range_s`` (free straight-line fit).

    Weighted least squares (weights 1 / ln_avar_sd(edf)^2) when edf is given, else equal
    weights; for an estimate (``estimate``) with edf, the mean offset ln_avar_offset / 2 is
    removed from ln adev first (a model curve has none). White rate noise gives -1/2, bias
    instability 0, rate random walk +1/2 (IEEE 952 Annex C).

    Parameters
    ----------
    taus_s, adev_dps : array_like, shape (n_taus,)
    tau_range_s : (float, float)
    edf : array_like, shape (n_taus,), optional
    estimate : bool
        adev_dps is an estimate (True) or a model's exact ADEV (False).

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> taus = np.array([0.1, 1.0, 10.0])
    >>> round(adev_slope(taus, 0.01 / np.sqrt(taus), (0.1, 10.0)), 12)
    -0.5
    """
    parsed = tau_window(taus_s, tau_range_s, 2, adev=adev_dps, edf=edf)
    sel, a = parsed[0], parsed[1]
    x = np.log(np.asarray(taus_s, dtype=float)[sel])
    y = np.log(a[sel])
    if edf is not None:
        e = parsed[2][sel]
        if estimate:
            y = y - 0.5 * ln_avar_offset(e)
        w = 1.0 / ln_avar_sd(e) ** 2
    else:
        w = np.ones_like(x)
    return float(np.sum(_slope_coeffs(x, w) * y))


def slope_sigma_bound(taus_s, edf, tau_range_s=SLOPE_TAU_RANGE_S, weighted: bool = True) -> float:
    """Upper bound on the std of ``adev_slope``: sum |c_i| sd_i / 2 (Minkowski).

    sd_i = ln_avar_sd(edf_i), the std of ln AVAR (ln adev has half of it).

    Parameters
    ----------
    taus_s, edf : array_like, shape (n_taus,)
    tau_range_s : (float, float)
    weighted : bool
        As the slope was fitted (with edf or equally).

    Examples
    --------
    Three points a decade apart, each of 100 degrees of freedom:

    >>> import numpy as np
    >>> round(slope_sigma_bound(np.array([0.1, 1.0, 10.0]), np.full(3, 100.0), (0.1, 10.0)), 4)
    0.0309
    """
    sel, e = tau_window(taus_s, tau_range_s, 2, edf=edf)
    x = np.log(np.asarray(taus_s, dtype=float)[sel])
    sd = ln_avar_sd(e[sel])
    w = 1.0 / sd ** 2 if weighted else np.ones_like(x)
    return float(np.sum(np.abs(_slope_coeffs(x, w)) * sd / 2.0))


def local_slopes(curve) -> np.ndarray:
    """The curve's log-log slope at each tau: weighted fit over one decade around it (at least
    three points), shape (n_taus,).

    Parameters
    ----------
    curve : adev.curve.AdevCurve, or anything with taus_s, adev_dps and edf

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> t = np.logspace(-1, 2, 16)
    >>> c = SimpleNamespace(taus_s=t, adev_dps=0.01 / np.sqrt(t), edf=np.full(16, 100.0))
    >>> local_slopes(c).round(6).tolist()[:2]
    [-0.5, -0.5]
    """
    t = curve.taus_s
    out = np.empty(t.size)
    for i in range(t.size):
        # both ends padded: a grid point a half-decade away is in whichever way the product rounds
        sel = ((t >= t[i] / math.sqrt(10.0) * (1 - 1e-12))
               & (t <= t[i] * math.sqrt(10.0) * (1 + 1e-12)))
        if sel.sum() < 3:
            sel = np.zeros(t.size, bool)
            sel[np.argsort(np.abs(np.log(t / t[i])), kind="stable")[:3]] = True
        ts = t[sel]
        out[i] = adev_slope(t, curve.adev_dps, (ts[0], ts[-1]), curve.edf)
    return out
