"""Write notebooks/noise_statistics.ipynb and notebooks/three_axes.ipynb (issue 5).

    cd /work/main && .venv/bin/python /tmp/issue5/make_issue5_notebooks.py [--check]

Kept outside the repository (only the notebooks were to be touched); the two builder functions
can be folded into scripts/make_notebooks.py's all_notebooks() as they are.
"""

import sys
from pathlib import Path

sys.path.insert(0, "scripts")
import nbformat  # noqa: E402
from make_notebooks import (COMMON_PARAMS, CONVENTIONS_MD, RUN_OPTIONS,  # noqa: E402
                            nb_from, new_code_cell, new_markdown_cell, parameters_cell)

ROOT = Path.cwd()

OPTIONS_NO_SPEC = RUN_OPTIONS + """specs = [get_gyro(g) for g in gyros]
opts"""


# Both studies run at 200 Hz: constant-rate runs, which the integrator follows exactly at any
# rate, and under "sqrt_fs" the noise law N sqrt(t) does not depend on the rate either; a
# quarter of the figure notebooks' samples keeps the 1,000-run ensembles to seconds.
CONVENTIONS_200_HZ = CONVENTIONS_MD.replace(
    "sample rate `fs_hz` = 1 kHz (twice the laser's 500 Hz bandwidth)",
    "sample rate `fs_hz` = 200 Hz here (these are constant-rate runs, which the integrator "
    "follows exactly at any rate, and the noise law N sqrt(t) does not depend on it; the figure "
    "notebooks use 1 kHz)")


def at_200_hz(params: str) -> str:
    old = "fs_hz = 1000.0            # gyro sample rate, also the minor-step rate [Hz]"
    assert old in params
    return params.replace(old, "fs_hz = 200.0             # gyro sample rate, also the "
                               "minor-step rate [Hz]")


def noise_statistics():
    header = f"""# Noise statistics: 1,000 realisations of the noise-only roll error

**What it shows.** The paper's Figs. 5-7 each draw one realisation of the roll error due to noise
alone. Here each gyro of Table 1 gets 1,000 seeded realisations of the same experiment (noise the
only error source of Eq. 1), and their mean and +-1 sigma / +-3 sigma envelopes (shaded) are set
against the closed-form law sigma = N sqrt(t) (dashed / dotted, N the noise density), with a few
realisations drawn thin. One panel per gyro (their noise errors differ by orders of magnitude);
the last panel puts the three standard deviations on one log-log scale.

**Conditions.** omega_i = 0 deg/s, 10 s, noise only (the acceleration does not enter with
S a_r switched off); the roll channel. Realisations run vectorised in chunks of `chunk_size`, each
chunk seeded from `SeedSequence(seed + i).spawn(...)` for gyro i, so the numbers are identical on
every run. The empirical std (ddof = 1) is compared with the closed form at 1, 5 and 10 s against
the chi-distribution 95 % interval for n realisations; the fraction of realisations beyond
3 sigma at 10 s against the normal law's 0.27 %. Equations: `gyro_attitude.statistics`.

{CONVENTIONS_200_HZ}

**What the paper says.** "As the noise triggered errors we notice that they are comparable in the
cases of Gyro MEMS and FOG and they are 3 orders of magnitude smaller for the Gyro laser." (about
the noise-only panels of Figs. 5-7; no number is quoted)."""
    params = ('gyros = ["MEMS", "FOG", "laser"]\n'
              'n_realisations = 1000    # seeded noise realisations per gyro\n'
              'chunk_size = 20          # realisations simulated together (bounds memory)\n'
              'rate_dps = 0.0           # input rate, roll axis [deg/s]\n'
              'duration_s = 10.0\n'
              'times_s = [1.0, 5.0, 10.0]   # where the std is compared with the closed form [s]\n'
              'level = 0.95             # level of the chi / binomial intervals\n'
              'n_sigma_exceed = 3.0     # exceedance threshold, in closed-form sigmas\n'
              'n_show = 5               # realisations drawn thin\n'
              + at_200_hz(COMMON_PARAMS.format(seed=2024, fig="noise_statistics")))
    cells = [
        new_markdown_cell(header),
        new_code_cell("from IPython.display import Image, Markdown, display\n\n"
                      "from gyro_attitude import experiment, plotting, report, statistics\n"
                      "from gyro_attitude.sensors import get_gyro"),
        parameters_cell(params),
        new_code_cell(OPTIONS_NO_SPEC),
        new_code_cell("studies = statistics.noise_studies(\n"
                      "    specs, n_realisations=n_realisations, duration_s=duration_s, "
                      "fs_hz=fs_hz,\n"
                      "    rate_dps=rate_dps, times_s=times_s, level=level, "
                      "n_sigma_exceed=n_sigma_exceed,\n"
                      "    n_show=n_show, chunk_size=chunk_size, **opts)"),
        new_markdown_cell("Per gyro: empirical mean and +-1 sigma / +-3 sigma envelopes (shaded), "
                          "the closed form +-N sqrt(t) and +-3 N sqrt(t) (black), and the first "
                          "realisations (grey). Last panel: the empirical std of each gyro on a "
                          "log-log scale, where the closed form is a line of slope 1/2."),
        new_code_cell('fig = statistics.plot_envelopes(\n'
                      '    studies, title=f"Noise-only roll error: {n_realisations} seeded '
                      'realisations per gyro, "\n'
                      '                   f"$\\\\omega_i$ = {rate_dps:g} deg/s, {duration_s:g} s")\n'
                      'png, svg = plotting.savefig(fig, figure_path)\n'
                      'display(Image(filename=png))'),
        new_markdown_cell("## What we see\nComputed from the ensembles above (the same numbers "
                          "as results/noise_statistics.csv):"),
        new_code_cell("rows = statistics.noise_rows(studies)\n"
                      "report.write_rows(results_path, rows)\n"
                      "display(Markdown(statistics.noise_markdown(rows, list(studies))))"),
    ]
    return nb_from(cells)


def three_axes():
    header = f"""# Three axes: roll, pitch and yaw errors, and gimbal lock near 90 deg pitch

**What it shows.** The paper reports only the roll channel, because "the error level is
approximately the same for the three attitude axes". Here the same constant rate is applied on
one body axis at a time (roll, then pitch, then yaw, each a separate run from the identity
attitude), with all errors and with each error source alone, and the final error of the excited
channel (roll error for a roll rate, pitch for pitch, yaw for yaw) is compared across the axes
(first figure; bars per axis, the black tick the first-order closed form, the same for every
axis; second figure: the same runs over time, noise-free). With noise on, the bar is the rms over `n_realisations` seeded realisations: for the FOG
the noise is as large as the deterministic error and one realisation per axis would make the
comparison a coin toss. The attitude error is also measured representation-free, as the angle of
the rotation q_clean^-1 (x) q_disturbed.

The third figure drives pitch up to and through 90 deg (9 deg/s for 10 s ends at 90 deg;
10 deg/s crosses it at 9 s), where the ZYX Euler angles are singular: roll and yaw errors blow up
(gimbal lock, an error of the Euler representation), while the rotation-angle error stays smooth.

**Conditions** (paper, Section 4, for roll): a_r = 10 m/s^2 (about 1 g), 10 s; rates 10 and
50 deg/s (the paper's Fig. 8-10 rate and the end of its sweep). The paper applied "successive
non-null angular speed signals on the three inputs"; its profile timing is not given. Separate
runs per axis are used here because composed one after another, a body pitch rotation after a
100 deg roll no longer maps onto the Euler pitch channel alone. Equations:
`gyro_attitude.three_axes`.

{CONVENTIONS_200_HZ}
Here the excited channel is roll, pitch or yaw as stated.

**What the paper says.** "In order to ease the error calculus and prevent the interference between
the three attitude channels, there were applied successive non-null angular speed signals on the
three inputs. Because the error level is approximately the same for the three attitude axes, we
will further work on the errors from just one channel, the roll." (Section 4; no number is
given)."""
    params = ('gyros = ["MEMS", "FOG", "laser"]\n'
              'rates_dps = [10.0, 50.0]     # constant rate on the excited axis [deg/s]\n'
              'headline_rate_dps = 10.0     # the rate of three_axes.max_ratio [deg/s]\n'
              'sources = ["bias", "accel", "noise", "scale_factor", "no_noise", "all"]  '
              '# see three_axes.SOURCES\n'
              'accel_ms2 = 10.0         # resultant acceleration [m/s^2]\n'
              'duration_s = 10.0\n'
              'n_realisations = 100     # noise realisations per axis and rate (noisy source '
              'sets)\n'
              'chunk_size = 20          # realisations simulated together (bounds memory)\n'
              'history_times_s = [2.0, 4.0, 6.0, 8.0, 10.0]   # when the noise-free ratio is '
              'also read [s]\n'
              'gimbal_rates_dps = [9.0, 10.0]   # pitch rates reaching / crossing 90 deg '
              '[deg/s]\n'
              + at_200_hz(COMMON_PARAMS.format(seed=55, fig="three_axes"))
              + 'history_figure_path = "../figures/three_axes_history"\n'
              'gimbal_figure_path = "../figures/three_axes_gimbal"\n')
    cells = [
        new_markdown_cell(header),
        new_code_cell("from IPython.display import Image, Markdown, display\n\n"
                      "from gyro_attitude import experiment, plotting, report, three_axes\n"
                      "from gyro_attitude.sensors import get_gyro"),
        parameters_cell(params),
        new_code_cell(OPTIONS_NO_SPEC),
        new_code_cell("run_kw = dict(conventions=opts[\"conventions\"], "
                      "minor_steps=opts[\"minor_steps\"],\n"
                      "              order=opts[\"order\"], coning=opts[\"coning\"])\n"
                      "comparisons = {s.name: three_axes.compare_axes(\n"
                      "                   s, rates_dps, sources, duration_s, accel_ms2, fs_hz,\n"
                      "                   n_realisations=n_realisations, seed=seed + i, "
                      "chunk_size=chunk_size, **run_kw)\n"
                      "               for i, s in enumerate(specs)}"),
        new_markdown_cell("Final error of the excited channel after 10 s, per error source "
                          "(columns: gyros, each on its own log scale; rows: rates)."),
        new_code_cell('fig = three_axes.plot_axes_comparison(\n'
                      '    comparisons, title=f"Final excited-channel error, rate on one axis at '
                      'a time, a_r = {accel_ms2:g} m/s$^2$ "\n'
                      '                       f"(noisy sources: rms of {n_realisations} '
                      'realisations)")\n'
                      'png, svg = plotting.savefig(fig, figure_path)\n'
                      'display(Image(filename=png))'),
        new_markdown_cell("The same single-axis runs over time, every error but noise, at the "
                          "headline rate: |excited-channel error| per axis, the rotation-angle "
                          "error (the same for the three runs) and the first-order closed form "
                          "(log scale; the dotted line marks 90 deg clean pitch)."),
        new_code_cell("histories = {s.name: three_axes.axis_histories(s, headline_rate_dps, "
                      "duration_s, accel_ms2, fs_hz,\n"
                      "                                              seed=seed + i, **run_kw)\n"
                      "             for i, s in enumerate(specs)}\n"
                      'fig = three_axes.plot_axis_histories(\n'
                      '    histories, title=f"Excited-channel error vs time, {headline_rate_dps:g} '
                      'deg/s on one axis at a time, "\n'
                      '                     f"a_r = {accel_ms2:g} m/s$^2$, no noise")\n'
                      'png, svg = plotting.savefig(fig, history_figure_path)\n'
                      'display(Image(filename=png))'),
        new_markdown_cell("Pitch rates that take the attitude to and through 90 deg pitch, all "
                          "errors on: |Euler errors| per channel and the rotation-angle error "
                          "(log scale; the dotted line marks 90 deg clean pitch)."),
        new_code_cell("gimbal = {s.name: three_axes.gimbal_study(s, gimbal_rates_dps, duration_s, "
                      "accel_ms2, fs_hz,\n"
                      "                                        seed=seed + i, **run_kw)\n"
                      "          for i, s in enumerate(specs)}\n"
                      'fig = three_axes.plot_gimbal_lock(\n'
                      '    gimbal, title="Gimbal lock: pitch rate to / through 90 deg pitch, all '
                      'errors, "\n'
                      '                  f"a_r = {accel_ms2:g} m/s$^2$")\n'
                      'png, svg = plotting.savefig(fig, gimbal_figure_path)\n'
                      'display(Image(filename=png))'),
        new_markdown_cell("## What we see\nComputed from the runs above (the same numbers as "
                          "results/three_axes.csv):"),
        new_code_cell("rows = three_axes.axes_rows(comparisons, headline_rate_dps=headline_rate_dps)\n"
                      "rows += three_axes.history_rows(histories, history_times_s)\n"
                      "rows += three_axes.gimbal_rows(gimbal)\n"
                      "report.write_rows(results_path, rows)\n"
                      "display(Markdown(three_axes.three_axes_markdown(rows, list(comparisons),\n"
                      "                                                headline_rate_dps, "
                      "duration_s)))"),
    ]
    return nb_from(cells)


if __name__ == "__main__":
    # scripts/make_notebooks.py writes and checks these with every other notebook
    for name, nb in (("noise_statistics", noise_statistics()), ("three_axes", three_axes())):
        (ROOT / "notebooks" / f"{name}.ipynb").write_text(nbformat.writes(nb) + "\n")
