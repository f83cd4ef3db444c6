"""The notebooks: clean sources, one parameters cell, in sync with their generator, and a
papermill smoke run of one of them with small parameters (success and failure)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
FIGURES = ["fig03"] + [f"fig{n:02d}" for n in range(5, 18)]


def test_one_notebook_per_paper_figure():
    names = {p.stem for p in NOTEBOOKS}
    assert set(FIGURES) <= names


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


def test_generated_notebooks_are_in_sync():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_notebooks.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def _run(args, tmp_path):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "run_notebook.py"), *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)


def test_papermill_smoke_run(tmp_path):
    out = tmp_path / "fig05.ipynb"
    r = _run(["notebooks/fig05.ipynb", str(out), "-p", "duration_s", "0.2",
              "-p", "figure_path", str(tmp_path / "fig05"),
              "-p", "results_path", str(tmp_path / "fig05.csv")], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "[done] " in r.stdout and "fig05.ipynb in" in r.stdout
    nb = json.loads(out.read_text())
    assert "papermill" not in nb["metadata"]
    assert all("execution" not in c["metadata"] for c in nb["cells"])
    assert (tmp_path / "fig05.png").stat().st_size > 0
    rows = (tmp_path / "fig05.csv").read_text().splitlines()
    assert rows[0] == "quantity,value,unit"
    assert any(line.startswith("fig05.mems.bias,") for line in rows)


def test_papermill_failure_leaves_nothing_finished(tmp_path):
    out = tmp_path / "fig05.ipynb"
    r = _run(["notebooks/fig05.ipynb", str(out), "-p", "gyro", "no-such-gyro",
              "-p", "figure_path", str(tmp_path / "fig05"),
              "-p", "results_path", str(tmp_path / "fig05.csv")], tmp_path)
    assert r.returncode != 0
    assert "[FAILED] notebooks/fig05.ipynb" in r.stderr
    assert "gyro" in r.stderr and "no-such-gyro" in r.stderr
    assert not out.exists()
    assert not list(tmp_path.iterdir())
