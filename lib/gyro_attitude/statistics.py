"""Monte-Carlo statistics of the noise-only attitude error (issue 5).

The paper shows one noise realisation per gyro (Figs. 5-7, "noise only"); whether a curve is
typical needs the distribution. Here many seeded realisations of the experiment of Fig. 4 are
run with only the noise term nu of Eq. 1 switched on, vectorised over realisations (a leading
batch axis, no Python loop over them), in chunks of realisations so memory stays bounded, and
their spread is compared with the closed form.

Equations
---------
Noise-only angle error after t = n / fs (n samples of per-sample std sigma, rectangular
integration; closed_form.noise_angle_std_deg):

    e(t) ~ Normal(0, s(t)^2),   s(t) = sigma sqrt(t / fs)  (= N sqrt(t) under "sqrt_fs")     (S1)

Sample standard deviation S over n realisations (ddof = 1): (n - 1) S^2 / s^2 ~ chi^2_{n-1},
so S / s ~ chi_{n-1} / sqrt(n - 1) and its central interval at level 1 - a is

    [sqrt(chi2.ppf(a/2, n-1) / (n-1)),  sqrt(chi2.ppf(1 - a/2, n-1) / (n-1))]               (S2)

(n = 1000, 95 %: [0.956, 1.044]). Sample mean M ~ Normal(0, s^2 / n): |M| <= z_{1-a/2} s / sqrt(n)
at level 1 - a.                                                                              (S3)

Exceedance: P(|e| > k s) = 2 (1 - Phi(k)) (k = 3: 0.0027); the count of realisations beyond k s
is Binomial(n, p), its fraction given with the Clopper-Pearson interval.                    (S4)

Reproducibility: realisations run in chunks of ``chunk_size``; chunk j draws its noise from
numpy.random.default_rng(SeedSequence(seed).spawn(n_chunks)[j]). The same (seed, chunk_size,
n_realisations) give byte-identical results on every run; a different chunk_size gives other
(equally valid) realisations.

API
---
DEFAULT_CHUNK, DEFAULT_TIMES_S, DEFAULT_LEVEL
    Realisations per chunk (bounded memory), comparison times, interval level.
chunk_seeds(seed, n_realisations, chunk_size)
    The (start, stop, SeedSequence) of each chunk.
simulate_ensemble(gyro, profile_dps, n_realisations, ..., reduce=None)
    experiment.simulate for n_realisations copies of one profile, chunked; an ErrorRun with a
    leading batch axis, or whatever ``reduce`` keeps of each chunk, concatenated.
noise_ensemble(gyro, n_realisations=1000, duration_s=10, fs_hz=1000, rate_dps=0, ...)
    The noise-only ensemble (sources = ErrorSources.only("noise")), an ErrorRun batch.
Envelope, envelope(run, channel=0)
    Mean and std over realisations vs time, with the closed-form std (S1).
std_ratio_interval(n, level)
    Interval (S2) of S / s.
compare_closed_form(env, times_s, level)
    Empirical / closed-form std at given times, with (S2) and the mean bound (S3).
exceedance(values_deg, sigma_deg, k, level)
    Fraction of |values| > k sigma with its expected value and interval (S4).
NoiseStudy, noise_study(gyro, ...), noise_studies(gyros, ..., seed)
    Ensemble, envelope, comparison and exceedance of one gyro, keeping only small arrays; the
    same for several gyros, gyro i with seed + i (independent realisations per gyro).
noise_rows, noise_markdown
    results/noise_statistics.csv rows and the "what we see" text computed from them.
plot_envelopes
    One panel per gyro (envelopes vs the closed form) and a log-log panel of std vs time.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np
from scipy import stats

from . import closed_form, experiment
from .experiment import DEFAULT_FS_HZ, DEFAULT_MINOR_STEPS, ErrorRun
from .sensors import Conventions, ErrorSources, GyroSpec, _check_open_unit, resolve_gyro

__all__ = ["DEFAULT_CHUNK", "DEFAULT_TIMES_S", "DEFAULT_LEVEL", "chunk_seeds",
           "simulate_ensemble", "noise_ensemble", "Envelope", "envelope", "std_ratio_interval",
           "compare_closed_form", "exceedance", "NoiseStudy", "noise_study", "noise_studies",
           "noise_rows",
           "noise_markdown", "plot_envelopes", "CHANNEL_NAMES"]

# 20 realisations x 10,000 samples x 3 axes: 4.8 MB per float64 array inside simulate, against
# 240 MB per array for 1,000 at once. Measured on the 2-core reference machine (1,000 x 10 s
# noise-only runs): chunks of 10-20 take 4.1-4.8 s, of 100 7.9 s, of 500 14 s (cache effects).
DEFAULT_CHUNK = 20
DEFAULT_TIMES_S = (1.0, 5.0, 10.0)
DEFAULT_LEVEL = 0.95
CHANNEL_NAMES = ("roll", "pitch", "yaw")


def _check_count(name: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name}: must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _check_level(level) -> float:
    return _check_open_unit("level", level)


def chunk_seeds(seed: int, n_realisations: int,
                chunk_size: int = DEFAULT_CHUNK) -> list[tuple[int, int, np.random.SeedSequence]]:
    """The realisations of each chunk and its seed.

    Parameters
    ----------
    seed : int >= 0
    n_realisations, chunk_size : int >= 1

    Returns
    -------
    list of (start, stop, SeedSequence)
        Chunk j covers realisations start..stop-1 and draws from SeedSequence(seed).spawn(...)[j].
    """
    seed = _check_count("seed", seed, 0)
    n = _check_count("n_realisations", n_realisations)
    m = _check_count("chunk_size", chunk_size)
    starts = list(range(0, n, m))
    children = np.random.SeedSequence(seed).spawn(len(starts))
    return [(s, min(s + m, n), c) for s, c in zip(starts, children)]


def simulate_ensemble(gyro: "str | GyroSpec | Mapping", profile_dps: np.ndarray,
                      n_realisations: int, accel_ms2: float = 0.0,
                      fs_hz: float = DEFAULT_FS_HZ, sources: ErrorSources = ErrorSources(),
                      seed: int = 0, chunk_size: int = DEFAULT_CHUNK,
                      conventions: Conventions = Conventions(),
                      minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                      coning: bool = True,
                      reduce: Callable[[ErrorRun], "np.ndarray | tuple"] | None = None):
    """experiment.simulate on n_realisations noise realisations of one rate profile.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
    profile_dps : ndarray, shape (..., n_samples, 3)
        True body rates, deg/s; the same for every realisation (broadcast, not copied).
    n_realisations : int >= 1
    accel_ms2, fs_hz, sources, conventions, minor_steps, order, coning
        As in experiment.simulate.
    seed : int >= 0
        Root seed; see chunk_seeds.
    chunk_size : int >= 1
        Realisations simulated together (bounds memory).
    reduce : callable, optional
        Applied to each chunk's ErrorRun (batch shape (m, ...)); must return an ndarray or a
        tuple of ndarrays with leading axis m. The results are concatenated along that axis.

    Returns
    -------
    ErrorRun with batch shape (n_realisations, ...) when reduce is None; its clean_deg is a
    read-only broadcast view (the clean attitude is the same for every realisation). Otherwise
    the concatenated output of ``reduce``.
    """
    spec = resolve_gyro(gyro)
    prof = np.asarray(profile_dps, dtype=float)
    if prof.ndim < 2 or prof.shape[-1] != 3:
        raise ValueError(f"profile_dps: must have shape (..., n_samples, 3), got {prof.shape}")
    chunks = chunk_seeds(seed, n_realisations, chunk_size)
    n = chunks[-1][1]
    kw = dict(fs_hz=fs_hz, sources=sources, conventions=conventions, minor_steps=minor_steps,
              order=order, coning=coning)
    parts, first, dist, err = [], None, None, None
    for start, stop, ss in chunks:
        batch = np.broadcast_to(prof, (stop - start,) + prof.shape)
        run = experiment.simulate(spec, batch, accel_ms2, seed=np.random.default_rng(ss), **kw)
        if reduce is not None:
            out = reduce(run)
            parts.append(out if isinstance(out, tuple) else (out,))
            continue
        if first is None:
            first = run
            dist = np.empty((n,) + run.error_deg.shape[1:])
            err = np.empty_like(dist)
        dist[start:stop] = run.disturbed_deg
        err[start:stop] = run.error_deg
    if reduce is not None:
        cat = tuple(np.concatenate(p, axis=0) for p in zip(*parts))
        return cat if isinstance(out, tuple) else cat[0]
    settings = dict(first.settings, spec=spec, seed=int(seed), n_realisations=n,
                    chunk_size=int(chunk_size))
    clean = np.broadcast_to(first.clean_deg[0], dist.shape)
    return ErrorRun(first.t_s, clean, dist, err, None, settings)


def noise_ensemble(gyro: "str | GyroSpec | Mapping", n_realisations: int = 1000,
                   duration_s: float = 10.0, fs_hz: float = DEFAULT_FS_HZ,
                   rate_dps: "float | Sequence[float]" = 0.0, accel_ms2: float = 0.0,
                   seed: int = 0, chunk_size: int = DEFAULT_CHUNK,
                   conventions: Conventions = Conventions(),
                   minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                   coning: bool = True) -> ErrorRun:
    """n_realisations noise-only runs (ErrorSources.only("noise")) at a constant rate.

    Parameters
    ----------
    gyro : str, GyroSpec or mapping
    n_realisations : int >= 1
    duration_s, fs_hz : float
    rate_dps : float or array_like, shape (3,)
        Constant true rate (a scalar is on the roll axis), deg/s.
    accel_ms2 : float
        Irrelevant with the acceleration term off; kept for symmetry with simulate.
    seed, chunk_size
        See chunk_seeds. The keyword arguments of experiment.run_options (conventions,
        minor_steps, order, coning, seed) can be passed as ``**opts``.

    Returns
    -------
    ErrorRun, batch shape (n_realisations,): error_deg of shape (n_realisations, n_updates + 1, 3).
    """
    profile = experiment.constant_profile(rate_dps, duration_s, fs_hz)
    return simulate_ensemble(gyro, profile, n_realisations, accel_ms2, fs_hz,
                             ErrorSources.only("noise"), seed, chunk_size, conventions,
                             minor_steps, order, coning)


@dataclass(frozen=True)
class Envelope:
    """Ensemble statistics of one error channel vs time.

    Attributes
    ----------
    gyro : str
    channel : int
        0 roll, 1 pitch, 2 yaw.
    t_s, mean_deg, std_deg, closed_form_std_deg : ndarray, shape (n_times,)
        Update times; mean and sample std (ddof = 1) over realisations; the closed form (S1).
    n_realisations : int
    """

    gyro: str
    channel: int
    t_s: np.ndarray
    mean_deg: np.ndarray
    std_deg: np.ndarray
    closed_form_std_deg: np.ndarray
    n_realisations: int


def _spec_of(run: ErrorRun) -> GyroSpec:
    return run.settings.get("spec") or resolve_gyro(run.settings["gyro"])


def envelope(run: ErrorRun, channel: int = 0) -> Envelope:
    """Mean and std over realisations of one channel, with the closed-form std (S1).

    Parameters
    ----------
    run : ErrorRun
        Batch shape (n_realisations,), n_realisations >= 2, as from noise_ensemble.
    channel : int
        0 roll, 1 pitch, 2 yaw. The closed form is the noise law of that channel's own gyro:
        exact at zero rate, and for the rate axis when the rate is on one axis.

    Returns
    -------
    Envelope
    """
    if channel not in (0, 1, 2) or isinstance(channel, bool):
        raise ValueError(f"channel: must be 0, 1 or 2 (roll, pitch, yaw), got {channel!r}")
    e = np.asarray(run.error_deg)
    if e.ndim != 3 or e.shape[0] < 2:
        raise ValueError(f"run: needs a batch of >= 2 realisations, error_deg of shape "
                         f"(n_realisations, n_times, 3); got {e.shape}")
    x = e[..., channel]
    s = run.settings
    src = s["sources"]
    closed = closed_form.noise_angle_std_deg(_spec_of(run), run.t_s, s["fs_hz"],
                                             s["conventions"], scale_factor=src.scale_factor)
    if not src.noise:
        closed = np.zeros_like(closed)
    return Envelope(s["gyro"], int(channel), np.asarray(run.t_s), x.mean(axis=0),
                    x.std(axis=0, ddof=1), closed, int(x.shape[0]))


def std_ratio_interval(n: int, level: float = DEFAULT_LEVEL) -> tuple[float, float]:
    """Central interval of S / s for the sample std of n normal values, ddof = 1 (S2)."""
    n = _check_count("n", n, 2)
    a = 1.0 - _check_level(level)
    d = n - 1
    return (float(np.sqrt(stats.chi2.ppf(a / 2, d) / d)),
            float(np.sqrt(stats.chi2.ppf(1 - a / 2, d) / d)))


def _index_of(t_s: np.ndarray, t: float) -> int:
    t_s = np.asarray(t_s)
    if not (np.isfinite(t) and 0 < t <= t_s[-1] * (1 + 1e-12)):
        raise ValueError(f"times_s: {t!r} is outside (0, {t_s[-1]:g}] s")
    i = int(np.argmin(np.abs(t_s - t)))
    if abs(t_s[i] - t) > 1e-9 * max(1.0, t):
        step = t_s[1] - t_s[0] if t_s.size > 1 else float("nan")
        raise ValueError(f"times_s: {t!r} is not an attitude update time (every {step:g} s)")
    return i


def compare_closed_form(env: Envelope, times_s: Sequence[float] = DEFAULT_TIMES_S,
                        level: float = DEFAULT_LEVEL) -> list[dict]:
    """Empirical vs closed-form std at given times, with the intervals (S2) and (S3).

    Parameters
    ----------
    env : Envelope
    times_s : sequence of float
        Attitude update times in (0, t_end] (multiples of minor_steps / fs), else ValueError.
    level : float in (0, 1)

    Returns
    -------
    list of dict, one per time, with keys t_s, std_deg, closed_form_deg, ratio (empirical /
    closed form), ratio_lo, ratio_hi (S2), std_consistent (ratio inside them), mean_deg,
    mean_bound_deg (S3, from the closed-form std), mean_consistent.
    """
    lo, hi = std_ratio_interval(env.n_realisations, level)
    z = float(stats.norm.ppf(0.5 + level / 2))
    out = []
    for t in times_s:
        i = _index_of(env.t_s, float(t))
        c = float(env.closed_form_std_deg[i])
        s = float(env.std_deg[i])
        r = s / c if c > 0 else float("inf")
        m = float(env.mean_deg[i])
        mb = z * c / np.sqrt(env.n_realisations)
        out.append(dict(t_s=float(env.t_s[i]), std_deg=s, closed_form_deg=c, ratio=r,
                        ratio_lo=lo, ratio_hi=hi, std_consistent=bool(lo <= r <= hi),
                        mean_deg=m, mean_bound_deg=float(mb),
                        mean_consistent=bool(abs(m) <= mb)))
    return out


def exceedance(values_deg: np.ndarray, sigma_deg: float, k: float = 3.0,
               level: float = DEFAULT_LEVEL) -> dict:
    """How many |values| exceed k sigma, against the normal law (S4).

    Parameters
    ----------
    values_deg : ndarray, shape (n,)
        One value per realisation (e.g. the error at 10 s).
    sigma_deg : float > 0
        The closed-form std.
    k : float > 0

    Returns
    -------
    dict with keys k, n, count, fraction, expected (2 (1 - Phi(k))), fraction_lo, fraction_hi
    (Clopper-Pearson interval of the fraction), consistent (expected inside it).
    """
    v = np.asarray(values_deg, dtype=float).ravel()
    if v.size == 0 or not np.all(np.isfinite(v)):
        raise ValueError("values_deg: must be a non-empty finite array")
    if not (np.isfinite(sigma_deg) and sigma_deg > 0):
        raise ValueError(f"sigma_deg: must be > 0, got {sigma_deg!r}")
    if not (np.isfinite(k) and k > 0):
        raise ValueError(f"k: must be > 0, got {k!r}")
    a = 1.0 - _check_level(level)
    n, c = v.size, int(np.count_nonzero(np.abs(v) > k * sigma_deg))
    lo = 0.0 if c == 0 else float(stats.beta.ppf(a / 2, c, n - c + 1))
    hi = 1.0 if c == n else float(stats.beta.ppf(1 - a / 2, c + 1, n - c))
    p = float(2 * stats.norm.sf(k))
    return dict(k=float(k), n=n, count=c, fraction=c / n, expected=p, fraction_lo=lo,
                fraction_hi=hi, consistent=bool(lo <= p <= hi))


@dataclass(frozen=True)
class NoiseStudy:
    """What the noise notebook keeps of one gyro's ensemble (small arrays only).

    Attributes
    ----------
    envelope : Envelope
    comparison : list of dict
        compare_closed_form at the study's times.
    exceedance : dict
        At the last time, k = n_sigma_exceed.
    sample_deg : ndarray, shape (n_show, n_times)
        The first n_show realisations of the channel.
    final_deg : ndarray, shape (n_realisations,)
        The channel at the last time, every realisation.
    settings : dict
    """

    envelope: Envelope
    comparison: list
    exceedance: dict
    sample_deg: np.ndarray
    final_deg: np.ndarray
    settings: dict = field(default_factory=dict)


def noise_study(gyro: "str | GyroSpec | Mapping", n_realisations: int = 1000,
                duration_s: float = 10.0, fs_hz: float = DEFAULT_FS_HZ,
                rate_dps: float = 0.0, channel: int = 0,
                times_s: Sequence[float] = DEFAULT_TIMES_S, level: float = DEFAULT_LEVEL,
                n_sigma_exceed: float = 3.0, n_show: int = 5, seed: int = 0,
                chunk_size: int = DEFAULT_CHUNK, conventions: Conventions = Conventions(),
                minor_steps: int = DEFAULT_MINOR_STEPS, order: int | None = None,
                coning: bool = True) -> NoiseStudy:
    """noise_ensemble, envelope, compare_closed_form and exceedance for one gyro.

    The full ensemble (n_realisations x n_times x 3 per array) is dropped on return; only the
    envelope, n_show realisations and the final values are kept.
    """
    n_show = _check_count("n_show", n_show, 0)
    run = noise_ensemble(gyro, n_realisations, duration_s, fs_hz, rate_dps, 0.0, seed,
                         chunk_size, conventions, minor_steps, order, coning)
    env = envelope(run, channel)
    comp = compare_closed_form(env, times_s, level)
    final = np.array(run.error_deg[:, -1, channel])
    exc = exceedance(final, float(env.closed_form_std_deg[-1]), n_sigma_exceed, level)
    sample = np.array(run.error_deg[:n_show, :, channel])
    settings = {k: v for k, v in run.settings.items()}
    settings.update(duration_s=duration_s, rate_dps=rate_dps, level=level)
    return NoiseStudy(env, comp, exc, sample, final, settings)


def noise_studies(gyros: Sequence, seed: int = 0, **kwargs) -> dict[str, NoiseStudy]:
    """noise_study for each gyro, gyro i seeded with seed + i, keyed by the gyro's name.

    Distinct seeds make the gyros' checks independent: with one seed every gyro would see the
    same standard-normal draws, scaled, and the same ratios to the closed form.
    """
    seed = _check_count("seed", seed, 0)
    out = {}
    for i, g in enumerate(gyros):
        spec = resolve_gyro(g)
        out[spec.name] = noise_study(spec, seed=seed + i, **kwargs)
    return out


# --------------------------------------------------------------------------- results and text

def _tag(t: float) -> str:
    return f"{t:g}s"


def _untag(tag: str) -> str:
    return tag[:-1] + " s"


def noise_rows(studies: Mapping[str, NoiseStudy], prefix: str = "noise_statistics") -> list[dict]:
    """Rows (quantity, value, unit) for results/noise_statistics.csv.

    Per gyro g: std_<t>s, std_<t>s_closed_form, ratio_<t>s at each comparison time, ratio (the
    last time's ratio, the headline), mean_<T>s and mean_<T>s_bound (S3), exceed_<k>sigma_count
    and _fraction at the last time T. Once: n_realisations, ratio_lo / ratio_hi (S2), level,
    exceed_<k>sigma_expected (S4).
    """
    rows: list[dict] = []
    first = None
    for name, st in studies.items():
        p = f"{prefix}.{name.lower()}"
        for c in st.comparison:
            t = _tag(c["t_s"])
            rows += [dict(quantity=f"{p}.std_{t}", value=c["std_deg"], unit="deg"),
                     dict(quantity=f"{p}.std_{t}_closed_form", value=c["closed_form_deg"],
                          unit="deg"),
                     dict(quantity=f"{p}.ratio_{t}", value=c["ratio"], unit="1")]
        last = st.comparison[-1]
        t = _tag(last["t_s"])
        k = f"{st.exceedance['k']:g}sigma"
        rows += [dict(quantity=f"{p}.ratio", value=last["ratio"], unit="1"),
                 dict(quantity=f"{p}.mean_{t}", value=last["mean_deg"], unit="deg"),
                 dict(quantity=f"{p}.mean_{t}_bound", value=last["mean_bound_deg"], unit="deg"),
                 dict(quantity=f"{p}.exceed_{k}_count", value=st.exceedance["count"],
                      unit="realisations"),
                 dict(quantity=f"{p}.exceed_{k}_fraction", value=float(st.exceedance["fraction"]),
                      unit="1")]
        first = first or st
    if first is not None:
        k = f"{first.exceedance['k']:g}sigma"
        rows += [dict(quantity=f"{prefix}.n_realisations", value=first.envelope.n_realisations,
                      unit="realisations"),
                 dict(quantity=f"{prefix}.level", value=float(first.settings["level"]), unit="1"),
                 dict(quantity=f"{prefix}.ratio_lo", value=first.comparison[0]["ratio_lo"],
                      unit="1"),
                 dict(quantity=f"{prefix}.ratio_hi", value=first.comparison[0]["ratio_hi"],
                      unit="1"),
                 dict(quantity=f"{prefix}.exceed_{k}_expected",
                      value=float(first.exceedance["expected"]), unit="1")]
    return rows


def noise_markdown(rows: Sequence[Mapping], gyros: Sequence[str],
                   prefix: str = "noise_statistics") -> str:
    """The "what we see" text, computed from noise_rows (the numbers in the CSV).

    Parameters
    ----------
    rows : sequence of dict
        As from noise_rows.
    gyros : sequence of str
        Gyro names in display order (keys of the studies).
    """
    v = {r["quantity"]: float(r["value"]) for r in rows}
    n = int(v[f"{prefix}.n_realisations"])
    lo, hi = v[f"{prefix}.ratio_lo"], v[f"{prefix}.ratio_hi"]
    lev = v[f"{prefix}.level"]
    exp_key = next(q for q in v if q.startswith(f"{prefix}.exceed_") and q.endswith("_expected"))
    k = exp_key[len(f"{prefix}.exceed_"):-len("_expected")]
    times = sorted({q.split(".std_")[1][:-len("_closed_form")] for q in v
                    if ".std_" in q and q.endswith("_closed_form")},
                   key=lambda s: float(s[:-1]))
    last = times[-1]
    lines = [f"With {n} realisations the sample std of a normal error lies within "
             f"[{lo:.3f}, {hi:.3f}] x its true value at the {lev:.0%} level (chi distribution "
             f"with {n - 1} degrees of freedom)."]
    n_out, n_tot = 0, 0
    for g in gyros:
        p = f"{prefix}.{g.lower()}"
        ratios = [v[f"{p}.ratio_{t}"] for t in times]
        inside = [lo <= r <= hi for r in ratios]
        n_out += inside.count(False)
        n_tot += len(inside)
        m, mb = v[f"{p}.mean_{last}"], v[f"{p}.mean_{last}_bound"]
        cnt = int(v[f"{p}.exceed_{k}_count"])
        frac = v[f"{p}.exceed_{k}_fraction"]
        expected = v[exp_key]
        lines.append(
            f"- **{g}**: std at {_untag(last)} = {v[f'{p}.std_{last}']:.4g} deg against "
            f"N sqrt(t) = {v[f'{p}.std_{last}_closed_form']:.4g} deg; ratio empirical / closed "
            "form " + ", ".join(f"{r:.3f} at {_untag(t)}" for r, t in zip(ratios, times))
            + (" (all inside the interval)" if all(inside) else
               f" (**{inside.count(False)} outside the interval**)")
            + f". Mean at {_untag(last)} = {m:.3g} deg, "
            + ("within" if abs(m) <= mb else "**outside**")
            + f" +-{mb:.3g} deg ({lev:.0%} bound for a zero-mean error). "
            f"{cnt} of {n} realisations ({frac:.2%}) end beyond {k.replace('sigma', ' sigma')}, "
            f"normal law: {expected:.2%} (about {expected * n:.1f}).")
    std_last = {g: v[f"{prefix}.{g.lower()}.std_{last}"] for g in gyros}
    if n_out == 0:
        lines.append(f"The closed-form law sigma = N sqrt(t) holds for every gyro at every "
                     f"checked time, to within the sampling error of {n} realisations.")
    else:
        lines.append(f"{n_out} of {n_tot} ratios fall outside the {lev:.0%} interval; with "
                     f"{n_tot} checks about {n_tot * (1 - lev):.1f} are expected by chance.")
    if {"MEMS", "FOG", "laser"} <= set(gyros):
        mf = std_last["FOG"] / std_last["MEMS"]
        ol = np.log10(min(std_last["MEMS"], std_last["FOG"]) / std_last["laser"])
        lines.append(f"Across gyros the noise error at {_untag(last)} is FOG / MEMS = {mf:.3g} (Table 1's "
                     f"FOG density exceeds the MEMS one, so the FOG is the noisier) and the laser "
                     f"lies {ol:.2f} orders of magnitude below the smaller of the two; the paper "
                     f"says MEMS and FOG are comparable and the laser 3 orders smaller.")
    return "\n".join(lines)


def plot_envelopes(studies: Mapping[str, NoiseStudy], n_sigma: Sequence[float] = (1.0, 3.0),
                   title: str | None = None):
    """One panel per gyro, plus a log-log panel of std vs time for all of them.

    Each gyro panel: the +-n_sigma empirical envelopes around the empirical mean (shaded), the
    closed-form +-n_sigma N sqrt(t) (dashed), the mean, and study.sample_deg drawn thin. Each on
    its own scale (the gyros' noise errors differ by orders of magnitude); the last panel puts
    them on one log-log scale, where sqrt(t) is a straight line of slope 1/2.
    """
    from .plotting import GYRO_COLOURS, OKABE_ITO, plt

    names = list(studies)
    ncol = 2
    nrow = -(-(len(names) + 1) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(10, 3.3 * nrow), squeeze=False)
    for ax in axes.flat[len(names) + 1:]:
        ax.set_visible(False)
    ns = sorted(n_sigma, reverse=True)
    for ax, name in zip(axes.flat, names):
        st = studies[name]
        env = st.envelope
        c = GYRO_COLOURS.get(name, OKABE_ITO["blue"])
        t = env.t_s
        for j, k in enumerate(ns):
            ax.fill_between(t, env.mean_deg - k * env.std_deg, env.mean_deg + k * env.std_deg,
                            color=c, alpha=0.15 + 0.2 * j, lw=0,
                            label=f"empirical $\\pm{k:g}\\sigma$")
        for i, row in enumerate(st.sample_deg):
            ax.plot(t, row, color="0.35", lw=0.4, alpha=0.8,
                    label=f"{len(st.sample_deg)} realisations" if i == 0 else None)
        ax.plot(t, env.mean_deg, color=c, lw=1.4, label="empirical mean")
        for j, k in enumerate(ns):
            kk = " " if k == 1 else f" {k:g}\\,"
            for sgn in (1, -1):
                ax.plot(t, sgn * k * env.closed_form_std_deg, color="black", lw=1.0,
                        ls="--" if j == 0 else ":",
                        label=(f"closed form $\\pm{kk}N\\sqrt{{t}}$" if sgn == 1 else None))
        ax.set_title(f"{name}: {env.n_realisations} realisations, noise only, "
                     f"{CHANNEL_NAMES[env.channel]} error", loc="left")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{CHANNEL_NAMES[env.channel]} error [deg]")
        ax.set_xlim(t[0], t[-1])
        # head room above the widest envelope for the legend
        span = max(ns[0] * float(np.max(env.closed_form_std_deg)),
                   float(np.max(np.abs(st.sample_deg))) if st.sample_deg.size else 0.0)
        ax.set_ylim(-1.15 * span, 2.0 * span)
        ax.legend(loc="upper left", ncol=3, fontsize=7)
    ax = axes.flat[len(names)]
    for name in names:
        env = studies[name].envelope
        c = GYRO_COLOURS.get(name, OKABE_ITO["blue"])
        m = env.t_s > 0
        ax.loglog(env.t_s[m], env.std_deg[m], color=c, lw=1.6, label=f"{name} empirical std")
        ax.loglog(env.t_s[m], env.closed_form_std_deg[m], color="black", lw=0.9, ls="--")
    ax.plot([], [], color="black", lw=0.9, ls="--", label="closed form $N\\sqrt{t}$")
    ax.set_title("std over realisations vs time (log-log: slope 1/2)", loc="left")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("std of the error [deg]")
    ax.legend(loc="lower right", fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
