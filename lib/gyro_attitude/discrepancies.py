"""Why the published numbers differ from a face-value reproduction, and the comparison table.

The paper's unstated choices are treated as hypotheses (comparison.HYPOTHESES). This module
collects the figure notebooks' reproduced numbers, evaluates the hypotheses, reads off what each
published number implies about the gyro's parameters under the chosen explanation (so that two
figures contradicting each other show up as two different implied values of one datasheet
parameter), writes the notes of the table, and writes results/comparison.csv and .md.

API
---
reproduced_values
    quantity -> value from every results/*.csv.
hypothesis_rows
    One row per hypothesis: free factor, ids explained, predictions that hold.
implied_parameters
    What each published number implies for B, S or dK/K under an explanation.
explained_values
    Every numeric id's noise-free value under the explanation (the table's `explained`).
noise_sigma_under, simulated_under
    The noise std under the explanation, and one seeded simulation under it, per id.
notes_for
    The one-sentence note of each numeric row, computed from the numbers.
write_comparison
    results/comparison.csv and results/comparison.md with its summary line.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Mapping

import numpy as np

from . import comparison as cmp
from .experiment import DEFAULT_FS_HZ, DEFAULT_MINOR_STEPS
from .published import load_published
from .report import atomic_write_text, format_value, read_rows
from .sensors import (Conventions, accel_sensitivity_rps_per_ms2, bias_rps, get_gyro,
                      scale_factor_error, span_dps)
from .units import RAD

__all__ = ["reproduced_values", "hypothesis_rows", "implied_parameters", "explained_values",
           "notes_for", "write_comparison", "published_numbers", "summary_counts",
           "noise_sigma_under", "simulated_under"]


def published_numbers() -> dict[str, float]:
    """id -> published value, numeric rows only."""
    return {p["id"]: p["value"] for p in load_published() if p["id"] in cmp.CASES}


def reproduced_values(results_dir: "str | Path") -> dict[str, float]:
    """quantity -> value from every CSV in results_dir with columns quantity, value, unit."""
    out = {}
    for path in sorted(Path(results_dir).glob("*.csv")):
        with open(path, newline="") as f:
            header = f.readline().strip().split(",")
        if header[:2] != ["quantity", "value"]:
            continue
        for r in read_rows(path):
            if isinstance(r["value"], float):
                out[r["quantity"]] = r["value"]
    return out


def hypothesis_rows(published: Mapping[str, float] | None = None) -> list[dict]:
    """Each hypothesis: its fitted factor and how many published numbers it explains."""
    published = published or published_numbers()
    rows = []
    for h in cmp.HYPOTHESES:
        e = cmp.evaluate_hypothesis(h, published)
        rows.append(dict(hypothesis=h.name, description=h.description,
                         free_factors=int(h.fit_time_scale), time_scale=e["time_scale"],
                         fitted_on=len(h.train), explained=e["n_within"], of=len(published),
                         predictions_within=e["n_test_within"], predictions=e["n_test"],
                         _evaluation=e))
    return rows


def implied_parameters(hypothesis: cmp.Hypothesis, time_scale: float,
                       published: Mapping[str, float] | None = None) -> dict[str, dict]:
    """The datasheet value each single-source published number implies under an explanation.

    For a bias id the implied bias in % of span, for a scale id the implied dK/K in %, for an
    acceleration id the implied S in (deg/s)/g, each next to Table 1's value: the ratio is 1
    where the number agrees with Table 1 under the explanation. First order: error = -x t with
    t = time_scale x 10 s.
    """
    published = published or published_numbers()
    conv = hypothesis.conventions
    t = time_scale * cmp.PAPER_DURATION_S
    out = {}
    for i, v in published.items():
        c = cmp.CASES[i]
        spec = get_gyro(c.gyro)
        s = c.sources
        if s.bias and not (s.scale_factor or s.accel):
            table = bias_rps(spec, conv) * RAD
            implied = -v / t
            out[i] = dict(parameter="bias", unit="% of span",
                          implied=implied / span_dps(spec, conv) * 100 / conv.bias_fraction,
                          table=spec.bias_pct_span, ratio=implied / table if table else np.inf)
        elif s.scale_factor and not (s.bias or s.accel):
            table = scale_factor_error(spec, conv)
            implied = -v / (c.rate_dps * t)
            out[i] = dict(parameter="scale factor error", unit="%", implied=implied * 100,
                          table=spec.scale_factor_error_pct,
                          ratio=implied / table if table else np.inf)
        elif s.accel and not (s.bias or s.scale_factor):
            table = accel_sensitivity_rps_per_ms2(spec, conv) * RAD * c.accel_ms2
            implied = -v / t
            out[i] = dict(parameter="acceleration sensitivity", unit="(deg/s)/g",
                          implied=implied / c.accel_ms2 * conv.g_ms2,
                          table=spec.accel_sensitivity_dps_per_g,
                          ratio=implied / table if table else np.inf)
    return out


def explained_values(hypothesis: cmp.Hypothesis, time_scale: float,
                     published: Mapping[str, float] | None = None) -> dict[str, float]:
    """Every numeric id's noise-free value under the explanation (conventions, c x 10 s), deg.

    The explanation is one of the deterministic terms: a single noise realisation of the paper
    cannot be re-drawn, so the `explained` column is the exact closed form (the noise's size
    under the explanation is reported beside it by simulated_under and noise_sigma_under).
    """
    published = published or published_numbers()
    return {i: cmp.case_closed_form_deg(i, hypothesis.conventions,
                                        time_scale * cmp.PAPER_DURATION_S) for i in published}


def noise_sigma_under(hypothesis: cmp.Hypothesis, time_scale: float,
                      published: Mapping[str, float] | None = None) -> dict[str, float]:
    """The closed-form noise std of each id's roll error under the explanation, deg."""
    published = published or published_numbers()
    return {i: cmp.case_noise_sigma_deg(i, hypothesis.conventions,
                                        time_scale * cmp.PAPER_DURATION_S) for i in published}


def simulated_under(hypothesis: cmp.Hypothesis, time_scale: float,
                    seeds: Mapping[str, int] | None = None, **options) -> dict[str, float]:
    """Every numeric id simulated (one seeded realisation) under the explanation, deg.

    The duration c x 10 s is snapped to whole attitude updates (at most half an update, 2 ms
    at the defaults). seeds: id -> noise seed (default: the figure number, as in the figure
    notebooks).
    """
    conv = hypothesis.conventions
    fs = options.pop("fs_hz", DEFAULT_FS_HZ)
    step = options.get("minor_steps", DEFAULT_MINOR_STEPS)
    duration = max(1, round(time_scale * cmp.PAPER_DURATION_S * fs / step)) * step / fs
    out = {}
    for i, c in cmp.CASES.items():
        seed = (seeds or {}).get(i, int(c.figure[3:]))
        out[i] = cmp.case_simulated_deg(
            i, duration_s=duration, fs_hz=fs, span=conv.span,
            disturbed_axes=conv.disturbed_axes, bias_fraction=conv.bias_fraction,
            scale_factor_fraction=conv.scale_factor_fraction, noise=conv.noise,
            seed=seed, **options)
    return out


def _fig11_vs_fig14(published: Mapping[str, float]) -> tuple[float, float]:
    """MEMS scale-factor term implied by Fig. 11's pair (half the difference) and by Fig. 14."""
    half_diff = (published["fig11.mems.total.m50"] - published["fig11.mems.total.p50"]) / 2
    fig14 = (published["fig14.mems.scale.m50"] - published["fig14.mems.scale.p50"]) / 2
    return half_diff, fig14


def notes_for(values: Mapping[str, float], explained: Mapping[str, float],
              hypothesis: cmp.Hypothesis, time_scale: float,
              published: Mapping[str, float] | None = None) -> dict[str, str]:
    """One sentence per numeric id, from the numbers (nothing typed but the wording)."""
    published = published or published_numbers()
    implied = implied_parameters(hypothesis, time_scale, published)
    h_short = hypothesis.name.split(" ")[0]
    notes = {}
    # implied parameter per (gyro, parameter) over all ids, to spot contradictions
    by_param: dict[tuple, list] = {}
    for i, d in implied.items():
        by_param.setdefault((cmp.CASES[i].gyro, d["parameter"]), []).append((i, d))
    for i, p in published.items():
        rep = values[i]
        exp = explained.get(i)
        face = p / rep
        if abs(face - 1) <= cmp.REL_TOL:
            notes[i] = f"matches Table 1 at face value (paper/reproduced = {face:.3f})"
            continue
        if exp is not None and abs(p / exp - 1) <= cmp.REL_TOL:
            notes[i] = (f"face value is {1 / face:.3g}x the paper; under {h_short} (span = "
                        f"{hypothesis.conventions.span}, c = {time_scale:.3f}) paper/explained "
                        f"= {p / exp:.3f}")
            continue
        ratio_exp = p / exp if exp else np.inf
        if i in implied:
            d = implied[i]
            others = [(j, e) for j, e in by_param[(cmp.CASES[i].gyro, d["parameter"])]
                      if j != i]
            disagree = [(j, e) for j, e in others
                        if abs(e["implied"] / d["implied"] - 1) > cmp.REL_TOL]
            if disagree:
                j, e = disagree[0]
                notes[i] = (f"implies {d['parameter']} {d['implied']:.3g} {d['unit']} under "
                            f"{h_short}, {d['ratio']:.3g}x Table 1's {d['table']:g}, while "
                            f"{j} implies {e['implied']:.3g}: the paper's figures disagree")
            elif others:
                j, e = others[0]
                notes[i] = (f"implies {d['parameter']} {d['implied']:.3g} {d['unit']} under "
                            f"{h_short}, {d['ratio']:.3g}x Table 1's {d['table']:g}, as {j} "
                            f"does ({e['implied']:.3g}): a consistent extra factor that no "
                            f"stated unit or convention gives (unexplained)")
            else:
                notes[i] = (f"implies {d['parameter']} {d['implied']:.3g} {d['unit']} under "
                            f"{h_short}, {d['ratio']:.3g}x Table 1's {d['table']:g}; no stated "
                            f"unit or convention gives that factor (unexplained)")
        elif i.startswith("fig11.mems.total"):
            hd, f14 = _fig11_vs_fig14(published)
            notes[i] = (f"paper/explained = {ratio_exp:.3g}: Fig. 11's two values imply a "
                        f"scale-factor term of {hd:.3f} deg at 50 deg/s, Fig. 14 says {f14:g} "
                        f"and the laser pins c to 1e-3 precision, so the small difference "
                        f"at -50 deg/s cannot be matched (unexplained)")
        else:
            notes[i] = f"paper/explained = {ratio_exp:.3g} under {h_short} (unexplained)"
    return notes


def summary_counts(rows) -> dict[str, int]:
    """How many rows have each status."""
    out: dict[str, int] = {}
    for r in rows:
        out[r["status"]] = out.get(r["status"], 0) + 1
    return out


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        return "inf" if not np.isfinite(v) else format_value(v)
    return str(v)


def write_comparison(rows, csv_path: "str | Path", md_path: "str | Path",
                     hypothesis: cmp.Hypothesis, time_scale: float) -> str:
    """Write the table as CSV and Markdown; returns the summary line."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cmp.TABLE_COLUMNS)
    for r in rows:
        w.writerow([_fmt(r[c]) for c in cmp.TABLE_COLUMNS])
    atomic_write_text(csv_path, buf.getvalue())
    num = [r for r in rows if r["id"] in cmp.CASES]
    cl = [r for r in rows if r["id"] not in cmp.CASES]
    n = summary_counts(num)
    c = summary_counts(cl)
    summary = (f"Of the paper's {len(num)} numbers, {n.get('reproduced', 0)} reproduce at face "
               f"value, {n.get('explained', 0)} more are explained by {hypothesis.name} "
               f"(span = {hypothesis.conventions.span}, time scale c = {time_scale:.4f}), and "
               f"{n.get('not reproduced', 0)} are not reproduced. Of its {len(cl)} qualitative "
               f"claims, {c.get('holds', 0)} hold, {c.get('partly', 0)} hold partly and "
               f"{c.get('does not hold', 0)} do not hold"
               + (f" ({c['not evaluated']} not evaluated)" if c.get("not evaluated") else "")
               + ".")

    def md(v, sig=4):
        if v is None:
            return ""
        if isinstance(v, (float, np.floating)):
            return "inf" if not np.isfinite(v) else f"{v:.{sig}g}"
        return str(v).replace("|", "/")

    lines = ["# Comparison: every number the paper quotes, reproduced", "", f"**{summary}**",
             "", "Generated by notebooks/discrepancies.ipynb (`make figures`); `reproduced` is "
             "the library's defaults under the paper's stated conditions (Table 1 at face "
             "value, 10 s), `explained` the same experiment under the explanation above. "
             "Rule: reproduced within 5 % (or inside the +-3 sigma noise band for "
             "noise-dominated values), explained within 5 % under the explanation only.", "",
             "| " + " | ".join(cmp.TABLE_COLUMNS) + " |",
             "|" + "---|" * len(cmp.TABLE_COLUMNS)]
    for r in rows:
        lines.append("| " + " | ".join(md(r[c]) for c in cmp.TABLE_COLUMNS) + " |")
    atomic_write_text(md_path, "\n".join(lines) + "\n")
    return summary


def noise_deviation_rows(hypothesis: cmp.Hypothesis, time_scale: float,
                         published: Mapping[str, float] | None = None) -> list[dict]:
    """For each noisy id: published minus the explanation's noise-free value, in noise sigmas,
    under every noise convention (what the paper's single realisations say about its noise)."""
    from .sensors import NOISE_CONVENTIONS
    published = published or published_numbers()
    det = explained_values(hypothesis, time_scale, published)
    rows = []
    for i, p in published.items():
        if not cmp.CASES[i].sources.noise:
            continue
        row = dict(id=i, published=p, noise_free=det[i], deviation=p - det[i])
        for name in NOISE_CONVENTIONS:
            conv = hypothesis.conventions.replace(noise=name)
            sig = cmp.case_noise_sigma_deg(i, conv, time_scale * cmp.PAPER_DURATION_S)
            row[f"z[{name}]"] = (p - det[i]) / sig if sig else np.inf
        rows.append(row)
    return rows


def conclusion_markdown(hyp_rows, table_rows, hypothesis: cmp.Hypothesis, time_scale: float,
                        noise_rows) -> str:
    """The discrepancies notebook's conclusion, in plain words, from the numbers."""
    best = next(r for r in hyp_rows if r["hypothesis"] == hypothesis.name)
    h0 = hyp_rows[0]
    num = [r for r in table_rows if r["id"] in cmp.CASES]
    face = [abs(r["published"] / r["reproduced"]) for r in num]
    unexplained = [r for r in num if r["status"] == "not reproduced"]
    lines = [
        f"- At face value (Table 1, span = 2 x range, 10 s) {h0['explained']} of the "
        f"{h0['of']} published numbers reproduce within 5 %; paper/reproduced ranges from "
        f"{min(face):.3g} to {max(face):.3g}, most between 0.19 and 0.41 for the bias and "
        "scale-factor numbers.",
        f"- **{hypothesis.name}**: {hypothesis.description}. The one free factor, fitted on the "
        f"{best['fitted_on']} bias numbers, is c = {time_scale:.4f} (the runs behave as if they "
        f"lasted {time_scale * cmp.PAPER_DURATION_S:.2f} s, or as if {time_scale:.0%} of the "
        "datasheet maxima were used: the quoted numbers cannot tell these apart). It then "
        f"predicts {best['predictions_within']} of the other {best['predictions']} numbers "
        f"within 5 %: {best['explained']} of {best['of']} in all.",
    ]
    for r in hyp_rows:
        if r["hypothesis"] != hypothesis.name:
            lines.append(f"  - {r['hypothesis']}: {r['explained']} of {r['of']} within 5 % "
                         f"(c = {r['time_scale']:.4f}, {r['free_factors']} free factor(s)).")
    lines.append(f"- Not explained by any hypothesis ({len(unexplained)}):")
    for r in unexplained:
        lines.append(f"  - `{r['id']}` (paper {r['published']:g} deg): {r['note']}.")
    optical = [r for r in noise_rows if cmp.CASES[r["id"]].gyro != "MEMS"]
    if optical:
        from scipy.stats import norm
        conv_names = [k[2:-1] for k in optical[0] if k.startswith("z[")]
        zmax = {n: max(abs(r[f"z[{n}]"]) for r in optical) for n in conv_names}
        fog = [r for r in optical if cmp.CASES[r["id"]].gyro == "FOG"]
        p_fog = float(np.prod([2 * norm.cdf(abs(r["z[sqrt_fs]"])) - 1 for r in fog]))
        lines.append(
            "- Noise, read from the optical gyros' totals (Figs. 12-13, where every deterministic "
            "term is explained; the MEMS totals carry the unexplained terms above): the largest "
            "|published - noise-free| in noise sigmas is "
            + ", ".join(f"{zmax[n]:.2g} for `{n}`" for n in conv_names)
            + f". A convention beyond 3 sigma is ruled out ("
            + (", ".join(f"`{n}`" for n in conv_names if zmax[n] > 3) or "none")
            + f"). The FOG pair sits so close to its noise-free values that two realisations "
            f"under the default would land that close with probability {p_fog:.1g}: the paper's "
            "FOG noise was much smaller than N sqrt(t), or those values were read from the "
            "curves' trend; four numbers cannot pin the noise convention down.")
    return "\n".join(lines)
