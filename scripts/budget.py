"""Error budgets of one or several gyros in one command: what `make budget GYRO=...` runs.

    python scripts/budget.py [--out DIR] [--name NAME] [--kernel K] [-p NAME VALUE ...] \
        GYRO[,GYRO...] [GYRO ...]

Each GYRO is a datasheet file (.json, either format), a Table 1 name ("MEMS", "FOG", "laser") or
a shipped datasheet name ("tactical_fog"); several may be given as separate arguments or in one
argument separated by commas. An argument that is an existing file is taken whole, so a path
may contain spaces (quote it) or even commas.

Runs notebooks/error_budget.ipynb once for all of them and writes, under DIR (default: the
repository):

    figures/budget-<name>.png/.svg, results/budget-<name>.csv    each gyro, <name> = file stem
    figures/budget-<NAME>.png/.svg, results/budget-<NAME>.csv    with several: the comparison
    results/notebooks/budget-<name or NAME>.ipynb                 the executed notebook

<name> is the file's name without .json, anything but letters, digits, "_" and "-" made "_"
("my gyro.json" -> budget-my_gyro). NAME defaults to "comparison". Every path reaches the
notebook as a JSON-quoted parameter (papermill reads parameters as YAML, of which JSON is a
part), so no file name is re-read as a number, a boolean or a list. -p passes any other
notebook parameter the same way as scripts/run_notebook.py (value read as YAML).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "error_budget.ipynb"
USAGE = "usage: make budget GYRO=path/to/gyro.json[,other.json,...]"


def split_gyros(args: list[str]) -> list[str]:
    """The gyros of the arguments: an existing file whole, anything else split at commas."""
    out = []
    for a in args:
        if Path(a).is_file():
            out.append(a)
        else:
            out.extend(p.strip() for p in a.split(",") if p.strip())
    return out


def check_gyros(items: list[str]) -> list[str]:
    """Each item as the notebook should see it: a file as a path relative to notebooks/.

    Raises SystemExit(2) with a one-line message for a missing file or an unknown name.
    """
    from gyro_attitude.gyros import resolve_gyro
    out = []
    for g in items:
        path = Path(g)
        if path.is_file():
            out.append(os.path.relpath(path.resolve(), NOTEBOOK.parent))
            continue
        if g.endswith(".json") or os.sep in g:
            raise SystemExit(f"budget: no such file: {g}")
        try:
            resolve_gyro(g)
        except ValueError as e:
            raise SystemExit(f"budget: {e}") from None
        out.append(g)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gyros", nargs="*", metavar="GYRO")
    ap.add_argument("--out", default=str(ROOT), help="folder for figures/ and results/")
    ap.add_argument("--name", default="comparison", help="name of the comparison's files")
    ap.add_argument("--kernel", default="gyro-attitude")
    ap.add_argument("-p", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                    help="another notebook parameter (value read as YAML)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "lib"))
    from gyro_attitude import budget

    items = split_gyros(args.gyros)
    if not items:
        print(USAGE, file=sys.stderr)
        return 2
    out = Path(args.out).resolve()

    def rel(p: Path) -> str:
        return os.path.relpath(p, NOTEBOOK.parent)

    try:
        gyros = check_gyros(items)
        budget.parse_gyros(gyros)          # the same checks as the notebook (duplicate names)
        # the file names, as the notebook makes them (budget.output_paths: one place)
        paths = budget.output_paths(gyros, figure_dir=rel(out / "figures"),
                                    results_dir=rel(out / "results"), comparison=args.name)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"budget: {e}", file=sys.stderr)
        return 2

    params = {"gyro": gyros if len(gyros) > 1 else gyros[0],
              "figure_path": paths.figure, "results_path": paths.table}
    cmd = [sys.executable, str(ROOT / "scripts" / "run_notebook.py"), str(NOTEBOOK),
           str(out / "results" / "notebooks" / f"{paths.stem}.ipynb"), "--kernel", args.kernel]
    for k, v in params.items():
        cmd += ["-p", k, json.dumps(v)]
    for k, v in args.p:
        cmd += ["-p", k, v]
    return subprocess.run(cmd).returncode


if __name__ == "__main__":
    sys.exit(main())
