"""Tests of gyro_attitude.closed_form, against hand values, scipy Rotation and simulate()."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from gyro_attitude import closed_form
from gyro_attitude.experiment import constant_profile, simulate
from gyro_attitude.sensors import Conventions, ErrorSources

DEG = np.pi / 180
G0 = 9.80665
U = np.finfo(float).eps / 2
# Table 1 parameters used below, typed from the paper: bias (deg/s, 2 x range span), dK/K, S
MEMS_B, MEMS_K, MEMS_S = 0.1e-2 * 1000, 1e-2, 0.02
FOG_B, FOG_K = 1.7e-6 * 300, 2e-4
LASER_B, LASER_K = 9.8e-10 * 2000, 5.2e-6
T = np.linspace(0, 10, 11)


# --------------------------------------------------------------------------- first-order terms

def test_first_order_terms_by_hand():
    # each a product of a few typed constants: a few ulp
    r = 8 * U
    assert_allclose(closed_form.bias_error_deg("MEMS", T), -MEMS_B * T, rtol=r)
    assert_allclose(closed_form.bias_error_deg("FOG", T), -FOG_B * T, rtol=r)
    assert_allclose(closed_form.bias_error_deg("laser", T, Conventions(span="range")),
                    -LASER_B / 2 * T, rtol=r)
    assert_allclose(closed_form.accel_error_deg("MEMS", 10.0, T), -MEMS_S * 10 / G0 * T, rtol=r)
    assert_allclose(closed_form.accel_error_deg("FOG", 10.0, T), 0 * T, atol=0)
    assert_allclose(closed_form.scale_factor_error_deg("MEMS", 10.0, T), -MEMS_K * 10 * T,
                    rtol=r)
    assert_allclose(closed_form.scale_factor_error_deg("laser", -50.0, T), LASER_K * 50 * T,
                    rtol=r)
    # all together: -[(S a + B)(1 + k) + w k] t
    assert_allclose(closed_form.first_order_error_deg("MEMS", 10.0, 10.0, T),
                    -((MEMS_S * 10 / G0 + MEMS_B) * (1 + MEMS_K) + 10 * MEMS_K) * T, rtol=r)
    assert_allclose(closed_form.first_order_error_deg("MEMS", 10.0, 10.0, T,
                                                      ErrorSources.only("bias")),
                    -MEMS_B * T, rtol=r)
    assert np.all(closed_form.first_order_error_deg("MEMS", 10.0, 10.0, T,
                                                    ErrorSources.none()) == 0)


def _euler_deg(rotvec):
    """(roll, pitch, yaw), deg, of the rotation exp(rotvec), independently of the library."""
    return Rotation.from_rotvec(rotvec).as_euler("ZYX")[..., ::-1] / DEG


def _wrap(a):
    return (a + 180.0) % 360.0 - 180.0                            # [-180, 180), fine off +-180


@pytest.mark.parametrize("rate", [0.0, 10.0, -50.0, [10.0, -5.0, 20.0]])
@pytest.mark.parametrize("sources", [ErrorSources.only("bias"), ErrorSources.only("accel"),
                                     ErrorSources.only("scale_factor"),
                                     ErrorSources(noise=False)])
def test_exact_constant_error_matches_scipy(rate, sources):
    # the measured rate of Eq. 1 on every axis, both attitudes exp(w t), Euler angles by scipy
    w = np.array([rate, 0, 0] if np.ndim(rate) == 0 else rate, float) * DEG
    offset = (MEMS_B * DEG if sources.bias else 0) + (MEMS_S * 10 / G0 * DEG if sources.accel
                                                      else 0)
    meas = (w + offset) * (1 + (MEMS_K if sources.scale_factor else 0))
    t = np.linspace(0.5, 10, 20)
    exp = _wrap(_euler_deg(w * t[:, None]) - _euler_deg(meas * t[:, None]))
    got = closed_form.exact_constant_error_deg("MEMS", rate, 10.0, t, sources)
    # Euler angles of ~1e2 deg from two libraries: ~1e-13 deg
    assert_allclose(got, exp, rtol=0, atol=1e-12)


def test_exact_constant_error_disturbed_axes_and_saturation():
    t = np.array([1.0, 2.0])
    # only the roll gyro disturbed, roll-axis rate: a single-axis rotation, exactly first order
    conv = Conventions(disturbed_axes=(0,))
    got = closed_form.exact_constant_error_deg("MEMS", 10.0, 10.0, t, ErrorSources(noise=False),
                                               conv)
    fo = closed_form.first_order_error_deg("MEMS", 10.0, 10.0, t, ErrorSources(noise=False), conv)
    assert_allclose(got[:, 0], fo, rtol=1e-13)
    assert np.all(got[:, 1:] == 0)
    # 499 deg/s + 1 % saturates at 500: the error is 1 deg/s, not 4.99
    got = closed_form.exact_constant_error_deg("MEMS", 499.0, 0.0, [0.1],
                                               ErrorSources.only("scale_factor"))
    assert_allclose(got[0, 0], -0.1, rtol=1e-9)


# --------------------------------------------------------------------------- against simulate()

@pytest.mark.parametrize("gyro", ["MEMS", "FOG", "laser"])
@pytest.mark.parametrize("rate", [0.0, 10.0, -50.0, [10.0, -5.0, 20.0]])
@pytest.mark.parametrize("source", ["bias", "accel", "scale_factor", "deterministic"])
def test_simulate_matches_exact_closed_form(gyro, rate, source):
    # default conventions (all three axes disturbed), 10 s at 1 kHz, 4 minor steps. Constant
    # rates are integrated exactly by the algorithm (parallel increments), so the difference is
    # rounding: 2500 updates of ~4 u rad = 1.1e-12 rad = 6e-11 deg: atol 1e-10 deg
    sources = ErrorSources(noise=False) if source == "deterministic" else ErrorSources.only(source)
    prof = constant_profile(rate, 10.0)
    run = simulate(gyro, prof, 10.0, sources=sources)
    exp = closed_form.exact_constant_error_deg(gyro, rate, 10.0, run.t_s, sources)
    assert_allclose(run.error_deg, exp, rtol=0, atol=1e-10)


@pytest.mark.parametrize("minor_steps", [1, 2, 8])
def test_simulate_matches_closed_form_any_minor_steps(minor_steps):
    prof = constant_profile([20.0, -10.0, 5.0], 2.0)
    run = simulate("MEMS", prof, 10.0, sources=ErrorSources(noise=False),
                   minor_steps=minor_steps)
    exp = closed_form.exact_constant_error_deg("MEMS", [20.0, -10.0, 5.0], 10.0, run.t_s,
                                               ErrorSources(noise=False))
    assert_allclose(run.error_deg, exp, rtol=0, atol=1e-10)      # 2000 updates at most


@pytest.mark.parametrize("gyro", ["MEMS", "FOG", "laser"])
@pytest.mark.parametrize("rate", [0.0, 10.0, -50.0])
@pytest.mark.parametrize("source", ["bias", "accel", "scale_factor", "deterministic"])
def test_single_axis_equals_first_order(gyro, rate, source):
    # only the roll gyro disturbed and a roll-axis rate: both attitudes are rotations about x,
    # the roll error is exactly -(w_meas - w) t; rounding only (atol as above)
    sources = ErrorSources(noise=False) if source == "deterministic" else ErrorSources.only(source)
    conv = Conventions(disturbed_axes=(0,))
    run = simulate(gyro, constant_profile(rate, 10.0), 10.0, sources=sources, conventions=conv)
    fo = closed_form.first_order_error_deg(gyro, rate, 10.0, run.t_s, sources, conv)
    assert_allclose(run.error_deg[:, 0], fo, rtol=0, atol=1e-10)
    assert np.all(run.error_deg[:, 1:] == 0)


@pytest.mark.parametrize("gyro, duration, source", [
    ("MEMS", 0.1, "bias"), ("MEMS", 0.1, "accel"), ("MEMS", 0.1, "deterministic"),
    ("MEMS", 1.0, "bias"), ("MEMS", 1.0, "accel"), ("MEMS", 1.0, "deterministic"),
    ("FOG", 10.0, "bias"), ("FOG", 10.0, "deterministic")])     # (S = 0 for the FOG)
@pytest.mark.parametrize("rate", [0.0, 10.0, -50.0])
def test_three_axis_errors_first_order_to_second_order(gyro, duration, source, rate):
    # default conventions: the bias and S a_r disturb all three axes. At zero pitch and yaw the
    # pitch and yaw parts of the disturbance do not change roll to first order (the Euler rate
    # of roll is p + (q sin(roll) + r cos(roll)) tan(pitch)), so the roll error is the first-order
    # value plus second-order terms in the disturbance rotation eps = |dw| t (rad), whose
    # coefficients are <= 1/2 (BCH and Euler-map second derivatives; measured <= 0.25).
    sources = ErrorSources(noise=False) if source == "deterministic" else ErrorSources.only(source)
    run = simulate(gyro, constant_profile(rate, duration), 10.0, sources=sources)
    fo = closed_form.first_order_error_deg(gyro, rate, 10.0, run.t_s, sources)
    b = (MEMS_B if gyro == "MEMS" else FOG_B) * (1 if sources.bias else 0) \
        + (MEMS_S * 10 / G0 if gyro == "MEMS" and sources.accel else 0)
    k = (MEMS_K if gyro == "MEMS" else FOG_K) if sources.scale_factor else 0.0
    dw = (np.array([rate, 0.0, 0.0]) + b) * (1 + k) - np.array([rate, 0.0, 0.0])   # deg/s
    eps = np.linalg.norm(dw) * DEG * run.t_s                                        # rad
    second = 0.5 * eps ** 2 / DEG                                                   # deg
    assert np.all(np.abs(run.error_deg[:, 0] - fo) <= second + 1e-10)
    # and the first-order term is what the error is made of: 10x or more above the remainder
    assert np.abs(fo[-1]) > 10 * second[-1]


# --------------------------------------------------------------------------- noise and time

def test_noise_angle_std_by_hand():
    t = np.array([0.0, 1.0, 4.0, 10.0])
    # "sqrt_fs": N sqrt(t), whatever the sample rate
    for fs in (100.0, 1000.0, 4000.0):
        assert_allclose(closed_form.noise_angle_std_deg("MEMS", t, fs), 0.0035 * np.sqrt(t),
                        rtol=1e-14)
    assert_allclose(closed_form.noise_angle_std_deg("FOG", t, 1000.0,
                                                    Conventions(noise="density_as_sigma")),
                    0.0084 * np.sqrt(t / 1000.0), rtol=1e-14)
    assert_allclose(closed_form.noise_angle_std_deg("MEMS", t, 1000.0,
                                                    Conventions(noise="sqrt_bandwidth")),
                    0.0035 * np.sqrt(60.0) * np.sqrt(t / 1000.0), rtol=1e-14)
    assert_allclose(closed_form.noise_angle_std_deg("MEMS", t, 1000.0, scale_factor=True),
                    0.0035 * np.sqrt(t) * 1.01, rtol=1e-14)


def test_time_to_reach():
    # drift only: thr / |a|; noise only: (thr / b)^2; both: a t + b sqrt(t) = thr
    assert_allclose(closed_form.time_to_reach_s(1.0, -0.5), 2.0, rtol=1e-15)
    assert_allclose(closed_form.time_to_reach_s(1.0, 0.0, 0.1, 2.0), 25.0, rtol=1e-14)
    t = closed_form.time_to_reach_s(3.0, 0.2, 0.05, 3.0)
    assert_allclose(0.2 * t + 0.15 * np.sqrt(t), 3.0, rtol=1e-14)
    assert closed_form.time_to_reach_s(1.0, 0.0) == np.inf
    assert closed_form.time_to_reach_s(1.0, 0.0, 0.1, 0.0) == np.inf
    for thr in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="threshold_deg"):
            closed_form.time_to_reach_s(thr, 1.0)


def test_closed_form_unknown_gyro():
    with pytest.raises(ValueError, match="unknown gyro"):
        closed_form.bias_error_deg("ring laser", T)
    with pytest.raises(ValueError, match="unknown gyro"):
        closed_form.exact_constant_error_deg("ring laser", 0.0, 0.0, T)
