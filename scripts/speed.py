"""How long `make -j2 figures` takes from clean, as a ratio to the floor of papermill itself.

    python scripts/speed.py N      # N: how many notebooks `make figures` executes

The floor is N empty notebooks (one parameters cell) executed by the same runner
(scripts/run_notebook.py, papermill, the gyro-attitude kernel), two at a time like `make -j2`.
Both are measured here, one after the other on the same machine, so the ratio does not depend on
how fast or busy the machine is. `make clean` runs first: every output is regenerated.
"""

import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_notebook

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable


def empty_notebook(path: Path) -> None:
    nb = new_notebook(cells=[new_code_cell("x = 1", metadata={"tags": ["parameters"]})],
                      metadata={"kernelspec": {"name": "gyro-attitude", "language": "python",
                                               "display_name": "Python 3 (gyro-attitude)"}})
    nbformat.write(nb, str(path))


def floor_s(n: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "empty.ipynb"
        empty_notebook(src)

        def one(i):
            subprocess.run([PY, str(ROOT / "scripts/run_notebook.py"), str(src),
                            str(Path(d) / f"out{i}.ipynb"), "--kernel", "gyro-attitude"],
                           check=True, stdout=subprocess.DEVNULL)

        t0 = time.perf_counter()
        with ThreadPoolExecutor(2) as ex:
            list(ex.map(one, range(n)))
        return time.perf_counter() - t0


def figures_s() -> float:
    subprocess.run(["make", "-s", "clean"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    t0 = time.perf_counter()
    subprocess.run(["make", "-j2", "figures"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or not argv[0].isdigit() or int(argv[0]) < 1:
        print("usage: scripts/speed.py N   (N >= 1 notebooks)", file=sys.stderr)
        return 2
    n = int(argv[0])
    fl = floor_s(n)
    fig = figures_s()
    print(f"floor: {n} empty notebooks, 2 at a time: {fl:.1f} s")
    print(f"make -j2 figures from clean: {fig:.1f} s")
    print(f"ratio: {fig / fl:.2f}x the floor")
    return 0


if __name__ == "__main__":
    sys.exit(main())
