"""The notebooks: clean sources a reader edits directly, one parameters cell, no logic copied
between the figure notebooks, a reader's edit that survives the strip step, and papermill runs
(success, off-paper conditions, failure)."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from gyro_attitude import paper

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
NBSTRIPOUT = Path(sys.executable).with_name("nbstripout")


def _cells(path):
    return json.loads(Path(path).read_text())["cells"]


def test_one_notebook_per_paper_figure():
    names = {p.stem for p in NOTEBOOKS}
    assert set(paper.figures()) <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_source_notebook_is_clean(path):
    nb = json.loads(path.read_text())
    for cell in nb["cells"]:
        assert not cell.get("outputs"), f"{path.name}: a cell has outputs"
        assert not cell.get("execution_count"), f"{path.name}: a cell has an execution count"
    tagged = [c for c in nb["cells"] if "parameters" in c.get("metadata", {}).get("tags", [])]
    assert len(tagged) == 1, f"{path.name}: needs exactly one cell tagged parameters"
    assert nb["cells"][0]["cell_type"] == "markdown"
    assert nb["metadata"]["kernelspec"]["name"] == "gyro-attitude"


@pytest.mark.parametrize("figure", list(paper.figures()))
def test_figure_notebook_is_thin_and_reads_its_conditions_from_data(figure):
    cells = _cells(ROOT / "notebooks" / f"{figure}.ipynb")
    code = [("".join(c["source"])) for c in cells if c["cell_type"] == "code"]
    params = next("".join(c["source"]) for c in cells
                  if "parameters" in c.get("metadata", {}).get("tags", []))
    assert f'figure = "{figure}"' in params
    # the paper's conditions are not typed into the notebook: None means "the paper's"
    spec = paper.figure(figure)
    for name in ("duration_s", "rate_dps", "accel_ms2"):
        if f"{name} =" in params:
            assert f"{name} = None" in params, f"{figure}: {name} typed in"
    assert "conventions = {}" in params and "options = {" in params
    assert len(code) <= 6 and sum(len(c.splitlines()) for c in code) <= 30
    assert spec.figure in params


def test_a_readers_saved_outputs_are_stripped_and_the_edit_kept(tmp_path):
    src = tmp_path / "fig05.ipynb"
    shutil.copy(ROOT / "notebooks" / "fig05.ipynb", src)
    nb = json.loads(src.read_text())
    p = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    p["source"] = "".join(p["source"]).replace("duration_s = None", "duration_s = 20.0")
    p["outputs"] = [{"output_type": "stream", "name": "stdout", "text": "hello"}]
    p["execution_count"] = 3
    src.write_text(json.dumps(nb, indent=1))
    r = subprocess.run([str(NBSTRIPOUT), "--keep-id", str(src)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    cells = _cells(src)
    q = next(c for c in cells if "parameters" in c["metadata"].get("tags", []))
    assert "duration_s = 20.0" in "".join(q["source"])
    assert not q["outputs"] and q["execution_count"] is None
    assert [c["id"] for c in cells] == [c["id"] for c in _cells(ROOT / "notebooks" /
                                                                  "fig05.ipynb")]
    # a clean notebook is left untouched (no rewrite, so make does not rerun it)
    before = src.stat().st_mtime_ns
    subprocess.run([str(NBSTRIPOUT), "--keep-id", str(src)], check=True)
    assert src.stat().st_mtime_ns == before


def _run(args):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "run_notebook.py"), *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)


def test_papermill_run_off_paper_is_marked(tmp_path):
    out = tmp_path / "fig05.ipynb"
    r = _run(["notebooks/fig05.ipynb", str(out), "-p", "duration_s", "0.2",
              "-p", "figure_path", str(tmp_path / "fig05"),
              "-p", "results_path", str(tmp_path / "fig05.csv")])
    assert r.returncode == 0, r.stderr
    # one progress line and nothing else
    assert r.stdout.strip().splitlines() == [r.stdout.strip()]
    assert r.stdout.startswith("[done] ") and "fig05.ipynb in" in r.stdout
    assert r.stderr == ""
    nb = json.loads(out.read_text())
    assert "papermill" not in nb["metadata"]
    assert all("execution" not in c["metadata"] for c in nb["cells"])
    text = json.dumps(nb)
    assert "Off the paper" in text and "duration 0.2 s" in text
    assert (tmp_path / "fig05.png").stat().st_size > 0
    rows = (tmp_path / "fig05.csv").read_text().splitlines()
    assert rows[0] == "quantity,value,unit,conditions"
    bias = next(line for line in rows if line.startswith("fig05.mems.bias,"))
    assert bias.endswith(",off-paper: duration_s = 0.2")


def test_papermill_failure_leaves_nothing_finished(tmp_path):
    out = tmp_path / "fig05.ipynb"
    r = _run(["notebooks/fig05.ipynb", str(out), "-p", "conventions", "{span: half}",
              "-p", "figure_path", str(tmp_path / "fig05"),
              "-p", "results_path", str(tmp_path / "fig05.csv")])
    assert r.returncode != 0
    assert "[FAILED] notebooks/fig05.ipynb" in r.stderr
    assert "span" in r.stderr and "half" in r.stderr
    assert not out.exists()
    assert not list(tmp_path.iterdir())
