"""Execute one notebook with papermill, scrub volatile metadata, move the result into place.

    python scripts/run_notebook.py notebooks/fig05.ipynb results/notebooks/fig05.ipynb \
        [--kernel gyro-attitude] [-p name value ...]

The notebook runs with notebooks/ as its working directory. The executed copy is written to a
temporary file and renamed only on success, so a failed run leaves nothing that looks finished;
the exit status is non-zero and the last line names the notebook and the error. The console shows
one line per notebook ("[done] ... in N s") and the errors, nothing else: the kernel talks to
papermill over IPC sockets (so ipykernel has no unencrypted-TCP warning to print). Removed before
writing: papermill's timings, paths and environment, nbclient's per-cell timestamps, and
anything else that changes from run to run, so that re-running leaves `git status` empty.
With GYRO_ATTITUDE_FP_ROUTE set, the kernel runs on a second numerical code path
(scripts/fp_route/sitecustomize.py): another machine's rounding, for the reproduction check.
"""

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import papermill as pm
from traitlets.config import Config


def scrub(nb):
    nb.metadata.pop("papermill", None)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if "injected-parameters" in cell.metadata.get("tags", []):
            cell["id"] = "injected-parameters"     # papermill gives it a random id
        cell.metadata.pop("papermill", None)
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            for out in cell.get("outputs", []):
                out.get("metadata", {}).pop("papermill", None)
    return nb


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--kernel", default="gyro-attitude")
    ap.add_argument("-p", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                    help="parameter override (value parsed as YAML, like papermill -y)")
    args = ap.parse_args(argv)
    src, dst = Path(args.input), Path(args.output)
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(f"{dst.stem}.tmp.{os.getpid()}.ipynb")
    import yaml
    params = {k: yaml.safe_load(v) for k, v in args.p}
    os.environ.setdefault("PYTHONHASHSEED", "0")
    os.environ["MPLBACKEND"] = "Agg"
    if os.environ.get("GYRO_ATTITUDE_FP_ROUTE"):
        # a second numerical code path (scripts/fp_route/sitecustomize.py), for the kernel too
        route = str(Path(__file__).resolve().parent / "fp_route")
        os.environ["PYTHONPATH"] = os.pathsep.join(
            p for p in (route, os.environ.get("PYTHONPATH", "")) if p)
    t0 = time.perf_counter()
    config = Config()
    config.KernelManager.transport = "ipc"
    # IPC sockets are files named <ip>-<n>: each run gets its own folder, so that two notebooks
    # run in parallel (make -j2) never pick the same socket
    sockets = tempfile.mkdtemp(prefix="gyro-attitude-kernel-")
    config.KernelManager.ip = os.path.join(sockets, "kernel-ipc")
    # the kernel's own log (e.g. "KeyboardInterrupt caught in kernel" when it is shut down) is
    # not the notebook's: errors in cells reach us as papermill exceptions, reported below
    config.NotebookClient.extra_arguments = ["--IPKernelApp.log_level=CRITICAL"]
    try:
        nb = pm.execute_notebook(str(src), str(tmp), parameters=params, kernel_name=args.kernel,
                                 cwd=str(src.parent), progress_bar=False, log_output=False,
                                 request_save_on_cell_execute=False, config=config)
        nbformat.write(scrub(nb), str(tmp))
        os.replace(tmp, dst)
    except Exception as e:  # noqa: BLE001 - report any failure with the notebook's name
        msg = str(e).strip().splitlines()
        reason = next((line for line in reversed(msg) if line.strip()), type(e).__name__)
        print(f"[FAILED] {src} after {time.perf_counter() - t0:.1f} s: {reason}",
              file=sys.stderr, flush=True)
        return 1
    finally:
        if tmp.exists():
            tmp.unlink()
        shutil.rmtree(sockets, ignore_errors=True)
    print(f"[done] {dst} in {time.perf_counter() - t0:.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
