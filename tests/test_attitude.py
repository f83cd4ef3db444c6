"""Tests of gyro_attitude.attitude: Savage's quaternion algorithm, DCM and Euler angles.

References are computed independently of the library: scipy.spatial.transform.Rotation,
scipy.integrate.solve_ivp, closed forms (constant rate, classical coning), and the truncation
and coning residuals derived below from the algorithm's equations.

Quaternions are scalar-last [x, y, z, w] throughout (the library's and scipy's order).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from gyro_attitude import attitude
from gyro_attitude.attitude import (IDENTITY, dcm_to_euler, exact_quaternion, integrate,
                                    quat_multiply, quat_to_dcm, quat_to_euler,
                                    quaternion_increments, rotation_vectors, wrap_deg, wrap_rad)

# unit roundoff of float64
U = np.finfo(float).eps / 2


# --------------------------------------------------------------------------- helpers

def _angle_between(p, q):
    """Rotation angle of p^-1 (x) q, rad, insensitive to the sign of either quaternion."""
    return (Rotation.from_quat(p).inv() * Rotation.from_quat(q)).magnitude()


def _qmul(p, q):
    """Hamilton product, scalar-last, written out independently of the library."""
    x1, y1, z1, w1 = np.moveaxis(np.asarray(p, float), -1, 0)
    x2, y2, z2, w2 = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                     w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=-1)


def _qconj(q):
    return np.asarray(q, float) * np.array([-1.0, -1.0, -1.0, 1.0])


def _qaxis(axis, angle):
    """Quaternion of a rotation by angle about a unit axis, scalar-last."""
    angle = np.asarray(angle, float)
    out = np.zeros(angle.shape + (4,))
    out[..., :3] = np.sin(angle / 2)[..., None] * np.asarray(axis, float)
    out[..., 3] = np.cos(angle / 2)
    return out


def _loglog_slope(x, y):
    return np.polyfit(np.log(x), np.log(y), 1)[0]


# --------------------------------------------------------------------------- constant rate

@pytest.mark.parametrize("rate", [[0.7, -1.9, 2.6], [3.0, 0.0, 0.0], [0.0, -2.5, 0.0],
                                  [0.0, 0.0, -12.0]])
@pytest.mark.parametrize("minor_steps", [1, 2, 4])
def test_constant_rate_is_exact(rate, minor_steps):
    # A constant rate gives parallel increments: the coning term vanishes and q(phi) is the exact
    # rotation, so integrate() is exact up to rounding. 2000 updates at ~2 ulp each: <= ~1e-12.
    w = np.array(rate)
    fs, n = 1000.0, 2000
    q = integrate(np.broadcast_to(w / fs, (n, 3)), minor_steps)
    t = np.arange(n // minor_steps + 1) * minor_steps / fs
    assert q.shape == (n // minor_steps + 1, 4)
    assert_allclose(_angle_between(Rotation.from_rotvec(w * t[:, None]).as_quat(), q), 0,
                    atol=1e-12)
    assert_allclose(_angle_between(exact_quaternion(w, t), q), 0, atol=1e-12)
    assert_allclose(np.linalg.norm(q, axis=-1), 1, atol=4 * U)


def test_exact_quaternion_matches_scipy():
    rng = np.random.default_rng(0)
    w = rng.normal(size=(5, 3))
    t = np.linspace(0, 3, 7)
    q = exact_quaternion(w, t)
    assert q.shape == (5, 7, 4)
    ref = Rotation.from_rotvec((w[:, None, :] * t[:, None]).reshape(-1, 3)).as_quat()
    assert_allclose(_angle_between(ref, q.reshape(-1, 4)), 0, atol=1e-15)


def test_integrate_batch_equals_single_runs_and_q0():
    # leading (run) axes are independent, and q0 is a left factor of every attitude
    rng = np.random.default_rng(1)
    inc = rng.normal(scale=0.01, size=(2, 3, 40, 3))
    q0 = Rotation.random(6, random_state=2).as_quat().reshape(2, 3, 4)
    q = integrate(inc, 2, q0=q0)
    for i in range(2):
        for j in range(3):
            one = integrate(inc[i, j], 2)
            # q0 (x) (product of the updates): the same numbers to rounding, sign included
            assert_allclose(q[i, j], _qmul(q0[i, j], one), atol=1e-14)
    assert_allclose(q[..., 0, :], q0, atol=1e-15)


# truncated orders: per update the normalised update quaternion is a rotation by
# theta_k = 2 atan2(x s_k(x), c_k(x)), x = |phi|/2, with c_k, s_k the Taylor polynomials of cos x
# and sin(x)/x up to x^k. Series (exact rational arithmetic): theta_k - 2x =
#   k=0: -|phi|^3/12,  k=2: +|phi|^5/480,  k=4: -|phi|^7/53760.
TRUNCATION_LEADING = {0: (-1 / 12, 3), 2: (1 / 480, 5), 4: (-1 / 53760, 7)}


def _truncated_angle(x, k):
    c = sum((-1) ** j * x ** (2 * j) / np.prod(np.arange(1, 2 * j + 1)) for j in range(k // 2 + 1))
    s = sum((-1) ** j * x ** (2 * j) / np.prod(np.arange(1, 2 * j + 2)) for j in range(k // 2 + 1))
    return 2 * np.arctan2(x * s, c)


@pytest.mark.parametrize("order", [0, 2, 4])
def test_truncated_order_matches_its_closed_form(order):
    # constant rate, every update the same axis: the error after N updates is exactly
    # N (theta_k - |phi|) about the rate axis, whatever the order (signed); the only difference
    # is rounding, <= ~4 u per update (atol), and the closed form's own rounding (rtol)
    w = np.array([1.0, -2.0, 2.0])                                # |w| = 3 rad/s
    fs, n = 20.0, 40                                              # |phi| = 0.15 rad
    q = integrate(np.broadcast_to(w / fs, (n, 3)), 1, order=order)
    phi = 3.0 / fs
    expected = n * (_truncated_angle(phi / 2, order) - phi)
    err = Rotation.from_rotvec(w * n / fs).inv() * Rotation.from_quat(q[-1])
    got = err.as_rotvec() @ (w / 3.0)
    assert_allclose(got, expected, rtol=1e-12, atol=n * 4 * U)
    assert_allclose(err.magnitude(), abs(got), rtol=1e-12, atol=n * 4 * U)   # about w only
    coef, power = TRUNCATION_LEADING[order]
    # the leading series term; the next one is relatively 3/5 x^2, 15/126 x^2, 7/54 x^2
    # (x = |phi|/2 = 0.075: 0.34 %, 0.07 %, 0.07 %)
    assert_allclose(got, n * coef * phi ** power, rtol=0.005)


def test_truncated_orders_converge_in_order():
    # over a fixed 2 s, order k's error is N * |phi|^(k+3) ~ h^(k+2): slopes 2, 4, 6 in h;
    # at every h, order 0 is worse than 2, worse than 4, worse than exact (rounding only)
    w = np.array([1.0, -2.0, 2.0])
    errors = {k: [] for k in (0, 2, 4, None)}
    fss = np.array([10.0, 20.0, 40.0, 80.0])
    for fs in fss:
        n = int(2 * fs)
        ref = Rotation.from_rotvec(w * 2.0).as_quat()
        for k in errors:
            q = integrate(np.broadcast_to(w / fs, (n, 3)), 1, order=k)
            errors[k].append(_angle_between(ref, q[-1]))
    e = {k: np.array(v) for k, v in errors.items()}
    assert np.all(e[0] > e[2]) and np.all(e[2] > e[4]) and np.all(e[4] > e[None])
    # exact: 20-160 updates of rounding; order 4 at 80 Hz is 3e-13, 100x above it
    assert np.all(e[None] < 4 * 160 * U)
    h = 1 / fss
    # fitted slopes: the next series terms change the local slope by ~2 (3/5) x^2, 0.03 at
    # the coarsest step (x = 0.15) for order 0 and less for the others: atol 0.05
    assert_allclose(_loglog_slope(h, e[0]), 2, atol=0.05)
    assert_allclose(_loglog_slope(h, e[2]), 4, atol=0.05)
    assert_allclose(_loglog_slope(h, e[4]), 6, atol=0.05)
    # quantified: 2 s at 20 Hz, |phi| = 0.15: 40 * 0.15^3 / 12, 40 * 0.15^5 / 480 and
    # 40 * 0.15^7 / 53760 (next terms <= 0.34 %, see above)
    assert_allclose(e[0][1], 40 * 0.15 ** 3 / 12, rtol=0.005)
    assert_allclose(e[2][1], 40 * 0.15 ** 5 / 480, rtol=0.005)
    assert_allclose(e[4][1], 40 * 0.15 ** 7 / 53760, rtol=0.005)


# --------------------------------------------------------------------------- classical coning

def _cone_quat(a, W, t):
    """Classical coning attitude, scalar-last: [0, sin(a/2) cos Wt, sin(a/2) sin Wt, cos(a/2)].

    (Scalar-first: [cos(a/2), 0, sin(a/2) cos Wt, sin(a/2) sin Wt], a rotation by the half-cone
    angle a about the axis [0, cos Wt, sin Wt], which turns about x at W.)
    """
    t = np.asarray(t, float)
    return np.stack([np.zeros_like(t), np.sin(a / 2) * np.cos(W * t),
                     np.sin(a / 2) * np.sin(W * t), np.full_like(t, np.cos(a / 2))], axis=-1)


def _cone_rate(a, W, t):
    t = np.asarray(t, float)
    return np.stack([np.full_like(t, -2 * W * np.sin(a / 2) ** 2), -W * np.sin(a) * np.sin(W * t),
                     W * np.sin(a) * np.cos(W * t)], axis=-1)


def _cone_increments(a, W, h, n):
    """Exact integral of the coning rate over [k h, (k+1) h], k < n (closed form)."""
    t0 = np.arange(n) * h
    t1 = t0 + h
    return np.stack([np.full(n, -2 * W * np.sin(a / 2) ** 2 * h),
                     np.sin(a) * (np.cos(W * t1) - np.cos(W * t0)),
                     np.sin(a) * (np.sin(W * t1) - np.sin(W * t0))], axis=-1)


def test_coning_reference_satisfies_the_kinematics():
    # dq/dt = 1/2 q (x) [w, 0] with the body rate on the right (the library's convention);
    # the analytic derivative of the cone attitude against both orderings of the product
    a, W = 0.3, 2 * np.pi * 1.3
    t = np.linspace(0, 2, 41)
    q = _cone_quat(a, W, t)
    dq = np.stack([np.zeros_like(t), -W * np.sin(a / 2) * np.sin(W * t),
                   W * np.sin(a / 2) * np.cos(W * t), np.zeros_like(t)], axis=-1)
    wq = np.concatenate([_cone_rate(a, W, t), np.zeros((t.size, 1))], axis=-1)
    assert_allclose(0.5 * _qmul(q, wq), dq, atol=1e-14)
    # the other order is wrong by O(W a): the convention is really determined
    assert np.max(np.abs(0.5 * _qmul(wq, q) - dq)) > 0.1
    # and the increments are the integral of the rate (against Gauss-Legendre, 10 nodes)
    h, n = 0.01, 50
    x, wts = np.polynomial.legendre.leggauss(10)
    tq = (np.arange(n)[:, None] + 0.5 + x / 2) * h
    quad = (_cone_rate(a, W, tq) * (wts * h / 2)[None, :, None]).sum(axis=1)
    assert_allclose(_cone_increments(a, W, h, n), quad, atol=1e-16)


def _cone_reference(a, W, t):
    # the cone attitude relative to its start, q(0)^-1 (x) q(t): what integrate() from the
    # identity has to reproduce (left factors do not change dq/dt = 1/2 q (x) w)
    q = _cone_quat(a, W, t)
    return _qmul(_qconj(q[0]), q)


def _cone_axis(a):
    # cone axis in the initial body frame: q(0)^-1 applied to the reference x axis
    return Rotation.from_quat(_cone_quat(a, 1.0, 0.0)).inv().apply([1.0, 0.0, 0.0])


def _measured_cone_drift(a, W, updates_per_period, periods, minor_steps=1, coning=True):
    """Drift-rate vector (rad/s) of the error q_exact^-1 (x) q_num, in the initial body frame.

    Sampled at whole cone periods k T, where the error is E_k = O (x) M^k (see
    _cone_drift_closed_form), O the one-off offset of the first update (it has no previous
    increment). E_1^-1 (x) E_k = M^(k-1) is then the pure drift; its rotation vector, divided
    by the elapsed time, is the slope of a least-squares line per component.
    """
    big_h = 2 * np.pi / W / updates_per_period
    h = big_h / minor_steps
    n = updates_per_period * periods * minor_steps
    q = integrate(_cone_increments(a, W, h, n), minor_steps, coning=coning)
    t = np.arange(q.shape[0]) * big_h
    err = _qmul(_qconj(_cone_reference(a, W, t)), q)
    e = err[updates_per_period::updates_per_period]
    rv = Rotation.from_quat(_qmul(_qconj(e[0]), e)).as_rotvec()
    tk = t[updates_per_period::updates_per_period]
    return np.polyfit(tk, rv, 1)[0]


def _savage_phi(d, previous, coning=True):
    """phi of one update from its minor increments d (l, 3): Savage (1998) Eq. 33, written out."""
    alpha = np.zeros(3)
    beta = np.zeros(3)
    prev = previous
    for inc in d:
        if coning:
            beta = beta + 0.5 * np.cross(alpha + prev / 6, inc)
        alpha = alpha + inc
        prev = inc
    return alpha + beta


def _cone_drift_closed_form(a, W, updates_per_period, minor_steps=1, coning=True):
    """Exact drift-rate vector of the library's algorithm on classical coning, rad/s.

    Write the body rate as w(t) = Rx(Wt) w0, w0 = [-W (1 - cos a), 0, W sin a]. Every minor
    increment is then Rx(W t_mid) of a fixed vector, so phi_n = Rx(W t_mid,n) phi0 and, with
    G_n = Q_n (x) qx(W t_n), G_n = G_{n-1} (x) M, M = qx(Lam/2) (x) q(phi0) (x) qx(Lam/2),
    Lam = W H (H the update interval). The exact motion has G(t) = qy(-a) (x) qx(Wt) (x) qy(a),
    i.e. M_exact = a rotation by Lam about the cone axis. At whole cone periods
    M_exact^n = +-1 and the error is M^n: a rotation by n (|M| - Lam) about M's axis m (which
    the coning error tilts slightly off the cone axis). Drift = (|M| - Lam) / H * m.
    """
    big_h = 2 * np.pi / W / updates_per_period
    h = big_h / minor_steps
    lam, mu = W * big_h, W * h
    d0 = np.array([-(1 - np.cos(a)) * mu, 0.0, 2 * np.sin(a) * np.sin(mu / 2)])

    def rx(ang):
        return Rotation.from_rotvec([ang, 0.0, 0.0]).apply(d0)
    d = np.array([rx((j + 0.5 - minor_steps / 2) * mu) for j in range(minor_steps)])
    previous = rx((-0.5 - minor_steps / 2) * mu)
    phi0 = _savage_phi(d, previous, coning)
    half = _qaxis([1, 0, 0], lam / 2)
    m = _qmul(_qmul(half, _qaxis(phi0 / np.linalg.norm(phi0), np.linalg.norm(phi0))), half)
    sin_half = np.linalg.norm(m[:3])
    theta = 2 * np.arctan2(sin_half, m[3])
    return (theta - lam) / big_h * m[:3] / sin_half


def _small_cone_drift(a, W, mu):
    """Small-a limit of the drift about the cone axis per unit time, mu = W h (minor step):

        -a^2 W [ (1 - sin mu / mu) / 2 - (2 sin mu - sin 2mu) / (12 mu) ]
      = -a^2 W [ mu^4 / 60 - mu^6 / 504 + ... ]

    From the y-z increments being chords of a circle of radius a: the exact rotation vector's
    cone-axis part per step is a^2 (mu - sin mu) / 2 over the pure integral, the two-sample term
    (1/12) da_{n-1} x da_n gives a^2 (2 sin mu - sin 2mu) / 12; with l minor steps the
    alpha_{l-1} x da_l terms telescope and the residual per unit time does not depend on l
    (to O(a^2): the terms dropped over the update interval leave ~ a^4 W (W H)^6 / 3600).
    """
    return -a * a * W * (0.5 * (1 - np.sin(mu) / mu) - (2 * np.sin(mu) - np.sin(2 * mu))
                         / (12 * mu))


def test_coning_tracks_exact_attitude():
    # 20 cone periods at 32 updates per period, half-cone 0.1 rad, 1 Hz: the error stays below
    # drift * t + the first-update offset (1/12) |w x dw/dt| h^3 = (1/12) sin^2 a W^3 h^3
    # (6e-6 rad); the two add up along the cone axis, so the bound is attained (err/bound 0.998)
    a, W, nper = 0.1, 2 * np.pi, 32
    h = 1 / nper
    n = 20 * nper
    q = integrate(_cone_increments(a, W, h, n), 1)
    t = np.arange(n + 1) * h
    err = _angle_between(_cone_reference(a, W, t), q)
    drift = np.linalg.norm(_cone_drift_closed_form(a, W, nper))
    bound = drift * t + np.sin(a) ** 2 * W ** 3 * h ** 3 / 12
    assert np.all(err <= 1.1 * bound)
    assert err[-1] > 0.5 * bound[-1]
    # without the correction the error is 108x larger: the coning term really does the work
    q_nc = integrate(_cone_increments(a, W, h, n), 1, coning=False)
    assert _angle_between(_cone_reference(a, W, t)[-1], q_nc[-1]) > 100 * err[-1]


@pytest.mark.parametrize("a, nper", [(0.1, 16), (0.1, 32), (0.3, 16), (0.3, 32), (1.0, 32)])
def test_coning_drift_matches_closed_form(a, nper):
    # simulation vs the exact analysis of the algorithm (_cone_drift_closed_form). The float
    # evaluation of |M| - Lam limits the closed form to ~u Lam / (H |drift|), 5e-10 relative in
    # the smallest case here (a = 0.1, 32 updates per period): rtol 1e-8. The drift vector's
    # direction (M's axis, off the cone axis by up to 1.2e-3 rad with coning off) is checked to
    # the same 1e-8 of its length.
    W = 2 * np.pi * 0.5
    axis = _cone_axis(a)
    got = {}
    for coning, periods in ((True, 200), (False, 50)):
        got[coning] = _measured_cone_drift(a, W, nper, periods, coning=coning)
        exp = _cone_drift_closed_form(a, W, nper, coning=coning)
        assert_allclose(got[coning] @ axis, exp @ axis, rtol=1e-8)
        assert_allclose(got[coning], exp, rtol=0, atol=1e-8 * np.linalg.norm(exp))
    # the coning correction lowers the drift by 30x or more
    assert abs(got[False] @ axis) > 30 * abs(got[True] @ axis)


@pytest.mark.parametrize("a", [0.01, 0.05, 0.1])
def test_coning_drift_small_angle_limit(a):
    # minor_steps = 1: drift about the cone axis -> -a^2 W f(mu), f = mu^4/60 - mu^6/504 + ...
    # The relative correction at finite a is -3/8 a^2 (from the closed form, mu -> 0), so
    # rtol = a^2 / 2.
    W = 2 * np.pi
    for nper in (16, 32):
        mu = 2 * np.pi / nper
        got = _measured_cone_drift(a, W, nper, 200) @ _cone_axis(a)
        assert_allclose(got, _small_cone_drift(a, W, mu), rtol=a * a / 2)
        # coning off: W (1 - cos a)(1 - sin mu / mu) is the leading order in a; the exact drift
        # is lower by a relative -1/4 a^2 (a factor ~ (1 + cos a) / 2): rtol a^2 / 2
        got_nc = _measured_cone_drift(a, W, nper, 50, coning=False) @ _cone_axis(a)
        assert_allclose(-got_nc, W * (1 - np.cos(a)) * (1 - np.sin(mu) / mu), rtol=a * a / 2)


def test_coning_residual_constant_is_one_sixtieth():
    # the classical constant: drift / (a^2 W mu^4) -> -1/60, next term +mu^2/504 (relative
    # -60 mu^2/504); fitted on c0 + c2 mu^2 + c4 mu^4 over four update rates at a = 0.01.
    # c0 carries the finite-cone factor (1 - 3/8 a^2) (3.75e-5 here); the fit's truncation
    # (mu^6 term) and the rounding floor (~1e-9 relative) leave c0 good to ~1e-5.
    a, W = 0.01, 2 * np.pi
    nper = np.array([12, 16, 24, 32])
    mu = 2 * np.pi / nper
    c = np.array([_measured_cone_drift(a, W, k, 100) @ _cone_axis(a) for k in nper]) \
        / (a * a * W * mu ** 4)
    c4, c2, c0 = np.polyfit(mu ** 2, c, 2)
    assert_allclose(c0, -1 / 60 * (1 - 3 / 8 * a * a), rtol=1e-5)
    assert_allclose(c0, -1 / 60, rtol=1e-4)
    # c2 to the fit's truncation (measured 2e-4 relative)
    assert_allclose(c2, 1 / 504, rtol=2e-3)


def test_coning_minor_steps_converge_at_fourth_order():
    # fixed update interval (8 updates per cone period), l = 1, 2, 4, 8 minor steps: to O(a^2)
    # the drift depends on the minor step h only, a^2 W (W h)^4 / 60; log-log slope 4 in h (the
    # mu^6 term lowers the local slope by 0.24 mu^2, 0.15 at the largest step: atol 0.1)
    a, W, nper = 0.01, 2 * np.pi, 8
    ls = np.array([1, 2, 4, 8])
    axis = _cone_axis(a)
    got = np.array([_measured_cone_drift(a, W, nper, 100, minor_steps=int(l)) for l in ls])
    h = 1 / nper / ls
    assert_allclose(_loglog_slope(h, np.abs(got @ axis)), 4, atol=0.1)
    for l, g in zip(ls, got):
        exp = _cone_drift_closed_form(a, W, nper, int(l))
        # closed form to u Lam / (H |drift|) (1e-8 at l = 8, drift 1e-9 rad/s); the simulation to
        # its rounding, ~u per update: 800 updates over 100 s -> atol 2 * 800 u / 100 s
        assert_allclose(g @ axis, exp @ axis, rtol=2e-8, atol=2 * 800 * U / 100)
        # the update-interval floor a^4 W (W H)^6 / 3600 is 0.4 % of the drift at l = 8
        assert_allclose(g @ axis, _small_cone_drift(a, W, W / nper / l), rtol=1e-2)
    # the same with l = 4 fixed and the update interval halved each time
    nper4 = np.array([8, 16, 32])
    got4 = np.array([_measured_cone_drift(0.02, W, int(k), 50, minor_steps=4) for k in nper4])
    assert_allclose(_loglog_slope(1 / nper4, np.abs(got4 @ _cone_axis(0.02))), 4, atol=0.05)


# --------------------------------------------------------------------------- smooth random rate

def _random_profile(seed):
    rng = np.random.default_rng(seed)
    amp = rng.uniform(0.5, 2.0, (3, 3))
    frq = 2 * np.pi * rng.uniform(0.2, 2.0, (3, 3))
    ph = rng.uniform(0, 2 * np.pi, (3, 3))

    def w(t, deriv=0):
        t = np.asarray(t, float)[..., None, None]
        arg = frq * t + ph + deriv * np.pi / 2
        return np.sum(amp * frq ** deriv * np.sin(arg), axis=-1)
    return w


def _rk_reference(w, t_end):
    def rhs(t, q):
        wx, wy, wz = w(t)
        x, y, z, s = q
        return 0.5 * np.array([s * wx + y * wz - z * wy, s * wy + z * wx - x * wz,
                               s * wz + x * wy - y * wx, -x * wx - y * wy - z * wz])
    sol = solve_ivp(rhs, (0, t_end), IDENTITY, method="DOP853", rtol=1e-12, atol=1e-12,
                    dense_output=True)
    assert sol.success
    return lambda t: (lambda q: q / np.linalg.norm(q, axis=-1, keepdims=True))(sol.sol(t).T)


def _gl_increments(w, h, n, nodes=8):
    # Gauss-Legendre, 8 nodes per sample: exact to degree 15, error ~ (W h)^16, negligible
    x, wts = np.polynomial.legendre.leggauss(nodes)
    tq = (np.arange(n)[:, None] + 0.5 + x / 2) * h
    return (w(tq) * (wts * h / 2)[None, :, None]).sum(axis=1)


def test_random_rate_against_solve_ivp():
    """Global error = the algorithm's leading h^3 term, to O(h) relative.

    Per update (expanding w at the update start), the Bortz rotation vector is
    alpha + 1/2 int alpha x w + O(h^5) (the 1/12 phi x (phi x w) and 1/2 beta x w terms cancel at
    h^4), and (1/12) da_{n-1} x da_n = (1/12) w x w' h^3 + O(h^5). The local error is
    (1/24) w x w'' h^4, and the first update misses its previous increment: -(1/12) w x w' h^3
    once. The reference-frame error Q_num (x) Q_ref^-1 at T is therefore
        -h^3 [ int_0^T R(t) (w x w'')/24 dt + (w x w')(0)/12 ] + O(h^4).
    """
    w = _random_profile(1)
    t_end = 5.0
    ref = _rk_reference(w, t_end)
    # leading term by quadrature of the smooth integrand (20-node GL on 500 panels)
    x, wts = np.polynomial.legendre.leggauss(20)
    edges = np.linspace(0, t_end, 501)
    tq = ((edges[:-1] + edges[1:]) / 2)[:, None] + (np.diff(edges) / 2)[:, None] * x
    wq = ((np.diff(edges) / 2)[:, None] * wts).ravel()
    tq = tq.ravel()
    local = np.cross(w(tq), w(tq, 2)) / 24
    lead = -(Rotation.from_quat(ref(tq)).apply(local) * wq[:, None]).sum(axis=0) \
        - np.cross(w(0.0), w(0.0, 1)) / 12

    rel = {}
    max_err = {}
    for minor_steps in (1, 2, 4):
        for fs in (250.0, 500.0, 1000.0, 2000.0):
            if minor_steps > 1 and fs in (250.0, 2000.0):
                continue
            h = 1 / fs
            q = integrate(_gl_increments(w, h, int(t_end * fs)), minor_steps)
            t = np.arange(q.shape[0]) * h * minor_steps
            max_err[minor_steps, fs] = _angle_between(ref(t), q).max()
            left = (Rotation.from_quat(q[-1]) * Rotation.from_quat(ref(t_end)).inv()).as_rotvec()
            rel[minor_steps, fs] = (np.linalg.norm(left - lead * h ** 3)
                                    / np.linalg.norm(lead * h ** 3))
    # third order globally (solve_ivp is good to ~1e-11, 50x below the smallest error here)
    fss = np.array([250.0, 500.0, 1000.0, 2000.0])
    assert_allclose(_loglog_slope(1 / fss, [max_err[1, fs] for fs in fss]), 3, atol=0.05)
    # a priori bound on the leading term, h^3 (T max|w x w''| / 24 + |w x w'|(0) / 12), with
    # 10 % for the O(h^4) rest (the bound is 3x the measured 4e-9 rad at 1 kHz)
    bound = (t_end * np.linalg.norm(local, axis=-1).max()
             + np.linalg.norm(np.cross(w(0.0), w(0.0, 1))) / 12) / 1000.0 ** 3
    assert max_err[1, 1000.0] < 1.1 * bound
    # the leading term explains the error, whatever the number of minor steps (the recursive form
    # is the two-sample algorithm at the minor-step rate, and the terms it drops over the update
    # interval H cancel at H^4): the remainder is O(h) relative, halving with h. Its size grows
    # with H (~ H^4 / h^3): measured 1.5 %, 1.5 % and 5 % at 1 kHz for 1, 2 and 4 minor steps.
    for minor_steps in (1, 2, 4):
        assert 0.4 < rel[minor_steps, 1000.0] / rel[minor_steps, 500.0] < 0.6
        assert rel[minor_steps, 1000.0] < 0.1


# --------------------------------------------------------------------------- DCM and Euler angles

def test_quat_to_dcm_matches_scipy():
    # R of Eq. 26 maps reference vectors into the body frame: the transpose of scipy's matrix
    rot = Rotation.random(5000, random_state=3)
    q = rot.as_quat()
    assert_allclose(quat_to_dcm(q), np.swapaxes(rot.as_matrix(), -1, -2), atol=1e-15)
    # not normalised, and sign flipped: the same matrix
    assert_allclose(quat_to_dcm(-3.7 * q), quat_to_dcm(q), atol=1e-15)
    assert quat_to_dcm(q.reshape(50, 100, 4)).shape == (50, 100, 3, 3)


def test_euler_angles_match_scipy():
    rot = Rotation.random(5000, random_state=4)
    q = rot.as_quat()
    ref = rot.as_euler("ZYX")[:, ::-1]                            # roll, pitch, yaw
    got = quat_to_euler(q)
    assert_allclose(dcm_to_euler(quat_to_dcm(q)), got, rtol=0, atol=0)
    # arctan2 / arcsin of matrix elements with ~2 ulp rounding: angle errors <= ~4 u / cos(pitch)
    # (conditioning of the Euler map); compare the wrapped differences to 16 u / cos(pitch)
    diff = np.abs(wrap_rad(got - ref))
    cos_pitch = np.cos(ref[:, 1])
    assert np.all(diff <= 16 * U / cos_pitch[:, None] + 1e-15)
    assert np.all((got[:, 0] > -np.pi) & (got[:, 0] <= np.pi))
    assert np.all(np.abs(got[:, 1]) <= np.pi / 2)
    assert np.all((got[:, 2] > -np.pi) & (got[:, 2] <= np.pi))


def _dcm_from_euler(e):
    """The paper's R (reference -> body) from roll, pitch, yaw, by composing the rotations."""
    return np.swapaxes(Rotation.from_euler("ZYX", e[..., ::-1]).as_matrix(), -1, -2)


def test_euler_near_gimbal_lock_rebuilds_the_dcm():
    # within 1e-6 rad of pitch = +-90 deg roll and yaw are ill-conditioned, compare the DCM
    # rebuilt from the angles instead. An error eps in r13 gives a pitch error
    # min(eps / cos(pitch), sqrt(2 eps)) (arcsin at 1), which moves the cos(pitch) elements by as
    # much; with eps <= 4 u that is <= sqrt(8 u) = 4e-8. Roll alone is then rounding noise
    # (~u / cos(pitch)), but yaw is computed from it and the large elements, so only roll -+ yaw
    # enters R and it is accurate to ~u. (Before the fix, yaw = arctan2(r12, r11) was noise
    # too and the rebuilt R was wrong by up to O(1) at exactly 90 deg.)
    rng = np.random.default_rng(5)
    n = 4000
    sign = rng.choice([-1.0, 1.0], n)
    delta = np.concatenate([10 ** rng.uniform(-12, -6, n - 4), [0.0, 0.0, 1e-6, 1e-9]])
    pitch = sign * (np.pi / 2 - delta)
    e = np.stack([rng.uniform(-np.pi, np.pi, n), pitch, rng.uniform(-np.pi, np.pi, n)], axis=-1)
    q = Rotation.from_euler("ZYX", e[:, ::-1]).as_quat()
    r = quat_to_dcm(q)
    got = quat_to_euler(q)
    assert_allclose(_dcm_from_euler(got), r, atol=np.sqrt(8 * U))
    assert_allclose(got[:, 1], pitch, atol=np.sqrt(8 * U))


def _dcm_by_hand(roll, pitch_cos, pitch_sin, yaw):
    """R (reference -> body) of ZYX angles, element by element (Eq. 28), from cos and sin of the
    pitch given separately, so that a pitch within 1e-7 deg of 90 deg keeps its cosine."""
    sr, cr, sy, cy = np.sin(roll), np.cos(roll), np.sin(yaw), np.cos(yaw)
    cp, sp = pitch_cos, pitch_sin
    return np.array([[cp * cy, cp * sy, -sp],
                     [sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp],
                     [cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp]])


def test_dcm_by_hand_is_the_papers_matrix():
    # the hand-written matrix above is the one scipy composes (checked away from 90 deg)
    e = np.array([0.4, -0.7, 2.1])
    assert_allclose(_dcm_by_hand(e[0], np.cos(e[1]), np.sin(e[1]), e[2]), _dcm_from_euler(e),
                    atol=4e-16)


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("delta_deg", [1e-4, 1e-6, 1e-7, 1e-9, 1e-12])
def test_pitch_within_1e6_deg_of_90_reads_back(sign, delta_deg):
    """pitch = +-(90 deg - delta): cos(pitch) = sin(delta) is exact to rounding, and so is the
    matrix; the arctangent of (sin, cos) reads pitch back to the rounding of 90 deg (1.4e-14 deg),
    while the arcsine of -r13 = cos(delta), which rounds to 1 for delta < 1e-6 deg, loses it."""
    d = np.radians(delta_deg)
    r = _dcm_by_hand(0.3, np.sin(d), sign * np.cos(d), -1.2)
    pitch_deg = np.degrees(dcm_to_euler(r)[1])
    assert abs(pitch_deg - sign * (90.0 - delta_deg)) <= 1e-9
    # q -> R -> angles too: the quaternion of that attitude keeps pitch to the same 1e-9 deg
    q = Rotation.from_matrix(r.T).as_quat()
    assert abs(np.degrees(quat_to_euler(q)[1]) - sign * (90.0 - delta_deg)) <= 1e-9 + \
        np.degrees(np.sqrt(8 * U))   # the quaternion itself is rounded: sqrt(eps)-level angle
    if 1e-9 < delta_deg <= 1e-6:
        # what the fix is for: Eq. 29's arcsine is off by more than 1e-9 deg here (closer to
        # 90 deg it returns exactly 90, off by delta itself)
        asin_deg = np.degrees(np.arcsin(np.clip(-r[0, 2], -1, 1)))
        assert abs(asin_deg - sign * (90.0 - delta_deg)) > 1e-9


# --------------------------------------------------------------------------- small functions

def test_wrap_deg():
    assert_array_equal(wrap_deg([180.0, -180.0, 540.0, -540.0, 0.0, 360.0, -360.0, 190.0]),
                       [180.0, 180.0, 180.0, 180.0, 0.0, 0.0, 0.0, -170.0])
    assert wrap_deg(-179.5) == -179.5
    # angles already in (-180, 180] come back bit for bit, however small (no rounding to a
    # multiple of ulp(180) = 2.8e-14)
    assert wrap_deg(1e-15) == 1e-15
    assert wrap_deg(-1e-16) == -1e-16
    assert wrap_deg(5e-324) == 5e-324
    inside = np.random.default_rng(7).uniform(-180.0, 180.0, 300) * 10.0 ** -np.arange(300)
    assert_array_equal(wrap_deg(inside), inside)
    mixed = wrap_deg([1e-15, 540.0, -1e-16, -180.0])
    assert_array_equal(mixed, [1e-15, 180.0, -1e-16, 180.0])
    rng = np.random.default_rng(6)
    a = np.concatenate([rng.uniform(-1e4, 1e4, 10000),
                        180.0 + 360.0 * rng.integers(-20, 20, 10000)
                        + rng.normal(0, 1e-12, 10000),
                        [np.nextafter(180.0, 200.0), np.nextafter(-180.0, -200.0),
                         np.nextafter(180.0, 0.0), np.nextafter(-180.0, 0.0)]])
    w = wrap_deg(a)
    assert np.all((w > -180.0) & (w <= 180.0))
    # the same angle: the difference is a whole number of turns (to the rounding of a)
    turns = (a - w) / 360.0
    assert_allclose(turns, np.round(turns), atol=1e-12)


def test_wrap_rad():
    assert_array_equal(wrap_rad([np.pi, -np.pi, 3 * np.pi, 0.0]), [np.pi, np.pi, np.pi, 0.0])
    assert wrap_rad(1e-17) == 1e-17 and wrap_rad(-1e-300) == -1e-300
    x = np.array([np.nextafter(np.pi, 4.0), np.nextafter(-np.pi, -4.0), 7.0, -7.0])
    w = wrap_rad(x)
    assert np.all((w > -np.pi) & (w <= np.pi))
    assert_allclose(w[2:], [7.0 - 2 * np.pi, -7.0 + 2 * np.pi], rtol=1e-15)


def test_quat_multiply_matches_scipy_composition():
    p = Rotation.random(1000, random_state=7)
    q = Rotation.random(1000, random_state=8)
    got = quat_multiply(p.as_quat(), q.as_quat())
    assert_allclose(_angle_between((p * q).as_quat(), got), 0, atol=1e-15)
    assert_allclose(got, _qmul(p.as_quat(), q.as_quat()), atol=1e-15)
    # broadcasting, and non-unit quaternions multiply as plain Hamilton products
    a = np.array([1.0, 2.0, 3.0, 4.0])
    b = np.array([[0.5, -1.0, 2.0, -3.0], [0.0, 0.0, 0.0, 1.0]])
    # by hand: w = 4*(-3) - (0.5 - 2 + 6), v = 4 b_v - 3 a_v + a_v x b_v
    assert_allclose(quat_multiply(a, b), [[6.0, -10.5, -3.0, -16.5], a], rtol=1e-15)


def test_quaternion_increments_exact_and_zero():
    rng = np.random.default_rng(9)
    phi = rng.normal(size=(100, 3))
    assert_allclose(_angle_between(Rotation.from_rotvec(phi).as_quat(),
                                   quaternion_increments(phi)), 0, atol=1e-15)
    assert_array_equal(quaternion_increments(np.zeros(3)), IDENTITY)
    # tiny angles: no 0/0
    assert_allclose(quaternion_increments([1e-300, 0, 0]), [5e-301, 0, 0, 1], rtol=1e-15)


def test_rotation_vectors_two_sample_term():
    # one minor step: phi_n = da_n + (1/12) da_{n-1} x da_n, da_0 previous = 0
    rng = np.random.default_rng(10)
    d = rng.normal(scale=0.1, size=(6, 3))
    expected = d.copy()
    expected[1:] += np.cross(d[:-1], d[1:]) / 12
    assert_allclose(rotation_vectors(d, 1), expected, rtol=1e-15, atol=1e-17)
    assert_array_equal(rotation_vectors(d, 1, coning=False), d)
    # several minor steps: against the written-out recursion (Savage Eq. 33)
    for l in (2, 3):
        d = rng.normal(scale=0.1, size=(4 * l, 3))
        exp = [_savage_phi(d[k * l:(k + 1) * l], d[k * l - 1] if k else np.zeros(3))
               for k in range(4)]
        assert_allclose(rotation_vectors(d, l), exp, rtol=1e-14, atol=1e-17)


def _rotation_vectors_reference(inc, l, coning=True, previous=None):
    """Eqs. 13-19 in plain vectorised form over (..., n_updates, l, 3) arrays: the formulation
    attitude._rotation_vectors computes step by step (it must agree bit for bit, so that
    speeding the loop up changes no result)."""
    lead = inc.shape[:-2]
    d = inc.reshape(*lead, inc.shape[-2] // l, l, 3)
    alpha = d.sum(axis=-2)
    if not coning:
        return alpha
    prev = np.empty_like(inc)
    prev[..., 1:, :] = inc[..., :-1, :]
    prev[..., 0, :] = 0.0 if previous is None else previous
    a = prev.reshape(d.shape) / 6.0
    if l > 1:
        a += np.cumsum(d, axis=-2)
        a -= d
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    dx, dy, dz = d[..., 0], d[..., 1], d[..., 2]
    alpha[..., 0] += 0.5 * (ay * dz - az * dy).sum(axis=-1)
    alpha[..., 1] += 0.5 * (az * dx - ax * dz).sum(axis=-1)
    alpha[..., 2] += 0.5 * (ax * dy - ay * dx).sum(axis=-1)
    return alpha


@pytest.mark.parametrize("minor_steps", [1, 2, 3, 4, 7, 8, 10])
def test_rotation_vectors_equal_the_vectorised_form_bit_for_bit(minor_steps):
    rng = np.random.default_rng(minor_steps)
    for shape in [(minor_steps * 6, 3), (4, 2, minor_steps * 5, 3)]:
        inc = rng.normal(size=shape) * 10.0 ** rng.uniform(-6, 0)
        previous = rng.normal(size=shape[:-2] + (3,))
        for prev in (None, previous):
            for coning in (True, False):
                got = attitude._rotation_vectors(inc, minor_steps, coning, prev)
                ref = _rotation_vectors_reference(inc, minor_steps, coning, prev)
                assert got.shape == ref.shape
                assert_array_equal(got, ref)
                # C-contiguous like the reference: later reductions round by layout
                assert got.flags.c_contiguous
        # and Savage's recursion written out, to rounding
        d = inc.reshape(-1, 3)[:minor_steps * 6]
        exp = [_savage_phi(d[k * minor_steps:(k + 1) * minor_steps],
                           d[k * minor_steps - 1] if k else np.zeros(3)) for k in range(6)]
        assert_allclose(rotation_vectors(d, minor_steps), exp, rtol=1e-13, atol=1e-15)


def test_integrate_crosses_internal_blocks():
    # more updates than one internal block (512): the previous increment carries over
    rng = np.random.default_rng(11)
    d = rng.normal(scale=0.05, size=(2 * 1200, 3))
    q = integrate(d, 2)
    phi = np.array([_savage_phi(d[2 * k:2 * k + 2], d[2 * k - 1] if k else np.zeros(3))
                    for k in range(1200)])
    qq = [IDENTITY]
    for p in Rotation.from_rotvec(phi).as_quat():
        nxt = _qmul(qq[-1], p)
        qq.append(nxt / np.linalg.norm(nxt))
    assert_allclose(_angle_between(np.array(qq), q), 0, atol=1e-13)


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("bad", [
    np.full((4, 3), np.nan), np.full((4, 3), np.inf), np.zeros((4, 2)), np.zeros(3),
    np.zeros((0, 3)), np.zeros((3, 4, 3, 1))])
def test_bad_increments_raise(bad):
    with pytest.raises(ValueError, match="increments"):
        integrate(bad)
    with pytest.raises(ValueError, match="increments"):
        rotation_vectors(bad)


@pytest.mark.parametrize("minor_steps", [0, -1, 1.5, 2.0, True, "2", None])
def test_bad_minor_steps_raise(minor_steps):
    with pytest.raises(ValueError, match="minor_steps"):
        integrate(np.zeros((4, 3)), minor_steps)


def test_samples_not_multiple_of_minor_steps_raise():
    with pytest.raises(ValueError, match="multiple of minor_steps"):
        integrate(np.zeros((10, 3)), 4)
    with pytest.raises(ValueError, match="multiple of minor_steps"):
        rotation_vectors(np.zeros((5, 3)), 2)


@pytest.mark.parametrize("order", [1, 3, -2, 2.0, True, "4"])
def test_bad_order_raise(order):
    with pytest.raises(ValueError, match="order"):
        integrate(np.zeros((4, 3)), order=order)
    with pytest.raises(ValueError, match="order"):
        quaternion_increments(np.zeros(3), order)


@pytest.mark.parametrize("q0", [np.zeros(4), [np.nan, 0, 0, 1], [0, 0, np.inf, 1]])
def test_bad_q0_raise(q0):
    with pytest.raises(ValueError, match="q0"):
        integrate(np.zeros((4, 3)), q0=q0)


@pytest.mark.parametrize("q0", [[0, 0, 1], np.ones((2, 4))])
def test_wrongly_shaped_q0_raise(q0):
    # (numpy's broadcasting error, a ValueError that does not name q0)
    with pytest.raises(ValueError):
        integrate(np.zeros((4, 3)), q0=q0)


# --------------------------------------------------------------------------- prefix products

@pytest.mark.parametrize("n", [1, 2, 3, 5, 16, 17, 50, 99, 1000, 1001])
@pytest.mark.parametrize("lead", [(), (3,), (2, 2)])
def test_prefix_products_equal_sequential_loop(n, lead):
    rng = np.random.default_rng(n)
    # update quaternions near the identity, not exactly unit (the loop renormalises)
    qinc = rng.normal(scale=0.05, size=lead + (n, 4))
    qinc[..., 3] += 1.0
    q0 = Rotation.random(int(np.prod(lead)), random_state=n).as_quat().reshape(lead + (4,))
    out = np.empty(lead + (n + 1, 4))
    attitude._prefix_products(q0, qinc, out)
    expected = np.empty_like(out)
    expected[..., 0, :] = q0
    for k in range(n):
        nxt = _qmul(expected[..., k, :], qinc[..., k, :])
        expected[..., k + 1, :] = nxt / np.linalg.norm(nxt, axis=-1, keepdims=True)
    # both renormalise each product: the grouping changes the rounding only. The blocked form
    # takes ~2 sqrt(n) roundings to any entry (7e-15 at n = 1001), the loop's own rounding walks
    # ~sqrt(n) u (3.5e-15): atol 1e-14 (measured 5e-15)
    assert_allclose(out, expected, rtol=0, atol=1e-14)


def test_prefix_products_general_quaternions():
    # arbitrary (large-rotation) factors too
    rng = np.random.default_rng(12)
    qinc = rng.normal(size=(37, 4))
    out = np.empty((38, 4))
    attitude._prefix_products(IDENTITY, qinc, out)
    acc = IDENTITY.copy()
    for k in range(37):
        acc = _qmul(acc, qinc[k])
        acc /= np.linalg.norm(acc)
        assert_allclose(out[k + 1], acc, atol=1e-14)
