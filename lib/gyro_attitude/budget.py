"""An error budget for one gyro: each error source's share of the roll error over time.

The paper's Fig. 2 "custom variant" lets a user type in their own gyro's datasheet. This module
answers the question that gyro raises: for a constant roll rate omega_i and a resultant
acceleration a_r, how large is each error source's contribution to the roll error after 1 s,
10 s, 60 s and 1 h, which one dominates, and after how long does the attitude error pass 0.1 deg
and 1 deg. Every number comes twice: from the closed forms and from the simulation of Fig. 4
(experiment.simulate), side by side. Several budgets computed alike can be compared (compare).

Closed forms used (gyro_attitude.closed_form; k = dK/K, all realised with the Conventions'
signed fractions of the datasheet maxima; the random terms in the model's discretisation at
the options' sample rate):

    bias alone           e_B(t) = -B t                                   bias_error_deg
    acceleration alone   e_S(t) = -S a_r t                               accel_error_deg
    scale factor alone   e_K(t) = -omega_i k t                           scale_factor_error_deg
    deterministic, all   D(t)   = -[(B + S a_r)(1 + k) + omega_i k] t    first_order_error_deg
    white noise          sigma_N(t) = sigma_sample sqrt(t / fs)          noise_angle_std_deg
                                    = N sqrt(t)  under noise = "sqrt_fs", whatever fs
    rate random walk     sigma_K(t) ~ K t^(3/2) / sqrt(3)     rate_random_walk_angle_std_deg
    bias instability     sigma_F(t), the Gauss-Markov sum's   bias_instability_angle_std_deg
    random, all          sigma(t) = sqrt(sigma_N^2 + sigma_K^2 + sigma_F^2)   (independent terms)

These are exact, not first-order, when only the roll gyro carries errors (disturbed_axes = (0,),
this module's default, see DEFAULT_CONVENTIONS): all rotations are then about one axis and
commute. With the paper's three disturbed axes the Euler roll error picks up cross-axis coupling
(about +9 % for the MEMS bias at 10 s, and meaningless once angles reach tens of degrees);
the simulation side shows it, the closed form does not.

How the sources are combined (the random part is zero-mean with standard deviation sigma, the
others are deterministic; n = n_sigma, default 1):

    "linear"      total = |D| + n sigma            (default; an n-sigma upper envelope of |error|)
    "rss"         total = sqrt(D^2 + (n sigma)^2)  (with n = 1 exactly the RMS error)
    "worst_case"  total = |e_B| + |e_S| + |e_K| + n sigma   (signs unknown: datasheet maxima)

The random part in the total carries the (1 + k) of the scale factor. A source's *share* is its
magnitude m_i (|e_i|, or n sigma_i for a random term) over the sum of the six magnitudes
("linear", "worst_case") or m_i^2 over the sum of squares ("rss"); shares add to 1. The cross
terms B k and S a_r k are second order and are in D but in no source's share.

Times to a threshold. The first time the total reaches it, found numerically: the envelope on a
log grid of times from 1e-9 s to MAX_TIME_S (40 points per decade), the first grid interval
that brackets the threshold, then that interval cut into 64 equal parts, again and again, to
machine precision (every part of the envelope grows with t, so the first bracket holds the
first crossing). inf: not within MAX_TIME_S.

Simulation. One noise-free run per deterministic source (and one with all three), constant roll
rate, at fs_hz up to noise_fs_max_s and at long_fs_hz up to simulate_max_s (a source whose
datasheet value is exactly zero is not simulated, its error is exactly 0). The exact quaternion
update integrates a constant rate exactly at any step, so the low rate changes the cost only
(the low rate is used only with taylor_order None). The roll error is unwrapped in time, so an
accumulated error beyond 180 deg is reported as accumulated, like the closed form. Random terms:
for each one the gyro has, n_noise_runs realisations at fs_hz up to noise_fs_max_s; and one
batch of n_noise_runs realisations of all of them together at long_fs_hz up to simulate_max_s,
used only if the closed forms at the two rates agree to RATE_RTOL at the long horizons
(noise_rate_independent: exactly for white noise under "sqrt_fs" or "sqrt_half_fs"; to about
(dt/t)^2 for the other two terms), and covering the short horizons too, where it is compared
with the closed form at its own rate, so that the agreement is measured, not assumed. A
simulated standard deviation is the sample standard deviation over the realisations; its
relative standard error is 1 / sqrt(2 (n - 1)) (5 % for 200 runs). The simulated total combines
the simulated parts the same way as the closed form.

Bias instability at every horizon. The Gauss-Markov sum that models it has a flat Allan
deviation only over Conventions.flicker_tau_range_s, beyond which it acts like white rate noise;
so the span follows the run (flicker_span_s): up to the decade at or above the time to the
largest threshold, at least one day. Its low end stays the conventions' tau_min. The angle it
integrates to is that of flicker noise with a low-frequency cutoff near 0.03 / tau_max (tested
against the Ci closed form of band-limited flicker noise), so it grows like t sqrt(ln t), as
flicker noise does, at every horizon the budget reports.

Saturation. Where the constant measured rate (omega_i + B + S a_r)(1 + k) is beyond the range
(Saturation, saturation), the output sits at +-range: the deterministic error is then that of
the clipped rate, -(clip - omega_i) t, exactly (the simulation agrees); the totals, the crossing
times and the ranking of compare use it, and the report says so in the headline. Where the
random terms reach the range (3 sigma), the budget flags that their closed form is not exact.

At rest. Every budget carries the same gyro at rest (AtRest: omega_i = 0, the same a_r, closed
form), so that bias and noise stand beside the scale-factor drift omega_i k of the roll.

Bias correction ("MEMS which previously underwent a bias correction", Section 5): the bias is
scaled by a residual fraction of the datasheet maximum. CORRECTED_BIAS_FRACTION = 0.01 is an
assumption of this module, not the paper's: a turn-on calibration removes the repeatable bias,
and what is left is the in-run and temperature drift the paper warns about; 1 % of the MEMS's
1 deg/s is 0.01 deg/s = 36 deg/h. (Averaging a stationary gyro for T seconds alone would leave
N / sqrt(T): 4.5e-4 deg/s for the MEMS after 60 s, i.e. 0.05 %; 1 % is the conservative
choice.) The summary also shows the ideal correction, bias_fraction = 0.

Datasheets. A Table 1 name ("MEMS", "FOG", "laser"), a shipped datasheet (data/gyros/) or a
JSON file, read by gyros.resolve_gyro, which stops with a ValueError naming the file and the
field.
EXAMPLE_GYRO_JSON (data/example_gyro.json) is an *invented* example of a tactical-grade gyro in
Table 1's format, not a real product: bias 1 deg/h (2.8e-5 % of a 1000 deg/s span), angle random
walk 0.05 deg/sqrt(h) (8.3e-4 (deg/s)/sqrt(Hz)), scale-factor error 100 ppm (0.01 %),
acceleration sensitivity 2 deg/h/g (5.6e-4 (deg/s)/g), range +-500 deg/s, bandwidth 200 Hz,
scale factor 10 mV/(deg/s) -- round numbers of the order found in tactical-grade datasheets.
Outputs are named after the datasheet file (output_name), several gyros at once by
parse_gyros.

API
---
SOURCES, DETERMINISTIC_SOURCES, RANDOM_SOURCES, KEYS, COMBINE_RULES
    The error sources, the keys of a budget's tables, the combination rules.
HORIZONS_S, THRESHOLDS_DEG, MAX_TIME_S, RATE_RTOL
    Default horizons and thresholds; the crossing-time search limit; the low-rate tolerance.
DEFAULT_CONVENTIONS, DEFAULT_OPTIONS, CORRECTED_BIAS_FRACTION, EXAMPLE_GYRO_JSON,
example_gyro_path
    The budget's default conventions (roll gyro only) and simulation options, the documented
    bias residual, the example datasheet.
parse_gyros, output_name, OutputPaths, output_paths, horizon_label, threshold_label
    One or several gyros from a list or a comma-separated string; their file-safe names and
    output files; the labels of horizons and thresholds in result names.
closed_form_errors, combine, shares
    Closed-form per-source errors at given times; the total under a rule; the shares.
drift_dps, arw_deg_per_rts, crossing_time_s
    The deterministic drift and white-noise coefficients, and when the total reaches a
    threshold.
noise_rate_independent
    Whether the closed-form random part is the same at two sample rates.
ONE_DAY_S, FLICKER_SPAN_MAX_S, flicker_span_s, run_options
    The bias instability's flicker span following the run, and the options with it.
SATURATION_RTOL, RANDOM_CLIP_SIGMAS, Saturation, saturation
    Whether, and how, the output clips at +-range.
TIE_RTOL, rank_longest, clearly_longer, dominant_source, check_fraction
    Rankings and dominant sources that float noise cannot flip; a checked fraction.
Budget, AtRest, error_budget
    The whole budget of one gyro: closed form, simulation, shares, crossing times, curves, and
    the same gyro at rest. error_budget runs in steps: planning (_plan: the checked arguments
    and the flicker span), the closed-form side, the deterministic runs, the random runs, the
    simulated total and the curves.
SummaryRow, summary_table
    Time to 0.1 / 1 deg for several gyros, rates and bias corrections (closed form).
Comparison, compare
    Several budgets side by side, ranked by how long each gyro stays under each threshold, in
    motion and at rest.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from . import closed_form
from ._validate import check_count, check_nonnegative, check_positive, grid_index, is_real
from .experiment import SimOptions, constant_profile, simulate, check_options
from .gyros import EXAMPLE_GYRO_JSON, example_gyro_path, resolve_gyro
from .sensors import (GYRO_NAMES, Conventions, ErrorSources, GyroSpec,
                      accel_sensitivity_rps_per_ms2, bias_rps, flicker_gm_terms,
                      noise_sigma_rps, rate_random_walk_rps_per_rts, scale_factor_error)
from .units import RAD

__all__ = [
    "SOURCES", "DETERMINISTIC_SOURCES", "RANDOM_SOURCES", "KEYS", "COMBINE_RULES",
    "HORIZONS_S", "THRESHOLDS_DEG", "MAX_TIME_S", "RATE_RTOL", "DEFAULT_CONVENTIONS",
    "DEFAULT_OPTIONS", "CORRECTED_BIAS_FRACTION", "EXAMPLE_GYRO_JSON", "example_gyro_path",
    "parse_gyros", "output_name", "OutputPaths", "output_paths", "horizon_label",
    "threshold_label", "closed_form_errors",
    "combine", "shares", "drift_dps", "arw_deg_per_rts", "crossing_time_s", "ONE_DAY_S",
    "FLICKER_SPAN_MAX_S", "flicker_span_s", "run_options", "SATURATION_RTOL",
    "RANDOM_CLIP_SIGMAS", "Saturation", "saturation", "TIE_RTOL", "rank_longest", "clearly_longer",
    "dominant_source", "AtRest", "check_fraction",
    "noise_rate_independent", "Budget", "error_budget", "SummaryRow", "summary_table",
    "Comparison", "compare",
]

DETERMINISTIC_SOURCES = ("bias", "accel", "scale_factor")
RANDOM_SOURCES = ("noise", "rate_random_walk", "bias_instability")
SOURCES = DETERMINISTIC_SOURCES + RANDOM_SOURCES
# the tables of a Budget: the six sources, the deterministic sum D, the random RSS sigma, the
# combined total
KEYS = SOURCES + ("deterministic", "random", "total")
COMBINE_RULES = {
    "linear": "|D| + n_sigma sigma: the deterministic error plus n_sigma standard deviations "
              "of the random part (an upper envelope of |error|)",
    "rss": "sqrt(D^2 + (n_sigma sigma)^2): root sum of squares (the RMS error for n_sigma = 1)",
    "worst_case": "|e_B| + |e_S| + |e_K| + n_sigma sigma: every deterministic source at its "
                  "datasheet maximum with the worst sign",
}
# read at 1 s, 10 s, 1 min, 1 h and one day (the last in closed form with the default
# simulate_max_s): navigation grades reach their thresholds in hours to days
HORIZONS_S = (1.0, 10.0, 60.0, 3600.0, 86400.0)
THRESHOLDS_DEG = (0.1, 1.0)
# crossing times are searched up to here (about 32,000 years); beyond: never
MAX_TIME_S = 1e12
# the low-rate batch measures a random part whose closed forms at the two rates agree to this
RATE_RTOL = 1e-3
# Only the roll gyro carries errors: the budget is that of one gyro, and the closed forms are
# then exact at any angle. Everything else is the package default.
DEFAULT_CONVENTIONS = Conventions(disturbed_axes=(0,))
DEFAULT_OPTIONS = SimOptions(conventions=DEFAULT_CONVENTIONS)
CORRECTED_BIAS_FRACTION = 0.01
ONE_DAY_S = 86400.0
# the output saturates when the constant measured rate exceeds the range by more than this
# (relative): at the range itself clipping changes nothing, and float noise must not flip it
SATURATION_RTOL = 1e-9
# two crossing times (or shares) within this relative difference are a tie: the order given
# (the sources' order of SOURCES) decides, never float noise
TIE_RTOL = 1e-9
# the random part clips when the constant rate plus this many standard deviations reaches the
# range (0.27 % of white Gaussian samples lie beyond 3 sigma)
RANDOM_CLIP_SIGMAS = 3.0
# the bias instability's flicker span is extended up to here at most (about 32 years)
FLICKER_SPAN_MAX_S = 1e9
# Batches of random runs are split so one simulate() call holds at most this many samples.
_MAX_BATCH_SAMPLES = 2_000_000
# ... and with the white noise alone simulated in pieces of at most this many (_random_batch)
_PIECE_SAMPLES = 1_000_000
_DETERMINISTIC_RUNS = {"bias": ErrorSources.only("bias"), "accel": ErrorSources.only("accel"),
                       "scale_factor": ErrorSources.only("scale_factor"),
                       "deterministic": ErrorSources.only("bias", "accel", "scale_factor")}
_RANDOM_ALL = ErrorSources.only(*RANDOM_SOURCES)
_GRID_PER_DECADE = 40
_REFINE_POINTS = 65




def _plain(a) -> np.ndarray:
    """As float array, with every -0.0 made +0.0 (so that a zero never prints as "-0")."""
    return np.asarray(a, dtype=float) + 0.0


# --------------------------------------------------------------------------- names

def parse_gyros(gyro) -> list:
    """One or several gyros from a name, a path, a spec, a list or a comma-separated string.

    A string that is an existing file (relative paths from the working directory), or has no
    comma, is one gyro; otherwise it is split at commas ("a.json,b.json"; blanks around the
    parts are dropped, spaces inside a path are kept).

    Returns
    -------
    list
        The gyros, in order (strings stay strings; specs and mappings are passed through).

    Raises
    ------
    ValueError
        If there is no gyro, or two gyros would share an output name (output_name).
    """
    if isinstance(gyro, (list, tuple)):
        items = list(gyro)
    elif isinstance(gyro, (str, Path)):
        text = str(gyro)
        if _is_one_gyro(text):
            items = [text]
        else:
            items = [p.strip() for p in text.split(",") if p.strip()]
    else:
        items = [gyro]
    if not items:
        raise ValueError(f"gyro: no gyro given ({gyro!r}); give a name, a .json path, or "
                         "several separated by commas")
    names = [output_name(g) for g in items]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"gyro: two gyros would write the same outputs budget-{dup[0]}.*; "
                         "rename one of the files")
    return items


def _is_one_gyro(text: str) -> bool:
    return Path(text).is_file() or "," not in text


def output_name(gyro) -> str:
    """The name of a gyro's output files, budget-<name>.*: the datasheet file's stem.

    A path: its stem ("my gyro.json" -> "my_gyro"); a name: itself ("MEMS", "tactical_fog");
    a GyroSpec: its name. Anything but [A-Za-z0-9_-] becomes "_", case is kept.
    """
    if isinstance(gyro, GyroSpec):
        raw = gyro.name
    elif isinstance(gyro, Mapping):
        raw = str(gyro.get("name", "gyro"))
    else:
        text = str(gyro)
        raw = Path(text).stem if text.endswith(".json") or Path(text).is_file() else text
    return re.sub(r"[^A-Za-z0-9_-]+", "_", raw).strip("_") or "gyro"


@dataclass(frozen=True)
class OutputPaths:
    """Where a run's files go.

    Attributes
    ----------
    figures : dict output name -> str
        Figure stem of each gyro's budget (.png and .svg are added).
    results : dict output name -> str
        CSV of each gyro's budget.
    comparison_figure, comparison_results : str or None
        The side-by-side figure stem and table (None for one gyro).
    """

    figures: dict
    results: dict
    comparison_figure: str | None
    comparison_results: str | None

    @property
    def figure(self) -> str:
        """The run's own figure stem: the comparison's with several gyros, else the gyro's."""
        return self.comparison_figure or next(iter(self.figures.values()))

    @property
    def table(self) -> str:
        """The run's own CSV: the comparison's with several gyros, else the gyro's."""
        return self.comparison_results or next(iter(self.results.values()))

    @property
    def stem(self) -> str:
        """The run's name, budget-<name> (its executed notebook is results/notebooks/<stem>)."""
        return Path(self.figure).name


def output_paths(gyros: Sequence, figure_path: str | None = None,
                 results_path: str | None = None, figure_dir: str = "../figures",
                 results_dir: str = "../results", comparison: str = "comparison"
                 ) -> OutputPaths:
    """The output files of one or several budgets (figure_dir, results_dir relative to notebooks/).

    One gyro: figure_path (default <figure_dir>/budget-<name>) and results_path (default
    <results_dir>/budget-<name>.csv) are its own. Several: they are the comparison's (default
    budget-<comparison>), and each gyro's files go beside them as budget-<name>.

    Parameters
    ----------
    gyros : sequence
        As from parse_gyros.
    figure_path, results_path : str, optional
    figure_dir, results_dir : str
    comparison : str
        The comparison's name.
    """
    names = [output_name(g) for g in gyros]
    if not names:
        raise ValueError("gyros: no gyro given")
    if len(names) == 1:
        n = names[0]
        return OutputPaths(figures={n: figure_path or f"{figure_dir}/budget-{n}"},
                           results={n: results_path or f"{results_dir}/budget-{n}.csv"},
                           comparison_figure=None, comparison_results=None)
    fig = figure_path or f"{figure_dir}/budget-{comparison}"
    res = results_path or f"{results_dir}/budget-{comparison}.csv"
    fdir, rdir = Path(fig).parent, Path(res).parent
    if any(f"budget-{n}" in (Path(fig).name, Path(res).stem) for n in names):
        raise ValueError(f"comparison: the comparison's files {fig!r} / {res!r} would overwrite "
                         "a gyro's; choose another name")
    return OutputPaths(figures={n: str(fdir / f"budget-{n}") for n in names},
                       results={n: str(rdir / f"budget-{n}.csv") for n in names},
                       comparison_figure=fig, comparison_results=res)


def horizon_label(t_s: float) -> str:
    """"t10s", "t60s"; whole hours as "t1h"."""
    t = float(t_s)
    if t >= 3600 and t % 3600 == 0:
        return f"t{t / 3600:g}h"
    return f"t{t:g}s"


def threshold_label(threshold_deg: float) -> str:
    """"0.1deg", "1deg"."""
    return f"{float(threshold_deg):g}deg"


# --------------------------------------------------------------------------- closed forms

def _check_combine(rule: str) -> str:
    if rule not in COMBINE_RULES:
        raise ValueError(f"combine: must be one of {sorted(COMBINE_RULES)}, got {rule!r}")
    return rule


def _times(t_s, name: str = "t_s") -> np.ndarray:
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError(f"{name}: must be a non-empty 1-D array of finite times >= 0 s, got "
                         f"{t_s!r}")
    return t


@dataclass(frozen=True)
class Saturation:
    """Whether, and how, the gyro's output clips at +-range in a constant-rate run.

    Attributes
    ----------
    measured_dps : float
        The constant measured roll rate without the random terms, (omega_i + B + S a_r)(1 + k).
    range_dps : float
    deterministic : bool
        |measured_dps| > range_dps (1 + SATURATION_RTOL): the output sits at +-range; the
        deterministic error is that of the clipped rate, -(clip - omega_i) t, exactly.
    random : bool
        |measured_dps| + RANDOM_CLIP_SIGMAS x the rate std of the random terms (white noise per
        sample, the bias instability's stationary std, the rate random walk at the last
        horizon) reaches the range: the random part clips and its closed form is no longer
        exact.
    pinned : bool
        deterministic, and still beyond the range by those standard deviations: the output is
        the constant +-range, so the random part is zero (to RANDOM_CLIP_SIGMAS).
    """

    measured_dps: float
    range_dps: float
    deterministic: bool
    random: bool
    pinned: bool = False

    @property
    def any(self) -> bool:
        return self.deterministic or self.random


def saturation(gyro, rate_dps: float, accel_ms2: float,
               options: SimOptions = DEFAULT_OPTIONS, t_max_s: float = 3600.0) -> Saturation:
    """How the output clips at +-range in a constant-rate run (Saturation; never if saturate
    is off in the conventions)."""
    spec = resolve_gyro(gyro)
    options = check_options(options)
    conv = options.conventions
    k = scale_factor_error(spec, conv)
    meas = (rate_dps + (bias_rps(spec, conv) + accel_sensitivity_rps_per_ms2(spec, conv)
                        * accel_ms2) * RAD) * (1.0 + k)
    lim = spec.range_dps
    if not conv.saturate:
        return Saturation(float(meas), lim, False, False)
    det = abs(meas) > lim * (1.0 + SATURATION_RTOL)
    sig = noise_sigma_rps(spec, options.fs_hz, conv) ** 2
    if spec.bias_instability_dps:
        sig += float(np.sum(flicker_gm_terms(spec, conv)[1] ** 2))
    sig += (rate_random_walk_rps_per_rts(spec) ** 2) * t_max_s
    spread = RANDOM_CLIP_SIGMAS * math.sqrt(sig) * RAD * abs(1.0 + k)
    rand = abs(meas) + spread >= lim
    pinned = det and abs(meas) - spread > lim * (1.0 + SATURATION_RTOL)
    return Saturation(float(meas), lim, bool(det), bool(rand), bool(pinned))


def closed_form_errors(gyro, rate_dps: float, accel_ms2: float, t_s,
                       options: SimOptions = DEFAULT_OPTIONS) -> dict[str, np.ndarray]:
    """Closed-form roll error of each source alone, of the deterministic and the random parts.

    Parameters
    ----------
    gyro : str, GyroSpec, mapping or path to a JSON datasheet
    rate_dps : float
        Constant true roll rate omega_i, deg/s.
    accel_ms2 : float
        Resultant acceleration a_r, m/s^2.
    t_s : array_like, shape (n_t,)
        Times, s.
    options : SimOptions
        Its fs_hz (the random terms' discretisation) and conventions.

    Returns
    -------
    dict of ndarray, each shape (n_t,)
        "bias", "accel", "scale_factor": signed error of that source alone (-B t, -S a_r t,
        -omega_i k t); "deterministic": D(t) with all three and their cross terms (signed);
        "noise", "rate_random_walk", "bias_instability": the 1-sigma angle of each random term
        alone (0 if the gyro does not have it); "random": their root sum of squares; and
        "random_total": the same with the (1 + k) of the scale factor, as in the full model.
    """
    spec = resolve_gyro(gyro)
    options = check_options(options)
    conv, fs = options.conventions, options.fs_hz
    t = _times(t_s)
    out = {
        "bias": closed_form.bias_error_deg(spec, t, conv),
        "accel": closed_form.accel_error_deg(spec, accel_ms2, t, conv),
        "scale_factor": closed_form.scale_factor_error_deg(spec, rate_dps, t, conv),
        "deterministic": closed_form.first_order_error_deg(
            spec, rate_dps, accel_ms2, t, ErrorSources.only(*DETERMINISTIC_SOURCES), conv),
        "noise": closed_form.noise_angle_std_deg(spec, t, fs, conv),
        "rate_random_walk": closed_form.rate_random_walk_angle_std_deg(spec, t, fs, conv),
        # exactly zero without a bias instability (its Gauss-Markov design is not needed)
        "bias_instability": (closed_form.bias_instability_angle_std_deg(spec, t, fs, conv)
                             if spec.bias_instability_dps else np.zeros(t.shape)),
    }
    sat = saturation(spec, rate_dps, accel_ms2, options)
    if sat.deterministic:
        # the output sits at +-range: the error is that of the clipped rate, exactly
        clipped = math.copysign(sat.range_dps, sat.measured_dps)
        out["deterministic"] = -(clipped - rate_dps) * t
    if sat.pinned:
        for src in RANDOM_SOURCES:
            out[src] = np.zeros(t.shape)
    out["random"] = np.sqrt(sum(np.square(out[s]) for s in RANDOM_SOURCES))
    out["random_total"] = out["random"] * (1.0 + scale_factor_error(spec, conv))
    return {k: _plain(v) for k, v in out.items()}


def combine(errors: Mapping[str, np.ndarray], rule: str = "linear",
            n_sigma: float = 1.0) -> np.ndarray:
    """The total roll error under a combination rule, deg.

    Parameters
    ----------
    errors : mapping
        As from closed_form_errors (or the simulated equivalent): "bias", "accel",
        "scale_factor", "deterministic" signed, shape (n_t,); "random_total" (or "random") the
        1-sigma random part, shape (n_t,).
    rule : {"linear", "rss", "worst_case"}
        See COMBINE_RULES.
    n_sigma : float
        Standard deviations of the random part counted.

    Returns
    -------
    ndarray, shape (n_t,)
    """
    _check_combine(rule)
    n_sigma = check_nonnegative("n_sigma", n_sigma)
    sigma = n_sigma * np.asarray(errors["random_total"] if "random_total" in errors
                                 else errors["random"], dtype=float)
    if rule == "worst_case":
        return _plain(np.abs(errors["bias"]) + np.abs(errors["accel"])
                      + np.abs(errors["scale_factor"]) + sigma)
    d = np.abs(np.asarray(errors["deterministic"], dtype=float))
    if rule == "linear":
        return _plain(d + sigma)
    return _plain(np.hypot(d, sigma))


def shares(errors: Mapping[str, np.ndarray], rule: str = "linear",
           n_sigma: float = 1.0) -> dict[str, np.ndarray]:
    """Each source's share of the budget: m_i / sum m_j (m_i^2 / sum m_j^2 for "rss").

    Parameters
    ----------
    errors : mapping
        The six SOURCES: deterministic signed, random 1-sigma, each shape (n_t,).

    Returns
    -------
    dict source -> ndarray, shape (n_t,); the six add to 1 (nan where every source is 0).
    """
    _check_combine(rule)
    n_sigma = check_nonnegative("n_sigma", n_sigma)
    m = {s: np.abs(np.asarray(errors[s], dtype=float)) for s in SOURCES}
    for s in RANDOM_SOURCES:
        m[s] = n_sigma * m[s]
    if rule == "rss":
        m = {s: v * v for s, v in m.items()}
    tot = sum(m.values())
    with np.errstate(invalid="ignore", divide="ignore"):
        return {s: _plain(np.where(tot > 0, v / np.where(tot > 0, tot, 1.0), np.nan))
                for s, v in m.items()}


def drift_dps(gyro, rate_dps: float, accel_ms2: float,
              options: SimOptions = DEFAULT_OPTIONS, rule: str = "linear") -> float:
    """|dD/dt|, the deterministic drift of the envelope, deg/s (>= 0).

    "linear" and "rss": |(B + S a_r)(1 + k) + omega_i k|. "worst_case":
    |B| + |S a_r| + |omega_i k|.
    """
    _check_combine(rule)
    spec = resolve_gyro(gyro)
    conv = check_options(options).conventions
    if rule == "worst_case":
        return float(abs(bias_rps(spec, conv) * RAD)
                     + abs(accel_sensitivity_rps_per_ms2(spec, conv) * RAD * accel_ms2)
                     + abs(rate_dps * scale_factor_error(spec, conv)))
    return float(abs(closed_form_errors(spec, rate_dps, accel_ms2, [1.0],
                                        options)["deterministic"][0]))


def arw_deg_per_rts(gyro, options: SimOptions = DEFAULT_OPTIONS,
                    scale_factor: bool = True) -> float:
    """The white-noise angle's growth coefficient c in sigma_N(t) = c sqrt(t), deg/sqrt(s).

    = N (1 + k) under "sqrt_fs" (N the density in (deg/s)/sqrt(Hz)); in general
    sigma_sample / sqrt(fs), from closed_form.noise_angle_std_deg at t = 1 s.
    """
    options = check_options(options)
    return float(closed_form.noise_angle_std_deg(resolve_gyro(gyro), 1.0, options.fs_hz,
                                                 options.conventions,
                                                 scale_factor=scale_factor))


def _decade_up(t: float) -> float:
    """The smallest power of ten >= t (to a relative 1e-9, so 1000 stays 1000)."""
    return 10.0 ** math.ceil(math.log10(t) - 1e-9)


def flicker_span_s(gyro, rate_dps: float, accel_ms2: float,
                   thresholds_deg=THRESHOLDS_DEG, rule: str = "linear", n_sigma: float = 1.0,
                   options: SimOptions = DEFAULT_OPTIONS,
                   horizons_s=HORIZONS_S) -> float:
    """The longest averaging time over which the bias instability stays flicker noise, s.

    The Gauss-Markov sum that models the bias instability (sensors.flicker_gm_terms) has a flat
    Allan deviation only over Conventions.flicker_tau_range_s; beyond its upper end it acts like
    white rate noise and its angle grows like sqrt(t) instead of about t. A budget reports
    horizons up to the time to its largest threshold, so the span follows the run: the decade at
    or above the longest of the last horizon, ONE_DAY_S and the time at which the total reaches
    the largest threshold with that span, found by extending the span decade by decade until the
    crossing lies inside it (a longer span only adds low-frequency wander, so the crossing comes
    no later). FLICKER_SPAN_MAX_S at most; the lower end stays the conventions' tau_min.

    Returns
    -------
    float
        tau_max, s; the conventions' own for a gyro without bias instability.
    """
    spec = resolve_gyro(gyro)
    options = check_options(options)
    lo, hi_conv = options.conventions.flicker_tau_range_s
    if not spec.bias_instability_dps:
        return hi_conv
    hs = _times(horizons_s, "horizons_s")
    thr = np.atleast_1d(np.asarray(thresholds_deg, dtype=float))
    hi = min(_decade_up(max(float(hs.max()), ONE_DAY_S, 10.0 * lo)), FLICKER_SPAN_MAX_S)
    while True:
        opts = options.replace(flicker_tau_range_s=(lo, hi))
        t = float(crossing_time_s(spec, rate_dps, accel_ms2, [float(thr.max())], rule, n_sigma,
                                  opts)[0])
        if not math.isfinite(t) or t <= hi or hi >= FLICKER_SPAN_MAX_S:
            return hi
        hi = min(_decade_up(t), FLICKER_SPAN_MAX_S)


def run_options(gyro, rate_dps: float, accel_ms2: float, thresholds_deg=THRESHOLDS_DEG,
                rule: str = "linear", n_sigma: float = 1.0,
                options: SimOptions = DEFAULT_OPTIONS, horizons_s=HORIZONS_S) -> SimOptions:
    """options with the flicker span following the run (flicker_span_s); unchanged without B_f."""
    spec = resolve_gyro(gyro)
    options = check_options(options)
    if not spec.bias_instability_dps:
        return options
    lo = options.conventions.flicker_tau_range_s[0]
    hi = flicker_span_s(spec, rate_dps, accel_ms2, thresholds_deg, rule, n_sigma, options,
                        horizons_s)
    return options.replace(flicker_tau_range_s=(lo, hi))


def _envelope(spec, rate_dps, accel_ms2, rule, n_sigma, options):
    def env(t):
        return combine(closed_form_errors(spec, rate_dps, accel_ms2, t, options), rule,
                       n_sigma)
    return env


def _refine_crossing(env, thr: float, lo: float, hi: float) -> float:
    """The t in [lo, hi] at which the increasing env reaches thr, to machine precision.

    env(lo) < thr <= env(hi). Each pass evaluates env on _REFINE_POINTS equally spaced points
    of the bracket at once and keeps the sub-interval where it first reaches thr, until the
    bracket is a few ulps wide (about nine passes); then the linear interpolation inside it.
    """
    while True:
        x = np.linspace(lo, hi, _REFINE_POINTS)
        v = env(x)
        i = int(np.argmax(v >= thr))
        if i == 0 or v[i] == thr:
            return float(x[i])
        new_lo, new_hi = float(x[i - 1]), float(x[i])
        if hi - lo <= 4.0 * np.finfo(float).eps * hi or (new_lo, new_hi) == (lo, hi):
            v0, v1 = v[i - 1], v[i]
            return float(new_lo + (thr - v0) * (new_hi - new_lo) / (v1 - v0))
        lo, hi = new_lo, new_hi


def _first_crossing_of(env, thresholds: np.ndarray, t_max_s: float) -> np.ndarray:
    """First t at which env(t) = threshold, for each threshold (inf: not up to t_max_s)."""
    n = int(math.ceil(_GRID_PER_DECADE * (math.log10(t_max_s) + 9))) + 1
    grid = np.concatenate([[0.0], np.geomspace(1e-9, t_max_s, n)])
    values = env(grid)
    out = []
    for thr in thresholds:
        above = np.nonzero(values >= thr)[0]
        if above.size == 0:
            out.append(math.inf)
            continue
        i = int(above[0])
        if values[i] == thr:
            out.append(float(grid[i]))
            continue
        out.append(_refine_crossing(env, thr, float(grid[i - 1]), float(grid[i])))
    return np.array(out, dtype=float)


def crossing_time_s(gyro, rate_dps: float, accel_ms2: float, thresholds_deg,
                    rule: str = "linear", n_sigma: float = 1.0,
                    options: SimOptions = DEFAULT_OPTIONS,
                    t_max_s: float = MAX_TIME_S) -> np.ndarray:
    """First time at which the closed-form total reaches each threshold, s (module docstring).

    Parameters
    ----------
    gyro, rate_dps, accel_ms2, rule, n_sigma, options
        As in error_budget.
    thresholds_deg : float or array_like, shape (n_thr,)
        Thresholds, deg (> 0).
    t_max_s : float
        Search limit, s.

    Returns
    -------
    ndarray, shape (n_thr,)
        Times, s; inf where the total stays below the threshold up to t_max_s.
    """
    spec = resolve_gyro(gyro)
    _check_combine(rule)
    check_nonnegative("n_sigma", n_sigma)
    check_positive("t_max_s", t_max_s)
    thr = np.atleast_1d(np.asarray(thresholds_deg, dtype=float))
    if thr.ndim != 1 or not np.all(np.isfinite(thr)) or np.any(thr <= 0):
        raise ValueError(f"threshold_deg: must be finite numbers > 0, got {thresholds_deg!r}")
    return _first_crossing_of(_envelope(spec, rate_dps, accel_ms2, rule, n_sigma, options),
                              thr, t_max_s)


def noise_rate_independent(gyro, fs_hz: float, other_fs_hz: float,
                           conventions: Conventions = DEFAULT_CONVENTIONS,
                           t_s=HORIZONS_S) -> bool:
    """True if the closed-form random part agrees at both sample rates (and no band limit).

    The root-sum-square std of every random term the gyro has, at the times t_s, within
    RATE_RTOL. White noise: exactly, for "sqrt_fs" (N sqrt(t)) and "sqrt_half_fs"
    (N sqrt(t / 2)); not for "sqrt_bandwidth" or "density_as_sigma". Rate random walk and
    bias instability: to about (dt / t)^2. Never with the band limit on (its filter depends
    on fs).
    """
    spec = resolve_gyro(gyro)
    t = _times(t_s)
    # the terms the gyro has (an absent one adds exactly zero variance)
    present = ErrorSources.only(*(s for s in RANDOM_SOURCES if {
        "noise": spec.noise_density_dps_per_rtHz,
        "rate_random_walk": spec.rate_random_walk_dps_per_rts,
        "bias_instability": spec.bias_instability_dps}[s]))
    a = closed_form.noise_angle_std_deg(spec, t, check_positive("fs_hz", fs_hz), conventions,
                                        sources=present)
    b = closed_form.noise_angle_std_deg(spec, t, check_positive("other_fs_hz", other_fs_hz),
                                        conventions, sources=present)
    close = np.allclose(a, b, rtol=RATE_RTOL, atol=0.0)
    return bool(close and not conventions.bandlimit)


# --------------------------------------------------------------------------- simulation

def _white_noise_only(spec, sources) -> bool:
    """True if the runs draw the white noise and nothing else (one normal per sample and axis)."""
    return not ((sources.rate_random_walk and spec.rate_random_walk_dps_per_rts)
                or (sources.bias_instability and spec.bias_instability_dps))


def _random_batch(spec, sources, rate_dps, accel_ms2, duration_s, options, n_runs, rng):
    """Std (ddof=1) of the roll error over n_runs, on the update grid (t, std).

    The runs go through simulate() in batches of at most _MAX_BATCH_SAMPLES samples, whose
    sums make the std. With the white noise alone, every run's draws follow the previous run's
    in the one generator whatever the batches, so a batch is simulated in pieces of at most
    _PIECE_SAMPLES samples (arrays that the allocator reuses instead of mapping fresh pages):
    the same roll errors, bit for bit, in about half the time. With the rate random walk or
    the bias instability, simulate() draws term after term over the whole batch, so the
    batches are kept whole (the realisations depend on them).
    """
    profile = constant_profile(rate_dps, duration_s, options.fs_hz)
    chunk = max(1, _MAX_BATCH_SAMPLES // profile.shape[0])
    piece = (max(1, _PIECE_SAMPLES // profile.shape[0]) if _white_noise_only(spec, sources)
             else chunk)
    s1 = s2 = 0.0
    done = 0
    t_grid = None
    while done < n_runs:
        m = min(chunk, n_runs - done)
        parts = []
        for j in range(0, m, piece):
            run = simulate(spec, np.broadcast_to(profile, (min(piece, m - j),) + profile.shape),
                           accel_ms2, sources, options, rng=rng)
            parts.append(np.unwrap(run.roll_error_deg, period=360.0, axis=-1))
        err = parts[0] if len(parts) == 1 else np.concatenate(parts)
        s1 = s1 + err.sum(axis=0)
        s2 = s2 + (err * err).sum(axis=0)
        t_grid = run.t_s
        done += m
    mean = s1 / n_runs
    var = np.maximum(s2 - n_runs * mean * mean, 0.0) / max(n_runs - 1, 1)
    return t_grid, np.sqrt(var)


def _deterministic_run(spec, key, rate_dps, accel_ms2, duration_s, options):
    """Unwrapped noise-free roll error of one deterministic key on the update grid."""
    run = simulate(spec, constant_profile(rate_dps, duration_s, options.fs_hz), accel_ms2,
                   _DETERMINISTIC_RUNS[key], options)
    return run.t_s, _plain(np.unwrap(run.roll_error_deg, period=360.0))


def _source_value(spec, key, rate_dps, accel_ms2, conventions) -> float:
    """The rate error of a source, to skip runs that are exactly zero."""
    b = bias_rps(spec, conventions)
    s = accel_sensitivity_rps_per_ms2(spec, conventions) * accel_ms2
    k = scale_factor_error(spec, conventions)
    return {"bias": b, "accel": s, "scale_factor": k * rate_dps,
            "deterministic": abs(b) + abs(s) + abs(k * rate_dps),
            "noise": spec.noise_density_dps_per_rtHz,
            "rate_random_walk": spec.rate_random_walk_dps_per_rts,
            "bias_instability": spec.bias_instability_dps}[key]


def _check_update_time(h: float, options: SimOptions) -> None:
    """ValueError unless h is a whole number of attitude updates at options' rate."""
    step = options.minor_steps / options.fs_hz
    k = h / step
    if abs(k - round(k)) > 1e-9 * max(1.0, k):
        raise ValueError(f"horizons_s: {h:g} s is not an attitude update time of the "
                         f"{options.fs_hz:g} Hz runs (updates every {step:g} s = minor_steps / "
                         "fs); choose horizons that are multiples of it")


def _first_crossing(t: np.ndarray, env: np.ndarray, thr: float) -> float:
    """First time env reaches thr, linearly interpolated; nan if it never does within t."""
    above = np.nonzero(env >= thr)[0]
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0:
        return float(t[0])
    t0, t1, e0, e1 = t[i - 1], t[i], env[i - 1], env[i]
    return float(t0 + (thr - e0) * (t1 - t0) / (e1 - e0)) if e1 != e0 else float(t1)


def _log_indices(n: int, n_points: int = 600) -> np.ndarray:
    """About n_points indices 1..n-1, log-spaced (for plotting long curves on log axes)."""
    if n <= n_points + 1:
        return np.arange(1, n)
    return np.unique(np.geomspace(1, n - 1, n_points).astype(int))


def _leader(stack: np.ndarray) -> tuple:
    """(index of the largest row per column, whether defined); ties within TIE_RTOL go to the
    first row, so float noise never changes the answer. stack: shape (n_keys, n), nan = none."""
    defined = np.any(np.isfinite(stack), axis=0)
    v = np.nan_to_num(stack, nan=-np.inf)
    top = np.max(v, axis=0)
    near = v >= top - TIE_RTOL * np.abs(top)
    return np.argmax(near, axis=0), defined


def dominant_source(shares_at: Mapping[str, float]) -> str:
    """The source with the largest share ("none" if no share is defined); a tie within
    TIE_RTOL goes to the first in SOURCES order."""
    keys = [k for k in SOURCES if k in shares_at]
    idx, ok = _leader(np.array([[float(shares_at[k])] for k in keys]))
    return keys[int(idx[0])] if ok[0] else "none"


def _dominance(t: np.ndarray, sh: Mapping[str, np.ndarray]) -> tuple:
    """(source, t_from, t_to) intervals in which each source has the largest share."""
    keys = list(sh)
    idx, valid = _leader(np.stack([np.asarray(sh[k], dtype=float) for k in keys]))
    out = []
    for i in range(t.size):
        if not valid[i]:
            continue
        k = keys[idx[i]]
        if out and out[-1][0] == k:
            out[-1][2] = float(t[i])
        else:
            out.append([k, float(t[i]), float(t[i])])
    return tuple((k, a, b) for k, a, b in out)


@dataclass(frozen=True)
class AtRest:
    """The closed-form budget of the same gyro at rest (omega_i = 0, the same a_r).

    Attributes
    ----------
    options : SimOptions
        As the budget's, with the flicker span of the run at rest (flicker_span_s).
    closed_form : dict key -> ndarray, shape (n_h,)
        As Budget.closed_form, at the budget's horizons.
    shares : dict source -> ndarray, shape (n_h,)
    time_to_s : ndarray, shape (n_thr,)
        When the total reaches each threshold, s (inf: never within MAX_TIME_S).
    drift_dps : float
    curves : dict
        "t_s" and the closed-form magnitudes per key on it, "total".
    dominance : tuple of (source, t_from_s, t_to_s)
    saturation : Saturation
    """

    options: SimOptions
    closed_form: dict
    shares: dict
    time_to_s: np.ndarray
    drift_dps: float
    curves: dict
    dominance: tuple
    saturation: "Saturation"

    def dominant(self, i: int) -> str:
        """The source with the largest share at horizon index i."""
        return dominant_source({s: self.shares[s][i] for s in SOURCES})


@dataclass(frozen=True)
class Budget:
    """The error budget of one gyro at one rate and acceleration.

    Attributes
    ----------
    spec : GyroSpec
    source : str
        The gyro as given (name or path); output_name(source) names its files.
    rate_dps, accel_ms2 : float
        Constant roll rate omega_i, deg/s, and resultant acceleration a_r, m/s^2.
    horizons_s : ndarray, shape (n_h,)
    thresholds_deg : ndarray, shape (n_thr,)
    rule : str
        The combination rule (COMBINE_RULES).
    n_sigma : float
    options : SimOptions
        Sample rate, integrator, seed and conventions.
    closed_form : dict key -> ndarray, shape (n_h,)
        Keys KEYS plus "random_total": signed deterministic errors, 1-sigma random terms,
        combined total, deg; and "random_long_fs", the random part at the low rate (nan when
        the low-rate batch was not run).
    simulated : dict key -> ndarray, shape (n_h,)
        The same from the simulation (nan where not simulated), plus "random_long_fs": the
        random std of the low-rate batch at every horizon it covers.
    shares_closed_form, shares_simulated : dict source -> ndarray, shape (n_h,)
    drift_dps, arw_deg_per_rts : float
        The deterministic drift and the white-noise coefficient of the envelope.
    time_to_s : ndarray, shape (n_thr,)
        Closed-form time at which the total reaches each threshold, s (inf: not within
        MAX_TIME_S).
    time_to_s_simulated : ndarray, shape (n_thr,)
        The same read off the simulated total (nan: not within the simulated span).
    dominance : tuple of (source, t_from_s, t_to_s)
        Which source has the largest closed-form share, interval by interval, over the curves'
        time span.
    curves : dict
        For plotting: "t_s" (n_c,) and closed-form magnitudes per key on it; "sim_t_s" and
        "sim_total" (simulated total on a log-thinned grid).
    simulated_span_s : float
        How far the simulated total reaches, s (0: not simulated).
    noise_runs : int
    long_fs_hz : float or None
        The low rate actually used for the long horizons (None: not used).
    random_present : tuple of str
        The random sources the gyro has (non-zero coefficient).
    timings_s : dict
        Wall time of each part of the simulation, s (not for printing: it varies run to run).
    settings : dict
        Everything else that produced the budget.
    saturation : Saturation
        Whether the output clips at +-range in this run (then the closed-form deterministic
        error is that of the clipped rate, and the per-source split does not apply).
    at_rest : AtRest
        The same gyro at rest (omega_i = 0, the same a_r), closed form: bias and noise without
        the scale factor.
    """

    spec: GyroSpec
    source: str
    rate_dps: float
    accel_ms2: float
    horizons_s: np.ndarray
    thresholds_deg: np.ndarray
    rule: str
    n_sigma: float
    options: SimOptions
    closed_form: dict
    simulated: dict
    shares_closed_form: dict
    shares_simulated: dict
    drift_dps: float
    arw_deg_per_rts: float
    time_to_s: np.ndarray
    time_to_s_simulated: np.ndarray
    dominance: tuple
    curves: dict
    simulated_span_s: float
    noise_runs: int
    long_fs_hz: float | None
    random_present: tuple
    timings_s: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    saturation: "Saturation | None" = None
    at_rest: "AtRest | None" = None

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def output_name(self) -> str:
        return output_name(self.source)

    @property
    def fs_hz(self) -> float:
        return self.options.fs_hz

    @property
    def conventions(self) -> Conventions:
        return self.options.conventions

    def dominant(self, i: int, side: str = "closed_form") -> str:
        """The source with the largest share at horizon index i."""
        sh = self.shares_closed_form if side == "closed_form" else self.shares_simulated
        return dominant_source({s: sh[s][i] for s in SOURCES})


@dataclass(frozen=True)
class _Plan:
    """What one budget computes: the checked arguments and the options of the run."""

    spec: GyroSpec
    source: str
    rate_dps: float
    accel_ms2: float
    horizons_s: np.ndarray
    thresholds_deg: np.ndarray
    rule: str
    n_sigma: float
    options: SimOptions
    simulate_max_s: float
    noise_fs_max_s: float
    n_noise_runs: int
    long_fs_hz: float | None
    present: tuple

    @property
    def sim_h(self) -> np.ndarray:
        return self.horizons_s[self.horizons_s <= self.simulate_max_s]

    @property
    def short_h(self) -> np.ndarray:
        return self.sim_h[self.sim_h <= self.noise_fs_max_s]

    @property
    def long_h(self) -> np.ndarray:
        return self.sim_h[self.sim_h > self.noise_fs_max_s]


def _plan(gyro, rate_dps, accel_ms2, horizons_s, thresholds_deg, rule, n_sigma, options,
          simulate_max_s, noise_fs_max_s, n_noise_runs, long_fs_hz,
          flicker_follows_run) -> _Plan:
    """Check error_budget's arguments, and choose the flicker span of the run."""
    spec = resolve_gyro(gyro)
    source = gyro if isinstance(gyro, str) else str(gyro) if isinstance(gyro, Path) \
        else spec.name
    _check_combine(rule)
    n_sigma = check_nonnegative("n_sigma", n_sigma)
    options = check_options(options)
    rate_dps = _check_real("rate_dps", rate_dps)
    accel_ms2 = _check_real("accel_ms2", accel_ms2)
    hs = _times(horizons_s, "horizons_s")
    if np.any(hs <= 0) or np.any(np.diff(hs) <= 0):
        raise ValueError(f"horizons_s: must be > 0 and increasing, got {list(horizons_s)}")
    thr = _times(thresholds_deg, "thresholds_deg")
    if np.any(thr <= 0):
        raise ValueError(f"thresholds_deg: must be > 0, got {list(thresholds_deg)}")
    n_noise_runs = check_count("n_noise_runs", n_noise_runs, minimum=2)
    simulate_max_s = check_nonnegative("simulate_max_s", simulate_max_s)
    noise_fs_max_s = check_nonnegative("noise_fs_max_s", noise_fs_max_s)
    if long_fs_hz is not None:
        long_fs_hz = check_positive("long_fs_hz", long_fs_hz)
    if flicker_follows_run:
        options = run_options(spec, rate_dps, accel_ms2, thr, rule, n_sigma, options, hs)
    present = tuple(s for s in RANDOM_SOURCES
                    if _source_value(spec, s, rate_dps, accel_ms2, options.conventions) != 0)
    return _Plan(spec, str(source), rate_dps, accel_ms2, hs, thr, rule, n_sigma, options,
                 simulate_max_s, noise_fs_max_s, n_noise_runs, long_fs_hz, present)


def _closed_form_side(spec, rate_dps, accel_ms2, hs, thr, rule, n_sigma, options) -> dict:
    """Closed-form errors at the horizons, the total, its coefficients and crossing times."""
    cf = closed_form_errors(spec, rate_dps, accel_ms2, hs, options)
    cf["total"] = combine(cf, rule, n_sigma)
    cf["random_long_fs"] = np.full(hs.shape, np.nan)
    env = _envelope(spec, rate_dps, accel_ms2, rule, n_sigma, options)
    return dict(closed_form=cf, drift_dps=drift_dps(spec, rate_dps, accel_ms2, options, rule),
                arw_deg_per_rts=arw_deg_per_rts(spec, options),
                time_to_s=_first_crossing_of(env, thr, MAX_TIME_S))


def _deterministic_runs(plan: _Plan, sim: dict, timings: dict) -> tuple:
    """The noise-free runs of each deterministic key into sim; (det_short, det_long) curves."""
    spec, rate_dps, accel_ms2 = plan.spec, plan.rate_dps, plan.accel_ms2
    options, conv, fs = plan.options, plan.options.conventions, plan.options.fs_hz
    noise_fs_max_s, long_fs_hz = plan.noise_fs_max_s, plan.long_fs_hz
    sim_h, short_h, long_h = plan.sim_h, plan.short_h, plan.long_h
    span = float(sim_h[-1])
    short_span = float(short_h[-1]) if short_h.size else 0.0
    low = (options.replace(fs_hz=long_fs_hz)
           if long_fs_hz is not None and long_h.size else None)
    det_low = low is not None and options.taylor_order is None
    for h in sim_h:
        step_opts = low if (h > noise_fs_max_s and low is not None) else options
        _check_update_time(h, step_opts)
    # deterministic runs: fs_hz to the short span (or everything), low rate for the rest
    det_short = {}
    det_long = {}
    short_det_span = short_span if det_low else span
    for key in _DETERMINISTIC_RUNS:
        zero = _source_value(spec, key, rate_dps, accel_ms2, conv) == 0
        t0 = time.perf_counter()
        for store, span_k, opts in ((det_short, short_det_span, options),
                                    (det_long, span if det_low else 0.0, low)):
            if span_k <= 0:
                continue
            if zero:
                n_up = int(round(span_k * opts.fs_hz / opts.minor_steps))
                store[key] = (np.arange(n_up + 1) * opts.minor_steps / opts.fs_hz,
                              np.zeros(n_up + 1))
            else:
                store[key] = _deterministic_run(spec, key, rate_dps, accel_ms2, span_k,
                                                opts)
        timings[f"{key} runs"] = time.perf_counter() - t0
        for j, h in enumerate(sim_h):
            short = h <= short_det_span
            tg, curve = (det_short if short else det_long)[key]
            rate_hz = fs if short else long_fs_hz
            sim[key][j] = curve[grid_index(tg, h, "horizons_s",
                                           f"attitude update time of the {rate_hz:g} Hz "
                                           "runs")]

    return det_short, det_long, short_det_span


def _random_runs(plan: _Plan, sim: dict, timings: dict, cf: dict) -> tuple:
    """The random batches into sim (cf gains the low rate's closed form); their std curves."""
    spec, rate_dps, accel_ms2 = plan.spec, plan.rate_dps, plan.accel_ms2
    options, conv, fs = plan.options, plan.options.conventions, plan.options.fs_hz
    noise_fs_max_s, long_fs_hz = plan.noise_fs_max_s, plan.long_fs_hz
    n_noise_runs, present, hs = plan.n_noise_runs, plan.present, plan.horizons_s
    sim_h, short_h, long_h = plan.sim_h, plan.short_h, plan.long_h
    span = float(sim_h[-1])
    short_span = float(short_h[-1]) if short_h.size else 0.0
    long_fs_used = None
    ss = np.random.SeedSequence(options.seed).spawn(2 + len(RANDOM_SOURCES))
    # each random term alone at fs_hz for the short horizons
    short_std = {}
    t_short = np.zeros(0)
    for i, src in enumerate(RANDOM_SOURCES):
        if not short_h.size:
            break
        if src not in present:
            sim[src][: short_h.size] = 0.0
            continue
        t0 = time.perf_counter()
        seed = ss[0] if src == "noise" else ss[2 + i]
        t_short, std = _random_batch(spec, ErrorSources.only(src), rate_dps, accel_ms2,
                                     short_span, options, n_noise_runs,
                                     np.random.default_rng(seed))
        timings[f"{src}, {n_noise_runs} runs of {short_span:g} s at {fs:g} Hz"] = \
            time.perf_counter() - t0
        short_std[src] = std
        for j, h in enumerate(short_h):
            sim[src][j] = std[grid_index(t_short, h, "horizons_s",
                                         f"attitude update time of the {fs:g} Hz runs")]
    if short_h.size:
        sim["random"][: short_h.size] = np.sqrt(sum(
            np.square(sim[s][: short_h.size]) for s in RANDOM_SOURCES))
    # all random terms together at the low rate, for the long horizons and as a check
    t_long = std_long = np.zeros(0)
    if (long_fs_hz is not None and present
            and noise_rate_independent(spec, fs, long_fs_hz, conv,
                                       long_h if long_h.size else sim_h)
            and (long_h.size or long_fs_hz != fs)):
        long_fs_used = float(long_fs_hz)
        low_opts = options.replace(fs_hz=long_fs_hz)
        cf["random_long_fs"] = closed_form_errors(spec, rate_dps, accel_ms2, hs,
                                                  low_opts)["random"]
        t0 = time.perf_counter()
        t_long, std_long = _random_batch(spec, _RANDOM_ALL, rate_dps, accel_ms2, span,
                                         low_opts, n_noise_runs,
                                         np.random.default_rng(ss[1]))
        timings[f"random, {n_noise_runs} runs of {span:g} s at {long_fs_used:g} Hz"] = \
            time.perf_counter() - t0
        for j, h in enumerate(sim_h):
            v = std_long[grid_index(t_long, h, "horizons_s",
                                    f"attitude update time of the {long_fs_used:g} Hz "
                                    "runs")]
            sim["random_long_fs"][j] = v
            if h > noise_fs_max_s:
                sim["random"][j] = v
                for src in RANDOM_SOURCES:
                    # a term alone in the batch is measured by it; an absent one is 0
                    if present == (src,):
                        sim[src][j] = v
                    elif src not in present:
                        sim[src][j] = 0.0
    elif not present:
        sim["random_long_fs"][:] = np.nan
        for j, h in enumerate(sim_h):
            sim["random"][j] = 0.0
            for src in RANDOM_SOURCES:
                sim[src][j] = 0.0
    return t_short, short_std, t_long, std_long, long_fs_used


def _simulated_total(plan: _Plan, sim: dict, det_short, det_long, t_short, short_std, t_long,
                     std_long) -> tuple:
    """The simulated total at the horizons (into sim), and as a curve: (t_sim, sim_t,
    sim_total, span)."""
    spec, conv, present = plan.spec, plan.options.conventions, plan.present
    rule, n_sigma, thr = plan.rule, plan.n_sigma, plan.thresholds_deg
    short_h, long_h = plan.short_h, plan.long_h
    k = scale_factor_error(spec, conv)
    t_sim = [np.nan] * len(thr)
    sim_t = sim_total = np.zeros(0)
    sim["random_total"] = sim["random"] * (1.0 + k)
    sim["total"] = combine(sim, rule, n_sigma)

    # the simulated total as a curve: fs_hz grid to the short span, low-rate grid after
    parts_t, parts_rand, parts_det = [], [], []
    if t_short.size or (short_h.size and not present):
        tg = t_short if t_short.size else det_short["bias"][0]
        parts_t.append(tg)
        parts_rand.append(np.sqrt(sum(np.square(v) for v in short_std.values()))
                          if short_std else np.zeros(tg.size))
        parts_det.append({kk: np.interp(tg, *det_short[kk]) for kk in det_short})
    if t_long.size or (long_h.size and not present and det_long):
        tl = t_long if t_long.size else det_long["bias"][0]
        keep = tl > (parts_t[0][-1] if parts_t else -1.0)
        parts_t.append(tl[keep])
        parts_rand.append(std_long[keep] if t_long.size else np.zeros(int(keep.sum())))
        src_det = det_long if det_long else det_short
        parts_det.append({kk: np.interp(tl[keep], *src_det[kk]) for kk in src_det})
    if parts_t:
        tc = np.concatenate(parts_t)
        errs = {kk: np.concatenate([p[kk] for p in parts_det]) for kk in _DETERMINISTIC_RUNS}
        errs["random_total"] = np.concatenate(parts_rand) * (1.0 + k)
        env_sim = combine(errs, rule, n_sigma)
        t_sim = [_first_crossing(tc, env_sim, x) for x in thr]
        sel = _log_indices(tc.size)
        sim_t, sim_total = tc[sel], env_sim[sel]
        span = float(tc[-1])
    else:
        span = 0.0

    return t_sim, sim_t, sim_total, span


def _curves(spec, rate_dps, accel_ms2, hs, t_to, rule, n_sigma, options) -> dict:
    """Closed-form magnitudes on a log grid of times spanning the horizons and crossings."""
    finite = t_to[np.isfinite(t_to)]
    t_lo = min(1e-2, 0.03 * finite.min()) if finite.size else 1e-2
    t_hi = max(float(hs[-1]), 3.0 * finite.max() if finite.size else 0.0) * 1.5
    tc = np.geomspace(t_lo, t_hi, 400)
    cc = closed_form_errors(spec, rate_dps, accel_ms2, tc, options)
    return {"t_s": tc, **{kk: _plain(np.abs(v)) for kk, v in cc.items()},
            "total": combine(cc, rule, n_sigma), "_errors": cc}


def _at_rest(plan: _Plan, flicker_follows_run: bool, options_given: SimOptions) -> "AtRest":
    """The same gyro at rest (omega_i = 0, the same a_r), closed form."""
    spec, hs, thr = plan.spec, plan.horizons_s, plan.thresholds_deg
    opts = (run_options(spec, 0.0, plan.accel_ms2, thr, plan.rule, plan.n_sigma, options_given,
                        hs) if flicker_follows_run else options_given)
    side = _closed_form_side(spec, 0.0, plan.accel_ms2, hs, thr, plan.rule, plan.n_sigma, opts)
    curves = _curves(spec, 0.0, plan.accel_ms2, hs, side["time_to_s"], plan.rule, plan.n_sigma,
                     opts)
    cc = curves.pop("_errors")
    dominance = _dominance(curves["t_s"], shares(cc, plan.rule, plan.n_sigma))
    return AtRest(options=opts, closed_form=side["closed_form"],
                  shares=shares(side["closed_form"], plan.rule, plan.n_sigma),
                  time_to_s=side["time_to_s"], drift_dps=side["drift_dps"], curves=curves,
                  dominance=dominance,
                  saturation=saturation(spec, 0.0, plan.accel_ms2, opts, float(hs[-1])))


def check_fraction(name: str, value) -> float:
    """value as a float if it is a fraction in [0, 1], else ValueError naming ``name``."""
    if not (is_real(value) and np.isfinite(value) and 0.0 <= float(value) <= 1.0):
        raise ValueError(f"{name}: must be a fraction in [0, 1] of the datasheet maximum, got "
                         f"{value!r}")
    return float(value)


def _check_real(name: str, v) -> float:
    if not (is_real(v) and np.isfinite(v)):
        raise ValueError(f"{name}: must be a finite number, got {v!r}")
    return float(v)


def error_budget(gyro, rate_dps: float = 10.0, accel_ms2: float = 10.0,
                 horizons_s: Sequence[float] = HORIZONS_S,
                 thresholds_deg: Sequence[float] = THRESHOLDS_DEG, rule: str = "linear",
                 n_sigma: float = 1.0, options: SimOptions = DEFAULT_OPTIONS,
                 simulate_max_s: float = 3600.0, noise_fs_max_s: float = 60.0,
                 n_noise_runs: int = 200, long_fs_hz: float | None = 8.0,
                 flicker_follows_run: bool = True) -> Budget:
    """Closed-form and simulated error budget of one gyro (module docstring: what and how).

    Parameters
    ----------
    gyro : str, GyroSpec, mapping or path to a JSON datasheet
        A bad datasheet stops here with gyros.resolve_gyro's ValueError.
    rate_dps : float
        Constant true roll rate omega_i, deg/s.
    accel_ms2 : float
        Resultant acceleration a_r, m/s^2.
    horizons_s : sequence of float, shape (n_h,)
        Times at which the budget is read, s; those up to noise_fs_max_s multiples of
        minor_steps / fs_hz, the longer ones of minor_steps / long_fs_hz.
    thresholds_deg : sequence of float, shape (n_thr,)
    rule : {"linear", "rss", "worst_case"}
    n_sigma : float
    options : SimOptions
        Sample rate, integrator, conventions, and the seed of the random batches.
    simulate_max_s : float
        Horizons up to this are simulated as well (0: closed form only).
    noise_fs_max_s : float
        Simulated at fs_hz up to this horizon; longer horizons at long_fs_hz.
    n_noise_runs : int
        Realisations per random batch (>= 2).
    long_fs_hz : float or None
        Low sample rate of the long horizons (see the module docstring for when it is used;
        otherwise the long random horizons are not simulated, nan). None: never.
    flicker_follows_run : bool
        True (default): the bias instability stays flicker noise up to the time to the largest
        threshold, at least one day (flicker_span_s; the span used is in
        Budget.options.conventions.flicker_tau_range_s). False: the conventions' span as given.

    Returns
    -------
    Budget
    """
    given = check_options(options)
    plan = _plan(gyro, rate_dps, accel_ms2, horizons_s, thresholds_deg, rule, n_sigma, options,
                 simulate_max_s, noise_fs_max_s, n_noise_runs, long_fs_hz, flicker_follows_run)
    spec, options, hs, thr = plan.spec, plan.options, plan.horizons_s, plan.thresholds_deg
    rule, n_sigma = plan.rule, plan.n_sigma

    # ---- closed form
    side = _closed_form_side(spec, plan.rate_dps, plan.accel_ms2, hs, thr, rule, n_sigma,
                             options)
    cf, t_to = side["closed_form"], side["time_to_s"]

    # ---- simulation
    nan = np.full(hs.shape, np.nan)
    sim = {k: nan.copy() for k in KEYS + ("random_total", "random_long_fs")}
    timings = {}
    sim_t = sim_total = np.zeros(0)
    long_fs_used = None
    span = 0.0
    t_sim = [np.nan] * len(thr)
    if plan.sim_h.size:
        det_short, det_long, _ = _deterministic_runs(plan, sim, timings)
        t_short, short_std, t_long, std_long, long_fs_used = _random_runs(plan, sim, timings,
                                                                          cf)
        t_sim, sim_t, sim_total, span = _simulated_total(plan, sim, det_short, det_long,
                                                         t_short, short_std, t_long, std_long)

    sh_cf = shares(cf, rule, n_sigma)
    sh_sim = shares(sim, rule, n_sigma)

    # ---- curves for the plot and the dominance intervals
    curves = _curves(spec, plan.rate_dps, plan.accel_ms2, hs, t_to, rule, n_sigma, options)
    cc = curves.pop("_errors")
    curves.update(sim_t_s=sim_t, sim_total=sim_total)
    dominance = _dominance(curves["t_s"], shares(cc, rule, n_sigma))

    return Budget(spec=spec, source=plan.source, rate_dps=plan.rate_dps,
                  accel_ms2=plan.accel_ms2, horizons_s=hs, thresholds_deg=thr, rule=rule,
                  n_sigma=n_sigma, options=options, closed_form=cf,
                  simulated={kk: _plain(v) for kk, v in sim.items()},
                  shares_closed_form=sh_cf, shares_simulated=sh_sim,
                  drift_dps=side["drift_dps"], arw_deg_per_rts=side["arw_deg_per_rts"],
                  time_to_s=t_to, time_to_s_simulated=np.array(t_sim, dtype=float),
                  dominance=dominance, curves=curves, simulated_span_s=span,
                  noise_runs=plan.n_noise_runs, long_fs_hz=long_fs_used,
                  random_present=plan.present, timings_s=timings,
                  settings=dict(simulate_max_s=plan.simulate_max_s,
                                noise_fs_max_s=plan.noise_fs_max_s,
                                long_fs_hz=plan.long_fs_hz),
                  saturation=saturation(spec, plan.rate_dps, plan.accel_ms2, options,
                                        float(hs[-1])),
                  at_rest=_at_rest(plan, flicker_follows_run, given))


# --------------------------------------------------------------------------- summary

@dataclass(frozen=True)
class SummaryRow:
    """Closed-form times to the thresholds for one gyro, rate and bias case.

    Attributes
    ----------
    gyro : str
        The gyro's name.
    output_name : str
    rate_dps, accel_ms2 : float
    bias_case : str
        "datasheet", "corrected", "ideal" or a caller's label.
    bias_fraction : float
        The bias as a fraction of the datasheet maximum.
    drift_dps, arw_deg_per_rts : float
    thresholds_deg : tuple of float
    time_to_s : tuple of float
        When the total reaches each threshold, s (inf: never within MAX_TIME_S).
    at_s : tuple of float
    error_at_deg : tuple of float
        The total at each time of at_s, deg.
    dominant_at : tuple of str
        The source with the largest share when each threshold is reached ("none" if never).
    """

    gyro: str
    output_name: str
    rate_dps: float
    accel_ms2: float
    bias_case: str
    bias_fraction: float
    drift_dps: float
    arw_deg_per_rts: float
    thresholds_deg: tuple
    time_to_s: tuple
    at_s: tuple
    error_at_deg: tuple
    dominant_at: tuple


def summary_table(gyros: Sequence = GYRO_NAMES, rates_dps: Sequence[float] = (0.0, 10.0),
                  accel_ms2: float = 10.0,
                  bias_cases: Mapping[str, float] | None = None,
                  thresholds_deg: Sequence[float] = THRESHOLDS_DEG,
                  at_s: Sequence[float] = (60.0, 3600.0), rule: str = "linear",
                  n_sigma: float = 1.0,
                  options: SimOptions = DEFAULT_OPTIONS) -> list[SummaryRow]:
    """Closed-form time to each threshold and error at given times, per gyro, rate, bias case.

    Parameters
    ----------
    gyros : sequence of names, specs or JSON paths
    rates_dps : sequence of float
        Constant roll rates, deg/s.
    accel_ms2 : float
        Resultant acceleration (10 m/s^2, about 1 g: a gyro at rest already feels gravity).
    bias_cases : mapping label -> bias fraction in [0, 1], optional
        Default {"datasheet": 1, "corrected": CORRECTED_BIAS_FRACTION, "ideal": 0}: the bias at
        its datasheet maximum, left at a residual fraction by a correction, removed entirely.
        The fraction replaces conventions.bias_fraction (its sign is kept).
    thresholds_deg, at_s : sequences of float
    rule, n_sigma, options
        As in error_budget.

    Returns
    -------
    list of SummaryRow, one per (gyro, rate, bias case), in that order.
    """
    options = check_options(options)
    if bias_cases is None:
        bias_cases = {"datasheet": 1.0, "corrected": CORRECTED_BIAS_FRACTION, "ideal": 0.0}
    for case, frac in bias_cases.items():
        check_fraction(f"bias_cases[{case!r}]", frac)
    sign = -1.0 if options.conventions.bias_fraction < 0 else 1.0
    thr = tuple(float(x) for x in thresholds_deg)
    at = tuple(float(x) for x in at_s)
    rows = []
    for g in gyros:
        spec = resolve_gyro(g)
        for rate in rates_dps:
            for case, frac in bias_cases.items():
                opts = run_options(spec, rate, accel_ms2, thr, rule, n_sigma,
                                   options.replace(bias_fraction=sign * float(frac)))
                times = crossing_time_s(spec, rate, accel_ms2, thr, rule, n_sigma, opts)
                tot = combine(closed_form_errors(spec, rate, accel_ms2, list(at), opts), rule,
                              n_sigma)
                dom = []
                for tx in times:
                    if np.isfinite(tx):
                        sh = shares(closed_form_errors(spec, rate, accel_ms2, [tx], opts),
                                    rule, n_sigma)
                        dom.append(dominant_source({s: sh[s][0] for s in SOURCES}))
                    else:
                        dom.append("none")
                rows.append(SummaryRow(
                    gyro=spec.name, output_name=output_name(g), rate_dps=float(rate),
                    accel_ms2=float(accel_ms2), bias_case=str(case),
                    bias_fraction=float(frac),
                    drift_dps=drift_dps(spec, rate, accel_ms2, opts, rule),
                    arw_deg_per_rts=arw_deg_per_rts(spec, opts), thresholds_deg=thr,
                    time_to_s=tuple(float(x) for x in times), at_s=at,
                    error_at_deg=tuple(float(x) for x in tot), dominant_at=tuple(dom)))
    return rows


# --------------------------------------------------------------------------- comparison

@dataclass(frozen=True)
class Comparison:
    """Several budgets computed alike, side by side.

    Attributes
    ----------
    budgets : tuple of Budget
        In the order given.
    thresholds_deg : ndarray, shape (n_thr,)
    ranking : tuple of tuple of int, one per threshold
        Indices into budgets, the gyro that stays under the threshold longest first (times
        within TIE_RTOL keep the order given). From the closed-form times, which account for
        saturation (the deterministic error of a clipped output is that of the clipped rate).
    ranking_at_rest : tuple of tuple of int
        The same for the budgets at rest.
    """

    budgets: tuple
    thresholds_deg: np.ndarray
    ranking: tuple
    ranking_at_rest: tuple = ()

    def best(self, i: int) -> Budget:
        """The budget that stays longest under threshold i."""
        return self.budgets[self.ranking[i][0]]


def rank_longest(times_s) -> tuple:
    """Indices of times_s, the longest first; times within TIE_RTOL (relative) keep their order.

    A tie decided by float noise would reorder gyros from one machine to the next; so two
    times whose ratio is within 1 +- TIE_RTOL count as equal and stay in the order given.
    """
    t = [float(x) for x in times_s]
    order = list(range(len(t)))
    # insertion sort: a later gyro moves ahead only if it is clearly longer
    out = []
    for j in order:
        pos = len(out)
        while pos > 0 and clearly_longer(t[j], t[out[pos - 1]]):
            pos -= 1
        out.insert(pos, j)
    return tuple(out)


def clearly_longer(a: float, b: float) -> bool:
    """a > b by more than TIE_RTOL (relative); inf is longer than any finite time."""
    if math.isinf(a) or math.isinf(b):
        return a > b
    return a > b * (1.0 + TIE_RTOL)


def _comparable(value):
    """A budget attribute as compare() checks it: the flicker span is each gyro's own."""
    if isinstance(value, SimOptions):
        return value.replace(flicker_tau_range_s=DEFAULT_CONVENTIONS.flicker_tau_range_s)
    return value


def compare(budgets: Sequence[Budget]) -> Comparison:
    """Rank budgets by their closed-form time to each threshold.

    Raises
    ------
    ValueError
        Unless every budget has the same rate, acceleration, rule, n_sigma, thresholds and
        options (a comparison of gyros, not of conditions).
    """
    budgets = tuple(budgets)
    if not budgets or not all(isinstance(b, Budget) for b in budgets):
        raise ValueError("budgets: must be one or more Budget objects")
    ref = budgets[0]
    for b in budgets[1:]:
        for attr in ("rate_dps", "accel_ms2", "rule", "n_sigma", "options"):
            if _comparable(getattr(b, attr)) != _comparable(getattr(ref, attr)):
                raise ValueError(f"budgets: {b.name} and {ref.name} differ in {attr} "
                                 f"({getattr(b, attr)!r} vs {getattr(ref, attr)!r}); compare "
                                 "gyros under the same conditions")
        if not np.array_equal(b.thresholds_deg, ref.thresholds_deg):
            raise ValueError(f"budgets: {b.name} and {ref.name} have different thresholds")
    ranking = tuple(rank_longest([b.time_to_s[i] for b in budgets])
                    for i in range(ref.thresholds_deg.size))
    rest = (tuple(rank_longest([b.at_rest.time_to_s[i] for b in budgets])
                  for i in range(ref.thresholds_deg.size))
            if all(b.at_rest is not None for b in budgets) else ())
    return Comparison(budgets=budgets, thresholds_deg=ref.thresholds_deg.copy(),
                      ranking=ranking, ranking_at_rest=rest)
