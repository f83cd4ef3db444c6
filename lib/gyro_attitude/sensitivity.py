"""How much each reproduced number depends on what the paper does not say (issue 5).

The paper states neither its sample rate, nor its minor steps per attitude update, nor its Taylor
truncation order, nor how it turned the noise density into samples, nor what "span" means in
"bias in percent of span" beyond a phrase, nor which gyros of the triad carried the errors, nor
whether its model had dynamics or a coning term, nor its noise realisation. This module varies
each of those choices **one at a time** from the library defaults and recomputes every numeric
id of data/published.csv (comparison.CASES), so a reader sees which conclusions survive any
reasonable choice and which hinge on one.

How each value is computed
--------------------------
Integrator choices (``fs_hz``, ``minor_steps``, ``taylor_order``, ``coning``)
    simulated for every id: the closed forms assume an exact integrator, which is what these
    choices test. Noise-free ids sharing a gyro and error sources run as one batch
    (experiment.simulate over a batch of profiles); ids with noise run one by one through
    comparison.case_simulated_deg, so each has exactly the realisation of that function.
Model choices (``noise``, ``span``, ``disturbed_axes``, ``bandlimit``, ``seed``)
    ids with noise (the "total" ids of Figs. 11-13): simulated, one by one.
    noise-free ids: exact closed form (comparison.case_closed_form_deg). ``span`` and
    ``disturbed_axes`` change only deterministic terms, which the closed form has exactly;
    ``noise`` and ``seed`` act on a term that is off; a band limit started in steady state passes
    the constant rates of these runs unchanged (tests/test_sensitivity.py checks that by
    simulation), so the closed form is the same as for the default.
A relative change is always taken against the default computed **by the same method**, so a
closed-form value is never compared with a simulated one (they differ by rounding, ~1e-11).

API
---
CHOICES, CHOICE_LABELS, INTEGRATOR_CHOICES, MODEL_CHOICES
    The varied choices, their plot labels, and how each is computed (see above).
DEFAULTS, DEFAULT_VARIANTS
    The default of each choice (experiment.DEFAULT_FS_HZ and experiment.run_options' defaults)
    and the variants tried by default.
ROBUST_REL, NEGLIGIBLE_REL
    1 %: a value is robust if no choice moves it by as much; 1e-9: below it a change is
    negligible (floating-point rounding, or a truncation error of that size).
TABLE_COLUMNS
    Columns of results/sensitivity.csv (report.write_rows(..., columns=TABLE_COLUMNS)).
NUMERIC_IDS, is_noisy, method_of, variant_label, resolve_variants
    The ids, which carry noise, how an (id, choice) is computed, printable variants, and the
    validated variant lists.
sensitivity_table
    The tidy table: one row per (id, choice, variant) with value, default and relative change.
max_abs_change
    Largest |relative change| per id and choice (the heat map's matrix) and the variant behind it.
plot_heatmap
    Heat map ids x choices of max_abs_change, log colour scale, house style.
what_we_see_markdown
    The computed conclusion: robust ids, ids that hinge on a choice (which, and by how much),
    and a summary per choice.
taylor_update_angle_rad, taylor_drift_deg, taylor_change_deg
    The angle a Taylor-truncated, renormalised update rotates through; the angle error a
    constant-rate run accumulates because of it; and the change it predicts for a scale-factor-
    only id (the truncation error the Taylor-order rows are judged by).
"""

from __future__ import annotations

import inspect
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import attitude, comparison, experiment
from .comparison import CASES, PAPER_DURATION_S, case_closed_form_deg, case_simulated_deg
from .experiment import DEFAULT_FS_HZ, constant_profile, n_samples, run_options, simulate
from .sensors import (NOISE_CONVENTIONS, Conventions, ErrorSources, get_gyro,
                      scale_factor_error)
from .units import DEG, RAD

__all__ = ["CHOICES", "CHOICE_LABELS", "INTEGRATOR_CHOICES", "MODEL_CHOICES", "DEFAULTS",
           "DEFAULT_VARIANTS", "ROBUST_REL", "NEGLIGIBLE_REL", "TABLE_COLUMNS", "NUMERIC_IDS",
           "is_noisy", "method_of", "variant_label", "resolve_variants", "sensitivity_table",
           "max_abs_change", "plot_heatmap", "what_we_see_markdown", "taylor_update_angle_rad",
           "taylor_drift_deg", "taylor_change_deg"]

INTEGRATOR_CHOICES = ("fs_hz", "minor_steps", "taylor_order", "coning")
MODEL_CHOICES = ("noise", "span", "disturbed_axes", "bandlimit", "seed")
CHOICES = ("fs_hz", "minor_steps", "taylor_order", "noise", "span", "disturbed_axes",
           "bandlimit", "coning", "seed")
CHOICE_LABELS = {
    "fs_hz": "sample rate", "minor_steps": "minor steps", "taylor_order": "Taylor order",
    "noise": "noise convention", "span": "span", "disturbed_axes": "disturbed axes",
    "bandlimit": "band limit", "coning": "coning term", "seed": "noise seed",
}

_RUN_DEFAULTS = {k: p.default for k, p in inspect.signature(run_options).parameters.items()}
DEFAULTS: dict[str, Any] = {"fs_hz": DEFAULT_FS_HZ,
                            **{c: _RUN_DEFAULTS[c] for c in CHOICES if c != "fs_hz"}}
DEFAULTS["disturbed_axes"] = tuple(DEFAULTS["disturbed_axes"])

DEFAULT_VARIANTS: dict[str, tuple] = {
    "fs_hz": (100.0, 200.0, 500.0, 1000.0, 2000.0),
    "minor_steps": (1, 2, 4, 8),
    "taylor_order": (2, 4, None),
    "noise": tuple(NOISE_CONVENTIONS),
    "span": ("full", "range"),
    "disturbed_axes": ((0, 1, 2), (0,)),
    "bandlimit": (False, True),
    "coning": (True, False),
    "seed": tuple(range(10)),
}

ROBUST_REL = 0.01
NEGLIGIBLE_REL = 1e-9
TABLE_COLUMNS = ("quantity", "id", "choice", "variant", "method", "value", "default_value",
                 "rel_change", "unit")

NUMERIC_IDS: tuple[str, ...] = tuple(CASES)
SIMULATED, CLOSED_FORM = "simulated", "closed form"


def is_noisy(id_: str) -> bool:
    """True if the id's experiment has the noise term on (the "total" ids of Figs. 11-13)."""
    return bool(comparison.CASES[_check_id(id_)].sources.noise)


def method_of(id_: str, choice: str) -> str:
    """How a variant of ``choice`` is computed for ``id_``: "simulated" or "closed form"."""
    _check_choice(choice)
    if choice in INTEGRATOR_CHOICES or is_noisy(id_):
        return SIMULATED
    return CLOSED_FORM


def variant_label(choice: str, variant: Any) -> str:
    """A short printable form of a variant: "1000 Hz", "exact", "(0,)", "sqrt_fs", ..."""
    _check_choice(choice)
    if choice == "fs_hz":
        return f"{float(variant):g} Hz"
    if choice == "taylor_order":
        return "exact" if variant is None else f"order {int(variant)}"
    if choice == "disturbed_axes":
        return "(" + ",".join(str(int(a)) for a in variant) + ("," if len(variant) == 1 else "") \
            + ")"
    if choice in ("bandlimit", "coning"):
        return "on" if variant else "off"
    return str(variant)


def _check_choice(choice: str) -> None:
    if choice not in CHOICES:
        raise ValueError(f"choice: unknown choice {choice!r}; allowed: {', '.join(CHOICES)}")


def _check_id(id_: str) -> str:
    if id_ not in comparison.CASES:
        raise ValueError(f"ids: unknown numeric id {id_!r}; allowed: {', '.join(CASES)}")
    return id_


def _normalise(choice: str, v: Any) -> Any:
    """One variant in canonical form (so that equal choices compare equal)."""
    if choice == "fs_hz":
        try:
            return float(v)
        except (TypeError, ValueError):
            raise ValueError(f"fs_hz_variants: each must be a number in Hz, got {v!r}") from None
    if choice == "disturbed_axes":
        return tuple(sorted(int(a) for a in v))
    if choice in ("bandlimit", "coning"):
        if not isinstance(v, (bool, np.bool_)):
            raise ValueError(f"{choice}_variants: each must be True or False, got {v!r}")
        return bool(v)
    if choice in ("minor_steps", "seed") and isinstance(v, (int, np.integer)) \
            and not isinstance(v, bool):
        return int(v)
    if choice == "taylor_order" and v is not None and isinstance(v, (int, np.integer)) \
            and not isinstance(v, bool):
        return int(v)
    return v


def resolve_variants(variants: Mapping[str, Sequence] | None = None,
                     seed: int | None = None, duration_s: float = PAPER_DURATION_S
                     ) -> tuple[dict[str, Any], dict[str, tuple]]:
    """The default configuration and the validated variant list of every choice.

    Parameters
    ----------
    variants : mapping choice -> sequence, optional
        Variants to try; a missing choice (or None) takes DEFAULT_VARIANTS. A choice's
        default is added in front when the list lacks it (it is the reference).
    seed : int, optional
        The default configuration's noise seed (default DEFAULTS["seed"], i.e. 0).
    duration_s : float
        Run length, s: every sample rate tried must give a whole number of updates at the
        default minor steps, and every minor-step count at the default sample rate.

    Returns
    -------
    base : dict
        The default value of every choice.
    lists : dict choice -> tuple
        Variants, default first, duplicates removed, each checked by experiment.run_options.

    Raises
    ------
    ValueError
        Unknown choice, invalid variant, or a sample rate whose run length is not a multiple of
        the minor steps (naming the parameter).
    """
    variants = dict(variants or {})
    for c in variants:
        _check_choice(c)
    base = dict(DEFAULTS)
    if seed is not None:
        base["seed"] = _normalise("seed", seed)
    lists = {}
    for c in CHOICES:
        given = variants.get(c)
        vals = DEFAULT_VARIANTS[c] if given is None else given
        if isinstance(vals, (str, bytes)) or not isinstance(vals, Iterable):
            raise ValueError(f"{c}_variants: must be a list of variants, got {vals!r}")
        out = [base[c]]
        for v in vals:
            v = _normalise(c, v)
            if v not in out:
                out.append(v)
        for v in out:
            _options({**base, c: v})          # validates the variant (ValueError names it)
        lists[c] = tuple(out)
    for fs in lists["fs_hz"]:
        _check_length(duration_s, fs, base["minor_steps"])
    for ms in lists["minor_steps"]:
        _check_length(duration_s, base["fs_hz"], ms)
    return base, lists


def _options(config: Mapping[str, Any]) -> dict:
    """run_options keyword arguments of a configuration (validated)."""
    opts = {k: config[k] for k in CHOICES if k != "fs_hz"}
    opts["disturbed_axes"] = tuple(opts["disturbed_axes"])
    run_options(**opts)
    return opts


def _check_length(duration_s: float, fs_hz: float, minor_steps: int) -> None:
    try:
        n = n_samples(duration_s, fs_hz)
    except ValueError as e:
        raise ValueError(f"fs_hz_variants: {e}") from None
    if n % minor_steps:
        raise ValueError(f"fs_hz_variants / minor_steps_variants: {duration_s:g} s at "
                         f"{fs_hz:g} Hz is {n} samples, not a multiple of {minor_steps} minor "
                         "steps")


def _key(config: Mapping[str, Any]) -> tuple:
    return tuple((k, config[k]) for k in CHOICES)


class _Evaluator:
    """Computes and caches values of ids under configurations, by either method."""

    def __init__(self, ids: Sequence[str], duration_s: float):
        self.ids = list(ids)
        self.duration_s = float(duration_s)
        self.cache: dict[tuple, float] = {}
        # noise-free ids batched by (gyro, sources): one simulate call per group
        self.groups: dict[tuple, list[str]] = {}
        for i in self.ids:
            if not is_noisy(i):
                c = CASES[i]
                self.groups.setdefault((c.gyro, c.sources), []).append(i)

    def value(self, id_: str, config: Mapping[str, Any], method: str) -> float:
        key = (id_, method, _key(config))
        if key not in self.cache:
            if method == CLOSED_FORM:
                conv = run_options(**_options(config))["conventions"]
                self.cache[key] = case_closed_form_deg(id_, conv, self.duration_s)
            elif is_noisy(id_):
                _check_length(self.duration_s, config["fs_hz"], config["minor_steps"])
                self.cache[key] = case_simulated_deg(id_, self.duration_s, config["fs_hz"],
                                                     **_options(config))
            else:
                self._simulate_group(id_, config)
        return self.cache[key]

    def _simulate_group(self, id_: str, config: Mapping[str, Any]) -> None:
        c = CASES[id_]
        members = self.groups[(c.gyro, c.sources)]
        fs = config["fs_hz"]
        _check_length(self.duration_s, fs, config["minor_steps"])
        profile = np.stack([constant_profile(CASES[m].rate_dps, self.duration_s, fs)
                            for m in members])
        accel = np.array([CASES[m].accel_ms2 for m in members])[:, None]
        run = simulate(c.gyro, profile, accel, fs, sources=c.sources,
                       **run_options(**_options(config)))
        for m, v in zip(members, np.atleast_1d(run.final_roll_error_deg)):
            self.cache[(m, SIMULATED, _key(config))] = float(v)


def sensitivity_table(variants: Mapping[str, Sequence] | None = None,
                      ids: Sequence[str] | None = None,
                      duration_s: float = PAPER_DURATION_S,
                      seed: int | None = None) -> list[dict]:
    """Every numeric id's reproduced value under each variant of each choice, one at a time.

    Parameters
    ----------
    variants : mapping choice -> sequence, optional
        See resolve_variants; default DEFAULT_VARIANTS.
    ids : sequence of str, optional
        Numeric ids of data/published.csv; default all (NUMERIC_IDS).
    duration_s : float
        Run length, s (the paper reads every error at 10 s).
    seed : int, optional
        Noise seed of the default configuration (default 0, comparison.case_simulated_deg's).

    Returns
    -------
    list of dict, one per (id, choice, variant): ids in the order given (default: published
    order), choices in CHOICES order, each choice's default first. Keys: quantity ("<id>.<choice>=<variant>"), id, choice,
    variant (label), variant_value (the raw variant), is_default, method ("simulated" or
    "closed form", see the module docstring), value (roll error at duration_s, deg),
    default_value (the default configuration by the same method, deg), rel_change
    (value / default_value - 1: -0.5 is half the default, same sign; +1 twice it; its absolute
    value is |value - default| / |default|), unit ("deg", of value and default_value).
    """
    base, lists = resolve_variants(variants, seed, duration_s)
    ids = list(NUMERIC_IDS if ids is None else ids)
    for i in ids:
        _check_id(i)
    if not ids:
        raise ValueError("ids: must name at least one numeric id")
    ev = _Evaluator(ids, duration_s)
    rows = []
    for i in ids:
        for c in CHOICES:
            method = method_of(i, c)
            ref = ev.value(i, base, method)
            for v in lists[c]:
                val = ref if v == base[c] else ev.value(i, {**base, c: v}, method)
                rel = val / ref - 1.0 if ref != 0 else (0.0 if val == ref else np.inf)
                rows.append(dict(quantity=f"{i}.{c}={variant_label(c, v)}", id=i, choice=c,
                                 variant=variant_label(c, v), variant_value=v,
                                 is_default=(v == base[c]), method=method, value=float(val),
                                 default_value=float(ref), rel_change=float(rel), unit="deg"))
    return rows


def max_abs_change(rows: Iterable[Mapping]) -> dict:
    """Largest |relative change| per id and choice.

    Returns
    -------
    dict with keys
        ids : list of str (row order of the table), choices : list of str (CHOICES order, those
        present), matrix : ndarray (n_ids, n_choices), variant : ndarray of str (the variant
        giving the maximum, "" when every change is 0), signed : ndarray (that change, signed),
        method : ndarray of str.
    """
    rows = list(rows)
    ids = list(dict.fromkeys(r["id"] for r in rows))
    present = {r["choice"] for r in rows}
    choices = [c for c in CHOICES if c in present]
    m = np.zeros((len(ids), len(choices)))
    signed = np.zeros_like(m)
    var = np.full(m.shape, "", dtype=object)
    meth = np.full(m.shape, "", dtype=object)
    ii = {k: n for n, k in enumerate(ids)}
    jj = {k: n for n, k in enumerate(choices)}
    for r in rows:
        a, b = ii[r["id"]], jj[r["choice"]]
        meth[a, b] = r["method"]
        x = abs(r["rel_change"])
        if x > m[a, b]:
            m[a, b], signed[a, b], var[a, b] = x, r["rel_change"], r["variant"]
    return dict(ids=ids, choices=choices, matrix=m, variant=var, signed=signed, method=meth)


def _cell_text(x: float) -> str:
    if x == 0:
        return "0"
    if x >= 0.1:
        return f"{100 * x:.0f}%"
    if x >= ROBUST_REL:
        return f"{100 * x:.1f}%"
    return f"{x:.0e}".replace("e-0", "e-")


def _variants_text(choice: str, labels: Sequence[str], values: Sequence) -> str:
    """The variants of a choice in a few characters, for an axis label."""
    if choice == "fs_hz":
        v = sorted(float(x) for x in values)
        return f"{v[0]:g}-{v[-1]:g} Hz ({len(v)})"
    if choice == "seed":
        v = sorted(int(x) for x in values)
        return f"{v[0]}-{v[-1]} ({len(v)})" if v == list(range(v[0], v[-1] + 1)) \
            else f"{len(v)} seeds"
    pairs = list(zip(values, labels))
    if choice in ("minor_steps", "taylor_order"):     # ascending, "exact" (None) last
        pairs.sort(key=lambda p: (p[0] is None, p[0] or 0))
    text = "/".join(lab.replace("order ", "") for _, lab in pairs)
    return text if len(text) <= 16 else f"{len(labels)} variants"


def plot_heatmap(rows: Iterable[Mapping], title: str | None = None, floor: float = 1e-16,
                 robust_rel: float = ROBUST_REL):
    """Heat map ids x choices of the largest |relative change| (max_abs_change).

    Parameters
    ----------
    rows : the table of sensitivity_table
    title : str, optional
    floor : float
        Bottom of the log colour scale (changes below it are drawn at it); exact zeros are
        drawn white and marked "0".
    robust_rel : float
        Cells at or above it are outlined and bold; marked on the colour bar.

    Returns
    -------
    matplotlib Figure (colour-blind-safe cividis map). Cells computed in closed form carry a
    "*" after their number.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle

    from . import plotting

    rows = list(rows)
    mc = max_abs_change(rows)
    ids, choices, m = mc["ids"], mc["choices"], mc["matrix"]
    finite = m[np.isfinite(m) & (m > 0)]
    vmax = max(1.0, float(finite.max()) if finite.size else 1.0)
    norm = LogNorm(vmin=floor, vmax=vmax)
    cmap = plt.get_cmap("cividis").with_extremes(bad="white")
    data = np.ma.masked_where(m == 0, np.clip(m, floor, vmax))
    fig, ax = plt.subplots(figsize=(0.95 * len(choices) + 3.4, 0.34 * len(ids) + 2.3))
    im = ax.imshow(data, cmap=cmap, norm=norm, aspect="auto", interpolation="nearest")
    ax.grid(False)
    for s in ax.spines.values():
        s.set_visible(False)
    ax.set_xticks(np.arange(len(choices) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(len(ids) + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="#bbbbbb", lw=0.5)
    ax.tick_params(which="both", length=0)
    hinge = plotting.OKABE_ITO["vermillion"]
    for a in range(len(ids)):
        for b in range(len(choices)):
            x = m[a, b]
            text = _cell_text(x) + ("*" if mc["method"][a, b] == CLOSED_FORM else "")
            dark = x > 0 and norm(np.clip(x, floor, vmax)) < 0.6
            big = x >= robust_rel
            ax.text(b, a, text, ha="center", va="center", fontsize=7,
                    color="white" if dark else "black", fontweight="bold" if big else "normal")
            if big:
                ax.add_patch(Rectangle((b - 0.46, a - 0.42), 0.92, 0.84, fill=False,
                                       edgecolor=hinge, lw=1.6))
    xl = []
    for c in choices:
        rs = [r for r in rows if r["choice"] == c and r["id"] == ids[0]]
        short = _variants_text(c, [r["variant"] for r in rs], [r["variant_value"] for r in rs])
        xl.append(f"{CHOICE_LABELS[c]}\n{short}")
    ax.set_xticks(range(len(choices)))
    ax.set_xticklabels(xl, fontsize=7.5)
    ax.set_yticks(range(len(ids)))
    ax.set_yticklabels(ids, fontsize=7.5)
    ax.set_xlabel("unstated choice (its variants), varied alone from the default")
    ax.set_ylabel("published id (roll error at 10 s)")
    cb = fig.colorbar(im, ax=ax, pad=0.02, fraction=0.045)
    cb.set_label(f"largest |relative change| from the default value\n(line: {robust_rel:.0%}, "
                 "the robustness threshold)")
    cb.ax.axhline(robust_rel, color=hinge, lw=2.5)
    ax.set_title(title or "How far each reproduced number moves when one unstated choice "
                 "changes\n|value(variant) - value(default)| / |value(default)|, largest over "
                 "the choice's variants", loc="left")
    fig.text(0.01, 0.008, f"outlined, bold: >= {robust_rel:.0%} (hinges on the choice).  "
             "*: closed form (noise-free id, model choice); other cells simulated.  "
             f"0, white: exactly unchanged.  Below {floor:g}: drawn at {floor:g}.", fontsize=7)
    fig.tight_layout(rect=(0, 0.025, 1, 1))
    return fig


def _pct(x: float) -> str:
    """A relative change in plain words: "+50 %", "-0.31 %", "3e-12"."""
    a = abs(x)
    if a == 0:
        return "0"
    if a >= 0.1:
        return f"{100 * x:+.0f} %"
    if a >= 1e-4:
        return f"{100 * x:+.2g} %"
    return f"{x:+.1e}"


def what_we_see_markdown(rows: Iterable[Mapping], robust_rel: float = ROBUST_REL,
                         duration_s: float = PAPER_DURATION_S) -> str:
    """The notebook's "what we see": robust ids, ids hinging on a choice, per-choice summary.

    Parameters
    ----------
    rows : the table of sensitivity_table
    robust_rel : float
        A value is robust if |relative change| < robust_rel under every variant of every choice.
    duration_s : float
        The table's run length (for the closed-form noise sigma the changes of the ids with
        noise are also expressed in).

    Returns
    -------
    str, Markdown. Changes of ids with noise are also given in units of their closed-form noise
    sigma at the default configuration (comparison.case_noise_sigma_deg).
    """
    rows = list(rows)
    mc = max_abs_change(rows)
    ids, choices, m = mc["ids"], mc["choices"], mc["matrix"]
    default = {}
    for r in rows:   # the simulated default where there is one
        if r["is_default"] and (r["method"] == SIMULATED or r["id"] not in default):
            default[r["id"]] = r["default_value"]
    sigma = {i: comparison.case_noise_sigma_deg(i, duration_s=duration_s) for i in ids
             if is_noisy(i)}
    label = CHOICE_LABELS

    def in_sigma(i, rel):
        if i not in sigma:
            return ""
        z = rel * default[i] / sigma[i]          # (value - default) / sigma
        return f" (shift {z:+.1f} sigma)" if abs(z) >= 0.05 else f" (shift {z:+.0e} sigma)"

    robust = [i for k, i in enumerate(ids) if np.all(m[k] < robust_rel)]
    hinge = [i for i in ids if i not in robust]
    n_sim = sum(r["method"] == SIMULATED and not r["is_default"] for r in rows)
    n_cf = sum(r["method"] == CLOSED_FORM and not r["is_default"] for r in rows)
    lines = [f"{len(rows)} values: {len(ids)} ids x {len(choices)} choices x their variants; "
             f"of the non-default ones {n_sim} simulated and {n_cf} in closed form (rule in the "
             "header). A relative change is value / default - 1 against the default computed "
             "the same way (-50 % = half as large, same sign); for the ids with noise the shift "
             "value - default is also given in units of the closed-form noise sigma.", ""]
    lines.append(f"**Robust** (no choice moves it by {robust_rel:.0%} or more): "
                 f"{len(robust)} of {len(ids)} ids.")
    for i in robust:
        k = ids.index(i)
        j = int(np.argmax(m[k]))
        if m[k, j] == 0:
            worst = "no choice changes it at all"
        else:
            worst = (f"largest change {_pct(mc['signed'][k, j])} ({label[choices[j]]} = "
                     f"{mc['variant'][k, j]})"
                     + (", negligible" if m[k, j] < NEGLIGIBLE_REL else ""))
        lines.append(f"- `{i}` ({default[i]:.4g} deg): {worst}")
    lines += ["", f"**Hinges on a choice** (some variant moves it by {robust_rel:.0%} or more): "
              f"{len(hinge)} of {len(ids)} ids."]
    for i in hinge:
        k = ids.index(i)
        parts = [f"{label[c]} = {mc['variant'][k, j]}: {_pct(mc['signed'][k, j])}"
                 f"{in_sigma(i, mc['signed'][k, j])}"
                 for j, c in sorted(enumerate(choices), key=lambda t: -m[k, t[0]])
                 if m[k, j] >= robust_rel]
        lines.append(f"- `{i}` ({default[i]:.4g} deg): " + "; ".join(parts))
    lines += ["", "**By choice** (largest change over the noise-free ids, and over the ids with "
              "noise, the totals of Figs. 11-13):"]
    noisy = np.array([i in sigma for i in ids])
    for j, c in enumerate(choices):
        desc = []
        for mask, what in ((~noisy, "noise-free ids"), (noisy, "ids with noise")):
            if not mask.any():
                continue
            k = int(np.argmax(np.where(mask, m[:, j], -1.0)))
            x = m[k, j]
            if x == 0:
                desc.append(f"{what} exactly unchanged")
            else:
                tag = ", negligible" if x < NEGLIGIBLE_REL else ""
                desc.append(f"{what} up to {_pct(mc['signed'][k, j])}"
                            f"{in_sigma(ids[k], mc['signed'][k, j])}{tag} (`{ids[k]}` at "
                            f"{mc['variant'][k, j]})")
        meth = " / ".join(sorted({mc["method"][k, j] for k in range(len(ids))}))
        lines.append(f"- {label[c]} ({meth}): " + "; ".join(desc))
    scale_only = [i for i in ids if CASES[i].sources == ErrorSources.only("scale_factor")]
    tay = [r for r in rows if r["choice"] == "taylor_order" and r["id"] in scale_only
           and r["variant_value"] is not None and r["method"] == SIMULATED]
    if tay:
        pred = {(r["id"], r["variant"]): taylor_change_deg(r["id"], r["variant_value"], duration_s)
                for r in tay}
        r = max(tay, key=lambda r: abs(pred[(r["id"], r["variant"])] / r["default_value"]))
        p = pred[(r["id"], r["variant"])]
        diff = max(abs(t["value"] - t["default_value"] - pred[(t["id"], t["variant"])])
                   for t in tay)
        step = abs(CASES[r["id"]].rate_dps) * DEFAULTS["minor_steps"] / DEFAULTS["fs_hz"]
        lines += ["", f"Taylor order on the scale-factor-only ids: the truncated update predicts "
                  f"a change of at most {_pct(p / r['default_value'])} (`{r['id']}`, "
                  f"{r['variant']}, {step:g} deg per update at the defaults; "
                  f"`sensitivity.taylor_change_deg`), and the table shows "
                  f"{_pct(r['rel_change'])} there. Where the error itself is small, the "
                  f"rounding of the run dominates instead (observed minus predicted change up "
                  f"to {diff:.1g} deg). At these step sizes the order does not matter."]
    if sigma:
        seeds = [r for r in rows if r["choice"] == "seed" and r["id"] in sigma]
        spread = []
        for i in sigma:
            v = np.array([r["value"] for r in seeds if r["id"] == i])
            if v.size > 2:
                spread.append(float(np.std(v, ddof=1) / sigma[i]))
        lines += ["", "The sample rate and the seed act on the ids with noise through the "
                  "realisation (another sample rate is another number of draws; under the "
                  "default convention the noise sigma does not depend on the sample rate), so "
                  "their changes are best read in sigmas. The closed-form noise sigma relative "
                  "to the value is " + ", ".join(f"`{i}` {sigma[i] / abs(default[i]):.2g}"
                                                 for i in sigma) + "."]
        if spread:
            n_seeds = len({r["variant"] for r in seeds})
            lines[-1] += (f" Across the {n_seeds} seeds the values scatter by "
                          f"{min(spread):.2f}-{max(spread):.2f} sigma (standard deviation; 1 "
                          "expected). A total whose sigma is a sizeable fraction of it cannot be "
                          "pinned down by one realisation, whatever the other choices.")
    return "\n".join(lines)


# --------------------------------------------------------------------------- truncation error

def taylor_update_angle_rad(phi_rad: "float | np.ndarray", order: int | None) -> np.ndarray:
    """Rotation angle of the renormalised update quaternion for a rotation vector of norm phi.

    attitude.quaternion_increments with ``order`` gives q = [s phi/2, c], c and s the series
    of Eq. 22 cut after the power ``order`` of x = |phi|/2; after the normalisation of Eqs.
    24-25 it rotates through 2 atan2(s x, c) about the same axis: |phi| for the exact update
    (order None), |phi| + |phi|^5/480 + ... for order 2.

    The excess over |phi| is computed without cancellation, from the series tails
    rc = cos x - c and rs = sin(x)/x - s:  2 atan(x (s rc - c rs) / (c cos x + x s sin x)),
    so that it stays accurate to rounding relative to itself even when it is 1e-15 of phi.
    """
    phi = np.abs(np.asarray(phi_rad, dtype=float))
    return phi + _taylor_excess_rad(phi, order)


def _taylor_excess_rad(phi: np.ndarray, order: int | None) -> np.ndarray:
    """taylor_update_angle_rad(phi, order) - phi, without cancellation (see there)."""
    phi = np.abs(np.asarray(phi, dtype=float))
    if order is None:
        return np.zeros_like(phi)
    attitude.quaternion_increments(np.zeros(3), order)        # validates the order
    x = 0.5 * phi
    x2 = x * x
    c = np.zeros_like(x)
    s = np.zeros_like(x)
    rc = np.zeros_like(x)
    rs = np.zeros_like(x)
    tc = np.ones_like(x)                                      # x^(2j) / (2j)!
    ts = np.ones_like(x)                                      # x^(2j) / (2j+1)!
    for j in range(order // 2 + 40):
        sign = -1.0 if j % 2 else 1.0
        if j <= order // 2:
            c += sign * tc
            s += sign * ts
        else:
            rc += sign * tc
            rs += sign * ts
        tc = tc * x2 / ((2 * j + 1) * (2 * j + 2))
        ts = ts * x2 / ((2 * j + 2) * (2 * j + 3))
    return 2.0 * np.arctan(x * (s * rc - c * rs) / (c * np.cos(x) + x * s * np.sin(x)))


def taylor_drift_deg(rate_dps: "float | np.ndarray", duration_s: float, fs_hz: float,
                     minor_steps: int, order: int | None) -> np.ndarray:
    """Angle error a constant rotation about a fixed axis accumulates from the truncation, deg.

    n_updates x (taylor_update_angle_rad(|rate| T) - |rate| T) with T = minor_steps / fs_hz,
    signed like the rate. For a run whose clean and measured rates are both along the roll axis,
    the change of the roll error (clean - disturbed) caused by the truncation is
    taylor_drift_deg(clean rate) - taylor_drift_deg(measured rate), exactly.
    """
    _check_length(duration_s, fs_hz, minor_steps)
    n_up = n_samples(duration_s, fs_hz) // minor_steps
    r = np.asarray(rate_dps, dtype=float) * DEG
    phi = np.abs(r) * minor_steps / fs_hz
    return np.sign(r) * n_up * _taylor_excess_rad(phi, order) * RAD


def taylor_change_deg(id_: str, order: int | None, duration_s: float = PAPER_DURATION_S,
                      fs_hz: float = DEFAULT_FS_HZ, minor_steps: int | None = None,
                      conventions: Conventions = Conventions()) -> float:
    """Predicted change of a scale-factor-only id's roll error from a Taylor-truncated update, deg.

    The clean rate omega_i and the measured rate omega_i (1 + dK/K) (clipped at the range when
    the conventions saturate) are both along the roll axis, so each run is a rotation about a
    fixed axis and the truncation only changes its angle: the change of clean - disturbed is
    taylor_drift_deg(omega_i) - taylor_drift_deg(omega_meas), exactly (the coning term is zero).

    Raises
    ------
    ValueError
        If the id is not a scale-factor-only experiment.
    """
    c = CASES[_check_id(id_)]
    if c.sources != ErrorSources.only("scale_factor"):
        raise ValueError(f"id: {id_!r} is not a scale-factor-only experiment; the prediction "
                         "holds only for a rotation about the roll axis")
    spec = get_gyro(c.gyro)
    ms = experiment.DEFAULT_MINOR_STEPS if minor_steps is None else minor_steps
    meas = c.rate_dps * (1.0 + scale_factor_error(spec, conventions))
    if conventions.saturate:
        meas = float(np.clip(meas, -spec.range_dps, spec.range_dps))
    return float(taylor_drift_deg(c.rate_dps, duration_s, fs_hz, ms, order)
                 - taylor_drift_deg(meas, duration_s, fs_hz, ms, order))
