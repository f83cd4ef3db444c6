"""What the notebooks write to results/ and say in their closing cells.

Each figure notebook writes one small CSV, results/figNN.csv, with columns quantity, value, unit;
a quantity that the paper also quotes carries the id of data/published.csv, so the comparison
table can join on it. Files are written to a temporary name and renamed into place.

API
---
SOURCE_IDS
    Error-source key (experiment.BREAKDOWN_SOURCES) -> id suffix used in published.csv.
breakdown_rows, sweep_rows
    Result rows of Figs. 5-10 and of Figs. 11-17.
noise_bands
    Closed-form mean and noise sigma per breakdown panel, for the +-3 sigma band.
write_rows, read_rows
    Atomic CSV writing and reading of result rows.
published_marks
    Published values of a figure placed for plotting: breakdown panels or sweep points.
format_value, comparison_markdown
    Number formatting, and the "what we see" text: reproduced next to published.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from . import closed_form
from .published import load_published

__all__ = ["SOURCE_IDS", "breakdown_rows", "sweep_rows", "noise_bands", "write_rows",
           "read_rows", "format_value", "comparison_markdown", "atomic_write_text",
           "published_marks", "SWEEP_POINTS", "update_marked_block"]

SOURCE_IDS = {"bias": "bias", "accel": "accel", "noise": "noise", "scale_factor": "scale",
              "all": "total"}
RESULT_COLUMNS = ("quantity", "value", "unit")
# id suffix of a sweep point -> swept value (rate in deg/s, or acceleration in m/s^2)
SWEEP_POINTS = {"m50": -50.0, "p50": 50.0, "a50": 50.0}


def published_marks(figure: str, t_s: float = 10.0):
    """The published numbers of a figure, placed for plotting.

    Returns
    -------
    breakdown : dict source key -> list of (t_s, value, label)
        For ids figNN.gyro.<bias|accel|scale|total>.
    sweep : list of (x, value, label)
        For ids figNN.gyro.<what>.<m50|p50|a50>.
    """
    from .published import published_for_figure
    key_of = {v: k for k, v in SOURCE_IDS.items()}
    breakdown, sweep = {}, []
    for p in published_for_figure(figure):
        parts = p["id"].split(".")
        label = f"paper: {p['value']:g} {p['unit']}"
        if len(parts) == 4:
            sweep.append((SWEEP_POINTS[parts[3]], p["value"], label))
        else:
            breakdown.setdefault(key_of[parts[2]], []).append((t_s, p["value"], label))
    return breakdown, sweep


def _prefix(figure: str, gyro: str) -> str:
    return f"{figure}.{gyro.lower()}"


def breakdown_rows(figure: str, gyro: str, runs: Mapping) -> list[dict]:
    """Final roll error of each panel of a breakdown figure (first realisation), deg.

    Noisy panels with several realisations also give the realisations' std at the end.
    """
    rows = []
    for key, run in runs.items():
        final = np.asarray(run.final_roll_error_deg).ravel()
        q = f"{_prefix(figure, gyro)}.{SOURCE_IDS[key]}"
        rows.append(dict(quantity=q, value=float(final[0]), unit="deg"))
        if final.size > 1:
            rows.append(dict(quantity=q + ".std", value=float(final.std(ddof=1)), unit="deg"))
    return rows


def sweep_rows(figure: str, gyro: str, what: str, x: np.ndarray, final_deg: np.ndarray,
               points: Mapping[str, float]) -> list[dict]:
    """Final roll error of a sweep at named points, e.g. {"m50": -50, "p50": 50}.

    ``what`` is the id part after the gyro ("total", "scale", "accel").
    """
    x = np.asarray(x, dtype=float)
    rows = []
    for name, xv in points.items():
        i = int(np.argmin(np.abs(x - xv)))
        if abs(x[i] - xv) > 1e-9 * max(1.0, abs(xv)):
            raise ValueError(f"points: {xv} is not one of the swept values")
        rows.append(dict(quantity=f"{_prefix(figure, gyro)}.{what}.{name}",
                         value=float(np.asarray(final_deg)[i]), unit="deg"))
    return rows


def noise_bands(gyro, runs: Mapping, rate_dps: float, accel_ms2: float, fs_hz: float,
                conventions) -> dict:
    """(mean, sigma) per noisy panel: closed-form deterministic error and noise std, deg."""
    out = {}
    for key, run in runs.items():
        src = run.settings["sources"]
        if not src.noise:
            continue
        t = run.t_s
        mean = closed_form.exact_constant_error_deg(gyro, rate_dps, accel_ms2, t, src,
                                                    conventions)[..., 0]
        sig = closed_form.noise_angle_std_deg(gyro, t, fs_hz, conventions,
                                              scale_factor=src.scale_factor)
        out[key] = (mean, sig)
    return out


def format_value(v: float) -> str:
    """Ten significant digits: enough to compare, stable to write."""
    return f"{float(v):.10g}"


def atomic_write_text(path: "str | Path", text: str) -> Path:
    """Write text to path through a temporary file in the same folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def write_rows(path: "str | Path", rows: Iterable[Mapping], columns=RESULT_COLUMNS) -> Path:
    """Write rows as CSV (values formatted by format_value), atomically."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(columns), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (format_value(v) if isinstance(v, (float, np.floating)) else v)
                    for k, v in r.items() if k in columns})
    return atomic_write_text(path, buf.getvalue())


def read_rows(path: "str | Path") -> list[dict]:
    """Read a results CSV back (value as float)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        if r.get("value", "") != "":
            r["value"] = float(r["value"])
    return rows


def comparison_markdown(rows: Iterable[Mapping]) -> str:
    """Markdown lines: each reproduced quantity, and the published value where there is one."""
    pub = {p["id"]: p for p in load_published() if p["value"] is not None}
    lines = []
    for r in rows:
        q, v = r["quantity"], float(r["value"])
        if q in pub:
            p = pub[q]["value"]
            ratio = p / v if v != 0 else float("inf")
            lines.append(f"- `{q}`: reproduced **{v:.4g} {r['unit']}**, paper {p:g} "
                         f"{pub[q]['unit']} (paper / reproduced = {ratio:.3g})")
        else:
            lines.append(f"- `{q}`: reproduced {v:.4g} {r['unit']} (the paper gives no number)")
    return "\n".join(lines)


def noise_std_rows(figure: str, gyro, runs: Mapping, fs_hz: float, conventions) -> list[dict]:
    """Closed-form noise std of the roll error at the end of each noisy panel, deg."""
    rows = []
    for key, run in runs.items():
        src = run.settings["sources"]
        if src.noise:
            sig = closed_form.noise_angle_std_deg(gyro, run.t_s[-1], fs_hz, conventions,
                                                  scale_factor=src.scale_factor)
            rows.append(dict(quantity=f"{_prefix(figure, run.settings['gyro'])}."
                                      f"{SOURCE_IDS[key]}.sigma_closed_form",
                             value=float(sig), unit="deg"))
    return rows


def sweep_closed_form(gyro, x, other: float, duration_s: float, sources, conventions,
                      sweep: str = "rate") -> np.ndarray:
    """Exact noise-free final roll error for each swept value, deg, shape (n_x,).

    sweep "rate": x are roll rates (deg/s) and ``other`` the acceleration (m/s^2);
    sweep "accel": x are accelerations and ``other`` the roll rate.
    """
    if sweep not in ("rate", "accel"):
        raise ValueError(f"sweep: must be 'rate' or 'accel', got {sweep!r}")
    out = []
    for xv in np.asarray(x, dtype=float):
        rate, acc = (xv, other) if sweep == "rate" else (other, xv)
        out.append(closed_form.exact_constant_error_deg(gyro, rate, acc, [duration_s], sources,
                                                        conventions)[-1, 0])
    return np.array(out)


def sweep_summary_rows(figure: str, gyro: str, x, final_deg, closed_deg,
                       x_unit: str = "deg/s") -> list[dict]:
    """Where the final error is largest, and how far the runs are from the closed form.

    x_unit is the unit of the swept values (deg/s for a rate sweep, m/s^2 for acceleration).
    """
    final = np.asarray(final_deg, dtype=float)
    i = int(np.argmax(np.abs(final)))
    p = _prefix(figure, gyro)
    return [dict(quantity=f"{p}.max_abs_final", value=float(abs(final[i])), unit="deg"),
            dict(quantity=f"{p}.argmax_abs_final", value=float(np.asarray(x)[i]),
                 unit=x_unit),
            dict(quantity=f"{p}.max_abs_minus_closed_form",
                 value=float(np.max(np.abs(final - closed_deg))), unit="deg")]


def model_output_rows(figure: str, outputs: Mapping) -> list[dict]:
    """Per gyro: mean output, and mean and std of output - input (roll axis), deg/s.

    ``outputs`` maps gyro name -> (t_s, input_dps, output_dps) as from
    experiment.model_output.
    """
    rows = []
    for name, (_, inp, out) in outputs.items():
        dev = out[:, 0] - inp[:, 0]
        p = _prefix(figure, name)
        rows += [dict(quantity=f"{p}.output_mean", value=float(out[:, 0].mean()), unit="deg/s"),
                 dict(quantity=f"{p}.deviation_mean", value=float(dev.mean()), unit="deg/s"),
                 dict(quantity=f"{p}.deviation_std", value=float(dev.std(ddof=1)),
                      unit="deg/s")]
    return rows


def model_output_markdown(rows: Iterable[Mapping]) -> str:
    """Fig. 3's conclusion: the noise amplitude of each gyro and the paper's claim about it."""
    rows = list(rows)
    std = {r["quantity"].split(".")[1]: r["value"] for r in rows
           if r["quantity"].endswith("deviation_std")}
    mean = {r["quantity"].split(".")[1]: r["value"] for r in rows
            if r["quantity"].endswith("deviation_mean")}
    lines = [f"- {g}: output - input has mean {mean[g]:.4g} deg/s and standard deviation "
             f"{std[g]:.4g} deg/s" for g in std]
    if "mems" in std:
        for g in [g for g in std if g != "mems"]:
            verdict = "less" if std[g] < std["mems"] else "**more**"
            lines.append(f"- {g} is {verdict} noisy than MEMS (std ratio {g}/MEMS = "
                         f"{std[g] / std['mems']:.3g}); the paper says laser and FOG are both "
                         "less noisy than MEMS")
    return "\n".join(lines)


def update_marked_block(path: "str | Path", name: str, text: str) -> bool:
    """Replace the text between <!-- name:start --> and <!-- name:end --> in a file.

    Used to keep the README's comparison summary equal to the table's, computed. Returns
    whether the file changed; raises ValueError if the markers are missing.
    """
    path = Path(path)
    old = path.read_text()
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    i, j = old.find(start), old.find(end)
    if i < 0 or j < i:
        raise ValueError(f"path: {str(path)!r} has no {start} ... {end} block")
    new = old[:i + len(start)] + "\n" + text.strip() + "\n" + old[j:]
    if new != old:
        atomic_write_text(path, new)
    return new != old
