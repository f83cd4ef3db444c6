"""The house plot style, and the figure layouts the notebooks share.

One style for every figure: labelled axes with units, the Okabe-Ito colour-blind-safe palette
(Okabe & Ito 2008, "Color Universal Design"), published values marked on the plot, files saved
without volatile metadata (no software version or date in PNG/SVG, a fixed SVG hash salt), and
written to a temporary name then moved into place, so a failed run leaves no finished-looking file.

API
---
OKABE_ITO, GYRO_COLOURS, SOURCE_COLOURS, SOURCE_LABELS
    The palette and its fixed assignments.
use_style
    Apply the house rcParams (called on import).
savefig
    Save a figure as <stem>.png and <stem>.svg, reproducibly and atomically.
mark_published
    The marker used for a published value.
plot_model_output
    Fig. 3: gyro outputs next to the input.
plot_breakdown
    Figs. 5-10: roll error vs time per error source, with a noise band.
plot_surface
    Figs. 11-17: roll error over time and a swept input, with the final-time slice.
plot_ratios
    published / reproduced per id under several hypotheses, on a log axis.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["OKABE_ITO", "GYRO_COLOURS", "SOURCE_COLOURS", "SOURCE_LABELS", "use_style",
           "PUBLISHED_STYLE", "savefig", "mark_published", "plot_model_output", "plot_breakdown", "plot_surface",
           "plot_ratios"]

OKABE_ITO = {
    "black": "#000000", "orange": "#E69F00", "sky": "#56B4E9", "green": "#009E73",
    "yellow": "#F0E442", "blue": "#0072B2", "vermillion": "#D55E00", "purple": "#CC79A7",
}
GYRO_COLOURS = {"MEMS": OKABE_ITO["vermillion"], "FOG": OKABE_ITO["blue"],
                "laser": OKABE_ITO["green"]}
SOURCE_COLOURS = {"bias": OKABE_ITO["vermillion"], "accel": OKABE_ITO["orange"],
                  "noise": OKABE_ITO["sky"], "scale_factor": OKABE_ITO["purple"],
                  "all": OKABE_ITO["black"]}
SOURCE_LABELS = {"bias": r"bias only ($B \neq 0$)", "accel": r"acceleration only ($S \neq 0$)",
                 "noise": r"noise only ($\nu \neq 0$)",
                 "scale_factor": r"scale factor only ($\Delta K \neq 0$)",
                 "all": "all errors"}
PUBLISHED_STYLE = dict(marker="*", markersize=13, color=OKABE_ITO["orange"],
                       markeredgecolor="black", linestyle="none", zorder=5)


def use_style() -> None:
    """The house rcParams."""
    plt.rcParams.update({
        "figure.dpi": 100, "savefig.dpi": 110, "font.size": 9, "axes.titlesize": 9.5,
        "axes.grid": True, "grid.alpha": 0.3, "axes.spines.top": False,
        "axes.spines.right": False, "legend.fontsize": 8, "legend.frameon": False,
        "axes.prop_cycle": matplotlib.cycler(color=list(OKABE_ITO.values())[1:]),
        "svg.hashsalt": "gyro-attitude", "svg.fonttype": "none",
        "axes.formatter.useoffset": False, "axes.formatter.limits": (-3, 4),
    })


use_style()


def savefig(fig, stem: "str | Path") -> list[Path]:
    """Save ``fig`` as stem.png and stem.svg without volatile metadata; close it.

    Each file is written to a temporary name in the same folder and renamed into place.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for ext, meta in (("png", {"Software": None}),
                      ("svg", {"Date": None, "Creator": None})):
        final = stem.with_suffix("." + ext)
        tmp = final.with_name(f"{final.stem}.tmp.{os.getpid()}.{ext}")
        try:
            fig.savefig(tmp, format=ext, metadata=meta)
            os.replace(tmp, final)
        finally:
            if tmp.exists():
                tmp.unlink()
        written.append(final)
    plt.close(fig)
    return written


def mark_published(ax, x, y, label: str | None = "published") -> None:
    """A published value as an orange star (label once per axes)."""
    ax.plot(np.atleast_1d(x), np.atleast_1d(y), label=label, **PUBLISHED_STYLE)


def plot_model_output(t_s: np.ndarray, input_dps: np.ndarray,
                      outputs_dps: Mapping[str, np.ndarray], title: str):
    """Fig. 3: each gyro's output (one axis) next to the input, and its deviation.

    Parameters
    ----------
    t_s : ndarray, shape (n_samples,)
    input_dps : ndarray, shape (n_samples,)
    outputs_dps : mapping gyro name -> ndarray, shape (n_samples,)
    """
    names = list(outputs_dps)
    fig, axes = plt.subplots(len(names), 2, figsize=(9, 2.2 * len(names)), sharex=True,
                             squeeze=False)
    for row, name in zip(axes, names):
        out = outputs_dps[name]
        c = GYRO_COLOURS.get(name, OKABE_ITO["blue"])
        row[0].plot(t_s, out, color=c, lw=0.6, label=f"{name} output")
        row[0].plot(t_s, input_dps, color="black", lw=1.2, ls="--", label="input")
        row[0].set_ylabel("rate [deg/s]")
        row[0].legend(loc="upper right")
        row[1].plot(t_s, out - input_dps, color=c, lw=0.6)
        row[1].set_ylabel("output - input [deg/s]")
        row[1].set_title(f"{name}: deviation from the input", loc="left")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_breakdown(runs: Mapping, title: str,
                   bands: Mapping[str, np.ndarray] | None = None,
                   published: Mapping[str, Sequence[tuple]] | None = None,
                   n_sigma: float = 3.0):
    """Figs. 5-10: roll error vs time, one panel per error source.

    Parameters
    ----------
    runs : mapping source -> ErrorRun
        As returned by experiment.source_breakdown. A noisy run with a batch axis is drawn as
        its first realisation.
    bands : mapping source -> (mean, sigma) arrays of shape (n_times,), optional
        Drawn as the +-n_sigma band behind that panel's curve.
    published : mapping source -> list of (t_s, value_deg, label), optional
    """
    keys = list(runs)
    ncol = 3 if len(keys) > 4 else 2
    nrow = -(-len(keys) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 2.8 * nrow), squeeze=False)
    for ax in axes.flat[len(keys):]:
        ax.set_visible(False)
    for ax, key in zip(axes.flat, keys):
        run = runs[key]
        roll = np.asarray(run.roll_error_deg)
        roll = roll.reshape(-1, roll.shape[-1])[0]
        t = run.t_s
        if bands and key in bands:
            mean, sig = bands[key]
            # the band is smooth: 200 vertices draw it as well as 2,500 and cost a tenth
            k = max(1, len(t) // 200)
            ax.fill_between(t[::k], (mean - n_sigma * sig)[::k], (mean + n_sigma * sig)[::k],
                            color=OKABE_ITO["sky"], alpha=0.25, lw=0,
                            label=f"$\\pm{n_sigma:g}\\sigma$ (closed form)")
        ax.plot(run.t_s, roll, color=SOURCE_COLOURS.get(key, "black"), lw=1.0,
                label="reproduced")
        for tp, v, lab in (published or {}).get(key, []):
            mark_published(ax, tp, v, lab)
        ax.set_title(SOURCE_LABELS.get(key, key), loc="left")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("roll error [deg]")
        ax.legend(loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_surface(t_s: np.ndarray, x: np.ndarray, error_deg: np.ndarray, x_label: str,
                 title: str, published: Sequence[tuple] = (), closed_form=None):
    """Figs. 11-17: roll error surface over time and a swept input, with its final slice.

    Parameters
    ----------
    t_s : ndarray, shape (n_times,)
    x : ndarray, shape (n_x,)
        The swept input (rate in deg/s or acceleration in m/s^2).
    error_deg : ndarray, shape (n_x, n_times)
    x_label : str
        With its unit, e.g. "input rate [deg/s]".
    published : sequence of (x, value_deg, label)
        Published final values, marked on both panels.
    closed_form : ndarray, shape (n_x,), optional
        Closed-form final error, drawn on the slice.
    """
    fig = plt.figure(figsize=(10, 4))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    step_t = max(1, len(t_s) // 100)
    tt, xx = np.meshgrid(t_s[::step_t], x)
    ax3.plot_surface(tt, xx, error_deg[:, ::step_t], cmap="cividis", linewidth=0,
                     antialiased=False, rcount=50, ccount=50)
    for xp, v, _ in published:
        ax3.scatter([t_s[-1]], [xp], [v], marker="*", s=80, color=OKABE_ITO["orange"],
                    edgecolor="black", depthshade=False)
    ax3.set_xlabel("time [s]")
    ax3.set_ylabel(x_label)
    ax3.set_zlabel("roll error [deg]")
    ax3.set_title("roll error surface", loc="left")
    ax = fig.add_subplot(1, 2, 2)
    ax.plot(x, error_deg[:, -1], color=OKABE_ITO["blue"], lw=1.5,
            label=f"reproduced, t = {t_s[-1]:g} s")
    if closed_form is not None:
        ax.plot(x, closed_form, color="black", lw=1, ls="--", label="closed form")
    for i, (xp, v, lab) in enumerate(published):
        mark_published(ax, xp, v, "published" if i == 0 else None)
        ax.annotate(lab, (xp, v), textcoords="offset points", xytext=(6, 6), fontsize=7.5)
    ax.set_xlabel(x_label)
    ax.set_ylabel(f"roll error at t = {t_s[-1]:g} s [deg]")
    ax.set_title("final-time slice", loc="left")
    ax.legend(loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_ratios(ids: Sequence[str], ratios: Mapping[str, Mapping[str, float]], title: str,
                tolerance: float = 0.05):
    """published / reproduced per id (rows) for each hypothesis (markers), log x axis.

    Parameters
    ----------
    ids : sequence of str
    ratios : mapping hypothesis name -> mapping id -> ratio
    tolerance : float
        Half-width of the shaded "agrees" band around 1.
    """
    markers = "osD^vP"
    colours = [OKABE_ITO[k] for k in ("black", "vermillion", "blue", "green", "purple",
                                      "orange")]
    fig, ax = plt.subplots(figsize=(8, 0.32 * len(ids) + 1.6))
    y = np.arange(len(ids))[::-1]
    ax.axvspan(1 - tolerance, 1 + tolerance, color=OKABE_ITO["sky"], alpha=0.3, lw=0,
               label=f"within {tolerance:.0%}")
    ax.axvline(1.0, color="black", lw=0.8)
    n = len(ratios)
    for k, (name, r) in enumerate(ratios.items()):
        vals = np.array([abs(r[i]) for i in ids])
        neg = np.array([r[i] < 0 for i in ids])
        off = (k - (n - 1) / 2) * 0.12
        ax.plot(vals, y + off, marker=markers[k % len(markers)], ls="none", ms=5,
                color=colours[k % len(colours)], label=name)
        if neg.any():
            ax.plot(vals[neg], (y + off)[neg], marker="x", ls="none", ms=8, color="black")
    ax.set_xscale("log")
    ax.set_yticks(y)
    ax.set_yticklabels(ids, fontsize=7.5)
    ax.set_xlabel("published / reproduced (|ratio|; x = opposite sign)")
    ax.set_title(title, loc="left")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig
