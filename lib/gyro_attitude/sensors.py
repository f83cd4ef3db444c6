"""The gyro error model of the paper (Eq. 1, Table 1, Figs. 1-2).

    omega = (omega_i + S * a_r + B + nu) * (1 + dK/K)                      (paper Eq. 1)

(The extracted Eq. 1 prints omega_s and a_s; the text's omega_i and a_r are meant.)
omega_i is the true (input) rate, a_r the magnitude of the resultant acceleration, S the
acceleration sensitivity, B the bias, nu the noise and dK/K the scale-factor calibration error.
The same model is applied, independently, on each of the three axes.

API
---
GyroSpec
    Immutable datasheet of one gyro, in the units of Table 1 (field names carry the unit).
TABLE1_CSV, GYRO_NAMES, load_table1, get_gyro, spec_from_dict, load_spec
    Table 1 shipped as data; built-in gyros by name; a custom gyro (paper Fig. 2) from a dict or
    a JSON/CSV file with the same fields.
ErrorSources
    Which error terms of Eq. 1 are switched on (the paper isolates them one at a time).
Conventions
    Every choice the paper leaves open, as a parameter with a documented default.
NOISE_CONVENTIONS, SPAN_CONVENTIONS
    The allowed values of Conventions.noise and Conventions.span.
bias_rps, scale_factor_error, accel_sensitivity_rps_per_ms2, noise_sigma_rps
    The model's parameters in SI under a set of conventions.
measure
    The disturbed rate for a batch of true rate histories (vectorised over runs and time).
"""

from __future__ import annotations

import csv
import dataclasses
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Mapping

import numpy as np


from .units import DEG, G0, PERCENT

TABLE1_CSV = "table1.csv"

# (field, unit suffix, description). The unit is part of the field name, as in the CSV.
_FIELDS = (
    ("range", "dps", "measurement range +-R, deg/s"),
    ("scale_factor", "mV_per_dps", "scale factor K, mV/(deg/s)"),
    ("bandwidth", "Hz", "bandwidth, Hz"),
    ("noise_density", "dps_per_rtHz", "noise density N, (deg/s)/sqrt(Hz)"),
    ("bias", "pct_span", "bias B, percent of span"),
    ("scale_factor_error", "pct", "scale-factor error dK/K, percent"),
    ("accel_sensitivity", "dps_per_g", "acceleration sensitivity S, (deg/s)/g"),
)
FIELD_NAMES = tuple(f"{base}_{unit}" for base, unit, _ in _FIELDS)

NOISE_CONVENTIONS = {
    # name: per-sample standard deviation as a multiple of N * sqrt(fs)
    "sqrt_fs": "sigma = N*sqrt(fs): N is the angle random walk, the integrated angle has std "
               "N*sqrt(t) whatever fs (pyins, NaveGo, gnss-ins-sim; Simulink's Band-Limited White "
               "Noise with noise power N^2 and sample time 1/fs gives the same)",
    "sqrt_half_fs": "sigma = N*sqrt(fs/2): N read as a one-sided PSD over the Nyquist band",
    "sqrt_bandwidth": "sigma = N*sqrt(BW): white noise of density N limited to the gyro's "
                      "bandwidth BW",
    "density_as_sigma": "sigma = N (numerically, in deg/s): the density typed in as a "
                        "per-sample standard deviation, a common slip",
}
SPAN_CONVENTIONS = {
    "full": "span = 2 x range, the whole measurement interval -R..+R (the paper's definition)",
    "range": "span = range R, the one-sided full scale",
}


@dataclass(frozen=True)
class GyroSpec:
    """One gyro's datasheet, in the units of the paper's Table 1.

    Attributes
    ----------
    name : str
    range_dps : float
        Measurement range; the output spans -range..+range, deg/s.
    scale_factor_mV_per_dps : float
        Scale factor K, mV/(deg/s). Enters Eq. 1 only through dK/K.
    bandwidth_Hz : float
    noise_density_dps_per_rtHz : float
        Noise density N, (deg/s)/sqrt(Hz).
    bias_pct_span : float
        Maximum bias, percent of span (see Conventions.span).
    scale_factor_error_pct : float
        Maximum scale-factor calibration error dK/K, percent.
    accel_sensitivity_dps_per_g : float
        Acceleration sensitivity S, (deg/s)/g.
    """

    name: str
    range_dps: float
    scale_factor_mV_per_dps: float
    bandwidth_Hz: float
    noise_density_dps_per_rtHz: float
    bias_pct_span: float
    scale_factor_error_pct: float
    accel_sensitivity_dps_per_g: float

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError("name: must be a non-empty string")
        for field in FIELD_NAMES:
            value = getattr(self, field)
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"{field}: must be a number, got {value!r}") from None
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{field}: must be finite and >= 0, got {value!r}")
            if field in ("range_dps", "bandwidth_Hz", "scale_factor_mV_per_dps") and value == 0:
                raise ValueError(f"{field}: must be > 0, got {value!r}")
            object.__setattr__(self, field, value)

    def as_dict(self) -> dict:
        """The spec as a plain dict with the same field names."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class ErrorSources:
    """Which terms of Eq. 1 are on.

    Attributes
    ----------
    bias, accel, noise, scale_factor : bool
        B, S*a_r, nu and dK/K respectively. Default: all on.
    """

    bias: bool = True
    accel: bool = True
    noise: bool = True
    scale_factor: bool = True

    NAMES = ("bias", "accel", "noise", "scale_factor")

    @classmethod
    def only(cls, *names: str) -> "ErrorSources":
        """Only the named sources on, e.g. ``ErrorSources.only("bias")``."""
        for n in names:
            if n not in cls.NAMES:
                raise ValueError(f"sources: unknown error source {n!r}; allowed: {cls.NAMES}")
        return cls(**{n: (n in names) for n in cls.NAMES})

    @classmethod
    def none(cls) -> "ErrorSources":
        """Every source off: the gyro is perfect (apart from saturation / band limit)."""
        return cls(False, False, False, False)

    @property
    def label(self) -> str:
        on = [n for n in self.NAMES if getattr(self, n)]
        return "all errors" if len(on) == 4 else (" + ".join(on) if on else "none")


@dataclass(frozen=True)
class Conventions:
    """The choices the paper leaves open, each with its default and the reason for it.

    Attributes
    ----------
    span : {"full", "range"}
        What "span" means for the bias in percent of span. Default "full": 2 x range, "the length
        of the measurement interval" as the paper's text defines it.
    bias_fraction : float in [-1, 1]
        Realised bias as a signed fraction of the datasheet maximum. Default +1: the paper says it
        used positive bias values; the text says the model takes the maximum.
    scale_factor_fraction : float in [-1, 1]
        The same for dK/K. Default +1 (the paper's "absolute maximum value", positive).
    accel_sensitivity_fraction : float in [-1, 1]
        The same for S. Default +1.
    noise : str
        How the density N becomes samples; a key of NOISE_CONVENTIONS. Default "sqrt_fs".
    saturate : bool
        Clip the output at +-range. Default True (a real gyro does).
    bandlimit : bool
        Pass the output through a first-order low-pass at the gyro's bandwidth (bilinear
        transform, scipy.signal.butter(1, ...)). Default False: the paper's Eq. 1 has no dynamics.
        A bandwidth at or above the Nyquist frequency fs/2 (the laser's 500 Hz at 1 kHz) leaves
        the samples unfiltered: the sampled band is already inside the gyro's.
    g_ms2 : float
        The g of the acceleration sensitivity, m/s^2. Default G0 = 9.80665.
    disturbed_axes : tuple of int
        The body axes (0 roll, 1 pitch, 2 yaw) whose gyros carry the errors of Eq. 1; the others
        pass the true rate unchanged. Default (0, 1, 2): the paper's single three-axis gyro
        block disturbs every axis. (0,) isolates the roll channel completely.
    """

    span: str = "full"
    bias_fraction: float = 1.0
    scale_factor_fraction: float = 1.0
    accel_sensitivity_fraction: float = 1.0
    noise: str = "sqrt_fs"
    saturate: bool = True
    bandlimit: bool = False
    g_ms2: float = G0
    disturbed_axes: tuple = (0, 1, 2)

    def __post_init__(self):
        if not isinstance(self.span, str) or self.span not in SPAN_CONVENTIONS:
            raise ValueError(f"span: must be one of {sorted(SPAN_CONVENTIONS)}, got {self.span!r}")
        if not isinstance(self.noise, str) or self.noise not in NOISE_CONVENTIONS:
            raise ValueError(
                f"noise: must be one of {sorted(NOISE_CONVENTIONS)}, got {self.noise!r}")
        for f in ("bias_fraction", "scale_factor_fraction", "accel_sensitivity_fraction"):
            v = getattr(self, f)
            if not (_is_real(v) and np.isfinite(v) and -1.0 <= v <= 1.0):
                raise ValueError(f"{f}: must be in [-1, 1], got {v!r}")
        if not (_is_real(self.g_ms2) and np.isfinite(self.g_ms2) and self.g_ms2 > 0):
            raise ValueError(f"g_ms2: must be > 0, got {self.g_ms2!r}")
        try:
            axes = tuple(self.disturbed_axes)
        except TypeError:
            axes = ()
        if not axes or len(set(axes)) != len(axes) or any(a not in (0, 1, 2) for a in axes):
            raise ValueError(f"disturbed_axes: must be distinct axes among 0, 1, 2, got "
                             f"{self.disturbed_axes!r}")
        object.__setattr__(self, "disturbed_axes", tuple(sorted(int(a) for a in axes)))

    def replace(self, **changes) -> "Conventions":
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)


def _is_real(v) -> bool:
    """A real scalar (so that np.isfinite and comparisons neither raise TypeError nor broadcast)."""
    return isinstance(v, (int, float, np.integer, np.floating))


# --------------------------------------------------------------------------- specs

def _field_error(key: str) -> str:
    base_units = {base: unit for base, unit, _ in _FIELDS}
    for base in sorted(base_units, key=len, reverse=True):
        if key.startswith(base + "_") and key != f"{base}_{base_units[base]}":
            # the longest matching base decides: "scale_factor_error_x" is about scale_factor_error
            return (f"{key}: wrong unit for {base!r}; give it as '{base}_{base_units[base]}' "
                    f"({dict((b, d) for b, _, d in _FIELDS)[base]})")
    return f"{key}: unknown field; allowed: name, {', '.join(FIELD_NAMES)}"


def spec_from_dict(d: Mapping) -> GyroSpec:
    """Build a GyroSpec from a mapping with the Table 1 field names (units in the names).

    Raises
    ------
    ValueError
        Naming the field: missing, unknown, wrong unit, non-numeric or negative.
    """
    if not isinstance(d, Mapping):
        raise ValueError(f"spec: must be a mapping of fields, got {type(d).__name__}")
    allowed = {"name", *FIELD_NAMES}
    for key in d:
        if key not in allowed:
            raise ValueError(_field_error(str(key)))
    for key in ("name", *FIELD_NAMES):
        if key not in d:
            raise ValueError(f"{key}: missing field")
    return GyroSpec(**{k: d[k] for k in ("name", *FIELD_NAMES)})


def load_table1() -> dict[str, GyroSpec]:
    """The paper's Table 1, from the package's data/table1.csv, keyed by gyro name."""
    text = resources.files(__package__).joinpath("data", TABLE1_CSV).read_text()
    rows = csv.DictReader(text.splitlines())
    return {r["name"]: spec_from_dict(r) for r in rows}


GYRO_NAMES = tuple(load_table1())


def get_gyro(name: str) -> GyroSpec:
    """A built-in gyro of Table 1 by name (case-insensitive): "MEMS", "FOG" or "laser"."""
    table = load_table1()
    for key, spec in table.items():
        if isinstance(name, str) and key.lower() == name.lower():
            return spec
    raise ValueError(f"gyro: unknown gyro {name!r}; allowed: {', '.join(table)}")


def load_spec(path: str | Path) -> GyroSpec:
    """A custom gyro from a JSON file (an object with the Table 1 fields).

    Raises
    ------
    ValueError
        If the file is missing, is not JSON, or a field is missing, unknown or invalid.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ValueError(f"gyro file {str(path)!r}: cannot be read ({e.strerror})") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"gyro file {str(path)!r}: not valid JSON ({e.msg}, line {e.lineno})") \
            from None
    if isinstance(d, dict) and "name" not in d:
        d = {"name": path.stem, **d}
    try:
        return spec_from_dict(d)
    except ValueError as e:
        raise ValueError(f"gyro file {str(path)!r}: {e}") from None


def resolve_gyro(gyro: "str | GyroSpec | Mapping") -> GyroSpec:
    """A GyroSpec from a name, a mapping of fields, a JSON path ending in .json, or a spec."""
    if isinstance(gyro, GyroSpec):
        return gyro
    if isinstance(gyro, Mapping):
        return spec_from_dict(gyro)
    if isinstance(gyro, (str, Path)) and str(gyro).endswith(".json"):
        return load_spec(gyro)
    return get_gyro(gyro)


# --------------------------------------------------------------------------- parameters in SI

def span_dps(spec: GyroSpec, conventions: Conventions = Conventions()) -> float:
    """The span in deg/s under ``conventions.span``."""
    return spec.range_dps * (2.0 if conventions.span == "full" else 1.0)


def bias_rps(spec: GyroSpec, conventions: Conventions = Conventions()) -> float:
    """B, rad/s: bias_pct_span percent of the span, times bias_fraction."""
    return (spec.bias_pct_span * PERCENT * span_dps(spec, conventions) * DEG
            * conventions.bias_fraction)


def scale_factor_error(spec: GyroSpec, conventions: Conventions = Conventions()) -> float:
    """dK/K as a fraction, times scale_factor_fraction."""
    return spec.scale_factor_error_pct * PERCENT * conventions.scale_factor_fraction


def accel_sensitivity_rps_per_ms2(spec: GyroSpec,
                                  conventions: Conventions = Conventions()) -> float:
    """S in (rad/s)/(m/s^2): (deg/s)/g divided by g_ms2, times accel_sensitivity_fraction."""
    return (spec.accel_sensitivity_dps_per_g * DEG / conventions.g_ms2
            * conventions.accel_sensitivity_fraction)


def noise_sigma_rps(spec: GyroSpec, fs_hz: float,
                    conventions: Conventions = Conventions()) -> float:
    """Per-sample standard deviation of nu, rad/s, under ``conventions.noise``."""
    _check_positive("fs_hz", fs_hz)
    n = spec.noise_density_dps_per_rtHz * DEG
    return {
        "sqrt_fs": n * np.sqrt(fs_hz),
        "sqrt_half_fs": n * np.sqrt(fs_hz / 2.0),
        "sqrt_bandwidth": n * np.sqrt(spec.bandwidth_Hz),
        "density_as_sigma": n,
    }[conventions.noise]


def _check_open_unit(name: str, value) -> float:
    """value as a float in the open interval (0, 1), else ValueError naming ``name``."""
    try:
        ok = bool(np.isfinite(value) and 0.0 < value < 1.0)
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name}: must be in (0, 1), got {value!r}")
    return float(value)


def _check_positive(name: str, value) -> None:
    try:
        ok = np.isfinite(value) and value > 0
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name}: must be a finite number > 0, got {value!r}")


# --------------------------------------------------------------------------- the model

def measure(spec: GyroSpec, rate_rps: np.ndarray, accel_ms2: "np.ndarray | float",
            fs_hz: float, sources: ErrorSources = ErrorSources(),
            conventions: Conventions = Conventions(),
            rng: "np.random.Generator | int | None" = None) -> np.ndarray:
    """The gyro output of Eq. 1 for a batch of true rate histories.

    Parameters
    ----------
    spec : GyroSpec
    rate_rps : ndarray, shape (..., n_samples, 3)
        True body rates omega_i, rad/s, one row per sample (leading axes: runs).
    accel_ms2 : float or ndarray broadcastable to shape (..., n_samples)
        Magnitude of the resultant acceleration a_r, m/s^2 (the paper applies one a_r to the
        model; it disturbs all three axes alike).
    fs_hz : float
        Sample rate, Hz (enters the noise discretisation and the band limit).
    sources : ErrorSources
    conventions : Conventions
    rng : numpy.random.Generator or int seed
        Required when ``sources.noise`` is on; same seed, same numbers.

    Returns
    -------
    ndarray, shape (..., n_samples, 3)
        Measured rates, rad/s. The same B, S and dK/K on every axis; independent noise per axis
        and per run.
    """
    rate = np.asarray(rate_rps, dtype=float)
    if rate.ndim < 2 or rate.shape[-1] != 3:
        raise ValueError(f"rate_rps: must have shape (..., n_samples, 3), got {rate.shape}")
    if not np.all(np.isfinite(rate)):
        raise ValueError("rate_rps: must be finite")
    _check_positive("fs_hz", fs_hz)
    accel = np.asarray(accel_ms2, dtype=float)
    if not np.all(np.isfinite(accel)):
        raise ValueError("accel_ms2: must be finite")
    try:
        accel = np.broadcast_to(accel, rate.shape[:-1])
    except ValueError:
        raise ValueError(f"accel_ms2: must broadcast to {rate.shape[:-1]}, got shape "
                         f"{accel.shape}") from None

    out = rate.copy()
    if sources.accel and spec.accel_sensitivity_dps_per_g:
        out += (accel_sensitivity_rps_per_ms2(spec, conventions) * accel)[..., None]
    if sources.bias:
        out += bias_rps(spec, conventions)
    if sources.noise and spec.noise_density_dps_per_rtHz:
        if rng is None:
            raise ValueError("rng: a numpy Generator or integer seed is needed when noise is on")
        rng = np.random.default_rng(rng)
        out += noise_sigma_rps(spec, fs_hz, conventions) * rng.standard_normal(rate.shape)
    if sources.scale_factor:
        out *= 1.0 + scale_factor_error(spec, conventions)
    if conventions.bandlimit:
        wn = spec.bandwidth_Hz / (fs_hz / 2.0)
        if wn < 1.0:
            from scipy import signal  # lazy: scipy.signal costs ~0.6 s to import
            b, a = signal.butter(1, wn)
            # start in steady state at the first sample, so a constant input passes unchanged
            zi = signal.lfilter_zi(b, a)[0] * out[..., :1, :]  # shape (..., 1, 3)
            out = signal.lfilter(b, a, out, axis=-2, zi=zi)[0]
    if conventions.disturbed_axes != (0, 1, 2):
        clean = [a for a in range(3) if a not in conventions.disturbed_axes]
        out[..., clean] = rate[..., clean]
    if conventions.saturate:
        lim = spec.range_dps * DEG
        np.clip(out, -lim, lim, out=out)
    return out


__all__ = [
    "GyroSpec", "ErrorSources", "Conventions", "FIELD_NAMES", "GYRO_NAMES", "TABLE1_CSV",
    "NOISE_CONVENTIONS", "SPAN_CONVENTIONS", "load_table1", "get_gyro", "spec_from_dict",
    "load_spec", "resolve_gyro", "span_dps", "bias_rps", "scale_factor_error",
    "accel_sensitivity_rps_per_ms2", "noise_sigma_rps", "measure",
]
