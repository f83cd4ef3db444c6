"""A gyro from its own static recording: the noise terms, read two ways, with uncertainty.

One streaming pass (adev.streaming) gives, per axis, the overlapping Allan deviation (ADEV),
the mean and the means of the two halves. Greenhall's edf (adev.curve) gives each ADEV point
its chi-square confidence interval. The five noise terms of IEEE Std 952-1997 Annex C (Table
C.1; adev.terms gives each one's Allan variance, slope, unit and reading tau) are read two ways:

- **slope lines** (IEEE 952 Annex C, as allan_variance_ros and imu_utils read them): each
  term's line of fixed slope laid on the curve where the curve has that slope (its local
  log-log slope, a weighted fit over one decade around each tau, within SLOPE_TOLERANCE of the
  term's: the longest such run of taus) and read where IEEE 952 reads it; the height is the
  edf-weighted mean of ln sigma - slope ln tau over that run (fit_terms with the one term),
  its interval from the same edf bound. The bias instability is the Allan minimum as vendors
  print it (where the curve is flat and the minimum interior), with IEEE 952's B = minimum /
  0.664, its interval the ADEV's own interval there. A term whose slope the curve never has is
  not resolved. These intervals are statistical only: where other terms share the curve, the
  line reads them too (the N line over the white-noise run includes the floor's share), a bias
  the interval does not cover.
- **a fit of the sum** (as nmayorov/allan-variance does): adev.fit.fit_terms, weighted
  least squares on ln sigma^2 of sum_j c_j^2 s_j(tau) over the fit window (default: every tau),
  weights and mean offsets from the edf, with each coefficient's relative std bounded by
  Minkowski's inequality (an upper bound whatever the correlation of the points, so the stated
  intervals are conservative). Which terms: forward selection, adding one at a time the term
  that lowers the score most (the weighted sum of squares plus Akaike's 2 per coefficient),
  as long as every term in the fit stays determined (its relative std bound at most
  MAX_REL_SIGMA); a term the record does not determine is never given a value. The edf uses the
  noise type of the dominant fitted term at each tau (Q: alpha 2, N: 0, B: -1, K and R: -2,
  the lowest Greenhall's edf admits): a first round with white-noise edf, a second with those.

Whether the fit of the sum describes the curve (fit_quality): over the fit window, each point's
normalised residual r_i = (ln AVAR_hat_i - E[ln(AVAR_hat/AVAR)] - ln AVAR_fit_i) / sd_i, with the
offset and sd of a chi-square estimate of the point's edf (adev.curve.ln_avar_offset,
ln_avar_sd: the quantities the fit minimises), their chi-square sum r_i^2 per degree of freedom
(points minus fitted coefficients), and the count of taus where the fitted ADEV lies outside the
point's interval at ``ci``. The fit does not describe the curve when chi2/dof exceeds
MAX_CHI2_PER_DOF (a feature of the curve no IEEE 952 term has, such as a bump, pulls the sum off
the points); its coefficients are then reported but not taken for a datasheet
(adev.datasheet_readings takes the slope-line readings instead).

A term a reading cannot resolve is reported as not resolved, below X: X the lowest line of its
slope under the curve's upper confidence limit (min_tau ci_high / sqrt(s)), an upper bound at the
stated confidence, never a value. Where both readings resolve a term and their intervals do not
overlap, they disagree, and that is said (AxisCharacterisation.disagreements).

The mean. The turn-on bias is the record's mean; its standard error is taken as the fitted
model's ADEV at tau = the record length T (for white rate noise exactly sigma / sqrt(n); for
flicker and random-walk noise the usual convention, extrapolated by the fit two octaves beyond the
longest measured tau), beside the white-noise value sigma / sqrt(n) that ignores correlation.
The drift of the mean is the second half's mean minus the first half's, whose variance is by
definition 2 AVAR(T / 2) for every noise type (taken from the fitted model, one octave beyond
the curve).

Units: the input is rad/s (SI, as recording.Recording yields it); results in deg and deg/s at
the boundary (adev.terms.TERM_UNITS).

API
---
MAX_REL_SIGMA, PENALTY, SLOPE_TOLERANCE
    When a term counts as resolved or enters the fit.
MAX_CHI2_PER_DOF
    Above it the fit of the sum does not describe the curve.
TermReading, FitQuality, AxisCharacterisation, Characterisation
    Results.
fit_quality
    The normalised residuals of a fitted ADEV and the verdict on it.
characterise
    A recording (or an array, rad/s) in, a Characterisation out.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .._validate import check_open_unit, check_positive
from ..units import RAD
from .curve import (ONE_SIGMA_CI, AdevCurve, greenhall_edf, interval_factors, ln_avar_offset,
                    ln_avar_sd)
from .fit import fit_terms, local_slopes
from .fit_window import FitWindow, bandwidth_window, find_fit_window
from .model_reading import ModelReading, given_window, read_model, z_of
from .noise_models import check_sinusoid
from .record_pass import (ArraySource, CombinedSegments, as_source, one_pass, recording_notes,
                          segments_pass)
from .streaming import DECIMATED_POINTS, EXACT_MAX_M
from .terms import (BIAS_INSTABILITY_FACTOR, TERM_ALPHAS, TERM_SLOPES, TERMS,
                    term_avar_shapes)

__all__ = ["MAX_REL_SIGMA", "PENALTY", "SLOPE_TOLERANCE", "MAX_CHI2_PER_DOF", "TermReading",
           "FitQuality", "fit_quality", "AxisCharacterisation", "Characterisation",
           "characterise"]

# the score's penalty per coefficient: Akaike's 2 (a term must lower the weighted sum of squares
# by more than that to enter the fit)
PENALTY = 2.0
# a fitted term counts only if the bound on its relative std is at most this (known within a
# factor e^0.5 = 1.6 at one sigma)
MAX_REL_SIGMA = 0.5
# a tangent point reads a term only where the curve's local slope is within this of the term's
# (half the spacing of the terms' slopes)
SLOPE_TOLERANCE = 0.25
# the fit of the sum describes the curve while the chi-square of its normalised residuals per
# degree of freedom is at most this. For the right model each residual has unit sd, so chi2/dof
# is about 1; neighbouring overlapping-ADEV points share data, so the sum of r^2 scatters from
# record to record far more than a chi-square of dof independent points would (with 10-20 % of
# the points independent it is roughly chi-square with that fewer dof). 4 is an rms residual of
# twice its sd: the model misses the points by two standard deviations on average, which no
# draw of the right model does over a window of a decade or more, while a curve with a bump no
# term has (a real MEMS unit's, about ten) lies well above it
MAX_CHI2_PER_DOF = 4.0


@dataclass(frozen=True)
class TermReading:
    """One term read one way.

    Attributes
    ----------
    term : str
        One of TERMS.
    method : str
        "slope" (IEEE 952 slope line) or "fit" (weighted least squares of the sum).
    resolved : bool
    value, low, high : float
        The coefficient and its interval at the characterisation's ci, TERM_UNITS; nan when not
        resolved.
    upper_bound : float
        When not resolved: the record shows the coefficient is below this (TERM_UNITS); nan
        when resolved.
    tau_s : float
        Slope: the tangent point, s (the Allan minimum's tau for the bias instability); fit: nan.
    rel_sigma : float
        Fit: the bound on the relative std; slope: the half-width of ln of the ADEV's interval
        at the tangent point over the ci's z. nan when not resolved.
    reason : str
        Why it is not resolved ("" when it is).
    """

    term: str
    method: str
    resolved: bool
    value: float
    low: float
    high: float
    upper_bound: float
    tau_s: float
    rel_sigma: float
    reason: str = ""


@dataclass(frozen=True)
class FitQuality:
    """How well a fitted ADEV describes the measured one over the fit window.

    Attributes
    ----------
    taus_s, residuals : ndarray, shape (n_points,)
        The window's averaging times and each point's normalised residual (module docstring).
    chi2 : float
        Sum of the squared residuals.
    dof : int
        n_points minus the number of fitted coefficients.
    chi2_per_dof : float
        chi2 / dof (nan when dof < 1 or no term is fitted).
    n_outside, n_points : int
        Taus of the window where the fitted ADEV lies outside the point's interval, and how many
        taus the window has.
    ci : float
        The level of those intervals.
    describes : bool
        Whether the fit describes the curve: chi2_per_dof at most MAX_CHI2_PER_DOF (True when
        dof < 1, with nothing to judge it by; False when no term is fitted).
    reason : str
        The verdict in words.
    """

    taus_s: np.ndarray
    residuals: np.ndarray
    chi2: float
    dof: int
    chi2_per_dof: float
    n_outside: int
    n_points: int
    ci: float
    describes: bool
    reason: str


@dataclass(frozen=True)
class AxisCharacterisation:
    """One axis of a static recording, characterised.

    Attributes
    ----------
    axis : str
        Its name in the recording.
    curve : AdevCurve
        The overlapping ADEV (deg/s) with edf and interval at ``ci``.
    stride : ndarray of int, shape (n_taus,)
        1 where the ADEV is the full overlap, d where it is that of the phase decimated by d.
    slope, fit : dict term -> TermReading
        The two readings of each of TERMS.
    allan_min_dps, allan_min_tau_s : float
        The curve's minimum and where it is (the vendor's bias instability).
    bias_ieee952_dps : float
        allan_min_dps / 0.664 (IEEE 952's B as the slope reading gives it).
    disagreements : tuple of str
        Terms both readings resolve whose intervals do not overlap.
    fit_tau_range_s : (float, float)
    fit_model_adev_dps : ndarray, shape (n_taus,)
        The fitted sum of the resolved terms (nan if none).
    fit_quality : FitQuality
        Whether that sum describes the curve over the fit window.
    mean_dps, mean_se_dps, mean_se_white_dps : float
        Turn-on bias and its standard errors (module docstring).
    drift_dps, drift_se_dps : float
        Second half's mean minus the first half's, and its standard error.
    std_dps : float
        Sample standard deviation.
    window : FitWindow
        The fit window and why (found from the data above the sensor's filter, or given); both
        readings use it.
    model : ModelReading
        The curve through its accepted model (adev.model_reading): Gauss-Markov terms beside
        IEEE 952's, model selection, a bias instability on every axis, the mean's standard error.
    grid_step_dps : float
        The output's quantisation step read from the samples (adev.output_grid), nan if none.
    quantization_grid_deg : float
        Q = grid / (fs sqrt 12) that step implies, deg (nan if no grid).
    """

    axis: str
    curve: AdevCurve
    stride: np.ndarray
    slope: dict
    fit: dict
    allan_min_dps: float
    allan_min_tau_s: float
    bias_ieee952_dps: float
    disagreements: tuple
    fit_tau_range_s: tuple
    fit_model_adev_dps: np.ndarray
    mean_dps: float
    mean_se_dps: float
    mean_se_white_dps: float
    drift_dps: float
    drift_se_dps: float
    std_dps: float
    fit_quality: FitQuality
    window: FitWindow | None = None
    model: ModelReading | None = None
    grid_step_dps: float = float("nan")
    quantization_grid_deg: float = float("nan")


@dataclass(frozen=True)
class Characterisation:
    """A static recording characterised, axis by axis.

    Attributes
    ----------
    axes : tuple of AxisCharacterisation
    source : str
        Where the record came from (file, columns, unit), for provenance.
    fs_hz : float
    n_samples : int
    ci : float
        Confidence level of every interval.
    notes : tuple of str
        What the reader of the recording reported (time base, trimmed transient, ...).
    seconds : float
        Wall time of the pass (not part of any output).
    """

    axes: tuple
    source: str
    fs_hz: float
    n_samples: int
    ci: float
    notes: tuple = ()
    seconds: float = field(default=0.0, compare=False)

    @property
    def duration_s(self) -> float:
        return self.n_samples / self.fs_hz

    def axis(self, name: str) -> AxisCharacterisation:
        for a in self.axes:
            if a.axis == name:
                return a
        raise ValueError(f"axis: {name!r} is not an axis of the record; have "
                         f"{', '.join(a.axis for a in self.axes)}")


# --------------------------------------------------------------------------- readings

def _curve(res, j: int, alphas, ci: float) -> AdevCurve:
    if isinstance(res, CombinedSegments):
        edf = res.edf_of(alphas)
    else:
        edf = np.array([greenhall_edf(int(a), int(k), int(npd))
                        for a, k, npd in zip(alphas, res.factor, res.n_phase)])
    lo_f, hi_f = np.array([interval_factors(float(e), ci) for e in edf]).T
    adev = res.adev[:, j] * RAD
    return AdevCurve(taus_s=res.taus_s, adev_dps=adev, edf=edf, ci_low_dps=adev * lo_f,
                     ci_high_dps=adev * hi_f, ci=ci, alpha=np.asarray(alphas, dtype=int),
                     n_samples=res.n_samples, fs_hz=res.fs_hz)


def _upper_bound(curve: AdevCurve, shape: np.ndarray, sel: np.ndarray) -> float:
    return float(np.min(curve.ci_high_dps[sel] / np.sqrt(shape[sel])))


def _runs(mask: np.ndarray) -> list:
    """(start, stop) of each run of True, longest first (earliest first among equals)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    runs = list(zip(edges[::2], edges[1::2]))
    return sorted(runs, key=lambda r: (-(r[1] - r[0]), r[0]))


def _slope_readings(curve: AdevCurve, shapes: dict, z: float, window=None) -> tuple:
    """IEEE 952's slope lines: each term's line fitted where the curve has its slope, within the
    fit window (default the whole curve; the Allan minimum is the whole curve's)."""
    out = {}
    nan = float("nan")
    t = curve.taus_s
    everywhere = np.ones(t.size, bool)
    inside = everywhere if window is None else (
        (t >= window[0] * (1 - 1e-12)) & (t <= window[1] * (1 + 1e-12)))
    local = local_slopes(curve)
    i_min = int(np.argmin(curve.adev_dps))
    for term in TERMS:
        s = shapes[term]
        if term == "bias_instability":
            # the minimum as vendors print it, B = minimum / 0.664, its interval the ADEV's
            ok = (0 < i_min < t.size - 1
                  and abs(local[i_min] - TERM_SLOPES[term]) <= SLOPE_TOLERANCE)
            if ok:
                f = 1.0 / math.sqrt(float(s[i_min]))
                lo, hi = curve.ci_low_dps[i_min] * f, curve.ci_high_dps[i_min] * f
                out[term] = TermReading(term, "slope", True, float(curve.adev_dps[i_min] * f),
                                        float(lo), float(hi), nan, float(t[i_min]),
                                        float(math.log(hi / lo) / (2 * z)))
                continue
            why = (f"the curve has no interior minimum where it is flat (its slope at the "
                   f"minimum, {t[i_min]:.3g} s, is {local[i_min]:+.2f})")
        else:
            runs = _runs(inside & (np.abs(local - TERM_SLOPES[term]) <= SLOPE_TOLERANCE))
            if runs:
                i0, i1 = runs[0]
                fit = fit_terms(t, curve.adev_dps, curve.edf, {term: s},
                                (float(t[i0]), float(t[i1 - 1]) * (1 + 1e-9)))
                c, b = fit.coefficients[term], fit.rel_sigma_bound[term]
                out[term] = TermReading(term, "slope", True, float(c),
                                        float(c * math.exp(-z * b)),
                                        float(c * math.exp(z * b)), nan,
                                        float(math.sqrt(t[i0] * t[i1 - 1])), float(b))
                continue
            why = (f"the curve's slope is nowhere within {SLOPE_TOLERANCE:g} of "
                   f"{TERM_SLOPES[term]:+g}" + ("" if window is None else " in the fit window"))
        out[term] = TermReading(term, "slope", False, nan, nan, nan,
                                _upper_bound(curve, s, everywhere), nan, nan, why)
    return out, float(curve.adev_dps[i_min]), float(t[i_min])


def _score(curve: AdevCurve, shapes: dict, terms: tuple, window, sel) -> tuple:
    """(score, fit, why-not-resolved per term) of one subset of terms fitted together."""
    fit = fit_terms(curve.taus_s, curve.adev_dps, curve.edf, {t: shapes[t] for t in terms},
                    window)
    parts = {t: fit.coefficients[t] ** 2 * shapes[t][sel] for t in terms}
    total = sum(parts.values())
    model = np.log(total)
    r = ((2.0 * np.log(curve.adev_dps[sel]) - ln_avar_offset(curve.edf[sel]) - model)
         / ln_avar_sd(curve.edf[sel]))
    why = {}
    for t in terms:
        if fit.rel_sigma_bound[t] > MAX_REL_SIGMA:
            share = float(np.max(parts[t] / total))
            why[t] = (f"its relative std bound would be {fit.rel_sigma_bound[t]:.2g}, above "
                      f"{MAX_REL_SIGMA:g} (it would carry at most {100 * share:.0f} % of the "
                      f"fitted Allan variance at any tau of the window)")
    # the penalty per coefficient: a term must pay for itself
    return float(np.sum(r * r)) + PENALTY * len(terms), fit, why


def _fit_readings(curve_for, taus, window, z):
    """The fit of the sum: terms added one by one while each lowers the score (module
    docstring), every term of the fit determined.

    curve_for(alphas) -> AdevCurve with the edf of those noise types.
    """
    nan = float("nan")
    shapes = term_avar_shapes(taus)
    sel = (taus >= window[0] * (1 - 1e-12)) & (taus <= window[1] * (1 + 1e-12))
    if sel.sum() < 2:
        raise ValueError(f"fit_window_s: needs at least 2 averaging times in [{window[0]:g}, "
                         f"{window[1]:g}] s, found {int(sel.sum())}")
    # two rounds: white-noise edf first, then the edf of the noise type the first round's best
    # fit makes dominant at each tau
    alphas = np.zeros(taus.size, dtype=int)
    for round_ in range(2):
        curve = curve_for(alphas)
        scored = {}

        def score(subset):
            subset = tuple(t for t in TERMS if t in subset)
            if subset not in scored:
                scored[subset] = _score(curve, shapes, subset, window, sel)
            return subset, scored[subset]

        # forward selection: add the term that lowers the score most while every term of the
        # fit stays determined; stop when no term does
        best, best_score = (), math.inf
        while len(best) < min(len(TERMS), int(sel.sum())):
            trials = [score(best + (t,)) for t in TERMS if t not in best]
            trials = [(sub, sc) for sub, sc in trials if not sc[2] and sc[0] < best_score]
            if not trials:
                break
            best, (best_score, _, _) = min(trials, key=lambda x: x[1][0])
        if not best:
            break
        fit = scored[best][1]
        parts = np.stack([fit.coefficients[t] ** 2 * shapes[t] for t in best])
        new = np.array([TERM_ALPHAS[best[k]] for k in np.argmax(parts, axis=0)])
        if np.array_equal(new, alphas) or round_ == 1:
            break
        alphas = new
    out = {}
    for t in TERMS:
        if t in best:
            c, b = fit.coefficients[t], fit.rel_sigma_bound[t]
            out[t] = TermReading(t, "fit", True, float(c), float(c * math.exp(-z * b)),
                                 float(c * math.exp(z * b)), nan, nan, float(b))
            continue
        with_it, (sc, _, why) = score(best + (t,))
        reason = ("not resolved: with it in the fit, " + (why.get(t) or next(iter(why.values())))
                  if why else "with it the fit is no better by more than the cost of a "
                  "coefficient (Akaike's 2 per term)")
        out[t] = TermReading(t, "fit", False, nan, nan, nan,
                             _upper_bound(curve, shapes[t], sel), nan, nan, reason)
    model = (np.sqrt(sum(out[t].value ** 2 * shapes[t] for t in best)) if best
             else np.full(taus.size, nan))
    rng = (float(taus[sel][0]), float(taus[sel][-1]))
    return out, curve, model, rng


def fit_quality(curve: AdevCurve, model_adev_dps, fit_tau_range_s, n_terms: int,
                max_chi2_per_dof: float = MAX_CHI2_PER_DOF) -> FitQuality:
    """The normalised residuals of a fitted ADEV over a window, and whether it describes the curve.

    Parameters
    ----------
    curve : AdevCurve
        The measured ADEV with its edf and interval.
    model_adev_dps : array_like, shape (n_taus,)
        The fitted ADEV at the curve's taus (nan where no term is fitted).
    fit_tau_range_s : (float, float)
        The fit window, s (its end points included).
    n_terms : int
        Coefficients fitted (the degrees of freedom are the window's points minus these).
    max_chi2_per_dof : float
        The rule's threshold (default MAX_CHI2_PER_DOF).

    Returns
    -------
    FitQuality

    Examples
    --------
    Three points of edf 2, the model exp(d / 2) times the measured ADEV with d = (0, 1, -2) in
    ln AVAR, one fitted coefficient: the residuals are (0.5772157 - d) / 1.2825498 (the chi-square
    offset and sd of ln AVAR at 2 degrees of freedom).

    >>> import numpy as np
    >>> from gyro_attitude.adev.curve import AdevCurve
    >>> taus, adev = np.array([1.0, 2.0, 4.0]), np.array([1.0, 0.5, 0.25])
    >>> curve = AdevCurve(taus, adev, np.full(3, 2.0), adev * 0.8, adev * 1.5, 0.683,
    ...                   np.zeros(3, int), 100, 1.0)
    >>> q = fit_quality(curve, adev * np.exp(np.array([0.0, 1.0, -2.0]) / 2), (1.0, 4.0), 1)
    >>> q.residuals.round(4).tolist(), round(q.chi2_per_dof, 4), q.n_outside, q.describes
    ([0.4501, -0.3296, 2.0094], 2.1745, 2, True)
    """
    t = curve.taus_s
    lo, hi = fit_tau_range_s
    sel = (t >= lo * (1 - 1e-12)) & (t <= hi * (1 + 1e-12))
    model = np.asarray(model_adev_dps, dtype=float)[sel]
    n = int(sel.sum())
    ci = float(curve.ci)
    if n_terms < 1 or not np.all(np.isfinite(model)):
        nan = float("nan")
        return FitQuality(t[sel], np.full(n, nan), nan, 0, nan, 0, n, ci, False,
                          "no term is fitted: there is no fit of the sum to describe the curve")
    edf = curve.edf[sel]
    r = ((2.0 * np.log(curve.adev_dps[sel]) - ln_avar_offset(edf) - 2.0 * np.log(model))
         / ln_avar_sd(edf))
    chi2 = float(np.sum(r * r))
    dof = n - int(n_terms)
    outside = int(np.sum((model < curve.ci_low_dps[sel]) | (model > curve.ci_high_dps[sel])))
    where = (f"outside the {100 * ci:.1f} % interval at {outside} of {n} taus")
    if dof < 1:
        return FitQuality(t[sel], r, chi2, dof, float("nan"), outside, n, ci, True,
                          f"{n} points for {n_terms} coefficients: nothing to judge the fit by "
                          f"({where})")
    per = chi2 / dof
    ok = per <= max_chi2_per_dof
    verdict = ("the fit of the sum describes the curve" if ok
               else "the fit of the sum does not describe the curve")
    return FitQuality(t[sel], r, chi2, dof, per, outside, n, ci, bool(ok),
                      f"{verdict}: {where}, chi2/dof = {per:.3g} (chi2 {chi2:.4g} over {dof} "
                      f"degrees of freedom; the rule: at most {max_chi2_per_dof:g})")


def _model_adev_at(fit: dict, tau: float) -> float:
    shapes = term_avar_shapes(np.array([tau]))
    v = sum(r.value ** 2 * shapes[t][0] for t, r in fit.items() if r.resolved)
    return float(math.sqrt(v)) if v else float("nan")


def _disagreements(slope: dict, fit: dict) -> tuple:
    out = []
    for t in TERMS:
        a, b = slope[t], fit[t]
        if a.resolved and b.resolved and (a.high < b.low or b.high < a.low):
            out.append(t)
    return tuple(out)


# --------------------------------------------------------------------------- the entry point

def characterise(recording, fs_hz: float | None = None, *, ci: float = ONE_SIGMA_CI,
                 fit_window_s=None, bandwidth_hz: float | None = None, per_decade: int = 10,
                 chunk_size: int | None = None,
                 exact_max_m: int = EXACT_MAX_M, decimated_points: int = DECIMATED_POINTS,
                 taus_s=None, axes=None, progress: "bool | None" = None,
                 sinusoid: str = "needed") -> Characterisation:
    """Characterise a static gyro recording: ADEV with intervals, terms read two ways, the mean.

    Parameters
    ----------
    recording : recording.Recording, or array_like, shape (n_samples,) or (n_samples, n_axes)
        Anything with ``fs_hz``, ``n_samples``, ``axes`` and ``chunks(size)`` yielding rad/s
        arrays (m, n_axes) in order (and optionally ``source_text()``, ``time_report``,
        ``issues``); or an array of rates, rad/s. A Recording split at gaps (two or more
        ``segments``) is characterised whole: each segment's Allan variance at the longest
        segment's taus that fit it (a quarter of its length), combined per tau as
        sum_k e_k AVAR_k / sum_k e_k with e_k its white-noise edf (the edf of the combination
        the sum of the segments'); the mean and std over every sample, the drift that of the
        longest segment's halves.
    fs_hz : float, optional
        Sample rate, Hz: required for an array, checked against a recording's.
    ci : float
        Confidence level of every interval (default one sigma, 0.683).
    fit_window_s : (float, float), optional
        The averaging times the fit of the sum uses (default: found from the data above the
        sensor's filter, adev.fit_window.find_fit_window).
    bandwidth_hz : float, optional
        The sensor's -3 dB bandwidth, Hz: the window starts above a single-pole filter of it
        (adev.fit_window.bandwidth_window) instead of where the data leave the white-noise
        plateau. Not with fit_window_s.
    per_decade, exact_max_m, decimated_points, taus_s
        The averaging times (adev.streaming.stream_plan).
    chunk_size : int, optional
        Samples per chunk (default the recording's own, or CHUNK_SAMPLES for an array).
    axes : sequence of str, optional
        Names of an array's columns (default x, y, z).
    progress : bool, optional
        A progress line on stderr: None (default) after a few seconds of work, True always,
        False never.
    sinusoid : {"needed", "always", "never"}
        When the accepted model may hold a sinusoid (a spectral line, IEEE 952 C.8): only when
        no noise model describes the curve (default), always beside them, or never
        (adev.noise_models.select_model, adev.model_reading.read_model).

    Returns
    -------
    Characterisation

    Examples
    --------
    White rate noise of std 0.01 rad/s sampled at 100 Hz has the angle random walk
    N = 0.01 / sqrt(100) rad/s/sqrt(Hz) = 0.0573 (deg/s)/sqrt(Hz); the fit of the sum finds it
    within its one-sigma interval:

    >>> import numpy as np
    >>> from gyro_attitude.adev.characterise import characterise
    >>> rate_rps = np.random.default_rng(0).normal(0.0, 0.01, 100_000)
    >>> result = characterise(rate_rps, fs_hz=100.0, progress=False)
    >>> arw = result.axes[0].fit["angle_random_walk"]
    >>> arw.resolved, round(arw.value, 4)
    (True, 0.0573)
    >>> bool(arw.low <= np.degrees(0.01 / np.sqrt(100.0)) <= arw.high)
    True
    """
    ci = check_open_unit("ci", ci)
    check_sinusoid(sinusoid)
    if bandwidth_hz is not None:
        bandwidth_hz = check_positive("bandwidth_hz", bandwidth_hz)
        if fit_window_s is not None:
            raise ValueError("bandwidth_hz: not with fit_window_s (the window is given, or "
                             "set from the bandwidth, not both)")
    segments = tuple(getattr(recording, "segments", ()) or ())
    rec = recording if len(segments) > 1 else (
        as_source(recording, fs_hz) if axes is None or hasattr(recording, "chunks")
        else ArraySource(recording, fs_hz, axes))
    names = tuple(rec.axes)
    t0 = time.perf_counter()
    if len(segments) > 1:
        # split at gaps: every segment, combined per tau by edf (segments_pass)
        if taus_s is not None:
            raise ValueError("taus_s: not for a record split at gaps (the longest segment's "
                             "taus are used)")
        res, mean_rps, std_rps, drift_rps, grids = segments_pass(
            segments, len(names), chunk_size, per_decade, exact_max_m, decimated_points,
            progress)
    else:
        res, mean_rps, std_rps, drift_rps, grids = one_pass(rec, len(names), chunk_size,
                                                             per_decade, exact_max_m,
                                                             decimated_points, taus_s,
                                                             progress)
    taus = res.taus_s
    n = res.n_samples
    if fit_window_s is not None:
        try:
            window = tuple(float(v) for v in fit_window_s)
            if len(window) != 2 or not 0 < window[0] < window[1]:
                raise ValueError
        except (TypeError, ValueError):
            raise ValueError(f"fit_window_s: must be (tau_min_s, tau_max_s) with 0 < tau_min_s "
                             f"< tau_max_s, got {fit_window_s!r}") from None
    z = z_of(ci)
    duration = n / res.fs_hz
    out = []
    for j, name in enumerate(names):
        # the window: found from the white-noise-edf curve (adev.fit_window), given, or set
        # from the bandwidth
        white = _curve(res, j, np.zeros(taus.size, dtype=int), ci)
        fw = (given_window(taus, window) if fit_window_s is not None else
              bandwidth_window(taus, bandwidth_hz) if bandwidth_hz is not None else
              find_fit_window(taus, white.adev_dps, white.edf, local_slopes(white)))
        fit, curve, model, rng = _fit_readings(lambda a, j=j: _curve(res, j, a, ci), taus,
                                               fw.window_s, z)
        slope, amin, amin_tau = _slope_readings(curve, term_avar_shapes(taus), z, fw.window_s)
        reading = read_model(curve, None, duration, window=fw, sinusoid=sinusoid)
        # the turn-on bias's standard error from the accepted model (adev.model_reading)
        se_mean, se_drift = reading.mean_se_dps, reading.drift_se_dps
        grid = grids[j]
        step = float("nan") if grid is None else float(grid.step * RAD)
        out.append(AxisCharacterisation(
            axis=str(name), curve=curve, stride=res.stride, slope=slope, fit=fit,
            allan_min_dps=amin, allan_min_tau_s=amin_tau,
            bias_ieee952_dps=amin / BIAS_INSTABILITY_FACTOR,
            disagreements=_disagreements(slope, fit), fit_tau_range_s=rng,
            fit_model_adev_dps=model, mean_dps=float(mean_rps[j] * RAD),
            mean_se_dps=se_mean, mean_se_white_dps=float(std_rps[j] * RAD / math.sqrt(n)),
            drift_dps=float(drift_rps[j] * RAD), drift_se_dps=se_drift,
            std_dps=float(std_rps[j] * RAD),
            fit_quality=fit_quality(curve, model, rng,
                                    sum(r.resolved for r in fit.values())),
            window=fw, model=reading, grid_step_dps=step,
            quantization_grid_deg=step / (res.fs_hz * math.sqrt(12.0))))
    src = rec.source_text() if hasattr(rec, "source_text") else ""
    return Characterisation(axes=tuple(out), source=str(src), fs_hz=float(res.fs_hz),
                            n_samples=int(n), ci=ci, notes=recording_notes(rec),
                            seconds=time.perf_counter() - t0)
