"""Write notebooks/error_budget.ipynb (issue 5) with the helpers of scripts/make_notebooks.py.

    cd /work/main && .venv/bin/python /tmp/make_error_budget_nb.py

Paste-able into scripts/make_notebooks.py as error_budget() if the lead wants it kept there.
"""

import sys
from pathlib import Path

sys.path.insert(0, "scripts")
import nbformat  # noqa: E402
from make_notebooks import (nb_from, new_code_cell, new_markdown_cell,  # noqa: E402
                            parameters_cell)

HEADER = """\
# An error budget for your own gyro (the paper's Fig. 2 "custom variant")

**What it shows.** For one gyro -- a Table 1 name or your own JSON datasheet -- at a constant roll
rate omega_i and resultant acceleration a_r: each error source's |roll error| after 1 s, 10 s,
1 min and 1 h, from the closed forms and from the simulation side by side (left, log bars), and
the error against time on log-log axes with the 0.1 deg and 1 deg thresholds and the times at
which the total crosses them (right). The last section turns the paper's conclusion into a table
of times and degrees for the three Table 1 gyros, with and without bias correction.

**Closed forms** (`gyro_attitude.closed_form`, k = dK/K): bias -B t, acceleration -S a_r t,
scale factor -omega_i k t, all deterministic sources D(t) = -[(B + S a_r)(1 + k) + omega_i k] t,
noise a zero-mean error with standard deviation sigma(t) = N sqrt(t) (`noise = "sqrt_fs"`).

**How the sources are combined** (parameter `combine`, with `n_sigma` noise standard deviations):
`"linear"` (default) total = |D| + n_sigma sigma, an upper envelope of |error|; `"rss"`
sqrt(D^2 + (n_sigma sigma)^2), the RMS error for n_sigma = 1; `"worst_case"` |e_B| + |e_S| +
|e_K| + n_sigma sigma (signs unknown). A source's share is its magnitude over the sum of the four
(squares for `"rss"`). The crossing times solve total(t) = threshold exactly
(`closed_form.time_to_reach_s`).

**Simulation.** Fig. 4's experiment (`experiment.simulate`): one noise-free run per
deterministic source and one with all three, constant roll rate, at `fs_hz` up to
`simulate_max_s` (1 h at 200 Hz = 720,000 samples per run; a source whose datasheet value is 0 is
not run, its error is exactly 0); the roll error is unwrapped in time so that an accumulated error
beyond 180 deg reads like the closed form. Noise: `n_noise_runs` realisations at `fs_hz` up to
`noise_fs_max_s`, and for the longer horizons `n_noise_runs` realisations at `noise_long_fs_hz`:
under `"sqrt_fs"` sigma(t) = N sqrt(t) does not depend on the sample rate, and the low-rate batch
also covers the short horizons, so the notebook measures that instead of assuming it. The simulated
noise is the standard deviation over the realisations (relative standard error
1/sqrt(2(n - 1)), 7 % for 100 runs).

**Conventions** (the paper states none; each is a parameter below): as in the figure notebooks
(200 Hz here, 4 minor steps, exact quaternion update, coning on, span = 2 x range, bias and scale-factor
error at their positive datasheet maxima, sigma = N sqrt(fs), saturation on, no band limit,
g = 9.80665 m/s^2), except `disturbed_axes = [0]`: only the roll gyro carries errors. This is the
budget of one gyro; the closed forms are then exact at any angle, whereas with the paper's three
disturbed axes the Euler roll error picks up cross-axis coupling (+9 % for the MEMS bias at 10 s)
and means nothing once angles reach tens of degrees. Set `disturbed_axes = [0, 1, 2]` to see it.

**Bias correction.** "MEMS which previously underwent a bias correction" (Section 5): the bias at
`corrected_bias_fraction` = 1 % of its datasheet maximum (an assumption, not the paper's: the
in-run and temperature drift a turn-on calibration leaves, 36 deg/h for the MEMS) and, as the
bound, removed entirely (fraction 0).

**What the paper says** (Section 5). "Practically, the main sources of errors come from the gyros'
bias and their calibration error of the scale factor. [...] the bias can be corrected, although it
can have unpredictable evolutions due to the temperature of the environment. That is why we
recommend the usage of optical fiber gyros or gyro laser for the strap-down inertial applications
with long duration and high dynamics. For the applications that require a lower precision and are
performed at low speed we can use MEMS which previously underwent a bias correction."

**Datasheet file.** A JSON object with Table 1's field names (units in the names): `name`,
`range_dps`, `scale_factor_mV_per_dps`, `bandwidth_Hz`, `noise_density_dps_per_rtHz`,
`bias_pct_span`, `scale_factor_error_pct`, `accel_sensitivity_dps_per_g`; a missing or unknown
field, a wrong unit, a negative value or a file that is not JSON stops the notebook with a
ValueError naming the problem. Example: `lib/gyro_attitude/data/example_gyro.json`, an invented
tactical-grade gyro (not a real product). A relative path is relative to `notebooks/`."""

IMPORTS = """\
from IPython.display import Image, Markdown, display

from gyro_attitude import budget, experiment, plotting, report
from gyro_attitude.sensors import GYRO_NAMES, resolve_gyro"""

PARAMS = """\
gyro = "MEMS"             # a Table 1 name ("MEMS", "FOG", "laser") or a path to a JSON datasheet
rate_dps = 10.0           # constant input rate, roll axis [deg/s]
accel_ms2 = 10.0          # resultant acceleration a_r [m/s^2] (about 1 g)
horizons_s = [1.0, 10.0, 60.0, 3600.0]   # times at which the budget is read [s]
thresholds_deg = [0.1, 1.0]              # attitude errors whose crossing times are wanted [deg]
combine = "linear"        # total: "linear" |D| + n_sigma*sigma, "rss", "worst_case"
n_sigma = 1.0             # noise standard deviations counted in the total
simulate_max_s = 3600.0   # horizons up to this are simulated too (0: closed form only) [s]
n_noise_runs = 100        # noise realisations per batch (relative standard error 7 %)
noise_fs_max_s = 10.0     # noise simulated at fs_hz up to this horizon [s]
noise_long_fs_hz = 8.0    # sample rate of the noise runs for the longer horizons [Hz]
summary_rates_dps = [0.0, 10.0]   # roll rates of the summary table [deg/s]
corrected_bias_fraction = 0.01    # residual bias after correction / datasheet maximum
# constant-rate runs: the integrator is exact at any rate and N sqrt(t) does not depend on it
fs_hz = 200.0             # gyro sample rate, also the minor-step rate [Hz]
minor_steps = 4           # minor steps per attitude update (Savage's l)
taylor_order = None       # None: exact quaternion update; even int: Taylor truncation (Eq. 23)
coning = True             # include the coning term beta (Eq. 16)
seed = 5                  # noise seed
span = "full"             # "full": span is 2 x range; "range": span is the range
bias_fraction = 1.0       # realised bias / datasheet maximum, in [-1, 1]
scale_factor_fraction = 1.0   # realised dK/K / datasheet maximum, in [-1, 1]
accel_sensitivity_fraction = 1.0  # realised S / datasheet maximum, in [-1, 1]
noise = "sqrt_fs"         # noise discretisation, see gyro_attitude.sensors.NOISE_CONVENTIONS
saturate = True           # clip the output at +-range
bandlimit = False         # first-order low-pass at the gyro bandwidth
disturbed_axes = [0]      # axes whose gyros carry the errors (0 roll, 1 pitch, 2 yaw)
figure_path = None        # None: "../figures/budget-<name>" (writes .png and .svg)
results_path = None       # None: "../results/budget-<name>.csv"
"""

OPTIONS = """\
opts = experiment.run_options(span=span, bias_fraction=bias_fraction,
                              scale_factor_fraction=scale_factor_fraction,
                              accel_sensitivity_fraction=accel_sensitivity_fraction, noise=noise,
                              saturate=saturate, bandlimit=bandlimit,
                              disturbed_axes=disturbed_axes, minor_steps=minor_steps,
                              taylor_order=taylor_order, coning=coning, seed=seed)
spec = resolve_gyro(gyro)   # a bad datasheet stops here, with a ValueError naming the problem
name = budget.file_name(spec)
figure_path = figure_path or f"../figures/budget-{name}"
results_path = results_path or f"../results/budget-{name}.csv"
spec"""

RUN = """\
b = budget.error_budget(spec, rate_dps, accel_ms2, horizons_s, thresholds_deg, rule=combine,
                        n_sigma=n_sigma, fs_hz=fs_hz, conventions=opts["conventions"],
                        minor_steps=opts["minor_steps"], order=opts["order"],
                        coning=opts["coning"], seed=opts["seed"], simulate_max_s=simulate_max_s,
                        noise_fs_max_s=noise_fs_max_s, n_noise_runs=n_noise_runs,
                        noise_long_fs_hz=noise_long_fs_hz)
# wall times are in b.timings_s; not printed, so that a re-run leaves the executed copy unchanged
display(Markdown("Simulated: " + "; ".join(b.timings_s) + "."))"""

PLOT = """\
fig = budget.plot_budget(b)
png, svg = plotting.savefig(fig, figure_path)
display(Image(filename=png))"""

SUMMARY_MD = """\
## The three Table 1 gyros: how long until the roll error passes 0.1 deg and 1 deg?

Closed form (the simulation above agrees with it), same conventions, acceleration and combination
rule as above, at each rate of `summary_rates_dps`. Bias cases: *datasheet* (the maximum, as in
the paper), *corrected* (`corrected_bias_fraction` of it left), *ideal* (removed). A gyro given
as a datasheet file is added to the table. "Dominant" is the source with the largest share when
the last threshold is reached."""

SUMMARY = """\
gyros = list(GYRO_NAMES) + ([spec] if spec.name not in GYRO_NAMES else [])
summary = budget.summary_table(gyros, summary_rates_dps, accel_ms2,
                               {"datasheet": 1.0, "corrected": corrected_bias_fraction,
                                "ideal": 0.0},
                               thresholds_deg, rule=combine, n_sigma=n_sigma, fs_hz=fs_hz,
                               conventions=opts["conventions"])
display(Markdown(budget.summary_markdown(summary)))
display(Markdown("**Against the paper's recommendation:**\\n\\n"
                 + budget.summary_conclusion(summary, max(thresholds_deg))))"""

WRITE = """\
rows = budget.budget_rows(b) + budget.summary_rows(summary)
report.write_rows(results_path, rows)
display(Markdown(f"Wrote {len(rows)} rows to `{results_path}` and the figure to "
                 f"`{figure_path}.png` / `.svg`."))"""


def error_budget():
    cells = [
        new_markdown_cell(HEADER),
        new_code_cell(IMPORTS),
        parameters_cell(PARAMS),
        new_code_cell(OPTIONS),
        new_markdown_cell("## The budget\nClosed form and simulation at each horizon "
                          "(the expensive cell: a few seconds with the defaults, most of it the "
                          "1 h runs and the noise runs)."),
        new_code_cell(RUN),
        new_code_cell(PLOT),
        new_markdown_cell("## What we see\nComputed from the budget above (CF = closed form, "
                          "sim = simulation; signed deterministic errors, 1-sigma noise):"),
        new_code_cell("display(Markdown(budget.budget_markdown(b)))"),
        new_markdown_cell(SUMMARY_MD),
        new_code_cell(SUMMARY),
        new_markdown_cell("## Results file\n`budget.<name>.<source>.<t10s>_closed_form` / "
                          "`_simulated` / `_share`, `budget.<name>.time_to_<0.1deg>_s` "
                          "(inf: never; `_simulated`: nan if not reached within the simulated "
                          "span), and the summary as `budget.summary.<gyro>.<r10dps>.<case>.*`."),
        new_code_cell(WRITE),
    ]
    return nb_from(cells)


if __name__ == "__main__":
    path = Path("notebooks/error_budget.ipynb")
    path.write_text(nbformat.writes(error_budget()) + "\n")
    print("wrote", path)
