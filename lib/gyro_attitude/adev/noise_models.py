"""Noise models of an Allan curve: the IEEE 952 terms and first-order Gauss-Markov terms, fitted
together over a window, and the simplest model that describes the curve.

A model is a sum of Allan variances, each a term's shape times its coefficient squared:

    quantization Q            3 Q^2 / tau^2                           (IEEE Std 952-1997 C.1)
    angle random walk N       N^2 / tau
    bias instability B        (2 ln 2 / pi) B^2
    rate random walk K        K^2 tau / 3
    rate ramp R               R^2 tau^2 / 2
    Gauss-Markov (sigma, T)   2 sigma^2 h(tau / T) / (tau / T),
                              h(x) = 1 - (3 - 4 e^-x + e^-2x) / (2 x)
    sinusoid (Omega0, f0)     Omega0^2 (sin^2(pi f0 tau) / (pi f0 tau))^2    (IEEE 952 C.8)

The last is the Allan variance of a first-order Gauss-Markov rate (steady-state standard
deviation sigma, autocorrelation sigma^2 exp(-|dt| / T)), from its autocorrelation through
NIST SP 1065 eq. 11 (Xing & Gebre-Egziabher 2008, eq. 11): white rate noise of density
sqrt(2 sigma^2 T) for tau >> T, a rate random walk of K^2 = 2 sigma^2 / T for tau << T, and
a hump of height 0.62 sigma at tau = 1.89 T between.

The sinusoid is a rate Omega0 sin(2 pi f0 t + phi) (IEEE Std 952-1997 Annex C.8, a spectral
line of amplitude Omega0 at f0: a vibration, a pump, a fan, a ripple in the supply): its Allan
variance rises as (pi f0 tau)^2 Omega0^2 well below tau = 1 / f0, peaks with the deviation
0.725 Omega0 at tau = 0.371 / f0 (x = pi f0 tau = 1.166, where tan x = 2 x), is zero at every
multiple of 1 / f0 and falls as Omega0^2 / (pi f0 tau)^2 between them. It is not noise: it is
tried only when the noise terms cannot describe the curve (select_model's ``sinusoid``), and a
model that has it names the line.

The fit (fit_model) is weighted least squares on ln AVAR as adev.fit.fit_terms does it:
minimise sum_i (ln AVAR_hat_i - o_i - ln M_i(theta))^2 / sd_i^2 with o_i, sd_i the mean offset
and std of ln of a chi-square estimate with the point's edf, theta the logs of the coefficients
squared (and of the correlation times and frequencies), Levenberg-Marquardt
(scipy.optimize.least_squares) from the best of a grid of correlation times (for a sinusoid
from the best three of a finer grid of its frequency, each start a linear fit reweighted by its
own model). Each parameter's std is bounded as fit_terms
bounds it, by Minkowski's inequality on the linearised sensitivity to the points (an upper bound
whatever the correlation of the overlapping ADEV points), then widened by sqrt(chi2 / dof)
where that exceeds 1 (the residuals say the points scatter more than their edf allows).

Model selection (select_model): every model of CANDIDATE_MODELS is fitted; a model is
*determined* when each of its coefficients has a relative std bound at most MAX_REL_SIGMA (and
each correlation time one at most MAX_REL_SIGMA_TIME), each component carries at least MIN_SHARE
of the fitted Allan variance at some tau of the window, and no parameter is pinned at its bound; it *describes* the curve when chi2/dof is
at most MAX_CHI2_PER_DOF. Of the determined models that describe the curve, the accepted one has
the lowest Akaike information criterion, AIC = chi2 + 2 k (k parameters): a parameter enters only
if it lowers chi2 by more than 2, so the simplest model that describes the curve wins unless the
data pay for a larger one (a model with a term the data do not determine is never accepted).
When none describes it, the determined model of lowest AIC is returned, marked as not
describing the curve.

API
---
GM, SIN, COMPONENTS, PARAMETERS_PER_COMPONENT, CANDIDATE_MODELS, SINUSOID_MODELS
    The component names and the models tried (the noise models; with a sinusoid).
SINUSOID_CHOICES, check_sinusoid
    When select_model tries the sinusoid's models; the check of that choice.
MAX_REL_SIGMA, MAX_REL_SIGMA_TIME, MIN_SHARE, MAX_CHI2_PER_DOF
    The rules.
gauss_markov_avar, sinusoid_avar, component_avar
    Allan variance of a Gauss-Markov term; of a sinusoid; of any component per its parameters.
ModelFit, fit_model
    One model fitted over a window.
ModelSelection, select_model
    Every candidate fitted and the one accepted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..units import DEG, RAD
from .terms import TERMS, term_avar_shapes

__all__ = ["GM", "SIN", "COMPONENTS", "PARAMETERS_PER_COMPONENT", "CANDIDATE_MODELS",
           "SINUSOID_MODELS", "SINUSOID_CHOICES", "check_sinusoid", "MAX_REL_SIGMA",
           "MAX_REL_SIGMA_TIME", "MIN_SHARE", "MAX_CHI2_PER_DOF", "gauss_markov_avar", "sinusoid_avar", "component_avar",
           "ModelFit", "fit_model", "ModelSelection", "select_model", "model_label"]

GM = "gauss_markov"
SIN = "sinusoid"
_POWER = TERMS
COMPONENTS = _POWER + (GM, SIN)
PARAMETERS_PER_COMPONENT = {**{t: 1 for t in _POWER}, GM: 2, SIN: 2}
_SYMBOLS = {"quantization": "Q", "angle_random_walk": "N", "bias_instability": "B",
            "rate_random_walk": "K", "rate_ramp": "R", GM: "GM", SIN: "SIN"}
# the models tried, simplest first: white noise, then one, two or three terms beside it
_N, _B, _K, _R, _Q = ("angle_random_walk", "bias_instability", "rate_random_walk", "rate_ramp",
                      "quantization")
CANDIDATE_MODELS = (
    (_N,), (_N, _B), (_N, _K), (_Q, _N),
    (_N, _B, _K), (_N, GM), (_Q, _N, _B),
    (_N, _B, _K, _R), (_N, _B, GM), (_N, GM, _K), (_Q, _N, _B, _K),
    (_N, GM, _K, _R), (_N, GM, GM), (_N, _B, GM, _K),
    (_N, GM, GM, _K),
)
# a spectral line beside the noise: the noise models above that can sit under it
SINUSOID_MODELS = (
    (_N, SIN), (_N, SIN, _B), (_N, SIN, _K), (_N, SIN, _B, _K), (_N, SIN, GM),
    (_N, SIN, _K, _R), (_N, SIN, _B, _K, _R), (_N, SIN, _B, GM), (_N, SIN, GM, _K),
)
# when select_model tries SINUSOID_MODELS: "needed" (only when no noise model describes the
# curve: a line is a deterministic signal, not a noise, and is not invoked while noise alone
# describes the curve), "always" (beside the noise models, the lowest AIC wins), "never"
SINUSOID_CHOICES = ("needed", "always", "never")
# a coefficient counts as determined if the bound on its relative std is at most this (as
# characterise.MAX_REL_SIGMA: known within a factor e^0.5 at one sigma) ...
MAX_REL_SIGMA = 0.5
# ... and a correlation time if the bound on the std of its logarithm is at most this (within a
# factor e at one sigma: a hump's position is read less well than its height)
MAX_REL_SIGMA_TIME = 1.0
# as characterise.MAX_CHI2_PER_DOF (its comment gives the reason)
MAX_CHI2_PER_DOF = 4.0
# a component must carry at least this share of the fitted Allan variance at some tau of the
# window to count as determined (below, its coefficient's sensitivity to the points vanishes and
# its bound with it)
MIN_SHARE = 1e-4
# correlation times tried as starting points, per decade of the window (and a decade beyond it)
_GRID_PER_DECADE = 4
# a sinusoid's frequencies tried, per decade: finer, as its curve has zeros at multiples of
# 1 / f0 that a coarse start misses
_SIN_GRID_PER_DECADE = 24
# tau = _SIN_PEAK / f0 is where a sinusoid's Allan variance peaks (x = pi f0 tau with
# tan x = 2 x)
_SIN_PEAK = 1.1655611852072112 / math.pi
# a sinusoid's start: the linear fit reweighted this many times; and the least-squares fit run
# from this many of the best starts (its curve's zeros give the cost local minima in f0)
_SIN_REWEIGHTS = 4
_SIN_LM_STARTS = 3
_SERIES_BELOW = 1e-2


def gauss_markov_avar(taus_s, sigma, correlation_time_s) -> np.ndarray:
    """Allan variance of a first-order Gauss-Markov rate (module docstring).

    Parameters
    ----------
    taus_s : array_like, shape (n_taus,)
        Averaging times, s.
    sigma : float
        Steady-state standard deviation, any rate unit (the result is in its square).
    correlation_time_s : float
        T, s.

    Returns
    -------
    ndarray, shape (n_taus,)

    Examples
    --------
    Far beyond T it is white rate noise of density sqrt(2 sigma^2 T), far below it a rate random
    walk of K^2 = 2 sigma^2 / T:

    >>> import numpy as np
    >>> from gyro_attitude.adev.noise_models import gauss_markov_avar
    >>> a = gauss_markov_avar([1e-3, 1e4], 1.0, 1.0)
    >>> round(float(a[0] / (2.0 * 1e-3 / 3.0)), 5), round(float(a[1] / (2.0 / 1e4)), 5)
    (0.99925, 0.99985)
    """
    t = np.asarray(taus_s, dtype=float)
    x = t / float(correlation_time_s)
    small = x < _SERIES_BELOW
    xs = np.where(small, x, 1.0)
    xl = np.where(small, 1.0, x)
    # h(x) = x^2/3 - x^3/4 + 7 x^4/60 - x^5/24 below 0.01 (the closed form cancels there)
    h_series = xs ** 2 / 3.0 - xs ** 3 / 4.0 + 7.0 * xs ** 4 / 60.0 - xs ** 5 / 24.0
    h_closed = 1.0 - (-4.0 * np.expm1(-xl) + np.expm1(-2.0 * xl)) / (2.0 * xl)
    h = np.where(small, h_series, h_closed)
    return 2.0 * float(sigma) ** 2 * h / np.where(small, xs, xl)


def sinusoid_avar(taus_s, amplitude, frequency_hz) -> np.ndarray:
    """Allan variance of a sinusoidal rate amplitude sin(2 pi f0 t + phi) (IEEE 952 C.8).

    Parameters
    ----------
    taus_s : array_like, shape (n_taus,)
        Averaging times, s.
    amplitude : float
        Omega0, any rate unit (the result is in its square).
    frequency_hz : float
        f0, Hz.

    Returns
    -------
    ndarray, shape (n_taus,)
        Omega0^2 (sin^2(pi f0 tau) / (pi f0 tau))^2.

    Examples
    --------
    Zero at tau = 1 / f0, the deviation 0.725 Omega0 at its peak, tau = 0.371 / f0:

    >>> from gyro_attitude.adev.noise_models import sinusoid_avar
    >>> a = sinusoid_avar([1.0, 0.3710096], 1.0, 1.0)
    >>> round(float(a[0]), 12), round(float(a[1]) ** 0.5, 4)
    (0.0, 0.7246)
    """
    x = math.pi * float(frequency_hz) * np.asarray(taus_s, dtype=float)
    return float(amplitude) ** 2 * (np.sin(x) ** 2 / x) ** 2


def _power_shape(term: str, t: np.ndarray) -> np.ndarray:
    return term_avar_shapes(t, (term,))[term]


def component_avar(component: str, taus_s, params) -> np.ndarray:
    """Allan variance of one component: params (coefficient,), (sigma, T_s) for GM or
    (amplitude, f0_hz) for SIN.

    Examples
    --------
    The angle random walk's N^2 / tau:

    >>> component_avar("angle_random_walk", [1.0, 4.0], (0.01,))
    array([1.0e-04, 2.5e-05])
    """
    t = np.asarray(taus_s, dtype=float)
    if component not in COMPONENTS:
        raise ValueError(f"component: unknown {component!r}; allowed: {', '.join(COMPONENTS)}")
    if component == GM:
        return gauss_markov_avar(t, params[0], params[1])
    if component == SIN:
        return sinusoid_avar(t, params[0], params[1])
    return float(params[0]) ** 2 * _power_shape(component, t)


def model_label(model) -> str:
    """"N + B + K", "N + GM + K", ...

    Examples
    --------
    >>> model_label(("angle_random_walk", GM, "rate_random_walk"))
    'N + GM + K'
    """
    return " + ".join(_SYMBOLS[c] for c in model)


@dataclass(frozen=True)
class ModelFit:
    """One model fitted over a window.

    Attributes
    ----------
    model : tuple of str
        Its components, in order (GM may appear more than once).
    params : tuple of tuple
        Per component: (coefficient,) in TERM_UNITS (deg, deg/s, ...), (sigma_dps, T_s) for
        GM or (amplitude_dps, f0_hz) for SIN.
    rel_sigma : tuple of tuple
        Per component and parameter: the bound on the parameter's relative std (for T and f0,
        the std of their logarithm), widened by ``widening``.
    widening : float
        sqrt(chi2 / dof) where it exceeds 1, else 1.
    chi2, dof, chi2_per_dof, aic : float
        The sum of the squared normalised residuals, points minus parameters, their ratio (nan
        when dof < 1) and chi2 + 2 k.
    n_params : int
    window_s : (float, float)
        The shortest and the longest tau of the window.
    determined : bool
        Every coefficient's bound at most MAX_REL_SIGMA and every T's at most MAX_REL_SIGMA_TIME.
    describes : bool
        chi2/dof at most MAX_CHI2_PER_DOF (True when dof < 1, with nothing to judge by).
    residuals : ndarray, shape (n_points,)
    """

    model: tuple
    params: tuple
    rel_sigma: tuple
    widening: float
    chi2: float
    dof: int
    chi2_per_dof: float
    aic: float
    n_params: int
    window_s: tuple
    determined: bool
    describes: bool
    residuals: np.ndarray

    @property
    def label(self) -> str:
        return model_label(self.model)

    def avar(self, taus_s) -> np.ndarray:
        """The fitted Allan variance, (deg/s)^2, shape (n_taus,)."""
        t = np.asarray(taus_s, dtype=float)
        return sum(component_avar(c, t, p) for c, p in zip(self.model, self.params))

    def adev(self, taus_s) -> np.ndarray:
        """The fitted ADEV, deg/s."""
        return np.sqrt(self.avar(taus_s))

    def term(self, component: str, k: int = 0):
        """(params, rel_sigma) of the k-th component named ``component``, or None."""
        hits = [i for i, c in enumerate(self.model) if c == component]
        return (self.params[hits[k]], self.rel_sigma[hits[k]]) if len(hits) > k else None


def _offset_sd(edf):
    from scipy import special
    e = np.asarray(edf, dtype=float)
    return special.digamma(e / 2.0) - np.log(e / 2.0), np.sqrt(special.polygamma(1, e / 2.0))


def _parts(model, t, theta) -> list:
    """Each component's Allan variance (SI) for parameters theta (logs: of each coefficient
    squared, and of each GM's T or SIN's f0 after its coefficient)."""
    parts, k = [], 0
    for c in model:
        if c in (GM, SIN):
            # the coefficient squared as exp(theta), its root passed on (the GM term's rounding
            # as it always was)
            parts.append(component_avar(c, t, (math.sqrt(math.exp(theta[k])),
                                                math.exp(theta[k + 1]))))
            k += 2
        else:
            parts.append(math.exp(theta[k]) * _power_shape(c, t))
            k += 1
    return parts


def _ln_model(model, t, theta):
    """ln of the model's AVAR (SI) for parameters theta (logs)."""
    total = np.sum(_parts(model, t, theta), axis=0)
    return np.log(np.maximum(total, 1e-300))


def _start(model, t, v, w, times):
    """Non-negative linear fit of the variances for fixed correlation times and frequencies
    (``times``, one per GM or SIN in order): theta. Weighted by the data's variances v (a
    relative fit, the linearisation of the log residuals about the data); for a model with a
    sinusoid, whose curve has zeros where that linearisation fails, reweighted by the fitted
    model's variances and fitted again, _SIN_REWEIGHTS times."""
    from scipy.optimize import nnls
    cols, k = [], 0
    for c in model:
        if c in (GM, SIN):
            cols.append(component_avar(c, t, (1.0, times[k])))
            k += 1
        else:
            cols.append(_power_shape(c, t))
    shapes = np.stack(cols, axis=1)
    ref = v
    for _ in range(1 + (_SIN_REWEIGHTS if SIN in model else 0)):
        coef, _ = nnls(shapes / ref[:, None] * np.sqrt(w)[:, None], v / ref * np.sqrt(w))
        ref = np.maximum(shapes @ coef, 1e-300)
    # a coefficient nnls set to zero starts at 1e-6 of a scale: for a noise term the largest
    # coefficient its shape needs to reach the data anywhere; for a sinusoid, whose shape has
    # zeros, the smallest (where it would reach the data at its peak)
    ratio = v[:, None] / np.maximum(shapes, 1e-300)
    scale = np.where([c == SIN for c in model], np.min(ratio, axis=0), np.max(ratio, axis=0))
    coef = np.maximum(coef, 1e-6 * scale)
    theta, k = [], 0
    for j, c in enumerate(model):
        theta.append(math.log(coef[j]))
        if c in (GM, SIN):
            theta.append(math.log(times[k]))
            k += 1
    return np.array(theta)


def _starts(model, t) -> list:
    """Starting correlation times and frequencies, one tuple per start: GM's T on a grid from a
    decade below the window to a decade above (increasing, at least a factor 3 apart, for two
    GM terms), SIN's f0 where its peak (tau = _SIN_PEAK / f0) lies on a finer grid over the
    window."""
    span = math.log10(100.0 * t[-1] / t[0])
    lo, hi = math.log(t[0] / 10.0), math.log(t[-1] * 10.0)
    grid = np.exp(np.linspace(lo, hi, int(_GRID_PER_DECADE * span) + 1))
    sin_grid = _SIN_PEAK / np.exp(np.linspace(math.log(t[0]), math.log(t[-1]),
                                              int(_SIN_GRID_PER_DECADE
                                                  * math.log10(t[-1] / t[0])) + 1))
    n_gm = model.count(GM)
    if n_gm == 0:
        gm = [()]
    elif n_gm == 1:
        gm = [(g,) for g in grid]
    else:
        gm = [(g1, g2) for i, g1 in enumerate(grid) for g2 in grid[i + 1:] if g2 >= 3.0 * g1]
    if SIN not in model:
        return gm
    # the GM and SIN values in the model's order of its two-parameter components
    out = []
    for g in gm:
        for f in sin_grid:
            it = iter(g)
            out.append(tuple(f if c == SIN else next(it) for c in model if c in (GM, SIN)))
    return out


def fit_model(taus_s, adev_dps, edf, model, window_s) -> ModelFit:
    """One model fitted to an ADEV over a window (module docstring).

    Parameters
    ----------
    taus_s, adev_dps, edf : array_like, shape (n_taus,)
        Averaging times (s), the ADEV (deg/s) and its edf.
    model : sequence of str
        Components of COMPONENTS (GM may repeat).
    window_s : (float, float)
        The taus used, end points included.

    Returns
    -------
    ModelFit

    Examples
    --------
    The exact ADEV of N = 0.01 (deg/s)/sqrt(Hz) plus a Gauss-Markov term of 0.005 deg/s over
    30 s, with the edf of a long record, is fitted back:

    >>> import numpy as np
    >>> from gyro_attitude.adev.noise_models import fit_model, gauss_markov_avar
    >>> t = np.logspace(-1, 3, 41)
    >>> adev = np.sqrt(1e-4 / t + gauss_markov_avar(t, 0.005, 30.0))
    >>> edf = np.full(t.size, 1e6)
    >>> f = fit_model(t, adev, edf, ("angle_random_walk", "gauss_markov"), (0.1, 1000.0))
    >>> [round(p, 5) for p in f.params[0] + f.params[1]]
    [0.01, 0.005, 30.0]
    """
    from scipy.optimize import least_squares
    model = tuple(model)
    for c in model:
        if c not in COMPONENTS:
            raise ValueError(f"model: unknown component {c!r}; allowed: {', '.join(COMPONENTS)}")
    t_all = np.asarray(taus_s, dtype=float)
    lo, hi = (float(v) for v in window_s)
    sel = (t_all >= lo * (1 - 1e-12)) & (t_all <= hi * (1 + 1e-12))
    t = t_all[sel]
    a = np.asarray(adev_dps, dtype=float)[sel] * DEG
    off, sd = _offset_sd(np.asarray(edf, dtype=float)[sel])
    y = 2.0 * np.log(a) - off
    w = 1.0 / sd ** 2
    n_par = sum(PARAMETERS_PER_COMPONENT[c] for c in model)
    if t.size < n_par:
        raise ValueError(f"window_s: {t.size} averaging times in [{lo:g}, {hi:g}] s for "
                         f"{n_par} parameters of {model_label(model)}")

    def resid(theta):
        return (y - _ln_model(model, t, theta)) / sd

    starts = _starts(model, t)
    v = np.exp(y)
    tried = []
    for s in starts:
        th = _start(model, t, v, w, s)
        tried.append((float(np.sum(resid(th) ** 2)), th))
    # the best start (the first of equal costs); for a sinusoid the best few, each refined
    order = sorted(range(len(tried)), key=lambda i: tried[i][0])
    sol = None
    for i in order[:_SIN_LM_STARTS if SIN in model else 1]:
        bound_lo, bound_hi = _bounds(model, t, tried[i][1])
        th0 = np.clip(tried[i][1], bound_lo + 1e-9, bound_hi - 1e-9)
        got = least_squares(resid, th0, bounds=(bound_lo, bound_hi), method="trf", x_scale=1.0,
                            xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
        if sol is None or got.cost < sol[0].cost:
            sol = (got, bound_lo, bound_hi)
    sol, bound_lo, bound_hi = sol
    theta = sol.x
    r = resid(theta)
    chi2 = float(np.sum(r * r))
    dof = int(t.size - n_par)
    per = chi2 / dof if dof >= 1 else float("nan")
    widen = math.sqrt(per) if dof >= 1 and per > 1.0 else 1.0
    # Minkowski bound of each parameter's std: sum_i |S_ji| sd_i, S = (J^T W J)^-1 J^T W with J
    # the Jacobian of ln M (the residuals' Jacobian times -sd)
    jac = -_jacobian(resid, theta, bound_lo, bound_hi) * sd[:, None]
    sens = np.linalg.pinv(jac.T @ (w[:, None] * jac)) @ (jac * w[:, None]).T
    bound = (np.abs(sens) @ sd) * widen
    # a component that carries next to nothing anywhere in the window, or a parameter pinned at
    # its bound, has no sensitivity to the points: its zero bound says nothing, it is not
    # determined
    shares = _shares(model, t, theta)
    pinned = np.minimum(theta - bound_lo, bound_hi - theta) < 1e-6
    params, rels, k = [], [], 0
    determined = bool(np.all(shares >= MIN_SHARE)) and not bool(np.any(pinned))
    for c in model:
        if c in (GM, SIN):
            sig = math.sqrt(math.exp(theta[k])) * RAD
            big_t = math.exp(theta[k + 1])
            rs, rt = 0.5 * bound[k], bound[k + 1]
            params.append((sig, big_t))
            rels.append((float(rs), float(rt)))
            determined &= rs <= MAX_REL_SIGMA and rt <= MAX_REL_SIGMA_TIME
            k += 2
        else:
            params.append((math.sqrt(math.exp(theta[k])) * RAD,))
            rels.append((float(0.5 * bound[k]),))
            determined &= 0.5 * bound[k] <= MAX_REL_SIGMA
            k += 1
    describes = (dof < 1) or per <= MAX_CHI2_PER_DOF
    return ModelFit(model=model, params=tuple(params), rel_sigma=tuple(rels),
                    widening=float(widen), chi2=chi2, dof=dof, chi2_per_dof=float(per),
                    aic=chi2 + 2.0 * n_par, n_params=n_par, window_s=(float(t[0]), float(t[-1])),
                    determined=bool(determined and np.all(np.isfinite(bound))),
                    describes=bool(describes), residuals=r)


def _bounds(model, t, th0) -> tuple:
    """(lower, upper) bounds of theta about a start: each coefficient's log within 60 of the
    start's, a correlation time within a factor 1000 of the window's ends, a line's peak
    (tau = _SIN_PEAK / f0) inside the window (outside, the curve holds only a side of its
    hump, which mimics a power law or a filter's ringing)."""
    lo, hi = th0 - 60.0, th0 + 60.0
    for k, c in enumerate(_flat_kinds(model)):
        if c == "time":
            lo[k], hi[k] = math.log(t[0] / 1000.0), math.log(t[-1] * 1000.0)
        elif c == "frequency":
            lo[k], hi[k] = math.log(_SIN_PEAK / t[-1]), math.log(_SIN_PEAK / t[0])
    return lo, hi


def _jacobian(resid, theta, lo, hi) -> np.ndarray:
    """The residuals' Jacobian at theta by central differences, each step eps^(1/3) of the
    parameter's scale (kept within its bounds): truncation and rounding both near 1e-11
    relative, so the stds it gives are the same on any machine to far below the reproduction
    tolerance (least_squares' own 2-point Jacobian, step 1.5e-8, carries rounding of 1e-8 and
    more, which moved a std by 1e-7 between two libms)."""
    h = np.cbrt(np.finfo(float).eps) * np.maximum(1.0, np.abs(theta))
    cols = []
    for k in range(theta.size):
        up, dn = theta.copy(), theta.copy()
        up[k], dn[k] = min(theta[k] + h[k], hi[k]), max(theta[k] - h[k], lo[k])
        cols.append((resid(up) - resid(dn)) / (up[k] - dn[k]))
    return np.column_stack(cols)


def _shares(model, t, theta) -> np.ndarray:
    """Each component's largest share of the model's Allan variance over the taus."""
    parts = np.array(_parts(model, t, theta))
    return np.max(parts / np.sum(parts, axis=0), axis=1)


def _flat_kinds(model):
    kinds = {GM: ["coef", "time"], SIN: ["coef", "frequency"]}
    out = []
    for c in model:
        out += kinds.get(c, ["coef"])
    return out


@dataclass(frozen=True)
class ModelSelection:
    """Every candidate model fitted, and the one accepted.

    Attributes
    ----------
    fits : tuple of ModelFit
        In the order of the candidates tried.
    accepted : ModelFit
        The determined model of lowest AIC among those that describe the curve; when none
        describes it, the determined model of lowest AIC (accepted.describes is then False).
    reason : str
        Why that one, in words.
    """

    fits: tuple
    accepted: ModelFit
    reason: str


def check_sinusoid(sinusoid) -> str:
    """``sinusoid`` checked to be one of SINUSOID_CHOICES, or a ValueError naming it.

    >>> check_sinusoid("needed")
    'needed'
    """
    if sinusoid not in SINUSOID_CHOICES:
        raise ValueError(f"sinusoid: must be one of {', '.join(SINUSOID_CHOICES)}, got "
                         f"{sinusoid!r}")
    return sinusoid


def select_model(taus_s, adev_dps, edf, window_s, candidates=CANDIDATE_MODELS,
                 sinusoid: str = "needed") -> ModelSelection:
    """Fit every candidate over the window; accept the simplest that describes the curve.

    Parameters
    ----------
    taus_s, adev_dps, edf : array_like, shape (n_taus,)
    window_s : (float, float)
    candidates : sequence of model tuples
        Default CANDIDATE_MODELS.
    sinusoid : {"needed", "always", "never"}
        When SINUSOID_MODELS are fitted beside the candidates: only when no candidate
        describes the curve (default), always, or never.

    Returns
    -------
    ModelSelection

    Raises
    ------
    ValueError
        Naming sinusoid, or window_s when it holds too few taus for any model.

    Examples
    --------
    >>> import numpy as np
    >>> from gyro_attitude.adev.curve import overlapping_adev
    >>> curve = overlapping_adev(np.random.default_rng(0).normal(0.0, 0.1, 200_000), 100.0)
    >>> sel = select_model(curve.taus_s, curve.adev_dps, curve.edf, (0.1, 200.0))
    >>> sel.accepted.label, round(sel.accepted.params[0][0], 3)
    ('N', 0.01)
    """
    check_sinusoid(sinusoid)
    t = np.asarray(taus_s, dtype=float)
    n_in = int(np.sum((t >= window_s[0] * (1 - 1e-12)) & (t <= window_s[1] * (1 + 1e-12))))

    def fitted(models):
        return [fit_model(taus_s, adev_dps, edf, m, window_s) for m in models
                if n_in > sum(PARAMETERS_PER_COMPONENT[c] for c in m)]

    fits = fitted(candidates)
    good = [f for f in fits if f.determined and f.describes]
    line = ""
    if sinusoid == "always" or (sinusoid == "needed" and not good):
        fits += fitted(SINUSOID_MODELS)
        good = [f for f in fits if f.determined and f.describes]
        if sinusoid == "needed":
            line = "; no noise model describes the curve, so a sinusoid was tried beside them"
    if not fits:
        raise ValueError(f"window_s: too few averaging times in [{window_s[0]:g}, "
                         f"{window_s[1]:g}] s for any model")
    if good:
        best = min(good, key=lambda f: (f.aic, f.n_params))
        simplest = min(f.n_params for f in good)
        more = ("" if best.n_params == simplest else
                "; simpler models that describe it pay more in AIC than their fewer "
                "parameters save")
        reason = (f"{best.label}: of the models whose every term is determined and that "
                  f"describe the curve (chi2/dof <= {MAX_CHI2_PER_DOF:g}), the lowest AIC "
                  f"(chi2 + 2 k = {best.aic:.4g}, chi2/dof {best.chi2_per_dof:.3g}, "
                  f"{best.n_params} parameters){more}{line}")
        return ModelSelection(tuple(fits), best, reason)
    det = [f for f in fits if f.determined] or fits
    best = min(det, key=lambda f: f.aic)
    reason = (f"no model tried describes the curve (the best, {best.label}, has chi2/dof "
              f"{best.chi2_per_dof:.3g} > {MAX_CHI2_PER_DOF:g}){line}")
    return ModelSelection(tuple(fits), best, reason)
