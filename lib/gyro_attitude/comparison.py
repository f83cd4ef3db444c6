"""The comparison with the paper: the claims' verdicts and the comparison table.

It computes only; the prose, tables and plots are in gyro_attitude.report.comparison. The work
is split in three modules, all re-exported here so that ``comparison.X`` names every part:

- gyro_attitude.rules: the rules (pure functions, each threshold a constant);
- gyro_attitude.hypotheses: the explanation (hypotheses, the free factor c, cross-validation,
  the choice);
- this module: the claims' verdicts and the table's rows.

The claims read their inputs by the names of gyro_attitude.results_contract.

API
---
claim_figures
    The figures a claim rests on (its inputs are read from them, not typed).
ClaimVerdict, claim_verdicts
    The verdict on each qualitative claim (rules: rules.ORDERS_TOL, COMPARABLE_ORDERS,
    THREE_AXES_HOLDS, THREE_AXES_PARTLY).
TableRow, build_table
    The comparison table's numeric rows.
The names of gyro_attitude.rules and gyro_attitude.hypotheses
    Re-exported.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from . import hypotheses, paper, rules
from . import results_contract as contract
from .hypotheses import *  # noqa: F401,F403  (re-exported: comparison.X names every part)
from .hypotheses import _FS_HZ, Explanation, evaluate_hypothesis, explanation, model_deg, \
    model_noise_sigma_deg
from .paper import Published
from .rules import *  # noqa: F401,F403
from .rules import (COMPARABLE_ORDERS, ORDERS_TOL, THREE_AXES_HOLDS, THREE_AXES_PARTLY,
                    _le, in_digits, status_of, within_rel_tol)
from .sensors import Conventions, ErrorSources, get_gyro  # noqa: F401  (ErrorSources re-exported)

__all__ = list(rules.__all__) + list(hypotheses.__all__) + [
    "claim_figures", "ClaimVerdict", "claim_verdicts", "TableRow", "build_table", "Conventions"]


@dataclass(frozen=True)
class ClaimVerdict:
    """The verdict on one qualitative claim.

    Attributes
    ----------
    id : str
    status : str
        One of CLAIM_STATUSES.
    numbers : dict name -> float
        The computed quantities the verdict rests on (named in the claim's rule).
    missing : tuple of str
        The results quantities that were missing or not run under the paper's conditions
        (status "not evaluated").
    """

    id: str
    status: str
    numbers: dict = field(default_factory=dict)
    missing: tuple = ()


def _orders(a: float, b: float) -> float:
    return float(np.log10(abs(a) / abs(b)))


def _grade(ok: Sequence[bool]) -> str:
    return "holds" if all(ok) else "partly" if any(ok) else "does not hold"


def _bias(fig, g):
    return paper.result_id(fig, g, "bias")


def _sigma(fig, g):
    return contract.sigma_name(paper.result_id(fig, g, "noise"))


def claim_figures(claim_id: str) -> list:
    """The figures a claim rests on, from its row in data/published.csv ("fig05-07" ->
    Figs. 5, 6 and 7), as paper.FigureSpec in file order."""
    spec = paper.claims()[claim_id].figure
    m = re.fullmatch(r"fig(\d+)(?:-(\d+))?", spec)
    if m is None:
        raise ValueError(f"published.csv: {claim_id}: figure must read 'figNN' or 'figNN-MM', "
                         f"got {spec!r}")
    lo = int(m.group(1))
    hi = int(m.group(2)) if m.group(2) else lo
    return [f for f in paper.figures().values() if lo <= f.number <= hi]


# the claims' inputs, from the claims' figures (data/published.csv, data/figures.csv)
_BREAKDOWN = tuple((f.figure, f.gyro) for f in claim_figures("claim.bias_orders"))
_OPTICAL = {f.gyro: (f.figure, f.gyro) for f in claim_figures("claim.optical_bias_vs_noise")}
# the total at the positive swept rate the paper quotes, for each surface of the claim
_SURFACE_P50 = {f.gyro: next(p.id for p in paper.published_for_figure(f.figure) if p.x > 0)
                for f in claim_figures("claim.scale_one_order")}
THREE_AXES_MAX = contract.THREE_AXES_MAX_RATIO
_FIG3 = {g: contract.model_output_name(f.figure, g, "deviation_std")
         for f in claim_figures("claim.fig3_noise") for g in f.gyros}


def claim_verdicts(values: Mapping[str, float]) -> dict[str, ClaimVerdict]:
    """The verdict on each claim.* of the paper, from reproduced numbers.

    Parameters
    ----------
    values : mapping quantity -> float
        Results rows run under the paper's conditions (and the three-axes study's rows). A
        claim whose inputs are missing is "not evaluated".
    """
    def need(*names):
        return tuple(n for n in names if n not in values or not np.isfinite(values[n]))

    out = {}

    def put(id_, names, fn):
        miss = need(*names)
        if miss:
            out[id_] = ClaimVerdict(id_, "not evaluated", {}, miss)
        else:
            status, nums = fn()
            out[id_] = ClaimVerdict(id_, status, nums)

    v = values
    bias = [_bias(f, g) for f, g in _BREAKDOWN]
    sig = [_sigma(f, g) for f, g in _BREAKDOWN]

    def bias_orders():
        o1, o2 = _orders(v[bias[0]], v[bias[1]]), _orders(v[bias[1]], v[bias[2]])
        return (_grade([_le(abs(o1 - 3), ORDERS_TOL), _le(abs(o2 - 3), ORDERS_TOL)]),
                dict(mems_over_fog=o1, fog_over_laser=o2))
    put("claim.bias_orders", bias, bias_orders)

    def noise_orders():
        om = abs(_orders(v[sig[0]], v[sig[1]]))
        ol = _orders(min(v[sig[0]], v[sig[1]]), v[sig[2]])
        return (_grade([_le(om, COMPARABLE_ORDERS), _le(abs(ol - 3), ORDERS_TOL)]),
                dict(mems_vs_fog=om, laser_below=ol))
    put("claim.noise_orders", sig, noise_orders)

    def fig3():
        s = {g: v[q] for g, q in _FIG3.items()}
        nd = {g: get_gyro(g).noise_density_dps_per_rtHz for g in ("MEMS", "FOG")}
        return (_grade([not _le(s["MEMS"], s["laser"]), not _le(s["MEMS"], s["FOG"])]),
                dict(laser_over_mems=s["laser"] / s["MEMS"], fog_over_mems=s["FOG"] / s["MEMS"],
                     fog_density=nd["FOG"], mems_density=nd["MEMS"]))
    put("claim.fig3_noise", tuple(_FIG3.values()), fig3)

    opt = {g: (_bias(f, g), _sigma(f, g)) for g, (f, g) in _OPTICAL.items()}

    def optical():
        r = {g: abs(_orders(v[b], v[s])) for g, (b, s) in opt.items()}
        return (_grade([_le(x, COMPARABLE_ORDERS) for x in r.values()]),
                dict(fog_orders=r["FOG"], laser_orders=r["laser"]))
    put("claim.optical_bias_vs_noise", tuple(x for p in opt.values() for x in p), optical)

    def scale_one():
        sc = {g: _orders(v[_SURFACE_P50[g]], max(abs(v[b]), v[s]))
              for g, (b, s) in opt.items()}
        return (_grade([_le(abs(x - 1), ORDERS_TOL) for x in sc.values()]),
                dict(fog_orders=sc["FOG"], laser_orders=sc["laser"]))
    put("claim.scale_one_order",
        tuple(_SURFACE_P50.values()) + tuple(x for p in opt.values() for x in p), scale_one)

    rot = [v[k] for k in v if contract.is_claim_rotation_ratio(k) and np.isfinite(v[k])]

    def three():
        mr = v[THREE_AXES_MAX]
        status = ("holds" if _le(mr, THREE_AXES_HOLDS) else "partly"
                  if _le(mr, THREE_AXES_PARTLY) else "does not hold")
        nums = dict(max_ratio=mr)
        if rot:
            nums["rotation_ratio"] = max(rot)
        return status, nums
    put("claim.three_axes", (THREE_AXES_MAX,), three)
    return {c: out[c] for c in paper.claims() if c in out}


@dataclass(frozen=True)
class TableRow:
    """One numeric row of the comparison table (numbers and labels only; no prose).

    Attributes
    ----------
    number : paper.Published
    reproduced : float or None
        The figure notebook's value under the paper's conditions (None: not run so).
    face_deterministic, face_sigma : float
        Face-value (H0) closed form and noise std, deg.
    explained, explained_sigma : float
        Under the explanation, deg.
    role, evidence : str
    duplicate_of, duplicate_relation : str or None
        The number a duplicate follows from, and how ("mirror", "within noise").
    status : str
    """

    number: Published
    reproduced: float | None
    face_deterministic: float
    face_sigma: float
    explained: float
    explained_sigma: float
    role: str
    evidence: str
    duplicate_of: str | None
    duplicate_relation: str | None
    status: str

    @property
    def id(self) -> str:
        return self.number.id

    @property
    def ratio(self) -> float | None:
        """published / reproduced (None when not run; inf for a zero)."""
        if self.reproduced is None:
            return None
        return self.number.value / self.reproduced if self.reproduced else float("inf")

    @property
    def explained_ratio(self) -> float:
        return self.number.value / self.explained if self.explained else float("inf")

    @property
    def in_digits(self) -> bool:
        return in_digits(self.explained, self.number.interval)

    @property
    def within(self) -> bool:
        return within_rel_tol(self.explained, self.number.value)

    @property
    def counted(self) -> bool:
        """A prediction that counts: predicted, independent (so not noise-dominated)."""
        return self.role == "predicted" and self.evidence == "independent"


def build_table(reproduced: Mapping[str, float], expl: Explanation | None = None,
                fs_hz: float = _FS_HZ) -> list[TableRow]:
    """The numeric rows of the comparison table, in data/published.csv order.

    Parameters
    ----------
    reproduced : mapping id -> float
        The figure notebooks' values run under the paper's conditions ONLY; an id absent
        here gets status NOT_RUN.
    expl : Explanation, optional
        Default explanation().
    """
    expl = expl or explanation()
    ev = evaluate_hypothesis(expl.hypothesis, fs_hz=fs_hz)
    face = Conventions()
    rows = []
    for i, n in ev.numbers.items():
        rep = reproduced.get(i)
        rep = float(rep) if rep is not None and np.isfinite(rep) else None
        det = model_deg(n, face)
        sig = model_noise_sigma_deg(n, face, 1.0, fs_hz)
        e = ev.evidence[i]
        status = status_of(n.value, rep, ev.explained[i], det, sig, ev.noise_sigma[i])
        rows.append(TableRow(n, rep, det, sig, ev.explained[i], ev.noise_sigma[i], ev.role[i],
                             e.kind, e.duplicate_of, e.relation, status))
    return rows
