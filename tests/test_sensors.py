"""Tests of gyro_attitude.sensors: Table 1, gyro specs, the error model of Eq. 1."""

import dataclasses
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy import signal, stats

from gyro_attitude import sensors
from gyro_attitude.sensors import (FIELD_NAMES, NOISE_CONVENTIONS, Conventions, ErrorSources,
                                   get_gyro, load_spec, load_table1, measure, noise_sigma_rps,
                                   spec_from_dict)

DEG = np.pi / 180
G0 = 9.80665
U = np.finfo(float).eps / 2

# The paper's Table 1, typed from the paper (decimal commas converted):
#                     range  K [mV/(deg/s)]  BW [Hz]  N [(deg/s)/rtHz]  B [% span]  dK/K [%]  S
TABLE1 = {
    "MEMS": (500.0, 10.0, 60.0, 0.0035, 0.1, 1.0, 0.02),
    "FOG": (150.0, 65.0, 100.0, 0.0084, 1.7e-4, 0.02, 0.0),
    "laser": (1000.0, 20.0, 500.0, 5.8e-6, 9.8e-8, 5.2e-4, 0.0),
}

MEMS_FIELDS = dict(zip(("name",) + FIELD_NAMES, ("custom",) + TABLE1["MEMS"]))


# --------------------------------------------------------------------------- Table 1 and specs

def test_table1_has_the_papers_values():
    table = load_table1()
    assert list(table) == ["MEMS", "FOG", "laser"]
    assert sensors.GYRO_NAMES == ("MEMS", "FOG", "laser")
    for name, values in TABLE1.items():
        spec = table[name]
        assert spec.name == name
        assert_array_equal([getattr(spec, f) for f in FIELD_NAMES], values)
        assert get_gyro(name) == spec
        assert get_gyro(name.upper()) == spec                    # case-insensitive


def test_gyrospec_is_immutable():
    spec = get_gyro("MEMS")
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.range_dps = 1000.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.name = "other"
    assert spec.range_dps == 500.0


def test_spec_from_dict_and_as_dict_round_trip():
    spec = spec_from_dict(MEMS_FIELDS)
    assert spec.as_dict() == MEMS_FIELDS
    assert spec_from_dict(spec.as_dict()) == spec
    # strings (as read from CSV) become floats
    spec2 = spec_from_dict({k: (str(v) if k != "name" else v) for k, v in MEMS_FIELDS.items()})
    assert spec2 == spec
    assert isinstance(spec2.range_dps, float)


@pytest.mark.parametrize("field", FIELD_NAMES + ("name",))
def test_spec_missing_field(field):
    d = dict(MEMS_FIELDS)
    del d[field]
    with pytest.raises(ValueError, match=f"{field}: missing"):
        spec_from_dict(d)


@pytest.mark.parametrize("field", FIELD_NAMES)
def test_spec_negative_value(field):
    with pytest.raises(ValueError, match=f"{field}: must be finite and >= 0"):
        spec_from_dict({**MEMS_FIELDS, field: -1.0})


@pytest.mark.parametrize("field", FIELD_NAMES)
@pytest.mark.parametrize("value", ["abc", None, [1.0, 2.0], "nan", float("inf")])
def test_spec_non_numeric_or_non_finite(field, value):
    with pytest.raises(ValueError, match=field):
        spec_from_dict({**MEMS_FIELDS, field: value})


@pytest.mark.parametrize("field", ["range_dps", "bandwidth_Hz", "scale_factor_mV_per_dps"])
def test_spec_zero_where_positive_needed(field):
    with pytest.raises(ValueError, match=f"{field}: must be > 0"):
        spec_from_dict({**MEMS_FIELDS, field: 0.0})


@pytest.mark.parametrize("bad, good", [
    ("range_rads", "range_dps"),
    ("noise_density_dph_per_rtHz", "noise_density_dps_per_rtHz"),
    ("bias_dph", "bias_pct_span"),
    ("scale_factor_error_ppm", "scale_factor_error_pct"),
    ("scale_factor_V_per_dps", "scale_factor_mV_per_dps"),
    ("accel_sensitivity_dph_per_g", "accel_sensitivity_dps_per_g"),
    ("bandwidth_kHz", "bandwidth_Hz"),
])
def test_spec_wrong_unit_suffix(bad, good):
    d = dict(MEMS_FIELDS)
    d[bad] = d.pop(good)
    with pytest.raises(ValueError, match=f"{bad}: wrong unit") as exc:
        spec_from_dict(d)
    assert good in str(exc.value)                                # and says what it should be


def test_spec_unknown_field():
    with pytest.raises(ValueError, match="colour: unknown field"):
        spec_from_dict({**MEMS_FIELDS, "colour": "blue"})


def test_spec_not_a_mapping():
    with pytest.raises(ValueError, match="spec"):
        spec_from_dict([("name", "x")])


def test_load_spec(tmp_path):
    p = tmp_path / "my_gyro.json"
    fields = {k: v for k, v in MEMS_FIELDS.items() if k != "name"}
    p.write_text(json.dumps(fields))
    spec = load_spec(p)
    assert spec.name == "my_gyro"                                 # the file stem by default
    assert_array_equal([getattr(spec, f) for f in FIELD_NAMES], TABLE1["MEMS"])
    assert sensors.resolve_gyro(str(p)) == spec
    p.write_text(json.dumps({**fields, "name": "named"}))
    assert load_spec(p).name == "named"


@pytest.mark.parametrize("content, match", [
    ("{not json", "not valid JSON"),
    ("", "not valid JSON"),
    (json.dumps({"range_dps": 1}), "scale_factor_mV_per_dps: missing"),
    (json.dumps({**{k: v for k, v in MEMS_FIELDS.items() if k != "range_dps"},
                 "range_rads": 8.7}), "range_rads: wrong unit"),
    (json.dumps({**MEMS_FIELDS, "bias_pct_span": -0.1}), "bias_pct_span"),
    (json.dumps({**MEMS_FIELDS, "bias_pct_span": "lots"}), "bias_pct_span"),
    (json.dumps([1, 2, 3]), "mapping"),
])
def test_load_spec_bad_files(tmp_path, content, match):
    p = tmp_path / "bad.json"
    p.write_text(content)
    with pytest.raises(ValueError, match=match) as exc:
        load_spec(p)
    assert "bad.json" in str(exc.value)                           # names the file too


def test_load_spec_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot be read"):
        load_spec(tmp_path / "nope.json")


@pytest.mark.parametrize("name", ["ring laser", "", "MEMS2", None, 3])
def test_get_gyro_unknown(name):
    with pytest.raises(ValueError, match="unknown gyro"):
        get_gyro(name)


# --------------------------------------------------------------------------- measure(): each term

# within every gyro's range (the FOG's is +-150 deg/s), so no saturation here
RATE = np.array([[10.0, -20.0, 30.0], [0.0, 5.0, -140.0], [123.0, 0.0, 0.0]]) * DEG
# an offset added to RATE: one rounding in the sum, plus a last-bit difference in how the
# constant is formed (the product's order): 4 u relative to the sum
ADD = 4 * U


def test_all_sources_off_gives_the_input_exactly():
    for name in TABLE1:
        out = measure(get_gyro(name), RATE, 10.0, 1000.0, ErrorSources.none())
        assert_array_equal(out, RATE)
    # also with the band limit: the first-order filter starts in steady state, a constant passes
    const = np.broadcast_to([0.1, -0.2, 0.3], (500, 3))
    out = measure(get_gyro("MEMS"), const, 0.0, 1000.0, ErrorSources.none(),
                  Conventions(bandlimit=True))
    # lfilter's steady state and recursion: a few roundings per sample, relative
    assert_allclose(out, const, rtol=8 * U, atol=0)


def test_bias_alone():
    spec = get_gyro("MEMS")
    # 0.1 % of the span 2 x 500 deg/s = 1 deg/s on every axis
    assert_allclose(sensors.bias_rps(spec), 1.0 * DEG, rtol=ADD)
    out = measure(spec, RATE, 0.0, 1000.0, ErrorSources.only("bias"))
    assert_allclose(out, RATE + 1.0 * DEG, rtol=ADD)
    # span = range: half of it
    out = measure(spec, RATE, 0.0, 1000.0, ErrorSources.only("bias"), Conventions(span="range"))
    assert_allclose(out, RATE + 0.5 * DEG, rtol=ADD)
    out = measure(spec, RATE, 0.0, 1000.0, ErrorSources.only("bias"),
                  Conventions(bias_fraction=-0.25))
    assert_allclose(out, RATE - 0.25 * DEG, rtol=ADD)
    # FOG: 1.7e-4 % of 300 deg/s; laser 9.8e-8 % of 2000 deg/s
    out = measure(get_gyro("FOG"), np.zeros((4, 3)), 0.0, 1000.0, ErrorSources.only("bias"))
    assert_allclose(out, np.full((4, 3), 1.7e-6 * 300 * DEG), rtol=ADD)
    assert_allclose(sensors.bias_rps(get_gyro("laser")), 9.8e-10 * 2000 * DEG, rtol=ADD)


def test_accel_alone():
    spec = get_gyro("MEMS")
    out = measure(spec, RATE, 10.0, 1000.0, ErrorSources.only("accel"))
    # S a / g = 0.02 deg/s per g at 10 m/s^2, on every axis
    assert_allclose(out, RATE + 0.02 * 10 / G0 * DEG, rtol=ADD)
    # a_r varying sample to sample, and the g of the conventions
    acc = np.array([0.0, 9.80665, 50.0])
    out = measure(spec, RATE, acc, 1000.0, ErrorSources.only("accel"))
    assert_allclose(out, RATE + (0.02 * acc / G0 * DEG)[:, None], rtol=ADD)
    out = measure(spec, RATE, 10.0, 1000.0, ErrorSources.only("accel"), Conventions(g_ms2=10.0))
    assert_allclose(out, RATE + 0.02 * DEG, rtol=ADD)
    # FOG and laser have S = 0: exactly the input
    for name in ("FOG", "laser"):
        assert_array_equal(measure(get_gyro(name), RATE, 10.0, 1000.0,
                                   ErrorSources.only("accel")), RATE)


def test_scale_factor_alone():
    # one product: 1 rounding, plus the last bit of 1 + dK/K
    out = measure(get_gyro("MEMS"), RATE, 0.0, 1000.0, ErrorSources.only("scale_factor"))
    assert_allclose(out, RATE * 1.01, rtol=ADD)
    out = measure(get_gyro("FOG"), RATE, 0.0, 1000.0, ErrorSources.only("scale_factor"),
                  Conventions(scale_factor_fraction=-1.0))
    assert_allclose(out, RATE * (1 - 2e-4), rtol=ADD)
    assert_array_equal(measure(get_gyro("MEMS"), RATE, 0.0, 1000.0, ErrorSources.only(
        "scale_factor"), Conventions(scale_factor_fraction=0.0)), RATE)


def test_deterministic_sources_together():
    # Eq. 1 without noise: (w + S a + B)(1 + dK/K)
    spec = get_gyro("MEMS")
    src = ErrorSources(noise=False)
    out = measure(spec, RATE, 10.0, 1000.0, src)
    expected = (RATE + 0.02 * 10 / G0 * DEG + 1.0 * DEG) * 1.01
    assert_allclose(out, expected, rtol=3 * ADD)


def test_disturbed_axes():
    spec = get_gyro("MEMS")
    out = measure(spec, RATE, 10.0, 1000.0, ErrorSources(noise=False),
                  Conventions(disturbed_axes=(0,)))
    assert_array_equal(out[:, 1:], RATE[:, 1:])
    assert_allclose(out[:, 0], (RATE[:, 0] + 0.02 * 10 / G0 * DEG + DEG) * 1.01, rtol=3 * ADD)


def test_saturation():
    spec = get_gyro("MEMS")
    rate = np.array([[600.0, -700.0, 499.0], [-500.0, 500.0, 0.0]]) * DEG
    out = measure(spec, rate, 0.0, 1000.0, ErrorSources.none())
    assert_array_equal(out, np.array([[500.0, -500.0, 499.0], [-500.0, 500.0, 0.0]]) * DEG)
    # saturation comes after the errors: 499 deg/s + 1 % goes over the range
    out = measure(spec, rate, 0.0, 1000.0, ErrorSources.only("scale_factor"))
    assert out[0, 2] == 500.0 * DEG
    out = measure(spec, rate, 0.0, 1000.0, ErrorSources.none(), Conventions(saturate=False))
    assert_array_equal(out, rate)


# --------------------------------------------------------------------------- noise

def test_noise_is_reproducible():
    spec = get_gyro("MEMS")
    rate = np.zeros((4, 1000, 3))
    a = measure(spec, rate, 0.0, 1000.0, ErrorSources.only("noise"), rng=42)
    b = measure(spec, rate, 0.0, 1000.0, ErrorSources.only("noise"), rng=42)
    c = measure(spec, rate, 0.0, 1000.0, ErrorSources.only("noise"), rng=43)
    g = measure(spec, rate, 0.0, 1000.0, ErrorSources.only("noise"),
                rng=np.random.default_rng(42))
    assert a.tobytes() == b.tobytes() == g.tobytes()
    assert np.all(a != c)
    # independent per run and axis
    assert not np.any(np.all(a[0] == a[1], axis=0))
    with pytest.raises(ValueError, match="rng"):
        measure(spec, rate, 0.0, 1000.0, ErrorSources.only("noise"))


def _std_bounds(n, p=1e-6):
    # two-sided (1 - p) interval of the sample std / sigma for n normal samples:
    # (n - 1) s^2 / sigma^2 ~ chi^2(n - 1)
    lo, hi = stats.chi2.ppf([p / 2, 1 - p / 2], n - 1)
    return np.sqrt(lo / (n - 1)), np.sqrt(hi / (n - 1))


@pytest.mark.parametrize("convention", sorted(NOISE_CONVENTIONS))
@pytest.mark.parametrize("gyro", ["MEMS", "FOG"])
def test_noise_std_per_convention(convention, gyro):
    spec = get_gyro(gyro)
    fs = 800.0
    n_dens = spec.noise_density_dps_per_rtHz * DEG
    expected = {"sqrt_fs": n_dens * np.sqrt(fs), "sqrt_half_fs": n_dens * np.sqrt(fs / 2),
                "sqrt_bandwidth": n_dens * np.sqrt(spec.bandwidth_Hz),
                "density_as_sigma": n_dens}[convention]
    conv = Conventions(noise=convention)
    assert_allclose(noise_sigma_rps(spec, fs, conv), expected, rtol=1e-15)
    out = measure(spec, np.zeros((100_000, 3)), 0.0, fs, ErrorSources.only("noise"), conv, rng=7)
    n = out.size
    lo, hi = _std_bounds(n)                                      # ~ +-0.9 % for 3e5 samples
    ratio = out.std(ddof=1) / expected
    assert lo < ratio < hi
    # mean zero: |mean| < 5 sigma / sqrt(n)
    assert abs(out.mean()) < 5 * expected / np.sqrt(n)


def test_noise_with_scale_factor():
    # the noise is inside the bracket of Eq. 1: scaled by (1 + dK/K) too (1 % for the MEMS)
    spec = get_gyro("MEMS")
    a = measure(spec, np.zeros((1000, 3)), 0.0, 1000.0, ErrorSources.only("noise"), rng=3)
    b = measure(spec, np.zeros((1000, 3)), 0.0, 1000.0,
                ErrorSources.only("noise", "scale_factor"), rng=3)
    assert_allclose(b, 1.01 * a, rtol=1e-15)


def test_bandlimit_attenuates_white_noise():
    # first-order Butterworth, bilinear: output variance / input variance = sum h_k^2 =
    # (1/pi) int_0^pi |H|^2, from freqz. The sample variance of the filtered (correlated) noise
    # has relative std sqrt(2 sum_k rho_k^2 / n), sum rho_k^2 = int |H|^4 / (int |H|^2)^2.
    spec = get_gyro("MEMS")
    fs = 1000.0
    b, a = signal.butter(1, spec.bandwidth_Hz / (fs / 2))
    w, h = signal.freqz(b, a, worN=2 ** 16, include_nyquist=True)
    h2 = np.abs(h) ** 2
    ratio = np.trapezoid(h2, w) / np.pi
    rho2 = np.trapezoid(h2 ** 2, w) / np.pi / ratio ** 2
    # closed form: h = g (1 + z^-1) / (1 - p z^-1), g = (1 - p) / 2, gives sum h^2 = g, and
    # the bilinear pre-warp g = t / (1 + t), t = tan(pi BW / fs): 0.1602 for 60 Hz at 1 kHz
    t = np.tan(np.pi * spec.bandwidth_Hz / fs)
    assert_allclose(ratio, t / (1 + t), rtol=1e-8)                # trapezoid on 65537 points

    n_time, skip = 100_000, 200                                  # skip the start transient
    out = measure(spec, np.zeros((n_time, 3)), 0.0, fs, ErrorSources.only("noise"),
                  Conventions(bandlimit=True), rng=11)[skip:]
    sigma = noise_sigma_rps(spec, fs)
    n = out.size
    rel_sd = np.sqrt(2 * rho2 / n)                               # ~0.5 % here
    assert_allclose(out.var() / sigma ** 2, ratio, rtol=5 * rel_sd)
    # and it really is this filter: the lag-1 autocorrelation is the impulse response's, within
    # 5 standard deviations of Bartlett's formula
    imp = signal.lfilter(b, a, np.r_[1.0, np.zeros(400)])
    acf = np.correlate(imp, imp, "full")[imp.size - 1:] / np.sum(imp ** 2)   # rho_0, rho_1, ..
    k = np.arange(1, 200)
    bartlett = np.sum((acf[k + 1] + acf[k - 1] - 2 * acf[1] * acf[k]) ** 2) / n
    r1 = np.mean(out[:-1] * out[1:]) / np.mean(out * out)
    assert_allclose(r1, acf[1], atol=5 * np.sqrt(bartlett))
    assert acf[1] > 0.5                                          # (white noise would give 0)


def test_bandlimit_passes_a_constant_with_errors():
    # bias + scale factor on a constant: the filter's steady state passes it unchanged
    spec = get_gyro("MEMS")
    const = np.broadcast_to([0.2, 0.0, -0.3], (300, 3))
    src = ErrorSources(noise=False)
    a = measure(spec, const, 10.0, 1000.0, src, Conventions(bandlimit=True))
    b = measure(spec, const, 10.0, 1000.0, src, Conventions(bandlimit=False))
    assert_allclose(a, b, rtol=8 * U)


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("rate", [
    np.full((10, 3), np.nan), np.full((10, 3), np.inf), np.zeros((10, 2)), np.zeros(3),
    np.zeros((10, 4))])
def test_measure_bad_rates(rate):
    with pytest.raises(ValueError, match="rate_rps"):
        measure(get_gyro("MEMS"), rate, 0.0, 1000.0, ErrorSources.none())


@pytest.mark.parametrize("fs", [0.0, -1.0, np.nan, np.inf, "1000", None])
def test_measure_bad_fs(fs):
    with pytest.raises(ValueError, match="fs_hz"):
        measure(get_gyro("MEMS"), np.zeros((10, 3)), 0.0, fs, ErrorSources.none())


@pytest.mark.parametrize("accel", [np.nan, np.zeros(11), np.full(10, np.inf)])
def test_measure_bad_accel(accel):
    with pytest.raises(ValueError, match="accel_ms2"):
        measure(get_gyro("MEMS"), np.zeros((10, 3)), accel, 1000.0, ErrorSources.none())


@pytest.mark.parametrize("kwargs, field", [
    (dict(span="half"), "span"), (dict(span=None), "span"), (dict(span=["full"]), "span"),
    (dict(noise="pink"), "noise"), (dict(noise=["sqrt_fs"]), "noise"),
    (dict(bias_fraction=1.5), "bias_fraction"), (dict(bias_fraction=np.nan), "bias_fraction"),
    (dict(bias_fraction="1"), "bias_fraction"),
    (dict(scale_factor_fraction=-2.0), "scale_factor_fraction"),
    (dict(accel_sensitivity_fraction=np.inf), "accel_sensitivity_fraction"),
    (dict(g_ms2=0.0), "g_ms2"), (dict(g_ms2=-9.8), "g_ms2"), (dict(g_ms2=None), "g_ms2"),
    (dict(g_ms2="9.8"), "g_ms2"),
    (dict(disturbed_axes=()), "disturbed_axes"), (dict(disturbed_axes=(0, 0)), "disturbed_axes"),
    (dict(disturbed_axes=(3,)), "disturbed_axes"), (dict(disturbed_axes=1), "disturbed_axes"),
])
def test_bad_conventions(kwargs, field):
    with pytest.raises(ValueError, match=field):
        Conventions(**kwargs)
    with pytest.raises(ValueError, match=field):
        Conventions().replace(**kwargs)


def test_error_sources():
    assert ErrorSources.only("bias", "noise") == ErrorSources(True, False, True, False)
    assert ErrorSources.none().label == "none"
    assert ErrorSources().label == "all errors"
    assert ErrorSources.only("accel").label == "accel"
    with pytest.raises(ValueError, match="unknown error source"):
        ErrorSources.only("temperature")
