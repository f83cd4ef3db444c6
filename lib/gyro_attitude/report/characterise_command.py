"""What `make characterise` runs on one recording: its flags, and the recording in, its files out.

    python scripts/characterise.py [--out DIR] [--name NAME] [--columns A,B,C] [--unit U]
        [--rate-hz F] [--time-column T] [--trim-s S] [--split-at-gaps]
        [--range "300 deg/s"] [--bandwidth "100 Hz"] [--scale-factor-error "0.1 %"]
        [--accel-sensitivity "0.01 (deg/s)/g"] [--datasheet base.json]
        [--fit-window TMIN,TMAX | --fit-window bandwidth] [--ci 0.683] [--allow-turns]
        [--sinusoid needed|always|never] [--time-unit U] [--topic T]
        [--accel-columns A,B,C --accel-unit g|m/s^2 | --no-accel] RECORDING

Reads RECORDING (recording.open_recording: .csv, .csv.gz, .npy, ROS bags), characterises it
(adev.characterise: overlapping ADEV with edf intervals, the fit window found above the sensor's
filter, the accepted noise model with Gauss-Markov terms, the IEEE 952 terms also read by slope
lines, a bias instability on every axis, the turn-on bias and its drift) and writes under DIR
(default ./characterised, never the repository's figures/ or results/ unless asked):

    figures/<name>-<axis>.png/.svg      the ADEV with its interval and the readings
    results/<name>-<axis>-adev.csv      the ADEV table
    results/<name>-<axis>-terms.csv     every reading, "not resolved" with its upper bound
    results/<name>-<axis>.json          a datasheet `make budget GYRO=...` reads
    results/<name>.txt                  the summary printed on the console
    results/<name>-imu.yaml             Kalibr's imu.yaml (continuous-time values; the
                                        accelerometer's when accelerometer columns are read)

The accelerometer columns of a CSV are found by their names (recording.sources.accel_columns: an
accelerometer word and a unit, g or m/s^2, as in "accel_x_g" or "acc_y_m_s2"; the console says
which were found), or named by --accel-columns with --accel-unit; --no-accel reads the gyros
only. They are characterised by the same machinery (read as numbers: the ADEV is linear in the
data, so their terms come out in their own unit, then in m/s^2): velocity random walk, bias
instability and acceleration random walk per axis on the console, and Kalibr's accelerometer
values in imu.yaml.

What a static record cannot tell (range, bandwidth, scale-factor error, g-sensitivity) comes
from the options or from the datasheet named by --datasheet (the options win); otherwise it is
marked not measured in the datasheet's note and left out of the budget. <name> defaults to the
recording's file name without its extensions.

The fit window is found from the data (where sigma*sqrt(tau) comes up to its white-noise
plateau, above the sensor's filter); --fit-window TMIN,TMAX gives it, and --fit-window bandwidth
starts it above a single-pole filter at the --bandwidth given (adev.fit_window.bandwidth_window:
where that filter holds the ADEV 1 % low, 12.0 / bandwidth seconds; the gyro's bandwidth, so the
accelerometer columns keep the window found from their data). --sinusoid says when the accepted
model may hold IEEE 952's sinusoid, a spectral line beside the noise (adev.noise_models): only
when no noise model describes the curve (needed, the default), always beside them, or never.

The same code characterises every recording of a lot (report.fleet_command, `make fleet`): the flags are
parsed by ``parser`` in both, and ``characterise_file`` does the work of one recording.

API
---
parser
    The command line's flags (argparse), RECORDING included.
recording_stem
    <name>'s default: the file's name without its extensions.
as_flags
    A library message with its keyword arguments named as the command's flags.
characterise_file
    One recording, characterised and written under a folder, or a ValueError naming the flag.
main
    The command: parse, characterise_file, print the summary and the paths; exit status.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["parser", "recording_stem", "as_flags", "characterise_file", "main"]

_EXTENSIONS = (".gz", ".csv", ".npy", ".bag", ".db3", ".mcap")


def recording_stem(path: "str | Path") -> str:
    """The file's name without its extensions (.gz, .csv, .npy, .bag, .db3, .mcap).

    Examples
    --------
    >>> recording_stem("logs/imu1_100Hz.csv.gz")
    'imu1_100Hz'
    """
    name = Path(path).name
    for ext in _EXTENSIONS:
        if name.lower().endswith(ext):
            name = name[:-len(ext)]
    return name or "recording"


def _window(text):
    if text is None or text == "bandwidth":
        return None
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"--fit-window: expected TMIN,TMAX in seconds or 'bandwidth', got "
                         f"{text!r}") from None
    return lo, hi


def _bandwidth_hz(args, base) -> "float | None":
    """The bandwidth the window starts above (--fit-window bandwidth), Hz, from --bandwidth or
    the --datasheet's bandwidth; None for any other window."""
    if args.fit_window != "bandwidth":
        return None
    from ..datasheet.values import parse_quantity
    text = args.bandwidth or (base or {}).get("bandwidth")
    if text is None and base is not None and "bandwidth_Hz" in base:
        return float(base["bandwidth_Hz"])
    if text is None:
        raise ValueError("--fit-window bandwidth: needs --bandwidth (a printed value with its "
                         "unit, e.g. \"330 Hz\") or a --datasheet with a bandwidth")
    try:
        return parse_quantity("bandwidth", text)[1]
    except ValueError as e:
        raise ValueError(f"--bandwidth: {e}") from None


# the library's keyword arguments, named in its messages, and the flags that set them here
_FLAGS = (("require_static=False", "--allow-turns"), ("split_at_gaps=True", "--split-at-gaps"),
          ("time_column=", "--time-column"), ("time_unit=", "--time-unit"),
          ("columns=", "--columns"), ("topic=", "--topic"), ("unit=", "--unit"),
          ("fit_window_s", "--fit-window"), ("bandwidth_hz", "--bandwidth"),
          ("rate_hz", "--rate-hz"), ("trim_s", "--trim-s"))


def as_flags(message: str) -> str:
    """A library message with its keyword arguments named as this command's flags.

    >>> as_flags("no time column found; give rate_hz")
    'no time column found; give --rate-hz'
    >>> as_flags("trim the record or pass require_static=False")
    'trim the record or pass --allow-turns'
    """
    import re
    for kw, flag in _FLAGS:
        message = re.sub(r"(?<![A-Za-z_])" + re.escape(kw) + (r"(?![A-Za-z_])" if
                                                               kw[-1].isalnum() else ""),
                         flag + ("" if kw[-1].isalnum() else " "), message)
    return message.replace(" =", "=").replace("  ", " ")


def parser() -> argparse.ArgumentParser:
    """The flags of `make characterise` (module docstring); RECORDING is positional."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recording", metavar="RECORDING")
    ap.add_argument("--out", default="characterised", help="folder for figures/ and results/")
    ap.add_argument("--name", default=None, help="name of the files and of the datasheet")
    ap.add_argument("--columns", default=None, help="column names, comma-separated")
    ap.add_argument("--unit", default=None,
                    help="any angular rate (deg/s, mdeg/s, rad/s, deg/h, ...) or angle per "
                    "sample (rad, deg, rad/sample)")
    ap.add_argument("--rate-hz", type=float, default=None, help="sample rate if no time column")
    ap.add_argument("--time-column", default=None)
    ap.add_argument("--trim-s", type=float, default=0.0, help="seconds dropped at the start")
    ap.add_argument("--split-at-gaps", action="store_true")
    for f in ("range", "bandwidth", "scale-factor-error", "accel-sensitivity"):
        ap.add_argument(f"--{f}", default=None, help="a printed value with its unit")
    ap.add_argument("--datasheet", default=None, help="a datasheet for what is not measured")
    ap.add_argument("--fit-window", default=None,
                    help="TMIN,TMAX of the fit, s; or 'bandwidth': above a single-pole filter "
                    "at --bandwidth")
    ap.add_argument("--ci", type=float, default=None, help="confidence level (default 0.683)")
    ap.add_argument("--sinusoid", default="needed", choices=("needed", "always", "never"),
                    help="when the accepted model may hold a sinusoid (a spectral line, IEEE "
                    "952 C.8): only when no noise model describes the curve (default), always, "
                    "never")
    ap.add_argument("--allow-turns", action="store_true",
                    help="characterise a record in which a turn is detected (reported)")
    ap.add_argument("--time-unit", default=None, help="s, ms, us, ns of integer time stamps")
    ap.add_argument("--topic", default=None, help="the sensor_msgs/Imu topic of a bag")
    ap.add_argument("--accel-columns", default=None,
                    help="accelerometer column names, comma-separated (CSV)")
    ap.add_argument("--accel-unit", default=None, choices=("g", "m/s^2"),
                    help="the accelerometer columns' unit (needed with --accel-columns)")
    ap.add_argument("--no-accel", action="store_true",
                    help="read the gyro columns only, not the accelerometer columns the names "
                         "show")
    return ap


def _accel_columns(args, path, log) -> tuple:
    """(accelerometer columns, their unit) to read: as the flags name them, else as the CSV's
    column names show them (recording.sources.accel_columns), else ((), None)."""
    from ..recording.sources import accel_columns
    if args.accel_columns:
        if args.no_accel:
            raise ValueError("--no-accel: contradicts --accel-columns; give one of them")
        if args.accel_unit is None:
            raise ValueError("--accel-unit: needed with --accel-columns (g or m/s^2)")
        return tuple(args.accel_columns.split(",")), args.accel_unit
    if args.no_accel:
        return (), None
    found = accel_columns(str(path))
    if found is None:
        if args.accel_unit is not None:
            raise ValueError("--accel-unit: no column is named as an accelerometer; name them "
                             "with --accel-columns")
        return (), None
    cols, unit = found
    if args.accel_unit is not None and args.accel_unit != unit:
        raise ValueError(f"--accel-unit: {args.accel_unit} given, but the column names "
                         f"{', '.join(cols)} say {unit}")
    log(f"characterise: accelerometer columns {', '.join(cols)} in {unit}, from their names "
        "(--accel-columns to choose others, --no-accel for the gyros only)")
    return cols, unit


def characterise_file(args: argparse.Namespace, *, progress: "bool | None" = None,
                      log=None) -> tuple:
    """Characterise ``args.recording`` and write its files under ``args.out``.

    Parameters
    ----------
    args : argparse.Namespace
        As ``parser().parse_args`` gives it.
    progress : bool, optional
        characterise's progress line (None: after a few seconds).
    log : callable, optional
        Receives the notes the command writes to stderr (default: stderr).

    Returns
    -------
    result : characterise.Characterisation
    paths : dict
        report.characterise.write_outputs's paths, "kalibr": the imu.yaml, and
        "accelerometer": the accelerometer's lines for the console (empty when no accelerometer
        column is read).

    Raises
    ------
    ValueError
        Naming the flag or the file: nothing is written then (the datasheets are written and
        read back before anything is written to disk).

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> folder = tempfile.mkdtemp()
    >>> path = os.path.join(folder, "rest.npy")
    >>> np.save(path, np.random.default_rng(0).normal(0.0, 0.01, (20_000, 3)))
    >>> args = parser().parse_args([path, "--unit", "deg/s", "--rate-hz", "100",
    ...                             "--out", os.path.join(folder, "out")])
    >>> result, paths = characterise_file(args, progress=False)
    >>> [a.axis for a in result.axes]
    ['column 0', 'column 1', 'column 2']
    >>> paths["column 0"]["datasheet"].name
    'rest-column_0.json'
    """
    import matplotlib
    matplotlib.use("Agg")
    from ..adev.characterise import characterise
    from ..gyros import read_gyro_json
    from ..recording import open_recording
    from . import characterise as report

    if log is None:
        def log(text):
            print(text, file=sys.stderr)
    path = Path(args.recording)
    if not (path.is_file() or path.is_dir()):       # a ROS 2 bag is a folder
        raise ValueError(f"no such file: {path}")
    given = {"range": args.range, "bandwidth": args.bandwidth,
             "scale_factor_error": args.scale_factor_error,
             "accel_sensitivity": args.accel_sensitivity}
    base = read_gyro_json(args.datasheet) if args.datasheet else None
    if base is not None and not isinstance(base, dict):
        raise ValueError(f"--datasheet: {args.datasheet} is not a JSON object")
    bandwidth_hz = _bandwidth_hz(args, base)
    rec = open_recording(path, columns=args.columns.split(",") if args.columns else None,
                         unit=args.unit, rate_hz=args.rate_hz,
                         time_column=args.time_column, trim_s=args.trim_s,
                         split_at_gaps=args.split_at_gaps, time_unit=args.time_unit,
                         topic=args.topic, require_static=not args.allow_turns)
    if len(rec.segments) > 1:
        # split at gaps: every segment, their Allan variances combined per tau by edf
        log(f"characterise: {len(rec.segments)} segments (samples "
            + ", ".join(f"{s.start}..{s.start + s.n_samples - 1}" for s in rec.segments)
            + "): characterised together, each segment's ADEV combined per tau by its edf")
    kw = {"sinusoid": args.sinusoid, **({} if args.ci is None else {"ci": args.ci})}
    result = characterise(rec, fit_window_s=_window(args.fit_window), bandwidth_hz=bandwidth_hz,
                          progress=progress, **kw)
    name = args.name or recording_stem(path)
    # the datasheets, written once and read back by datasheet.write_datasheet, before
    # anything is written to disk
    sheets = {a.axis: report.datasheet(result, a, f"{name} {a.axis}", path.name, given, base)
              for a in result.axes}
    paths = report.write_outputs(result, args.out, name, path.name, sheets=sheets)
    from ..results_contract import atomic_write_text
    from .kalibr import accel_lines, accel_terms, gyro_terms, imu_yaml
    accel, accel_text = None, []
    accel_cols, accel_unit = _accel_columns(args, path, log)
    if accel_cols:
        from ..units import G0
        to_ms2 = G0 if accel_unit == "g" else 1.0
        # read as numbers: "rad/s" passes the values through unchanged; the turn test is
        # the gyro's (an angle), which the gyro columns have passed already
        arec = open_recording(path, columns=list(accel_cols), unit="rad/s",
                              rate_hz=args.rate_hz, time_column=args.time_column,
                              trim_s=args.trim_s, split_at_gaps=args.split_at_gaps,
                              time_unit=args.time_unit, topic=args.topic,
                              require_static=False)
        ares = characterise(arec, fit_window_s=_window(args.fit_window), progress=progress,
                            **kw)
        accel = accel_terms(ares, to_ms2)
        accel_text = accel_lines(ares, to_ms2)
    topic = args.topic or "/imu0"
    paths["kalibr"] = atomic_write_text(
        Path(args.out) / "results" / f"{report.file_stem(name)}-imu.yaml",
        imu_yaml(gyro_terms(result), accel, result.fs_hz, topic,
                 f"characterised from {path.name}"))
    paths["accelerometer"] = accel_text
    return result, paths


def main(argv=None) -> int:
    """`make characterise`: exit status 0, or 2 with the message on stderr."""
    args = parser().parse_args(argv)
    from . import characterise as report
    try:
        result, paths = characterise_file(args)
    except ValueError as e:
        print(f"characterise: {as_flags(str(e))}", file=sys.stderr)
        return 2
    print(as_flags(report.summary_text(result)), end="")
    if paths["accelerometer"]:
        print("accelerometer (the same machinery, in m/s^2):")
        for line in paths["accelerometer"]:
            print(f"  {line}")
    print(f"written under {Path(args.out).resolve()}:")
    for axis, p in paths.items():
        if axis == "summary":
            print(f"  summary: {p}")
            continue
        if axis in ("kalibr", "accelerometer"):
            continue
        print(f"  {axis}: {p['figure'].name}, {p['adev'].name}, {p['terms'].name}, "
              f"{p['datasheet'].name}")
    print(f"  Kalibr: {paths['kalibr'].name}")
    first = next(v for k, v in paths.items()
                 if k not in ("summary", "kalibr", "accelerometer"))["datasheet"]
    print(f"budget the unit on the bench: make budget GYRO={first}")
    return 0
