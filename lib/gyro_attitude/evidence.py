"""The paper's numbers as tests: groups of tied numbers, each weighed by its resolution.

The comparison table (gyro_attitude.comparison) keeps every number; this module counts them
as a referee would. It computes only; gyro_attitude.report.comparison writes the prose.

The rules (each a function below; every threshold a module constant, every comparison made
with the relative tolerance RULE_RTOL so that no label flips on rounding)
------------------------------------------------------------------------------------------
noise level (noise_levels)
    The closed-form noise sigma N sqrt(c t) is the level the paper's set-up implies. The
    paper's own noisy numbers show a level too: with z_i = (published - noise-free) / sigma
    over a gyro's noisy numbers, the one-sided NOISE_SHOWN_CONFIDENCE (95 %) upper bound of
    their common scale is f = sqrt(sum z_i^2 / chi2_{1 - 0.95}(n)) sigmas. The level that
    applies is sigma x min(1, f): "shown" when f < 1, else "N sqrt(t)". (The bound is taken
    from the residuals under the explanation: a gyro whose noisy numbers the explanation
    misses keeps the full N sqrt(t).)
resolution (NumberTest.resolution)
    (half the printed-digits interval + NOISE_BAND_SIGMA x the applied noise sigma) /
    |published|: how finely the number can test the explanation.
verdict of a number (judge)
    "miss" when published / explained lies outside 1 +- REL_TOL (or the signs differ), or,
    for a noisy number, when |published - explained| exceeds half its digits plus
    NOISE_BAND_SIGMA applied sigmas (a deviation its noise cannot make); else
    "consistent (weak)" when its resolution is coarser than REL_TOL (a one-digit match);
    else "hit".
group (term_of, Group)
    Under the explanation the model is linear in each error term, so a number's noise-free
    value is the sum of its single-source terms. A number tests the largest term that was
    not fitted (a single-source number: its own source). Numbers that test the same term of
    the same gyro are one test: mirror images (x -1), fixed multiples in the swept variable
    (fig14.mems.scale.p50 = 5 x fig08.mems.scale) and totals whose other terms are numbers
    already in the table. The tie factor of a single-source member to the group's most
    precise member is checked to be structural: unchanged (within TIE_RTOL) when c is
    doubled.
verdict of a group (group_verdict)
    From its informative members (resolution at most REL_TOL): all hit: "hit"; all miss:
    "miss"; both: "contradictory" (the paper's numbers disagree). Without an informative
    member: "consistent (weak)" when every member is, else "miss". A group of fitted
    numbers is "fitted", not a test.

API
---
RULE_RTOL, TIE_RTOL, NOISE_SHOWN_CONFIDENCE, VERDICTS, GROUP_VERDICTS, TERMS, TERM_LABELS
exceeds
    a > b beyond the rules' tolerance.
NoiseLevel, noise_levels
    The noise level each gyro's numbers show, and the one that applies.
judge, NumberTest, group_verdict, Group, term_of
    The rules.
Tests, tests
    Every number as a test, the groups, the counts of the headline.
OwnC, own_c_table, c_agreement
    Each number's own c with the interval its digits allow, and the mirror pairs' half
    differences; whether the precise ones agree.
CLAIM_SETUPS, claim_values
    The claims' inputs at face value, under the explanation and on the paper's own numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np
from scipy.stats import chi2

from . import comparison as cmp
from . import paper
from . import results_contract as contract

__all__ = ["RULE_RTOL", "TIE_RTOL", "NOISE_SHOWN_CONFIDENCE", "VERDICTS", "GROUP_VERDICTS",
           "TERMS", "TERM_LABELS", "exceeds", "NoiseLevel", "noise_levels", "judge",
           "NumberTest", "group_verdict", "Group", "term_of", "Tests", "tests", "OwnC",
           "own_c_table", "c_agreement", "CLAIM_SETUPS", "claim_values"]

RULE_RTOL = cmp.RULE_RTOL  # a comparison that differs by less than this (relative) is a tie
TIE_RTOL = 1e-6           # a tie factor unchanged within this when c doubles is structural
NOISE_SHOWN_CONFIDENCE = 0.95
VERDICTS = ("hit", "consistent (weak)", "miss")
GROUP_VERDICTS = ("hit", "consistent (weak)", "contradictory", "miss", "fitted")
TERMS = ("bias", "accel", "scale_factor")
TERM_LABELS = {"bias": "bias", "accel": "acceleration sensitivity",
               "scale_factor": "scale factor"}


def exceeds(a: float, b: float, rtol: float = RULE_RTOL) -> bool:
    """a > b by more than rtol |b| (so a = b (1 + 1e-12) does not exceed b)."""
    return bool(a > b + rtol * abs(b))


# --------------------------------------------------------------------------- noise level

@dataclass(frozen=True)
class NoiseLevel:
    """The noise level of one gyro's numbers.

    Attributes
    ----------
    gyro : str
    ids : tuple of str
        Its noisy numbers.
    z : dict id -> float
        (published - noise-free) / closed-form sigma under the explanation.
    shown_factor : float
        The NOISE_SHOWN_CONFIDENCE upper bound of the z scale, sqrt(sum z^2 / chi2(n)).
    applied_factor : float
        min(1, shown_factor): the applied sigma in closed-form sigmas.
    source : {"shown", "N sqrt(t)"}
        Which level applies.
    """

    gyro: str
    ids: tuple
    z: dict
    shown_factor: float
    applied_factor: float
    source: str


def noise_levels(numbers: Mapping[str, "paper.Published"], explained: Mapping[str, float],
                 sigma: Mapping[str, float]) -> dict[str, NoiseLevel]:
    """The noise level each gyro's noisy numbers show (module docstring, "noise level")."""
    out = {}
    noisy = [i for i, n in numbers.items() if n.sources.noise]
    gyros = list(dict.fromkeys(numbers[i].gyro for i in noisy))
    for g in gyros:
        ids = tuple(i for i in noisy if numbers[i].gyro == g)
        z = {i: (numbers[i].value - explained[i]) / sigma[i] for i in ids}
        f = math.sqrt(sum(v * v for v in z.values())
                      / chi2.ppf(1 - NOISE_SHOWN_CONFIDENCE, len(ids)))
        shown = exceeds(1.0, f)
        out[g] = NoiseLevel(g, ids, z, f, f if shown else 1.0, "shown" if shown else "N sqrt(t)")
    return out


# --------------------------------------------------------------------------- one number

def judge(published: float, explained: float, half_width: float, sigma: float,
          noisy: bool | None = None, rel_tol: float = cmp.REL_TOL) -> str:
    """The verdict on one number (module docstring, "verdict of a number").

    Parameters
    ----------
    published, explained : float
        deg.
    half_width : float
        Half the printed-digits interval, deg.
    sigma : float
        The applied noise sigma, deg (0: noise off).
    noisy : bool, optional
        Whether the experiment has noise on (default: sigma is not 0); a noise-free number
        is not judged by a noise band.
    """
    if noisy is None:
        noisy = bool(sigma)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.float64(published) / np.float64(explained)
    # an opposite sign (r < 0) or nothing explained (r infinite or NaN) is > 5 % off
    if not np.isfinite(r) or exceeds(abs(r - 1), rel_tol):
        return "miss"
    if noisy and exceeds(abs(published - explained), half_width
                         + cmp.NOISE_BAND_SIGMA * sigma):
        return "miss"
    if exceeds((half_width + cmp.NOISE_BAND_SIGMA * sigma) / abs(published), rel_tol):
        return "consistent (weak)"
    return "hit"


@dataclass(frozen=True)
class NumberTest:
    """One number as a test of the explanation.

    Attributes
    ----------
    id : str
    group : tuple (gyro, term)
    role : {"fitted", "predicted"}
    published, explained : float
        deg.
    half_width : float
        Half the printed-digits interval, deg.
    sigma, closed_form_sigma : float
        Applied and closed-form noise sigma, deg (0: noise off).
    noise_source : {"none", "shown", "N sqrt(t)"}
    tie : str
        How it follows from the group's tie reference: "reference", "x-1 (mirror)", "x5"
        (a fixed multiple in the swept variable), "total" (its other terms are numbers
        already in the table), or "same term" (a multiple that changes with c).
    verdict : str
        judge(); "fitted" for a fitted number.
    """

    id: str
    group: tuple
    role: str
    published: float
    explained: float
    half_width: float
    sigma: float
    closed_form_sigma: float
    noise_source: str
    tie: str
    verdict: str

    @property
    def ratio(self) -> float:
        """published / explained."""
        return self.published / self.explained if self.explained else math.inf

    @property
    def factor(self) -> float:
        """max(ratio, 1 / ratio) for a ratio > 0: how many times off (inf for a sign error)."""
        r = self.ratio
        return max(r, 1 / r) if r > 0 else math.inf

    @property
    def deviation(self) -> float:
        """|published / explained - 1|."""
        return abs(self.ratio - 1)

    @property
    def resolution(self) -> float:
        """(half digits + NOISE_BAND_SIGMA sigma) / |published|."""
        return (self.half_width + cmp.NOISE_BAND_SIGMA * self.sigma) / abs(self.published)

    @property
    def informative(self) -> bool:
        """Resolution at most REL_TOL."""
        return not exceeds(self.resolution, cmp.REL_TOL)

    @property
    def z(self) -> float:
        """(published - explained) / applied sigma (NaN without noise)."""
        return (self.published - self.explained) / self.sigma if self.sigma > 0 else math.nan

    @property
    def z_closed_form(self) -> float:
        """(published - explained) / closed-form sigma (NaN without noise)."""
        return ((self.published - self.explained) / self.closed_form_sigma
                if self.closed_form_sigma > 0 else math.nan)

    @property
    def in_digits(self) -> bool:
        return not exceeds(abs(self.published - self.explained), self.half_width)


def term_of(source: str, contributions: Mapping[str, float], fitted_terms) -> str:
    """The term a number tests (module docstring, "group").

    Parameters
    ----------
    source : str
        The number's source ("bias", "accel", "scale_factor", or "all").
    contributions : mapping term -> float
        Its single-source noise-free terms under the explanation, deg.
    fitted_terms : collection of str
        The terms of its gyro that were fitted.
    """
    if source in TERMS:
        return source
    free = {t: abs(v) for t, v in contributions.items() if t not in fitted_terms}
    if not free:
        return max(contributions, key=lambda t: abs(contributions[t]))
    return max(free, key=free.get)


def group_verdict(members: Sequence[NumberTest]) -> str:
    """One verdict for a group (module docstring, "verdict of a group")."""
    if all(m.role == "fitted" for m in members):
        return "fitted"
    pred = [m for m in members if m.role == "predicted"]
    inf = [m for m in pred if m.informative]
    if inf:
        hit = [m.verdict == "hit" for m in inf]
        return "hit" if all(hit) else "miss" if not any(hit) else "contradictory"
    return ("consistent (weak)" if all(m.verdict == "consistent (weak)" for m in pred)
            else "miss")


@dataclass(frozen=True)
class Group:
    """Numbers that test one term of one gyro: one test, one verdict.

    Attributes
    ----------
    gyro, term : str
    members : tuple of NumberTest
        In data/published.csv order.
    reference : str
        The most precise member (smallest resolution; on a tie the positive rate).
    tie_reference : str
        The most precise single-source member (else the reference): the ties are stated
        against it.
    verdict : str
        group_verdict(members).
    """

    gyro: str
    term: str
    members: tuple
    reference: str
    tie_reference: str
    verdict: str

    @property
    def label(self) -> str:
        """"laser scale factor"."""
        return f"{self.gyro} {TERM_LABELS[self.term]}"

    @property
    def ids(self) -> tuple:
        return tuple(m.id for m in self.members)

    def by_verdict(self, verdict: str, informative: bool | None = None) -> tuple:
        """The predicted members with a verdict (optionally only (non-)informative ones)."""
        return tuple(m for m in self.members if m.role == "predicted" and m.verdict == verdict
                     and (informative is None or m.informative == informative))

    @property
    def best(self) -> NumberTest:
        """The most precise predicted member with the group's verdict (hit or miss), else the
        most precise predicted member (any member for a fitted group)."""
        pred = [m for m in self.members if m.role == "predicted"] or list(self.members)
        want = {"hit": "hit", "miss": "miss"}.get(self.verdict)
        pool = [m for m in pred if m.verdict == want] if want else pred
        return min(pool or pred, key=lambda m: m.resolution)


# --------------------------------------------------------------------------- all numbers

@dataclass(frozen=True)
class Tests:
    """Every number as a test, and the groups.

    Attributes
    ----------
    numbers : dict id -> NumberTest
    groups : tuple of Group
        In order of their first member.
    noise : dict gyro -> NoiseLevel
    time_scale : float
    """

    numbers: dict
    groups: tuple
    noise: dict
    time_scale: float

    @property
    def tests(self) -> tuple:
        """The groups that are tests (not fitted)."""
        return tuple(g for g in self.groups if g.verdict != "fitted")

    def count(self, verdict: str) -> int:
        return sum(g.verdict == verdict for g in self.tests)

    def group_of(self, id_: str) -> Group:
        return next(g for g in self.groups if id_ in g.ids)


def _contributions(n: "paper.Published", conv, c: float) -> dict[str, float]:
    src = n.sources
    return {t: cmp.model_deg(replace(n, source=t), conv, c) for t in TERMS if getattr(src, t)}


def tests(ev: "cmp.Evaluation") -> Tests:
    """Every number of an evaluation as a test, grouped (module docstring)."""
    nums, conv, c = ev.numbers, ev.hypothesis.conventions, ev.time_scale
    sigma = dict(ev.noise_sigma)
    levels = noise_levels(nums, ev.explained, sigma)
    fitted_terms: dict[str, set] = {}
    for i in ev.fitted:
        fitted_terms.setdefault(nums[i].gyro, set()).add(nums[i].source)
    keys, applied = {}, {}
    for i, n in nums.items():
        keys[i] = (n.gyro, term_of(n.source, _contributions(n, conv, c),
                                   fitted_terms.get(n.gyro, ())))
        lev = levels.get(n.gyro)
        applied[i] = sigma.get(i, 0.0) * (lev.applied_factor if lev else 1.0)
    order = list(dict.fromkeys(keys.values()))

    def precision(i):
        # most precise first; on a tie the positive rate (a mirror's original)
        n = nums[i]
        return ((n.half_width + cmp.NOISE_BAND_SIGMA * applied[i]) / abs(n.value),
                n.rate_dps < 0)
    groups = []
    out = {}
    for key in order:
        ids = [i for i in nums if keys[i] == key]
        ref = min(ids, key=precision)
        single = [i for i in ids if nums[i].source in TERMS]
        tie_ref = min(single, key=precision) if single else ref
        for i in ids:
            n = nums[i]
            if i == tie_ref:
                tie = "reference"
            elif n.source in TERMS and nums[tie_ref].source == n.source:
                k1 = ev.explained[i] / ev.explained[tie_ref]
                k2 = cmp.model_deg(n, conv, 2 * c) / cmp.model_deg(nums[tie_ref], conv, 2 * c)
                structural = not exceeds(abs(k1 - k2), TIE_RTOL * abs(k1))
                tie = (("x-1 (mirror)" if abs(k1 + 1) <= TIE_RTOL else f"x{k1:.4g}")
                       if structural else "same term")
            else:
                tie = "total" if n.source == "all" else "same term"
            role = ev.role[i]
            s = applied[i]
            lev = levels.get(n.gyro)
            noisy = n.sources.noise
            src = lev.source if noisy else "none"
            verdict = ("fitted" if role == "fitted" else
                       judge(n.value, ev.explained[i], n.half_width, s, noisy))
            out[i] = NumberTest(i, key, role, n.value, ev.explained[i], n.half_width, s,
                                sigma.get(i, 0.0), src, tie, verdict)
        members = tuple(out[i] for i in ids)
        groups.append(Group(key[0], key[1], members, ref, tie_ref, group_verdict(members)))
    return Tests({i: out[i] for i in nums}, tuple(groups), levels, c)


# --------------------------------------------------------------------------- own c

@dataclass(frozen=True)
class OwnC:
    """The c one number (or a mirror pair's half difference) gives alone.

    Attributes
    ----------
    id : str
        A number's id, or "<m50 id> / <p50 id>" for a pair's half difference.
    c, low, high : float
        Its own c and the own c of the ends of its printed-digits interval (NaN: the model
        and the value differ in sign).
    precise : bool
        The interval's half width at most REL_TOL of c.
    """

    id: str
    c: float
    low: float
    high: float
    precise: bool

    @property
    def half_width(self) -> float:
        return (self.high - self.low) / 2


def _own(id_: str, c: float, ends: Sequence[float]) -> OwnC:
    ok = [e for e in ends if np.isfinite(e)]
    lo, hi = (min(ok), max(ok)) if len(ok) == 2 else (math.nan, math.nan)
    precise = bool(np.isfinite(lo) and not exceeds((hi - lo) / 2, cmp.REL_TOL * abs(c)))
    return OwnC(id_, c, lo, hi, precise)


def own_c_table(ev: "cmp.Evaluation") -> list[OwnC]:
    """Each single-source number's own c with its digits' interval, and each mirror pair of
    totals' half difference (whose bias and acceleration terms cancel) with its own.

    Totals are listed through their pairs only: a single total's own c mixes the fitted
    bias term into it.
    """
    conv, nums = ev.hypothesis.conventions, ev.numbers
    out = []
    for i, n in nums.items():
        if n.source == "all":
            continue
        ends = [cmp.own_time_scale(replace(n, value=v), conv) for v in n.interval]
        out.append(_own(i, cmp.own_time_scale(n, conv), ends))
    partners = cmp.duplicate_partners(nums)
    for i, n in nums.items():
        if n.source != "all":
            continue
        for j, rel in partners[i]:
            if rel != "mirror":
                continue
            m, p = n, nums[j]                              # m: the negative rate
            scale = {k: _contributions(x, conv, 1.0)["scale_factor"] for k, x in
                     (("m", m), ("p", p))}
            hd_model = (scale["m"] - scale["p"]) / 2         # the term at c = 1 (linear in c)
            hd = (m.value - p.value) / 2
            half = (m.half_width + p.half_width) / 2
            cs = [v / hd_model for v in (hd - half, hd + half)]
            out.append(_own(f"{m.id} / {p.id}", hd / hd_model, cs))
    return out


def c_agreement(rows: Sequence[OwnC], ids: Sequence[str] | None = None) -> dict:
    """Whether the precise own-c intervals share a value.

    Parameters
    ----------
    rows : sequence of OwnC
    ids : sequence of str, optional
        The rows to compare (default: every precise row).

    Returns
    -------
    dict with "ids" (the precise rows compared), "low"/"high" (the common interval, NaN when
    empty), "overlap" (bool), "c_min"/"c_max" (the range of their own c) and "spread"
    (c_max / c_min - 1).
    """
    use = [r for r in rows if r.precise and (ids is None or r.id in ids)]
    if not use:
        return dict(ids=(), low=math.nan, high=math.nan, overlap=False, c_min=math.nan,
                    c_max=math.nan, spread=math.nan)
    lo, hi = max(r.low for r in use), min(r.high for r in use)
    cs = [r.c for r in use]
    overlap = not exceeds(lo, hi)
    return dict(ids=tuple(r.id for r in use), low=lo if overlap else math.nan,
                high=hi if overlap else math.nan, overlap=overlap, c_min=min(cs),
                c_max=max(cs), spread=max(cs) / min(cs) - 1)


# --------------------------------------------------------------------------- claims

CLAIM_SETUPS = ("face value", "explanation", "paper's numbers")


def claim_values(face: Mapping[str, float], ev: "cmp.Evaluation", tests_: Tests
                 ) -> dict[str, dict[str, float]]:
    """The claims' inputs in each of CLAIM_SETUPS.

    "face value" is the results rows as given. "explanation" replaces every published number
    by its noise-free value under the explanation and every breakdown noise sigma
    (results_contract.sigma_name) by the explanation's closed-form sigma at c x t.
    "paper's numbers" replaces every published number by the paper's value and every noise
    sigma by the level the paper's numbers show (Tests.noise: the closed-form sigma at c x t
    times min(1, shown factor)); the paper prints no noise number of its own. Quantities
    that neither set-up changes (Fig. 3's output noise, the three-axes study) are kept.

    Parameters
    ----------
    face : mapping quantity -> float
        As results_contract.claim_inputs.
    ev : comparison.Evaluation
        The explanation's.
    tests_ : Tests
        Of the same evaluation (its noise levels).
    """
    conv, c = ev.hypothesis.conventions, ev.time_scale
    expl, pap = dict(face), dict(face)
    for i, n in ev.numbers.items():
        if i in face:
            expl[i] = ev.explained[i]
            pap[i] = n.value
    for f in paper.figures().values():
        if f.kind != "breakdown" or "noise" not in f.panels:
            continue
        for g in f.gyros:
            name = contract.sigma_name(paper.result_id(f.figure, g, "noise"))
            if name not in face:
                continue
            num = paper.Published.constructed(name, f.figure, g, "noise")
            sig = cmp.model_noise_sigma_deg(num, conv, c)
            lev = tests_.noise.get(g)
            expl[name] = sig
            pap[name] = sig * (lev.applied_factor if lev else 1.0)
    return dict(zip(CLAIM_SETUPS, (dict(face), expl, pap)))
