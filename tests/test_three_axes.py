"""gyro_attitude.three_axes: roll / pitch / yaw symmetry, the rotation-angle error, gimbal lock."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from gyro_attitude import attitude, comparison, report, three_axes
from gyro_attitude.sensors import Conventions, ErrorSources, bias_rps, get_gyro
from gyro_attitude.units import DEG, RAD

GYROS = ("MEMS", "FOG", "laser")


def _q(axis, angle_deg):
    v = np.zeros(3)
    v[axis] = angle_deg * DEG
    return attitude.quaternion_increments(v)


def test_rotation_error_of_known_rotations():
    q0 = _q(0, 30.0)
    assert_allclose(three_axes.rotation_error_deg(attitude.IDENTITY, q0), 30.0, rtol=1e-14)
    # q and -q are the same attitude
    assert_allclose(three_axes.rotation_error_deg(attitude.IDENTITY, -q0), 30.0, rtol=1e-14)
    # an error delta on top of any attitude has angle |delta|, whatever the attitude
    base = attitude.quat_multiply(_q(2, 70.0), _q(1, -40.0))
    delta = attitude.quaternion_increments(np.array([1.0, -2.0, 0.5]) * 1e-3)
    got = three_axes.rotation_error_deg(base, attitude.quat_multiply(base, delta))
    # 1e-12 relative: one quaternion product and an arctangent on O(1) numbers
    assert_allclose(got, np.linalg.norm([1.0, -2.0, 0.5]) * 1e-3 * RAD, rtol=1e-10)
    assert_allclose(three_axes.rotation_error_deg(base, base), 0.0, atol=1e-12)


@pytest.mark.parametrize("gyro", GYROS)
def test_pure_single_axis_bias_gives_the_same_error_in_each_excited_channel(gyro):
    """Bias only, on the excited axis only: a rotation about one fixed axis on each side."""
    t = 10.0
    expected = -bias_rps(get_gyro(gyro)) * RAD * t
    finals = []
    for ax in range(3):
        conv = Conventions(disturbed_axes=(ax,))
        # 5 deg/s for 10 s: 50 deg, clear of the pitch singularity
        f, rot = three_axes.excited_final_errors(gyro, [5.0], ax, duration_s=t,
                                                 sources=ErrorSources.only("bias"),
                                                 conventions=conv)
        finals.append(f[0, 0])
        # the whole attitude error is the bias angle about the excited axis
        assert_allclose(rot[0, 0], abs(expected), rtol=1e-9, atol=1e-10)
    # coning is zero for parallel increments and the update exact, so only rounding over 2,500
    # quaternion products of a 50 deg attitude remains: observed 6e-14 deg; 1e-10 deg allowed
    assert_allclose(finals, expected, rtol=0, atol=1e-10)
    assert_allclose(finals[1], finals[0], rtol=0, atol=1e-10)
    assert_allclose(finals[2], finals[0], rtol=0, atol=1e-10)


@pytest.mark.parametrize("gyro", GYROS)
def test_all_axes_disturbed_symmetries(gyro):
    """Same B, S, dK/K on every axis, no noise: the two exact symmetries of the model.

    (T2) A cyclic relabelling roll -> pitch -> yaw is a proper rotation Q; it maps the roll
    run's true and measured rates onto the pitch run's, so the rotation-angle error is the same.
    Mirror: with P the reflection swapping x and z, C' = P C^T P maps the roll run (a, b, b)
    onto the yaw run (b, b, a) and Rz(psi) Ry(theta) Rx(phi) onto Rz(phi) Ry(theta) Rx(psi):
    the roll run's (roll, pitch, yaw) errors are the yaw run's (yaw, pitch, roll) errors.
    """
    c = three_axes.compare_axes(gyro, (10.0, 50.0), ("no_noise",), duration_s=10.0,
                                n_realisations=1)
    rot = c.rotation_deg["no_noise"]
    # rounding only; the smallest error (laser, 2.6e-3 deg) is known to ~1e-14 deg absolute
    assert_allclose(rot[:, 1], rot[:, 0], rtol=1e-9)
    assert_allclose(rot[:, 2], rot[:, 0], rtol=1e-9)
    f = c.final_deg["no_noise"][0]
    assert_allclose(f[:, 2], f[:, 0], rtol=0, atol=1e-10)     # observed <= 3e-14 deg
    # and, first order, every channel follows the roll closed form (T3): to 1e-3 when the
    # errors are small (FOG, laser: B / omega <= 5e-5); the MEMS bias is a tenth of the rate,
    # so second order shows (observed 2.2 % on roll / yaw), and its pitch run at 10 deg/s ends
    # past 90 deg pitch, where the channels couple (observed 33 %)
    expected = np.broadcast_to(c.expected_deg["no_noise"][:, None], f.shape)
    tol = np.array([[0.03, 0.35, 0.03], [0.03, 0.03, 0.03]]) if gyro == "MEMS" else 1e-3
    assert np.all(np.abs(np.abs(f) / expected - 1) <= tol)


def test_quaternions_match_the_euler_angles_of_simulate():
    prof = three_axes.axis_profile([10.0, -30.0], 2, 2.0)
    qr = three_axes.quaternion_run("MEMS", prof, 10.0, seed=4)
    assert qr.q_clean.shape == qr.q_disturbed.shape == (2, 501, 4)
    # recomputed from measured_dps (rad -> deg -> rad): differs from simulate's own only by
    # rounding of the increments, far below 1e-9 deg
    assert_allclose(attitude.quat_to_euler(qr.q_clean) * RAD, qr.run.clean_deg, atol=1e-9)
    assert_allclose(attitude.quat_to_euler(qr.q_disturbed) * RAD, qr.run.disturbed_deg,
                    atol=1e-9)


def test_gimbal_lock_blows_up_euler_not_rotation_angle():
    st = three_axes.gimbal_study("laser", (9.0, 10.0), seed=2)
    e = st.pitch.run.error_deg
    rot = st.pitch.rotation_error_deg
    assert_allclose(st.pitch.run.clean_deg[:, -1, 1], [90.0, 80.0], atol=1e-6)
    # laser errors are ~5e-4 deg: a roll or yaw error above 90 deg can only be the Euler
    # singularity, while the rotation angle stays small and changes by < 1e-5 deg per update
    assert np.all(np.abs(e[..., 0]).max(axis=-1) > 90.0)
    assert np.all(np.abs(e[..., 2]).max(axis=-1) > 90.0)
    assert np.all(rot.max(axis=-1) < 1e-3)
    assert np.all(np.abs(np.diff(rot, axis=-1)).max(axis=-1) < 1e-5)
    rows = {r["quantity"]: r["value"] for r in three_axes.gimbal_rows({"laser": st})}
    assert rows["three_axes.gimbal.laser.pitch10dps.max_abs_roll_error"] > 90.0
    assert_allclose(rows["three_axes.gimbal.laser.pitch9dps.clean_final_pitch"], 90.0,
                    atol=1e-6)


def test_compare_axes_noise_levels_and_reproducibility():
    kw = dict(rates_dps=(10.0,), sources=("bias", "noise"), duration_s=1.0, n_realisations=6,
              seed=3, chunk_size=4)
    a = three_axes.compare_axes("laser", **kw)
    b = three_axes.compare_axes("laser", **kw)
    assert a.final_deg["noise"].shape == (6, 1, 3)
    assert a.final_deg["bias"].shape == (1, 1, 3)
    assert a.final_deg["noise"].tobytes() == b.final_deg["noise"].tobytes()
    assert "noise" not in a.rotation_deg and "bias" in a.rotation_deg
    # level of a deterministic source set is |final|; of a noisy one the rms
    assert_array_equal(a.level_deg("bias"), np.abs(a.final_deg["bias"][0]))
    assert_allclose(a.level_deg("noise"), np.sqrt((a.final_deg["noise"] ** 2).mean(axis=0)),
                    rtol=1e-15)
    assert np.all(a.ratio("noise") >= 1.0)


def _fake(name, levels):
    lv = np.asarray(levels, dtype=float)[None, :, :]
    return three_axes.AxisComparison(name, np.array([10.0, 50.0]), {"all": lv}, {},
                                     {"all": np.ones(2)}, dict(duration_s=10.0))


def test_max_ratio_is_the_largest_over_gyros():
    comps = {"A": _fake("A", [[1.0, 1.2, 1.0], [1.0, 1.0, 5.0]]),
             "B": _fake("B", [[-2.0, 1.0, 1.5], [1.0, 1.0, 1.0]])}
    value, who = three_axes.max_ratio(comps, "all", 10.0)
    assert (value, who) == (2.0, "B")
    assert three_axes.max_ratio(comps, "all", 50.0) == (5.0, "A")
    with pytest.raises(ValueError, match="rate_dps"):
        three_axes.max_ratio(comps, "all", 20.0)


def test_rows_feed_the_comparison_table(tmp_path):
    comps = {g: three_axes.compare_axes(g, (10.0,), ("bias", "all"), duration_s=0.4,
                                        n_realisations=3) for g in ("FOG", "laser")}
    rows = three_axes.axes_rows(comps)
    path = report.write_rows(tmp_path / "three_axes.csv", rows)
    values = {r["quantity"]: r["value"] for r in report.read_rows(path)}
    expected = max(comps[g].ratio("all")[0] for g in comps)
    assert_allclose(values["three_axes.max_ratio"], expected, rtol=1e-9)  # 10 digits in CSV
    for g in ("fog", "laser"):
        for a in ("roll", "pitch", "yaw"):
            assert f"three_axes.{g}.all.10dps.{a}" in values
            assert f"three_axes.{g}.all.10dps.{a}.rms" in values
    # comparison.claim_verdicts reads three_axes.max_ratio (other claims fed dummy numbers)
    dummy = {k: 1.0 for k in ("fig05.mems.bias", "fig06.fog.bias", "fig07.laser.bias",
                              "fig05.mems.noise.sigma_closed_form",
                              "fig06.fog.noise.sigma_closed_form",
                              "fig07.laser.noise.sigma_closed_form", "fig03.mems.deviation_std",
                              "fig03.fog.deviation_std", "fig03.laser.deviation_std",
                              "fig12.fog.total.p50", "fig13.laser.total.p50")}
    status, note = comparison.claim_verdicts({**dummy, **values})["claim.three_axes"]
    assert status == ("holds" if values["three_axes.max_ratio"] <= 1.5 else
                      "partly" if values["three_axes.max_ratio"] <= 3 else "does not hold")
    text = three_axes.three_axes_markdown(rows, ["FOG", "laser"])
    assert f"{values['three_axes.max_ratio']:.3g}" in text


@pytest.mark.parametrize("call", [
    lambda: three_axes.axis_profile([10.0], 3, 1.0),
    lambda: three_axes.axis_profile([10.0], True, 1.0),
    lambda: three_axes.axis_profile([np.nan], 0, 1.0),
    lambda: three_axes.axis_profile([], 0, 1.0),
    lambda: three_axes.compare_axes("FOG", (10.0,), ("bias", "wind"), duration_s=0.1),
    lambda: three_axes.compare_axes("FOG", (10.0,), (), duration_s=0.1),
    lambda: three_axes.compare_axes("FOG", (10.0,), ("noise",), duration_s=0.1,
                                    n_realisations=0),
    lambda: three_axes.rotation_error_deg(np.zeros(3), np.zeros(4)),
    lambda: three_axes.gimbal_study("FOG", (9.0,), duration_s=-1.0),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_figures_have_labelled_axes():
    from gyro_attitude.plotting import plt
    comps = {"laser": three_axes.compare_axes("laser", (10.0,), ("bias", "noise", "all"),
                                              duration_s=0.4, n_realisations=3)}
    fig = three_axes.plot_axes_comparison(comps, ("bias", "noise", "all"), title="t")
    assert len(fig.axes) == 2                         # one rate row + the relative row
    assert fig.axes[0].get_yscale() == "log" and "[deg]" in fig.axes[0].get_ylabel()
    plt.close(fig)
    fig = three_axes.plot_gimbal_lock({"laser": three_axes.gimbal_study("laser", (10.0,),
                                                                        duration_s=1.0)})
    assert len(fig.axes) == 2                         # pitch row + one gyro row
    assert fig.axes[1].get_yscale() == "log"
    assert all("[" in ax.get_ylabel() for ax in fig.axes)
    assert fig.axes[-1].get_xlabel() == "time [s]"
    plt.close(fig)


def test_histories_show_the_pitch_fold_while_rotation_error_is_shared():
    h = three_axes.axis_histories("MEMS", 10.0, duration_s=10.0)
    assert h.excited_deg.shape == h.rotation_deg.shape == (3, 2501)
    # (T2) at every time: the three runs have the same rotation-angle error (rounding only)
    assert_allclose(h.rotation_deg[1:], np.broadcast_to(h.rotation_deg[0], (2, 2501)),
                    rtol=1e-9, atol=1e-12)             # observed 2e-14 deg
    # the last sample is the final error of compare_axes' noise-free run
    c = three_axes.compare_axes("MEMS", (10.0,), ("no_noise",), n_realisations=1)
    assert_allclose(h.excited_deg[:, -1], c.final_deg["no_noise"][0, 0], rtol=0, atol=1e-12)
    assert_allclose(h.ratio_at(10.0), c.ratio("no_noise")[0], rtol=1e-12)
    # at 8 s (80 deg clean pitch) the disturbed Euler pitch is near its fold at 90 deg: the
    # pitch-channel error collapses (observed ratio 17) though the attitude error does not
    assert h.ratio_at(8.0) > 5.0
    assert h.ratio_at(2.0) < 1.1                      # small errors: the channels agree
    rows = {r["quantity"]: r["value"] for r in three_axes.history_rows({"MEMS": h}, (2.0, 8.0))}
    assert set(rows) == {"three_axes.history.mems.10dps.ratio_2s",
                         "three_axes.history.mems.10dps.ratio_8s"}
