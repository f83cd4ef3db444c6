"""Roll, pitch and yaw: is "the error level approximately the same for the three attitude axes"?

The paper reports only roll: "there were applied successive non-null angular speed signals on
the three inputs. Because the error level is approximately the same for the three attitude axes,
we will further work on the errors from just one channel, the roll" (Section 4). Here the rate is
applied on one body axis at a time, each run starting from the identity attitude (a separate
run per axis, not the successive profile: composed one after the other, a body pitch rotation
after a 100 deg roll no longer maps onto the Euler pitch channel alone), with all errors and with
each error source alone, and the final error in the excited channel (roll error for a roll-axis
rate, pitch for pitch, yaw for yaw) is compared across the three axes.

Two representations of the same error are used:

    Euler channel error   e_c = wrap(euler_c(Q_clean) - euler_c(Q_disturbed))   (experiment)
    rotation-angle error  eps = angle(Q_clean^-1 (x) Q_disturbed)
                              = 2 atan2(|v|, |w|),  [v, w] = conj(Q_clean) (x) Q_disturbed   (T1)

eps is the size of the attitude error itself, whatever the parametrisation, in [0, 180] deg.
Because the gyro model puts the same B, S and dK/K on each axis, a cyclic relabelling of the
axes (roll -> pitch -> yaw, a proper rotation) maps the roll run onto the pitch run and the pitch
run onto the yaw run, so eps is exactly the same for the three axes in a noise-free run (T2); a
difference between the Euler channels is a property of the ZYX Euler representation. First order
(small errors), every excited channel follows the closed form of the roll channel,

    e_c(t) ~ -[(B + S a_r)(1 + k) + omega_i k] t,   k = dK/K        (closed_form, T3)

Near pitch = +-90 deg the ZYX Euler angles are singular (gimbal lock): roll and yaw are no longer
defined separately, so tiny attitude differences appear as roll and yaw errors of up to 180 deg,
while eps stays smooth.

API
---
AXIS_NAMES, SOURCES, DEFAULT_RATES_DPS, GIMBAL_RATES_DPS, HOLDS_RATIO, PARTLY_RATIO
    The axes; the error-source sets compared (the paper's panels plus "no_noise", every
    deterministic term); the rates; the thresholds of comparison.claim_verdicts.
axis_profile(rates_dps, axis, duration_s, fs_hz)
    Constant rates on one body axis, shape (n_rates, n_samples, 3).
rotation_error_deg(q_clean, q_disturbed)
    (T1).
QuatRun, quaternion_run(gyro, profile_dps, ...)
    simulate plus the two quaternion histories and eps (recomputed with attitude.integrate).
excited_final_errors(gyro, rates_dps, axis, ...)
    Final excited-channel error per realisation and rate (chunked ensemble when noise is on).
AxisComparison, compare_axes(gyro, rates_dps, sources, ...)
    Every axis, source and rate for one gyro; levels (rms over realisations), ratios max/min.
max_ratio(comparisons, source, rate_dps)
    The largest (max over axes / min over axes) of the levels over gyros: three_axes.max_ratio.
AxisHistories, axis_histories(gyro, rate_dps, ...)
    The three single-axis runs kept over time: when the comparison is read matters near 90 deg
    pitch, where the Euler pitch angle folds back.
GimbalStudy, gimbal_study(gyro, rates_dps, ...)
    Pitch-axis runs through / up to 90 deg pitch, with quaternions.
axes_rows, history_rows, gimbal_rows, three_axes_markdown
    results/three_axes.csv rows and the "what we see" text computed from them.
plot_axes_comparison, plot_axis_histories, plot_gimbal_lock
    The figures (house style of gyro_attitude.plotting).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
from scipy import stats

from . import attitude, closed_form, experiment
from .experiment import DEFAULT_FS_HZ, DEFAULT_MINOR_STEPS, ErrorRun
from .sensors import Conventions, ErrorSources, GyroSpec, resolve_gyro
from .statistics import DEFAULT_CHUNK, simulate_ensemble
from .units import DEG, RAD

__all__ = ["AXIS_NAMES", "SOURCES", "SOURCE_LABELS", "DEFAULT_RATES_DPS", "GIMBAL_RATES_DPS",
           "HOLDS_RATIO", "PARTLY_RATIO", "axis_profile", "rotation_error_deg", "QuatRun",
           "quaternion_run", "excited_final_errors", "AxisComparison", "compare_axes",
           "max_ratio", "AxisHistories", "axis_histories", "GimbalStudy", "gimbal_study",
           "axes_rows", "history_rows", "gimbal_rows", "three_axes_markdown",
           "plot_axes_comparison", "plot_axis_histories", "plot_gimbal_lock"]

AXIS_NAMES = ("roll", "pitch", "yaw")
SOURCES = {
    "bias": ErrorSources.only("bias"),
    "accel": ErrorSources.only("accel"),
    "noise": ErrorSources.only("noise"),
    "scale_factor": ErrorSources.only("scale_factor"),
    "no_noise": ErrorSources(noise=False),
    "all": ErrorSources(),
}
SOURCE_LABELS = {"bias": "bias only", "accel": "accel. only", "noise": "noise only",
                 "scale_factor": "scale factor only", "no_noise": "all but noise",
                 "all": "all errors"}
DEFAULT_RATES_DPS = (10.0, 50.0)
# 9 deg/s x 10 s ends exactly at 90 deg pitch; 10 deg/s crosses it at t = 9 s.
GIMBAL_RATES_DPS = (9.0, 10.0)
# comparison.claim_verdicts grades claim.three_axes from three_axes.max_ratio with these
# thresholds (holds <= 1.5, partly <= 3); mirrored here for the notebook's text only.
HOLDS_RATIO = 1.5
PARTLY_RATIO = 3.0


def _check_axis(axis) -> int:
    if isinstance(axis, bool) or axis not in (0, 1, 2):
        raise ValueError(f"axis: must be 0, 1 or 2 (roll, pitch, yaw), got {axis!r}")
    return int(axis)


def _check_rates(rates_dps) -> np.ndarray:
    r = np.atleast_1d(np.asarray(rates_dps, dtype=float))
    if r.ndim != 1 or r.size == 0 or not np.all(np.isfinite(r)):
        raise ValueError(f"rates_dps: must be a non-empty finite 1-D sequence, got {rates_dps!r}")
    return r


def _check_sources(sources) -> tuple[str, ...]:
    keys = tuple(sources)
    for k in keys:
        if k not in SOURCES:
            raise ValueError(f"sources: unknown source set {k!r}; allowed: {', '.join(SOURCES)}")
    if not keys:
        raise ValueError("sources: must name at least one source set")
    return keys


def axis_profile(rates_dps: Sequence[float], axis: int, duration_s: float,
                 fs_hz: float = DEFAULT_FS_HZ) -> np.ndarray:
    """Constant rates on one body axis.

    Parameters
    ----------
    rates_dps : sequence of float, length n_rates
    axis : int
        0 roll, 1 pitch, 2 yaw.

    Returns
    -------
    ndarray, shape (n_rates, n_samples, 3), deg/s
    """
    r = _check_rates(rates_dps)
    axis = _check_axis(axis)
    out = np.zeros((r.size, experiment.n_samples(duration_s, fs_hz), 3))
    out[:, :, axis] = r[:, None]
    return out


def rotation_error_deg(q_clean: np.ndarray, q_disturbed: np.ndarray) -> np.ndarray:
    """Angle of the rotation Q_clean^-1 (x) Q_disturbed, deg, in [0, 180] (T1).

    Parameters
    ----------
    q_clean, q_disturbed : ndarray, shape (..., 4)
        Scalar-last unit quaternions (broadcast against each other).

    Returns
    -------
    ndarray, shape (...)
        Independent of the sign of either quaternion (q and -q are the same attitude).
    """
    qc = np.asarray(q_clean, dtype=float)
    qd = np.asarray(q_disturbed, dtype=float)
    if qc.shape[-1:] != (4,) or qd.shape[-1:] != (4,):
        raise ValueError(f"q_clean, q_disturbed: must have shape (..., 4), got {qc.shape} and "
                         f"{qd.shape}")
    conj = qc * np.array([-1.0, -1.0, -1.0, 1.0])
    d = attitude.quat_multiply(conj, qd)
    return 2.0 * np.arctan2(np.linalg.norm(d[..., :3], axis=-1), np.abs(d[..., 3])) * RAD


@dataclass(frozen=True)
class QuatRun:
    """An ErrorRun with the quaternions behind it.

    Attributes
    ----------
    run : ErrorRun
        With measured_dps.
    q_clean, q_disturbed : ndarray, shape (..., n_updates + 1, 4)
        attitude.integrate of the true and of the measured rates.
    rotation_error_deg : ndarray, shape (..., n_updates + 1)
        (T1).
    """

    run: ErrorRun
    q_clean: np.ndarray
    q_disturbed: np.ndarray
    rotation_error_deg: np.ndarray


def quaternion_run(gyro: "str | GyroSpec | Mapping", profile_dps: np.ndarray,
                   accel_ms2: float = 0.0, fs_hz: float = DEFAULT_FS_HZ,
                   sources: ErrorSources = ErrorSources(),
                   conventions: Conventions = Conventions(),
                   minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                   coning: bool = True, seed: int = 0) -> QuatRun:
    """experiment.simulate, then the quaternion histories from the same rates.

    experiment.simulate returns Euler angles only; the quaternions are recomputed by
    attitude.integrate from the true rates and from the run's measured rates (deg/s back to
    rad: equal to simulate's own to rounding, checked in tests/test_three_axes.py).

    Parameters
    ----------
    profile_dps : ndarray, shape (..., n_samples, 3)
    Others as in experiment.simulate.
    """
    spec = resolve_gyro(gyro)
    prof = np.asarray(profile_dps, dtype=float)
    run = experiment.simulate(spec, prof, accel_ms2, fs_hz, sources, conventions, minor_steps,
                              order, coning, seed, keep_measured=True)
    dt = 1.0 / fs_hz
    qc = attitude.integrate(prof * DEG * dt, minor_steps, order, coning)
    qd = attitude.integrate(run.measured_dps * DEG * dt, minor_steps, order, coning)
    return QuatRun(run, qc, qd, rotation_error_deg(qc, qd))


def excited_final_errors(gyro: "str | GyroSpec | Mapping", rates_dps: Sequence[float],
                         axis: int, duration_s: float = 10.0, accel_ms2: float = 10.0,
                         fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
                         n_realisations: int = 1, seed: int = 0,
                         chunk_size: int = DEFAULT_CHUNK,
                         conventions: Conventions = Conventions(),
                         minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                         coning: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
    """Final error of the excited channel for a rate on one axis.

    Parameters
    ----------
    rates_dps : sequence of float, length n_rates
    axis : int
        The excited axis and channel (0 roll, 1 pitch, 2 yaw).
    n_realisations : int
        Noise realisations when sources.noise is on (statistics.simulate_ensemble, seeded
        with ``seed``, chunked); one run otherwise.

    Returns
    -------
    final_deg : ndarray, shape (n_realisations or 1, n_rates)
        error_deg[..., -1, axis].
    rotation_deg : ndarray, shape (1, n_rates), or None
        Final rotation-angle error (T1) of the noise-free run; None when noise is on.
    """
    axis = _check_axis(axis)
    prof = axis_profile(rates_dps, axis, duration_s, fs_hz)
    kw = dict(conventions=conventions, minor_steps=minor_steps, order=order, coning=coning)
    if sources.noise:
        final = simulate_ensemble(gyro, prof, n_realisations, accel_ms2, fs_hz, sources, seed,
                                  chunk_size, reduce=lambda r: r.error_deg[..., -1, axis], **kw)
        return final, None
    qr = quaternion_run(gyro, prof, accel_ms2, fs_hz, sources, seed=seed, **kw)
    return qr.run.error_deg[None, :, -1, axis], qr.rotation_error_deg[None, :, -1]


@dataclass(frozen=True)
class AxisComparison:
    """One gyro: final excited-channel errors for every axis, source set and rate.

    Attributes
    ----------
    gyro : str
    rates_dps : ndarray, shape (n_rates,)
    final_deg : dict source -> ndarray, shape (n_realisations or 1, n_rates, 3)
        Last axis: the excited axis (roll, pitch, yaw); value: that channel's final error.
    rotation_deg : dict source -> ndarray, shape (n_rates, 3)
        Final rotation-angle error (T1), noise-free source sets only.
    expected_deg : dict source -> ndarray, shape (n_rates,)
        Closed-form level, the same for every axis: |first order (T3)| for the deterministic
        terms, combined in quadrature with the noise std (closed_form.noise_angle_std_deg).
    settings : dict
    """

    gyro: str
    rates_dps: np.ndarray
    final_deg: dict
    rotation_deg: dict
    expected_deg: dict
    settings: dict = field(default_factory=dict)

    def level_deg(self, source: str) -> np.ndarray:
        """Root mean square over realisations of the final error, shape (n_rates, 3) (= |error|
        for a deterministic source set)."""
        f = self.final_deg[source]
        return np.sqrt(np.mean(f * f, axis=0))

    def ratio(self, source: str) -> np.ndarray:
        """max over axes / min over axes of level_deg, shape (n_rates,); nan where all are 0."""
        lev = self.level_deg(source)
        hi, lo = lev.max(axis=-1), lev.min(axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(hi == 0, np.nan, hi / lo)

    def rate_index(self, rate_dps: float) -> int:
        i = np.flatnonzero(np.isclose(self.rates_dps, rate_dps, rtol=0, atol=1e-9))
        if i.size == 0:
            raise ValueError(f"rate_dps: {rate_dps!r} is not one of {list(self.rates_dps)}")
        return int(i[0])


def _expected_level(spec, rate, duration_s, accel_ms2, fs_hz, src, conventions) -> float:
    det = closed_form.first_order_error_deg(spec, rate, accel_ms2, duration_s, src, conventions)
    sig = 0.0
    if src.noise:
        sig = closed_form.noise_angle_std_deg(spec, duration_s, fs_hz, conventions,
                                              scale_factor=src.scale_factor)
    return float(np.hypot(det, sig))


def compare_axes(gyro: "str | GyroSpec | Mapping",
                 rates_dps: Sequence[float] = DEFAULT_RATES_DPS,
                 sources: Sequence[str] = tuple(SOURCES), duration_s: float = 10.0,
                 accel_ms2: float = 10.0, fs_hz: float = DEFAULT_FS_HZ,
                 n_realisations: int = 200, seed: int = 0, chunk_size: int = DEFAULT_CHUNK,
                 conventions: Conventions = Conventions(),
                 minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                 coning: bool = True) -> AxisComparison:
    """Final excited-channel error for the rate on roll, on pitch and on yaw, per source set.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
    rates_dps : sequence of float
        Constant rates applied on the excited axis, deg/s.
    sources : sequence of str
        Keys of SOURCES.
    duration_s, accel_ms2, fs_hz
        The paper's 10 s and a_r = 10 m/s^2 by default.
    n_realisations : int
        For the source sets with noise on: the level is the rms over this many realisations
        (with noise of std comparable to the deterministic error, as for the FOG, one
        realisation per axis would make the ratio a random number). The same seed for every
        axis and source set (the "noise" and "all" runs share their noise, as in
        experiment.source_breakdown).
    """
    spec = resolve_gyro(gyro)
    rates = _check_rates(rates_dps)
    keys = _check_sources(sources)
    kw = dict(conventions=conventions, minor_steps=minor_steps, order=order, coning=coning)
    final, rot, expected = {}, {}, {}
    for key in keys:
        src = SOURCES[key]
        per_axis = [excited_final_errors(spec, rates, ax, duration_s, accel_ms2, fs_hz, src,
                                         n_realisations, seed, chunk_size, **kw)
                    for ax in range(3)]
        final[key] = np.stack([f for f, _ in per_axis], axis=-1)
        if not src.noise:
            rot[key] = np.stack([r[0] for _, r in per_axis], axis=-1)
        expected[key] = np.array([_expected_level(spec, r, duration_s, accel_ms2, fs_hz, src,
                                                  conventions) for r in rates])
    settings = dict(gyro=spec.name, duration_s=duration_s, accel_ms2=accel_ms2, fs_hz=fs_hz,
                    n_realisations=n_realisations, seed=seed, chunk_size=chunk_size, **kw)
    return AxisComparison(spec.name, rates, final, rot, expected, settings)


def max_ratio(comparisons: Mapping[str, AxisComparison], source: str = "all",
              rate_dps: float = 10.0) -> tuple[float, str]:
    """Largest over gyros of (max over axes / min over axes) of the level, and its gyro.

    three_axes.max_ratio is max_ratio(comparisons, "all", 10.0)[0].
    """
    best, who = -np.inf, ""
    for name, c in comparisons.items():
        r = float(c.ratio(source)[c.rate_index(rate_dps)])
        if np.isfinite(r) and r > best:
            best, who = r, name
        elif np.isinf(r):
            return float("inf"), name
    if not who:
        raise ValueError(f"comparisons: no finite ratio for source {source!r} at {rate_dps} deg/s")
    return best, who


# --------------------------------------------------------------------------- time histories

@dataclass(frozen=True)
class AxisHistories:
    """Excited-channel error vs time for the rate on each axis (one gyro, one rate).

    Attributes
    ----------
    gyro : str
    rate_dps : float
    t_s : ndarray, shape (n_times,)
    excited_deg : ndarray, shape (3, n_times)
        Row a: the error of channel a in the run with the rate on axis a.
    rotation_deg : ndarray, shape (3, n_times)
        Rotation-angle error (T1) of the same runs.
    closed_form_deg : ndarray, shape (n_times,)
        First-order closed form (T3), the same for every axis.
    """

    gyro: str
    rate_dps: float
    t_s: np.ndarray
    excited_deg: np.ndarray
    rotation_deg: np.ndarray
    closed_form_deg: np.ndarray

    def ratio_at(self, t_s: float) -> float:
        """max over axes / min over axes of |excited error| at the update time nearest t_s."""
        i = int(np.argmin(np.abs(self.t_s - t_s)))
        lev = np.abs(self.excited_deg[:, i])
        return float(lev.max() / lev.min()) if lev.min() > 0 else float("inf")


def axis_histories(gyro: "str | GyroSpec | Mapping", rate_dps: float = 10.0,
                   duration_s: float = 10.0, accel_ms2: float = 10.0,
                   fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = SOURCES["no_noise"],
                   seed: int = 0, conventions: Conventions = Conventions(),
                   minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                   coning: bool = True) -> AxisHistories:
    """The three single-axis runs of one rate, kept over time (default: every term but noise).

    When the comparison is read matters: the Euler pitch angle folds back at 90 deg (arcsin), so
    the pitch channel's error shrinks, changes sign and grows again while the clean and the
    disturbed attitudes pass 90 deg pitch at different times.
    """
    spec = resolve_gyro(gyro)
    r = float(_check_rates([rate_dps])[0])
    kw = dict(conventions=conventions, minor_steps=minor_steps, order=order, coning=coning,
              seed=seed)
    exc, rot, t = [], [], None
    for ax in range(3):
        qr = quaternion_run(spec, axis_profile([r], ax, duration_s, fs_hz), accel_ms2, fs_hz,
                            sources, **kw)
        exc.append(qr.run.error_deg[0, :, ax])
        rot.append(qr.rotation_error_deg[0])
        t = qr.run.t_s
    closed = closed_form.first_order_error_deg(spec, r, accel_ms2, t, sources, conventions)
    return AxisHistories(spec.name, r, t, np.array(exc), np.array(rot), np.asarray(closed))


# --------------------------------------------------------------------------- gimbal lock

@dataclass(frozen=True)
class GimbalStudy:
    """Pitch-axis runs through (or up to) 90 deg pitch.

    Attributes
    ----------
    gyro : str
    rates_dps : ndarray, shape (n_rates,)
    pitch : QuatRun
        Batch shape (n_rates,): each rate on the pitch axis, from the identity attitude.
    """

    gyro: str
    rates_dps: np.ndarray
    pitch: QuatRun

    @property
    def t_s(self) -> np.ndarray:
        return self.pitch.run.t_s


def gimbal_study(gyro: "str | GyroSpec | Mapping", rates_dps: Sequence[float] = GIMBAL_RATES_DPS,
                 duration_s: float = 10.0, accel_ms2: float = 10.0,
                 fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
                 seed: int = 0, conventions: Conventions = Conventions(),
                 minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                 coning: bool = True) -> GimbalStudy:
    """Constant pitch rates that reach or cross 90 deg pitch, with quaternions (one run each)."""
    spec = resolve_gyro(gyro)
    rates = _check_rates(rates_dps)
    kw = dict(conventions=conventions, minor_steps=minor_steps, order=order, coning=coning,
              seed=seed)
    pitch = quaternion_run(spec, axis_profile(rates, 1, duration_s, fs_hz), accel_ms2, fs_hz,
                           sources, **kw)
    return GimbalStudy(spec.name, rates, pitch)


# --------------------------------------------------------------------------- rows and text

def _rate_tag(r: float) -> str:
    return f"{r:g}dps"


def axes_rows(comparisons: Mapping[str, AxisComparison], prefix: str = "three_axes",
              headline_rate_dps: float = 10.0) -> list[dict]:
    """Rows (quantity, value, unit) for results/three_axes.csv.

    Per gyro g, source set s, rate R (tag "10dps"), axis a:
      <g>.<s>.<R>.<a>            final excited-channel error, first realisation (deg)
      <g>.<s>.<R>.<a>.rms        rms over the realisations (noisy source sets)
      <g>.<s>.<R>.<a>.rotation   final rotation-angle error (noise-free source sets)
      <g>.<s>.<R>.ratio          max / min over axes of the level (omitted when all are 0)
      <g>.<s>.<R>.rotation_ratio max / min over axes of the rotation-angle error
      <g>.<s>.<R>.closed_form    closed-form level, the same on every axis (T3)
    Once: max_ratio (source "all" at headline_rate_dps: the quantity comparison.py reads),
    max_ratio_no_noise, max_ratio_<R> for the other rates, n_realisations.
    """
    rows: list[dict] = []
    n_real = None
    for name, c in comparisons.items():
        g = f"{prefix}.{name.lower()}"
        for s, f in c.final_deg.items():
            lev = c.level_deg(s)
            ratio = c.ratio(s)
            for i, r in enumerate(c.rates_dps):
                p = f"{g}.{s}.{_rate_tag(r)}"
                for a, an in enumerate(AXIS_NAMES):
                    rows.append(dict(quantity=f"{p}.{an}", value=float(f[0, i, a]), unit="deg"))
                    if f.shape[0] > 1:
                        rows.append(dict(quantity=f"{p}.{an}.rms", value=float(lev[i, a]),
                                         unit="deg"))
                        n_real = f.shape[0]
                    if s in c.rotation_deg:
                        rows.append(dict(quantity=f"{p}.{an}.rotation",
                                         value=float(c.rotation_deg[s][i, a]), unit="deg"))
                if np.isfinite(ratio[i]):
                    rows.append(dict(quantity=f"{p}.ratio", value=float(ratio[i]), unit="1"))
                if s in c.rotation_deg:
                    rot = c.rotation_deg[s][i]
                    if rot.max() > 0:
                        rows.append(dict(quantity=f"{p}.rotation_ratio",
                                         value=float(rot.max() / rot.min()), unit="1"))
                rows.append(dict(quantity=f"{p}.closed_form", value=float(c.expected_deg[s][i]),
                                 unit="deg"))
    first = next(iter(comparisons.values()))
    rows.append(dict(quantity=f"{prefix}.max_ratio",
                     value=max_ratio(comparisons, "all", headline_rate_dps)[0], unit="1"))
    if "no_noise" in first.final_deg:
        rows.append(dict(quantity=f"{prefix}.max_ratio_no_noise",
                         value=max_ratio(comparisons, "no_noise", headline_rate_dps)[0],
                         unit="1"))
    for r in first.rates_dps:
        if not np.isclose(r, headline_rate_dps):
            rows.append(dict(quantity=f"{prefix}.max_ratio_{_rate_tag(r)}",
                             value=max_ratio(comparisons, "all", r)[0], unit="1"))
    if n_real is not None:
        rows.append(dict(quantity=f"{prefix}.n_realisations", value=n_real,
                         unit="realisations"))
    return rows


def history_rows(histories: Mapping[str, AxisHistories],
                 times_s: Sequence[float] = (2.0, 4.0, 6.0, 8.0, 10.0),
                 prefix: str = "three_axes.history") -> list[dict]:
    """ratio_at each time, per gyro g (tag "<g>.<R>.ratio_<t>s"), and the largest over time."""
    rows: list[dict] = []
    for name, h in histories.items():
        p = f"{prefix}.{name.lower()}.{_rate_tag(h.rate_dps)}"
        for t in times_s:
            rows.append(dict(quantity=f"{p}.ratio_{t:g}s", value=h.ratio_at(t), unit="1"))
    return rows


def gimbal_rows(studies: Mapping[str, GimbalStudy], prefix: str = "three_axes.gimbal") -> list[dict]:
    """Rows for the gimbal-lock runs, per gyro g and pitch rate R (tag "pitch10dps").

    max_abs_<c>_error (c = roll, pitch, yaw) and max_step_<c>_error (largest change between two
    successive updates) of the Euler errors; max_rotation_error, final_rotation_error and
    max_step_rotation_error of eps (T1); clean_final_pitch, deg.
    """
    rows: list[dict] = []
    for name, st in studies.items():
        for i, r in enumerate(st.rates_dps):
            p = f"{prefix}.{name.lower()}.pitch{_rate_tag(r)}"
            e = st.pitch.run.error_deg[i]
            rot = st.pitch.rotation_error_deg[i]
            for a, an in enumerate(AXIS_NAMES):
                rows.append(dict(quantity=f"{p}.max_abs_{an}_error",
                                 value=float(np.abs(e[:, a]).max()), unit="deg"))
            for a, an in enumerate(AXIS_NAMES):
                rows.append(dict(quantity=f"{p}.max_step_{an}_error",
                                 value=float(np.abs(np.diff(e[:, a])).max()), unit="deg"))
            rows += [dict(quantity=f"{p}.max_rotation_error", value=float(rot.max()), unit="deg"),
                     dict(quantity=f"{p}.final_rotation_error", value=float(rot[-1]), unit="deg"),
                     dict(quantity=f"{p}.max_step_rotation_error",
                          value=float(np.abs(np.diff(rot)).max()), unit="deg"),
                     dict(quantity=f"{p}.clean_final_pitch",
                          value=float(st.pitch.run.clean_deg[i, -1, 1]), unit="deg")]
    return rows


def three_axes_markdown(rows: Sequence[Mapping], gyros: Sequence[str],
                        headline_rate_dps: float = 10.0, duration_s: float = 10.0,
                        prefix: str = "three_axes") -> str:
    """The "what we see" text, computed from axes_rows + gimbal_rows."""
    v = {r["quantity"]: float(r["value"]) for r in rows}
    R = _rate_tag(headline_rate_dps)
    lines = []
    mr = v[f"{prefix}.max_ratio"]
    verdict = ("holds" if mr <= HOLDS_RATIO else "holds only partly" if mr <= PARTLY_RATIO
               else "does not hold")
    worst, worst_g = -1.0, None
    for g in gyros:
        p = f"{prefix}.{g.lower()}.all.{R}"
        key = "rms" if f"{p}.roll.rms" in v else None
        lev = [v[f"{p}.{a}.rms"] if key else abs(v[f"{p}.{a}"]) for a in AXIS_NAMES]
        ratio = v[f"{p}.ratio"]
        if ratio > worst:
            worst, worst_g = ratio, g
        big = AXIS_NAMES[int(np.argmax(lev))]
        small = AXIS_NAMES[int(np.argmin(lev))]
        nn = f"{prefix}.{g.lower()}.no_noise.{R}"
        extra = ""
        if f"{nn}.ratio" in v:
            rot = [v[f"{nn}.{a}.rotation"] for a in AXIS_NAMES]
            extra = (f" Noise-free, the Euler channels give ratio {v[f'{nn}.ratio']:.3g}, while "
                     f"the rotation-angle error is {rot[0]:.4g} / {rot[1]:.4g} / {rot[2]:.4g} deg "
                     f"(ratio {v.get(f'{nn}.rotation_ratio', float('nan')):.6g}).")
        lines.append(
            f"- **{g}**, all errors, {headline_rate_dps:g} deg/s for {duration_s:g} s: final "
            f"excited-channel error " + ("(rms over realisations) " if key else "")
            + f"roll {lev[0]:.4g}, pitch {lev[1]:.4g}, yaw {lev[2]:.4g} deg (closed form "
            f"{v[f'{p}.closed_form']:.4g} deg); largest / smallest = {ratio:.3g} ({big} / "
            f"{small})." + extra)
    rates = sorted({float(q.split(".max_ratio_")[1][:-3]) for q in v
                    if q.startswith(f"{prefix}.max_ratio_") and q.endswith("dps")})
    other = "; ".join(f"{v[f'{prefix}.max_ratio_{_rate_tag(r)}']:.3g} at {r:g} deg/s"
                      for r in rates)
    lines.append(
        f"The largest ratio over the three gyros is **{mr:.3g}** ({worst_g}) at "
        f"{headline_rate_dps:g} deg/s" + (f" ({other})" if other else "")
        + f": by the rule of the comparison table (holds <= {HOLDS_RATIO:g}, partly <= "
        f"{PARTLY_RATIO:g}) the paper's \"approximately the same for the three attitude axes\" "
        f"**{verdict}** under these conditions.")
    rot_equal = all(abs(v[q] - 1.0) <= 1e-6 for q in v
                    if q.startswith(prefix + ".") and q.endswith(".rotation_ratio"))
    turned = headline_rate_dps * duration_s
    if turned >= 90.0:
        lines.append(f"At {headline_rate_dps:g} deg/s the pitch run turns {turned:g} deg in "
                     f"{duration_s:g} s, through 90 deg pitch, where the Euler pitch angle "
                     "(an arcsine) folds back.")
    hp = f"{prefix}.history"
    for g in gyros:
        qs = sorted((q for q in v if q.startswith(f"{hp}.{g.lower()}.") and ".ratio_" in q),
                    key=lambda q: float(q.rsplit("_", 1)[1][:-1]))
        if not qs or max(v[q] for q in qs) <= HOLDS_RATIO:
            continue
        rate = float(qs[0].split(".")[3][:-3])
        t_of = {q: float(q.rsplit("_", 1)[1][:-1]) for q in qs}
        q_max = max(qs, key=lambda q: v[q])
        b = v.get(f"{prefix}.{g.lower()}.bias.{R}.closed_form")
        why = (f" (its bias, {b / turned:.2g} of the rate, acts on all three gyros, so no run is "
               "a rotation about one axis and the Euler channels couple)"
               if b is not None and turned > 0 else "")
        lines.append(
            f"The {g} ratio depends on when it is read: noise-free at {rate:g} deg/s it is "
            + ", ".join(f"{v[q]:.3g} at {t_of[q]:g} s" for q in qs)
            + f". It grows with the size of the error{why}, and is largest at {t_of[q_max]:g} s "
            f"({rate * t_of[q_max]:g} deg of clean pitch, near the fold, which the disturbed "
            "attitude reaches at another time than the clean one): the verdict above is that of "
            f"the paper's {duration_s:g} s, not of any time.")
    if any(q.endswith(".rotation_ratio") for q in v):
        lines.append(
            "The rotation-angle error of the noise-free runs is "
            + ("the same for the three axes (every rotation_ratio within 1e-6 of 1), as the "
               "symmetry of the gyro model requires: the differences between the Euler channels "
               "belong to the Euler representation, not to the attitude."
               if rot_equal else "**not** the same for the three axes (a rotation_ratio "
               "differs from 1 by more than 1e-6)."))
    gp = f"{prefix}.gimbal"
    for g in gyros:
        tags = sorted({q.split(".")[3] for q in v if q.startswith(f"{gp}.{g.lower()}.")},
                      key=lambda s: float(s[len("pitch"):-3]))
        parts = []
        for t in tags:
            p = f"{gp}.{g.lower()}.{t}"
            parts.append(
                f"at {t[len('pitch'):-3]} deg/s on pitch (clean pitch at the end "
                f"{v[f'{p}.clean_final_pitch']:.4g} deg) the roll and yaw errors reach "
                f"{v[f'{p}.max_abs_roll_error']:.4g} and {v[f'{p}.max_abs_yaw_error']:.4g} deg "
                f"(largest jump between two updates {v[f'{p}.max_step_roll_error']:.3g} deg), the "
                f"rotation-angle error at most {v[f'{p}.max_rotation_error']:.3g} deg (largest "
                f"jump {v[f'{p}.max_step_rotation_error']:.2g} deg)")
        if parts:
            lines.append(f"- Gimbal lock, **{g}**: " + "; ".join(parts) + ".")
    runs = sorted({q.rsplit(".", 1)[0] for q in v if q.startswith(gp + ".")})
    if runs:
        blow = [max(v[f"{p}.max_abs_roll_error"], v[f"{p}.max_abs_yaw_error"])
                / v[f"{p}.max_rotation_error"] for p in runs]
        jump = [max(v[f"{p}.max_step_roll_error"], v[f"{p}.max_step_yaw_error"])
                / v[f"{p}.max_step_rotation_error"] for p in runs]
        lines.append(
            f"Over these {len(runs)} runs the larger of the roll and yaw errors exceeds the "
            f"largest rotation-angle error by a factor {min(blow):.3g} to {max(blow):.3g}, and "
            f"their largest jump between two updates exceeds the rotation-angle error's by a "
            f"factor {min(jump):.3g} to {max(jump):.3g}"
            + (": near 90 deg pitch the Euler roll and yaw errors blow up although the attitude "
               "error stays smooth and small, the singularity of the Euler angles (gimbal "
               "lock), not an error of the attitude." if min(blow) > 3 and min(jump) > 3
               else "."))
    return "\n".join(lines)


# --------------------------------------------------------------------------- figures



def _axis_colours():
    from .plotting import OKABE_ITO
    return {"roll": OKABE_ITO["orange"], "pitch": OKABE_ITO["sky"], "yaw": OKABE_ITO["purple"]}


def plot_axes_comparison(comparisons: Mapping[str, AxisComparison],
                         sources: Sequence[str] = ("bias", "accel", "noise", "scale_factor",
                                                   "all"),
                         title: str | None = None):
    """Grouped bars of the final excited-channel error (level) per source set and axis.

    One row of bars per rate, one column per gyro (each on its own log scale: the gyros differ
    by orders of magnitude). The black tick over each group is the closed-form level (T3), the
    same for every axis. Zero errors (no acceleration sensitivity) are written as "0" (no bar on
    a log scale). Last row: each level divided by the closed form, linear scale, to show the
    differences between the axes that the log scale hides.
    """
    from .plotting import plt

    cols = _axis_colours()
    names = list(comparisons)
    rates = next(iter(comparisons.values())).rates_dps
    nrow = len(rates) + 1
    fig, axes = plt.subplots(nrow, len(names), figsize=(4.3 * len(names), 2.9 * nrow),
                             squeeze=False)
    w = 0.26
    markers = "osD^v"
    for j, name in enumerate(names):
        c = comparisons[name]
        srcs = [s for s in sources if s in c.final_deg]
        x = np.arange(len(srcs))
        labels = [SOURCE_LABELS[s].replace(" only", "\nonly") for s in srcs]
        first = j == 0
        for i, r in enumerate(c.rates_dps):
            ax = axes[i, j]
            positive = []
            for a, an in enumerate(AXIS_NAMES):
                lev = np.array([c.level_deg(s)[i, a] for s in srcs])
                positive.append(lev[lev > 0])
                ax.bar(x + (a - 1) * w, np.where(lev > 0, lev, np.nan), w, color=cols[an],
                       label=f"rate on {an}, {an} error" if (i == 0 and first) else None)
            exp = np.array([c.expected_deg[s][i] for s in srcs])
            ax.hlines(np.where(exp > 0, exp, np.nan), x - 1.6 * w, x + 1.6 * w, color="black",
                      lw=1.2, label=("closed form (first order; noise: std)"
                                     if (i == 0 and first) else None))
            ax.set_yscale("log")
            allpos = np.concatenate(positive)
            lo, hi = allpos.min(), allpos.max()
            ax.set_ylim(lo / 4, hi * 3)
            for k, s in enumerate(srcs):
                if np.all(c.level_deg(s)[i] == 0):
                    ax.text(x[k], lo / 2, "0\n(S = 0)", ha="center", va="center", fontsize=7)
            ax.set_xticks(x, labels, fontsize=7.5)
            ax.set_ylabel("|final error| [deg]")
            ax.set_title(f"{name}, {r:g} deg/s for {c.settings['duration_s']:g} s", loc="left")
        ax = axes[-1, j]
        n_real = c.final_deg["noise"].shape[0] if "noise" in c.final_deg else 1
        if "noise" in srcs and n_real > 1:
            # rms of n zero-mean normal values / sigma ~ sqrt(chi2_n / n)
            k = srcs.index("noise")
            lo_b, hi_b = (float(np.sqrt(stats.chi2.ppf(q, n_real) / n_real))
                          for q in (0.025, 0.975))
            ax.fill_between([k - 1.6 * w, k + 1.6 * w], lo_b, hi_b, color="0.85", lw=0,
                            label=(f"95 % sampling interval ({n_real} realisations)"
                                   if first else None))
        for i, r in enumerate(c.rates_dps):
            for a, an in enumerate(AXIS_NAMES):
                rel = np.array([c.level_deg(s)[i, a] / c.expected_deg[s][i]
                                if c.expected_deg[s][i] > 0 else np.nan for s in srcs])
                ax.plot(x + (a - 1) * w, rel, ls="none", marker=markers[i % len(markers)],
                        ms=5, color=cols[an], markeredgecolor="black", markeredgewidth=0.4,
                        label=(f"{r:g} deg/s" if (a == 0 and first) else None))
        ax.axhline(1.0, color="black", lw=0.8)
        ax.set_xticks(x, labels, fontsize=7.5)
        ax.set_ylabel("level / closed form")
        ax.set_title(f"{name}: each axis relative to the closed form", loc="left")
    handles, labs = [], []
    for ax in axes.flat:
        h, l = ax.get_legend_handles_labels()
        handles += h
        labs += l
    # the rate markers appear in grey in the legend (their colour is the axis)
    proxies = []
    for h, l in zip(handles, labs):
        if l.endswith("deg/s"):
            p, = axes[0, 0].plot([], [], ls="none", marker=h.get_marker(), ms=5, color="0.6",
                                 markeredgecolor="black", markeredgewidth=0.4)
            proxies.append(p)
        else:
            proxies.append(h)
    top = 0.93 if title else 0.97
    fig.legend(proxies, labs, loc="upper center", ncol=4, bbox_to_anchor=(0.5, top + 0.01))
    if title:
        fig.suptitle(title, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, top - 0.02))
    return fig


def plot_axis_histories(histories: Mapping[str, AxisHistories], title: str | None = None):
    """|Excited-channel error| vs time for the rate on each axis, one panel per gyro (log).

    With the rotation-angle error of the three runs (black; they coincide, (T2)) and the
    first-order closed form (dashed).
    """
    from .plotting import plt

    cols = _axis_colours()
    names = list(histories)
    fig, axes = plt.subplots(1, len(names), figsize=(4.4 * len(names), 3.7), squeeze=False)
    for ax, name in zip(axes[0], names):
        h = histories[name]
        m = h.t_s > 0
        for a, an in enumerate(AXIS_NAMES):
            ax.semilogy(h.t_s[m], np.abs(h.excited_deg[a, m]), color=cols[an],
                        lw=2.2 if a == 0 else 1.1,
                        label=f"rate on {an}: |{an} error|" if name == names[0] else None)
        ax.semilogy(h.t_s[m], h.rotation_deg[1, m], color="black", lw=1.0,
                    label="rotation-angle error (all three runs)" if name == names[0] else None)
        ax.semilogy(h.t_s[m], np.abs(h.closed_form_deg[m]), color="black", lw=1.0, ls="--",
                    label="closed form (first order)" if name == names[0] else None)
        t90 = 90.0 / abs(h.rate_dps) if h.rate_dps else np.inf
        if t90 <= h.t_s[-1]:
            ax.axvline(t90, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("|error| [deg]")
        ax.set_title(f"{name}, {h.rate_dps:g} deg/s on one axis, no noise", loc="left")
        lo = np.abs(h.closed_form_deg[m]).min()
        ax.set_ylim(lo / 20, None)
    top = 0.86 if title else 0.9
    fig.legend(loc="upper center", ncol=5, bbox_to_anchor=(0.5, top + 0.02))
    if title:
        fig.suptitle(title, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, top - 0.04))
    return fig


def plot_gimbal_lock(studies: Mapping[str, GimbalStudy], title: str | None = None):
    """Euler-channel errors vs the rotation-angle error for pitch rates through 90 deg pitch.

    Top row: the clean Euler pitch angle. Then one row per gyro: |roll|, |pitch|, |yaw| Euler
    errors and the rotation-angle error eps (T1), log scale; the dotted line marks where the
    clean pitch reaches 90 deg. One column per pitch rate.
    """
    from .plotting import plt

    cols = _axis_colours()
    names = list(studies)
    first = next(iter(studies.values()))
    rates = first.rates_dps
    fig, axes = plt.subplots(len(names) + 1, len(rates), figsize=(5.0 * len(rates),
                                                                   1.9 + 2.5 * len(names)),
                             squeeze=False, sharex=True,
                             gridspec_kw=dict(height_ratios=[0.7] + [1.0] * len(names)))
    t = first.t_s
    for k, r in enumerate(rates):
        ax = axes[0, k]
        ax.plot(t, first.pitch.run.clean_deg[k, :, 1], color="0.4", lw=2.0,
                label="clean Euler pitch" if k == 0 else None)
        ax.plot(t, r * t, color="black", lw=0.8, ls="--",
                label="angle turned about the pitch axis" if k == 0 else None)
        ax.axhline(90, color="0.5", lw=0.8, ls=":")
        ax.set_ylabel("pitch [deg]")
        ax.set_title(f"rate {r:g} deg/s on the pitch axis: 90 deg at t = {90 / r:.3g} s",
                     loc="left")
        for i, name in enumerate(names):
            st = studies[name]
            ax = axes[i + 1, k]
            e = st.pitch.run.error_deg[k]
            m = t > 0
            for a, an in enumerate(AXIS_NAMES):
                # roll drawn wide under yaw: near 90 deg pitch the two coincide
                ax.semilogy(t[m], np.abs(e[m, a]), color=cols[an], lw=2.2 if a == 0 else 0.9,
                            label=f"|{an} error| (Euler)" if (i == 0 and k == 0) else None)
            ax.semilogy(t[m], st.pitch.rotation_error_deg[k, m], color="black", lw=1.6,
                        label="rotation-angle error (T1)" if (i == 0 and k == 0) else None)
            t90 = 90.0 / r
            if t90 <= t[-1]:
                ax.axvline(t90, color="0.5", lw=0.8, ls=":")
            ax.set_ylabel(f"{name}: |error| [deg]")
            ax.set_ylim(max(1e-9, np.abs(st.pitch.rotation_error_deg[k, m]).min() / 30), 400)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    top = 0.95 if title else 0.975
    fig.legend(loc="upper center", ncol=3, bbox_to_anchor=(0.5, top + 0.005))
    if title:
        fig.suptitle(title, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, top - 0.02))
    return fig
