"""An error budget for one gyro: each error source's share of the roll error over time.

The paper's Fig. 2 "custom variant" lets a user type in their own gyro's datasheet. This module
answers the question that gyro raises: for a constant roll rate omega_i and a resultant
acceleration a_r, how large is each error source's contribution to the roll error after 1 s,
10 s, 60 s and 1 h, which one dominates, and after how long does the attitude error pass 0.1 deg
and 1 deg. Every number comes twice: from the closed forms and from the simulation of Fig. 4
(experiment.simulate), side by side.

Closed forms used (gyro_attitude.closed_form; k = dK/K, all realised with the Conventions'
signed fractions of the datasheet maxima):

    bias alone           e_B(t) = -B t                                   bias_error_deg
    acceleration alone   e_S(t) = -S a_r t                               accel_error_deg
    scale factor alone   e_K(t) = -omega_i k t                           scale_factor_error_deg
    deterministic, all   D(t)   = -[(B + S a_r)(1 + k) + omega_i k] t    first_order_error_deg
    noise alone          sigma(t) = sigma_sample sqrt(t / fs)            noise_angle_std_deg
                                  = N sqrt(t)  under noise = "sqrt_fs", whatever fs
    threshold crossing   first t with envelope(t) = threshold            time_to_reach_s (linear)

These are exact, not first-order, when only the roll gyro carries errors (disturbed_axes = (0,),
this module's default, see DEFAULT_CONVENTIONS): all rotations are then about one axis and
commute. With the paper's three disturbed axes the Euler roll error picks up cross-axis coupling
(about +9 % for the MEMS bias at 10 s, and meaningless once angles reach tens of degrees);
the simulation side shows it, the closed form does not.

How the sources are combined (noise is a zero-mean random error with standard deviation sigma,
the others are deterministic; n = n_sigma, default 1):

    "linear"      total = |D| + n sigma            (default; an n-sigma upper envelope of |error|)
    "rss"         total = sqrt(D^2 + (n sigma)^2)  (with n = 1 exactly the RMS error)
    "worst_case"  total = |e_B| + |e_S| + |e_K| + n sigma   (signs unknown: datasheet maxima)

The noise in the total carries the (1 + k) of the scale factor. A source's *share* is its
magnitude m_i (|e_i|, or n sigma for the noise) over the sum of the four magnitudes ("linear",
"worst_case") or m_i^2 over the sum of squares ("rss"); shares add to 1. The cross terms B k and
S a_r k are second order and are in D but in no source's share.

Simulation. One noise-free run per deterministic source (and one with all three), constant roll
rate, at fs_hz, up to simulate_max_s (a 1 h run at 1 kHz is 3.6 M samples, ~3 s and ~0.6 GB
peak; a source whose datasheet value is exactly zero is not simulated, its error is exactly 0).
The roll error is unwrapped in time, so an accumulated error beyond 180 deg is reported as
accumulated, like the closed form. Noise: n_noise_runs realisations at fs_hz up to
noise_fs_max_s; the longer horizons from n_noise_runs realisations at the lower rate
noise_long_fs_hz, which is valid only because the closed form sigma(t) does not depend on fs
under "sqrt_fs" (or "sqrt_half_fs"); noise_rate_independent checks that, and the low-rate batch
covers the short horizons too so the agreement is measured, not assumed. The simulated noise
value is the sample standard deviation over the realisations; its relative standard error is
1 / sqrt(2 (n - 1)) (5 % for 200 runs). The simulated total combines the simulated D (or single
sources) with the simulated sigma the same way as the closed form.

Bias correction ("MEMS which previously underwent a bias correction", Section 5): the bias is
scaled by a residual fraction of the datasheet maximum. CORRECTED_BIAS_FRACTION = 0.01 is an
assumption of this module, not the paper's: a turn-on calibration removes the repeatable bias,
and what is left is the in-run and temperature drift the paper warns about; 1 % of the MEMS's
1 deg/s is 0.01 deg/s = 36 deg/h. (Averaging a stationary gyro for T seconds alone would leave
N / sqrt(T): 4.5e-4 deg/s for the MEMS after 60 s, i.e. 0.05 %; 1 % is the conservative
choice.) The summary also shows the ideal correction, bias_fraction = 0.

Datasheets. A Table 1 name ("MEMS", "FOG", "laser") or a JSON file with Table 1's field names,
read by sensors.load_spec, which stops with a ValueError naming the problem (missing field,
unknown field or wrong unit in the name, negative or non-numeric value, not JSON).
EXAMPLE_GYRO_JSON (data/example_gyro.json) is an *invented* example of a tactical-grade gyro,
not a real product: bias 1 deg/h (2.8e-5 % of a 1000 deg/s span), angle random walk
0.05 deg/sqrt(h) (8.3e-4 (deg/s)/sqrt(Hz)), scale-factor error 100 ppm (0.01 %), acceleration
sensitivity 2 deg/h/g (5.6e-4 (deg/s)/g), range +-500 deg/s, bandwidth 200 Hz, scale factor
10 mV/(deg/s) -- round numbers of the order found in tactical-grade datasheets, chosen by us.

API
---
SOURCES, KEYS, COMBINE_RULES, HORIZONS_S, THRESHOLDS_DEG
    The error sources, the keys of a budget's tables, the combination rules and the defaults.
DEFAULT_CONVENTIONS, CORRECTED_BIAS_FRACTION, EXAMPLE_GYRO_JSON, example_gyro_path
    The budget's default conventions (roll gyro only), the documented bias residual, the example
    datasheet.
file_name, quantity_prefix, horizon_label, threshold_label
    Names: budget-<file_name> files and budget.<prefix>.<source>.<t10s>_<side> quantities.
closed_form_errors, combine, shares
    Closed-form per-source errors at given times; the total under a rule; the shares.
drift_dps, arw_deg_per_rts, time_to_threshold_s
    The envelope's drift and noise coefficients, and when it reaches a threshold.
noise_rate_independent
    Whether the closed-form noise angle is independent of the sample rate.
Budget, error_budget
    The whole budget of one gyro: closed form, simulation, shares, crossing times, curves.
budget_rows, budget_markdown
    Result rows for report.write_rows, and the computed "what we see" text.
plot_budget
    Grouped log bars per horizon (closed form and simulation) and error vs time (log-log).
summary_table, summary_rows, summary_markdown, format_duration
    Time to 0.1 / 1 deg for several gyros, rates and bias corrections, as rows and Markdown.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from . import closed_form
from .experiment import DEFAULT_FS_HZ, DEFAULT_MINOR_STEPS, constant_profile, simulate
from .sensors import (GYRO_NAMES, Conventions, ErrorSources, GyroSpec,
                      accel_sensitivity_rps_per_ms2, bias_rps, resolve_gyro,
                      scale_factor_error)
from .units import RAD

__all__ = [
    "SOURCES", "KEYS", "COMBINE_RULES", "HORIZONS_S", "THRESHOLDS_DEG", "DEFAULT_CONVENTIONS",
    "CORRECTED_BIAS_FRACTION", "EXAMPLE_GYRO_JSON", "example_gyro_path", "file_name",
    "quantity_prefix", "horizon_label", "threshold_label", "closed_form_errors", "combine",
    "shares", "drift_dps", "arw_deg_per_rts", "time_to_threshold_s", "noise_rate_independent",
    "Budget", "error_budget", "budget_rows", "budget_markdown", "plot_budget", "summary_table",
    "summary_rows", "summary_markdown", "summary_conclusion", "format_duration",
]

SOURCES = ("bias", "accel", "scale_factor", "noise")
# the tables of a Budget: the four sources, the deterministic sum D, the combined total
KEYS = SOURCES + ("deterministic", "total")
COMBINE_RULES = {
    "linear": "|D| + n_sigma sigma: the deterministic error plus n_sigma noise standard "
              "deviations (an upper envelope of |error|)",
    "rss": "sqrt(D^2 + (n_sigma sigma)^2): root sum of squares (the RMS error for n_sigma = 1)",
    "worst_case": "|e_B| + |e_S| + |e_K| + n_sigma sigma: every deterministic source at its "
                  "datasheet maximum with the worst sign",
}
HORIZONS_S = (1.0, 10.0, 60.0, 3600.0)
THRESHOLDS_DEG = (0.1, 1.0)
# Only the roll gyro carries errors: the budget is that of one gyro, and the closed forms are
# then exact at any angle. Everything else is the package default.
DEFAULT_CONVENTIONS = Conventions(disturbed_axes=(0,))
CORRECTED_BIAS_FRACTION = 0.01
EXAMPLE_GYRO_JSON = "example_gyro.json"
# Batches of noise runs are split so one simulate() call holds at most this many samples.
_MAX_BATCH_SAMPLES = 2_000_000
_DETERMINISTIC = {"bias": ErrorSources.only("bias"), "accel": ErrorSources.only("accel"),
                  "scale_factor": ErrorSources.only("scale_factor"),
                  "deterministic": ErrorSources(noise=False)}


def example_gyro_path() -> Path:
    """Path of the shipped, invented tactical-grade example datasheet (data/example_gyro.json)."""
    return Path(str(resources.files(__package__).joinpath("data", EXAMPLE_GYRO_JSON)))


# --------------------------------------------------------------------------- names

def file_name(spec: "GyroSpec | str") -> str:
    """The gyro's name (or a name) made safe for a file name, case kept: "MEMS" -> "MEMS"."""
    name = spec if isinstance(spec, str) else spec.name
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_") or "gyro"


def quantity_prefix(spec: GyroSpec) -> str:
    """"budget.<name>", the name lower-case with anything but [a-z0-9_-] as "_"."""
    return "budget." + file_name(spec).lower()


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

def _check_combine(rule: str) -> None:
    if rule not in COMBINE_RULES:
        raise ValueError(f"combine: must be one of {sorted(COMBINE_RULES)}, got {rule!r}")


def _check_n_sigma(n_sigma: float) -> None:
    if not (isinstance(n_sigma, (int, float, np.floating, np.integer))
            and not isinstance(n_sigma, bool) and np.isfinite(n_sigma) and n_sigma >= 0):
        raise ValueError(f"n_sigma: must be a finite number >= 0, got {n_sigma!r}")


def _times(t_s, name: str = "t_s") -> np.ndarray:
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError(f"{name}: must be a non-empty 1-D array of finite times >= 0 s, got "
                         f"{t_s!r}")
    return t


def closed_form_errors(gyro, rate_dps: float, accel_ms2: float, t_s,
                       fs_hz: float = DEFAULT_FS_HZ,
                       conventions: Conventions = DEFAULT_CONVENTIONS) -> dict[str, np.ndarray]:
    """Closed-form roll error of each source alone, and of all deterministic sources, deg.

    Parameters
    ----------
    gyro : str, GyroSpec, mapping or path to a JSON datasheet
    rate_dps : float
        Constant true roll rate omega_i, deg/s.
    accel_ms2 : float
        Resultant acceleration a_r, m/s^2.
    t_s : array_like, shape (n_t,)
        Times, s.
    fs_hz : float
        Sample rate (enters the noise only, and not at all under "sqrt_fs").
    conventions : Conventions

    Returns
    -------
    dict of ndarray, each shape (n_t,)
        "bias", "accel", "scale_factor": signed error of that source alone (-B t, -S a_r t,
        -omega_i k t); "deterministic": D(t) with all three and their cross terms (signed);
        "noise": 1-sigma noise angle without the scale factor; "noise_total": with the
        (1 + k) of the scale factor, as in the full model.
    """
    spec = resolve_gyro(gyro)
    t = _times(t_s)
    return {
        "bias": closed_form.bias_error_deg(spec, t, conventions),
        "accel": closed_form.accel_error_deg(spec, accel_ms2, t, conventions),
        "scale_factor": closed_form.scale_factor_error_deg(spec, rate_dps, t, conventions),
        "deterministic": closed_form.first_order_error_deg(
            spec, rate_dps, accel_ms2, t, ErrorSources(noise=False), conventions),
        "noise": closed_form.noise_angle_std_deg(spec, t, fs_hz, conventions),
        "noise_total": closed_form.noise_angle_std_deg(spec, t, fs_hz, conventions,
                                                       scale_factor=True),
    }


def combine(errors: Mapping[str, np.ndarray], rule: str = "linear",
            n_sigma: float = 1.0) -> np.ndarray:
    """The total roll error under a combination rule, deg.

    Parameters
    ----------
    errors : mapping
        As from closed_form_errors (or the simulated equivalent): "bias", "accel",
        "scale_factor", "deterministic" signed, shape (n_t,); "noise_total" (or "noise") the
        1-sigma noise, shape (n_t,).
    rule : {"linear", "rss", "worst_case"}
        See COMBINE_RULES.
    n_sigma : float
        Noise standard deviations counted.

    Returns
    -------
    ndarray, shape (n_t,)
    """
    _check_combine(rule)
    _check_n_sigma(n_sigma)
    noise = n_sigma * np.asarray(errors["noise_total"] if "noise_total" in errors
                                 else errors["noise"], dtype=float)
    if rule == "worst_case":
        return (np.abs(errors["bias"]) + np.abs(errors["accel"])
                + np.abs(errors["scale_factor"]) + noise)
    d = np.abs(np.asarray(errors["deterministic"], dtype=float))
    if rule == "linear":
        return d + noise
    return np.hypot(d, noise)


def shares(errors: Mapping[str, np.ndarray], rule: str = "linear",
           n_sigma: float = 1.0) -> dict[str, np.ndarray]:
    """Each source's share of the budget: m_i / sum m_j (m_i^2 / sum m_j^2 for "rss").

    Parameters
    ----------
    errors : mapping
        "bias", "accel", "scale_factor" signed and "noise" 1-sigma, each shape (n_t,).

    Returns
    -------
    dict source -> ndarray, shape (n_t,); the four add to 1 (nan where every source is 0).
    """
    _check_combine(rule)
    _check_n_sigma(n_sigma)
    m = {s: np.abs(np.asarray(errors[s], dtype=float)) for s in SOURCES}
    m["noise"] = n_sigma * m["noise"]
    if rule == "rss":
        m = {s: v * v for s, v in m.items()}
    tot = sum(m.values())
    with np.errstate(invalid="ignore", divide="ignore"):
        return {s: np.where(tot > 0, v / np.where(tot > 0, tot, 1.0), np.nan)
                for s, v in m.items()}


def drift_dps(gyro, rate_dps: float, accel_ms2: float,
              conventions: Conventions = DEFAULT_CONVENTIONS, rule: str = "linear") -> float:
    """|dD/dt|, the deterministic drift of the envelope, deg/s (>= 0).

    "linear" and "rss": |(B + S a_r)(1 + k) + omega_i k|. "worst_case":
    |B| + |S a_r| + |omega_i k|.
    """
    _check_combine(rule)
    spec = resolve_gyro(gyro)
    if rule == "worst_case":
        return float(abs(bias_rps(spec, conventions) * RAD)
                     + abs(accel_sensitivity_rps_per_ms2(spec, conventions) * RAD * accel_ms2)
                     + abs(rate_dps * scale_factor_error(spec, conventions)))
    return float(abs(closed_form.first_order_error_deg(
        spec, rate_dps, accel_ms2, 1.0, ErrorSources(noise=False), conventions)))


def arw_deg_per_rts(gyro, fs_hz: float = DEFAULT_FS_HZ,
                    conventions: Conventions = DEFAULT_CONVENTIONS,
                    scale_factor: bool = True) -> float:
    """The noise angle's growth coefficient c in sigma(t) = c sqrt(t), deg/sqrt(s).

    = N (1 + k) under "sqrt_fs" (N the density in (deg/s)/sqrt(Hz)); in general
    sigma_sample / sqrt(fs), from closed_form.noise_angle_std_deg at t = 1 s.
    """
    return float(closed_form.noise_angle_std_deg(resolve_gyro(gyro), 1.0, fs_hz, conventions,
                                                 scale_factor=scale_factor))


def time_to_threshold_s(threshold_deg: float, drift: float, arw: float, n_sigma: float = 1.0,
                        rule: str = "linear") -> float:
    """First t > 0 at which the envelope reaches threshold_deg, s (inf if never).

    Envelope: a t + n c sqrt(t) ("linear", "worst_case"; closed_form.time_to_reach_s) or
    sqrt((a t)^2 + (n c)^2 t) ("rss", solved here: t = 2 thr^2 / (b + sqrt(b^2 + 4 a^2
    thr^2)) with b = (n c)^2, the cancellation-free root), a = |drift| deg/s, c = arw
    deg/sqrt(s), n = n_sigma.
    """
    _check_combine(rule)
    _check_n_sigma(n_sigma)
    if not (np.isfinite(drift) and np.isfinite(arw) and arw >= 0):
        raise ValueError(f"drift, arw: must be finite (arw >= 0), got {drift!r}, {arw!r}")
    if rule != "rss":
        return float(closed_form.time_to_reach_s(threshold_deg, drift, arw, n_sigma))
    if not (np.isfinite(threshold_deg) and threshold_deg > 0):
        raise ValueError(f"threshold_deg: must be > 0, got {threshold_deg!r}")
    a2 = drift * drift
    b = (n_sigma * arw) ** 2
    if a2 == 0 and b == 0:
        return float("inf")
    thr2 = threshold_deg * threshold_deg
    return float(2 * thr2 / (b + math.sqrt(b * b + 4 * a2 * thr2)))


def noise_rate_independent(gyro, fs_hz: float, other_fs_hz: float,
                           conventions: Conventions = DEFAULT_CONVENTIONS) -> bool:
    """True if the closed-form noise angle is the same at both sample rates (and no band limit).

    Holds for "sqrt_fs" (N sqrt(t)) and "sqrt_half_fs" (N sqrt(t / 2)); not for
    "sqrt_bandwidth" or "density_as_sigma", nor with the band limit on (its filter depends on
    fs).
    """
    spec = resolve_gyro(gyro)
    a = closed_form.noise_angle_std_deg(spec, 1.0, fs_hz, conventions)
    b = closed_form.noise_angle_std_deg(spec, 1.0, other_fs_hz, conventions)
    return bool(np.isclose(a, b, rtol=1e-12, atol=0.0) and not conventions.bandlimit)


# --------------------------------------------------------------------------- simulation

def _horizon_index(t_grid: np.ndarray, h: float, what: str) -> int:
    i = int(np.argmin(np.abs(t_grid - h)))
    if abs(t_grid[i] - h) > 1e-9 * max(1.0, h):
        raise ValueError(f"horizons_s: {h:g} s is not an attitude update time of the {what} "
                         f"(updates every {t_grid[1] - t_grid[0]:g} s = minor_steps / fs); "
                         "choose horizons that are multiples of it")
    return i


def _noise_batch(spec, rate_dps, accel_ms2, duration_s, fs_hz, n_runs, rng, sim_kw):
    """Std (ddof=1) and mean of the noise-only roll error over n_runs, on the update grid."""
    profile = constant_profile(rate_dps, duration_s, fs_hz)
    chunk = max(1, _MAX_BATCH_SAMPLES // profile.shape[0])
    s1 = s2 = 0.0
    done = 0
    t_grid = None
    while done < n_runs:
        m = min(chunk, n_runs - done)
        run = simulate(spec, np.broadcast_to(profile, (m,) + profile.shape), accel_ms2, fs_hz,
                       sources=ErrorSources.only("noise"), seed=rng, **sim_kw)
        err = np.unwrap(run.roll_error_deg, period=360.0, axis=-1)
        s1 = s1 + err.sum(axis=0)
        s2 = s2 + (err * err).sum(axis=0)
        t_grid = run.t_s
        done += m
    mean = s1 / n_runs
    var = np.maximum(s2 - n_runs * mean * mean, 0.0) / max(n_runs - 1, 1)
    return t_grid, np.sqrt(var), mean


def _source_value(spec, key, rate_dps, accel_ms2, conventions) -> float:
    """The rate error of a deterministic source, to skip runs that are exactly zero."""
    b = bias_rps(spec, conventions)
    s = accel_sensitivity_rps_per_ms2(spec, conventions) * accel_ms2
    k = scale_factor_error(spec, conventions)
    return {"bias": b, "accel": s, "scale_factor": k * rate_dps,
            "deterministic": abs(b) + abs(s) + abs(k * rate_dps)}[key]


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


@dataclass(frozen=True)
class Budget:
    """The error budget of one gyro at one rate and acceleration.

    Attributes
    ----------
    spec : GyroSpec
    rate_dps, accel_ms2 : float
        Constant roll rate omega_i, deg/s, and resultant acceleration a_r, m/s^2.
    horizons_s : ndarray, shape (n_h,)
    thresholds_deg : ndarray, shape (n_thr,)
    rule : str
        The combination rule (COMBINE_RULES).
    n_sigma : float
    fs_hz : float
    conventions : Conventions
    closed_form : dict key -> ndarray, shape (n_h,)
        Keys KEYS plus "noise_total": signed deterministic errors, 1-sigma noise, combined total,
        deg.
    simulated : dict key -> ndarray, shape (n_h,)
        The same from the simulation (nan where not simulated), plus "noise_long_fs": the noise
        std from the low-rate batch at every horizon it covers.
    shares_closed_form, shares_simulated : dict source -> ndarray, shape (n_h,)
    drift_dps, arw_deg_per_rts : float
        The closed-form envelope's coefficients (see time_to_threshold_s).
    time_to_s : ndarray, shape (n_thr,)
        Closed-form time at which the total reaches each threshold, s (inf: never).
    time_to_s_simulated : ndarray, shape (n_thr,)
        The same read off the simulated total (nan: not within the simulated span).
    curves : dict
        For plotting: "t_s" (n_c,) and closed-form magnitudes per key on it; "sim_t_s" and
        "sim_total" (simulated total on a log-thinned grid).
    simulated_span_s : float
        How far the simulated total (deterministic runs and noise batches) reaches, s (0: not
        simulated).
    noise_runs : int
    noise_long_fs_hz : float or None
        The low rate actually used for the long noise horizons (None: not used).
    timings_s : dict
        Wall time of each part of the simulation, s.
    settings : dict
        Everything else that produced the budget.
    """

    spec: GyroSpec
    rate_dps: float
    accel_ms2: float
    horizons_s: np.ndarray
    thresholds_deg: np.ndarray
    rule: str
    n_sigma: float
    fs_hz: float
    conventions: Conventions
    closed_form: dict
    simulated: dict
    shares_closed_form: dict
    shares_simulated: dict
    drift_dps: float
    arw_deg_per_rts: float
    time_to_s: np.ndarray
    time_to_s_simulated: np.ndarray
    curves: dict
    simulated_span_s: float
    noise_runs: int
    noise_long_fs_hz: float | None
    timings_s: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    def dominant(self, i: int, side: str = "closed_form") -> str:
        """The source with the largest share at horizon index i."""
        sh = self.shares_closed_form if side == "closed_form" else self.shares_simulated
        vals = {s: sh[s][i] for s in SOURCES}
        return max(vals, key=lambda s: -1.0 if np.isnan(vals[s]) else vals[s])


def error_budget(gyro, rate_dps: float = 10.0, accel_ms2: float = 10.0,
                 horizons_s: Sequence[float] = HORIZONS_S,
                 thresholds_deg: Sequence[float] = THRESHOLDS_DEG, rule: str = "linear",
                 n_sigma: float = 1.0, fs_hz: float = DEFAULT_FS_HZ,
                 conventions: Conventions = DEFAULT_CONVENTIONS,
                 minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                 coning: bool = True, seed: int = 0, simulate_max_s: float = 3600.0,
                 noise_fs_max_s: float = 60.0, n_noise_runs: int = 200,
                 noise_long_fs_hz: float | None = 8.0) -> Budget:
    """Closed-form and simulated error budget of one gyro (module docstring: what and how).

    Parameters
    ----------
    gyro : str, GyroSpec, mapping or path to a JSON datasheet
        A bad datasheet stops here with sensors.load_spec's ValueError.
    rate_dps : float
        Constant true roll rate omega_i, deg/s.
    accel_ms2 : float
        Resultant acceleration a_r, m/s^2.
    horizons_s : sequence of float, shape (n_h,)
        Times at which the budget is read, s; each a multiple of minor_steps / fs_hz (and of
        minor_steps / noise_long_fs_hz for the low-rate noise batch).
    thresholds_deg : sequence of float, shape (n_thr,)
    rule : {"linear", "rss", "worst_case"}
    n_sigma : float
    fs_hz, minor_steps, order, coning, conventions
        As in experiment.simulate.
    seed : int
        Noise seed of the realisation batches.
    simulate_max_s : float
        Horizons up to this are simulated as well (0: closed form only).
    noise_fs_max_s : float
        Noise at fs_hz up to this horizon; longer horizons at noise_long_fs_hz.
    n_noise_runs : int
        Noise realisations per batch (>= 2).
    noise_long_fs_hz : float or None
        Low sample rate of the long-horizon noise batch; used only when noise_rate_independent
        says so (otherwise the long noise horizons are not simulated: nan). None: never.

    Returns
    -------
    Budget
    """
    spec = resolve_gyro(gyro)
    _check_combine(rule)
    _check_n_sigma(n_sigma)
    for name, v in (("rate_dps", rate_dps), ("accel_ms2", accel_ms2)):
        if not (isinstance(v, (int, float, np.integer, np.floating)) and np.isfinite(v)):
            raise ValueError(f"{name}: must be a finite number, got {v!r}")
    if not isinstance(conventions, Conventions):
        raise ValueError(f"conventions: must be a Conventions, got {type(conventions).__name__}")
    hs = _times(horizons_s, "horizons_s")
    if np.any(hs <= 0) or np.any(np.diff(hs) <= 0):
        raise ValueError(f"horizons_s: must be > 0 and increasing, got {list(horizons_s)}")
    thr = _times(thresholds_deg, "thresholds_deg")
    if np.any(thr <= 0):
        raise ValueError(f"thresholds_deg: must be > 0, got {list(thresholds_deg)}")
    if isinstance(n_noise_runs, bool) or not isinstance(n_noise_runs, (int, np.integer)) \
            or n_noise_runs < 2:
        raise ValueError(f"n_noise_runs: must be an integer >= 2, got {n_noise_runs!r}")
    for name, v in (("simulate_max_s", simulate_max_s), ("noise_fs_max_s", noise_fs_max_s)):
        if not (np.isfinite(v) and v >= 0):
            raise ValueError(f"{name}: must be a finite number >= 0, got {v!r}")
    if noise_long_fs_hz is not None and not (np.isfinite(noise_long_fs_hz)
                                             and noise_long_fs_hz > 0):
        raise ValueError(f"noise_long_fs_hz: must be > 0 or None, got {noise_long_fs_hz!r}")

    # ---- closed form
    cf = closed_form_errors(spec, rate_dps, accel_ms2, hs, fs_hz, conventions)
    cf["total"] = combine(cf, rule, n_sigma)
    drift = drift_dps(spec, rate_dps, accel_ms2, conventions, rule)
    arw = arw_deg_per_rts(spec, fs_hz, conventions)
    t_to = np.array([time_to_threshold_s(x, drift, arw, n_sigma, rule) for x in thr])

    # ---- simulation
    nan = np.full(hs.shape, np.nan)
    sim = {k: nan.copy() for k in ("bias", "accel", "scale_factor", "deterministic", "noise",
                                   "noise_total", "total", "noise_long_fs")}
    timings = {}
    sim_kw = dict(conventions=conventions, minor_steps=minor_steps, order=order, coning=coning)
    sim_h = hs[hs <= simulate_max_s]
    sim_t = sim_total = np.zeros(0)
    long_fs_used = None
    span = 0.0
    t_sim = [np.nan] * len(thr)
    if sim_h.size:
        span = float(sim_h[-1])
        n_upd = int(round(span * fs_hz / minor_steps))
        t_det = np.arange(n_upd + 1) * minor_steps / fs_hz
        idx = [_horizon_index(t_det, h, f"{fs_hz:g} Hz runs") for h in sim_h]
        det_curves = {}
        for key, src in _DETERMINISTIC.items():
            t0 = time.perf_counter()
            if _source_value(spec, key, rate_dps, accel_ms2, conventions) == 0:
                det_curves[key] = np.zeros(t_det.shape)
            else:
                run = simulate(spec, constant_profile(rate_dps, span, fs_hz), accel_ms2, fs_hz,
                               sources=src, seed=None, **sim_kw)
                det_curves[key] = np.unwrap(run.roll_error_deg, period=360.0)
                del run
            timings[f"{key} run, {span:g} s at {fs_hz:g} Hz"] = time.perf_counter() - t0
            sim[key][: sim_h.size] = det_curves[key][idx]

        ss = np.random.SeedSequence(seed).spawn(2)
        # noise at fs_hz for the short horizons
        short_h = sim_h[sim_h <= noise_fs_max_s]
        t_short = std_short = np.zeros(0)
        if short_h.size:
            t0 = time.perf_counter()
            t_short, std_short, _ = _noise_batch(spec, rate_dps, accel_ms2, float(short_h[-1]),
                                                 fs_hz, n_noise_runs, np.random.default_rng(ss[0]),
                                                 sim_kw)
            timings[f"noise, {n_noise_runs} runs of {short_h[-1]:g} s at {fs_hz:g} Hz"] = \
                time.perf_counter() - t0
            for j, h in enumerate(short_h):
                sim["noise"][j] = std_short[_horizon_index(t_short, h, f"{fs_hz:g} Hz runs")]
        # noise at the low rate for the long horizons (and, as a check, the short ones)
        long_h = sim_h[sim_h > noise_fs_max_s]
        t_long = std_long = np.zeros(0)
        if (noise_long_fs_hz is not None
                and noise_rate_independent(spec, fs_hz, noise_long_fs_hz, conventions)
                and (long_h.size or noise_long_fs_hz != fs_hz)):
            long_fs_used = float(noise_long_fs_hz)
            t0 = time.perf_counter()
            t_long, std_long, _ = _noise_batch(spec, rate_dps, accel_ms2, span, long_fs_used,
                                               n_noise_runs, np.random.default_rng(ss[1]),
                                               sim_kw)
            timings[f"noise, {n_noise_runs} runs of {span:g} s at {long_fs_used:g} Hz"] = \
                time.perf_counter() - t0
            for j, h in enumerate(sim_h):
                v = std_long[_horizon_index(t_long, h, f"{long_fs_used:g} Hz noise runs")]
                sim["noise_long_fs"][j] = v
                if h > noise_fs_max_s:
                    sim["noise"][j] = v
        k = scale_factor_error(spec, conventions)
        sim["noise_total"] = sim["noise"] * (1.0 + k)
        sim["total"] = combine(sim, rule, n_sigma)

        # the simulated total as a curve: fs_hz grid up to noise_fs_max_s, low-rate grid after
        parts_t, parts_noise = [], []
        if t_short.size:
            parts_t.append(t_short)
            parts_noise.append(std_short)
        if t_long.size:
            keep = t_long > (t_short[-1] if t_short.size else -1.0)
            parts_t.append(t_long[keep])
            parts_noise.append(std_long[keep])
        if parts_t:
            tc = np.concatenate(parts_t)
            errs = {kk: np.interp(tc, t_det, det_curves[kk]) for kk in det_curves}
            errs["noise_total"] = np.concatenate(parts_noise) * (1.0 + k)
            env = combine(errs, rule, n_sigma)
            t_sim = [_first_crossing(tc, env, x) for x in thr]
            sel = _log_indices(tc.size)
            sim_t, sim_total = tc[sel], env[sel]
            span = float(tc[-1])
        else:
            span = 0.0

    sh_cf = shares(cf, rule, n_sigma)
    sh_sim = shares(sim, rule, n_sigma)

    # ---- curves for the plot
    finite = t_to[np.isfinite(t_to)]
    t_lo = min(1e-2, 0.03 * finite.min()) if finite.size else 1e-2
    t_hi = max(float(hs[-1]), 3.0 * finite.max() if finite.size else 0.0) * 1.5
    tc = np.geomspace(t_lo, t_hi, 400)
    cc = closed_form_errors(spec, rate_dps, accel_ms2, tc, fs_hz, conventions)
    curves = {"t_s": tc, **{kk: np.abs(v) for kk, v in cc.items()},
              "total": combine(cc, rule, n_sigma), "sim_t_s": sim_t, "sim_total": sim_total}

    return Budget(spec=spec, rate_dps=float(rate_dps), accel_ms2=float(accel_ms2),
                  horizons_s=hs, thresholds_deg=thr, rule=rule, n_sigma=float(n_sigma),
                  fs_hz=float(fs_hz), conventions=conventions, closed_form=cf, simulated=sim,
                  shares_closed_form=sh_cf, shares_simulated=sh_sim, drift_dps=drift,
                  arw_deg_per_rts=arw, time_to_s=t_to,
                  time_to_s_simulated=np.array(t_sim, dtype=float), curves=curves,
                  simulated_span_s=span, noise_runs=int(n_noise_runs),
                  noise_long_fs_hz=long_fs_used, timings_s=timings,
                  settings=dict(minor_steps=minor_steps, order=order, coning=coning, seed=seed,
                                simulate_max_s=simulate_max_s, noise_fs_max_s=noise_fs_max_s))


# --------------------------------------------------------------------------- results

_UNITS = {"noise": "deg (1 sigma)", "noise_long_fs": "deg (1 sigma)"}


def budget_rows(b: Budget) -> list[dict]:
    """Rows (quantity, value, unit) for report.write_rows.

    budget.<name>.<key>.<t10s>_closed_form / _simulated (key in KEYS; signed for the
    deterministic sources, 1-sigma for the noise, the combined total), <source>.<t10s>_share /
    _share_simulated, noise.<t10s>_simulated_low_fs, time_to_<0.1deg>_s (+ _simulated; inf:
    never, nan: not reached within the simulated span), and the envelope's settings and
    coefficients.
    """
    p = quantity_prefix(b.spec)
    rows = [dict(quantity=f"{p}.rate_dps", value=b.rate_dps, unit="deg/s"),
            dict(quantity=f"{p}.accel_ms2", value=b.accel_ms2, unit="m/s^2"),
            dict(quantity=f"{p}.n_sigma", value=b.n_sigma, unit="1"),
            dict(quantity=f"{p}.drift_dps", value=b.drift_dps, unit="deg/s"),
            dict(quantity=f"{p}.arw_deg_per_rts", value=b.arw_deg_per_rts, unit="deg/sqrt(s)")]
    for i, h in enumerate(b.horizons_s):
        lab = horizon_label(h)
        for key in KEYS:
            unit = _UNITS.get(key, "deg")
            rows.append(dict(quantity=f"{p}.{key}.{lab}_closed_form",
                             value=float(b.closed_form[key][i]), unit=unit))
            rows.append(dict(quantity=f"{p}.{key}.{lab}_simulated",
                             value=float(b.simulated[key][i]), unit=unit))
        for s in SOURCES:
            rows.append(dict(quantity=f"{p}.{s}.{lab}_share",
                             value=float(b.shares_closed_form[s][i]), unit="1"))
            rows.append(dict(quantity=f"{p}.{s}.{lab}_share_simulated",
                             value=float(b.shares_simulated[s][i]), unit="1"))
        if b.noise_long_fs_hz is not None:
            rows.append(dict(quantity=f"{p}.noise.{lab}_simulated_low_fs",
                             value=float(b.simulated["noise_long_fs"][i]),
                             unit=f"deg (1 sigma, {b.noise_long_fs_hz:g} Hz)"))
    for x, t, ts in zip(b.thresholds_deg, b.time_to_s, b.time_to_s_simulated):
        rows.append(dict(quantity=f"{p}.time_to_{threshold_label(x)}_s", value=float(t),
                         unit="s"))
        rows.append(dict(quantity=f"{p}.time_to_{threshold_label(x)}_s_simulated",
                         value=float(ts), unit="s"))
    rows.append(dict(quantity=f"{p}.simulated_span_s", value=b.simulated_span_s, unit="s"))
    return rows


def format_duration(t_s: float) -> str:
    """A duration for people: "0.09 s", "12 s", "6.7 min", "2.3 h", "14 d", "never"."""
    if t_s is None or (isinstance(t_s, float) and math.isnan(t_s)):
        return "n/a"
    if math.isinf(t_s):
        return "never"
    if t_s < 60:
        return f"{t_s:.2g} s" if t_s < 10 else f"{t_s:.0f} s"
    if t_s < 3600:
        return f"{t_s / 60:.2g} min"
    if t_s < 86400 * 2:
        return f"{t_s / 3600:.2g} h"
    if t_s < 86400 * 365.25 * 2:
        return f"{t_s / 86400:.3g} d"
    return f"{t_s / (86400 * 365.25):.3g} years"


def _deg(v: float) -> str:
    return "n/a" if np.isnan(v) else f"{v:.3g}"


def budget_markdown(b: Budget) -> str:
    """The computed "what we see": budget table, dominant sources, agreement, crossing times."""
    lines = [f"**{b.name}**, omega_i = {b.rate_dps:g} deg/s (roll), a_r = {b.accel_ms2:g} "
             f"m/s^2; total = {COMBINE_RULES[b.rule].split(':')[0]} with n_sigma = "
             f"{b.n_sigma:g}.", "",
             "| horizon | " + " | ".join(f"{s} CF / sim [deg]" for s in SOURCES)
             + " | total CF / sim [deg] | dominant (share) |",
             "|---" * (len(SOURCES) + 3) + "|"]
    for i, h in enumerate(b.horizons_s):
        cells = [f"{_deg(b.closed_form[s][i])} / {_deg(b.simulated[s][i])}" for s in SOURCES]
        dom = b.dominant(i)
        lines.append(f"| {format_duration(h)} | " + " | ".join(cells)
                     + f" | {_deg(b.closed_form['total'][i])} / {_deg(b.simulated['total'][i])}"
                     f" | {dom} ({100 * b.shares_closed_form[dom][i]:.3g} %) |")
    lines.append("")
    lines.append("(noise: 1-sigma; CF = closed form; sim = simulation, n/a = not simulated.)")
    lines.append("")
    # agreement of simulation and closed form
    det_dev = []
    for s in ("bias", "accel", "scale_factor", "deterministic"):
        cfv, smv = b.closed_form[s], b.simulated[s]
        ok = np.isfinite(smv) & (np.abs(cfv) > 0)
        if ok.any():
            det_dev.append(float(np.max(np.abs(smv[ok] / cfv[ok] - 1))))
        both_zero = np.isfinite(smv) & (cfv == 0)
        if both_zero.any() and np.any(smv[both_zero] != 0):
            det_dev.append(float("inf"))
    if det_dev:
        lines.append(f"- Deterministic sources: simulation and closed form agree to a relative "
                     f"{max(det_dev):.1e} at every simulated horizon"
                     + (" (single-axis rotations commute, so the closed forms are exact)."
                        if b.conventions.disturbed_axes == (0,) else
                        " (three disturbed axes: the closed forms are first order only)."))
    ok = np.isfinite(b.simulated["noise"]) & (b.closed_form["noise"] > 0)
    if ok.any():
        ratio = b.simulated["noise"][ok] / b.closed_form["noise"][ok]
        se = 1 / math.sqrt(2 * (b.noise_runs - 1))
        lines.append(f"- Noise: simulated std / closed-form sigma = "
                     + ", ".join(f"{r:.3f}" for r in ratio)
                     + f" at {', '.join(format_duration(h) for h in b.horizons_s[ok])}; "
                     f"the standard error of a std from {b.noise_runs} runs is {100 * se:.1f} %, "
                     f"so the largest deviation is {np.max(np.abs(ratio - 1)) / se:.2g} "
                     "standard errors.")
    if b.noise_long_fs_hz is not None:
        ok = np.isfinite(b.simulated["noise_long_fs"]) & (b.closed_form["noise"] > 0)
        ratio = b.simulated["noise_long_fs"][ok] / b.closed_form["noise"][ok]
        cf_a = closed_form.noise_angle_std_deg(b.spec, b.horizons_s[-1], b.fs_hz, b.conventions)
        cf_b = closed_form.noise_angle_std_deg(b.spec, b.horizons_s[-1], b.noise_long_fs_hz,
                                               b.conventions)
        lines.append(f"- Noise at {b.noise_long_fs_hz:g} Hz instead of {b.fs_hz:g} Hz: the "
                     f"closed form gives {float(cf_a):.6g} and {float(cf_b):.6g} deg at "
                     f"{format_duration(b.horizons_s[-1])} (rate-independent under "
                     f"noise = \"{b.conventions.noise}\"); measured std / closed form at the "
                     f"low rate = " + ", ".join(f"{r:.3f}" for r in ratio) + " at "
                     + ", ".join(format_duration(h) for h in b.horizons_s[ok])
                     + f" ({np.max(np.abs(ratio - 1)) * math.sqrt(2 * (b.noise_runs - 1)):.2g} "
                     "standard errors at most): the low rate changes nothing but the cost.")
    # crossing times
    for x, t, ts in zip(b.thresholds_deg, b.time_to_s, b.time_to_s_simulated):
        sim_txt = (f"simulation {format_duration(ts)} ({ts:.4g} s)" if np.isfinite(ts) else
                   f"not within the simulated {format_duration(b.simulated_span_s)}"
                   if b.simulated_span_s else "not simulated")
        lines.append(f"- The total passes **{x:g} deg after {format_duration(t)}** "
                     f"({t:.4g} s, closed form); {sim_txt}.")
    lines.append(f"- Envelope: drift {b.drift_dps:.3g} deg/s = {b.drift_dps * 3600:.3g} deg/h "
                 f"and noise {b.arw_deg_per_rts:.3g} deg/sqrt(s) = "
                 f"{b.arw_deg_per_rts * 60:.3g} deg/sqrt(h); the noise dominates the total "
                 f"until t = (n_sigma c / a)^2 = "
                 + (format_duration((b.n_sigma * b.arw_deg_per_rts / b.drift_dps) ** 2)
                    if b.drift_dps > 0 else "forever") + ".")
    big = b.closed_form["total"] > 180
    if big.any():
        lines.append(f"- From {format_duration(b.horizons_s[big][0])} on the accumulated error "
                     "exceeds 180 deg: reported as accumulated angle; the attitude itself is "
                     "then simply lost.")
    lim = b.spec.range_dps
    meas = ((b.rate_dps + (bias_rps(b.spec, b.conventions)
                           + accel_sensitivity_rps_per_ms2(b.spec, b.conventions)
                           * b.accel_ms2) * RAD)
            * (1 + scale_factor_error(b.spec, b.conventions)))
    if abs(meas) > lim:
        lines.append(f"- The input rate is beyond the gyro's range (+-{lim:g} deg/s): the "
                     "simulation saturates, the closed form does not.")
    return "\n".join(lines)


# --------------------------------------------------------------------------- plot

def plot_budget(b: Budget, title: str | None = None):
    """Grouped bars of each source's |roll error| per horizon, and the error vs time.

    Left: for each horizon, one pair of bars per source (and the total): closed form (solid)
    and simulation (hatched), log scale; exact zeros are not drawn. Right: closed-form
    |error| of each source and the total vs time, log-log, with the simulated total, the
    simulated per-source values at the horizons, the thresholds and the crossing times.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .plotting import SOURCE_COLOURS

    colours = {**SOURCE_COLOURS, "total": SOURCE_COLOURS["all"]}
    labels = {"bias": "bias $B$", "accel": "acceleration $S a_r$",
              "scale_factor": r"scale factor $\omega_i \Delta K/K$",
              "noise": rf"noise (${b.n_sigma:g}\sigma$)", "total": "total"}
    keys = SOURCES + ("total",)

    def mag(side, key):
        tab = b.closed_form if side == "cf" else b.simulated
        v = np.abs(np.asarray(tab[key], dtype=float))
        return v * b.n_sigma if key == "noise" else v

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13.5, 5.2),
                                  gridspec_kw=dict(width_ratios=[1.05, 1]))
    nh = len(b.horizons_s)
    w = 0.8 / (2 * len(keys))
    vals = []
    for j, key in enumerate(keys):
        for side, off in (("cf", 0), ("sim", 1)):
            v = mag(side, key)
            x = np.arange(nh) - 0.4 + (2 * j + off + 0.5) * w
            ok = np.isfinite(v) & (v > 0)
            vals.extend(v[ok])
            ax.bar(x[ok], v[ok], width=w * 0.95, color=colours[key] if side == "cf" else "white",
                   edgecolor=colours[key], hatch=None if side == "cf" else "////", lw=0.8,
                   zorder=3)
    for thr in b.thresholds_deg:
        ax.axhline(thr, color="0.35", lw=0.8, ls="--", zorder=2)
        ax.annotate(f"{thr:g} deg", (1.0, thr), xycoords=("axes fraction", "data"),
                    xytext=(3, 0), textcoords="offset points", fontsize=7.5, color="0.3",
                    ha="left", va="center", annotation_clip=False)
    ax.set_yscale("log")
    if vals:
        ax.set_ylim(*_headroom(min(vals) / 4, max(max(vals), *b.thresholds_deg) * 3, 0.85))
    ax.set_xticks(np.arange(nh), [f"t = {format_duration(h)}" for h in b.horizons_s])
    ax.set_xlim(-0.5, nh - 0.5)
    ax.set_ylabel("|roll error| [deg]")
    ax.set_title("each source alone at four horizons: closed form (solid), simulation "
                 "(hatched)", loc="left")
    ax.grid(axis="x", visible=False)
    from matplotlib.patches import Patch
    handles = [Patch(facecolor=colours[k], edgecolor=colours[k],
                     label=labels[k] + ("" if k == "total" or np.any(mag("cf", k) > 0)
                                        else " = 0, not drawn")) for k in keys]
    handles += [Patch(facecolor="0.6", edgecolor="0.3", label="closed form"),
                Patch(facecolor="white", edgecolor="0.3", hatch="////", label="simulation")]
    ax.legend(handles=handles, loc="upper left", ncol=2)

    # ---- error vs time
    c = b.curves
    t = c["t_s"]
    for key in SOURCES:
        y = c[key] * (b.n_sigma if key == "noise" else 1.0)
        if np.any(y > 0):
            ax2.plot(t, np.where(y > 0, y, np.nan), color=colours[key], lw=1.3,
                     label=labels[key] + " (closed form)")
    ax2.plot(t, c["total"], color="black", lw=2.6, label=f"total, {b.rule} (closed form)")
    if c["sim_t_s"].size:
        ax2.plot(c["sim_t_s"], c["sim_total"], color="0.62", lw=1.3, ls=(0, (4, 3)), zorder=4,
                 label=f"total (simulation, to {format_duration(b.simulated_span_s)})")
    for key in SOURCES:
        v = mag("sim", key)
        ok = np.isfinite(v) & (v > 0)
        if ok.any():
            ax2.plot(b.horizons_s[ok], v[ok], "o", ms=5, mfc="white", mec=colours[key], mew=1.3,
                     zorder=5)
    ax2.plot([], [], "o", ms=5, mfc="white", mec="0.3", label="simulation at the horizons")
    for thr, tt in zip(b.thresholds_deg, b.time_to_s):
        ax2.axhline(thr, color="0.35", lw=0.8, ls="--")
        if np.isfinite(tt):
            ax2.axvline(tt, color="0.35", lw=0.8, ls=":")
            ax2.plot([tt], [thr], "D", color="black", ms=5, zorder=6)
            ax2.annotate(f"{thr:g} deg after {format_duration(tt)}", (tt, thr),
                         xytext=(-6, 6), textcoords="offset points", ha="right", fontsize=8,
                         bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85))
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlim(t[0], t[-1])
    pos = np.concatenate([c[k][c[k] > 0] for k in SOURCES + ("total",)])
    ylo = max(pos.min(), np.nanmin(c["total"]) / 300, 1e-12)
    ax2.set_ylim(*_headroom(ylo, np.nanmax(c["total"]) * 2, 0.75))
    for tm, lab in ((60, "1 min"), (3600, "1 h"), (86400, "1 day")):
        if t[0] < tm < t[-1]:
            ax2.annotate(lab, (tm, 1), xycoords=("data", "axes fraction"), xytext=(2, -10),
                         textcoords="offset points", fontsize=7.5, color="0.4")
            ax2.axvline(tm, color="0.8", lw=0.6, zorder=0)
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("|roll error| [deg]")
    ax2.set_title("error vs time, thresholds and crossing times", loc="left")
    ax2.legend(loc="upper left", fontsize=7.5)
    fig.suptitle(title or (f"Error budget of the {b.name} gyro: roll rate {b.rate_dps:g} deg/s, "
                           f"$a_r$ = {b.accel_ms2:g} m/s$^2$"))
    fig.tight_layout()
    return fig


def _headroom(lo: float, hi: float, frac: float) -> tuple[float, float]:
    """Log-axis limits with the data [lo, hi] in the lower ``frac`` (room for a legend)."""
    a, z = math.log10(lo), math.log10(hi)
    return lo, 10 ** (a + (z - a) / frac)


# --------------------------------------------------------------------------- summary

def summary_table(gyros: Sequence = GYRO_NAMES, rates_dps: Sequence[float] = (0.0, 10.0),
                  accel_ms2: float = 10.0,
                  bias_cases: Mapping[str, float] | None = None,
                  thresholds_deg: Sequence[float] = THRESHOLDS_DEG,
                  at_s: Sequence[float] = (60.0, 3600.0), rule: str = "linear",
                  n_sigma: float = 1.0, fs_hz: float = DEFAULT_FS_HZ,
                  conventions: Conventions = DEFAULT_CONVENTIONS) -> list[dict]:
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
    rule, n_sigma, fs_hz, conventions
        As in error_budget.

    Returns
    -------
    list of dict, one per (gyro, rate, bias case), with keys gyro, rate_dps, accel_ms2,
    bias_case, bias_fraction, drift_dps, arw_deg_per_rts, "time_to_<thr>deg_s" for each
    threshold, "error_at_<t>_deg" (horizon_label) for each time, and
    "dominant_at_<thr>deg": the source with the largest share when the threshold is reached.
    """
    if bias_cases is None:
        bias_cases = {"datasheet": 1.0, "corrected": CORRECTED_BIAS_FRACTION, "ideal": 0.0}
    sign = -1.0 if conventions.bias_fraction < 0 else 1.0
    rows = []
    for g in gyros:
        spec = resolve_gyro(g)
        for rate in rates_dps:
            for case, frac in bias_cases.items():
                conv = conventions.replace(bias_fraction=sign * float(frac))
                d = drift_dps(spec, rate, accel_ms2, conv, rule)
                c = arw_deg_per_rts(spec, fs_hz, conv)
                row = dict(gyro=spec.name, rate_dps=float(rate), accel_ms2=float(accel_ms2),
                           bias_case=case, bias_fraction=float(frac), drift_dps=d,
                           arw_deg_per_rts=c)
                for x in thresholds_deg:
                    row[f"time_to_{threshold_label(x)}_s"] = time_to_threshold_s(x, d, c,
                                                                                 n_sigma, rule)
                errs = closed_form_errors(spec, rate, accel_ms2, list(at_s), fs_hz, conv)
                tot = combine(errs, rule, n_sigma)
                for tt, v in zip(at_s, tot):
                    row[f"error_at_{horizon_label(tt)}_deg"] = float(v)
                for x in thresholds_deg:
                    tx = row[f"time_to_{threshold_label(x)}_s"]
                    if np.isfinite(tx):
                        sh = shares(closed_form_errors(spec, rate, accel_ms2, [tx], fs_hz, conv),
                                    rule, n_sigma)
                        row[f"dominant_at_{threshold_label(x)}"] = max(
                            SOURCES, key=lambda k: np.nan_to_num(sh[k][0], nan=-1.0))
                    else:
                        row[f"dominant_at_{threshold_label(x)}"] = "none"
                rows.append(row)
    return rows


def summary_rows(table: Sequence[Mapping]) -> list[dict]:
    """The summary as result rows: budget.summary.<gyro>.<r10dps>.<case>.<column>."""
    rows = []
    for r in table:
        rate = f"{r['rate_dps']:g}".replace(".", "p")
        p = f"budget.summary.{file_name(r['gyro']).lower()}.r{rate}dps.{r['bias_case']}"
        for k, v in r.items():
            if k.startswith("time_to_"):
                rows.append(dict(quantity=f"{p}.{k}", value=float(v), unit="s"))
            elif k.startswith("error_at_"):
                rows.append(dict(quantity=f"{p}.{k}", value=float(v), unit="deg"))
    return rows


def summary_markdown(table: Sequence[Mapping]) -> str:
    """The summary as a Markdown table (durations for people, errors in deg)."""
    if not table:
        return ""
    thr_keys = [k for k in table[0] if k.startswith("time_to_")]
    err_keys = [k for k in table[0] if k.startswith("error_at_")]
    dom_key = [k for k in table[0] if k.startswith("dominant_at_")][-1:]
    head = (["gyro", "rate [deg/s]", "bias", "drift [deg/h]"]
            + [f"time to {k[len('time_to_'):-2].replace('deg', ' deg')}" for k in thr_keys]
            + [f"error after {format_duration(_parse_horizon(k))} [deg]" for k in err_keys]
            + [f"dominant at {k[len('dominant_at_'):].replace('deg', ' deg')}"
               for k in dom_key])
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    for r in table:
        case = r["bias_case"] + (f" ({100 * r['bias_fraction']:g} %)"
                                 if r["bias_fraction"] not in (0.0, 1.0) else "")
        cells = ([r["gyro"], f"{r['rate_dps']:g}", case, f"{r['drift_dps'] * 3600:.3g}"]
                 + [f"**{format_duration(r[k])}**" for k in thr_keys]
                 + [f"{r[k]:.3g}" for k in err_keys] + [r[k] for k in dom_key])
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _parse_horizon(key: str) -> float:
    lab = key[len("error_at_t"):-len("_deg")]
    return float(lab[:-1]) * (3600.0 if lab.endswith("h") else 1.0)


def summary_conclusion(table: Sequence[Mapping], threshold_deg: float = 1.0) -> str:
    """The paper's recommendation (Section 5) against the summary, as computed Markdown.

    "we recommend the usage of optical fiber gyros or gyro laser for the strap-down inertial
    applications with long duration and high dynamics. For the applications that require a
    lower precision and are performed at low speed we can use MEMS which previously underwent
    a bias correction." Reads the rows of summary_table: for the fastest rate with the datasheet
    bias, how long each gyro stays under threshold_deg and what dominates then; for the slowest
    rate, the same for every bias case of the MEMS (when it is in the table).
    """
    key = f"time_to_{threshold_label(threshold_deg)}_s"
    dom = f"dominant_at_{threshold_label(threshold_deg)}"
    if not table or key not in table[0]:
        return ""
    rates = sorted({r["rate_dps"] for r in table})
    fast, slow = rates[-1], rates[0]
    lines = []
    sheet = [r for r in table if r["rate_dps"] == fast and r["bias_case"] == "datasheet"]
    sheet.sort(key=lambda r: -r[key])
    lines.append(f"- At {fast:g} deg/s with the datasheet bias the roll error stays under "
                 f"{threshold_deg:g} deg for: " + "; ".join(
                     f"{r['gyro']} {format_duration(r[key])} ({r[dom]} dominates then)"
                     for r in sheet) + ".")
    mems = [r for r in table if r["gyro"] == "MEMS" and r["rate_dps"] == slow]
    if mems:
        lines.append(f"- MEMS at {slow:g} deg/s: " + "; ".join(
            f"{r['bias_case']} bias ({100 * r['bias_fraction']:g} % of the datasheet maximum) "
            f"{format_duration(r[key])}, {r[dom]} dominating" for r in mems)
            + f" (at a_r = {mems[0]['accel_ms2']:g} m/s^2; a gyro at rest already feels 1 g).")
    opt = [r for r in sheet if r["gyro"] in ("FOG", "laser")]
    if opt and mems:
        best_mems = max(r[key] for r in mems)
        verdicts = []
        for r in opt:
            ratio = r[key] / best_mems if best_mems > 0 else float("inf")
            verdicts.append(f"{r['gyro']} at {fast:g} deg/s lasts {ratio:.3g} x as long as the "
                            f"best-corrected MEMS at {slow:g} deg/s")
        longest = max(opt, key=lambda r: r[key])
        shortest = min(opt, key=lambda r: r[key])
        holds = all(r[key] > best_mems for r in opt)
        lines.append("- " + "; ".join(verdicts) + ". "
                     + ("So the ranking of the recommendation holds: every optical gyro under "
                        "dynamics outlasts the bias-corrected MEMS at rest. "
                        if holds else "So the ranking of the recommendation does **not** hold "
                        "for every optical gyro. ")
                     + f"In time: {longest['gyro']} keeps {threshold_deg:g} deg for "
                     f"{format_duration(longest[key])} at {fast:g} deg/s"
                     + (f", {shortest['gyro']} for {format_duration(shortest[key])} "
                        f"(limited by its {shortest[dom].replace('_', ' ')})"
                        if shortest is not longest else "")
                     + f"; a bias-corrected MEMS for {format_duration(best_mems)} at {slow:g} "
                     "deg/s.")
    return "\n".join(lines)
