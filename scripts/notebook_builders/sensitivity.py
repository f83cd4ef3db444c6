"""Write notebooks/sensitivity.ipynb (issue 5) with the helpers of scripts/make_notebooks.py
(run from the repo)."""
import sys
from pathlib import Path

sys.path.insert(0, "scripts")
import nbformat  # noqa: E402
from make_notebooks import (CONVENTIONS_MD, nb_from, new_code_cell, new_markdown_cell,  # noqa: E402
                            parameters_cell)

HEADER = f"""# Sensitivity of every reproduced number to what the paper does not say

**What.** Each of the 20 numbers the paper quotes (data/published.csv; the roll error at 10 s of
one experiment, gyro_attitude.comparison.CASES) is recomputed with **one** unstated choice changed
at a time, everything else at the defaults below. The heat map shows, for every id and choice, the
largest relative change any variant of that choice causes; the closing cell says, from those
numbers, which conclusions are robust and which hinge on a choice. The full tidy table (id, choice,
variant, method, value, default value, relative change) is written to results/sensitivity.csv.

**Why.** The paper states neither its sample rate, nor its minor steps per update, nor its Taylor
truncation order, nor how the noise density became samples, and defines "span" only in passing
(reading-notes.md, "What the paper does not say"). A reproduction has to choose each, and show how
much its numbers depend on the choice.

**Choices varied** (gyro_attitude.sensitivity.CHOICES; each list's first entry is the default):
sample rate `fs_hz` (10 s x fs a multiple of the minor steps), minor steps per attitude update,
Taylor order of the update (None = exact), noise convention (every key of
`sensors.NOISE_CONVENTIONS`), span convention ("full" = 2 x range, "range"), disturbed axes
((0, 1, 2) vs roll only (0,)), first-order band limit at the gyro bandwidth on/off, coning term
on/off, and the noise seed (a few seeds, to show the spread of one realisation).

**How each value is computed.** Integrator choices (sample rate, minor steps, Taylor order,
coning) are **simulated** for every id: the closed forms assume an exact integrator. Model choices
(noise convention, span, disturbed axes, band limit, seed) are **simulated** for the six ids with
noise (the all-error totals of Figs. 11-13) and computed in **closed form**
(`comparison.case_closed_form_deg`, exact for these constant-rate runs) for the 14 noise-free ids:
span and disturbed axes change only deterministic terms; noise convention and seed act on a term
that is off; a band limit started in steady state passes a constant rate unchanged
(tests/test_sensitivity.py checks this by simulation). Noise-free ids sharing a gyro and error
sources are simulated as one batch; ids with noise one by one through
`comparison.case_simulated_deg`, so the default row is exactly that function's value. A
relative change is value / default - 1, against the default computed the same way (-50 % = half
as large, same sign), so a closed form is never compared with a simulation (they differ by
rounding, ~1e-11).

{CONVENTIONS_MD}
Default noise seed 0 (`comparison.case_simulated_deg`'s), not the figure notebooks' seeds, so the
totals of Figs. 11-13 here are other realisations than those in results/fig11-13.csv."""

PARAMS = """\
fs_hz_variants = [100.0, 200.0, 500.0, 1000.0, 2000.0]   # sample rate [Hz] (default 1000)
minor_steps_variants = [1, 2, 4, 8]      # minor steps per attitude update (default 4)
taylor_order_variants = [2, 4, None]     # Taylor order of the update; None: exact (default)
noise_variants = None                    # None: every key of sensors.NOISE_CONVENTIONS
span_variants = ["full", "range"]        # "full": span is 2 x range (default); "range": span is the range
disturbed_axes_variants = [[0, 1, 2], [0]]   # axes whose gyros carry the errors (default all)
bandlimit_variants = [False, True]       # first-order low-pass at the gyro bandwidth (default off)
coning_variants = [True, False]          # coning term of Eq. 16 (default on)
seed = 0                                 # noise seed of the default configuration
seed_variants = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]   # noise seeds tried (realisation spread)
duration_s = 10.0                        # run length [s]; the paper reads every error at 10 s
robust_rel = 0.01                        # robust: every choice moves the value by less than this
figure_path = "../figures/sensitivity"   # writes .png and .svg
results_path = "../results/sensitivity.csv"
"""


def sensitivity():
    cells = [
        new_markdown_cell(HEADER),
        new_code_cell("import pandas as pd\nfrom IPython.display import Image, Markdown, display\n\n"
                      "from gyro_attitude import plotting, report, sensitivity"),
        parameters_cell(PARAMS),
        new_code_cell(
            'variants = dict(fs_hz=fs_hz_variants, minor_steps=minor_steps_variants,\n'
            '                taylor_order=taylor_order_variants, noise=noise_variants,\n'
            '                span=span_variants, disturbed_axes=disturbed_axes_variants,\n'
            '                bandlimit=bandlimit_variants, coning=coning_variants,\n'
            '                seed=seed_variants)\n'
            'rows = sensitivity.sensitivity_table(variants, duration_s=duration_s, seed=seed)\n'
            'table = pd.DataFrame(rows)\n'
            'report.write_rows(results_path, rows, columns=sensitivity.TABLE_COLUMNS)\n'
            '# how each (choice, id) was computed: number of values per method\n'
            'table.groupby(["choice", "method"], sort=False).size().unstack(fill_value=0)'),
        new_markdown_cell("## Largest relative change per id and choice\n"
                          "Log colour scale; outlined cells move the value by 1 % or more; `*` "
                          "marks closed-form cells; `0` means exactly (bitwise) unchanged."),
        new_code_cell('fig = sensitivity.plot_heatmap(rows, robust_rel=robust_rel)\n'
                      'png, svg = plotting.savefig(fig, figure_path)\n'
                      'display(Image(filename=png))'),
        new_markdown_cell("## What we see\nComputed from the table above "
                          "(`sensitivity.what_we_see_markdown`):"),
        new_code_cell('display(Markdown(sensitivity.what_we_see_markdown(rows, robust_rel=robust_rel,\n'
                      '                                                 duration_s=duration_s)))'),
    ]
    return nb_from(cells)


if __name__ == "__main__":
    path = Path("notebooks") / "sensitivity.ipynb"
    path.write_text(nbformat.writes(sensitivity()) + "\n")
    print("wrote", path)
