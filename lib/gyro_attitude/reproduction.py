"""The paper's figures as runs: the experiment behind each figure, computed from its conditions.

A figure notebook resolves its conditions with paper.figure_run (the paper's, or a reader's
overrides), and run_figure does the rest: the gyro model's output for Fig. 3, one run per error
source for the breakdown figures (Figs. 5-10), one batched run per swept value for the surfaces
(Figs. 11-17). Beside each simulated curve it computes the exact noise-free closed form, the
closed-form noise sigma, and the curve of the explanation of the paper's numbers it is given
(the caller passes comparison.explanation(): drawing a figure does not run the fit itself), so
that a figure can show all three. Results are plain dataclasses;
gyro_attitude.report.paper_figures draws and describes them.

API
---
ModelOutputResult, BreakdownResult, SurfaceResult
    What each kind of figure computes.
run_figure
    The result for a FigureRun (dispatches on its kind).
SurfaceResult.largest_abs_index, LARGEST_TIE_RTOL
    Where the |final error| of a surface is largest; ties (mirror images) go to the first.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import closed_form, experiment
from ._validate import grid_index
from .experiment import BREAKDOWN_SOURCES, ErrorRun
from .paper import FigureRun
from .sensors import ErrorSources

__all__ = ["ModelOutputResult", "BreakdownResult", "SurfaceResult", "run_figure",
           "LARGEST_TIE_RTOL"]

# |final errors| within this (relative) of the largest are tied: a scale-factor error at +-50
# deg/s gives mirror images whose magnitudes differ by rounding alone (1e-12 between machines,
# up to a few 1e-9 under directed rounding), so the largest goes to the first swept value
LARGEST_TIE_RTOL = 1e-6


@dataclass(frozen=True)
class ModelOutputResult:
    """Fig. 3: each gyro's output for a constant input.

    Attributes
    ----------
    run : FigureRun
    t_s : ndarray, shape (n_samples,)
        Sample mid-times.
    input_dps : ndarray, shape (n_samples,)
        True roll rate.
    output_dps : dict gyro -> ndarray, shape (n_samples,)
        Measured roll rate; the i-th gyro's noise is drawn with seed run.options.seed + i, so
        the gyros' noises are independent.
    deviation_mean_dps, deviation_std_dps, output_mean_dps : dict gyro -> float
        Mean and standard deviation (ddof=1) of output - input, and the mean output.
    """

    run: FigureRun
    t_s: np.ndarray
    input_dps: np.ndarray
    output_dps: dict
    deviation_mean_dps: dict
    deviation_std_dps: dict
    output_mean_dps: dict


@dataclass(frozen=True)
class BreakdownResult:
    """Figs. 5-10: roll error vs time for each error source alone and all together.

    Attributes
    ----------
    run : FigureRun
    runs : dict panel -> ErrorRun
        panel is a key of experiment.BREAKDOWN_SOURCES.
    closed_form_deg : dict panel -> ndarray, shape (n_times,)
        Exact noise-free roll error at run.t_s.
    noise_sigma_deg : dict panel -> ndarray, shape (n_times,)
        Closed-form std of the noise part (noisy panels only).
    explained_deg, explained_sigma_deg : dict panel -> ndarray, shape (n_times,)
        The same under the explanation of the paper's numbers.
    explanation : object
        The explanation given to run_figure (comparison.Explanation or any object with its
        error_deg, noise_sigma_deg, hypothesis and time_scale).
    """

    run: FigureRun
    runs: dict
    closed_form_deg: dict
    noise_sigma_deg: dict
    explained_deg: dict
    explained_sigma_deg: dict
    explanation: object

    @property
    def t_s(self) -> np.ndarray:
        return next(iter(self.runs.values())).t_s

    def final_deg(self, panel: str) -> float:
        """The panel's roll error at the end of the run (the realisation drawn), deg."""
        return float(np.ravel(self.runs[panel].final_roll_error_deg)[0])


@dataclass(frozen=True)
class SurfaceResult:
    """Figs. 11-17: roll error over time and a swept rate or acceleration.

    Attributes
    ----------
    run : FigureRun
    x : ndarray, shape (n_x,)
        Swept values (deg/s or m/s^2, run.spec.sweep_unit).
    error_run : ErrorRun
        Batch shape (n_x,).
    closed_form_final_deg, explained_final_deg : ndarray, shape (n_x,)
        Exact noise-free final roll error at face value and under the explanation.
    noise_sigma_final_deg, explained_sigma_final_deg : float
        Closed-form noise std of the final error (0 when noise is off); the same under the
        explanation. Independent of the swept value to first order.
    explanation : comparison.Explanation
    """

    run: FigureRun
    x: np.ndarray
    error_run: ErrorRun
    closed_form_final_deg: np.ndarray
    explained_final_deg: np.ndarray
    noise_sigma_final_deg: float
    explained_sigma_final_deg: float
    explanation: object

    @property
    def final_deg(self) -> np.ndarray:
        """Simulated final roll error per swept value, shape (n_x,)."""
        return np.asarray(self.error_run.final_roll_error_deg)

    def final_at(self, x: float) -> float:
        """The simulated final roll error at one swept value (ValueError if not swept)."""
        return float(self.final_deg[grid_index(self.x, x, "x", "swept value")])

    def largest_abs_index(self) -> int:
        """Index of the largest |final error|: the first swept value within LARGEST_TIE_RTOL of
        the maximum (mirror images tie; no choice between them is left to rounding)."""
        mag = np.abs(self.final_deg)
        return int(np.flatnonzero(mag >= mag.max() * (1.0 - LARGEST_TIE_RTOL))[0])


def _model_output(run: FigureRun, expl=None) -> ModelOutputResult:
    out, dev_mean, dev_std, out_mean = {}, {}, {}, {}
    t = inp = None
    for i, g in enumerate(run.gyros):
        # each gyro its own noise realisation: seed, seed + 1, ... in the order of the gyros
        opts = run.options.replace(seed=run.options.seed + i)
        t, inp3, o = experiment.model_output(g, run.rate_dps, run.accel_ms2, run.duration_s,
                                             ErrorSources(), opts)
        inp = inp3[:, 0]
        out[g] = o[:, 0]
        d = o[:, 0] - inp
        dev_mean[g], dev_std[g], out_mean[g] = float(d.mean()), float(d.std(ddof=1)), \
            float(o[:, 0].mean())
    return ModelOutputResult(run, t, inp, out, dev_mean, dev_std, out_mean)


def _breakdown(run: FigureRun, expl) -> BreakdownResult:
    conv, fs = run.options.conventions, run.options.fs_hz
    runs = experiment.source_breakdown(run.gyro, run.rate_dps, run.accel_ms2, run.duration_s,
                                       run.spec.panels, run.options)
    closed, sigma, e_mean, e_sig = {}, {}, {}, {}
    for key, r in runs.items():
        src = BREAKDOWN_SOURCES[key]
        closed[key] = closed_form.exact_constant_error_deg(run.gyro, run.rate_dps, run.accel_ms2,
                                                           r.t_s, src, conv)[..., 0]
        e_mean[key] = expl.error_deg(run.gyro, run.rate_dps, run.accel_ms2, r.t_s, src)
        if src.noise:
            sigma[key] = closed_form.noise_angle_std_deg(run.gyro, r.t_s, fs, conv,
                                                         scale_factor=src.scale_factor)
            e_sig[key] = expl.noise_sigma_deg(run.gyro, r.t_s, fs, src)
    return BreakdownResult(run, runs, closed, sigma, e_mean, e_sig, expl)


def _surface(run: FigureRun, expl) -> SurfaceResult:
    spec, conv, fs = run.spec, run.options.conventions, run.options.fs_hz
    src = spec.sources
    x = run.sweep_values
    if spec.sweep == "rate":
        er = experiment.rate_sweep(run.gyro, x, run.accel_ms2, run.duration_s, src, run.options)
        pairs = [(xv, run.accel_ms2) for xv in x]
    else:
        er = experiment.accel_sweep(run.gyro, x, run.rate_dps, run.duration_s, src, run.options)
        pairs = [(run.rate_dps, xv) for xv in x]
    t_end = np.array([er.t_s[-1]])
    closed = np.array([closed_form.exact_constant_error_deg(run.gyro, r, a, t_end, src,
                                                            conv)[-1, 0] for r, a in pairs])
    explained = np.array([expl.error_deg(run.gyro, r, a, t_end, src)[-1] for r, a in pairs])
    sig = e_sig = 0.0
    if src.noise:
        sig = float(closed_form.noise_angle_std_deg(run.gyro, t_end[0], fs, conv,
                                                    scale_factor=src.scale_factor))
        e_sig = float(np.ravel(expl.noise_sigma_deg(run.gyro, t_end, fs, src))[-1])
    return SurfaceResult(run, x, er, closed, explained, sig, e_sig, expl)


def run_figure(run: FigureRun, explanation=None):
    """Compute a figure under the conditions of ``run``.

    Parameters
    ----------
    run : paper.FigureRun
    explanation : comparison.Explanation, optional
        The explanation whose curves Figs. 5-17 draw beside the face value (required for
        them; Fig. 3 needs none).

    Returns
    -------
    ModelOutputResult, BreakdownResult or SurfaceResult, by run.spec.kind.
    """
    kind = run.spec.kind
    if kind != "model_output" and explanation is None:
        raise ValueError(f"explanation: {run.spec.figure} draws the explanation's curves; pass "
                         "comparison.explanation() (or another Explanation)")
    return {"model_output": _model_output, "breakdown": _breakdown,
            "surface": _surface}[kind](run, explanation)
