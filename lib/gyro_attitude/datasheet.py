"""Gyro datasheets in printed units: "490 deg/s", "0.012 deg/sqrt(h)", "50 ppm".

A datasheet is a JSON object whose quantities are strings with their units, as a manufacturer
prints them; they are parsed with pint (one module-level registry, UREG) and converted to the
GyroSpec of sensors.py, whose fields carry the units of the paper's Table 1. The model they feed
is Eq. 1 of the paper, omega = (omega_i + S a_r + B + nu)(1 + dK/K), plus the rate random walk
and bias instability of IEEE Std 952-1997 (see sensors.py).

Fields (DATASHEET_FIELDS holds each one's dimension, an example and the GyroSpec field)
------
required
    name (text), range (angular rate, the +-R of the output), bandwidth (frequency),
    bias (the constant turn-on bias B: an angular rate, "0.5 deg/h", or a percent of span,
    "0.1 % of span", meaning percent of the span as Table 1 uses it, see Conventions.span),
    exactly one of angle_random_walk ("0.012 deg/sqrt(h)") and noise_density
    ("0.0035 (deg/s)/sqrt(Hz)"): the same quantity N (1 deg/sqrt(h) = 1/60 (deg/s)/sqrt(Hz)),
    scale_factor_error (dK/K, a fraction: "50 ppm", "0.1 %").
optional, default 0
    bias_instability (B_f of IEEE Std 952, an angular rate; the Allan deviation floor is
    0.664 B_f), rate_random_walk (K, "0.1 (deg/h)/sqrt(h)"), accel_sensitivity (S, an angular
    rate per acceleration, "1 (deg/h)/g"), scale_factor (K, a voltage per angular rate,
    "10 mV/(deg/s)"; 0 means not stated: Eq. 1 uses only dK/K).
free text
    source, note: where the numbers come from.

Any unit of the right dimension is accepted. Angles are a dimension of their own here ([angle]:
rad, mrad, deg, arcmin, arcsec), so that "0.05 deg" is not mistaken for a rate. Times: s, ms, us,
min, h (hr); Hz, kHz; g (also g0) is standard gravity, 9.80665 m/s^2, and mg a thousandth of it;
m/s^2; V, mV; %, percent, ppm; dps = deg/s and dph = deg/h. Square roots: sqrt(h), sqrt(Hz),
rtHz, "√h"; "°" is deg. A value is one number (decimal point, optional exponent) followed by its
unit; decimal commas, sums and bare numbers are refused.

API
---
UREG
    The pint UnitRegistry with exactly the units above.
DatasheetField, DATASHEET_FIELDS
    What each field holds: dimension, description, example, requirement, GyroSpec field, unit.
parse_quantity
    One field's string -> (GyroSpec field, value in that field's unit).
is_datasheet
    Whether a mapping is a datasheet (told by its field names) rather than the Table 1 format.
spec_from_datasheet, load_datasheet
    A GyroSpec from a mapping or a JSON file in this format.
SHIPPED_DATASHEETS, datasheet_path
    The example datasheets shipped in data/gyros/ and their paths.

Every bad input raises ValueError naming the field and what was expected, e.g.
"bias_instability: expected an angular rate such as '0.05 deg/h', got '0.05 deg' (dimension
[angle])".
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Mapping

import numpy as np
import pint

from .sensors import FIELD_NAMES, OPTIONAL_FIELD_NAMES, GyroSpec, read_gyro_json

__all__ = ["UREG", "DatasheetField", "DATASHEET_FIELDS", "NOISE_FIELDS", "parse_quantity",
           "is_datasheet", "spec_from_datasheet", "load_datasheet", "SHIPPED_DATASHEETS",
           "datasheet_path"]


def _registry() -> pint.UnitRegistry:
    # built from nothing (not pint's default file): angle is a base dimension, "g" is gravity
    # (not the gram), and % / ppm mean the same in every pint version
    ureg = pint.UnitRegistry(None)
    for line in (
        "milli- = 1e-3 = m-",
        "micro- = 1e-6 = u- = µ-",
        "kilo- = 1e3 = k-",
        "second = [time] = s = sec",
        "radian = [angle] = rad",
        "meter = [length] = m = metre",
        "volt = [voltage] = V",
        f"degree = {math.pi / 180.0!r} * radian = deg",
        "arcminute = degree / 60 = arcmin",
        "arcsecond = arcminute / 60 = arcsec",
        "minute = 60 * second = min",
        "hour = 60 * minute = h = hr",
        "hertz = 1 / second = Hz",
        "standard_gravity = 9.80665 * meter / second ** 2 = g = g0",
        "percent = 0.01 = %",
        "ppm = 1e-6",
        "dps = degree / second",
        "dph = degree / hour",
    ):
        ureg.define(line)
    return ureg


UREG = _registry()


@dataclass(frozen=True)
class DatasheetField:
    """What one datasheet field holds.

    Attributes
    ----------
    dimension : str or None
        pint dimensionality it must have ("[angle] / [time]"); None for text fields.
    description : str
        What is expected, for messages ("an angular rate").
    example : str
        A valid value ("0.05 deg/h").
    requirement : str
        "required", "optional" (default 0), "one of angle_random_walk, noise_density" or "text".
    gyro_field : str or None
        The GyroSpec field it fills (None for source and note).
    unit : str or None
        The unit of that GyroSpec field, in UREG's spelling.
    """

    dimension: str | None
    description: str
    example: str
    requirement: str
    gyro_field: str | None
    unit: str | None


_RATE = "[angle] / [time]"
_ARW = "[angle] / [time] ** 0.5"
_NOISE_REQ = "one of angle_random_walk, noise_density"
NOISE_FIELDS = ("angle_random_walk", "noise_density")

DATASHEET_FIELDS: dict[str, DatasheetField] = {
    "name": DatasheetField(None, "a non-empty name", "'tactical FOG'", "required", "name", None),
    "range": DatasheetField(_RATE, "an angular rate", "490 deg/s", "required", "range_dps",
                            "deg/s"),
    "bandwidth": DatasheetField("1 / [time]", "a frequency", "440 Hz", "required",
                                "bandwidth_Hz", "Hz"),
    "bias": DatasheetField(_RATE, "an angular rate or a percent of span",
                           "0.5 deg/h' or '0.1 % of span", "required", "bias_dps", "deg/s"),
    "angle_random_walk": DatasheetField(_ARW, "an angle random walk", "0.012 deg/sqrt(h)",
                                        _NOISE_REQ, "noise_density_dps_per_rtHz", "deg/s**0.5"),
    "noise_density": DatasheetField(_ARW, "a rate noise density", "0.0035 (deg/s)/sqrt(Hz)",
                                    _NOISE_REQ, "noise_density_dps_per_rtHz", "deg/s**0.5"),
    "scale_factor_error": DatasheetField("dimensionless", "a fraction with its unit",
                                         "50 ppm' or '0.1 %", "required",
                                         "scale_factor_error_pct", "percent"),
    "bias_instability": DatasheetField(_RATE, "an angular rate", "0.05 deg/h", "optional",
                                       "bias_instability_dps", "deg/s"),
    "rate_random_walk": DatasheetField("[angle] / [time] ** 1.5", "a rate random walk",
                                       "0.1 (deg/h)/sqrt(h)", "optional",
                                       "rate_random_walk_dps_per_rts", "deg/s**1.5"),
    "accel_sensitivity": DatasheetField("[angle] * [time] / [length]",
                                        "an angular rate per acceleration", "1 (deg/h)/g",
                                        "optional", "accel_sensitivity_dps_per_g", "(deg/s)/g"),
    "scale_factor": DatasheetField("[voltage] * [time] / [angle]",
                                   "a voltage per angular rate", "10 mV/(deg/s)", "optional",
                                   "scale_factor_mV_per_dps", "mV/(deg/s)"),
    "source": DatasheetField(None, "free text", "'typed from ...'", "text", None, None),
    "note": DatasheetField(None, "free text", "'...'", "text", None, None),
}

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
                     r"|[+-]?(?:nan|infinity|inf))\s*(.*?)\s*$", re.IGNORECASE)
_OF_SPAN = re.compile(r"^(.*?)\s+of\s+(?:the\s+)?span$", re.IGNORECASE)


def _unit_expression(text: str) -> str:
    """The unit part in UREG's syntax: sqrt(x) / √x / rtx -> (x)**0.5, ° -> deg, ^ -> **."""
    u = text.replace("°", " deg ").replace("√", "sqrt").replace("^", "**")
    u = re.sub(r"sqrt\s*\(([^()]*)\)", r"(\1)**0.5", u)
    u = re.sub(r"(?:\bsqrt\s*|\brt)([A-Za-z]+)", r"(\1)**0.5", u)
    return u


def _has_dimension(unit, dimension: str) -> bool:
    return bool(unit.dimensionless) if dimension == "dimensionless" else bool(unit.check(dimension))


def _describe(q) -> str:
    dim = str(q.dimensionality)
    return "dimensionless" if dim == "dimensionless" else f"dimension {dim}"


def _expected(field: str) -> str:
    f = DATASHEET_FIELDS[field]
    return f"{field}: expected {f.description} such as '{f.example}'"


def _parse(field: str, value) -> tuple:
    """(number, pint Quantity of the unit part, unit text) of one field's value, checked."""
    if isinstance(value, bool) or not isinstance(value, str):
        if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value,
                                                                                      bool):
            raise ValueError(f"{_expected(field)}, got the number {value!r} without a unit "
                             f"(write it as a string with its unit)")
        raise ValueError(f"{_expected(field)}, got {type(value).__name__} {value!r} (a "
                         f"string with a unit is needed)")
    m = _NUMBER.match(value)
    if not m:
        raise ValueError(f"{_expected(field)}, got {value!r} (it must start with a number)")
    number = float(m.group(1))
    if not np.isfinite(number):
        raise ValueError(f"{_expected(field)}, got {value!r}: must be finite")
    if number < 0:
        raise ValueError(f"{_expected(field)}, got {value!r}: must be >= 0 (a datasheet "
                         f"maximum; the sign is Conventions' *_fraction)")
    unit_text = m.group(2)
    if re.search(r"[,+;=]", unit_text):
        raise ValueError(f"{_expected(field)}, got {value!r} (one number and its unit; a "
                         f"decimal comma or a sum cannot be read)")
    try:
        unit = UREG.parse_expression(_unit_expression(unit_text)) if unit_text else \
            UREG.Quantity(1.0)
    except Exception as e:  # pint raises several kinds (undefined unit, tokenizer, syntax)
        detail = f"unknown unit {e.args[0]!r}" if isinstance(e, pint.UndefinedUnitError) \
            and e.args else "not a unit expression"
        raise ValueError(f"{_expected(field)}, got {value!r} ({detail})") from None
    if not isinstance(unit, pint.Quantity):      # a bare number inside the unit part
        unit = UREG.Quantity(unit)
    if unit.magnitude != 1.0:
        raise ValueError(f"{_expected(field)}, got {value!r} (a number inside the unit)")
    return number, unit, unit_text


def parse_quantity(field: str, value) -> tuple[str, float]:
    """One datasheet quantity, converted to the unit of the GyroSpec field it fills.

    Parameters
    ----------
    field : str
        A quantity field of DATASHEET_FIELDS (not name, source or note).
    value : str
        A number and its unit, e.g. "0.012 deg/sqrt(h)"; for bias also "0.1 % of span".

    Returns
    -------
    (gyro_field, value) : (str, float)
        E.g. ("noise_density_dps_per_rtHz", 0.0002); ("bias_pct_span", 0.1) for a bias in
        percent of span, ("bias_dps", ...) for a bias given as a rate.

    Raises
    ------
    ValueError
        Naming the field and what was expected: wrong dimension, no unit, unknown unit,
        negative, not finite, or not a string.
    """
    if field not in DATASHEET_FIELDS or DATASHEET_FIELDS[field].dimension is None:
        quantities = [k for k, f in DATASHEET_FIELDS.items() if f.dimension is not None]
        raise ValueError(f"field: {field!r} is not a datasheet quantity; allowed: "
                         f"{', '.join(quantities)}")
    spec_field = DATASHEET_FIELDS[field]
    if field == "bias" and isinstance(value, str):
        span = _OF_SPAN.match(value.strip())
        if span:
            number, unit, unit_text = _parse(field, span.group(1))
            if not unit.dimensionless or not unit_text:
                raise ValueError(f"{_expected(field)}, got {value!r} (a percent of span is "
                                 f"written '0.1 % of span' or '1000 ppm of span')")
            return "bias_pct_span", float(number * unit.to("percent").magnitude)
    number, unit, unit_text = _parse(field, value)
    if not _has_dimension(unit, spec_field.dimension):
        hint = ""
        if field == "bias" and unit.dimensionless:
            hint = "; a percent of span needs the words: '0.1 % of span'"
        raise ValueError(f"{_expected(field)}, got {value!r} ({_describe(unit)}{hint})")
    if spec_field.dimension == "dimensionless" and not unit_text:
        raise ValueError(f"{_expected(field)}, got {value!r} (a bare number: give its unit, "
                         f"ppm or %, e.g. '{number:g} %' or '{number:g} ppm')")
    return spec_field.gyro_field, float(number * unit.to(spec_field.unit).magnitude)


_QUANTITY_FIELDS = tuple(k for k, f in DATASHEET_FIELDS.items() if f.dimension is not None)


def is_datasheet(d) -> bool:
    """True if ``d`` is a mapping in the datasheet format, False for the Table 1 format.

    Told by the field names: a datasheet quantity ("range", "bias", ...) makes it a datasheet;
    anything else (Table 1 names such as "range_dps", unknown names) is left to the Table 1
    reader, whose messages name the right unit-suffixed field.

    Raises
    ------
    ValueError
        If the mapping mixes fields of the two formats.
    """
    if not isinstance(d, Mapping):
        return False
    sheet = [k for k in d if k in _QUANTITY_FIELDS]
    table = [k for k in d if k in FIELD_NAMES + OPTIONAL_FIELD_NAMES]
    if sheet and table:
        raise ValueError(f"spec: mixes the datasheet format ({', '.join(sheet)}) and the "
                         f"Table 1 format ({', '.join(table)}); use one of them")
    return bool(sheet)


def spec_from_datasheet(d: Mapping) -> GyroSpec:
    """A GyroSpec from a datasheet mapping in printed units.

    Parameters
    ----------
    d : mapping
        Fields of DATASHEET_FIELDS: name, range, bandwidth, bias, scale_factor_error and one of
        angle_random_walk / noise_density are required; bias_instability, rate_random_walk,
        accel_sensitivity and scale_factor default to 0; source and note are free text.

    Returns
    -------
    GyroSpec
        In Table 1's units. A bias given as a rate fills bias_dps (bias_pct_span 0), a bias in
        percent of span fills bias_pct_span.

    Raises
    ------
    ValueError
        Naming the field: missing, unknown, both noise fields, or a bad value (parse_quantity).
    """
    if not isinstance(d, Mapping):
        raise ValueError(f"datasheet: must be a mapping of fields, got {type(d).__name__}")
    for key in d:
        if key not in DATASHEET_FIELDS:
            raise ValueError(f"{key}: unknown datasheet field; allowed: "
                             f"{', '.join(DATASHEET_FIELDS)}")
    for key, f in DATASHEET_FIELDS.items():
        if f.requirement == "required" and key not in d:
            raise ValueError(f"{key}: missing field ({f.description} such as '{f.example}')")
    noise = [k for k in NOISE_FIELDS if k in d]
    if len(noise) != 1:
        raise ValueError(f"{'noise_density' if not noise else noise[1]}: give exactly one of "
                         f"angle_random_walk (e.g. '0.012 deg/sqrt(h)') and noise_density "
                         f"(e.g. '0.0035 (deg/s)/sqrt(Hz)'), got "
                         f"{'neither' if not noise else 'both'}")
    name = d["name"]
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"name: expected a non-empty string, got {name!r}")
    for key in ("source", "note"):
        if key in d and not isinstance(d[key], str):
            raise ValueError(f"{key}: expected free text (a string), got {d[key]!r}")
    values = {"name": name, "bias_pct_span": 0.0, "bias_dps": 0.0,
              "scale_factor_mV_per_dps": 0.0, "accel_sensitivity_dps_per_g": 0.0}
    for key in d:
        if DATASHEET_FIELDS[key].dimension is not None:
            gyro_field, value = parse_quantity(key, d[key])
            values[gyro_field] = value
    for key in ("range", "bandwidth"):
        if values[DATASHEET_FIELDS[key].gyro_field] == 0:
            raise ValueError(f"{_expected(key)}, got {d[key]!r}: must be > 0")
    return GyroSpec(**values)


def load_datasheet(path: str | Path) -> GyroSpec:
    """A GyroSpec from a JSON datasheet file in printed units.

    Raises
    ------
    ValueError
        If the file cannot be read, is not JSON, is not in the datasheet format, or a field is
        bad; the message names the file and the field.
    """
    path = Path(path)
    d = read_gyro_json(path)
    try:
        if not is_datasheet(d):
            raise ValueError("not a datasheet in printed units (no field among "
                             f"{', '.join(_QUANTITY_FIELDS)}); sensors.load_spec reads the "
                             "Table 1 format")
        return spec_from_datasheet(d)
    except ValueError as e:
        raise ValueError(f"gyro file {str(path)!r}: {e}") from None


# The example datasheets in data/gyros/, one per grade (invented but typical; see their
# "source" fields).
SHIPPED_DATASHEETS = ("consumer_mems", "tactical_fog", "navigation_rlg")


def datasheet_path(name: str) -> Path:
    """Path of a shipped example datasheet, data/gyros/<name>.json.

    Raises
    ------
    ValueError
        If ``name`` is not one of SHIPPED_DATASHEETS.
    """
    if name not in SHIPPED_DATASHEETS:
        raise ValueError(f"name: unknown shipped datasheet {name!r}; allowed: "
                         f"{', '.join(SHIPPED_DATASHEETS)}")
    return Path(str(resources.files(__package__).joinpath("data", "gyros", f"{name}.json")))
