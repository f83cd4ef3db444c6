"""Tests of gyro_attitude.allan: the noise model of Eq. 1 read back by Allan deviation.

The statistics behind the tolerances: for white rate noise the overlapping ADEV at tau has
Greenhall's equivalent degrees of freedom edf(tau) (allantools.edf_greenhall; about 1.5 T / tau,
Lesage & Audoin), and ln ADEV has standard deviation 1/sqrt(2 edf). A 200 s record at 100 Hz has
edf(1 s) = 298, so ADEV(1 s) scatters by 4.1 % (1 sigma); a Monte Carlo of 400 such records gave
4.2 %. The read-back N and the slope are linear combinations sum c_i ln ADEV_i; Minkowski's
inequality bounds their std by sum |c_i| / sqrt(2 edf_i) whatever the correlation between the
averaging times (allan.readback_sigma_bound, allan.slope_sigma_bound: 2.3 % and 0.028 here; the
Monte Carlo gave 1.5 % and 0.015).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gyro_attitude import allan
from gyro_attitude.sensors import Conventions, ErrorSources, get_gyro

DURATION_S = 200.0
FS_HZ = 100.0
GYROS = ("MEMS", "FOG", "laser")
SEEDS = {"MEMS": 11, "FOG": 12, "laser": 13}


@pytest.fixture(scope="module")
def checks():
    return {g: allan.check_gyro(g, DURATION_S, FS_HZ, seed=SEEDS[g]) for g in GYROS}


# --------------------------------------------------------------------------- the read-back

@pytest.mark.parametrize("gyro", GYROS)
def test_readback_returns_table1_density(checks, gyro):
    c = checks[gyro]
    assert c.expected_dps_per_rtHz == get_gyro(gyro).noise_density_dps_per_rtHz
    # Tolerance: the 99.73 % (3-sigma) chi-square interval of ADEV(1 s) for this record, from
    # allantools with Greenhall's edf (= 298 at m = 100, N = 20,001 phase points): +13.8 %.
    tol = allan.readback_tolerance(c.curve, 1.0)
    assert c.edf_1s == pytest.approx(298, abs=1)
    assert 0.12 < tol < 0.15
    assert abs(c.rel_error) <= tol
    # The fit over 0.1-10 s is more precise than ADEV(1 s) alone: 3 x its std bound (7 %).
    assert c.rel_sigma_bound < 1 / math.sqrt(2 * c.edf_1s)
    assert abs(c.rel_error) <= 3 * c.rel_sigma_bound
    assert c.within_tolerance


@pytest.mark.parametrize("gyro", GYROS)
def test_slope_is_minus_one_half(checks, gyro):
    c = checks[gyro]
    # 3 x the Minkowski bound on the slope's std over 0.1-10 s (0.028): |slope + 1/2| <= 0.085
    assert c.slope_sigma_bound == pytest.approx(0.0284, abs=0.001)
    assert abs(c.slope + 0.5) <= 3 * c.slope_sigma_bound


def test_adev_follows_white_noise_line_at_every_tau(checks):
    # each point within 4 sigma of N / sqrt(tau) (34 correlated points; 4 sigma keeps the
    # family-wise false alarm rate below 34 x 6e-5 = 0.2 %)
    c = checks["FOG"]
    cv = c.curve
    line = c.expected_dps_per_rtHz / np.sqrt(cv.taus_s)
    z = np.log(cv.adev_dps / line) * np.sqrt(2 * cv.edf)
    assert np.max(np.abs(z)) < 4


def test_readback_is_fs_independent_under_sqrt_fs():
    # "sqrt_fs" makes N the density whatever the sample rate: 1 kHz reads back the same N.
    # 60 s at 1 kHz: edf(1 s) = 88; the fit window 0.1-10 s bounds the std at 4.1 %.
    c = allan.check_gyro("MEMS", 60.0, 1000.0, seed=5)
    assert c.convention_factor == 1.0
    assert abs(c.rel_error) <= c.tolerance
    assert abs(c.rel_error) <= 3 * c.rel_sigma_bound


# --------------------------------------------------------------------------- the conventions

def test_convention_factor_sqrt_half_fs_reads_back_n_over_sqrt2():
    spec = get_gyro("MEMS")
    half = Conventions(noise="sqrt_half_fs")
    assert allan.convention_factor(spec, FS_HZ, half) == pytest.approx(1 / math.sqrt(2),
                                                                       rel=1e-15)
    c = allan.check_gyro(spec, DURATION_S, FS_HZ, conventions=half, seed=21)
    assert c.expected_dps_per_rtHz == pytest.approx(spec.noise_density_dps_per_rtHz
                                                    / math.sqrt(2), rel=1e-15)
    assert abs(c.rel_error) <= c.tolerance
    # distinguishable from the Table 1 value: N/sqrt(2) is 29 % below N, the tolerance is 14 %
    assert abs(c.readback_dps_per_rtHz / spec.noise_density_dps_per_rtHz - 1) > c.tolerance
    # same seed, same normal draws, scaled by 1/sqrt(2): the ADEV ratio is exact to round-off
    ref = allan.check_gyro(spec, DURATION_S, FS_HZ, seed=21)
    assert_allclose(c.curve.adev_dps / ref.curve.adev_dps, 1 / math.sqrt(2), rtol=1e-12)


def test_convention_factors_of_the_other_conventions():
    spec = get_gyro("FOG")
    f = allan.convention_factor
    assert f(spec, FS_HZ, Conventions(noise="sqrt_fs")) == pytest.approx(1.0, rel=1e-15)
    assert f(spec, FS_HZ, Conventions(noise="sqrt_bandwidth")) == pytest.approx(
        math.sqrt(spec.bandwidth_Hz / FS_HZ), rel=1e-15)
    assert f(spec, FS_HZ, Conventions(noise="density_as_sigma")) == pytest.approx(
        1 / math.sqrt(FS_HZ), rel=1e-15)
    # the scale-factor error multiplies the noise too
    assert f(spec, FS_HZ, sources=ErrorSources.only("noise", "scale_factor")) == pytest.approx(
        1 + spec.scale_factor_error_pct / 100, rel=1e-15)
    assert f(spec, FS_HZ, sources=ErrorSources.only("bias")) == 0.0


# --------------------------------------------------------------------------- the bias

@pytest.mark.parametrize("gyro", GYROS)
def test_constant_bias_is_invisible(gyro):
    b = allan.bias_invisibility(gyro, DURATION_S, FS_HZ, seed=3)
    assert b.bias_dps > 0
    # Mean removed (allantools also removes it): identical to the noise alone up to round-off.
    assert b.max_rel_diff_mean_removed < 1e-12
    # Bias kept in the integrated angle: the ramp B t cancels in the second difference. The
    # round-off is eps * |B| T / (tau_min * ADEV(tau_min)); for MEMS 2.2e-16 * 1 * 200 / (0.01 *
    # 0.035) = 1.3e-10, so 1e-8 leaves a margin.
    assert b.max_rel_diff_angle_kept < 1e-8
    # A bias-only record: ADEV is round-off, at least 1e8 times below the bias itself.
    assert b.bias_only_adev_max_dps < 1e-8 * b.bias_dps


def test_bias_floor_reference():
    # MEMS: 0.1 % of the span 2 x 500 deg/s = 1 deg/s; 0.664 of it (IEEE 952 Annex C)
    assert allan.BIAS_INSTABILITY_FACTOR == pytest.approx(0.6643, abs=1e-4)
    assert allan.bias_floor_reference_dps("MEMS") == pytest.approx(
        allan.BIAS_INSTABILITY_FACTOR * 1.0, rel=1e-12)
    assert allan.bias_floor_reference_dps("MEMS", Conventions(span="range")) == pytest.approx(
        allan.BIAS_INSTABILITY_FACTOR * 0.5, rel=1e-12)
    assert allan.floor_crossing_tau_s(0.01, 0.001) == pytest.approx(100.0, rel=1e-12)


# --------------------------------------------------------------------------- the pieces

def test_log_taus_contains_one_second_and_whole_samples():
    t = allan.log_taus(DURATION_S, FS_HZ)
    m = t * FS_HZ
    assert_allclose(m, np.round(m), atol=1e-9)
    assert np.any(np.isclose(t, 1.0, rtol=1e-12))
    assert t[0] == pytest.approx(1 / FS_HZ) and t[-1] <= DURATION_S / 4
    assert np.all(np.diff(t) > 0)


def test_overlapping_adev_of_columns_matches_single_axis():
    rate = allan.stationary_output("FOG", 20.0, FS_HZ, seed=1, axis=None)
    assert rate.shape == (2000, 3)
    both = allan.overlapping_adev(rate, FS_HZ)
    one = allan.overlapping_adev(rate[:, 1], FS_HZ)
    assert both.adev_dps.shape == (both.taus_s.size, 3)
    assert_allclose(both.adev_dps[:, 1], one.adev_dps, rtol=1e-14)
    assert np.all(both.ci_low_dps < both.adev_dps) and np.all(both.adev_dps < both.ci_high_dps)


def test_rows_and_markdown(checks):
    rows = allan.check_rows(checks.values())
    q = {r["quantity"]: r["value"] for r in rows}
    for g in ("mems", "fog", "laser"):
        for what in ("noise_density_readback", "noise_density_table1", "readback_rel_error",
                     "readback_tolerance"):
            assert f"allan.{g}.{what}" in q
    assert q["allan.mems.noise_density_table1"] == 0.0035
    text = allan.check_markdown(list(checks.values()))
    assert f"{checks['laser'].readback_dps_per_rtHz:.4g}" in text
    assert "outside" not in text


# --------------------------------------------------------------------------- bad inputs

@pytest.mark.parametrize("call, name", [
    (lambda: allan.stationary_output("MEMS", -1.0, FS_HZ), "duration_s"),
    (lambda: allan.stationary_output("MEMS", 10.0, 0.0), "fs_hz"),
    (lambda: allan.stationary_output("MEMS", 10.0, FS_HZ, axis=3), "axis"),
    (lambda: allan.stationary_output("MEMS", 10.0, FS_HZ, seed=None), "seed"),
    (lambda: allan.stationary_output("gyro-x", 10.0, FS_HZ), "gyro"),
    (lambda: allan.overlapping_adev(np.ones((4, 3, 2)), FS_HZ), "rate_dps"),
    (lambda: allan.overlapping_adev([0.0, np.nan, 1.0, 2.0], FS_HZ), "rate_dps"),
    (lambda: allan.overlapping_adev(np.zeros(100), -FS_HZ), "fs_hz"),
    (lambda: allan.overlapping_adev(np.zeros(100), FS_HZ, [0.015]), "taus_s"),
    (lambda: allan.overlapping_adev(np.zeros(100), FS_HZ, [0.6]), "taus_s"),
    (lambda: allan.overlapping_adev(np.zeros(100), FS_HZ, [0.02, 0.01]), "taus_s"),
    (lambda: allan.overlapping_adev(np.zeros(100), FS_HZ, ci=1.5), "ci"),
    (lambda: allan.noise_density_from_adev([1.0, 2.0], [1.0]), "adev_dps"),
    (lambda: allan.noise_density_from_adev([1.0, 2.0], [1.0, -1.0]), "adev_dps"),
    (lambda: allan.noise_density_from_adev([1.0, 2.0], [1.0, 0.7], (5.0, 1.0)), "tau_range_s"),
    (lambda: allan.noise_density_from_adev([1.0, 2.0], [1.0, 0.7], (10.0, 20.0)),
     "tau_range_s"),
    (lambda: allan.noise_density_from_adev([-1.0, 2.0], [1.0, 0.7]), "taus_s"),
    (lambda: allan.adev_slope([1.0, 20.0], [1.0, 0.2]), "tau_range_s"),
    (lambda: allan.readback_sigma_bound([1.0, 2.0], [0.0, 3.0]), "edf"),
    (lambda: allan.readback_tolerance("curve"), "curve"),
    (lambda: allan.log_taus(10.0, FS_HZ, per_decade=0), "per_decade"),
    (lambda: allan.floor_crossing_tau_s(0.01, 0.0), "floor_dps"),
    (lambda: allan.check_gyro("MEMS", 10.0, FS_HZ, sources=ErrorSources.only("bias")),
     "sources"),
])
def test_bad_input_raises_value_error_naming_the_parameter(call, name):
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        call()
