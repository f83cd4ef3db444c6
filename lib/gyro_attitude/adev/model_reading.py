"""One Allan curve read through the accepted noise model: window, model, bias instability, mean.

The reading a characterisation takes home for one axis (characterise uses it for every axis):

- the fit window (fit_window.find_fit_window: above the sensor's filter, found from the data;
  or the window the user gives);
- the accepted model (noise_models.select_model over that window) and each term with its
  interval at the level ``ci``: value exp(-+ z rel) with z = ndtri(1/2 + ci/2) and rel the
  widened Minkowski bound on its relative std. When no model describes the curve over a window
  found from the data, the window's start is stepped up, tau by tau, over STEP_UP taus from
  it (from below its ripple when it was found above one: a spectral line's hump, IEEE 952 C.8,
  is a ripple a model with a sinusoid can describe), and the first start over which the
  accepted model describes the curve is taken, said so: the found start can sit on a filter's
  ringing, and the taus under a line are the white noise's best determined. Else the first
  reading stands;
- the bias instability, on every axis: the Allan minimum of the measured curve with its
  interval, flagged as a bound when it lies at the curve's last tau (the curve is still falling:
  the floor is below the last point, its upper interval limit bounds it); and the accepted
  model's own term, IEEE 952's B when the model has one, else the model's floor (the minimum of
  its ADEV over the measured taus) / 0.664, with its interval (the floor's relative std bounded
  by the sum over parameters of |d ln floor / d ln p| times each one's bound). Whether the
  model's floor lies within the interval of the measured one is said;
- the turn-on bias's standard error from the accepted model: its ADEV at the record length T
  (the model extrapolated; for white noise exactly sigma / sqrt(n)), and the drift of the half
  means' standard error sqrt(2 AVAR(T / 2)).

API
---
STEP_UP
    How far a window's start is stepped up.
TermValue, BiasInstability, ModelReading
    Results.
z_of
    z = ndtri(1/2 + ci/2), the two-sided normal quantile of a level.
given_window
    The window a user gives, as a FitWindow.
read_model
    One curve in, a ModelReading out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .fit_window import FitWindow, find_fit_window
from .noise_models import GM, ModelFit, ModelSelection, select_model
from .terms import BIAS_INSTABILITY_FACTOR

__all__ = ["STEP_UP", "TermValue", "BiasInstability", "ModelReading", "z_of", "given_window",
           "read_model"]

# a window found from the data whose curve no model describes is tried from each of this many
# taus at and above its start (at 10 taus per decade, up to a factor 2.5 above it: beyond, the
# white noise the first taus determine is lost)
STEP_UP = 5


def z_of(ci: float) -> float:
    """The two-sided normal quantile of a confidence level: ndtri(1/2 + ci/2) (1 at 0.6827).

    >>> from gyro_attitude.adev.model_reading import z_of
    >>> round(z_of(0.6826894921370859), 9), round(z_of(0.95), 4)
    (1.0, 1.96)
    """
    from scipy.special import ndtri
    if not 0.0 < ci < 1.0:
        raise ValueError(f"ci: must be in (0, 1), got {ci!r}")
    return float(ndtri(0.5 + ci / 2.0))


@dataclass(frozen=True)
class TermValue:
    """A value with its interval at ``ci`` and the bound on its relative std (``rel``)."""

    value: float
    low: float
    high: float
    rel: float
    ci: float

    @classmethod
    def of(cls, value: float, rel: float, ci: float) -> "TermValue":
        z = z_of(ci)
        return cls(float(value), float(value * math.exp(-z * rel)),
                   float(value * math.exp(z * rel)), float(rel), float(ci))

    @property
    def sigma(self) -> float:
        """One standard deviation (value x rel), for a split-half comparison."""
        return self.value * self.rel


@dataclass(frozen=True)
class BiasInstability:
    """The bias instability of one axis, read two ways (module docstring).

    Attributes
    ----------
    allan_min_dps, allan_min_low_dps, allan_min_high_dps, allan_min_tau_s : float
        The measured curve's minimum, its interval, where it is.
    at_edge : bool
        The minimum is at the curve's last tau: a bound (the floor is below allan_min_high_dps).
    b_dps : TermValue
        IEEE 952's B of the accepted model (its B term, or its floor / 0.664).
    source : str
        "B term" or "model floor" (a model without B: its Gauss-Markov terms make the floor).
    model_floor_dps : TermValue
        The accepted model's ADEV minimum over the measured taus.
    model_floor_tau_s : float
    within : bool
        The model's floor interval overlaps the measured minimum's interval.
    reason : str
    """

    allan_min_dps: float
    allan_min_low_dps: float
    allan_min_high_dps: float
    allan_min_tau_s: float
    at_edge: bool
    b_dps: TermValue
    source: str
    model_floor_dps: TermValue
    model_floor_tau_s: float
    within: bool
    reason: str


@dataclass(frozen=True)
class ModelReading:
    """One curve read through its accepted model.

    Attributes
    ----------
    window : FitWindow
    selection : ModelSelection
    terms : dict component -> tuple of TermValue
        Each component of the accepted model: (coefficient,), (amplitude_dps, f0_hz) for a
        sinusoid, or for GM (sigma_dps, T_s); a GM that appears twice is under "gauss_markov"
        as a tuple of pairs (see gauss_markov).
    gauss_markov : tuple of (TermValue, TermValue)
        The Gauss-Markov terms (sigma_dps, correlation_time_s), shortest T first.
    bias_instability : BiasInstability
    mean_se_dps, drift_se_dps : float
        From the accepted model (module docstring).
    advice : str
        When the accepted model does not describe the curve: where it misses and what to try
        ("" when it describes it).
    """

    window: FitWindow
    selection: ModelSelection
    terms: dict
    gauss_markov: tuple
    bias_instability: BiasInstability
    mean_se_dps: float
    drift_se_dps: float
    advice: str = ""

    @property
    def accepted(self) -> ModelFit:
        return self.selection.accepted


def given_window(taus, fit_window_s) -> FitWindow:
    """The window the user gives, on the curve's taus, as a FitWindow (source \"given\").

    Examples
    --------
    >>> import numpy as np
    >>> w = given_window(np.logspace(-2, 3, 26), (0.1, 100.0))
    >>> w.window_s, w.source
    ((0.1, 100.0), 'given')
    """
    taus = np.asarray(taus, dtype=float)
    lo, hi = (float(v) for v in fit_window_s)
    sel = (taus >= lo * (1 - 1e-12)) & (taus <= hi * (1 + 1e-12))
    if sel.sum() < 2:
        raise ValueError(f"fit_window_s: needs at least 2 averaging times in [{lo:g}, {hi:g}] "
                         f"s, found {int(sel.sum())}")
    w = (float(taus[sel][0]), float(taus[sel][-1]))
    nan = float("nan")
    return FitWindow(w, nan, nan, nan, "given",
                     f"{w[0]:.3g}-{w[1]:.4g} s, as given (fit_window_s)")


def _stepped_up(curve, window: FitWindow, sinusoid: str):
    """(window, selection) from the first of the STEP_UP taus at and above the found window's
    start (below its ripple, when it starts above one) over which the accepted model describes
    the curve; None when there is none (module docstring)."""
    from dataclasses import replace
    t = np.asarray(curve.taus_s, dtype=float)
    found = window.window_s[0]
    lo = window.ripple_start_s if math.isfinite(window.ripple_start_s) else found
    i0 = int(np.searchsorted(t, lo * (1 - 1e-12)))
    for i in range(i0, min(i0 + STEP_UP, t.size - 1)):
        if abs(t[i] / found - 1.0) < 1e-9:
            continue
        sel = select_model(t, curve.adev_dps, curve.edf, (float(t[i]), window.window_s[1]),
                           sinusoid=sinusoid)
        if sel.accepted.describes:
            where = ("below the ripple the window was found above, " if t[i] < found * (1 - 1e-9)
                     else "")
            reason = (f"from {t[i]:.3g} s: {where}the first of the {STEP_UP} taus from "
                      f"{t[i0]:.3g} s over which a model describes the curve (none does from "
                      f"{found:.3g} s, where the curve was found to leave its filter: "
                      f"{window.reason})")
            return replace(window, window_s=(float(t[i]), window.window_s[1]),
                           reason=reason), sel
    return None


def _floor(fit: ModelFit, taus) -> tuple:
    """(floor, its tau, its rel std bound) of the model's ADEV over taus."""
    t = np.asarray(taus, dtype=float)
    adev = fit.adev(t)
    i = int(np.argmin(adev))
    floor = float(adev[i])
    rel = 0.0
    for k, (p, r) in enumerate(zip(fit.params, fit.rel_sigma)):
        for j in range(len(p)):
            # d ln floor / d ln p_j by a central difference, times the bound of ln p_j
            h = 1e-4
            up = list(fit.params)
            dn = list(fit.params)
            up[k] = tuple(v * math.exp(h) if jj == j else v for jj, v in enumerate(p))
            dn[k] = tuple(v * math.exp(-h) if jj == j else v for jj, v in enumerate(p))
            f_up = float(np.min(ModelFit.avar(_with(fit, up), t))) ** 0.5
            f_dn = float(np.min(ModelFit.avar(_with(fit, dn), t))) ** 0.5
            rel += abs(math.log(f_up / f_dn) / (2.0 * h)) * r[j]
    return floor, float(t[i]), rel


def _with(fit: ModelFit, params) -> ModelFit:
    from dataclasses import replace
    return replace(fit, params=tuple(params))


def read_model(curve, local_slopes, duration_s: float, fit_window_s=None,
               window: FitWindow | None = None, sinusoid: str = "needed") -> ModelReading:
    """One Allan curve read through its accepted model (module docstring).

    Parameters
    ----------
    curve : adev.curve.AdevCurve
        The ADEV (deg/s) with edf and interval at its ``ci``.
    local_slopes : array_like, shape (n_taus,)
        The curve's local log-log slope at each tau.
    duration_s : float
        The record's length (for the mean's standard error).
    fit_window_s : (float, float), optional
        A window to use instead of the one found from the data.
    window : FitWindow, optional
        The window already found (find_fit_window, or given_window), used as it is (but for
        the window through a ripple it names, module docstring).
    sinusoid : {"needed", "always", "never"}
        When a sinusoid's models are tried (noise_models.select_model); "never" also keeps a
        window found from the data where it was found.

    Returns
    -------
    ModelReading

    Examples
    --------
    White rate noise of 0.1 deg/s at 100 Hz is N = 0.1 / sqrt(100) = 0.01 deg/sqrt(s):

    >>> import numpy as np
    >>> from gyro_attitude.adev.curve import overlapping_adev
    >>> curve = overlapping_adev(np.random.default_rng(0).normal(0.0, 0.1, 200_000), 100.0)
    >>> m = read_model(curve, np.full(curve.taus_s.size, -0.5), 2000.0)
    >>> m.selection.accepted.label, round(m.terms["angle_random_walk"][0].value, 3)
    ('N', 0.01)
    """
    t = np.asarray(curve.taus_s, dtype=float)
    ci = float(curve.ci)
    if window is None:
        window = (find_fit_window(t, curve.adev_dps, curve.edf, local_slopes)
                  if fit_window_s is None else given_window(t, fit_window_s))
    sel = select_model(t, curve.adev_dps, curve.edf, window.window_s, sinusoid=sinusoid)
    if window.source == "data" and sinusoid != "never" and not sel.accepted.describes:
        got = _stepped_up(curve, window, sinusoid)
        if got is not None:
            window, sel = got
    fit = sel.accepted
    terms, gms = {}, []
    for c, p, r in zip(fit.model, fit.params, fit.rel_sigma):
        vals = tuple(TermValue.of(v, rr, ci) for v, rr in zip(p, r))
        if c == GM:
            gms.append(vals)
        else:
            terms[c] = vals
    gms = tuple(sorted(gms, key=lambda g: g[1].value))
    if gms:
        terms[GM] = gms
    # the bias instability, every axis
    i_min = int(np.argmin(curve.adev_dps))
    at_edge = i_min == t.size - 1
    floor, floor_tau, floor_rel = _floor(fit, t)
    floor_v = TermValue.of(floor, floor_rel, ci)
    if "bias_instability" in terms:
        b, source = terms["bias_instability"][0], "B term"
    else:
        b = TermValue.of(floor / BIAS_INSTABILITY_FACTOR, floor_rel, ci)
        source = "model floor"
    lo_m, hi_m = float(curve.ci_low_dps[i_min]), float(curve.ci_high_dps[i_min])
    within = floor_v.low <= hi_m and lo_m <= floor_v.high
    where = (f"at the curve's last tau, {t[i_min]:.4g} s: the curve is still falling, so the "
             f"Allan floor is a bound, below {hi_m:.4g} deg/s" if at_edge else
             f"at {t[i_min]:.4g} s")
    reason = (f"Allan minimum {curve.adev_dps[i_min]:.4g} deg/s [{lo_m:.4g}, {hi_m:.4g}] "
              f"{where}; the accepted model's floor {floor:.4g} deg/s [{floor_v.low:.4g}, "
              f"{floor_v.high:.4g}] at {floor_tau:.4g} s "
              + ("lies within it" if within else "lies OUTSIDE it")
              + f"; B = {b.value:.4g} deg/s [{b.low:.4g}, {b.high:.4g}] from the model's "
              + ("B term" if source == "B term" else
                 "floor / 0.664 (the model has no B term: its Gauss-Markov terms make the floor)"))
    bi = BiasInstability(float(curve.adev_dps[i_min]), lo_m, hi_m, float(t[i_min]),
                         bool(at_edge), b, source, floor_v, floor_tau, bool(within), reason)
    advice = ""
    if not fit.describes:
        worst = np.argsort(-np.abs(fit.residuals), kind="stable")[:3]
        tw = t[(t >= window.window_s[0] * (1 - 1e-12)) & (t <= window.window_s[1] * (1 + 1e-12))]
        advice = (f"the fit does not describe the curve: its largest residuals are at "
                  f"{', '.join(f'{tw[i]:.3g} s' for i in sorted(worst))}; try a fit window that "
                  f"leaves them out (fit_window_s: a TMIN,TMAX in seconds), or look there for "
                  f"a bump or ripple no noise term has (a filter, a vibration, temperature)")
    se_mean = float(fit.adev(np.array([duration_s]))[0])
    se_drift = float(math.sqrt(2.0) * fit.adev(np.array([duration_s / 2.0]))[0])
    return ModelReading(window, sel, terms, gms, bi, se_mean, se_drift, advice)
