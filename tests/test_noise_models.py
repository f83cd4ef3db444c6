"""Tests of noise_models: the Gauss-Markov Allan variance, the fit of a model, model selection.

References: the Allan variance of a sampled first-order Gauss-Markov (AR(1)) process computed in
numpy here from its autocovariance (the variance of an m-sample mean minus the covariance of two
adjacent ones), the closed-form limits (white noise far above T, a random walk far below), and
the one-term weighted mean of adev.fit.fit_terms written out by hand; for the sinusoid, the
overlapping Allan deviation of a sampled sine computed by allantools.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.special import digamma, polygamma

from gyro_attitude.adev.noise_models import (CANDIDATE_MODELS, GM, MAX_CHI2_PER_DOF, SIN,
                                             SINUSOID_MODELS, fit_model, gauss_markov_avar,
                                             select_model, sinusoid_avar)
from gyro_attitude.units import DEG


def _ar1_avar(sigma, big_t, dt, m):
    """AVAR of m-sample means of an AR(1) with R(k) = sigma^2 phi^|k|, phi = exp(-dt / T)."""
    phi = math.exp(-dt / big_t)
    k = np.arange(-(m - 1), m)
    w = (m - np.abs(k)) / m ** 2
    var_mean = np.sum(w * sigma ** 2 * phi ** np.abs(k))
    cov_adjacent = np.sum(w * sigma ** 2 * phi ** np.abs(k + m))
    return var_mean - cov_adjacent


def test_gauss_markov_avar_equals_sampled_ar1():
    sigma, big_t, dt = 0.02, 50.0, 0.01
    ms = [300, 5000, 50000]
    ref = np.array([_ar1_avar(sigma, big_t, dt, m) for m in ms])
    got = gauss_markov_avar(np.array(ms) * dt, sigma, big_t)
    # the m-sample sums of the sampled process differ from the continuous integrals by
    # O(1 / m^2) where the term is a random walk (m = 300: 5e-6; m = 10 would be 5e-3)
    assert_allclose(got, ref, rtol=1e-4)


def test_gauss_markov_avar_limits_and_series_branch():
    sigma, big_t = 0.5, 2.0
    # far above T: white noise of density^2 2 sigma^2 T; far below: K^2 = 2 sigma^2 / T
    assert_allclose(gauss_markov_avar([1e6], sigma, big_t), [2 * sigma ** 2 * big_t / 1e6],
                    rtol=1e-5)
    assert_allclose(gauss_markov_avar([1e-6], sigma, big_t),
                    [2 * sigma ** 2 / big_t * 1e-6 / 3.0], rtol=1e-6)
    # the series (x < 0.01) and the closed form meet: continuous across the switch
    x = np.array([0.01 * (1 - 1e-9), 0.01 * (1 + 1e-9)])
    a = gauss_markov_avar(x * big_t, sigma, big_t)
    assert_allclose(a[0], a[1], rtol=1e-7)
    # the peak of sigma_GM(tau) / sigma, as the literature rounds it: 0.618 at tau = 1.89 T
    t = np.linspace(1.0, 3.0, 20001) * big_t
    adev = np.sqrt(gauss_markov_avar(t, sigma, big_t)) / sigma
    assert_allclose(adev.max(), 0.618, atol=1e-3)
    assert_allclose(t[np.argmax(adev)] / big_t, 1.89, atol=5e-3)


def _exact(t, n=0.0, b=0.0, k=0.0, gms=()):
    v = n ** 2 / t + 2 * math.log(2) / math.pi * b ** 2 + k ** 2 * t / 3.0
    for s, big_t in gms:
        v = v + gauss_markov_avar(t, s, big_t)
    return np.sqrt(v)


def test_fit_recovers_exact_curves():
    t = np.logspace(-1, 3.3, 44)
    edf = np.full(t.size, 1e7)
    f = fit_model(t, _exact(t, 0.04, 0.01, 5e-4), edf,
                  ("angle_random_walk", "bias_instability", "rate_random_walk"), (0.1, 2000.0))
    assert_allclose([p[0] for p in f.params], [0.04, 0.01, 5e-4], rtol=1e-5)
    f = fit_model(t, _exact(t, 0.04, gms=((0.012, 120.0),)), edf,
                  ("angle_random_walk", GM), (0.1, 2000.0))
    assert_allclose(f.params[0] + f.params[1], (0.04, 0.012, 120.0), rtol=1e-5)
    assert f.chi2 < 1e-6 and f.widening == 1.0


def test_one_term_bound_is_the_weighted_mean_hand_worked():
    # one term: ln c^2 = sum w (y - ln s) / sum w, its std bound sum (w_i / sum w) sd_i; rel/2
    t = np.array([1.0, 2.0, 4.0, 8.0])
    edf = np.array([400.0, 200.0, 100.0, 50.0])
    n = 0.03
    f = fit_model(t, n / np.sqrt(t) * np.exp(0.5 * (digamma(edf / 2) - np.log(edf / 2))),
                  edf, ("angle_random_walk",), (1.0, 8.0))
    sd = np.sqrt(polygamma(1, edf / 2))
    w = 1 / sd ** 2
    assert_allclose(f.params[0][0], n, rtol=1e-9)
    assert_allclose(f.rel_sigma[0][0], 0.5 * np.sum(w / w.sum() * sd), rtol=1e-9)


def test_widening_is_sqrt_chi2_per_dof_above_one():
    t = np.logspace(-1, 2, 31)
    edf = np.full(t.size, 1e4)
    sd = float(np.sqrt(polygamma(1, 5e3)))
    offset = float(digamma(5e3) - np.log(5e3))
    exact = 0.04 / np.sqrt(t) * math.exp(0.5 * offset)
    clean = fit_model(t, exact, edf, ("angle_random_walk",), (0.1, 100.0))
    # every point 3 sd off, alternately: chi2 = 9 n up to the mean shift the fit removes
    e = 3.0 * sd * np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)
    noisy = fit_model(t, exact * np.exp(0.5 * e), edf, ("angle_random_walk",), (0.1, 100.0))
    assert noisy.chi2_per_dof > 8.0
    assert_allclose(noisy.widening, math.sqrt(noisy.chi2_per_dof), rtol=1e-12)
    assert_allclose(noisy.rel_sigma[0][0], clean.rel_sigma[0][0] * noisy.widening, rtol=1e-6)
    assert clean.widening == 1.0 and not noisy.describes
    assert noisy.chi2_per_dof > MAX_CHI2_PER_DOF


def test_selection_takes_the_simplest_that_describes():
    t = np.logspace(-1, 3.3, 44)
    edf = np.maximum(2e5 / t, 20.0)
    # the estimate's mean offset E[ln AVAR_hat / AVAR] put in, as the fit takes it out
    off = np.exp(0.5 * (digamma(edf / 2) - np.log(edf / 2)))
    sel = select_model(t, _exact(t, 0.04, 0.01) * off, edf, (0.1, 2000.0))
    # N + B describes the exact curve; every larger model pays 2 per parameter for nothing
    assert sel.accepted.model == ("angle_random_walk", "bias_instability")
    sel = select_model(t, _exact(t, 0.04, gms=((0.02, 60.0),)) * off, edf, (0.1, 2000.0))
    assert sel.accepted.model == ("angle_random_walk", GM)
    assert_allclose(sel.accepted.params[1], (0.02, 60.0), rtol=1e-4)
    assert len(sel.fits) == len(CANDIDATE_MODELS)


def test_selection_says_when_nothing_describes():
    t = np.logspace(-1, 2, 31)
    edf = np.full(t.size, 1e6)
    # a sinusoid's ripple: nothing of the models has it
    bumpy = 0.04 / np.sqrt(t) * (1 + 0.3 * np.sin(6 * np.log(t)))
    sel = select_model(t, bumpy, edf, (0.1, 100.0))
    assert not sel.accepted.describes
    assert sel.reason.startswith("no model tried describes the curve")


def test_fit_refuses_bad_models():
    t = np.logspace(0, 1, 5)
    with pytest.raises(ValueError, match="model: unknown component 'flicker'"):
        fit_model(t, 1 / np.sqrt(t), np.full(5, 100.0), ("flicker",), (1.0, 10.0))
    with pytest.raises(ValueError, match="window_s: 2 averaging times"):
        fit_model(t, 1 / np.sqrt(t), np.full(5, 100.0), ("angle_random_walk", GM), (1.0, 1.8))


def test_a_term_carrying_nothing_is_not_determined():
    # white noise alone fitted with N + Q: Q goes to nothing (its bound would be 0, saying
    # nothing), so the model is not determined and N alone is accepted
    t = np.logspace(-1, 2, 31)
    edf = np.full(t.size, 1e6)
    off = np.exp(0.5 * (digamma(edf / 2) - np.log(edf / 2)))
    f = fit_model(t, 0.04 / np.sqrt(t) * off, edf, ("quantization", "angle_random_walk"),
                  (0.1, 100.0))
    assert not f.determined
    sel = select_model(t, 0.04 / np.sqrt(t) * off, edf, (0.1, 100.0))
    assert sel.accepted.model == ("angle_random_walk",)


def test_the_std_bounds_jacobian_is_central_and_accurate():
    # d/dtheta_k of ln(sum_j exp(theta_j) s_j) is exp(theta_k) s_k / M (worked by hand), a
    # share in [0, 1]: the central differences reach it to 1e-9 absolute (a 2-point
    # difference of the same step, to about 1e-6), and a step is kept within the bounds
    from gyro_attitude.adev.noise_models import _jacobian
    t = np.geomspace(0.1, 1000.0, 31)
    shapes = np.vstack([1.0 / t, np.full(t.size, 0.5), t / 3.0])
    theta = np.array([math.log(4e-6), math.log(1e-9), math.log(3e-12)])

    def ln_m(th):
        return np.log(np.exp(th) @ shapes)
    exact = (np.exp(theta)[:, None] * shapes / np.exp(ln_m(theta))).T
    lo, hi = theta - 60.0, theta + 60.0
    assert_allclose(_jacobian(ln_m, theta, lo, hi), exact, rtol=1e-7, atol=1e-9)
    at_edge = _jacobian(ln_m, theta, lo, theta)      # theta at its upper bound: one-sided
    assert_allclose(at_edge, exact, rtol=0, atol=1e-3)
    assert not np.allclose(at_edge, exact, rtol=0, atol=1e-9)


def test_sinusoid_avar_equals_allantools_on_a_sampled_sine():
    # IEEE 952 C.8 against allantools' overlapping ADEV of a sampled sine (amplitude 0.3 at
    # 0.7 Hz, 1000 Hz, 400 s): the sampled m-point means differ from the continuous ones by
    # O((pi f0 / fs)^2) = 5e-6, the finite record's phase average by O(1 / (f0 T)) where the
    # curve is not near a zero
    allantools = pytest.importorskip("allantools")
    fs, f0, amp = 1000.0, 0.7, 0.3
    y = amp * np.sin(2 * math.pi * f0 * np.arange(int(400 * fs)) / fs + 0.4)
    taus = np.array([0.05, 0.2, 0.53, 1.0, 2.5])
    t, ad, _, _ = allantools.oadev(y, rate=fs, data_type="freq", taus=taus)
    assert_allclose(sinusoid_avar(t, amp, f0), ad ** 2, rtol=2e-2)
    # zero at 1 / f0, 0.725 amp at its peak
    assert sinusoid_avar([1.0 / f0], amp, f0)[0] < 1e-30
    assert_allclose(math.sqrt(sinusoid_avar([0.3710096 / f0], amp, f0)[0]), 0.72461 * amp,
                    rtol=1e-5)


def test_fit_recovers_an_exact_sinusoid_beside_the_noise():
    # N + SIN + B + K, an accelerometer-like line at 0.56 Hz: each found back from its exact
    # curve (the start is the reweighted linear fit; a single unweighted one lands far off)
    t = np.logspace(-1, 3, 41)
    n, amp, f0, b, k = 0.02, 0.05, 0.56, 0.004, 5e-4
    avar = (n ** 2 / t + sinusoid_avar(t, amp, f0) + (2 * math.log(2) / math.pi) * b ** 2
            + k ** 2 * t / 3)
    model = ("angle_random_walk", SIN, "bias_instability", "rate_random_walk")
    # the edf of a 2.8 h record at 100 Hz (3 sd of ln AVAR ~ 1e6 sample means at 0.1 s, a few
    # at 1000 s) and a flat one
    for edf in (np.maximum(1e6 * 0.01 / t * (1 - t / 1e4), 3.0), np.full(t.size, 1e6)):
        # the curve as its expected log: E[ln AVAR_hat] = ln AVAR + digamma(e/2) - ln(e/2)
        adev = np.sqrt(avar * np.exp(digamma(edf / 2) - np.log(edf / 2)))
        f = fit_model(t, adev, edf, model, (0.1, 1e3))
        got = [f.params[0][0], *f.params[1], f.params[2][0], f.params[3][0]]
        assert_allclose(got, [n, amp, f0, b, k], rtol=1e-6)
        assert f.chi2 < 1e-8 and f.determined


def test_a_line_outside_the_window_is_not_determined():
    # the line's peak (0.371 / f0 = 0.0066 s at 56 Hz) below the window's first tau: the
    # frequency is held at its bound, the model not determined
    t = np.logspace(-1, 2, 31)
    avar = 0.02 ** 2 / t + sinusoid_avar(t, 0.5, 56.0)
    f = fit_model(t, np.sqrt(avar), np.full(t.size, 1e5), ("angle_random_walk", SIN), (0.1, 100))
    assert not f.determined
    assert f.params[1][1] <= 0.3710096 / 0.1 * (1 + 1e-6)


def test_sinusoid_tried_only_when_needed():
    rng = np.random.default_rng(5)
    from gyro_attitude.adev.curve import overlapping_adev
    white = overlapping_adev(rng.normal(0.0, 0.1, 200_000), 100.0)
    sel = select_model(white.taus_s, white.adev_dps, white.edf, (0.1, 200.0))
    assert not any(SIN in f.model for f in sel.fits)
    assert "sinusoid" not in sel.reason
    both = select_model(white.taus_s, white.adev_dps, white.edf, (0.1, 200.0),
                        sinusoid="always")
    assert sum(SIN in f.model for f in both.fits) == len(SINUSOID_MODELS)
    assert both.accepted.label == "N"
    # white noise and a line no noise model describes: tried, found, named
    x = np.arange(400_000) / 100.0
    lined = overlapping_adev(rng.normal(0.0, 0.1, x.size)
                             + 0.05 * np.sin(2 * math.pi * 0.5 * x), 100.0)
    sel = select_model(lined.taus_s, lined.adev_dps, lined.edf, (0.1, 400.0))
    assert sel.accepted.describes and SIN in sel.accepted.model, sel.reason
    assert "a sinusoid was tried" in sel.reason
    assert_allclose(sel.accepted.term(SIN)[0], (0.05, 0.5), rtol=0.03)
    never = select_model(lined.taus_s, lined.adev_dps, lined.edf, (0.1, 400.0),
                         sinusoid="never")
    assert not any(SIN in f.model for f in never.fits) and not never.accepted.describes
    with pytest.raises(ValueError, match="sinusoid: must be one of needed, always, never"):
        select_model(lined.taus_s, lined.adev_dps, lined.edf, (0.1, 400.0), sinusoid="yes")
