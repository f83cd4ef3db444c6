"""Tests of gyro_attitude.budget: closed form against simulation, crossing times against a direct
solve, the summary table, and bad datasheet files.

Runs in a few seconds: the simulated budgets use 200 Hz (the closed forms, and therefore the
comparison, do not depend on the sample rate under "sqrt_fs") and at most 60 s.
"""

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gyro_attitude import budget, closed_form, report, sensors
from gyro_attitude.sensors import Conventions, ErrorSources, get_gyro
from gyro_attitude.units import G0

FS = 200.0          # updates every 4 / 200 = 0.02 s: 1, 10 and 60 s are on the grid
N_RUNS = 400        # noise realisations: relative standard error of a std 1/sqrt(798) = 3.5 %
HORIZONS = (1.0, 10.0, 60.0)


def _budget(gyro="MEMS", rate=10.0, accel=10.0, **kw):
    args = dict(horizons_s=HORIZONS, fs_hz=FS, simulate_max_s=60.0, noise_fs_max_s=10.0,
                n_noise_runs=N_RUNS, noise_long_fs_hz=8.0, seed=11)
    args.update(kw)
    return budget.error_budget(gyro, rate, accel, **args)


@pytest.fixture(scope="module")
def mems():
    return _budget("MEMS")


@pytest.fixture(scope="module")
def example():
    return _budget(str(budget.example_gyro_path()))


# --------------------------------------------------------------------------- closed form vs sim

@pytest.mark.parametrize("fixture", ["mems", "example"])
def test_deterministic_sources_match_closed_form(fixture, request):
    # Only the roll gyro is disturbed (the default): every rotation is about the roll axis, the
    # exact quaternion update integrates a constant rate exactly, so the only difference is
    # floating-point rounding over <= 3000 updates (1e-12 observed over 900 000 updates).
    b = request.getfixturevalue(fixture)
    for key in ("bias", "accel", "scale_factor", "deterministic"):
        np.testing.assert_allclose(b.simulated[key], b.closed_form[key], rtol=1e-9, atol=1e-15,
                                   err_msg=key)


def test_closed_form_values_are_the_papers_formulas(mems):
    spec = get_gyro("MEMS")
    b_dps = 0.1e-2 * 2 * spec.range_dps            # 0.1 % of span, span = 2 x 500 deg/s
    s_dps = 0.02 * 10.0 / G0                       # (deg/s)/g times a_r in g
    k = 0.01
    t = np.array(HORIZONS)
    np.testing.assert_allclose(mems.closed_form["bias"], -b_dps * t, rtol=1e-12)
    np.testing.assert_allclose(mems.closed_form["accel"], -s_dps * t, rtol=1e-12)
    np.testing.assert_allclose(mems.closed_form["scale_factor"], -10.0 * k * t, rtol=1e-12)
    np.testing.assert_allclose(mems.closed_form["deterministic"],
                               -((b_dps + s_dps) * (1 + k) + 10.0 * k) * t, rtol=1e-12)
    np.testing.assert_allclose(mems.closed_form["noise"], 0.0035 * np.sqrt(t), rtol=1e-12)


@pytest.mark.parametrize("fixture", ["mems", "example"])
def test_noise_std_matches_closed_form(fixture, request):
    # The std of N_RUNS independent Gaussian realisations has relative standard error
    # 1/sqrt(2 (N_RUNS - 1)); 4 standard errors (seeded, so this is deterministic anyway).
    b = request.getfixturevalue(fixture)
    tol = 4 / math.sqrt(2 * (N_RUNS - 1))
    np.testing.assert_allclose(b.simulated["noise"], b.closed_form["noise"], rtol=tol)
    # the low-rate batch (8 Hz instead of 200 Hz) gives the same sigma: rate-independent
    assert b.noise_long_fs_hz == 8.0
    np.testing.assert_allclose(b.simulated["noise_long_fs"], b.closed_form["noise"], rtol=tol)


def test_noise_rate_independence():
    assert budget.noise_rate_independent("MEMS", 1000.0, 8.0)
    assert budget.noise_rate_independent("MEMS", 1000.0, 8.0,
                                         budget.DEFAULT_CONVENTIONS.replace(noise="sqrt_half_fs"))
    for conv in (budget.DEFAULT_CONVENTIONS.replace(noise="sqrt_bandwidth"),
                 budget.DEFAULT_CONVENTIONS.replace(noise="density_as_sigma"),
                 budget.DEFAULT_CONVENTIONS.replace(bandlimit=True)):
        assert not budget.noise_rate_independent("MEMS", 1000.0, 8.0, conv)
    # closed form: sigma(1 h) = N sqrt(3600 s) at any rate under "sqrt_fs"
    for fs in (8.0, 200.0, 1000.0):
        assert closed_form.noise_angle_std_deg("MEMS", 3600.0, fs) == pytest.approx(0.0035 * 60)


def test_rate_dependent_noise_is_not_simulated_at_a_low_rate():
    b = _budget("FOG", horizons_s=(1.0, 20.0), noise_fs_max_s=1.0, n_noise_runs=20,
                conventions=budget.DEFAULT_CONVENTIONS.replace(noise="density_as_sigma"))
    assert b.noise_long_fs_hz is None
    assert np.isfinite(b.simulated["noise"][0]) and np.isnan(b.simulated["noise"][1])


def test_shares_and_totals(mems):
    t = np.array(HORIZONS)
    m = {k: abs(mems.closed_form[k]) for k in ("bias", "accel", "scale_factor", "noise")}
    tot = sum(m.values())
    for k in m:
        np.testing.assert_allclose(mems.shares_closed_form[k], m[k] / tot, rtol=1e-12)
    np.testing.assert_allclose(sum(mems.shares_closed_form.values()), 1.0, rtol=1e-12)
    assert all(mems.dominant(i) == "bias" for i in range(len(t)))
    k = 0.01
    np.testing.assert_allclose(mems.closed_form["total"],
                               abs(mems.closed_form["deterministic"])
                               + mems.closed_form["noise"] * (1 + k), rtol=1e-12)
    errs = budget.closed_form_errors("MEMS", 10.0, 10.0, t, FS)
    np.testing.assert_allclose(budget.combine(errs, "rss", 2.0),
                               np.hypot(errs["deterministic"], 2 * errs["noise_total"]))
    np.testing.assert_allclose(budget.combine(errs, "worst_case"),
                               abs(errs["bias"]) + abs(errs["accel"]) + abs(errs["scale_factor"])
                               + errs["noise_total"])
    sh = budget.shares(errs, "rss")
    np.testing.assert_allclose(sum(sh.values()), 1.0)
    # the simulated total is combined the same way from the simulated parts
    np.testing.assert_allclose(mems.simulated["total"],
                               abs(mems.simulated["deterministic"])
                               + mems.simulated["noise"] * (1 + k), rtol=1e-12)


def test_three_disturbed_axes_depart_from_the_single_axis_closed_form():
    # Why the budget disturbs the roll gyro only: with the paper's three-axis block the Euler
    # roll error of the MEMS bias at 10 s is ~9 % above -B t (cross-axis coupling).
    b = _budget("MEMS", rate=0.0, horizons_s=(10.0,), simulate_max_s=10.0, n_noise_runs=2,
                conventions=Conventions())
    ratio = b.simulated["bias"][0] / b.closed_form["bias"][0]
    assert 1.05 < ratio < 1.15


# --------------------------------------------------------------------------- crossing times

def _direct(gyro, rate, accel, thr, rule, n_sigma, conv=budget.DEFAULT_CONVENTIONS):
    def f(t):
        e = budget.closed_form_errors(gyro, rate, accel, [t], 1000.0, conv)
        return budget.combine(e, rule, n_sigma)[0] - thr
    return brentq(f, 1e-12, 1e13, xtol=1e-15, rtol=1e-13, maxiter=500)


@pytest.mark.parametrize("rule", sorted(budget.COMBINE_RULES))
@pytest.mark.parametrize("gyro", ["MEMS", "FOG", "laser", "example"])
@pytest.mark.parametrize("rate", [0.0, 10.0, -50.0])
def test_time_to_threshold_against_direct_solve(gyro, rate, rule):
    if gyro == "example":
        gyro = str(budget.example_gyro_path())
    for thr in budget.THRESHOLDS_DEG:
        for n_sigma in (1.0, 3.0):
            d = budget.drift_dps(gyro, rate, 10.0, rule=rule)
            c = budget.arw_deg_per_rts(gyro, 1000.0)
            t = budget.time_to_threshold_s(thr, d, c, n_sigma, rule)
            assert t == pytest.approx(_direct(gyro, rate, 10.0, thr, rule, n_sigma), rel=1e-9)


def test_time_to_threshold_limits():
    assert budget.time_to_threshold_s(1.0, 0.0, 0.0) == math.inf
    assert budget.time_to_threshold_s(1.0, 0.0, 0.0, rule="rss") == math.inf
    for rule in budget.COMBINE_RULES:
        assert budget.time_to_threshold_s(2.0, -0.5, 0.0, 1.0, rule) == pytest.approx(4.0)
        assert budget.time_to_threshold_s(2.0, 0.0, 0.5, 2.0, rule) == pytest.approx(4.0)
    with pytest.raises(ValueError, match="threshold_deg"):
        budget.time_to_threshold_s(0.0, 1.0, 1.0, rule="rss")
    with pytest.raises(ValueError, match="combine"):
        budget.time_to_threshold_s(1.0, 1.0, 1.0, rule="sum")


def test_budget_crossing_times(mems, example):
    for b in (mems, example):
        for thr, t in zip(b.thresholds_deg, b.time_to_s):
            assert t == pytest.approx(_direct(b.spec, b.rate_dps, b.accel_ms2, thr, "linear",
                                              1.0), rel=1e-9)
    # read off the simulated total: the deterministic part is exact and dominates the MEMS
    # crossing, so only the linear interpolation between updates (0.02 s apart) is left
    np.testing.assert_allclose(mems.time_to_s_simulated, mems.time_to_s, rtol=2e-3)
    # the example crosses 0.1 deg near 1 min, where the noise is ~6 % of the total: a noise std
    # 4 standard errors (14 %) off moves the total by < 1 %, and the crossing time about as much
    np.testing.assert_allclose(example.time_to_s_simulated[:1], example.time_to_s[:1],
                               rtol=0.02)
    assert np.isnan(example.time_to_s_simulated[1])   # 1 deg after ~10 min: beyond 60 s


# --------------------------------------------------------------------------- rows, summary

def test_rows_names_and_round_trip(mems, tmp_path):
    rows = budget.budget_rows(mems)
    q = {r["quantity"]: r for r in rows}
    for key in budget.KEYS:
        for lab in ("t1s", "t10s", "t60s"):
            assert f"budget.mems.{key}.{lab}_closed_form" in q
            assert f"budget.mems.{key}.{lab}_simulated" in q
    assert q["budget.mems.bias.t10s_closed_form"]["value"] == pytest.approx(-10.0)
    assert q["budget.mems.time_to_0.1deg_s"]["unit"] == "s"
    assert "budget.mems.time_to_1deg_s" in q and "budget.mems.noise.t10s_share" in q
    path = report.write_rows(tmp_path / "budget-MEMS.csv", rows)
    back = {r["quantity"]: r["value"] for r in report.read_rows(path)}
    assert back["budget.mems.time_to_1deg_s"] == pytest.approx(mems.time_to_s[1], rel=1e-9)
    assert budget.horizon_label(3600.0) == "t1h" and budget.horizon_label(60.0) == "t60s"


def test_summary_table():
    tab = budget.summary_table()
    assert len(tab) == 3 * 2 * 3
    by = {(r["gyro"], r["rate_dps"], r["bias_case"]): r for r in tab}
    key = "time_to_1deg_s"
    # MEMS at rest, bias removed: the acceleration sensitivity S a_r (with 1 + k) and the noise
    s = 0.02 * 10.0 / G0 * 1.01
    c = 0.0035 * 1.01
    t = by[("MEMS", 0.0, "ideal")][key]
    assert s * t + c * math.sqrt(t) == pytest.approx(1.0, rel=1e-12)
    assert by[("MEMS", 0.0, "datasheet")][key] < by[("MEMS", 0.0, "corrected")][key] \
        < by[("MEMS", 0.0, "ideal")][key]
    assert by[("MEMS", 10.0, "datasheet")][key] < by[("FOG", 10.0, "datasheet")][key] \
        < by[("laser", 10.0, "datasheet")][key]
    assert by[("laser", 0.0, "ideal")]["dominant_at_1deg"] == "noise"
    rows = budget.summary_rows(tab)
    names = {r["quantity"] for r in rows}
    assert "budget.summary.mems.r0dps.corrected.time_to_1deg_s" in names
    assert "budget.summary.laser.r10dps.datasheet.error_at_t1h_deg" in names
    md = budget.summary_markdown(tab)
    assert md.count("\n") == len(tab) + 1 and "never" not in md
    assert "recommendation" in budget.summary_conclusion(tab)
    assert budget.format_duration(math.inf) == "never"
    assert budget.format_duration(5400.0) == "1.5 h"


def test_plot_budget(mems):
    import matplotlib.pyplot as plt
    fig = budget.plot_budget(mems)
    assert len(fig.axes) == 2 and fig.axes[1].get_xscale() == "log"
    plt.close(fig)
    assert "0.1 deg after" in budget.budget_markdown(mems)


# --------------------------------------------------------------------------- datasheets

def test_example_datasheet():
    spec = sensors.load_spec(budget.example_gyro_path())
    assert spec.name == "example_tactical"
    b_dph = sensors.bias_rps(spec) * 180 / math.pi * 3600
    assert b_dph == pytest.approx(1.0, rel=0.01)                # 1 deg/h
    assert spec.noise_density_dps_per_rtHz * 60 == pytest.approx(0.05, rel=0.01)  # deg/sqrt(h)
    assert budget.file_name(spec) == "example_tactical"


GOOD = json.loads(budget.example_gyro_path().read_text())


def _without(key):
    return {k: v for k, v in GOOD.items() if k != key}


BAD = {
    "missing field": (json.dumps(_without("bias_pct_span")), "bias_pct_span: missing field"),
    "wrong unit": (json.dumps({**_without("bias_pct_span"), "bias_dps": 2.8e-4}),
                   "bias_dps: wrong unit for 'bias'"),
    "negative density": (json.dumps({**GOOD, "noise_density_dps_per_rtHz": -1e-3}),
                         "noise_density_dps_per_rtHz: must be finite and >= 0"),
    "not JSON": ("name: example\nrange_dps: 500\n", "not valid JSON"),
    "not a number": (json.dumps({**GOOD, "range_dps": "fast"}), "range_dps: must be a number"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_datasheet_stops_with_a_named_problem(case, tmp_path):
    text, message = BAD[case]
    path = tmp_path / "my_gyro.json"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as err:
        sensors.load_spec(path)
    assert "my_gyro.json" in str(err.value)
    # the budget relies on load_spec: the same error, before any simulation
    with pytest.raises(ValueError, match=message):
        budget.error_budget(str(path), simulate_max_s=0.0)
    with pytest.raises(ValueError, match=message):
        budget.closed_form_errors(str(path), 0.0, 0.0, [1.0])


def test_missing_datasheet_file(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        budget.error_budget(str(tmp_path / "nope.json"))


def test_bad_budget_parameters():
    with pytest.raises(ValueError, match="combine"):
        budget.error_budget("FOG", rule="sum", simulate_max_s=0.0)
    with pytest.raises(ValueError, match="n_noise_runs"):
        budget.error_budget("FOG", n_noise_runs=1)
    with pytest.raises(ValueError, match="horizons_s"):
        budget.error_budget("FOG", horizons_s=(10.0, 1.0), simulate_max_s=0.0)
    with pytest.raises(ValueError, match="horizons_s: 1.001 s is not an attitude update time"):
        budget.error_budget("FOG", horizons_s=(1.001,), n_noise_runs=2)


def test_closed_form_only_budget():
    b = budget.error_budget("laser", 10.0, 10.0, simulate_max_s=0.0)
    assert b.simulated_span_s == 0.0 and not b.timings_s
    assert np.all(np.isnan(b.simulated["total"]))
    assert np.all(np.isnan(b.time_to_s_simulated))
    assert b.time_to_s[1] == pytest.approx(_direct("laser", 10.0, 10.0, 1.0, "linear", 1.0),
                                           rel=1e-9)
    # a source whose datasheet value is zero contributes exactly nothing
    assert np.all(b.closed_form["accel"] == 0)
    assert ErrorSources.only("accel").accel
