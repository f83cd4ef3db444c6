"""Write notebooks/allan.ipynb with the helpers of scripts/make_notebooks.py (run from the repo)."""
import sys

sys.path.insert(0, "scripts")
import nbformat  # noqa: E402
from make_notebooks import nb_from, new_code_cell, new_markdown_cell, parameters_cell  # noqa: E402

HEADER = """\
# The noise model checked by Allan deviation (issue 5)

**What it shows.** The overlapping Allan deviation (ADEV) of each Table 1 gyro's output at rest,
computed from the gyro model of Eq. 1 (`sensors.measure`), on a log-log plot, with Table 1's
density N drawn as the line N / sqrt(tau) and marked at tau = 1 s. The noise density is read back
from the computed curve and compared with Table 1.

**Conditions.** Zero true rate, zero acceleration, bias and noise on (at rest S a_r = 0; the
scale-factor error, which would multiply the noise by 1 + dK/K, is off), one axis (roll), a 1 h
record at 100 Hz per gyro, each gyro with its own seed.

**Why this rate and duration.** At 100 Hz the 1 h record is 360,000 samples per gyro, cheap to
analyse, and tau = 1 s is m = 100 samples: deep in the white-noise (-1/2) region, with 3,600
non-overlapping clusters, so the overlapping estimate at 1 s has about 5,400 equivalent degrees of
freedom and a relative scatter near 1 %. The Nyquist frequency, 50 Hz, is below every Table 1
bandwidth (60, 100 and 500 Hz), so each gyro passes the whole sampled band and its output noise is
white up to Nyquist; the optional first-order band limit is a no-op at this rate, and at tau = 1 s
a band limit of 60 Hz or more (time constant 2.7 ms or less) would not change the ADEV anyway.
Under the default noise convention (sigma = N sqrt(fs)) the density read back does not depend on
fs. The paper's own runs, 10 s long, would give edf(1 s) of about 15, too few to test N to better
than tens of percent; 1 h also lets the FOG curve reach the bias reference level (about 610 s).

**IEEE practice** (IEEE Std 952-1997, Annex C; IEEE Std 1431-2004). A gyro's noise terms are
identified from the ADEV of a static record: white rate noise (angle random walk N) gives
sigma(tau) = N / sqrt(tau), a slope of -1/2, and N is read off that line at tau = 1 s; bias
instability B_inst gives a flat floor at 0.664 B_inst; rate random walk a slope of +1/2. ADEV is
computed with allantools (`oadev`, overlapping, NIST SP 1065); confidence intervals use
Greenhall's equivalent degrees of freedom for white rate noise and the chi-square interval.

**The bias.** Eq. 1's bias is a constant. A constant rate integrates to an angle ramp, which the
second difference of the Allan variance annihilates: the constant bias does not appear in the ADEV
at all. This notebook computes that (mean removed vs kept) rather than asserting it. What shows as
a flat floor in IEEE practice is the bias *instability*, which Eq. 1 does not have, so the model's
ADEV follows the -1/2 line down indefinitely. The dotted lines mark, as a reference only, where a
bias-instability floor equal to the datasheet bias would sit (0.664 B).

**The read-back and its tolerance.** N is the intercept at tau = 1 s of the line
ln sigma = ln N - 1/2 ln tau fitted (slope fixed) over 0.1-10 s, each point weighted by its edf.
The tolerance is the 99.73 % (3-sigma) chi-square confidence interval of ADEV(1 s) for this record
(allantools `edf_greenhall` and `confidence_interval`), about +-3 %; the fitted read-back is more
precise than ADEV(1 s) alone (its relative std is bounded by Minkowski's inequality, shown below),
so the tolerance is conservative. Under another noise convention the expected read-back is N times
the convention's factor (e.g. `noise = "sqrt_half_fs"` reads back N / sqrt(2)).

**What the paper does not do.** It gives the noise only as a density and never says how it became
samples or at what rate; it shows no Allan deviation or any statistical check of its simulated
noise; it takes the bias as a constant maximum, with no bias instability or rate random walk."""

PARAMS = """\
gyros = ["MEMS", "FOG", "laser"]
duration_s = 3600.0       # record at rest [s]: 1 h
fs_hz = 100.0             # sample rate [Hz]: 360,000 samples; tau of 1 s is m of 100
seed = 500                # noise seed; gyro i uses seed + i
axis = 0                  # axis analysed (0 roll, 1 pitch, 2 yaw)
sources_on = ["bias", "noise"]    # error sources of Eq. 1 switched on
span = "full"             # "full": span is 2 x range; "range": span is the range
bias_fraction = 1.0       # realised bias / datasheet maximum, in [-1, 1]
noise = "sqrt_fs"         # noise discretisation, see gyro_attitude.sensors.NOISE_CONVENTIONS
saturate = True           # clip the output at +-range
bandlimit = False         # first-order low-pass at the gyro bandwidth (a no-op below 2 x BW)
per_decade = 10           # averaging times per decade (up to a quarter of the record)
tau_min_s, tau_max_s = 0.1, 10.0  # window of the -1/2 fit [s]
figure_path = "../figures/allan"  # writes .png and .svg
results_path = "../results/allan.csv"
"""

IMPORTS = """\
from IPython.display import Image, Markdown, display

from gyro_attitude import allan, plotting, report
from gyro_attitude.sensors import Conventions, ErrorSources"""

SETUP = """\
conventions = Conventions(span=span, bias_fraction=bias_fraction, noise=noise,
                          saturate=saturate, bandlimit=bandlimit)
sources = ErrorSources.only(*sources_on)
taus_s = allan.log_taus(duration_s, fs_hz, per_decade)
checks = [allan.check_gyro(g, duration_s, fs_hz, conventions=conventions, seed=seed + i,
                           sources=sources, taus_s=taus_s, tau_range_s=(tau_min_s, tau_max_s),
                           axis=axis)
          for i, g in enumerate(gyros)]
{c.name: f"{c.readback_dps_per_rtHz:.4g} (deg/s)/sqrt(Hz)" for c in checks}"""

PLOT = """\
fig = allan.plot_adev(checks, f"Allan deviation of the gyro model at rest, {duration_s / 3600:g} h "
                              f"at {fs_hz:g} Hz, axis {axis}, noise = {noise!r}")
png, svg = plotting.savefig(fig, figure_path)
display(Image(filename=png))"""

RESULTS = """\
rows = allan.check_rows(checks)
report.write_rows(results_path, rows)
display(Markdown(allan.check_markdown(checks)))"""

def allan():
    cells = [
        new_markdown_cell(HEADER),
        new_code_cell(IMPORTS),
        parameters_cell(PARAMS),
        new_code_cell(SETUP),
        new_markdown_cell(
            "Solid: ADEV of the output with the bias in it, shaded +-1 sigma (Greenhall edf); "
            "open circles: the same output with its mean removed (every other tau); dashed: Table "
            "1's N / sqrt(tau); stars: Table 1's N at tau = 1 s; dotted: 0.664 B, where a "
            "bias-instability floor equal to the datasheet bias would sit (a reference: Eq. 1 has "
            "none); yellow: the -1/2 fit window."),
        new_code_cell(PLOT),
        new_markdown_cell("## What we see\nRead-back density next to Table 1's, and the constant "
                          "bias, computed from the records above:"),
        new_code_cell(RESULTS),
    ]

    return nb_from(cells)


if __name__ == "__main__":
    nb = allan()
    nbformat.validate(nb)
    with open("notebooks/allan.ipynb", "w") as f:
        f.write(nbformat.writes(nb) + "\n")
