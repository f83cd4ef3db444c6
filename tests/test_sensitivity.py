"""Tests of gyro_attitude.sensitivity: the one-at-a-time sensitivity table (issue 5)."""

import numpy as np
import pytest

from gyro_attitude import comparison, sensitivity, sensors
from gyro_attitude.sensitivity import CHOICES, DEFAULTS, NUMERIC_IDS


@pytest.fixture(scope="module")
def table():
    return sensitivity.sensitivity_table()


def rows_of(table, id_, choice):
    return [r for r in table if r["id"] == id_ and r["choice"] == choice]


def row(table, id_, choice, variant_value):
    (r,) = [r for r in rows_of(table, id_, choice) if r["variant_value"] == variant_value]
    return r


def test_table_has_every_id_choice_and_variant_with_the_default_first(table):
    _, lists = sensitivity.resolve_variants()
    assert len(table) == len(NUMERIC_IDS) * sum(len(v) for v in lists.values())
    assert [r["id"] for r in table[::len(table) // len(NUMERIC_IDS)]] == list(NUMERIC_IDS)
    for i in NUMERIC_IDS:
        for c in CHOICES:
            rs = rows_of(table, i, c)
            assert [r["variant_value"] for r in rs] == list(lists[c])
            assert rs[0]["is_default"] and not any(r["is_default"] for r in rs[1:])
            assert rs[0]["value"] == rs[0]["default_value"] and rs[0]["rel_change"] == 0.0
            assert len({r["method"] for r in rs}) == 1
            assert all(np.isfinite(r["value"]) and r["unit"] == "deg" for r in rs)
    assert len({r["quantity"] for r in table}) == len(table)


def test_methods_follow_the_rule():
    for i in NUMERIC_IDS:
        for c in sensitivity.INTEGRATOR_CHOICES:
            assert sensitivity.method_of(i, c) == "simulated"
        for c in sensitivity.MODEL_CHOICES:
            expected = "simulated" if sensitivity.is_noisy(i) else "closed form"
            assert sensitivity.method_of(i, c) == expected
    assert sum(sensitivity.is_noisy(i) for i in NUMERIC_IDS) == 6   # the Figs. 11-13 totals


def test_default_variant_reproduces_case_simulated_deg_exactly(table):
    # batched noise-free groups and one-by-one noisy runs alike
    for i in NUMERIC_IDS:
        assert row(table, i, "fs_hz", DEFAULTS["fs_hz"])["value"] == \
            comparison.case_simulated_deg(i)


def test_simulated_variants_reproduce_case_simulated_deg_exactly(table):
    cases = [("fig09.fog.scale", "fs_hz", 100.0, dict(fs_hz=100.0)),
             ("fig05.mems.bias", "minor_steps", 8, dict(minor_steps=8)),
             ("fig16.laser.scale.p50", "taylor_order", 2, dict(taylor_order=2)),
             ("fig12.fog.total.m50", "noise", "sqrt_bandwidth", dict(noise="sqrt_bandwidth")),
             ("fig11.mems.total.p50", "disturbed_axes", (0,), dict(disturbed_axes=(0,))),
             ("fig13.laser.total.m50", "seed", 3, dict(seed=3))]
    for i, c, v, kw in cases:
        assert row(table, i, c, v)["value"] == comparison.case_simulated_deg(i, **kw), (i, c)


def test_closed_form_variants_are_case_closed_form_deg(table):
    r = row(table, "fig05.mems.bias", "span", "range")
    assert r["method"] == "closed form"
    assert r["value"] == comparison.case_closed_form_deg("fig05.mems.bias",
                                                         sensors.Conventions(span="range"))
    assert r["default_value"] == comparison.case_closed_form_deg("fig05.mems.bias")


def test_deterministic_id_does_not_move_with_the_noise_seed(table):
    i = "fig05.mems.bias"
    rs = rows_of(table, i, "seed")
    assert len(rs) == len(sensitivity.DEFAULT_VARIANTS["seed"])
    assert all(r["value"] == rs[0]["value"] and r["rel_change"] == 0.0 for r in rs)
    # and by simulation too: the noise term is off, so the seed cannot enter
    ref = comparison.case_simulated_deg(i, seed=0)
    assert all(comparison.case_simulated_deg(i, seed=s) == ref for s in (1, 7, 123))


def test_noisy_id_moves_with_the_seed_by_about_its_noise_sigma(table):
    i = "fig12.fog.total.m50"
    values = np.array([r["value"] for r in rows_of(table, i, "seed")])
    sigma = comparison.case_noise_sigma_deg(i)
    assert 0.4 * sigma < values.std(ddof=1) < 2.0 * sigma


def test_span_convention_changes_a_bias_id_by_the_factor_two_closed_form(table):
    full, half = sensors.Conventions(span="full"), sensors.Conventions(span="range")
    roll_only = dict(disturbed_axes=(0,))
    for i in ("fig05.mems.bias", "fig06.fog.bias", "fig07.laser.bias"):
        # exactly 2 when only the roll gyro carries the bias: a rotation about the roll axis
        # (up to absolute rounding, ~1e-16 rad: the laser's error is only 3e-7 rad)
        a = comparison.case_closed_form_deg(i, full.replace(**roll_only))
        b = comparison.case_closed_form_deg(i, half.replace(**roll_only))
        assert a == pytest.approx(2.0 * b, rel=1e-12, abs=1e-13)
        # with the bias on all three axes the run is a rotation by sqrt(3) |B| t about a tilted
        # axis and the roll angle is not linear in B: the factor departs from 2 by a relative
        # amount below that angle (in rad)
        angle = np.sqrt(3) * abs(sensors.bias_rps(sensors.get_gyro(comparison.CASES[i].gyro),
                                                  full)) * comparison.PAPER_DURATION_S
        ratio = comparison.case_closed_form_deg(i, full) / comparison.case_closed_form_deg(i, half)
        assert 0 < ratio / 2 - 1 < angle
        rel = row(table, i, "span", "range")["rel_change"]
        assert rel == pytest.approx(1 / ratio - 1, rel=1e-12)
    assert row(table, "fig07.laser.bias", "span", "range")["rel_change"] == \
        pytest.approx(-0.5, abs=1e-6)


def test_taylor_truncation_angle_matches_its_series_and_the_direct_formula():
    for phi in (0.5, 0.1, 0.01):
        for order in (2, 4):
            q = sensitivity.attitude.quaternion_increments(np.array([phi, 0.0, 0.0]), order)
            direct = 2 * np.arctan2(np.linalg.norm(q[:3]), q[3])
            assert sensitivity.taylor_update_angle_rad(phi, order) == pytest.approx(direct,
                                                                                    rel=1e-15)
    # the leading term of the order-2 excess, computed without cancellation at a tiny angle
    phi = 3.5e-3
    excess = sensitivity.taylor_drift_deg(np.degrees(phi), 1.0, 1.0, 1, 2) * np.pi / 180
    assert excess == pytest.approx(phi ** 5 / 480, rel=1e-5)
    assert sensitivity.taylor_update_angle_rad(0.3, None) == 0.3


def test_taylor_order_changes_a_constant_rate_result_by_the_truncation_error(table):
    i = "fig14.mems.scale.p50"   # scale factor only: rotations about the roll axis alone
    # coarse steps (4 deg per update) so that the truncation stands far above rounding
    kw = dict(fs_hz=100.0, minor_steps=8)
    exact = comparison.case_simulated_deg(i, **kw)
    for order, rel in ((2, 1e-6), (4, 1e-2)):
        change = comparison.case_simulated_deg(i, taylor_order=order, **kw) - exact
        predicted = sensitivity.taylor_change_deg(i, order, **kw)
        assert change == pytest.approx(predicted, rel=rel)
    assert abs(sensitivity.taylor_change_deg(i, 2, **kw)) > 1e3 * abs(
        sensitivity.taylor_change_deg(i, 4, **kw))          # order 4: far smaller
    # at the defaults (0.2 deg per update) the table's change is that same truncation error
    r = row(table, i, "taylor_order", 2)
    predicted = sensitivity.taylor_change_deg(i, 2)
    assert abs(predicted / r["default_value"]) < 1e-11
    assert r["value"] - r["default_value"] == pytest.approx(predicted, abs=1e-12)


def test_band_limit_passes_the_constant_noise_free_runs_unchanged():
    # the reason the band-limit variant of a noise-free id is its closed form
    for i in NUMERIC_IDS:
        if not sensitivity.is_noisy(i):
            on = comparison.case_simulated_deg(i, bandlimit=True)
            assert on == pytest.approx(comparison.case_simulated_deg(i), rel=1e-12, abs=0)


def test_noise_convention_scales_the_noise_part_of_a_total(table):
    i = "fig12.fog.total.m50"
    spec = sensors.get_gyro("FOG")
    det = comparison.case_closed_form_deg(i)
    base = row(table, i, "noise", "sqrt_fs")["value"] - det
    s0 = sensors.noise_sigma_rps(spec, DEFAULTS["fs_hz"])
    for name in sensors.NOISE_CONVENTIONS:
        ratio = sensors.noise_sigma_rps(spec, DEFAULTS["fs_hz"],
                                        sensors.Conventions(noise=name)) / s0
        part = row(table, i, "noise", name)["value"] - det
        assert part / base == pytest.approx(ratio, rel=2e-3)   # same draws, scaled sigma


def test_integrator_choices_leave_noise_free_ids_at_rounding_level(table):
    mc = sensitivity.max_abs_change(table)
    for k, i in enumerate(mc["ids"]):
        if not sensitivity.is_noisy(i):
            for c in sensitivity.INTEGRATOR_CHOICES:
                assert mc["matrix"][k, mc["choices"].index(c)] < sensitivity.NEGLIGIBLE_REL


def test_max_abs_change_picks_the_largest_variant(table):
    mc = sensitivity.max_abs_change(table)
    k, j = mc["ids"].index("fig06.fog.bias"), mc["choices"].index("span")
    assert mc["matrix"][k, j] == pytest.approx(0.5, rel=1e-4)   # see the span test
    assert mc["variant"][k, j] == "range" and mc["signed"][k, j] < 0
    assert mc["matrix"][k, mc["choices"].index("seed")] == 0.0
    assert mc["matrix"].shape == (len(NUMERIC_IDS), len(CHOICES))


def test_what_we_see_names_robust_and_hinging_ids_with_numbers(table):
    md = sensitivity.what_we_see_markdown(table)
    robust = md.split("**Hinges on a choice**")[0]
    hinge = md.split("**Hinges on a choice**")[1].split("**By choice**")[0]
    assert "`fig14.mems.scale.p50`" in robust and "`fig14.mems.scale.p50`" not in hinge
    assert "`fig06.fog.bias` (-0.0051 deg): span = range: -50 %" in hinge
    assert "noise seed" in hinge and "sigma" in hinge
    # a stricter threshold moves ids from robust to hinging
    strict = sensitivity.what_we_see_markdown(table, robust_rel=1e-3)
    assert "fig05.mems.accel" in strict.split("**Hinges on a choice**")[1].split("**By")[0]


def test_heatmap_has_a_log_colour_scale_and_labelled_axes(table):
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    fig = sensitivity.plot_heatmap(table)
    ax = fig.axes[0]
    assert isinstance(ax.images[0].norm, LogNorm)
    assert ax.get_xlabel() and ax.get_ylabel()
    assert [t.get_text() for t in ax.get_yticklabels()] == list(NUMERIC_IDS)
    plt.close(fig)


def test_resolve_variants_adds_the_default_and_validates():
    base, lists = sensitivity.resolve_variants({"minor_steps": [1, 8], "seed": [5]}, seed=2)
    assert lists["minor_steps"] == (4, 1, 8)
    assert lists["seed"] == (2, 5) and base["seed"] == 2
    assert lists["noise"] == tuple(sensors.NOISE_CONVENTIONS)
    with pytest.raises(ValueError, match="choice"):
        sensitivity.resolve_variants({"sample_rate": [100.0]})
    with pytest.raises(ValueError, match="noise"):
        sensitivity.resolve_variants({"noise": ["sqrt_2fs"]})
    with pytest.raises(ValueError, match="minor steps"):
        sensitivity.resolve_variants({"minor_steps": [3]})        # 10,000 samples / 3
    with pytest.raises(ValueError, match="fs_hz"):
        sensitivity.resolve_variants({"fs_hz": [100.05]})         # not a whole sample count
    with pytest.raises(ValueError, match="list"):
        sensitivity.resolve_variants({"span": "range"})
    with pytest.raises(ValueError, match="ids"):
        sensitivity.sensitivity_table(ids=["fig99.x.bias"])


def test_small_table_for_a_subset_is_consistent_with_the_full_one(table):
    ids = ["fig07.laser.bias", "fig13.laser.total.p50"]
    small = sensitivity.sensitivity_table({"fs_hz": [500.0], "seed": [4]}, ids=ids)
    for r in small:
        full = row(table, r["id"], r["choice"], r["variant_value"])
        assert r["value"] == full["value"] and r["rel_change"] == full["rel_change"]
