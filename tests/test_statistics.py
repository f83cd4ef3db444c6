"""gyro_attitude.statistics: noise ensembles, their envelopes, the intervals, reproducibility."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy import stats

from gyro_attitude import closed_form, experiment, statistics
from gyro_attitude.sensors import ErrorSources


def test_chunk_seeds_cover_every_realisation_once():
    chunks = statistics.chunk_seeds(1, 7, 3)
    assert [(a, b) for a, b, _ in chunks] == [(0, 3), (3, 6), (6, 7)]
    # the children of SeedSequence(1), in order
    kids = np.random.SeedSequence(1).spawn(3)
    assert [c.spawn_key for _, _, c in chunks] == [k.spawn_key for k in kids]


def test_noise_ensemble_shape_sources_and_distinct_realisations():
    run = statistics.noise_ensemble("FOG", 7, duration_s=0.2, seed=1, chunk_size=3)
    assert run.error_deg.shape == (7, 51, 3)          # 200 samples / 4 minor steps + 1
    assert run.clean_deg.shape == run.error_deg.shape
    assert run.settings["sources"] == ErrorSources.only("noise")
    assert run.settings["n_realisations"] == 7 and run.settings["chunk_size"] == 3
    assert np.unique(run.error_deg[:, -1, 0]).size == 7   # no chunk repeats another's noise
    assert_array_equal(run.error_deg[:, 0], 0.0)      # both attitudes start at the identity


def test_same_seed_is_byte_identical_and_other_seed_differs():
    a = statistics.noise_ensemble("MEMS", 5, duration_s=0.5, seed=3, chunk_size=2)
    b = statistics.noise_ensemble("MEMS", 5, duration_s=0.5, seed=3, chunk_size=2)
    c = statistics.noise_ensemble("MEMS", 5, duration_s=0.5, seed=4, chunk_size=2)
    assert a.error_deg.tobytes() == b.error_deg.tobytes()
    assert a.disturbed_deg.tobytes() == b.disturbed_deg.tobytes()
    assert not np.array_equal(a.error_deg, c.error_deg)


def test_each_chunk_is_simulate_with_its_spawned_seed():
    run = statistics.noise_ensemble("laser", 5, duration_s=0.2, seed=9, chunk_size=2)
    for start, stop, ss in statistics.chunk_seeds(9, 5, 2):
        ref = experiment.simulate("laser", np.zeros((stop - start, 200, 3)), 0.0, 1000.0,
                                  sources=ErrorSources.only("noise"),
                                  seed=np.random.default_rng(ss))
        # the same computation on the same numbers: equal bit for bit
        assert_array_equal(run.error_deg[start:stop], ref.error_deg)


def test_reduce_keeps_only_what_is_asked():
    prof = experiment.constant_profile(0.0, 0.2)
    full = statistics.simulate_ensemble("FOG", prof, 5, sources=ErrorSources.only("noise"),
                                        seed=2, chunk_size=2)
    last = statistics.simulate_ensemble("FOG", prof, 5, sources=ErrorSources.only("noise"),
                                        seed=2, chunk_size=2,
                                        reduce=lambda r: r.error_deg[:, -1, 0])
    assert last.shape == (5,)
    assert_array_equal(last, full.error_deg[:, -1, 0])  # same chunks, same seeds: exact


def test_ensemble_std_follows_closed_form_within_chi_bound():
    n = 400
    run = statistics.noise_ensemble("FOG", n, duration_s=2.0, seed=11)
    env = statistics.envelope(run)
    # the closed-form curve is the one of closed_form (checked there against sigma sqrt(t/fs))
    assert_allclose(env.closed_form_std_deg,
                    closed_form.noise_angle_std_deg("FOG", run.t_s, 1000.0), rtol=1e-15)
    # 99.9 % chi interval: the law is checked, not the seed; a correct law fails one check in
    # about a thousand seeds per time
    comp = statistics.compare_closed_form(env, times_s=(0.5, 1.0, 2.0), level=0.999)
    for c in comp:
        assert c["ratio_lo"] <= c["ratio"] <= c["ratio_hi"], c
        assert c["std_consistent"]
        assert abs(c["mean_deg"]) <= c["mean_bound_deg"], c   # zero mean, bound (S3)


def test_ensemble_mean_is_zero_for_every_channel():
    run = statistics.noise_ensemble("MEMS", 300, duration_s=1.0, seed=5)
    for ch in range(3):
        env = statistics.envelope(run, ch)
        # 4.4 standard errors: a 1e-5 two-sided tail, over 3 channels x 251 correlated times
        assert np.all(np.abs(env.mean_deg) <= 4.4 * env.closed_form_std_deg / np.sqrt(300))


def test_std_ratio_interval_is_the_chi_quantile():
    n = 1000
    lo, hi = statistics.std_ratio_interval(n, 0.95)
    # the same quantity through scipy's chi distribution: equal to rounding
    assert_allclose([lo, hi], np.array(stats.chi.ppf([0.025, 0.975], n - 1)) / np.sqrt(n - 1),
                    rtol=1e-12)
    # large-n normal approximation 1 +- z / sqrt(2 (n - 1)); its error is O(1/n) = 1e-3
    z = stats.norm.ppf(0.975)
    assert_allclose([lo, hi], [1 - z / np.sqrt(2 * (n - 1)), 1 + z / np.sqrt(2 * (n - 1))],
                    rtol=2e-3)


def test_std_ratio_interval_covers_95_percent():
    rng = np.random.default_rng(0)
    m, n = 40000, 10
    s = rng.standard_normal((m, n)).std(axis=1, ddof=1)
    lo, hi = statistics.std_ratio_interval(n, 0.95)
    cover = np.mean((s >= lo) & (s <= hi))
    # binomial std of the coverage with 40,000 trials: sqrt(0.95 * 0.05 / 40000) = 0.0011; 4x
    assert_allclose(cover, 0.95, atol=0.0044)


def test_exceedance_counts_and_interval():
    e = statistics.exceedance(np.array([0.0, 4.0, -5.0, 1.0, 2.9]), 1.0, k=3.0)
    assert e["count"] == 2 and e["n"] == 5
    assert_allclose(e["fraction"], 0.4, rtol=0)
    assert_allclose(e["expected"], 2 * stats.norm.sf(3.0), rtol=1e-15)
    assert 0 < e["fraction_lo"] < 0.4 < e["fraction_hi"] < 1
    none = statistics.exceedance(np.zeros(10), 1.0)
    assert none["count"] == 0 and none["fraction_lo"] == 0.0
    # a large normal sample: the normal law's 0.27 % is inside the Clopper-Pearson interval;
    # at 99.9 % so that the check is about the formula, not about the seed
    big = statistics.exceedance(np.random.default_rng(0).standard_normal(200000), 1.0,
                                level=0.999)
    assert big["consistent"]
    assert_allclose(big["fraction"], big["expected"], rtol=0.15)   # 3.3 binomial std of 540


def test_noise_study_rows_and_markdown():
    studies = statistics.noise_studies(["MEMS", "laser"], seed=3, n_realisations=40,
                                       duration_s=1.0, times_s=(0.5, 1.0), n_show=2)
    assert studies["MEMS"].sample_deg.shape == (2, 251)
    assert studies["MEMS"].final_deg.shape == (40,)
    # gyro i has seed + i: independent draws, so the two gyros' ratios differ
    assert studies["MEMS"].settings["seed"] == 3 and studies["laser"].settings["seed"] == 4
    assert studies["MEMS"].comparison[-1]["ratio"] != studies["laser"].comparison[-1]["ratio"]
    rows = statistics.noise_rows(studies)
    q = {r["quantity"]: r["value"] for r in rows}
    for name in ("noise_statistics.mems.std_1s", "noise_statistics.mems.std_1s_closed_form",
                 "noise_statistics.mems.ratio", "noise_statistics.laser.ratio_0.5s",
                 "noise_statistics.laser.exceed_3sigma_fraction",
                 "noise_statistics.n_realisations", "noise_statistics.ratio_lo"):
        assert name in q
    assert q["noise_statistics.mems.ratio"] == q["noise_statistics.mems.ratio_1s"]
    text = statistics.noise_markdown(rows, ["MEMS", "laser"])
    assert f"{q['noise_statistics.mems.std_1s']:.4g}" in text    # the text carries the numbers
    assert "**MEMS**" in text and "**laser**" in text


def test_plot_envelopes_one_panel_per_gyro_plus_loglog():
    studies = statistics.noise_studies(["FOG"], n_realisations=5, duration_s=0.4,
                                       times_s=(0.4,), n_show=2)
    fig = statistics.plot_envelopes(studies, title="t")
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 2
    assert visible[1].get_xscale() == "log" and visible[1].get_yscale() == "log"
    assert all(ax.get_xlabel() == "time [s]" for ax in visible)
    from gyro_attitude.plotting import plt
    plt.close(fig)


@pytest.mark.parametrize("kwargs", [
    dict(n_realisations=0), dict(n_realisations=True), dict(n_realisations=2.5),
    dict(chunk_size=0), dict(seed=-1), dict(seed=1.5), dict(duration_s=0.0),
    dict(duration_s=0.0015),   # 1.5 samples at 1 kHz
])
def test_noise_ensemble_rejects_bad_input(kwargs):
    base = dict(n_realisations=3, duration_s=0.1)
    with pytest.raises(ValueError):
        statistics.noise_ensemble("MEMS", **{**base, **kwargs})


def test_other_bad_input():
    run = statistics.noise_ensemble("MEMS", 3, duration_s=0.1)
    env = statistics.envelope(run)
    with pytest.raises(ValueError, match="channel"):
        statistics.envelope(run, 3)
    one = statistics.noise_ensemble("MEMS", 1, duration_s=0.1)
    with pytest.raises(ValueError, match="realisations"):
        statistics.envelope(one)
    for t in (0.0, 0.2, 0.0421):             # t = 0, beyond the run, off the 4 ms update grid
        with pytest.raises(ValueError, match="times_s"):
            statistics.compare_closed_form(env, times_s=(t,))
    with pytest.raises(ValueError, match="level"):
        statistics.std_ratio_interval(10, 1.0)
    with pytest.raises(ValueError, match="n"):
        statistics.std_ratio_interval(1)
    with pytest.raises(ValueError, match="sigma"):
        statistics.exceedance(np.ones(3), 0.0)
    with pytest.raises(ValueError, match="profile"):
        statistics.simulate_ensemble("MEMS", np.zeros((10, 2)), 2)
    with pytest.raises(ValueError, match="gyro"):
        statistics.noise_ensemble("no such gyro", 2, duration_s=0.1)
