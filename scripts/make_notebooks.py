"""Write every notebook: the figure notebooks notebooks/fig03.ipynb, fig05.ipynb ...
fig17.ipynb and notebooks/discrepancies.ipynb from this file, and the studies beyond the paper
from scripts/notebook_builders/ (allan, error_budget, noise_statistics, three_axes, sensitivity).

    python scripts/make_notebooks.py          # (re)write them
    python scripts/make_notebooks.py --check  # exit 1 if a committed notebook differs

The notebooks are the readable source; this script keeps their common shape (header, one
`parameters` cell, a few library calls, the plot, a computed conclusion) in one place. All
computation lives in lib/gyro_attitude. tests/test_notebooks.py runs --check.
"""

import sys
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

ROOT = Path(__file__).resolve().parents[1]

CONVENTIONS_MD = """\
**Conventions** (the paper states none of these; each is a parameter below):
sample rate `fs_hz` = 1 kHz (twice the laser's 500 Hz bandwidth), `minor_steps` = 4 minor steps
per attitude update, exact quaternion update (`taylor_order = None`), coning term on; span =
2 x range (`span = "full"`, the text's "length of the measurement interval"); bias and scale-factor
error at their positive datasheet maxima (fractions +1); noise samples with sigma = N sqrt(fs)
(`noise = "sqrt_fs"`); output saturated at the range; no band limit; g = 9.80665 m/s^2.
The same B, S and dK/K act on all three axes, with independent noise per axis.
Error = attitude from clean rates minus attitude from gyro output, roll channel, wrapped to
(-180, 180] deg."""

COMMON_PARAMS = """\
fs_hz = 1000.0            # gyro sample rate, also the minor-step rate [Hz]
minor_steps = 4           # minor steps per attitude update (Savage's l)
taylor_order = None       # None: exact quaternion update; even int: Taylor truncation (Eq. 23)
coning = True             # include the coning term beta (Eq. 16)
seed = {seed}                  # noise seed
span = "full"             # "full": span is 2 x range; "range": span is the range
bias_fraction = 1.0       # realised bias / datasheet maximum, in [-1, 1]
scale_factor_fraction = 1.0   # realised dK/K / datasheet maximum, in [-1, 1]
noise = "sqrt_fs"         # noise discretisation, see gyro_attitude.sensors.NOISE_CONVENTIONS
saturate = True           # clip the output at +-range
bandlimit = False         # first-order low-pass at the gyro bandwidth
disturbed_axes = [0, 1, 2]    # axes whose gyros carry the errors (0 roll, 1 pitch, 2 yaw)
figure_path = "../figures/{fig}"      # writes .png and .svg
results_path = "../results/{fig}.csv"
"""

# the notebook's flat parameters -> validated simulate() options (shared by every notebook
# whose parameters cell is built from COMMON_PARAMS)
RUN_OPTIONS = """\
opts = experiment.run_options(span=span, bias_fraction=bias_fraction,
                              scale_factor_fraction=scale_factor_fraction, noise=noise,
                              saturate=saturate, bandlimit=bandlimit,
                              disturbed_axes=disturbed_axes, minor_steps=minor_steps,
                              taylor_order=taylor_order, coning=coning, seed=seed)
"""

OPTIONS = RUN_OPTIONS + """spec = get_gyro(gyro)
spec"""

WHAT_WE_SEE = ("## What we see\nReproduced final values (t = 10 s) next to the paper's, computed "
               "from the runs above. Why they differ is worked out in "
               "[discrepancies.ipynb](discrepancies.ipynb) and the table results/comparison.md.")

SAVE_AND_SHOW = ('png, svg = plotting.savefig(fig, figure_path)\n'
                 'display(Image(filename=png))')

IMPORTS = """\
from IPython.display import Image, Markdown, display

from gyro_attitude import experiment, plotting, report
from gyro_attitude.sensors import ErrorSources, get_gyro"""

GYRO_TEXT = {"MEMS": "Gyro MEMS", "FOG": "FOG", "laser": "Gyro laser"}

BREAKDOWN = {
    "fig05": ("MEMS", 0.0, False, 5, "This results in a deviation of -2.018 degrees in 10 s for "
              "MEMS sensor [...]. An important percentage from the error induced by the Gyro "
              "MEMS is due to the sensor's acceleration sensitivity which produces an error of "
              "-0.0168 degrees in 10 s, for an acceleration of approximately 1g."),
    "fig06": ("FOG", 0.0, False, 6, "[...] -10^-3 degrees for FOG [...]. For optical gyros, the "
              "error produced by the bias in 10 s is comparable with the one produced by noise."),
    "fig07": ("laser", 0.0, False, 7, "[...] and -3.98·10^-6 degree for Gyro laser. [...] As the "
              "noise triggered errors [...] they are 3 orders of magnitude smaller for the Gyro "
              "laser."),
    "fig08": ("MEMS", 10.0, True, 8, "We notice that the errors resulted from the wrong "
              "calibration of the scale factor equal -0.4 degrees for Gyro MEMS [...]"),
    "fig09": ("FOG", 10.0, True, 9, "[...] almost one order of magnitude smaller at FOG "
              "(-0.0824 degrees) [...]"),
    "fig10": ("laser", 10.0, True, 10, "[...] and three orders of magnitude smaller for Gyro "
              "laser (-2.1·10^-4 degrees)."),
}

SURFACE = {
    # fig: (gyro, sources, sweep, what, points, quote)
    "fig11": ("MEMS", "all", "rate", "total", ("m50", "p50"),
              "Thus, for Gyro MEMS the error after 10 s is ε = -0.2178 degrees at ωi = -50°/s "
              "and ε = -4.0216 degrees at ωi = 50°/s. [...] At Gyro MEMS we see an error "
              "compensation with the angular velocity getting to -50°/s (due to a large positive "
              "value of the bias)."),
    "fig12": ("FOG", "all", "rate", "total", ("m50", "p50"),
              "For FOG, after 10 s at ωi = -50°/s the error is positive ε = 0.0389 degrees, and "
              "at ωi = 50°/s it is negative, ε = -0.0411 degrees."),
    "fig13": ("laser", "all", "rate", "total", ("m50", "p50"),
              "[...] positive error values for Gyro laser, ε = 0.001037 degrees at ωi = -50°/s "
              "after 10 s, and negative error values ε = -0.001042 degrees for ωi = 50°/s."),
    "fig14": ("MEMS", "scale_factor", "rate", "scale", ("m50", "p50"),
              "The maximum error values result in the negative value for ωi = 50°/s and in "
              "positive value for ωi = -50°/s, after 10 s of simulation. Thus, for Gyro MEMS we "
              "have ε = -2 degrees and ε = 2 degrees [...]"),
    "fig15": ("FOG", "scale_factor", "rate", "scale", ("m50", "p50"),
              "[...] for FOG ε = -0.04 degrees and ε = 0.04 degrees [...]"),
    "fig16": ("laser", "scale_factor", "rate", "scale", ("m50", "p50"),
              "[...] and for Gyro laser ε = -0.001039 degrees and ε = 0.001039 degrees."),
    "fig17": ("MEMS", "accel", "accel", "accel", ("a50",),
              "The maximum value of the attitude error is -0.08 degrees and corresponds to "
              "a_r = 50 m/s^2."),
}


def nb_from(cells):
    nb = new_notebook(cells=cells)
    nb.metadata = {
        "kernelspec": {"display_name": "Python 3 (gyro-attitude)", "language": "python",
                       "name": "gyro-attitude"},
        "language_info": {"name": "python"},
    }
    for i, c in enumerate(nb.cells):   # stable ids: no random churn in diffs
        c["id"] = f"cell-{i:02d}"
    return nb


def parameters_cell(src):
    c = new_code_cell(src)
    c.metadata["tags"] = ["parameters"]
    return c


def fig03():
    header = f"""# Paper Fig. 3: the gyro model's output for the three gyros

**What it shows.** The disturbed rate that Eq. 1, omega = (omega_i + S a_r + B + nu)(1 + dK/K),
produces for each gyro of Table 1, next to the clean input, with every error source on.

**Conditions** (paper): omega_i = 10 deg/s, a_r = 10 m/s^2 (about 1 g); one axis shown (roll).
The duration of the paper's plot is not stated; 10 s here.

{CONVENTIONS_MD}

**What the paper says.** "Thus, analyzing the amplitudes touched by noise we conclude that the
laser gyro and fiber optic gyro are less noisy than MEMS gyro. There is also to be mentioned the
powerful influence of the other errors, especially the bias and the miss calibration error of the
scale factor, on the signal applied at MEMS sensor input." No number is quoted."""
    params = ('gyros = ["MEMS", "FOG", "laser"]\nrate_dps = 10.0          # input rate, roll axis '
              '[deg/s]\naccel_ms2 = 10.0         # resultant acceleration [m/s^2]\n'
              'duration_s = 10.0\n' + COMMON_PARAMS.format(seed=3, fig="fig03"))
    cells = [
        new_markdown_cell(header),
        new_code_cell(IMPORTS),
        parameters_cell(params),
        new_code_cell('opts = experiment.run_options(span=span, bias_fraction=bias_fraction,\n'
                      '                              scale_factor_fraction=scale_factor_fraction,'
                      ' noise=noise,\n                              saturate=saturate, '
                      'bandlimit=bandlimit, disturbed_axes=disturbed_axes,\n'
                      '                              seed=seed)\nspecs = [get_gyro(g) for g in gyros]\n'
                      'outputs = {s.name: experiment.model_output(s, rate_dps, accel_ms2, '
                      'duration_s, fs_hz,\n                                          '
                      'conventions=opts["conventions"],\n'
                      '                                          seed=seed + i)\n'
                      '           for i, s in enumerate(specs)}'),
        new_markdown_cell("The roll-axis output of each gyro and its deviation from the input "
                          "(each panel on its own scale: the deviations span four orders of "
                          "magnitude)."),
        new_code_cell('t = next(iter(outputs.values()))[0]\n'
                      'fig = plotting.plot_model_output(\n'
                      '    t, rate_dps + 0 * t, {n: o[2][:, 0] for n, o in outputs.items()},\n'
                      '    f"Paper Fig. 3: gyro model output, input {rate_dps:g} deg/s, '
                      'a_r = {accel_ms2:g} m/s$^2$")\n'
                      'png, svg = plotting.savefig(fig, figure_path)\ndisplay(Image(filename=png))'),
        new_code_cell('rows = report.model_output_rows("fig03", outputs)\n'
                      'report.write_rows(results_path, rows)\n'
                      'display(Markdown(report.model_output_markdown(rows)))'),
    ]
    return nb_from(cells)


def breakdown(fig):
    gyro, rate, with_scale, num, quote = BREAKDOWN[fig]
    panels = ("bias only, acceleration sensitivity only, noise only, "
              + ("scale-factor error only, " if with_scale else "") + "and all errors together")
    header = f"""# Paper Fig. {num}: roll error of the {GYRO_TEXT[gyro]} at omega_i = {rate:g} deg/s

**What it shows.** The roll error over 10 s for {panels}.
The shaded band is the closed-form +-3 sigma envelope of the noise (sigma = N sqrt(t) under the
default discretisation), so a reader sees whether one realisation is typical.

**Conditions** (paper): omega_i = {rate:g} deg/s on the roll axis, a_r = 10 m/s^2 (about 1 g),
10 s{', the scale-factor error alone added' if with_scale else ''}; gyro: {gyro} (Table 1).

{CONVENTIONS_MD}

**What the paper says.** "{quote}"

Published numbers are marked with an orange star at t = 10 s."""
    params = (f'gyro = "{gyro}"\nrate_dps = {rate:.1f}          # input rate, roll axis [deg/s]\n'
              'accel_ms2 = 10.0         # resultant acceleration [m/s^2]\n'
              'duration_s = 10.0\n' + COMMON_PARAMS.format(seed=num, fig=fig))
    cells = [
        new_markdown_cell(header),
        new_code_cell(IMPORTS),
        parameters_cell(params),
        new_code_cell(OPTIONS),
        new_code_cell(f'runs = experiment.source_breakdown(spec, rate_dps, accel_ms2, '
                      f'duration_s, fs_hz,\n'
                      f'                                   include_scale_factor={with_scale}, '
                      f'**opts)\n'
                      f'bands = report.noise_bands(spec, runs, rate_dps, accel_ms2, fs_hz, '
                      f'opts["conventions"])\n'
                      f'marks, _ = report.published_marks("{fig}", duration_s)'),
        new_code_cell(f'fig = plotting.plot_breakdown(\n'
                      f'    runs, f"Paper Fig. {num}: {GYRO_TEXT[gyro]}, '
                      f'$\\\\omega_i$ = {{rate_dps:g}} deg/s, a_r = {{accel_ms2:g}} m/s$^2$",\n'
                      f'    bands=bands, published=marks)\n' + SAVE_AND_SHOW),
        new_markdown_cell(WHAT_WE_SEE),
        new_code_cell(f'rows = report.breakdown_rows("{fig}", spec.name, runs)\n'
                      f'rows += report.noise_std_rows("{fig}", spec, runs, fs_hz, '
                      f'opts["conventions"])\n'
                      f'report.write_rows(results_path, rows)\n'
                      f'display(Markdown(report.comparison_markdown(rows)))'),
    ]
    return nb_from(cells)


def surface(fig):
    gyro, src, sweep, what, points, quote = SURFACE[fig]
    num = int(fig[3:])
    if sweep == "rate":
        sweep_params = ('rates_dps_min, rates_dps_max, rates_dps_step = -50.0, 50.0, 1.0  '
                        '# swept input rate, roll axis [deg/s]\n'
                        f'accel_ms2 = {"10.0" if src == "all" else "0.0"}         '
                        '# resultant acceleration [m/s^2]\n')
        cond = ("omega_i from -50 to 50 deg/s on the roll axis, "
                + ("a_r = 10 m/s^2, " if src == "all" else "")) + "10 s"
        call = ('x = np.arange(rates_dps_min, rates_dps_max + rates_dps_step / 2, '
                'rates_dps_step)\n'
                f'run = experiment.rate_sweep(spec, x, accel_ms2, duration_s, fs_hz, '
                f'sources=sources, **opts)\n'
                'closed = report.sweep_closed_form(spec, x, accel_ms2, duration_s, sources, '
                'opts["conventions"], sweep="rate")')
        xlabel = "input rate $\\\\omega_i$ [deg/s]"
        x_unit = "deg/s"
    else:
        sweep_params = ('accels_ms2_min, accels_ms2_max, accels_ms2_step = 0.0, 50.0, 1.0  '
                        '# swept acceleration [m/s^2]\n'
                        'rate_dps = 0.0           # input rate, roll axis [deg/s]\n')
        cond = "a_r from 0 to 50 m/s^2, omega_i = 0 deg/s, 10 s"
        call = ('x = np.arange(accels_ms2_min, accels_ms2_max + accels_ms2_step / 2, '
                'accels_ms2_step)\n'
                f'run = experiment.accel_sweep(spec, x, rate_dps, duration_s, fs_hz, '
                f'sources=sources, **opts)\n'
                'closed = report.sweep_closed_form(spec, x, rate_dps, duration_s, sources, '
                'opts["conventions"], sweep="accel")')
        xlabel = "acceleration $a_r$ [m/s$^2$]"
        x_unit = "m/s^2"
    src_text = {"all": "all error sources on",
                "scale_factor": "the scale-factor calibration error alone",
                "accel": "the acceleration sensitivity alone"}[src]
    sources_expr = "ErrorSources()" if src == "all" else f'ErrorSources.only("{src}")'
    header = f"""# Paper Fig. {num}: roll error surface of the {GYRO_TEXT[gyro]}, {src_text}

**What it shows.** The roll error over time (0-10 s) and over the swept
{'input rate' if sweep == 'rate' else 'acceleration'}, with {src_text}; the right panel is the
final-time slice with the closed form (dashed) and the paper's numbers (stars).

**Conditions** (paper): {cond}; gyro: {gyro} (Table 1). One run per swept value, each with its
own noise realisation where noise is on.

{CONVENTIONS_MD}

**What the paper says.** "{quote}\""""
    params = (f'gyro = "{gyro}"\n' + sweep_params + 'duration_s = 10.0\n'
              + COMMON_PARAMS.format(seed=num, fig=fig))
    cells = [
        new_markdown_cell(header),
        new_code_cell("import numpy as np\n" + IMPORTS),
        parameters_cell(params),
        new_code_cell(OPTIONS),
        new_code_cell(f"sources = {sources_expr}\n" + call + "\n"
                      f'_, marks = report.published_marks("{fig}")'),
        new_code_cell(f'fig = plotting.plot_surface(\n'
                      f'    run.t_s, x, run.roll_error_deg, "{xlabel}",\n'
                      f'    f"Paper Fig. {num}: {GYRO_TEXT[gyro]}, {src_text}",\n'
                      f'    published=marks, closed_form=closed)\n' + SAVE_AND_SHOW),
        new_markdown_cell(WHAT_WE_SEE),
        new_code_cell(f'rows = report.sweep_rows("{fig}", spec.name, "{what}", x, '
                      f'run.final_roll_error_deg,\n'
                      f'                         {{p: report.SWEEP_POINTS[p] for p in '
                      f'{points!r}}})\n'
                      f'rows += report.sweep_summary_rows("{fig}", spec.name, x, '
                      f'run.final_roll_error_deg, closed,\n'
                      f'                                  x_unit="{x_unit}")\n'
                      f'report.write_rows(results_path, rows)\n'
                      f'display(Markdown(report.comparison_markdown(rows)))'),
    ]
    return nb_from(cells)


DISCREPANCIES_HEADER = """# Why the published numbers differ: the paper's unstated set-up, tested

A face-value reproduction (Table 1 as printed, span = 2 x range, 10 s, the library's defaults)
matches **none** of the 20 numbers the paper quotes. This notebook finds out why, the way a
reproduction paper would: each unstated choice is a hypothesis, a hypothesis may have at most one
free factor, the factor is fitted on part of the numbers (the three bias numbers of Figs. 5-7),
and the hypothesis is judged by how many of the **other** numbers it predicts within 5 %.

Hypotheses (gyro_attitude.comparison.HYPOTHESES):
- **H0** face value.
- **H1** "span" read as the one-sided range R instead of the whole interval 2R.
- **H2** one free factor c on every deterministic error (as if the runs lasted c x 10 s, or as
  if c times the datasheet maxima were realised; for the quoted numbers the two are the same).
- **H3** H1 and H2 together.
- **H4** H3 with the errors on the roll gyro only (no cross-axis coupling).

Then: what each single-source number implies about B, S or dK/K under the best hypothesis (two
figures implying different values of one datasheet parameter contradict each other), what the
single noise realisations say about the noise convention, and the comparison table
results/comparison.csv / .md with the chosen explanation in its `explained` column.

Inputs: the figure notebooks' results/fig*.csv (this notebook runs after them in `make figures`)
and results/three_axes.csv for the three-axes claim."""

DISCREPANCIES_PARAMS = """\
results_dir = "../results"
explanation = "H3 span as range + time scale"   # a name from comparison.HYPOTHESES
figure_path = "../figures/discrepancies"
comparison_csv = "../results/comparison.csv"
comparison_md = "../results/comparison.md"
hypotheses_csv = "../results/hypotheses.csv"
readme_path = "../README.md"     # its comparison-summary block is rewritten; None: leave it
"""


def discrepancies():
    cells = [
        new_markdown_cell(DISCREPANCIES_HEADER),
        new_code_cell("import pandas as pd\nfrom IPython.display import Image, Markdown, display\n\n"
                      "from gyro_attitude import comparison, discrepancies, plotting, report"),
        parameters_cell(DISCREPANCIES_PARAMS),
        new_code_cell(
            'h = comparison.hypothesis(explanation)\n'
            'values = discrepancies.reproduced_values(results_dir)\n'
            'published = discrepancies.published_numbers()\n'
            'hyp_rows = discrepancies.hypothesis_rows(published)\n'
            'c = next(r["time_scale"] for r in hyp_rows if r["hypothesis"] == explanation)\n'
            'table = pd.DataFrame([{k: v for k, v in r.items() if not k.startswith("_")}\n'
            '                      for r in hyp_rows])\n'
            'report.atomic_write_text(hypotheses_csv,\n'
            '                         table.to_csv(index=False, float_format="%.10g"))\n'
            'table'),
        new_markdown_cell("## published / reproduced per id, under each hypothesis\n"
                          "The shaded band is +-5 %. Each hypothesis' factor is fitted on the "
                          "three bias numbers only; every other point is a prediction. H0 is "
                          "the figure notebooks' simulated values (noise included); the others "
                          "are the exact noise-free closed forms."),
        new_code_cell(
            'ratios = {"H0 face value (simulated)": {i: published[i] / values[i] for i in published}}\n'
            'ratios.update({r["hypothesis"]: r["_evaluation"]["ratio"] for r in hyp_rows[1:]})\n'
            'fig = plotting.plot_ratios(list(published), ratios,\n'
            '                           "published / reproduced: face value and four explanations")\n'
            'png, svg = plotting.savefig(fig, figure_path)\n'
            'display(Image(filename=png))'),
        new_markdown_cell("## What each number implies about the datasheet, under the explanation\n"
                          "First order: a single-source error -x t read with t = c x 10 s. A "
                          "ratio of 1 means the number agrees with Table 1 under the explanation."),
        new_code_cell('implied = discrepancies.implied_parameters(h, c, published)\n'
                      'pd.DataFrame(implied).T'),
        new_markdown_cell("## What the single noise realisations say\n"
                          "Published minus the explanation's noise-free value, in noise sigmas, "
                          "for each noise discretisation of gyro_attitude.sensors.NOISE_CONVENTIONS."),
        new_code_cell('noise_rows = discrepancies.noise_deviation_rows(h, c, published)\n'
                      'pd.DataFrame(noise_rows)'),
        new_markdown_cell("## The comparison table\nWritten to results/comparison.csv and "
                          "results/comparison.md."),
        new_code_cell(
            'explained = discrepancies.explained_values(h, c, published)\n'
            'notes = discrepancies.notes_for(values, explained, h, c, published)\n'
            'rows = comparison.build_table(values, explained, notes)\n'
            'summary = discrepancies.write_comparison(rows, comparison_csv, comparison_md, h, c)\n'
            'display(Markdown(f"**{summary}**"))\n'
            'if readme_path:\n'
            '    report.update_marked_block(readme_path, "comparison-summary", summary)\n'
            'pd.DataFrame(rows)[["id", "published", "reproduced", "explained", "status"]]'),
        new_markdown_cell("## Conclusion"),
        new_code_cell('display(Markdown(discrepancies.conclusion_markdown(hyp_rows, rows, h, c,\n'
                      '                                                   noise_rows)))'),
    ]
    return nb_from(cells)


def all_notebooks():
    out = {"fig03": fig03()}
    out.update({f: breakdown(f) for f in BREAKDOWN})
    out.update({f: surface(f) for f in SURFACE})
    out["discrepancies"] = discrepancies()
    # the studies beyond the paper, one builder module each
    sys.path.insert(0, str(ROOT / "scripts"))
    from notebook_builders.allan import allan
    from notebook_builders.error_budget import error_budget
    from notebook_builders.noise_statistics_three_axes import noise_statistics, three_axes
    from notebook_builders.sensitivity import sensitivity
    for build in (allan, error_budget, noise_statistics, three_axes, sensitivity):
        out[build.__name__] = build()
    return dict(sorted(out.items()))


def main(argv):
    check = "--check" in argv
    bad = []
    for name, nb in all_notebooks().items():
        path = ROOT / "notebooks" / f"{name}.ipynb"
        text = nbformat.writes(nb) + "\n"
        if check:
            if not path.exists() or path.read_text() != text:
                bad.append(str(path))
        else:
            path.write_text(text)
    if bad:
        print("out of date (run scripts/make_notebooks.py):", *bad, sep="\n  ")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
