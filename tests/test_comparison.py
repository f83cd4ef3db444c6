"""The published numbers as data, the comparison table and its status rule."""

import csv
import re
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gyro_attitude import comparison as cmp
from gyro_attitude import discrepancies
from gyro_attitude.published import load_published, published_value

ROOT = Path(__file__).resolve().parents[1]

# The ids and values issue 4 lists, typed independently of data/published.csv.
ISSUE_IDS = {
    "fig05.mems.bias": -2.018, "fig05.mems.accel": -0.0168, "fig06.fog.bias": -1e-3,
    "fig07.laser.bias": -3.98e-6, "fig08.mems.scale": -0.4, "fig09.fog.scale": -0.0824,
    "fig10.laser.scale": -2.1e-4, "fig11.mems.total.m50": -0.2178,
    "fig11.mems.total.p50": -4.0216, "fig12.fog.total.m50": 0.0389,
    "fig12.fog.total.p50": -0.0411, "fig13.laser.total.m50": 0.001037,
    "fig13.laser.total.p50": -0.001042, "fig14.mems.scale.m50": 2, "fig14.mems.scale.p50": -2,
    "fig15.fog.scale.m50": 0.04, "fig15.fog.scale.p50": -0.04,
    "fig16.laser.scale.m50": 0.001039, "fig16.laser.scale.p50": -0.001039,
    "fig17.mems.accel.a50": -0.08,
}
CLAIMS = {"claim.bias_orders", "claim.noise_orders", "claim.fig3_noise",
          "claim.optical_bias_vs_noise", "claim.scale_one_order", "claim.three_axes"}


def test_published_has_exactly_the_issue_ids_and_values():
    rows = load_published()
    ids = [r["id"] for r in rows]
    assert len(ids) == len(set(ids))
    assert set(ids) == set(ISSUE_IDS) | CLAIMS
    for i, v in ISSUE_IDS.items():
        assert published_value(i) == v


def _numbers_in(sentence):
    s = sentence.replace("·10^", "e").replace("10^-3", "1e-3").replace("−", "-")
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", s)]


def test_each_published_value_appears_in_its_sentence():
    # the sentence is the paper's; the value must be readable from it (sign included)
    for r in load_published():
        if r["value"] is None:
            continue
        nums = _numbers_in(r["sentence"])
        assert any(np.isclose(n, r["value"], rtol=1e-12) or np.isclose(-n, r["value"])
                   and r["value"] > 0 for n in nums), (r["id"], nums)


def test_published_value_errors():
    with pytest.raises(ValueError, match="unknown"):
        published_value("fig99.x")
    with pytest.raises(ValueError, match="qualitative"):
        published_value("claim.three_axes")


def test_every_numeric_id_has_a_case():
    assert set(cmp.CASES) == set(ISSUE_IDS)
    assert cmp.CASES["fig12.fog.total.m50"].rate_dps == -50.0
    assert cmp.CASES["fig17.mems.accel.a50"].accel_ms2 == 50.0


@pytest.mark.parametrize("id_", [i for i in ISSUE_IDS if ".total." not in i])
def test_deterministic_simulation_equals_closed_form(id_):
    # noise off in these ids: the simulation of a constant rate is exact to rounding
    sim = cmp.case_simulated_deg(id_)
    assert_allclose(sim, cmp.case_closed_form_deg(id_), rtol=1e-9, atol=1e-12)


def test_status_rule():
    assert cmp.status_of(-2.0, -2.09) == "reproduced"            # 4.5 %
    assert cmp.status_of(-2.0, -2.11) == "not reproduced"        # 5.5 %
    assert cmp.status_of(-2.0, -10.0, explained=-1.95) == "explained"
    assert cmp.status_of(-2.0, -10.0, explained=-1.8) == "not reproduced"
    # noise-dominated: sigma 1 >= |deterministic| 0.1, published inside +-3 sigma
    assert cmp.status_of(2.5, 0.0, deterministic=0.1, noise_sigma=1.0) == "reproduced"
    assert cmp.status_of(3.5, 0.0, deterministic=0.1, noise_sigma=1.0) == "not reproduced"
    # not noise-dominated: the band does not apply
    assert cmp.status_of(2.5, 0.0, deterministic=2.0, noise_sigma=1.0) == "not reproduced"


def test_time_scale_fit_recovers_a_planted_factor():
    conv = cmp.Conventions(span="range")
    planted = {i: cmp.case_closed_form_deg(i, conv, 0.37 * cmp.PAPER_DURATION_S)
               for i in cmp.BIAS_IDS}
    assert_allclose(cmp.fit_time_scale(planted, conv, cmp.BIAS_IDS), 0.37, rtol=1e-9)


def test_hypothesis_lookup():
    assert cmp.hypothesis("H0 face value").fit_time_scale is False
    with pytest.raises(ValueError, match="explanation"):
        cmp.hypothesis("H9")


def _read_table():
    path = ROOT / "results" / "comparison.csv"
    if not path.exists():
        pytest.skip("results/comparison.csv not generated yet (make figures)")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_committed_table_has_every_id_and_follows_the_rule():
    rows = _read_table()
    assert [r["id"] for r in rows] == [r["id"] for r in load_published()]
    assert list(rows[0]) == list(cmp.TABLE_COLUMNS)
    for r in rows:
        if r["id"] in cmp.CASES:
            pub, rep = float(r["published"]), float(r["reproduced"])
            exp = float(r["explained"]) if r["explained"] else None
            det = cmp.case_closed_form_deg(r["id"])
            sig = cmp.case_noise_sigma_deg(r["id"])
            assert r["status"] == cmp.status_of(pub, rep, exp, det, sig), r["id"]
            assert_allclose(float(r["ratio"]), pub / rep, rtol=1e-8)
            assert r["note"]
        else:
            assert r["status"] in ("holds", "partly", "does not hold", "not evaluated")


def test_committed_deterministic_rows_equal_closed_forms():
    rows = {r["id"]: r for r in _read_table()}
    h = cmp.hypothesis("H3 span as range + time scale")
    c = cmp.evaluate_hypothesis(h)["time_scale"]
    explained = discrepancies.explained_values(h, c)
    for i, case in cmp.CASES.items():
        if not case.sources.noise:
            # written with 10 significant digits
            assert_allclose(float(rows[i]["reproduced"]), cmp.case_closed_form_deg(i),
                            rtol=1e-9)
        if rows[i]["explained"]:
            assert_allclose(float(rows[i]["explained"]), explained[i], rtol=1e-9)


def test_claim_verdicts_follow_the_numbers():
    base = {"fig05.mems.bias": -1.0, "fig06.fog.bias": -1e-3, "fig07.laser.bias": -1e-6,
            "fig05.mems.noise.sigma_closed_form": 1e-2,
            "fig06.fog.noise.sigma_closed_form": 2e-2,
            "fig07.laser.noise.sigma_closed_form": 1e-5,
            "fig03.mems.deviation_std": 1.0, "fig03.fog.deviation_std": 0.5,
            "fig03.laser.deviation_std": 0.01, "fig12.fog.total.p50": -0.2,
            "fig13.laser.total.p50": -1e-4, "three_axes.max_ratio": 1.1}
    v = cmp.claim_verdicts(base)
    assert v["claim.bias_orders"][0] == "holds"
    assert v["claim.noise_orders"][0] == "holds"
    assert v["claim.fig3_noise"][0] == "holds"
    assert v["claim.three_axes"][0] == "holds"
    v = cmp.claim_verdicts({**base, "fig03.fog.deviation_std": 2.0,
                            "fig06.fog.bias": -1e-1, "three_axes.max_ratio": 5.0})
    assert v["claim.fig3_noise"][0] == "partly"
    assert v["claim.bias_orders"][0] == "does not hold"   # 1 and 5 orders
    assert v["claim.three_axes"][0] == "does not hold"
