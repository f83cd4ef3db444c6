"""Rules of the recording reader and of the characterisation pinned by value where a held-out
mutation sample survived: the turn detector's spread floor, a NaN stretch across a chunk
boundary, the time-unit inference's rate edge, a saturated run's length edge, the slope window's
padding, and the interval's confidence level.

References: closed forms worked here by hand (the floor's height, the edges' values), numpy
written in the test (the weighted slope over a half-decade either side), scipy.stats' normal
quantile.
"""

import math
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.special import digamma, polygamma
from scipy.stats import norm

from gyro_attitude.recording import open_recording
from gyro_attitude.recording import time_checks, value_checks
from gyro_attitude.units import DEG


def test_turn_spread_floor_is_the_white_noise_value_times_the_window():
    # block sums all zero but one block turned by a = 2 deg: the robust spread is 0, so the
    # spread is the floor, floor_per_sample * sqrt(1.5 w block) (w = 1 here, block = 4); the
    # turn is found just when a > TURN_SIGMAS * floor * sqrt(6)
    a, block = 2.0, 4
    sums = np.zeros(256)
    sums[100] = a
    edge = a / (value_checks.TURN_SIGMAS * math.sqrt(1.5 * block))
    found = value_checks.find_turns(sums, block, 0.98 * edge, DEG)
    assert found and found[0][1:] == (100, 101)
    assert_allclose(found[0][0] / DEG, a)
    assert value_checks.find_turns(sums, block, 1.02 * edge, DEG) == []


def test_nan_stretch_across_a_chunk_boundary_is_one_stretch(tmp_path):
    x = 0.01 * np.random.default_rng(2).standard_normal((1000, 3))
    x[95:106, 1] = np.nan                   # samples 95..105 across the chunk edge at 100
    path = tmp_path / "r.npy"
    np.save(path, x)
    rec = open_recording(path, unit="deg/s", rate_hz=100.0, split_at_gaps=True,
                         chunk_samples=100)
    nans = [i for i in rec.issues if i.kind == "nan"]
    assert [(i.column, i.start, i.stop) for i in nans] == [(rec.axes[1], 95, 106)]
    assert [(s.start, s.n_samples) for s in rec.segments] == [(0, 95), (106, 894)]


def test_time_unit_inference_rate_edges():
    # integer stamps 200 apart: 5 Hz in ms (the range's lower edge, in it) and 5000 Hz in us
    # (its upper edge, out of it): only ms fits
    t = np.arange(0, 20000, 200, dtype=np.int64)
    unit, reason = time_checks._infer_time_unit(t, "log.csv", "t")
    assert unit == "ms" and "5 Hz in ms" in reason
    assert time_checks.TIME_RATE_RANGE_HZ == (5.0, 5000.0)


def test_saturated_run_length_edge(tmp_path):
    # a run of exactly SATURATION_MIN_RUN samples at the extreme is reported, one shorter is not
    from gyro_attitude.recording.sources import npy_source
    n_run = value_checks.SATURATION_MIN_RUN
    for length, reported in ((n_run, True), (n_run - 1, False)):
        x = 0.01 * np.random.default_rng(1).standard_normal((2000, 1))
        x[500:500 + length, 0] = 1.0
        path = tmp_path / f"r{length}.npy"
        np.save(path, x)
        src = npy_source(str(path), None, 500)
        seg = value_checks.Segment(0, 1)
        for _, chunk in src.factory():
            seg.add(chunk)
        issues, _ = value_checks.segment_issues(src, seg, 100.0, "deg/s")
        got = [(i.kind, i.start, i.stop) for i in issues]
        assert got == ([("saturated", 500, 500 + length)] if reported else [])


def _curve(taus, adev, edf):
    from gyro_attitude.adev.curve import AdevCurve
    return AdevCurve(taus_s=taus, adev_dps=adev, edf=edf, ci_low_dps=adev, ci_high_dps=adev,
                     ci=0.68, alpha=np.zeros(taus.size, int), n_samples=10 ** 7, fs_hz=100.0)


def test_local_slope_window_holds_both_half_decade_ends():
    # taus on a grid of exactly 10 per decade: the local slope at each tau is the weighted fit
    # over the taus within a factor sqrt(10) either side, both ends included (five grid points
    # either side, whichever way the products round)
    from gyro_attitude.adev.fit import local_slopes
    taus = 10.0 ** (np.arange(-20, 21) / 10.0)
    m = taus * 100.0
    rng = np.random.default_rng(4)
    adev = 0.04 / np.sqrt(taus) * np.exp(0.05 * rng.standard_normal(taus.size))
    edf = np.maximum(1e6 / m, 5.0)
    got = local_slopes(_curve(taus, adev, edf))
    sd = np.sqrt(polygamma(1, edf / 2))
    y = np.log(adev) - 0.25 * (digamma(edf / 2) - np.log(edf / 2)) * 2
    for i in range(5, taus.size - 5):
        sel = slice(i - 5, i + 6)
        x, w = np.log(taus[sel]), 1 / sd[sel] ** 2
        xb = np.sum(w * x) / w.sum()
        ref = np.sum(w * (x - xb) * y[sel]) / np.sum(w * (x - xb) ** 2)
        assert_allclose(got[i], ref, rtol=1e-9, err_msg=f"tau {taus[i]:g} s")


def test_characterise_interval_level_is_ndtri_half_plus_half_ci():
    # a mutation that once passed every test: ndtri(0.5 + ci / 2.2) in place of / 2
    from gyro_attitude.adev.characterise import characterise
    rate = np.random.default_rng(0).normal(0.0, 0.01, 100_000)
    c = characterise(rate, fs_hz=100.0, ci=0.95, progress=False)
    r = c.axes[0].fit["angle_random_walk"]
    z = norm.ppf(0.975)
    assert_allclose([r.low, r.high], [r.value * math.exp(-z * r.rel_sigma),
                                      r.value * math.exp(z * r.rel_sigma)], rtol=1e-12)
    n = c.axes[0].model.terms["angle_random_walk"][0]
    assert_allclose([n.low, n.high], [n.value * math.exp(-z * n.rel),
                                      n.value * math.exp(z * n.rel)], rtol=1e-12)


def test_unreadable_csv_messages_are_the_projects(tmp_path):
    # a header with no data, an empty file, a ragged text: the project's words, no "None", no
    # pandas tokenizer text
    cases = (("gx_dps,gy_dps,gz_dps\n", "holds a header line (gx_dps, gy_dps, gz_dps) and no "
              "row of data"),
             ("", "is empty (no header line, no data)"),
             ("a,b\n1,2\n3,4,5,6\n", "a row has more fields than the header (line 3 of the "
              "file)"),
             ("x,y\n1,2\n", r"fewer than three numeric columns \(columns"))
    for k, (text, message) in enumerate(cases):
        path = tmp_path / f"f{k}.csv"
        path.write_text(text)
        with pytest.raises(ValueError, match=message if k == 3 else re.escape(message)) as info:
            open_recording(path, rate_hz=100.0)
        assert "None" not in str(info.value) and "tokeniz" not in str(info.value)


def test_segments_combined_by_edf(tmp_path):
    # a gap (NaN) splits the record in two: both segments are characterised and their Allan
    # variances combined per tau, AVAR = sum_k e_k AVAR_k / sum_k e_k (e_k each one's
    # white-noise edf), checked against the two segments characterised apart; nothing is lost
    from gyro_attitude.adev.characterise import characterise
    from gyro_attitude.adev.curve import greenhall_edf
    x = 0.01 * np.random.default_rng(2).standard_normal((40_000, 1))
    x[24_000:24_010] = np.nan
    path = tmp_path / "r.npy"
    np.save(path, x)
    rec = open_recording(path, unit="rad/s", rate_hz=100.0, split_at_gaps=True)
    c = characterise(rec, progress=False)
    assert c.n_samples == 39_990
    one = characterise(x[:24_000], 100.0, progress=False)
    two = characterise(x[24_010:], 100.0, progress=False)
    t = c.axes[0].curve.taus_s
    for i in (0, 10, 20):
        tau = t[i]
        parts = []
        for part, n in ((one, 24_000), (two, 15_990)):
            j = np.flatnonzero(np.isclose(part.axes[0].curve.taus_s, tau))
            if j.size:
                m = int(round(tau * 100.0))
                parts.append((greenhall_edf(0, m, n + 1), part.axes[0].curve.adev_dps[j[0]]))
        e = np.array([p[0] for p in parts])
        avar = np.array([p[1] for p in parts]) ** 2
        assert_allclose(c.axes[0].curve.adev_dps[i], math.sqrt(np.sum(e * avar) / e.sum()),
                        rtol=1e-12, err_msg=f"tau {tau:g} s")
    assert_allclose(c.axes[0].mean_dps, np.degrees(np.nanmean(x)), rtol=1e-10)
