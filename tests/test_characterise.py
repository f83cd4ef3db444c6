"""Tests of adev.characterise and report.characterise (adev.streaming has its own file).

References: closed forms worked by hand (a rate ramp, a quantised angle, white noise), and recordings drawn two ways with known terms: the
library's own sensor model, and a plain numpy generator written here that shares no code with it
(white rate noise, a random walk, and Kasdin & Walter's power-law filter for the flicker).
"""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gyro_attitude.adev.characterise import characterise
from gyro_attitude.adev.terms import TERMS
from gyro_attitude.units import DEG

FS = 100.0


# --------------------------------------------------------------------------- generators

def _white_rrw_flicker(rng, n, fs, n_dps=0.0, k_dps=0.0, b_dps=0.0, bias_dps=0.0):
    """Rate noise, rad/s, plain numpy: white (N), random walk (K), flicker by Kasdin & Walter's
    filter h_k = h_{k-1} (k - 1/2) / k (frequency PSD ~ 1/f: h_-1 = qd / pi, so the flat ADEV is
    sqrt(2 ln 2 / pi) sqrt(qd) and IEEE 952's B = sqrt(qd))."""
    y = np.full(n, bias_dps)
    if n_dps:
        y += n_dps * math.sqrt(fs) * rng.standard_normal(n)
    if k_dps:
        y += k_dps / math.sqrt(fs) * np.cumsum(rng.standard_normal(n))
    if b_dps:
        h = np.ones(n)
        k = np.arange(1, n)
        h[1:] = np.cumprod((k - 0.5) / k)
        w = np.zeros(2 * n)
        w[:n] = b_dps * rng.standard_normal(n)
        hh = np.zeros(2 * n)
        hh[:n] = h
        y += np.fft.irfft(np.fft.rfft(w) * np.fft.rfft(hh), 2 * n)[:n]
    return y * DEG


def _within(r, truth):
    return r.resolved and r.low <= truth <= r.high


# --------------------------------------------------------------------------- the readings

def test_white_noise_gives_n_and_nothing_else():
    # white rate noise of per-sample std s: N = s / sqrt(fs); the mean's standard error is
    # N / sqrt(T) = s / sqrt(n)
    rng = np.random.default_rng(5)
    n = 200_000
    y = _white_rrw_flicker(rng, n, FS, n_dps=0.01, bias_dps=0.5)
    c = characterise(y[:, None], FS, progress=False)
    a = c.axes[0]
    assert _within(a.fit["angle_random_walk"], 0.01)
    assert _within(a.slope["angle_random_walk"], 0.01)
    for t in ("quantization", "rate_random_walk", "rate_ramp", "bias_instability"):
        assert not a.fit[t].resolved and math.isnan(a.fit[t].value)
        assert a.fit[t].upper_bound > 0
    assert_allclose(a.mean_se_dps, 0.01 * math.sqrt(FS) / math.sqrt(n), rtol=0.02)
    assert_allclose(a.mean_se_white_dps, 0.01 * math.sqrt(FS) / math.sqrt(n), rtol=0.02)
    assert abs(a.mean_dps - 0.5) < 3 * a.mean_se_dps
    assert a.disagreements == ()


def test_quantised_angle_gives_q():
    # an output whose angle is quantised (the rate in steps of 0.05 deg/s, the remainder carried
    # from sample to sample, as a rate-integrating part counts). The true rate is a bias plus a
    # uniform rate noise one step wide per sample, so each angle error frac(S_k) (S the angle in
    # steps) is uniform and independent of every other and of the noise: the output's Allan
    # variance is exactly N^2 / tau + 3 Q^2 / tau^2 with
    #   Q = 0.05 deg/s x 0.01 s / sqrt(12) = 1.4434e-4 deg   (white angle error of variance q^2/12)
    #   N = 0.05 / sqrt(12 x 100) = 1.4434e-3 (deg/s)/sqrt(Hz) (the uniform rate noise)
    rng = np.random.default_rng(6)
    n = 100_000
    step = 0.05
    # the true angle in steps, S_0 uniform; each sample adds the bias and one uniform step
    angle_steps = rng.uniform() + np.concatenate(
        [[0.0], np.cumsum(0.4123 / step + rng.uniform(size=n))])
    out_dps = np.diff(np.floor(angle_steps)) * step
    assert np.allclose(out_dps / step, np.round(out_dps / step))
    c = characterise(out_dps * DEG, FS, progress=False)
    expected_q = step / FS / math.sqrt(12.0)
    expected_n = step / math.sqrt(12.0 * FS)
    assert_allclose([expected_q, expected_n], [1.4434e-4, 1.4434e-3], rtol=1e-4)
    assert _within(c.axes[0].fit["quantization"], expected_q)
    assert _within(c.axes[0].fit["angle_random_walk"], expected_n)
    assert c.axes[0].slope["quantization"].resolved


def test_rate_ramp_and_drift_hand_worked():
    # y = a t + white noise: the fit gives R = a; the second half's mean exceeds the first's
    # by a T / 2 (T = n / fs)
    rng = np.random.default_rng(7)
    n, a = 100_000, 2e-5
    t = np.arange(n) / FS
    y = (a * t + 0.002 * math.sqrt(FS) * rng.standard_normal(n)) * DEG
    c = characterise(y, FS, progress=False)
    ax = c.axes[0]
    assert _within(ax.fit["rate_ramp"], a)
    # the ramp is deterministic: its ADEV scatters only by the white noise's share, far less
    # than the interval (whose edf assumes a random walk, the lowest type Greenhall's edf
    # admits). 5 %: the white noise's ADEV is 3.6 % of the ramp's at the longest tau (250 s) and
    # equals it at 27 s, so the points that carry R scatter by a few per cent (this seed: 2.9 %);
    # the shape tau^2 / 3 instead of tau^2 / 2 would read R 22 % off
    assert_allclose(ax.fit["rate_ramp"].value, a, rtol=0.05)
    assert_allclose(ax.drift_dps, a * (n / FS) / 2.0, rtol=0.05)


def test_library_model_terms_recovered():
    # the library's own sensor model: white noise, flicker bias instability and rate random walk
    from gyro_attitude.static_record import record_conventions, stationary_output
    from gyro_attitude.experiment import SimOptions
    from gyro_attitude.sensors import GyroSpec
    # N / sqrt(tau) meets the floor 0.664 B at 14 s, the floor meets K sqrt(tau / 3) at 530 s
    spec = GyroSpec(name="bench", range_dps=300.0, scale_factor_mV_per_dps=0.0,
                    bandwidth_Hz=40.0, noise_density_dps_per_rtHz=5e-4, bias_pct_span=0.0,
                    scale_factor_error_pct=0.0, accel_sensitivity_dps_per_g=0.0,
                    bias_dps=0.1, bias_instability_dps=2e-4,
                    rate_random_walk_dps_per_rts=1e-5)
    duration = 4 * 3600.0
    opts = SimOptions(fs_hz=20.0)
    opts = opts.replace(conventions=record_conventions(spec, opts.conventions, duration))
    y = stationary_output(spec, duration, options=opts, rng=3) * DEG
    c = characterise(y, 20.0, progress=False)
    a = c.axes[0]
    assert _within(a.fit["angle_random_walk"], 5e-4)
    assert _within(a.fit["bias_instability"], 2e-4)
    assert _within(a.fit["rate_random_walk"], 1e-5)


def test_coverage_independent_generator():
    # white noise + random walk drawn by plain numpy, eight seeds: count how often each fitted
    # interval (68.3 %) holds the truth (the bound on the std is conservative, so at least
    # the stated level is expected; 5 of 8 is the floor that still fails a biased reading;
    # scripts/characterise_coverage.py counts over many more seeds)
    hits = {"angle_random_walk": 0, "rate_random_walk": 0}
    for seed in range(8):
        rng = np.random.default_rng(100 + seed)
        y = _white_rrw_flicker(rng, 20_000, 10.0, n_dps=0.01, k_dps=5e-4)
        a = characterise(y, 10.0, progress=False).axes[0]
        hits["angle_random_walk"] += _within(a.fit["angle_random_walk"], 0.01)
        hits["rate_random_walk"] += _within(a.fit["rate_random_walk"], 5e-4)
    assert hits["angle_random_walk"] >= 5, hits
    assert hits["rate_random_walk"] >= 5, hits


def test_flicker_from_kasdin_filter():
    # plain numpy Kasdin flicker (B = 1e-3 deg/s) over white noise: the fit's B holds it. The
    # window starts at 10 samples: below, the discrete filter's ADEV is not yet flat (20 % above
    # the floor at one sample, measured over 8 seeds of this generator; within 1.5 % from 1 s)
    rng = np.random.default_rng(8)
    y = _white_rrw_flicker(rng, 2 ** 17, 10.0, n_dps=2e-4, b_dps=1e-3)
    a = characterise(y, 10.0, fit_window_s=(1.0, 1e4), progress=False).axes[0]
    assert _within(a.fit["bias_instability"], 1e-3)
    assert_allclose(a.allan_min_dps / a.bias_ieee952_dps, 0.6643, rtol=1e-3)


def test_errors_name_the_parameter():
    y = np.zeros(1000)
    with pytest.raises(ValueError, match="fs_hz"):
        characterise(y)
    with pytest.raises(ValueError, match="fit_window_s"):
        characterise(np.random.default_rng(0).standard_normal(1000), 10.0,
                     fit_window_s=(5.0, 1.0), progress=False)


def test_window_from_the_bandwidth_given():
    # white noise at 100 Hz, the window set above a 10 Hz single pole: from the first tau at
    # or above 1.19966 s (fit_window.bandwidth_window), named as such; not with fit_window_s
    from gyro_attitude.adev.fit_window import bandwidth_window
    rate = 0.01 * math.sqrt(FS) * np.random.default_rng(3).standard_normal(60_000)
    c = characterise(rate, FS, bandwidth_hz=10.0, progress=False)
    a = c.axes[0]
    taus = a.curve.taus_s
    start = taus[taus >= 1.19966][0]
    assert a.window.source == "bandwidth" and a.window.window_s == (start, taus[-1])
    assert a.window.window_s == bandwidth_window(taus, 10.0).window_s
    assert a.fit_tau_range_s[0] >= start
    found = characterise(rate, FS, progress=False).axes[0]
    assert found.window.source == "data" and found.window.window_s[0] < start
    with pytest.raises(ValueError, match=r"^bandwidth_hz: not with fit_window_s"):
        characterise(rate, FS, bandwidth_hz=10.0, fit_window_s=(0.1, 10.0), progress=False)
    with pytest.raises(ValueError, match=r"^bandwidth_hz: must be a finite number > 0"):
        characterise(rate, FS, bandwidth_hz=-1.0, progress=False)


# --------------------------------------------------------------------------- the outputs

def test_outputs_and_datasheet_the_budget_reads(tmp_path):
    from gyro_attitude.report import characterise as report
    rng = np.random.default_rng(9)
    y = np.stack([_white_rrw_flicker(rng, 50_000, FS, n_dps=0.01, bias_dps=b)
                  for b in (0.3, -0.2)], axis=1)
    c = characterise(y, FS, axes=("x", "y"), progress=False)
    paths = report.write_outputs(c, tmp_path, "bench", "bench.npy", given={"range": "250 deg/s"})
    sheet = json.loads(paths["y"]["datasheet"].read_text())
    assert sheet["range"] == "250 deg/s"
    assert sheet["bias"].endswith("deg/s") and not sheet["bias"].startswith("-")
    assert "not measured" in sheet["note"] and "left out of the budget" in sheet["note"]
    assert "bench.npy" in sheet["source"] and "axis y" in sheet["source"]
    assert "rate_random_walk" not in sheet            # not resolved: not a number
    # the estimates are objects with their interval (value, "estimate", interval, level); read
    # as this datasheet.py reads them (report.readable: reduced to their values until it knows
    # the "estimate" kind), the accepted model's N
    from gyro_attitude.datasheet import read_datasheet
    assert sheet["noise_density"]["statistic"] == "estimate"
    spec = read_datasheet(report.readable(sheet))[0]
    assert_allclose(spec.noise_density_dps_per_rtHz,
                    c.axes[1].model.terms["angle_random_walk"][0].value, rtol=1e-5)
    assert_allclose(spec.bias_dps, 0.2, atol=5 * c.axes[1].mean_se_dps)
    assert spec.scale_factor_error_pct == 0.0
    text = report.summary_text(c)
    assert "rate random walk K" in text and "not resolved, below" in text
    for kind in ("figure", "svg", "adev", "terms"):
        assert paths["x"][kind].is_file()
    rows = report.term_rows(c, c.axes[0])
    assert {r["quantity"] for r in rows} >= set(TERMS)


def _script():
    """scripts/characterise.py, loaded as the command line runs it."""
    import importlib.util
    from pathlib import Path
    spec = importlib.util.spec_from_file_location(
        "characterise_script", Path(__file__).resolve().parents[1] / "scripts" / "characterise.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script


def test_script_on_a_csv(tmp_path, capsys):
    # the command as a user runs it: a CSV in deg/s with a header and no time column
    script = _script()
    rng = np.random.default_rng(10)
    rate = 0.3 + 0.01 * math.sqrt(FS) * rng.standard_normal((30_000, 3))
    csv = tmp_path / "bench log.csv"
    np.savetxt(csv, rate, delimiter=",", header="gyro_x_dps,gyro_y_dps,gyro_z_dps",
               comments="")
    out = tmp_path / "out"
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(out),
                        "--range", "300 deg/s"]) == 0
    printed = capsys.readouterr().out
    assert "make budget GYRO=" in printed and "angle random walk N" in printed
    sheet = json.loads((out / "results" / "bench_log-gyro_z_dps.json").read_text())
    assert sheet["range"] == "300 deg/s" and "bench log.csv" in sheet["source"]
    # a bad option leaves nothing behind
    bad = tmp_path / "bad"
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(bad),
                        "--range", "300 deg"]) == 2
    assert "range" in capsys.readouterr().err
    assert not bad.exists()


def test_script_fit_window_from_the_bandwidth(tmp_path, capsys):
    # --fit-window bandwidth takes --bandwidth (a printed value with its unit), or says which
    # flag it needs
    script = _script()
    rate = 0.01 * math.sqrt(FS) * np.random.default_rng(11).standard_normal((30_000, 1))
    csv = tmp_path / "log.csv"
    np.savetxt(csv, rate, delimiter=",", header="gyro_x_dps", comments="")
    out = tmp_path / "out"
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(out),
                        "--fit-window", "bandwidth"]) == 2
    err = capsys.readouterr().err
    assert "--fit-window bandwidth: needs --bandwidth" in err and not out.exists()
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(out),
                        "--fit-window", "bandwidth", "--bandwidth", "10 deg"]) == 2
    assert capsys.readouterr().err.startswith("characterise: --bandwidth: ")
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(out), "--columns",
                        "gyro_x_dps", "--fit-window", "bandwidth", "--bandwidth", "10 Hz"]) == 0
    printed = capsys.readouterr().out
    assert "single-pole filter at the 10 Hz bandwidth given" in printed
    sheet = json.loads((out / "results" / "log-gyro_x_dps.json").read_text())
    assert sheet["bandwidth"] == "10 Hz"


def test_script_reads_the_accelerometer_columns_its_names_show(tmp_path, capsys):
    # gyro and accelerometer columns as the ADIS16405 logs name them; with no flag but the rate,
    # the imu.yaml carries both noise densities: white noise of sd s at 100 Hz is a density of
    # s / sqrt(100) (per sqrt(Hz)); the accelerometer's in g becomes m/s^2 by g0 = 9.80665
    import yaml
    script = _script()
    rng = np.random.default_rng(12)
    n = 40_000
    gyro = 0.1 * rng.standard_normal((n, 3))                 # deg/s: N = 0.01 (deg/s)/sqrt(Hz)
    acc = 0.002 * rng.standard_normal((n, 3)) + [0.0, 0.0, 1.0]   # g: 2e-4 g/sqrt(Hz)
    csv = tmp_path / "imu.csv"
    np.savetxt(csv, np.hstack([gyro, acc]), delimiter=",", comments="",
               header="gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_g,accel_y_g,accel_z_g")
    out = tmp_path / "out"
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "accelerometer columns accel_x_g, accel_y_g, accel_z_g in g, from their names" in err
    d = yaml.safe_load((out / "results" / "imu-imu.yaml").read_text())
    # the largest of three axes' readings, each within a few % of the drawn value (40,000 samples)
    assert_allclose(d["gyroscope_noise_density"], 0.01 * DEG, rtol=0.05)
    assert_allclose(d["accelerometer_noise_density"], 2e-4 * 9.80665, rtol=0.05)
    # --no-accel reads the gyros only; a unit the names contradict is refused, naming the flag
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(tmp_path / "g"),
                        "--no-accel"]) == 0
    d = yaml.safe_load((tmp_path / "g" / "results" / "imu-imu.yaml").read_text())
    assert "accelerometer_noise_density" not in d
    assert script.main([str(csv), "--rate-hz", "100", "--out", str(tmp_path / "b"),
                        "--accel-unit", "m/s^2"]) == 2
    assert "--accel-unit: m/s^2 given, but the column names" in capsys.readouterr().err


# --------------------------------------------------------------------------- the fit's goodness

def test_fit_quality_chi_square_hand_worked():
    # three points of edf 2 (ln AVAR_hat of a chi-square with 2 dof: offset psi(1) - ln 1 =
    # -0.5772157, sd sqrt(psi'(1)) = pi / sqrt(6) = 1.2825498); the model equals each measured
    # ADEV times exp(d / 2) with d = (0, 1, -2) in ln AVAR, so the residuals are
    # (0.5772157 - d) / 1.2825498 = (0.4500532, -0.3296436, 2.0094468) and, with one fitted
    # coefficient (2 dof), chi2 = 0.2025479 + 0.1086649 + 4.0378765 = 4.3490893, per dof 2.1745446
    from gyro_attitude.adev.characterise import fit_quality
    from gyro_attitude.adev.curve import AdevCurve
    taus = np.array([1.0, 2.0, 4.0])
    adev = np.array([1.0, 0.5, 0.25])
    d = np.array([0.0, 1.0, -2.0])
    curve = AdevCurve(taus_s=taus, adev_dps=adev, edf=np.full(3, 2.0), ci_low_dps=adev * 0.8,
                      ci_high_dps=adev * 1.5, ci=0.683, alpha=np.zeros(3, int), n_samples=100,
                      fs_hz=1.0)
    model = adev * np.exp(d / 2.0)
    q = fit_quality(curve, model, (1.0, 4.0), 1)
    assert_allclose(q.residuals, [0.4500532, -0.3296436, 2.0094468], rtol=1e-6)
    assert_allclose([q.chi2, q.chi2_per_dof], [4.3490893, 2.1745446], rtol=1e-6)
    assert q.dof == 2 and q.n_points == 3
    # exp(1/2) = 1.65 > 1.5 and exp(-1) = 0.37 < 0.8: two of three outside
    assert q.n_outside == 2
    assert q.describes                                  # 2.17 <= 4
    assert not fit_quality(curve, model, (1.0, 4.0), 1, max_chi2_per_dof=2.0).describes
    # the window: the last point alone is left out
    q2 = fit_quality(curve, model, (1.0, 2.0), 1)
    assert_allclose(q2.chi2, 0.2025479 + 0.1086649, rtol=1e-6)


def test_model_terms_fit_describes_the_curve():
    # a record whose terms are the model's: the fit describes the curve (chi2/dof near 1), and
    # so does the accepted noise model, whose coefficients the datasheet takes as estimates
    from gyro_attitude.report import characterise as report
    rng = np.random.default_rng(5)
    y = _white_rrw_flicker(rng, 200_000, FS, n_dps=0.01, bias_dps=0.5)
    c = characterise(y[:, None], FS, progress=False)
    q = c.axes[0].fit_quality
    assert q.describes and 0.3 < q.chi2_per_dof < 2.0, q.reason
    assert q.n_points == c.axes[0].curve.taus_s.size
    sheet = report.datasheet(c, c.axes[0], "bench", "bench.npy")
    n = c.axes[0].model.terms["angle_random_walk"][0]
    assert sheet["noise_density"] == {"value": f"{n.value:.6g} (deg/s)/sqrt(Hz)",
                                      "statistic": "estimate", "level": 0.6827,
                                      "interval": [f"{n.low:.6g} (deg/s)/sqrt(Hz)",
                                                   f"{n.high:.6g} (deg/s)/sqrt(Hz)"]}
    assert "does not describe" not in sheet["note"]
    rng = np.random.default_rng(8)
    y = _white_rrw_flicker(rng, 2 ** 17, 10.0, n_dps=2e-4, b_dps=1e-3)
    a = characterise(y, 10.0, fit_window_s=(1.0, 1e4), progress=False).axes[0]
    assert a.fit_quality.describes, a.fit_quality.reason
    sheet = report.datasheet(c, a, "bench", "bench.npy")
    assert a.model.accepted.describes, a.model.selection.reason
    assert sheet["bias_instability_ieee952_B"]["value"] == \
        f"{a.model.terms['bias_instability'][0].value:.6g} deg/s"


def _bump_record():
    # white noise and flicker with a sinusoid of 600 s period and 0.01 deg/s amplitude on top:
    # its ADEV is a bump near 0.37 x 600 s falling as 1 / tau after it, which no IEEE 952 noise
    # term has
    fs = 20.0
    n = int(3 * 3600 * fs)
    rng = np.random.default_rng(22)
    t = np.arange(n) / fs
    y = (_white_rrw_flicker(rng, n, fs, n_dps=0.005, b_dps=1e-3)
         + 0.01 * np.sin(2 * math.pi * t / 600.0 + 0.3) * DEG)
    return y, fs


def test_bump_fit_of_the_sum_misses_it_and_the_sinusoid_names_it(tmp_path):
    # the fit of the IEEE terms' sum misses the bump (chi2/dof about 20 for this seed, far
    # above 4); the accepted model, with no noise model describing the curve, holds IEEE 952
    # C.8's sinusoid: its line at 1/600 Hz of 0.01 deg/s found back, the datasheet takes the
    # model's N (not the slope line's, nor the fit of the sum's coefficients) and names the
    # line, which the budget does not carry
    from gyro_attitude.adev.noise_models import SIN
    from gyro_attitude.datasheet import read_datasheet
    from gyro_attitude.report import characterise as report
    y, fs = _bump_record()
    c = characterise(y, fs, progress=False)
    a = c.axes[0]
    q = a.fit_quality
    assert not q.describes and q.chi2_per_dof > 10.0, q.reason
    assert q.n_outside > q.n_points // 2
    m = a.model
    assert m.accepted.describes and SIN in m.accepted.model, m.selection.reason
    assert "a sinusoid was tried" in m.selection.reason
    amp, f0 = m.terms["sinusoid"]
    assert f0.low <= 1.0 / 600.0 <= f0.high and abs(f0.value * 600.0 - 1.0) < 0.05
    assert amp.low <= 0.01 <= amp.high and abs(amp.value / 0.01 - 1.0) < 0.2
    n_model = m.terms["angle_random_walk"][0]
    assert n_model.low <= 0.005 <= n_model.high
    sheet = report.datasheet(c, a, "bump", "bump.npy")
    read_datasheet(sheet)
    assert sheet["noise_density"]["value"] == f"{n_model.value:.6g} (deg/s)/sqrt(Hz)"
    assert "sinusoid (IEEE 952 C.8): a line at" in sheet["note"]
    assert "the budget does not carry it" in sheet["note"]
    text = report.summary_text(c)
    assert "the fit of the sum does not describe the curve" in text
    assert "its coefficients are not used" in text
    assert "sinusoid (IEEE 952 C.8)" in text
    rows = {r["quantity"]: r for r in report.term_rows(c, a)}
    assert_allclose(rows["fit_chi2_per_dof"]["value"], q.chi2_per_dof, rtol=1e-12)
    assert rows["fit_taus_outside_interval"]["value"] == q.n_outside
    assert rows["fit_chi2_per_dof"]["resolved"] is False


def test_bump_without_the_sinusoid_sheet_takes_slope_lines():
    # the same record with the sinusoid not allowed: no model describes the curve, and the
    # datasheet takes the N slope line, never the fit's coefficients
    from gyro_attitude.datasheet import read_datasheet
    from gyro_attitude.report import characterise as report
    y, fs = _bump_record()
    c = characterise(y, fs, progress=False, sinusoid="never")
    a = c.axes[0]
    assert not a.model.accepted.describes
    sheet = report.datasheet(c, a, "bump", "bump.npy")
    read_datasheet(sheet)
    n_slope = a.slope["angle_random_walk"]
    assert n_slope.resolved
    assert sheet["noise_density"] == f"{n_slope.value:.6g} (deg/s)/sqrt(Hz)"
    assert_allclose(n_slope.value, 0.005, rtol=0.05)
    assert "does not describe the curve" in sheet["note"]
    assert "bias_instability_ieee952_B" not in sheet     # never the fit's B
    for term, f in (("bias_instability", "bias_instability"),
                    ("rate_random_walk", "rate_random_walk")):
        assert (f in sheet) == a.slope[term].resolved


def test_sheet_takes_allan_minimum_when_fit_rejected():
    # the flicker record (an interior flat minimum) with its verdicts (the accepted model's and
    # the fit of the sum's) set to "does not describe": the datasheet's bias_instability is then
    # the Allan minimum as vendors print it, which the format stores as B = minimum / 0.664, the
    # slope reading's B; the fit's B is not written. In the window (1 s on) the curve has no
    # white-noise run: N is the slope reading's upper bound
    import dataclasses
    from gyro_attitude.datasheet import read_datasheet
    from gyro_attitude.report import characterise as report
    rng = np.random.default_rng(8)
    y = _white_rrw_flicker(rng, 2 ** 17, 10.0, n_dps=2e-4, b_dps=1e-3)
    c = characterise(y, 10.0, fit_window_s=(1.0, 1e4), progress=False)
    a = c.axes[0]
    assert a.slope["bias_instability"].resolved
    m = a.model
    rejected = dataclasses.replace(m, selection=dataclasses.replace(
        m.selection, accepted=dataclasses.replace(m.accepted, describes=False)))
    bad = dataclasses.replace(a, model=rejected, fit_quality=dataclasses.replace(
        a.fit_quality, describes=False, reason="the fit of the sum does not describe the curve"))
    sheet = report.datasheet(c, bad, "bench", "bench.npy")
    assert sheet["bias_instability"] == f"{a.allan_min_dps:.6g} deg/s"
    assert "bias_instability_ieee952_B" not in sheet
    assert sheet["noise_density"] == \
        f"{a.slope['angle_random_walk'].upper_bound:.6g} (deg/s)/sqrt(Hz)"
    assert "the accepted noise model does not describe the curve" in sheet["note"]
    spec, _ = read_datasheet(sheet)
    assert_allclose(spec.bias_instability_dps, a.slope["bias_instability"].value, rtol=1e-5)
    # the accepted model's own sheet, for contrast: its B, an estimate
    good = report.datasheet(c, a, "bench", "bench.npy")
    assert good["bias_instability_ieee952_B"]["value"] == \
        f"{m.terms['bias_instability'][0].value:.6g} deg/s"


def test_recovery_table_judges_each_term_against_the_model():
    # white noise only, N = 0.01 (deg/s)/sqrt(Hz): the fit gives N back (recovered) and leaves
    # the other terms not resolved, which is right for the terms a model without them has; a
    # model claiming a bias instability the record does not have reads NO for it
    from gyro_attitude.report.characterise import recovery_markdown
    from gyro_attitude.gyros import resolve_gyro
    y = _white_rrw_flicker(np.random.default_rng(5), 200_000, FS, n_dps=0.01)
    c = characterise(y[:, None], FS, progress=False)
    white = resolve_gyro("MEMS").__class__(**{**resolve_gyro("MEMS").as_dict(),
                                          "noise_density_dps_per_rtHz": 0.01,
                                          "bias_instability_dps": 0.0,
                                          "rate_random_walk_dps_per_rts": 0.0})
    rows = recovery_markdown(c, white).splitlines()[2:]
    assert len(rows) == len(TERMS)
    assert all(r.endswith("| yes |") for r in rows), rows
    flicker = white.__class__(**{**white.as_dict(), "bias_instability_dps": 0.01})
    verdict = {r.split("|")[2].strip(): r.split("|")[-2].strip() for r in
               recovery_markdown(c, flicker).splitlines()[2:]}
    assert verdict == {"quantization Q": "yes", "angle random walk N": "yes",
                       "bias instability B": "NO", "rate random walk K": "yes",
                       "rate ramp R": "yes"}


def test_sheet_writes_quantization_and_gauss_markov_estimates():
    # the white-noise record's accepted model given a quantization term and a Gauss-Markov
    # term (each with its interval), and an output grid: the datasheet carries Q and the
    # Gauss-Markov sigma and correlation time as estimates, which the budget reads back
    import dataclasses
    from gyro_attitude.adev.model_reading import TermValue
    from gyro_attitude.datasheet import read_datasheet
    from gyro_attitude.report import characterise as report
    rng = np.random.default_rng(5)
    c = characterise(_white_rrw_flicker(rng, 200_000, FS, n_dps=0.01)[:, None], FS,
                     progress=False)
    a = c.axes[0]
    ci = 0.6826894921370859
    q, sg, tau = (TermValue.of(1.4e-4, 0.1, ci), TermValue.of(2e-3, 0.2, ci),
                  TermValue.of(120.0, 0.3, ci))
    m = dataclasses.replace(a.model, terms={**a.model.terms, "quantization": (q,)},
                            gauss_markov=((sg, tau),))
    sheet = report.datasheet(c, dataclasses.replace(a, model=m), "bench", "bench.npy")
    assert sheet["quantization"] == report.estimate_value(q, "deg")
    assert sheet["gauss_markov"] == [{"sigma": report.estimate_value(sg, "deg/s"),
                                      "correlation_time": report.estimate_value(tau, "s")}]
    spec, _ = read_datasheet(sheet)
    assert_allclose([spec.quantization_deg, *spec.interval["quantization_deg"][:2]],
                    [q.value, q.low, q.high], rtol=1e-5)
    assert_allclose(np.array(spec.gauss_markov_interval[0])[:, :2],
                    [[sg.low, sg.high], [tau.low, tau.high]], rtol=1e-5)
    # no quantization term, but the samples on a grid of 0.05 deg/s: Q = grid / (fs sqrt 12),
    # a bound (kind max)
    grid = dataclasses.replace(a, grid_step_dps=0.05,
                               quantization_grid_deg=0.05 / (FS * math.sqrt(12.0)))
    sheet = report.datasheet(c, grid, "bench", "bench.npy")
    assert sheet["quantization"] == {"value": "0.000144338 deg", "statistic": "max"}
    spec, _ = read_datasheet(sheet)
    assert_allclose(spec.quantization_deg, 1.44338e-4, rtol=1e-12)
    assert spec.statistic["quantization_deg"] == "max"
    assert "closed form only" in sheet["note"]
    # neither: no quantization field (the shipped characterised sheets)
    assert "quantization" not in report.datasheet(c, a, "bench", "bench.npy")
