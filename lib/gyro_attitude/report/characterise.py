"""A characterised recording presented: figure, tables, text and the datasheet the budget reads.

Reads the fields of adev.characterise.Characterisation; computes nothing of its own but unit
conversions for display (units.factor). Which reading a datasheet takes is
adev.datasheet_readings' choice; the datasheet is written from those numbers by
datasheet.write_datasheet, with the provenance in words here.

What a static record cannot tell: range, scale-factor error and acceleration sensitivity need a
rate table or tilts. The datasheet written here marks them not measured in its note and leaves
them out of the budget (NOT_MEASURED); `make characterise` takes them from the command line or
a base datasheet.

API
---
NOT_MEASURED, MEASURED_FIELDS
    The datasheet fields a static record cannot give, and those it gives.
GRADES, grade_text, model_text
    The grade an Allan floor implies; the accepted noise model in words.
term_text, axis_text, summary_text
    The readings in words ("not resolved, below X" for a term the record cannot resolve).
recovery_markdown
    The terms read back from a recording of a known model, each against the model's value.
adev_rows, term_rows
    The CSV tables of one axis.
datasheet
    The datasheet mapping (datasheet.py's format) of one axis, with its provenance.
estimate_value, readable, read_written
    An estimate in the datasheet's object form; a sheet as this datasheet.py reads it; a
    written datasheet file read so.
plot_axis
    The ADEV with its interval, the fitted terms and the slope-line readings.
write_outputs
    Figure, CSVs and datasheet JSON of every axis under a folder; returns the paths.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Mapping

import matplotlib.pyplot as plt
import numpy as np

from ..adev.characterise import AxisCharacterisation, Characterisation
from ..adev.curve import ONE_SIGMA_CI
from ..adev.datasheet_readings import datasheet_readings
from ..adev.terms import (BIAS_INSTABILITY_FACTOR, TERM_LABELS, TERM_SLOPES, TERM_UNITS, TERMS,
                          term_avar_shapes)
from ..results_contract import atomic_write_text, write_table
from ..datasheet import read_datasheet, write_datasheet
from ..sensors import MAX_RANGE_DPS, GyroSpec
from ..units import factor
from .allan import fmt, log_axes
from .style import OKABE_ITO, fixed_layout, savefig

__all__ = ["file_stem", "NOT_MEASURED", "MEASURED_FIELDS", "GRADES", "grade_text", "model_text", "term_text", "axis_text", "summary_text",
           "recovery_markdown",
           "adev_rows", "term_rows", "datasheet", "estimate_value", "readable", "read_written", "plot_axis", "write_outputs"]

# what a static record cannot tell, with the datasheet field each fills
NOT_MEASURED = ("range", "bandwidth", "scale_factor_error", "accel_sensitivity", "scale_factor")
MEASURED_FIELDS = ("bias", "noise_density", "bias_instability_ieee952_B", "rate_random_walk")
# vendor units beside the coefficients' own (adev.terms.TERM_UNITS), converted by units.factor
_VENDOR_UNITS = {"quantization": "arcsec", "angle_random_walk": "deg/sqrt(h)",
                 "bias_instability": "deg/h", "rate_random_walk": "(deg/h)/sqrt(h)",
                 "rate_ramp": "deg/h^2"}
_DPS_TO_DPH = factor("deg/s", "deg/h")
_SYMBOL = {"quantization": "Q", "angle_random_walk": "N", "bias_instability": "B",
           "rate_random_walk": "K", "rate_ramp": "R"}
_TERM_COLOURS = {"quantization": OKABE_ITO["purple"], "angle_random_walk": OKABE_ITO["sky"],
                 "bias_instability": OKABE_ITO["orange"],
                 "rate_random_walk": OKABE_ITO["green"], "rate_ramp": OKABE_ITO["vermillion"]}
# datasheet field of each fitted term (datasheet.WRITTEN_UNITS gives its unit)
_SHEET = {"angle_random_walk": "noise_density", "bias_instability": "bias_instability_ieee952_B",
          "rate_random_walk": "rate_random_walk"}


def _v(x: float) -> str:
    return fmt(x, ".4g")


def term_text(r, ci: float) -> str:
    """One reading in words: value [low, high] unit (vendor unit), or not resolved, below X."""
    unit, vu = TERM_UNITS[r.term], _VENDOR_UNITS[r.term]
    f = factor(unit, vu)
    if not r.resolved:
        return (f"not resolved, below {_v(r.upper_bound)} {unit} "
                f"({_v(r.upper_bound * f)} {vu})")
    where = (f" (line centred at {fmt(r.tau_s, '.3g')} s)" if r.method == "slope" else "")
    return (f"{_v(r.value)} {unit} [{_v(r.low)}, {_v(r.high)}] at {100 * ci:.1f} % "
            f"({_v(r.value * f)} {vu}){where}")


# The grade a bias instability (the Allan floor as vendors print it) implies, deg/h upper limits:
# the classes of the inertial-sensor trade (navigation below 0.1 deg/h, tactical to 10, industrial
# to 100, consumer above), as vendors' grade tables draw them
GRADES = ((0.1, "navigation"), (10.0, "tactical"), (100.0, "industrial"),
          (math.inf, "consumer"))


def grade_text(floor_dps: float) -> str:
    """The plausibility line: the grade an Allan floor implies (GRADES).

    >>> from gyro_attitude.report.characterise import grade_text
    >>> grade_text(0.008)
    'an Allan floor of 28.8 deg/h: an industrial grade (10-100 deg/h)'
    """
    dph = floor_dps * 3600.0
    if not math.isfinite(dph):
        raise ValueError(f"floor_dps: must be finite, got {floor_dps!r}")
    lo = 0.0
    for limit, name in GRADES:
        if dph < limit:
            where = f"above {lo:g} deg/h" if math.isinf(limit) else f"{lo:g}-{limit:g} deg/h"
            article = "an" if name[0] in "aeiou" else "a"
            return f"an Allan floor of {fmt(dph, '.3g')} deg/h: {article} {name} grade ({where})"
        lo = limit
    raise AssertionError("GRADES ends at infinity")


def sinusoid_text(values, unit: str, scale: float = 1.0) -> str:
    """A sinusoid of the accepted model in words: its line's frequency and amplitude (times
    ``scale``, in ``unit``) with their intervals, and that the budget does not carry it."""
    amp, f0 = values
    return (f"sinusoid (IEEE 952 C.8): a line at {_v(f0.value)} Hz [{_v(f0.low)}, "
            f"{_v(f0.high)}] of amplitude {_v(amp.value * scale)} {unit} "
            f"[{_v(amp.low * scale)}, {_v(amp.high * scale)}]: a periodic signal (a vibration, "
            f"a supply's ripple), not noise; the budget does not carry it")


def model_text(c: Characterisation, a: AxisCharacterisation) -> list:
    """The accepted noise model of one axis in words, one line each (none without a model)."""
    m = a.model
    if m is None:
        return []
    f = m.accepted
    lines = [f"  fit window: {m.window.reason}",
             f"  accepted model: {m.selection.reason}"]
    if not f.describes:
        lines.append(f"  {m.advice}")
    for t, vals in m.terms.items():
        if t in ("gauss_markov", "sinusoid"):
            continue
        v = vals[0]
        lines.append(f"    {TERM_LABELS[t]}: {_v(v.value)} {TERM_UNITS[t]} [{_v(v.low)}, "
                     f"{_v(v.high)}]")
    for sg, tt in m.gauss_markov:
        lines.append(f"    Gauss-Markov: sigma {_v(sg.value)} deg/s [{_v(sg.low)}, "
                     f"{_v(sg.high)}], correlation time {_v(tt.value)} s [{_v(tt.low)}, "
                     f"{_v(tt.high)}]")
    if "sinusoid" in m.terms:
        lines.append(f"    {sinusoid_text(m.terms['sinusoid'], 'deg/s')}")
    if f.widening > 1:
        lines.append(f"    intervals widened by sqrt(chi2/dof) = {f.widening:.3g}")
    lines.append(f"  bias instability: {m.bias_instability.reason}")
    if math.isfinite(a.grid_step_dps):
        lines.append(f"  output grid {_v(a.grid_step_dps)} deg/s read from the samples: "
                     f"quantization Q = grid / (fs sqrt 12) = {_v(a.quantization_grid_deg)} "
                     f"deg")
    lines.append(f"  plausibility: {grade_text(m.bias_instability.model_floor_dps.value)}")
    return lines


def axis_text(c: Characterisation, a: AxisCharacterisation) -> str:
    """The readings of one axis, several lines."""
    lines = [f"axis {a.axis}: {c.n_samples:,} samples at {fmt(c.fs_hz, 'g')} Hz "
             f"({fmt(c.duration_s / 3600.0, '.3g')} h); ADEV at {a.curve.taus_s.size} averaging "
             f"times {fmt(a.curve.taus_s[0], '.3g')}-{fmt(a.curve.taus_s[-1], '.4g')} s; fit "
             f"window {fmt(a.fit_tau_range_s[0], '.3g')}-{fmt(a.fit_tau_range_s[1], '.4g')} s"]
    lines += model_text(c, a)
    for t in TERMS:
        lines.append(f"  {TERM_LABELS[t]}:")
        lines.append(f"    fit of the sum : {term_text(a.fit[t], c.ci)}")
        lines.append(f"    slope line     : {term_text(a.slope[t], c.ci)}")
    q = a.fit_quality
    lines.append(f"  {q.reason}" + ("" if q.describes else "; its coefficients are not used "
                                      "(the datasheet takes the slope-line readings)"))
    lines.append(f"  Allan minimum (the bias instability as vendors print it): "
                 f"{_v(a.allan_min_dps)} deg/s ({_v(a.allan_min_dps * _DPS_TO_DPH)} deg/h) at "
                 f"{fmt(a.allan_min_tau_s, '.3g')} s; IEEE 952's B = minimum / "
                 f"{fmt(BIAS_INSTABILITY_FACTOR, '.3g')} = "
                 f"{_v(a.bias_ieee952_dps)} deg/s")
    if a.disagreements:
        lines.append("  the two readings DISAGREE beyond their intervals on: "
                     + ", ".join(TERM_LABELS[t] for t in a.disagreements))
    else:
        lines.append("  the two readings agree within their intervals wherever both resolve "
                     "a term")
    lines.append(f"  turn-on bias (mean): {_v(a.mean_dps)} deg/s, standard error "
                 f"{_v(a.mean_se_dps)} deg/s (the fitted model's ADEV at the record length; "
                 f"{_v(a.mean_se_white_dps)} deg/s if the samples were independent)")
    lines.append(f"  drift of the mean (second half minus first): {_v(a.drift_dps)} deg/s, "
                 f"standard error {_v(a.drift_se_dps)} deg/s (sqrt(2 AVAR(T/2)) of the fit)")
    return "\n".join(lines)


def summary_text(c: Characterisation) -> str:
    """Every axis, with the source and the reader's notes."""
    head = [f"source: {c.source}"] + [f"note: {n}" for n in c.notes]
    return "\n".join(head + [axis_text(c, a) for a in c.axes]) + "\n"


def recovery_markdown(c: Characterisation, spec: GyroSpec) -> str:
    """The terms a model recording was drawn with against what its characterisation gives back.

    A term the model has is recovered when its value lies in the fit's interval; a term the
    model does not have (its datasheet value is 0, exactly: a field left out) is recovered
    when the fit leaves it not resolved. Quantization and rate ramp are not fields of the
    model (0).

    Parameters
    ----------
    c : Characterisation
        Of a record drawn from spec's model (allan.write_static_record).
    spec : GyroSpec
    """
    truth = {"angle_random_walk": spec.noise_density_dps_per_rtHz,
             "bias_instability": spec.bias_instability_dps,
             "rate_random_walk": spec.rate_random_walk_dps_per_rts}
    lines = ["| axis | term | model | fit of the sum | slope line | recovered |",
             "|---|---|---|---|---|---|"]
    for a in c.axes:
        for t in TERMS:
            value = truth.get(t, 0.0)
            r = a.fit[t]
            has = value > 0.0      # datasheet values are >= 0; 0 is a term left out
            inside = (r.low <= value <= r.high) if r.resolved else not has
            model = f"{value:.4g} {TERM_UNITS[t]}" if has else "0"
            lines.append(f"| {a.axis} | {TERM_LABELS[t]} | {model} | {term_text(r, c.ci)} | "
                         f"{term_text(a.slope[t], c.ci)} | {'yes' if inside else 'NO'} |")
    return "\n".join(lines)


def adev_rows(a: AxisCharacterisation) -> list:
    """The ADEV table of one axis."""
    cv = a.curve
    return [{"tau_s": float(cv.taus_s[i]), "stride": int(a.stride[i]),
             "adev_dps": float(cv.adev_dps[i]), "ci_low_dps": float(cv.ci_low_dps[i]),
             "ci_high_dps": float(cv.ci_high_dps[i]), "edf": float(cv.edf[i]),
             "alpha": int(cv.alpha[i]), "fit_model_adev_dps": float(a.fit_model_adev_dps[i])}
            for i in range(cv.taus_s.size)]


def term_rows(c: Characterisation, a: AxisCharacterisation) -> list:
    """The readings of one axis: one row per term and method, then the mean and the drift."""
    rows = []
    for t in TERMS:
        for r in (a.fit[t], a.slope[t]):
            rows.append({"axis": a.axis, "quantity": t, "method": r.method,
                         "resolved": r.resolved, "value": r.value, "low": r.low,
                         "high": r.high, "upper_bound": r.upper_bound, "unit": TERM_UNITS[t],
                         "ci": c.ci, "tau_s": r.tau_s, "reason": r.reason})
    nan = float("nan")
    q = a.fit_quality
    for quantity, v in (("fit_chi2_per_dof", q.chi2_per_dof),
                        ("fit_taus_outside_interval", float(q.n_outside))):
        rows.append({"axis": a.axis, "quantity": quantity, "method": "fit", "resolved":
                     q.describes, "value": v, "low": nan, "high": nan, "upper_bound": nan,
                     "unit": "", "ci": q.ci, "tau_s": nan,
                     "reason": f"of {q.n_points} taus; {q.reason}"})
    for q, v, se, method in (("allan_minimum", a.allan_min_dps, nan, "curve minimum"),
                             ("turn_on_bias", a.mean_dps, a.mean_se_dps, "mean"),
                             ("drift", a.drift_dps, a.drift_se_dps, "half means")):
        rows.append({"axis": a.axis, "quantity": q, "method": method, "resolved": True,
                     "value": v, "low": v - se, "high": v + se, "upper_bound": nan,
                     "unit": "deg/s", "ci": ONE_SIGMA_CI if not math.isnan(se) else nan,
                     "tau_s": a.allan_min_tau_s if q == "allan_minimum" else nan,
                     "reason": "" if q == "allan_minimum" else "low, high: -+ one standard error"})
    return rows


def datasheet(c: Characterisation, a: AxisCharacterisation, name: str, recording_name: str,
              given: Mapping[str, str] | None = None, base: Mapping | None = None) -> dict:
    """The datasheet (datasheet.py's format) of one axis, ready for `make budget`.

    The numbers are adev.datasheet_readings' choice: the accepted noise model's when it
    describes the curve (noise_density, bias_instability_ieee952_B, rate_random_walk,
    quantization, those the model has, each an estimate in the object form {"value",
    "statistic": "estimate", "interval", "level"}, estimate_value; its Gauss-Markov terms in
    the gauss_markov field, datasheet.gauss_markov_entries, sigma and correlation time each an
    estimate), else the fit of the sum when it describes the curve, else the slope lines and
    the Allan minimum (an Allan minimum at the last tau written as a bound, kind max). A
    quantization the accepted model does not have is the samples' grid's Q = grid / (fs sqrt
    12) where the samples lie on a grid, written as a bound (kind max); none otherwise. Written by datasheet.write_datasheet, which
    reads the sheet back before it is returned (the estimates and the Gauss-Markov terms are
    put in after it, and the whole read back through readable). Not measurable from a static record
    (NOT_MEASURED): taken from ``given`` (command line, printed values with units), else from
    ``base`` (a datasheet the user names), else: range the largest the model accepts (the
    budget then never saturates: saturation is left out), bandwidth the record's Nyquist
    frequency, scale_factor_error 0 and no acceleration sensitivity (left out of the budget).
    The "note" says which is which, and how each number was read.
    """
    given = dict(given or {})
    base = dict(base or {})
    values = {}
    notes = []
    for f in NOT_MEASURED:
        if given.get(f):
            values[f] = str(given[f])
            notes.append(f"{f} {values[f]} given on the command line")
        elif f in base:
            values[f] = base[f]
            notes.append(f"{f} {values[f]} from the base datasheet ({base.get('name', '?')})")
    if "range" not in values:
        values["range"] = MAX_RANGE_DPS
        notes.append(f"range not measured (a static record cannot show it): set to "
                     f"{MAX_RANGE_DPS:g} deg/s, the largest the model accepts, so the budget "
                     f"never saturates; saturation is left out of the budget")
    if "bandwidth" not in values:
        values["bandwidth"] = c.fs_hz / 2.0
        notes.append("bandwidth not measured: the record's Nyquist frequency (an upper bound; "
                     "at the budget's default conventions the bandwidth changes no number)")
    if "scale_factor_error" not in values:
        values["scale_factor_error"] = 0.0
        notes.append("scale_factor_error not measured (needs a rate table): 0, left out of "
                     "the budget")
    if "accel_sensitivity" not in values:
        notes.append("accel_sensitivity not measured (needs tilts or a centrifuge): left out "
                     "of the budget")
    chosen = datasheet_readings(a)
    values["bias"] = chosen.bias_dps
    notes.append(f"bias: the record's mean {_v(a.mean_dps)} deg/s (its sign dropped; standard "
                 f"error {_v(a.mean_se_dps)} deg/s), a turn-on bias that a start-up "
                 f"calibration would remove")
    estimates, gauss_markov = {}, None
    if chosen.model is not None:
        gauss_markov = _model_terms(c, a, chosen.model, values, estimates, notes)
    else:
        _fallback_terms(c, a, chosen, values, notes)
    source = (f"characterised from {recording_name}, axis {a.axis}: {c.n_samples} "
              f"samples at {fmt(c.fs_hz, 'g')} Hz ({fmt(c.duration_s, '.6g')} s); "
              f"overlapping ADEV at {a.curve.taus_s.size} averaging times "
              f"{fmt(a.curve.taus_s[0], '.3g')}-{fmt(a.curve.taus_s[-1], '.6g')} s, fit "
              f"window {fmt(a.fit_tau_range_s[0], '.3g')}-"
              f"{fmt(a.fit_tau_range_s[1], '.6g')} s, intervals at {100 * c.ci:.1f} %; "
              f"read: {c.source}")
    sheet = write_datasheet(name, values, source=source, note="; ".join(notes))
    if estimates or gauss_markov:
        # the estimates in their object form and the Gauss-Markov terms, in the written order
        extra = {"gauss_markov": gauss_markov} if gauss_markov else {}
        sheet = {k: estimates.get(k, v) for k, v in sheet.items() if k not in ("source", "note")}
        sheet = {**sheet, **extra, "source": source, "note": "; ".join(notes)}
        read_datasheet(readable(sheet))
    return sheet


def estimate_value(v, unit: str) -> dict:
    """An estimated datasheet value in the object form: value, "estimate", interval, level.

    ``v`` has value, low, high and ci (adev.model_reading.TermValue).

    >>> from gyro_attitude.adev.model_reading import TermValue
    >>> from gyro_attitude.report.characterise import estimate_value
    >>> estimate_value(TermValue.of(0.04, 0.01, 0.6826894921370859), "deg/s")["interval"]
    ['0.039602 deg/s', '0.040402 deg/s']
    """
    return {"value": f"{v.value:.6g} {unit}", "statistic": "estimate",
            "interval": [f"{v.low:.6g} {unit}", f"{v.high:.6g} {unit}"],
            "level": float(f"{v.ci:.4g}")}


def readable(sheet: Mapping) -> dict:
    """The datasheet as this version of datasheet.py reads it.

    Where datasheet.py knows the "estimate" kind (sensors.STATISTIC_KINDS), the sheet itself;
    where it does not yet, each estimate object reduced to its value text, so that the rest is
    checked all the same.
    """
    from ..sensors import STATISTIC_KINDS
    if "estimate" in STATISTIC_KINDS:
        return dict(sheet)
    return {k: (v["value"] if isinstance(v, Mapping) and v.get("statistic") == "estimate"
                else v) for k, v in sheet.items()}


def read_written(path) -> GyroSpec:
    """A datasheet JSON written here, read as the budget reads it (through ``readable``)."""
    sheet = json.loads(Path(path).read_text(encoding="utf-8"))
    return read_datasheet(readable(sheet))[0]


def _model_terms(c, a, m, values: dict, estimates: dict, notes: list):
    """The accepted noise model's terms: numbers into ``values`` (for write_datasheet), their
    estimate objects into ``estimates``; returns the gauss_markov entries (or None)."""
    from ..datasheet import gauss_markov_entries
    fit = m.accepted
    notes.append(f"fit window {m.window.reason}")
    notes.append(f"accepted model {m.selection.reason}")
    units = {"angle_random_walk": ("noise_density", "(deg/s)/sqrt(Hz)"),
             "bias_instability": ("bias_instability_ieee952_B", "deg/s"),
             "rate_random_walk": ("rate_random_walk", "(deg/s)/sqrt(s)")}
    for t, (f, unit) in units.items():
        if t in m.terms:
            v = m.terms[t][0]
            values[f] = v.value
            estimates[f] = estimate_value(v, unit)
            notes.append(f"{TERM_LABELS[t]} {_v(v.value)} {unit} [{_v(v.low)}, {_v(v.high)}] at "
                         f"{100 * v.ci:.1f} % (accepted model"
                         + (f", widened by sqrt(chi2/dof) = {fit.widening:.3g}"
                            if fit.widening > 1 else "") + ")")
        else:
            notes.append(f"{TERM_LABELS[t]}: not in the accepted model ({fit.label}), left out")
    for s, t in m.gauss_markov:
        notes.append(f"Gauss-Markov term sigma {_v(s.value)} deg/s [{_v(s.low)}, "
                     f"{_v(s.high)}], correlation time {_v(t.value)} s [{_v(t.low)}, "
                     f"{_v(t.high)}] (accepted model)")
    notes.append(f"bias instability: {m.bias_instability.reason}"
                 + ("" if "bias_instability" in m.terms else
                    "; the budget carries it as the Gauss-Markov terms above"))
    if "sinusoid" in m.terms:
        notes.append(sinusoid_text(m.terms["sinusoid"], "deg/s")
                     + " (named here, left out of the datasheet's terms)")
    if "rate_ramp" in m.terms:
        notes.append(f"{TERM_LABELS['rate_ramp']} {_v(m.terms['rate_ramp'][0].value)} "
                     f"{TERM_UNITS['rate_ramp']}: the gyro model has no such term, named here "
                     f"and left out of the budget")
    if "quantization" in m.terms:
        v = m.terms["quantization"][0]
        values["quantization"] = v.value
        estimates["quantization"] = estimate_value(v, "deg")
        notes.append(f"{TERM_LABELS['quantization']} {_v(v.value)} deg [{_v(v.low)}, "
                     f"{_v(v.high)}] at {100 * v.ci:.1f} % (accepted model; the budget carries "
                     f"it in closed form only)")
    elif math.isfinite(a.grid_step_dps):
        _grid_quantization(a, values, notes)
    notes.append(f"turn-on bias standard error {_v(m.mean_se_dps)} deg/s (the accepted "
                 f"model's ADEV at the record length)")
    intervals = [tuple((v.low, v.high, v.ci) for v in pair) for pair in m.gauss_markov]
    return (gauss_markov_entries([(s.value, t.value) for s, t in m.gauss_markov], intervals)
            if m.gauss_markov else None)


def _grid_quantization(a, values: dict, notes: list) -> None:
    """The samples' grid's Q into ``values``, a bound (kind max): the most the grid can
    contribute with the -1 slope (adev.output_grid)."""
    values["quantization"] = {"value": f"{a.quantization_grid_deg:.6g} deg", "statistic": "max"}
    notes.append(f"quantization Q = {_v(a.quantization_grid_deg)} deg from the samples' grid "
                 f"of {_v(a.grid_step_dps)} deg/s (Q = grid / (fs sqrt 12)), a bound: the most "
                 f"the grid can contribute with the -1 slope (for a rate output rounded to the "
                 f"grid its rounding is white and inside N instead); the budget carries it in "
                 f"closed form only")


def _fallback_terms(c, a, chosen, values: dict, notes: list) -> None:
    """The fit of the sum, else the slope lines, when the accepted model does not describe."""
    q = a.fit_quality
    if a.model is not None:
        notes.append(f"the accepted noise model does not describe the curve: "
                     f"{a.model.selection.reason}; {a.model.advice}")
    how = "fit of the sum" if chosen.from_fit else "slope line"
    if not chosen.from_fit:
        notes.append(f"{q.reason}; its coefficients are not used: the slope-line readings are "
                     f"(the Allan minimum for the bias instability)")
    for t, f in _SHEET.items():
        s = chosen.terms[t]
        r = s.reading
        if s.kind == "bound":
            values["bias_instability"] = {"value": f"{s.value:.6g} deg/s", "statistic": "max"}
            notes.append(f"bias_instability: a bound, {a.model.bias_instability.reason}")
        elif s.kind == "allan_minimum":
            values["bias_instability"] = s.value
            notes.append(f"bias_instability: the Allan minimum {_v(s.value)} deg/s "
                         f"({_v(s.value * _DPS_TO_DPH)} deg/h) at "
                         f"{fmt(a.allan_min_tau_s, '.3g')} s, IEEE 952's B = "
                         f"{term_text(r, c.ci)} (slope line)")
        elif s.kind in ("fit", "slope"):
            values[f] = s.value
            notes.append(f"{TERM_LABELS[t]} {term_text(r, c.ci)} ({how})")
        else:
            notes.append(f"{TERM_LABELS[t]} {term_text(r, c.ci)} ({how}): left out of the "
                         f"budget")
    if chosen.terms["angle_random_walk"].kind == "upper_bound":
        values["noise_density"] = chosen.terms["angle_random_walk"].value
        notes.append("noise_density is the upper bound above (the format needs one)")
    if math.isfinite(a.grid_step_dps):
        _grid_quantization(a, values, notes)
    else:
        notes.append(f"{TERM_LABELS['quantization']} {term_text(a.fit['quantization'], c.ci)}:"
                     f" no output grid in the samples, left out of the budget")
    notes.append(f"{TERM_LABELS['rate_ramp']} {term_text(a.fit['rate_ramp'], c.ci)}: the model "
                 f"has no such term, left out of the budget")


def file_stem(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]", "_", text)


def plot_axis(c: Characterisation, a: AxisCharacterisation, title: str | None = None):
    """The ADEV of one axis with its interval, the fitted terms and the slope-line readings."""
    fig, ax = plt.subplots(figsize=(8.0, 4.6))
    cv = a.curve
    ax.fill_between(cv.taus_s, cv.ci_low_dps, cv.ci_high_dps, color=OKABE_ITO["black"],
                    alpha=0.12, lw=0, label=f"{100 * c.ci:.1f} % interval (edf)")
    ax.plot(cv.taus_s, cv.adev_dps, color=OKABE_ITO["black"], lw=1.4, marker="o", ms=2.5,
            label="overlapping ADEV")
    q = a.fit_quality
    verdict = (f"{'describes' if q.describes else 'does NOT describe'} the curve:\n"
               f"chi2/dof {fmt(q.chi2_per_dof, '.3g')}, outside the\ninterval at "
               f"{q.n_outside} of {q.n_points} taus")
    if np.all(np.isfinite(a.fit_model_adev_dps)):
        ax.plot(cv.taus_s, a.fit_model_adev_dps, color=OKABE_ITO["blue"], lw=1.2, ls="--",
                label="fit of the sum" + ("" if q.describes else " (not used)") + "\n"
                + verdict)
    shapes = term_avar_shapes(cv.taus_s)
    for t in TERMS:
        r = a.fit[t]
        if r.resolved:
            ax.plot(cv.taus_s, r.value * np.sqrt(shapes[t]), color=_TERM_COLOURS[t], lw=1.0,
                    ls=":", label=f"{_SYMBOL[t]} fit: {_v(r.value)} {TERM_UNITS[t]}")
        s = a.slope[t]
        if s.resolved and t != "bias_instability":
            tau = s.tau_s
            y = s.value * math.sqrt(float(term_avar_shapes(np.array([tau]), [t])[t][0]))
            ax.plot([tau], [y], marker="D", ms=5, color=_TERM_COLOURS[t], ls="none",
                    markeredgecolor="black",
                    label=f"{_SYMBOL[t]} slope {TERM_SLOPES[t]:+g} line: {_v(s.value)}")
    ax.plot([a.allan_min_tau_s], [a.allan_min_dps], marker="v", ms=7, ls="none",
            color=OKABE_ITO["yellow"], markeredgecolor="black",
            label=f"Allan minimum {_v(a.allan_min_dps * _DPS_TO_DPH)} deg/h")
    lo, hi = a.fit_tau_range_s
    if lo > cv.taus_s[0] * (1 + 1e-9) or hi < cv.taus_s[-1] * (1 - 1e-9):
        for edge in (lo, hi):
            ax.axvline(edge, color=OKABE_ITO["blue"], lw=0.8, ls="-.", alpha=0.6)
        ax.plot([], [], color=OKABE_ITO["blue"], lw=0.8, ls="-.", alpha=0.6,
                label=f"fit window {fmt(lo, '.3g')}-{fmt(hi, '.4g')} s")
    log_axes(ax)
    ax.set_xlabel(r"averaging time $\tau$ (s)")
    ax.set_ylabel(r"Allan deviation $\sigma(\tau)$ (deg/s)")
    ax.set_title(title or f"axis {a.axis}: {c.n_samples:,} samples at {fmt(c.fs_hz, 'g')} Hz"
                 + ("" if q.describes else "\nthe fit of the sum does not describe the curve: "
                    "its coefficients are not used"), fontsize=None if q.describes else 9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    fixed_layout(fig, left_in=0.8, right_in=3.2, bottom_in=0.55,
                 top_in=0.35 if q.describes else 0.5)
    return fig


def write_outputs(c: Characterisation, out_dir, stem: str, recording_name: str,
                  given: Mapping[str, str] | None = None, base: Mapping | None = None,
                  name: str | None = None, sheets: Mapping[str, dict] | None = None) -> dict:
    """Figure, CSVs, datasheet and summary of every axis under ``out_dir``.

    Files: figures/<stem>-<axis>.png/.svg, results/<stem>-<axis>-adev.csv,
    results/<stem>-<axis>-terms.csv, results/<stem>-<axis>.json (the datasheet) and
    results/<stem>.txt (summary_text). Each is written atomically. The datasheets are
    ``sheets`` (axis -> the mapping ``datasheet`` gave, already read back) when given, else
    made here by ``datasheet`` with ``given``, ``base`` and ``name``.

    Returns
    -------
    dict axis -> dict kind -> Path, and "summary" -> Path
    """
    out_dir = Path(out_dir)
    paths = {}
    for a in c.axes:
        s = f"{file_stem(stem)}-{file_stem(a.axis)}"
        fig = plot_axis(c, a)
        png, svg = savefig(fig, out_dir / "figures" / s)
        adev = write_table(out_dir / "results" / f"{s}-adev.csv", adev_rows(a))
        terms = write_table(out_dir / "results" / f"{s}-terms.csv", term_rows(c, a))
        sheet = (sheets[a.axis] if sheets is not None else
                 datasheet(c, a, name=f"{name or stem} {a.axis}", recording_name=recording_name,
                           given=given, base=base))
        js = atomic_write_text(out_dir / "results" / f"{s}.json",
                               json.dumps(sheet, indent=2, ensure_ascii=False) + "\n")
        paths[a.axis] = {"figure": png, "svg": svg, "adev": adev, "terms": terms,
                         "datasheet": js}
    paths["summary"] = atomic_write_text(out_dir / "results" / f"{file_stem(stem)}.txt",
                                         summary_text(c))
    return paths

