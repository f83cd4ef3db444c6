"""Tests of fit_window, output_grid, model_reading and report.kalibr: each rule by value.

References: curves written here with the deficit, ripple or rise put in by hand, the threshold
computed from scipy's polygamma, normal quantiles from scipy.stats, grids typed here.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.special import polygamma
from scipy.stats import norm

from gyro_attitude.adev.fit_window import PLATEAU_Z, find_fit_window
from gyro_attitude.adev.model_reading import TermValue, read_model, z_of
from gyro_attitude.adev.output_grid import find_grid
from gyro_attitude.report.kalibr import KalibrTerms, imu_yaml

T = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0])
SLOPES = np.array([-0.3, -0.4, -0.48] + [-0.5] * 7)     # tau* = 0.1 s (first of the ties)
EDF = np.full(T.size, 1e4)


def _threshold():
    sd = 0.5 * math.sqrt(polygamma(1, 5e3))
    return PLATEAU_Z * math.sqrt(2.0) * sd


def test_window_cuts_a_deficit_just_beyond_the_threshold():
    thr = _threshold()
    # 0.05 s just beyond the threshold under the plateau: cut there (the window from 0.1 s);
    # just within it: kept, and the filter's deficit below cuts at 0.02 s
    for factor, start in ((1.02, 0.1), (0.98, 0.05)):
        y = np.ones(T.size)
        y[2] = math.exp(-factor * thr)
        y[:2] = 0.7
        w = find_fit_window(T, 0.04 * y / np.sqrt(T), EDF, SLOPES)
        assert w.window_s == (start, 10.0)
        assert "sits under it" in w.reason and "30 % under at 0.01 s" in w.reason


def test_window_keeps_a_quantization_rise_and_cuts_a_ripple():
    # a rise toward short tau that keeps rising is a quantization's: all kept
    rise = np.sqrt(1.0 + 3e-4 / T ** 2)
    w = find_fit_window(T, 0.04 * rise / np.sqrt(T), EDF, SLOPES)
    assert w.window_s == (0.01, 10.0)
    assert "down to the first tau" in w.reason
    # the same rise at 0.05 s that falls back at 0.02 s is a ripple
    ripple = np.ones(T.size)
    ripple[2], ripple[1], ripple[0] = 1.2, 1.0, 1.1
    w = find_fit_window(T, 0.04 * ripple / np.sqrt(T), EDF, SLOPES)
    assert w.window_s == (0.1, 10.0)
    assert "a ripple" in w.reason and "+18 % at 0.05 s" in w.reason
    # below the ripple nothing lies under the plateau: were the ripple part of the curve, the
    # window would start at the first tau; with the first tau under it, at the second
    assert w.ripple_start_s == 0.01
    ripple[0] = 0.8
    w = find_fit_window(T, 0.04 * ripple / np.sqrt(T), EDF, SLOPES)
    assert w.window_s == (0.1, 10.0) and w.ripple_start_s == 0.02
    # no ripple, no such start
    assert math.isnan(find_fit_window(T, 0.04 * rise / np.sqrt(T), EDF, SLOPES).ripple_start_s)


def test_window_without_plateau_is_the_whole_curve():
    w = find_fit_window(T, 0.04 * np.ones(T.size), EDF, np.zeros(T.size))
    assert w.window_s == (0.01, 10.0) and w.source == "no plateau"
    with pytest.raises(ValueError, match="taus_s, adev_dps, edf, local_slopes"):
        find_fit_window(T, T, EDF, SLOPES[:3])


def test_plateau_read_in_the_longest_white_run():
    # a short run near -1/2 at the start (a ripple's chance slope) is not the plateau
    slopes = np.array([-0.5, -0.9, -0.9, -0.45, -0.5, -0.49, -0.5, -0.51, -0.5, -0.5])
    w = find_fit_window(T, 0.04 / np.sqrt(T), EDF, slopes)
    assert w.plateau_tau_s == 0.2


def test_grid_read_from_the_samples():
    from gyro_attitude.units import DEG
    k = np.random.default_rng(1).integers(-20, 21, 5000)
    g = find_grid(0.05 * k * DEG)
    assert_allclose(g.step, 0.05 * DEG, rtol=1e-12)
    assert_allclose(g.quantization(100.0), 0.05 * DEG / (100.0 * math.sqrt(12.0)), rtol=1e-12)
    # one value off the grid by 1e-4 of a step: no grid
    x = 0.05 * k.astype(float)
    x[7] += 0.05e-4
    assert find_grid(x) is None
    # as many levels as a quarter of the samples is still a grid, one more is not
    assert find_grid(np.repeat(np.arange(25.0), 4)) is not None
    assert find_grid(np.concatenate([np.repeat(np.arange(25.0), 4)[:-1], [25.0]])) is None
    # a value off the grid of the others (its smallest difference 0.7 is no common step)
    assert find_grid(np.repeat(np.r_[np.arange(10.0), 9.7], 10)) is None
    # levels filling half the steps of their span are a grid; fewer are not
    assert find_grid(np.repeat(np.r_[np.arange(10.0), 19.0], 10)) is not None
    assert find_grid(np.repeat(np.r_[np.arange(10.0), 22.0], 10)) is None


def test_z_and_interval_hand_worked():
    # a planted mutation: ndtri(0.5 + ci / 2.2) in place of / 2
    assert_allclose(z_of(0.95), norm.ppf(0.975), rtol=1e-12)
    assert_allclose(z_of(0.6826894921370859), 1.0, rtol=1e-9)
    v = TermValue.of(2.0, 0.1, 0.95)
    assert_allclose([v.low, v.high], [2.0 * math.exp(-0.1 * 1.959964), 2.0 * math.exp(0.1 * 1.959964)],
                    rtol=1e-6)
    with pytest.raises(ValueError, match="ci: must be in"):
        z_of(1.0)


class _Curve:
    def __init__(self, taus, adev, edf, ci=0.6826894921370859):
        self.taus_s, self.adev_dps, self.edf, self.ci = taus, adev, edf, ci
        self.ci_low_dps, self.ci_high_dps = adev * 0.95, adev * 1.05


def test_reading_flags_an_edge_minimum_and_gives_b_every_axis():
    t = np.logspace(-1, 3, 41)
    edf = np.maximum(1e5 / t, 30.0)
    off = np.exp(0.5 * (__import__("scipy.special").special.digamma(edf / 2) - np.log(edf / 2)))
    # white noise only: the minimum is at the last tau, a bound; B from the model's floor
    n = 0.04
    c = _Curve(t, n / np.sqrt(t) * off, edf)
    r = read_model(c, np.full(t.size, -0.5), 1e4)
    bi = r.bias_instability
    assert bi.at_edge and "a bound, below" in bi.reason
    assert bi.source == "model floor"
    assert_allclose(bi.model_floor_dps.value, n / math.sqrt(1000.0), rtol=1e-3)
    assert_allclose(bi.b_dps.value, n / math.sqrt(1000.0) / math.sqrt(2 * math.log(2) / math.pi),
                    rtol=1e-3)
    # the turn-on bias's standard error: white noise's N / sqrt(T) exactly
    assert_allclose(r.mean_se_dps, n / math.sqrt(1e4), rtol=1e-3)
    assert_allclose(r.drift_se_dps, math.sqrt(2.0) * n / math.sqrt(5e3), rtol=1e-3)
    # with a flat floor: interior minimum, B from the model's B term
    b = 0.01
    c = _Curve(t, np.sqrt(n ** 2 / t + 2 * math.log(2) / math.pi * b ** 2
                          + (4e-4) ** 2 * t / 3) * off, edf)
    r = read_model(c, np.full(t.size, -0.5), 1e4)
    assert not r.bias_instability.at_edge and r.bias_instability.source == "B term"
    assert_allclose(r.bias_instability.b_dps.value, b, rtol=1e-3)
    assert r.bias_instability.within


def test_kalibr_yaml_values_and_convention():
    g = KalibrTerms(2.5e-4, 1.5e-5, "N of the fit", "K of the fit")
    a = KalibrTerms(1.0e-3, 2.0e-4, "VRW", "AcRW")
    text = imu_yaml(g, a, 100.0, "/imu", "from a test")
    import yaml
    d = yaml.safe_load(text)
    assert d == {"accelerometer_noise_density": 1.0e-3, "accelerometer_random_walk": 2.0e-4,
                 "gyroscope_noise_density": 2.5e-4, "gyroscope_random_walk": 1.5e-5,
                 "rostopic": "/imu", "update_rate": 100.0}
    assert "continuous time" in text and "sqrt(update_rate)" in text
    assert "accelerometer" not in "".join(
        ln for ln in imu_yaml(g, None, 100.0).splitlines() if not ln.startswith("#"))
    with pytest.raises(ValueError, match="update_rate_hz"):
        imu_yaml(g, a, 0.0)


def test_split_half_z_hand_worked():
    # two halves of white noise: z = ln(v1 / v2) / sqrt(r1^2 + r2^2) of the halves' own readings
    from gyro_attitude.adev.characterise import characterise
    from gyro_attitude.adev.split_half import coverage, split_half
    rate = np.random.default_rng(7).normal(0.0, 0.01, (60_000, 2))
    res = split_half(rate, 100.0)
    one = characterise(rate[:30_000], 100.0, progress=False)
    two = characterise(rate[30_000:], 100.0, progress=False)
    for k, r in enumerate(res):
        n1 = one.axes[k].model.terms["angle_random_walk"][0]
        n2 = two.axes[k].model.terms["angle_random_walk"][0]
        assert_allclose(r.z["N_model"], math.log(n1.value / n2.value) / math.hypot(n1.rel, n2.rel),
                        rtol=1e-12)
    share, median, count = coverage(res, "N_model")
    assert count == 2 and share == np.mean([abs(r.z["N_model"]) <= 1 for r in res])
    with pytest.raises(ValueError, match="quantity: one of"):
        coverage(res, "K")


def test_kalibr_terms_from_a_characterisation():
    # two axes of white noise: Kalibr takes the larger N (rad/s/sqrt(Hz)); the same columns read
    # as accelerometer numbers in g give that N x DEG x g0 in m/s^2/sqrt(Hz)
    from gyro_attitude.adev.characterise import characterise
    from gyro_attitude.report.kalibr import accel_terms, gyro_terms
    from gyro_attitude.units import DEG, G0
    rate = np.random.default_rng(3).normal(0.0, 1.0, (40_000, 2)) * [0.001, 0.002]
    c = characterise(rate, 100.0, progress=False)
    ns = [a.model.terms["angle_random_walk"][0].value for a in c.axes]
    g = gyro_terms(c)
    assert_allclose(g.noise_density, max(ns) * DEG, rtol=1e-12)
    assert "axis y" in g.noise_from
    a = accel_terms(c, G0)
    assert_allclose(a.noise_density, max(ns) * DEG * G0, rtol=1e-12)
    assert g.random_walk > 0 and "upper bound" in g.walk_from


# --------------------------------------------------------------------------- the bandwidth


def _spectral_deficit(tau_s, b_hz):
    """1 - (filtered AVAR) / (N^2 / tau) by quadrature of IEEE 952's spectral integral,
    sigma^2 = 4 int S |H|^2 sin^4(pi f tau) / (pi f tau)^2 df, u = pi f tau, period by period
    to u = 4000 pi (the tail beyond is under 1e-9 of the whole)."""
    from scipy.integrate import quad
    c = math.pi * tau_s * b_hz

    def g(u):
        return math.sin(u) ** 4 / u ** 2 / (1.0 + (u / c) ** 2)
    edges = np.arange(4001) * math.pi
    total = sum(quad(g, a, z, epsabs=1e-14)[0] for a, z in zip(edges[:-1], edges[1:]))
    return 1.0 - 4.0 / math.pi * total


def test_filter_deficit_is_the_spectral_integral():
    from gyro_attitude.adev.fit_window import filter_avar_deficit
    b = 10.0
    taus = np.array([1e-3, 1e-2, 0.05, 0.1, 0.3])
    got = filter_avar_deficit(taus, b)
    want = np.array([_spectral_deficit(t, b) for t in taus])
    assert_allclose(got, want, rtol=1e-6, atol=1e-9)
    # the limits: all of it removed as tau -> 0, 3 / (4 pi B tau) for B tau >> 1
    assert_allclose(filter_avar_deficit(1e-9, b), [1.0], rtol=1e-6)
    assert_allclose(filter_avar_deficit(100.0, b), [3.0 / (4 * math.pi * b * 100.0)],
                    rtol=1e-12)


def test_filter_deficit_against_a_filtered_white_noise_record():
    # white rate noise through a one-pole filter (B = 5 Hz, sampled at 1 kHz, the exact
    # discretisation of the continuous pole), its ADEV by allantools: sigma^2 tau / N^2 = 1 - r
    import allantools
    from scipy.signal import lfilter
    from gyro_attitude.adev.fit_window import filter_avar_deficit
    fs, b, n_dens = 1000.0, 5.0, 0.01
    rng = np.random.default_rng(7)
    x = n_dens * math.sqrt(fs) * rng.standard_normal(2_000_000)
    a = math.exp(-2.0 * math.pi * b / fs)
    y = lfilter([1.0 - a], [1.0, -a], x)
    taus = np.array([0.03, 0.1, 0.3, 1.0])
    t_out, adev, _, _ = allantools.oadev(y, rate=fs, data_type="freq", taus=taus)
    ratio = adev ** 2 * t_out / n_dens ** 2
    # 2e6 samples: the AVAR at 1 s is known to about 2 % (edf ~ 3,000); the discrete pole
    # differs from the continuous one by O(B / fs) = 0.5 %
    assert_allclose(ratio, 1.0 - filter_avar_deficit(t_out, b), rtol=0.03)
    # and the deficit is resolved: at 0.03 s it is 58 %, far outside those 3 %
    assert filter_avar_deficit(0.03, b)[0] > 0.5


def test_bandwidth_window_starts_where_the_adev_is_one_percent_low():
    from gyro_attitude.adev.fit_window import BANDWIDTH_ADEV_DEFICIT, bandwidth_window
    # hand-worked: 1 % in ADEV is r = 1 - 0.99^2 = 0.0199 in AVAR; for B tau >> 1,
    # r = 3 / (2 x) (the exponentials below 1e-32), x = 3 / 0.0199 / 2 = 75.3769,
    # tau_min = x / (2 pi B) = 1.19966 s at B = 10 Hz
    assert BANDWIDTH_ADEV_DEFICIT == 0.01
    tau_min = 3.0 / (2.0 * 0.0199) / (2.0 * math.pi * 10.0)
    assert_allclose(tau_min, 1.19966, rtol=1e-5)
    taus = np.array([0.1, 1.0, 1.1995, 1.1998, 2.0, 10.0])
    w = bandwidth_window(taus, 10.0)
    assert w.window_s == (1.1998, 10.0) and w.source == "bandwidth"
    assert "1.2 s" in w.reason and "10 Hz" in w.reason
    # 5 % allowed: r = 0.0975, x = 15.38, tau_min = 0.2448 s
    w5 = bandwidth_window(np.array([0.24, 0.245, 1.0]), 10.0, deficit=0.05)
    assert w5.window_s == (0.245, 1.0)


def test_bandwidth_window_refuses_what_it_cannot_use():
    from gyro_attitude.adev.fit_window import bandwidth_window
    taus = np.logspace(-2, 2, 21)
    for bad in (0.0, -5.0, float("nan"), float("inf"), "fast", None):
        with pytest.raises(ValueError, match=r"^bandwidth_hz: must be a finite number > 0"):
            bandwidth_window(taus, bad)
    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(ValueError, match=r"^deficit: must be in \(0, 1\)"):
            bandwidth_window(taus, 10.0, deficit=bad)
    # 0.1 Hz: tau_min 120 s, beyond the last tau (100 s)
    with pytest.raises(ValueError, match=r"^bandwidth_hz: .* fewer than 2"):
        bandwidth_window(taus, 0.1)


def test_window_stepped_up_past_a_ringing_first_tau():
    # white noise of 0.04 (deg/s)/sqrt(Hz), exact, whose first tau a filter's ringing holds 2 %
    # low: over the window found from there no model describes the curve (the dip is ~28 sd of
    # a point of 1e6 edf); one tau up, N alone does, and the window is stepped up to it and
    # says so. With the sinusoid "never" the window stays where it was found
    from dataclasses import replace
    from gyro_attitude.adev.curve import AdevCurve
    from gyro_attitude.adev.fit_window import FitWindow
    from gyro_attitude.adev.model_reading import STEP_UP
    t = np.logspace(-1, 2, 31)
    edf = np.full(t.size, 1e6)
    off = np.exp(0.25 * (polygamma(0, edf / 2) - np.log(edf / 2)))
    adev = 0.04 / np.sqrt(t) * off
    adev[0] *= 0.98
    curve = AdevCurve(taus_s=t, adev_dps=adev, edf=edf, ci_low_dps=adev * 0.99,
                      ci_high_dps=adev * 1.01, ci=0.6827, alpha=np.zeros(t.size, int),
                      n_samples=10 ** 8, fs_hz=100.0)
    found = FitWindow((float(t[0]), float(t[-1])), 1.0, 0.04, 0.0, "data", "found")
    m = read_model(curve, None, 1e4, window=found)
    assert m.window.window_s == (float(t[1]), float(t[-1]))
    assert m.accepted.label == "N" and m.accepted.describes
    assert f"the first of the {STEP_UP} taus from 0.1 s" in m.window.reason
    assert_allclose(m.terms["angle_random_walk"][0].value, 0.04, rtol=1e-6)
    kept = read_model(curve, None, 1e4, window=found, sinusoid="never")
    assert kept.window.window_s == (float(t[0]), float(t[-1]))
    assert not kept.accepted.describes
    # a window given is never moved
    given = read_model(curve, None, 1e4, window=replace(found, source="given"))
    assert given.window.window_s == (float(t[0]), float(t[-1]))
