"""Tests of gyro_attitude.experiment: rate profiles and the error experiment of Fig. 4."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy import stats

from gyro_attitude import closed_form, experiment
from gyro_attitude.experiment import (constant_profile, n_samples, piecewise_linear_profile,
                                      SimOptions, sample_times, simulate, step_profile,
                                      successive_axes_profile)
from gyro_attitude.sensors import Conventions, ErrorSources

U = np.finfo(float).eps / 2


# --------------------------------------------------------------------------- profiles

def test_sample_times_and_counts():
    assert n_samples(10.0, 1000.0) == 10_000
    assert n_samples(0.1, 1000.0) == 100                         # 0.1 * 1000 is 100.00000000000001
    assert_allclose(sample_times(0.01, 1000.0), (np.arange(10) + 0.5) / 1000, rtol=1e-15)


def test_constant_profile():
    p = constant_profile(10.0, 0.5, 100.0)
    assert p.shape == (50, 3)
    assert_array_equal(p, np.tile([10.0, 0.0, 0.0], (50, 1)))   # a scalar is the roll axis
    p = constant_profile([1.0, -2.0, 3.0], 0.5, 100.0)
    assert_array_equal(p, np.tile([1.0, -2.0, 3.0], (50, 1)))
    p[0, 0] = 99.0                                               # a writable copy
    assert constant_profile([1.0, -2.0, 3.0], 0.5, 100.0)[0, 0] == 1.0


def test_step_profile_at_mid_times():
    times = [0.0, 0.3, 0.555]
    rates = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, -3.0]]
    p = step_profile(times, rates, 1.0, 100.0)
    assert p.shape == (100, 3)
    for k, t in enumerate((np.arange(100) + 0.5) / 100):
        i = 0 if t < 0.3 else (1 if t < 0.555 else 2)
        assert_array_equal(p[k], rates[i])


def test_piecewise_linear_profile():
    # knots on sample boundaries (fs = 100 Hz): the mid-time value is the mean over each sample,
    # so rate * dt is the exact angle increment
    times = [0.0, 0.25, 0.7]
    rates = np.array([[0.0, 10.0, -5.0], [20.0, 10.0, 5.0], [-10.0, 0.0, 5.0]])
    fs, dur = 100.0, 1.0
    p = piecewise_linear_profile(times, rates, dur, fs)

    def exact(t):                                                # the profile, written out
        t = np.asarray(t, float)[:, None]
        r0, r1, r2 = rates
        return np.where(t < 0.25, r0 + (r1 - r0) * t / 0.25,
                        np.where(t < 0.7, r1 + (r2 - r1) * (t - 0.25) / 0.45, r2))
    tm = (np.arange(100) + 0.5) / fs
    assert_allclose(p, exact(tm), rtol=1e-14, atol=1e-13)
    # increments: the exact integral of a linear function over each sample (trapezoid is exact)
    t0, t1 = np.arange(100) / fs, np.arange(1, 101) / fs
    assert_allclose(p / fs, (exact(t0) + exact(t1)) / 2 / fs, rtol=1e-13, atol=1e-15)
    # whole-run angle: the area under the profile, by hand
    area = np.array([0.25 * 10 + 0.45 * 5 + 0.3 * -10, 0.25 * 10 + 0.45 * 5 + 0,
                     0.25 * 0 + 0.45 * 5 + 0.3 * 5])
    assert_allclose(p.sum(axis=0) / fs, area, rtol=1e-13, atol=1e-13)


def test_successive_axes_profile():
    p = successive_axes_profile(20.0, 0.5, 100.0)
    assert p.shape == (150, 3)
    expected = np.zeros((150, 3))
    expected[:50, 0] = expected[50:100, 1] = expected[100:, 2] = 20.0
    assert_array_equal(p, expected)
    p = successive_axes_profile(-5.0, 0.1, 100.0, axes=(2, 0))
    assert_array_equal(p[:10, 2], -5.0)
    assert_array_equal(p[10:, 0], -5.0)
    assert np.count_nonzero(p) == 20


@pytest.mark.parametrize("call", [
    lambda: constant_profile(10.0, 0.0, 1000.0),
    lambda: constant_profile(10.0, -1.0, 1000.0),
    lambda: constant_profile(10.0, 1.0, 0.0),
    lambda: constant_profile(10.0, 1.0, -100.0),
    lambda: constant_profile(10.0, np.nan, 1000.0),
    lambda: constant_profile(10.0, 1.0005, 1000.0),               # not a whole sample count
    lambda: constant_profile(np.nan, 1.0, 1000.0),
    lambda: constant_profile([1.0, 2.0], 1.0, 1000.0),
    lambda: step_profile([0.0, 0.5, 0.4], np.zeros((3, 3)), 1.0, 100.0),
    lambda: step_profile([0.1, 0.5], np.zeros((2, 3)), 1.0, 100.0),
    lambda: step_profile([0.0, 0.5], np.zeros((3, 3)), 1.0, 100.0),
    lambda: piecewise_linear_profile([0.0, 0.5], np.zeros((2, 2)), 1.0, 100.0),
    lambda: successive_axes_profile(10.0, 1.0, 100.0, axes=(0, 3)),
    lambda: successive_axes_profile(np.inf, 1.0, 100.0),
    lambda: successive_axes_profile(10.0, 0.0, 100.0),
])
def test_profile_bad_input(call):
    with pytest.raises(ValueError):
        call()


# --------------------------------------------------------------------------- simulate

def test_simulate_result_layout():
    prof = np.zeros((2, 3, 400, 3))
    run = simulate("FOG", prof, 10.0, options=SimOptions(fs_hz=1000.0, minor_steps=4),
                   keep_measured=True)
    assert run.t_s.shape == (101,)
    assert_allclose(run.t_s, np.arange(101) * 0.004, rtol=1e-15)
    for a in (run.clean_deg, run.disturbed_deg, run.error_deg):
        assert a.shape == (2, 3, 101, 3)
    assert run.measured_dps.shape == prof.shape
    assert_array_equal(run.roll_error_deg, run.error_deg[..., 0])
    assert_array_equal(run.final_roll_error_deg, run.error_deg[..., -1, 0])
    # small errors, no wrap to do: clean - disturbed, to the rounding of the wrap (ulp of 360)
    assert_allclose(run.error_deg, run.clean_deg - run.disturbed_deg, rtol=0, atol=2 * 360 * U)
    assert run.settings["gyro"] == "FOG" and run.settings["options"].minor_steps == 4
    assert simulate("FOG", prof, 10.0).measured_dps is None


@pytest.mark.parametrize("gyro", ["MEMS", "FOG", "laser"])
def test_sources_off_give_zero_error(gyro):
    prof = constant_profile([10.0, -3.0, 7.0], 1.0)
    run = simulate(gyro, prof, 10.0, sources=ErrorSources.none())
    assert np.all(run.error_deg == 0)
    # a gyro's zero coefficient is a source switched off: S = 0 for the FOG and the laser
    if gyro != "MEMS":
        run = simulate(gyro, prof, 10.0, sources=ErrorSources.only("accel"))
        assert np.all(run.error_deg == 0)
    # scale factor alone at zero rate: nothing to scale
    run = simulate(gyro, constant_profile(0.0, 1.0), 10.0,
                   sources=ErrorSources.only("scale_factor"))
    assert np.all(run.error_deg == 0)


def test_500_degrees_of_roll_has_no_wrap_jumps():
    # 50 deg/s for 10 s: clean and disturbed roll both wrap at +-180 (at slightly different
    # times); their difference must not jump by 360
    prof = constant_profile(50.0, 10.0)
    run = simulate("MEMS", prof, 10.0, sources=ErrorSources(), options=SimOptions(seed=3))
    assert np.ptp(run.clean_deg[:, 0]) > 359.0                    # it did go round
    step = np.abs(np.diff(run.error_deg, axis=0)).max()
    # per 4 ms update the error changes by ~ (B + S a + w dK/K) * 4 ms ~ 6e-3 deg, + noise
    assert step < 0.05
    # and it ends where the noise-free closed form says, to the noise (N sqrt(10 s) = 0.011 deg)
    ex = closed_form.exact_constant_error_deg("MEMS", 50.0, 10.0, run.t_s[-1:],
                                              ErrorSources(noise=False))
    assert_allclose(run.error_deg[-1, 0], ex[-1, 0], atol=5 * 0.0035 * np.sqrt(10) * 1.01)
    assert run.error_deg[-1, 0] < -14.0                           # -(1 + 0.0204) * 1.01 * 10 - 5


# --------------------------------------------------------------------------- noise

def test_noise_roll_std_matches_closed_form():
    # 2000 realisations, 2 s, zero true rate: the roll error is minus the sum of the roll
    # noise increments (coning cross terms are O(sigma^2), ~1e-4 relative), std sigma sqrt(t/fs).
    # (n - 1) s^2 / std^2 ~ chi^2(n - 1): two-sided 1e-6 bounds (about +-8 % for n = 2000).
    n_runs = 2000
    prof = np.zeros((n_runs, 2000, 3))
    run = simulate("MEMS", prof, 0.0, ErrorSources.only("noise"), SimOptions(seed=1))
    lo, hi = stats.chi2.ppf([5e-7, 1 - 5e-7], n_runs - 1) / (n_runs - 1)
    for idx in (125, 250, 500):                                  # t = 0.5, 1, 2 s
        t = run.t_s[idx]
        expected = closed_form.noise_angle_std_deg("MEMS", t, 1000.0)
        assert_allclose(expected, 0.0035 * np.sqrt(t), rtol=1e-14)   # N sqrt(t), "sqrt_fs"
        for ch in range(3):
            s = run.error_deg[:, idx, ch].std(ddof=1)
            assert np.sqrt(lo) < s / expected < np.sqrt(hi)
        # zero mean: |mean| < 5 std / sqrt(n)
        assert abs(run.error_deg[:, idx, 0].mean()) < 5 * expected / np.sqrt(n_runs)


def test_noise_std_other_convention_and_scale_factor():
    # sigma = N sqrt(fs/2), and the scale factor multiplies the noise too: std x (1 + dK/K)
    n_runs = 1000
    conv = Conventions(noise="sqrt_half_fs")
    run = simulate("MEMS", np.zeros((n_runs, 1000, 3)), 0.0,
                   ErrorSources.only("noise", "scale_factor"),
                   SimOptions(conventions=conv, seed=2))
    expected = closed_form.noise_angle_std_deg("MEMS", 1.0, 1000.0, conv, scale_factor=True)
    assert_allclose(expected, 0.0035 * np.sqrt(0.5) * 1.01, rtol=1e-14)
    lo, hi = stats.chi2.ppf([5e-7, 1 - 5e-7], n_runs - 1) / (n_runs - 1)
    assert np.sqrt(lo) < run.error_deg[:, -1, 0].std(ddof=1) / expected < np.sqrt(hi)


def test_simulate_is_reproducible():
    prof = np.broadcast_to(constant_profile(10.0, 0.5), (3, 500, 3))
    a = simulate("MEMS", prof, 10.0, options=SimOptions(seed=5))
    b = simulate("MEMS", prof, 10.0, options=SimOptions(seed=5))
    c = simulate("MEMS", prof, 10.0, options=SimOptions(seed=6))
    assert a.error_deg.tobytes() == b.error_deg.tobytes()
    assert a.disturbed_deg.tobytes() == b.disturbed_deg.tobytes()
    assert not np.array_equal(a.error_deg, c.error_deg)
    # the runs of a batch get different noise
    assert not np.array_equal(a.error_deg[0], a.error_deg[1])


def test_source_breakdown_shares_the_noise():
    out = experiment.source_breakdown("MEMS", 10.0, 10.0, 0.5, options=SimOptions(seed=9),
                                      n_realisations=2)
    assert list(out) == ["bias", "accel", "noise", "scale_factor", "all"]
    assert out["noise"].error_deg.shape == (2, 126, 3)
    assert out["bias"].error_deg.shape == (126, 3)
    # deterministic panels agree with the closed form (see test_closed_form for the tolerance)
    ex = closed_form.exact_constant_error_deg("MEMS", 10.0, 10.0, out["bias"].t_s,
                                              ErrorSources.only("bias"))
    assert_allclose(out["bias"].error_deg, ex, rtol=0, atol=1e-10)
    # "all" = deterministic errors + the same noise as the "noise" panel, scaled by 1 + dK/K;
    # what is left is the cross term of the two rotations, <= 1/2 |det| |noise| (BCH), each a
    # 3-axis vector of about sqrt(3) times its roll part: 1/2 x 3 x 0.57 deg x 0.0027 deg x
    # pi/180 = 4e-5 deg (measured 2.5e-5; the noise panel alone is 70x that)
    ex_all = closed_form.exact_constant_error_deg("MEMS", 10.0, 10.0, out["all"].t_s,
                                                  ErrorSources(noise=False))
    noise_part = out["all"].error_deg[..., 0] - ex_all[:, 0]
    det = np.abs(ex_all[:, 0]).max()
    noi = np.abs(out["noise"].error_deg[..., 0]).max()
    bound = 0.5 * 3 * det * noi * np.pi / 180
    assert_allclose(noise_part, out["noise"].error_deg[..., 0] * 1.01, rtol=0, atol=bound)
    assert noi > 50 * bound


# --------------------------------------------------------------------------- bad input

GOOD = np.zeros((100, 3))


@pytest.mark.parametrize("kwargs, match", [
    (dict(rate_dps=np.full((100, 3), np.nan)), "rate_dps"),
    (dict(rate_dps=np.full((100, 3), -np.inf)), "rate_dps"),
    (dict(rate_dps=np.zeros((100, 2))), "rate_dps"),
    (dict(rate_dps=np.zeros(3)), "rate_dps"),
    (dict(options=SimOptions(minor_steps=3)), "multiple of minor_steps"),    # 100 samples
    (dict(options=dict(minor_steps=4)), "options"),
    (dict(gyro="ring laser"), "unknown gyro"),
    (dict(gyro="mems.json"), "cannot be read"),
    (dict(accel_ms2=np.nan), "accel_ms2"),
])
def test_simulate_bad_input(kwargs, match):
    args = dict(gyro="MEMS", rate_dps=GOOD, accel_ms2=10.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        simulate(**args)


@pytest.mark.parametrize("kwargs, match", [
    (dict(fs_hz=0.0), "fs_hz"), (dict(fs_hz=-1000.0), "fs_hz"), (dict(fs_hz=np.nan), "fs_hz"),
    (dict(minor_steps=0), "minor_steps"), (dict(minor_steps=-4), "minor_steps"),
    (dict(minor_steps=2.5), "minor_steps"), (dict(taylor_order=3), "order"),
    (dict(seed=-1), "seed"), (dict(seed=1.5), "seed"), (dict(coning="yes"), "coning"),
    (dict(conventions={"span": "full"}), "conventions"),
])
def test_sim_options_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SimOptions(**kwargs)


def test_sim_options_from_mapping_and_differences():
    o = SimOptions.from_mapping({"fs_hz": 200.0}, {"span": "range", "disturbed_axes": [0]})
    assert o.fs_hz == 200.0 and o.conventions.span == "range"
    assert o.conventions.disturbed_axes == (0,)
    assert o.differences() == {"fs_hz": 200.0, "span": "range", "disturbed_axes": (0,)}
    assert SimOptions().differences() == {}
    assert o.replace(span="full", seed=3).differences() == {"fs_hz": 200.0, "seed": 3,
                                                             "disturbed_axes": (0,)}
    for opts, conv, match in [({"fs": 1.0}, {}, "options: unknown field 'fs'"),
                              ({}, {"spam": 1}, "conventions: unknown field 'spam'"),
                              ({}, {"span": "x"}, "span"),
                              ({}, {"bias_fraction": "1"}, "bias_fraction")]:
        with pytest.raises(ValueError, match=match):
            SimOptions.from_mapping(opts, conv)


def test_final_only_keeps_the_same_final_values_bit_for_bit():
    prof = np.broadcast_to(constant_profile([10.0, -3.0, 5.0], 0.5), (3, 500, 3))
    for p in (prof, np.stack([constant_profile(r, 0.5) for r in (1.0, 2.0, 3.0)])):
        full = simulate("MEMS", p, 10.0, options=SimOptions(seed=4))
        last = simulate("MEMS", p, 10.0, options=SimOptions(seed=4), final_only=True)
        assert last.error_deg.shape == (3, 1, 3) and last.t_s.shape == (1,)
        assert last.t_s[0] == full.t_s[-1]
        assert last.error_deg.tobytes() == full.error_deg[:, -1:].tobytes()
        assert last.clean_deg[:, -1].tobytes() == full.clean_deg[:, -1].tobytes()
        assert_array_equal(last.final_roll_error_deg, full.final_roll_error_deg)
