"""Throughput and peak memory of the Savage integrator, beside a scipy Rotation baseline.

    make bench            (or: .venv/bin/python scripts/bench.py [--runs 101 --samples 10000])

Data: a batch of 101 runs x 10,000 samples x 3 axes of random angle increments (a gyro triad's
output), seeded. Throughput counts gyro samples, one axis of one run at one instant, so the batch
holds 3.03 million; the triad count (a third of it) is printed too. Time: best of --repeat runs
(the first run of a fresh process pays the kernel's page faults for new arrays; it is printed
too). Peak memory: tracemalloc's peak of NumPy allocations during one call, beside the input
array's size. The baseline composes scipy.spatial.transform.Rotation objects sample by sample
(vectorised over the 101 runs), the most direct correct implementation; both results are
compared so the speed is not bought with a wrong answer. Single-threaded: NumPy's element-wise
operations use one core; BLAS threads are pinned to 1 below anyway.
"""

import argparse
import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import time  # noqa: E402
import tracemalloc  # noqa: E402

import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from gyro_attitude import attitude  # noqa: E402
from gyro_attitude.experiment import DEFAULT_MINOR_STEPS  # noqa: E402

TARGET_SAMPLES_PER_S = 20e6
TARGET_MEMORY_RATIO = 3.0


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), times[0], out


def peak_bytes(fn):
    tracemalloc.start()
    tracemalloc.reset_peak()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def baseline(inc):
    """scipy Rotation composed sample by sample; final attitude of each run, scalar-last."""
    r = Rotation.identity(inc.shape[0])
    for k in range(inc.shape[1]):
        r = r * Rotation.from_rotvec(inc[:, k, :])
    return r.as_quat()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=101)
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(20260101)
    # 1 kHz samples of rates up to ~50 deg/s: increments of ~1e-3 rad
    inc = rng.normal(scale=1e-3, size=(args.runs, args.samples, 3))
    n_gyro = inc.size
    print(f"batch: {args.runs} runs x {args.samples} samples x 3 axes = {n_gyro:,} gyro samples "
          f"({n_gyro // 3:,} triad samples); input array {inc.nbytes / 2**20:.1f} MiB")
    print(f"{'method':<34}{'best s':>9}{'first s':>9}{'Mgyro/s':>10}{'Mtriad/s':>10}"
          f"{'peak MiB':>10}{'x input':>9}")
    results = {}
    for l in sorted({1, DEFAULT_MINOR_STEPS}):
        for coning in (True, False):
            name = f"Savage, {l} minor step(s){'' if coning else ', no coning'}"
            fn = (lambda l=l, c=coning: attitude.integrate(inc, l, coning=c))
            best, first, q = best_time(fn, args.repeat)
            peak = peak_bytes(fn)
            results[(l, coning)] = (best, peak, q)
            print(f"{name:<34}{best:>9.3f}{first:>9.3f}{n_gyro / best / 1e6:>10.1f}"
                  f"{n_gyro / 3 / best / 1e6:>10.1f}{peak / 2**20:>10.1f}"
                  f"{peak / inc.nbytes:>9.2f}")
    best, first, qb = best_time(lambda: baseline(inc), 1)
    peak = peak_bytes(lambda: baseline(inc))
    print(f"{'scipy Rotation, sample by sample':<34}{best:>9.3f}{first:>9.3f}"
          f"{n_gyro / best / 1e6:>10.1f}{n_gyro / 3 / best / 1e6:>10.1f}{peak / 2**20:>10.3f}"
          f"{peak / inc.nbytes:>9.4f}")
    print("  (the baseline keeps only the current attitude of each run; the Savage rows store the "
          "whole history, shape (runs, updates + 1, 4))")
    # same answer: Savage without coning and one minor step composes exactly these rotations
    q = results[(1, False)][2][:, -1, :]
    diff = Rotation.from_quat(q).inv() * Rotation.from_quat(qb)
    err = np.max(diff.magnitude())
    print(f"max angle between Savage (l=1, no coning) and the baseline after "
          f"{args.samples} samples: {err:.2e} rad")
    best_d, peak_d, _ = results[(DEFAULT_MINOR_STEPS, True)]
    rate = n_gyro / best_d
    ok_rate = rate >= TARGET_SAMPLES_PER_S
    ok_mem = peak_d <= TARGET_MEMORY_RATIO * inc.nbytes
    print(f"default ({DEFAULT_MINOR_STEPS} minor steps, coning): {rate / 1e6:.1f} M gyro "
          f"samples/s (target >= {TARGET_SAMPLES_PER_S / 1e6:.0f} M: "
          f"{'met' if ok_rate else 'NOT met'}), peak memory {peak_d / inc.nbytes:.2f} x input "
          f"(target <= {TARGET_MEMORY_RATIO:g}: {'met' if ok_mem else 'NOT met'})")


if __name__ == "__main__":
    main()
