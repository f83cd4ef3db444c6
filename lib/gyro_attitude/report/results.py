"""Results I/O: every table the notebooks write, through pandas, atomically.

A results file is a CSV written to a temporary name in the same folder and renamed into place,
so that a failed run never leaves a finished-looking file. Floats are written with ten
significant digits: enough to compare, stable to write byte for byte.

API
---
FLOAT_FORMAT
    The float format of every CSV ("%.10g").
atomic_write_text
    Write text to a path through a temporary file.
write_table
    A DataFrame (or a list of row dicts) to CSV.
read_table
    A CSV back as a DataFrame.
update_marked_block
    Replace the text between <!-- name:start --> and <!-- name:end --> in a file (README).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import pandas as pd

__all__ = ["FLOAT_FORMAT", "atomic_write_text", "write_table", "read_table",
           "update_marked_block"]

FLOAT_FORMAT = "%.10g"


def atomic_write_text(path: "str | Path", text: str) -> Path:
    """Write text to path through a temporary file in the same folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def write_table(path: "str | Path", table: "pd.DataFrame | Iterable[Mapping]",
                columns: Sequence[str] | None = None) -> Path:
    """Write a table as CSV, atomically.

    Parameters
    ----------
    path : str or Path
    table : DataFrame or iterable of mappings
        Rows; a mapping's missing columns are written empty.
    columns : sequence of str, optional
        The columns to write, in order (default: all, in the table's order).
    """
    frame = table if isinstance(table, pd.DataFrame) else pd.DataFrame(list(table))
    if columns is not None:
        missing = [c for c in columns if c not in frame.columns]
        for c in missing:
            frame[c] = None
        frame = frame[list(columns)]
    text = frame.to_csv(index=False, float_format=FLOAT_FORMAT, lineterminator="\n")
    return atomic_write_text(path, text)


def read_table(path: "str | Path") -> pd.DataFrame:
    """A CSV written by write_table, as a DataFrame (empty fields are NaN)."""
    return pd.read_csv(path, keep_default_na=True)


def update_marked_block(path: "str | Path", name: str, text: str) -> bool:
    """Replace the text between <!-- name:start --> and <!-- name:end --> in a file.

    Keeps the README's comparison summary equal to the table's, computed. Returns whether the
    file changed.

    Raises
    ------
    ValueError
        If the markers are missing.
    """
    path = Path(path)
    old = path.read_text()
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    i, j = old.find(start), old.find(end)
    if i < 0 or j < i:
        raise ValueError(f"path: {str(path)!r} has no {start} ... {end} block")
    new = old[:i + len(start)] + "\n" + text.strip() + "\n" + old[j:]
    if new != old:
        atomic_write_text(path, new)
    return new != old
