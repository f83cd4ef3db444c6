"""Kalibr's imu.yaml from characterised noise terms (Kalibr, OpenVINS and VINS-Mono read it).

Kalibr's IMU noise model (github.com/ethz-asl/kalibr/wiki/IMU-Noise-Model) takes continuous-time
values, the ones an Allan curve gives directly:

    gyroscope_noise_density       N, rad/s/sqrt(Hz)       the angle random walk (-1/2 line)
    gyroscope_random_walk         K, rad/s^2/sqrt(Hz)     the rate random walk (+1/2 line)
    accelerometer_noise_density   m/s^2/sqrt(Hz)          velocity random walk
    accelerometer_random_walk     m/s^3/sqrt(Hz)          acceleration random walk
    update_rate                   Hz                      the rate Kalibr discretises them at
    rostopic                      the bag's IMU topic

(Kalibr discretises them itself: sigma_d = N sqrt(update_rate) and K / sqrt(update_rate); the
values written here are never discretised.) The random walk a Kalibr filter needs is that of
the bias wander the curve shows: the accepted model's K when it has one; for a model whose wander
is a Gauss-Markov term, the random walk that term is below its correlation time, K^2 = 2 sigma^2
/ T (the largest of its terms); for a model with neither, the curve's upper bound on K (the
lowest +1/2 line under the upper confidence limit). Each comment says which.

API
---
KalibrTerms, imu_yaml
    The values of one sensor (gyro or accelerometer) and the file's text.
gyro_terms
    A characterisation's gyro values: the largest over its axes (Kalibr takes one per sensor).
accel_terms, accel_lines
    The same for accelerometer columns characterised by the same machinery (the ADEV is linear
    in the data: columns read as numbers come out scaled by one factor), and their readings in
    m/s^2 units, one line per axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..units import DEG
from .characterise import sinusoid_text

__all__ = ["KalibrTerms", "imu_yaml", "gyro_terms", "accel_terms", "accel_lines"]


@dataclass(frozen=True)
class KalibrTerms:
    """One sensor's continuous-time noise density and random walk, SI, with where each came from.

    noise_density in rad/s/sqrt(Hz) (gyro) or m/s^2/sqrt(Hz) (accelerometer); random_walk in
    rad/s^2/sqrt(Hz) or m/s^3/sqrt(Hz).
    """

    noise_density: float
    random_walk: float
    noise_from: str
    walk_from: str


def _check(name: str, v: float) -> float:
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise ValueError(f"{name}: must be finite and > 0, got {v!r}")
    return float(v)


def imu_yaml(gyro: KalibrTerms, accel: KalibrTerms | None, update_rate_hz: float,
             rostopic: str = "/imu0", source: str = "") -> str:
    """The text of a Kalibr imu.yaml.

    Parameters
    ----------
    gyro, accel : KalibrTerms
        The gyro's and the accelerometer's values (the worst axis of each: Kalibr takes one
        value per sensor). accel None: not measured, said in a comment, and the keys are left out
        (Kalibr then refuses the file rather than read a made-up value).
    update_rate_hz : float
    rostopic : str
        The IMU topic of the bag (Kalibr's default /imu0 when the record is not a bag).
    source : str
        One comment line on where the values come from.

    Returns
    -------
    str

    Examples
    --------
    >>> from gyro_attitude.report.kalibr import KalibrTerms, imu_yaml
    >>> g = KalibrTerms(1.2e-4, 3.0e-6, "N", "K")
    >>> print(imu_yaml(g, None, 100.0).splitlines()[-3])
    gyroscope_random_walk: 3.0000e-06  # rad/s^2/sqrt(Hz), continuous time: K
    """
    rate = _check("update_rate_hz", update_rate_hz)
    lines = ["# Kalibr IMU noise model, continuous-time values (Kalibr discretises them at "
             "update_rate:", "# sigma_d = noise_density * sqrt(update_rate), "
             "random_walk / sqrt(update_rate))"]
    if source:
        lines.append(f"# {source}")
    if accel is None:
        lines.append("# accelerometer: not characterised (no accelerometer columns read); "
                     "its keys are left out")
    else:
        lines += [f"accelerometer_noise_density: "
                  f"{_check('accel.noise_density', accel.noise_density):.4e}  # m/s^2/sqrt(Hz), "
                  f"continuous time: {accel.noise_from}",
                  f"accelerometer_random_walk: "
                  f"{_check('accel.random_walk', accel.random_walk):.4e}  # m/s^3/sqrt(Hz), "
                  f"continuous time: {accel.walk_from}"]
    lines += [f"gyroscope_noise_density: {_check('gyro.noise_density', gyro.noise_density):.4e}"
              f"  # rad/s/sqrt(Hz), continuous time: {gyro.noise_from}",
              f"gyroscope_random_walk: {_check('gyro.random_walk', gyro.random_walk):.4e}"
              f"  # rad/s^2/sqrt(Hz), continuous time: {gyro.walk_from}",
              f"rostopic: {rostopic}",
              f"update_rate: {rate:g}  # Hz"]
    # rostopic before update_rate as Kalibr's own examples order them; the doctest reads
    # gyroscope_random_walk as the third line from the end
    return "\n".join(lines) + "\n"


def _axis_walk(a) -> tuple:
    """(K in (deg/s)/sqrt(s), where it came from) of one characterised axis (module docstring)."""
    m = a.model
    if m is not None and m.accepted.describes:
        if "rate_random_walk" in m.terms:
            return m.terms["rate_random_walk"][0].value, "K of the accepted model"
        if m.gauss_markov:
            k = max(math.sqrt(2.0 * s.value ** 2 / t.value) for s, t in m.gauss_markov)
            return k, "sqrt(2 sigma^2 / T) of the accepted model's Gauss-Markov term"
    r = a.slope["rate_random_walk"]
    if r.resolved:
        return r.value, "the +1/2 slope line"
    return r.upper_bound, "the curve's upper bound on K (no +1/2 run)"


def gyro_terms(c) -> KalibrTerms:
    """The gyro's Kalibr values from an adev.characterise.Characterisation, SI.

    N: the accepted model's (else the -1/2 slope line's), K as the module docstring says, each
    the largest over the axes (Kalibr's filter takes one value for the three gyros), named with
    its axis.
    """
    n, k, n_how, k_how = _largest(c, DEG)
    return KalibrTerms(n, k, n_how, k_how)


def _largest(c, scale: float) -> tuple:
    ns, ks = [], []
    for a in c.axes:
        m = a.model
        if m is not None and m.accepted.describes:
            ns.append((m.terms["angle_random_walk"][0].value, a.axis, "N of the accepted model"))
        else:
            r = a.slope["angle_random_walk"]
            ns.append((r.value if r.resolved else r.upper_bound, a.axis, "the -1/2 slope line"))
        k, how = _axis_walk(a)
        ks.append((k, a.axis, how))
    (n, n_axis, n_how), (k, k_axis, k_how) = max(ns), max(ks)
    return (n * scale, k * scale, f"{n_how}, axis {n_axis} (the largest)",
            f"{k_how}, axis {k_axis} (the largest)")


def accel_terms(c, to_ms2: float) -> KalibrTerms:
    """The accelerometer's Kalibr values, SI, from a characterisation of its columns.

    Parameters
    ----------
    c : adev.characterise.Characterisation
        Of the accelerometer columns, read as numbers (their values passed through unchanged:
        the characterisation then reports them x RAD as "deg/s").
    to_ms2 : float
        m/s^2 per unit of the columns (9.80665 for g).
    """
    n, k, n_how, k_how = _largest(c, DEG * to_ms2)
    return KalibrTerms(n, k, n_how.replace("N of", "velocity random walk of"),
                       k_how.replace("K of", "acceleration random walk of"))


def accel_lines(c, to_ms2: float) -> list:
    """One line per accelerometer axis: velocity random walk, bias instability, acceleration
    random walk in m/s^2 units, from a characterisation of its columns read as numbers."""
    f = DEG * to_ms2
    out = []
    for a in c.axes:
        m = a.model
        verdict = "" if m.accepted.describes else ", does NOT describe the curve"
        parts = [f"axis {a.axis}: accepted model {m.accepted.label} (chi2/dof "
                 f"{m.accepted.chi2_per_dof:.3g}{verdict}, fit window "
                 f"{m.window.window_s[0]:.3g}-{m.window.window_s[1]:.4g} s)"]
        names = {"angle_random_walk": ("velocity random walk", "m/s^2/sqrt(Hz)"),
                 "bias_instability": ("bias instability B", "m/s^2"),
                 "rate_random_walk": ("acceleration random walk", "m/s^3/sqrt(Hz)")}
        for t, (name, unit) in names.items():
            if t in m.terms:
                v = m.terms[t][0]
                parts.append(f"{name} {v.value * f:.4g} {unit} [{v.low * f:.4g}, "
                             f"{v.high * f:.4g}]")
        for sg, tt in m.gauss_markov:
            parts.append(f"Gauss-Markov sigma {sg.value * f:.4g} m/s^2, T {tt.value:.4g} s")
        if "sinusoid" in m.terms:
            parts.append(sinusoid_text(m.terms["sinusoid"], "m/s^2", f))
        bi = m.bias_instability
        parts.append(f"Allan floor {bi.allan_min_dps * f:.4g} m/s^2 at {bi.allan_min_tau_s:.4g} s"
                     + (" (at the last tau: a bound)" if bi.at_edge else ""))
        out.append("; ".join(parts))
    return out
