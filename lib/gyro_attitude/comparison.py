"""Every number the paper quotes, its experiment, and the verdict rule of the comparison table.

Each published id (data/published.csv) names one experiment: a gyro, a constant roll rate, an
acceleration and the error sources on, read at t = 10 s. This module knows that mapping, can
compute any id's value under any conventions (by simulation or by the exact closed form), fits
and tests hypotheses about the paper's unstated set-up, and turns the numbers into the
comparison table's status by a fixed rule.

API
---
CASES
    id -> Case(gyro, rate_dps, accel_ms2, sources, figure).
REL_TOL, NOISE_BAND_SIGMA
    The rule's thresholds: 5 % at face value; the +-3 sigma noise band for noise-dominated values.
case_closed_form_deg, case_simulated_deg, case_noise_sigma_deg
    One id's value: exact noise-free closed form, full simulation (one seeded run), noise std.
Hypothesis, HYPOTHESES, hypothesis, fit_time_scale, evaluate_hypothesis
    Explanations of the paper's numbers, with free factors fitted on some ids and predicted on
    the others.
status_of
    The status of a numeric row from its published, reproduced and explained values.
claim_verdicts
    The paper's qualitative claims, judged from reproduced numbers.
build_table
    The rows of results/comparison.csv.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from . import closed_form
from .experiment import DEFAULT_FS_HZ, constant_profile, run_options, simulate
from .published import load_published
from .sensors import Conventions, ErrorSources

__all__ = ["Case", "CASES", "REL_TOL", "NOISE_BAND_SIGMA", "PAPER_DURATION_S",
           "case_closed_form_deg", "case_simulated_deg", "case_noise_sigma_deg", "Hypothesis",
           "HYPOTHESES", "hypothesis", "fit_time_scale", "evaluate_hypothesis", "status_of",
           "claim_verdicts", "build_table", "TABLE_COLUMNS"]

REL_TOL = 0.05           # "reproduced": within 5 % of the published value (issue 4)
NOISE_BAND_SIGMA = 3.0   # noise-dominated values: inside +-3 sigma of the deterministic part
PAPER_DURATION_S = 10.0  # "after 10 s", every quoted roll error
TABLE_COLUMNS = ("id", "figure", "gyro", "quantity", "unit", "published", "reproduced", "ratio",
                 "explained", "status", "note")


@dataclass(frozen=True)
class Case:
    """The experiment behind one published number (roll error at t = 10 s)."""

    gyro: str
    rate_dps: float
    accel_ms2: float
    sources: ErrorSources
    figure: str


_ONLY = {"bias": ErrorSources.only("bias"), "accel": ErrorSources.only("accel"),
         "scale": ErrorSources.only("scale_factor"), "total": ErrorSources()}
_GYRO = {"mems": "MEMS", "fog": "FOG", "laser": "laser"}


def _case_of(id_: str) -> Case:
    fig, gyro, what, *point = id_.split(".")
    num = int(fig[3:])
    src = _ONLY[what]
    if num in (5, 6, 7):                       # 0 deg/s, 10 m/s^2
        return Case(_GYRO[gyro], 0.0, 10.0, src, fig)
    if num in (8, 9, 10):                      # 10 deg/s, 10 m/s^2
        return Case(_GYRO[gyro], 10.0, 10.0, src, fig)
    if num == 17:                              # 0 deg/s, 50 m/s^2
        return Case(_GYRO[gyro], 0.0, 50.0, src, fig)
    rate = {"m50": -50.0, "p50": 50.0}[point[0]]
    accel = 10.0 if what == "total" else 0.0   # Figs. 11-13 at 10 m/s^2; 14-16 scale alone
    return Case(_GYRO[gyro], rate, accel, src, fig)


CASES: dict[str, Case] = {p["id"]: _case_of(p["id"]) for p in load_published()
                          if not p["id"].startswith("claim.")}


def _case(id_: str) -> Case:
    if id_ not in CASES:
        raise ValueError(f"id: unknown numeric id {id_!r}; allowed: {', '.join(CASES)}")
    return CASES[id_]


def case_closed_form_deg(id_: str, conventions: Conventions = Conventions(),
                         duration_s: float = PAPER_DURATION_S) -> float:
    """Exact noise-free roll error of an id's experiment at duration_s, deg."""
    c = _case(id_)
    src = ErrorSources(bias=c.sources.bias, accel=c.sources.accel, noise=False,
                       scale_factor=c.sources.scale_factor)
    return float(closed_form.exact_constant_error_deg(c.gyro, c.rate_dps, c.accel_ms2,
                                                      [duration_s], src, conventions)[-1, 0])


def case_noise_sigma_deg(id_: str, conventions: Conventions = Conventions(),
                         duration_s: float = PAPER_DURATION_S,
                         fs_hz: float = DEFAULT_FS_HZ) -> float:
    """Closed-form std of the noise part of an id's roll error at duration_s, deg (0 if off)."""
    c = _case(id_)
    if not c.sources.noise:
        return 0.0
    return float(closed_form.noise_angle_std_deg(c.gyro, duration_s, fs_hz, conventions,
                                                 scale_factor=c.sources.scale_factor))


def case_simulated_deg(id_: str, duration_s: float = PAPER_DURATION_S,
                       fs_hz: float = DEFAULT_FS_HZ, **options) -> float:
    """An id's roll error by full simulation (one seeded run), deg.

    options are those of experiment.run_options (span, noise, minor_steps, taylor_order,
    seed, ...).
    """
    c = _case(id_)
    kw = run_options(**options)
    run = simulate(c.gyro, constant_profile(c.rate_dps, duration_s, fs_hz), c.accel_ms2, fs_hz,
                   sources=c.sources, **kw)
    return float(run.final_roll_error_deg)


# --------------------------------------------------------------------------- hypotheses

@dataclass(frozen=True)
class Hypothesis:
    """An explanation of the paper's set-up.

    Attributes
    ----------
    name, description : str
    conventions : Conventions
        The discrete choices (span, disturbed axes, ...).
    fit_time_scale : bool
        One free factor c: every deterministic error is c times its 10 s value, as if the
        runs lasted c x 10 s (for the deterministic terms the same as realising c times the
        datasheet maxima). Fitted on ``train`` ids by least squares in log ratio.
    train : tuple of str
        The ids the free factor is fitted on; the others are predictions.
    """

    name: str
    description: str
    conventions: Conventions = field(default_factory=Conventions)
    fit_time_scale: bool = False
    train: tuple = ()


BIAS_IDS = ("fig05.mems.bias", "fig06.fog.bias", "fig07.laser.bias")

HYPOTHESES = (
    Hypothesis("H0 face value", "Table 1 at face value, span = 2 x range, 10 s"),
    Hypothesis("H1 span as range", "span read as the one-sided range R, 10 s",
               Conventions(span="range")),
    Hypothesis("H2 time scale", "span = 2 x range, one free factor c on every deterministic "
               "error, fitted on the three bias numbers", fit_time_scale=True, train=BIAS_IDS),
    Hypothesis("H3 span as range + time scale", "span = range and one free factor c, fitted on "
               "the three bias numbers", Conventions(span="range"), fit_time_scale=True,
               train=BIAS_IDS),
    Hypothesis("H4 roll axis only + H3", "as H3, with the errors on the roll gyro only",
               Conventions(span="range", disturbed_axes=(0,)), fit_time_scale=True,
               train=BIAS_IDS),
)


def hypothesis(name: str) -> Hypothesis:
    """A hypothesis of HYPOTHESES by name (ValueError naming the allowed ones)."""
    for h in HYPOTHESES:
        if h.name == name:
            return h
    raise ValueError(f"explanation: must be one of {[h.name for h in HYPOTHESES]}, got {name!r}")


def fit_time_scale(published: Mapping[str, float], conventions: Conventions,
                   train: Sequence[str]) -> float:
    """c minimising sum(log(published / (c x closed form))^2) over the train ids.

    The closed form is evaluated at duration c x 10 s, so the fit is exact for the nonlinear
    (three-axis) case too: c is refined by fixed-point iteration from the linear estimate.
    """
    def ratios(c):
        return np.array([published[i] / case_closed_form_deg(i, conventions,
                                                              c * PAPER_DURATION_S)
                         for i in train])
    c = 1.0
    for _ in range(50):
        r = ratios(c)
        if np.any(r <= 0):
            raise ValueError("train: a published value and its closed form differ in sign")
        c_new = c * float(np.exp(np.mean(np.log(r))))
        if abs(c_new - c) < 1e-12 * c:
            break
        c = c_new
    return c


def evaluate_hypothesis(h: Hypothesis, published: Mapping[str, float] | None = None) -> dict:
    """Predicted value and ratio for every numeric id under a hypothesis.

    Returns
    -------
    dict with keys time_scale (c or 1), predicted {id: deg}, ratio {id: published/predicted},
    within {id: bool, |ratio - 1| <= REL_TOL}, n_train, n_test_within, n_test.
    """
    if published is None:
        published = {p["id"]: p["value"] for p in load_published() if p["id"] in CASES}
    c = fit_time_scale(published, h.conventions, h.train) if h.fit_time_scale else 1.0
    pred = {i: case_closed_form_deg(i, h.conventions, c * PAPER_DURATION_S) for i in published}
    ratio = {i: (published[i] / pred[i] if pred[i] != 0 else np.inf) for i in published}
    within = {i: bool(abs(ratio[i] - 1.0) <= REL_TOL) for i in published}
    test = [i for i in published if i not in h.train]
    return dict(time_scale=c, predicted=pred, ratio=ratio, within=within,
                n_train=len(h.train), n_test=len(test),
                n_test_within=sum(within[i] for i in test),
                n_within=sum(within.values()))


# --------------------------------------------------------------------------- verdicts

def status_of(published: float, reproduced: float, explained: float | None = None,
              deterministic: float | None = None, noise_sigma: float = 0.0) -> str:
    """The table's status, by the rule of issue 4.

    reproduced: |reproduced - published| <= 5 % |published|, or, for a noise-dominated value
    (noise sigma >= |deterministic part|), |published - deterministic| <= 3 sigma;
    explained: not reproduced, but the explained value is within 5 %; else not reproduced.
    """
    if abs(reproduced - published) <= REL_TOL * abs(published):
        return "reproduced"
    if deterministic is not None and noise_sigma > 0 and noise_sigma >= abs(deterministic) \
            and abs(published - deterministic) <= NOISE_BAND_SIGMA * noise_sigma:
        return "reproduced"
    if explained is not None and np.isfinite(explained) \
            and abs(explained - published) <= REL_TOL * abs(published):
        return "explained"
    return "not reproduced"


def _orders(a: float, b: float) -> float:
    return float(np.log10(abs(a) / abs(b)))


def claim_verdicts(values: Mapping[str, float]) -> dict[str, tuple[str, str]]:
    """(status, note) for each claim.* id from reproduced numbers.

    ``values`` needs the results quantities: figNN.gyro.bias / .noise.sigma_closed_form for
    Figs. 5-7, fig03.gyro.deviation_std, fig12/13 total.p50, and three_axes.max_ratio when
    present. An order-of-magnitude claim "~n orders" holds within +-0.5 of n; "comparable"
    means within one order of magnitude.
    """
    v = values
    out = {}
    b = [v["fig05.mems.bias"], v["fig06.fog.bias"], v["fig07.laser.bias"]]
    o1, o2 = _orders(b[0], b[1]), _orders(b[1], b[2])
    ok = [abs(o1 - 3) <= 0.5, abs(o2 - 3) <= 0.5]
    out["claim.bias_orders"] = (
        "holds" if all(ok) else "partly" if any(ok) else "does not hold",
        f"MEMS/FOG bias error {o1:.2f} orders, FOG/laser {o2:.2f} orders (claim: 3 each)")
    n = [v["fig05.mems.noise.sigma_closed_form"], v["fig06.fog.noise.sigma_closed_form"],
         v["fig07.laser.noise.sigma_closed_form"]]
    om = abs(_orders(n[0], n[1]))
    ol = _orders(min(n[0], n[1]), n[2])
    ok = [om <= 1.0, abs(ol - 3) <= 0.5]
    out["claim.noise_orders"] = (
        "holds" if all(ok) else "partly" if any(ok) else "does not hold",
        f"noise sigma at 10 s: MEMS and FOG {om:.2f} orders apart, laser {ol:.2f} orders below "
        "the smaller (claim: comparable, 3)")
    s = {g: v[f"fig03.{g}.deviation_std"] for g in ("mems", "fog", "laser")}
    ok = [s["laser"] < s["mems"], s["fog"] < s["mems"]]
    out["claim.fig3_noise"] = (
        "holds" if all(ok) else "partly" if any(ok) else "does not hold",
        f"output noise std laser/MEMS = {s['laser'] / s['mems']:.3g}, FOG/MEMS = "
        f"{s['fog'] / s['mems']:.3g} (Table 1's FOG density 0.0084 exceeds the MEMS 0.0035)")
    r = [abs(_orders(v["fig06.fog.bias"], v["fig06.fog.noise.sigma_closed_form"])),
         abs(_orders(v["fig07.laser.bias"], v["fig07.laser.noise.sigma_closed_form"]))]
    ok = [x <= 1.0 for x in r]
    out["claim.optical_bias_vs_noise"] = (
        "holds" if all(ok) else "partly" if any(ok) else "does not hold",
        f"bias vs noise sigma at 10 s: FOG {r[0]:.2f}, laser {r[1]:.2f} orders apart "
        "(comparable: within 1)")
    sc = []
    for fig, g in (("fig12", "fog"), ("fig13", "laser")):
        base = max(abs(v[f"fig0{6 if g == 'fog' else 7}.{g}.bias"]),
                   v[f"fig0{6 if g == 'fog' else 7}.{g}.noise.sigma_closed_form"])
        sc.append(_orders(v[f"{fig}.{g}.total.p50"], base))
    ok = [abs(x - 1) <= 0.5 for x in sc]
    out["claim.scale_one_order"] = (
        "holds" if all(ok) else "partly" if any(ok) else "does not hold",
        f"total error at +50 deg/s over the larger of bias and noise: FOG {sc[0]:.2f}, laser "
        f"{sc[1]:.2f} orders (claim: ~1)")
    if "three_axes.max_ratio" in v:
        mr = v["three_axes.max_ratio"]
        rot = [v[k] for k in v if k.startswith("three_axes.") and
               k.endswith(".no_noise.10dps.rotation_ratio")]
        extra = (f"; as a rotation angle the noise-free error is the same on every axis "
                 f"(ratio {max(rot):.6g}), the Euler-channel spread is coupling of the "
                 "representation and depends on the time read (notebooks/three_axes)"
                 if rot else "")
        out["claim.three_axes"] = (
            "holds" if mr <= 1.5 else "partly" if mr <= 3 else "does not hold",
            f"largest/smallest final error over roll, pitch, yaw at 10 s: {mr:.3g} across the "
            f"three gyros (holds <= 1.5, partly <= 3){extra}")
    else:
        out["claim.three_axes"] = ("not evaluated", "results/three_axes.csv is missing")
    return out


def build_table(values: Mapping[str, float], explained: Mapping[str, float],
                notes: Mapping[str, str], conventions: Conventions = Conventions()) -> list[dict]:
    """Rows of the comparison table, in published.csv order.

    Parameters
    ----------
    values : mapping quantity -> reproduced value (the figure notebooks' results)
    explained : mapping id -> value under the chosen explanation
    notes : mapping id -> one-sentence note for numeric rows (claims bring their own)
    """
    rows = []
    claims = claim_verdicts(values)
    for p in load_published():
        i = p["id"]
        row = dict(id=i, figure=p["figure"], gyro=p["gyro"], quantity=p["quantity"],
                   unit=p["unit"], published=p["value"])
        if i in CASES:
            if i not in values:
                raise ValueError(f"values: no reproduced value for {i!r}")
            rep = float(values[i])
            exp = explained.get(i)
            det = case_closed_form_deg(i, conventions)
            sig = case_noise_sigma_deg(i, conventions)
            row.update(reproduced=rep, ratio=p["value"] / rep if rep else np.inf,
                       explained=exp, status=status_of(p["value"], rep, exp, det, sig),
                       note=notes.get(i, ""))
        else:
            status, note = claims[i]
            row.update(reproduced=None, ratio=None, explained=None, status=status, note=note)
        rows.append(row)
    return rows
