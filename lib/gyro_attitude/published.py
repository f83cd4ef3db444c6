"""The numbers and claims the paper states, as data (data/published.csv).

Each row carries the sentence of the paper it comes from (Section 4 of the extracted text, with
the extraction's markup -- <sup>, LaTeX -- written as plain text). Values are typed in, never
computed; reproduced values live in results/ and are computed by the notebooks.

API
---
PUBLISHED_CSV
    The file name inside the package's data/.
load_published
    All rows, as a list of dicts (value as float, or None for qualitative claims).
published_value
    One number by id, e.g. published_value("fig05.mems.bias") -> -2.018.
published_for_figure
    The rows of one figure, e.g. "fig11".
"""

from __future__ import annotations

import csv
from functools import lru_cache
from importlib import resources

PUBLISHED_CSV = "published.csv"
COLUMNS = ("id", "figure", "gyro", "quantity", "conditions", "value", "unit", "sentence")

__all__ = ["PUBLISHED_CSV", "COLUMNS", "load_published", "published_value",
           "published_for_figure"]


@lru_cache(maxsize=1)
def _rows() -> tuple:
    text = resources.files(__package__).joinpath("data", PUBLISHED_CSV).read_text()
    out = []
    for r in csv.DictReader(text.splitlines()):
        r = dict(r)
        r["value"] = float(r["value"]) if r["value"] else None
        out.append(r)
    return tuple(out)


def load_published() -> list[dict]:
    """Every published number and claim, in file order (copies)."""
    return [dict(r) for r in _rows()]


def published_value(id_: str) -> float:
    """The published value of a numeric row.

    Raises
    ------
    ValueError
        For an unknown id or a qualitative claim without a number.
    """
    for r in _rows():
        if r["id"] == id_:
            if r["value"] is None:
                raise ValueError(f"id: {id_!r} is a qualitative claim without a number")
            return r["value"]
    raise ValueError(f"id: unknown published id {id_!r}")


def published_for_figure(figure: str) -> list[dict]:
    """The numeric rows of one figure ("fig05" ... "fig17")."""
    return [dict(r) for r in _rows() if r["figure"] == figure and r["value"] is not None]
