"""A sweep's rows as files and statistics: the CSV table, the histories in one HDF5 file, the
JSON summary, per-group means and standard deviations, and the progress log."""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.engine import read_h5, write_h5

HISTORY = "history"  # the row key of a finished task's history (not a table column)


def columns_of(rows: Iterable[Mapping[str, Any]]) -> list[str]:
    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols and k != HISTORY]
    return cols


def write_table(rows: Sequence[Mapping[str, Any]], path: str | Path) -> Path:
    """CSV with the union of the rows' columns (a failed row leaves its results empty)."""
    path = Path(path)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns_of(rows), restval="", extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return path


def write_histories(rows: Sequence[Mapping[str, Any]], path: str | Path) -> Path | None:
    """The finished rows' histories in one HDF5 file: dataset ``<task name>/<column>`` (task
    names are case/test/seed; table.csv holds the rows). None when no row has a history (every
    task failed)."""
    data = {
        f"{r['name']}/{col}": np.asarray(v, dtype=float)
        for r in rows
        if HISTORY in r
        for col, v in r[HISTORY].items()
    }
    if not data:
        return None
    return write_h5(path, data, {"format": "gbmpp sweep histories 1"})


def read_histories(path: str | Path) -> dict[str, dict[str, np.ndarray]]:
    """Task name → history columns, from a file `write_histories` wrote."""
    data, attrs = read_h5(path)
    if attrs.get("format") != "gbmpp sweep histories 1":
        raise ValueError(f"{path} is an HDF5 file but not gbmpp sweep histories")
    out: dict[str, dict[str, np.ndarray]] = {}
    for key, values in data.items():
        name, col = key.rsplit("/", 1)
        out.setdefault(name, {})[col] = np.asarray(values)
    return out


def mean_sd(values: Iterable[float]) -> tuple[float, float]:
    """Mean and sample standard deviation of the finite values (NaN when too few)."""
    v = np.asarray(list(values), dtype=float)
    v = v[np.isfinite(v)]
    return (
        float(v.mean()) if len(v) else math.nan,
        float(v.std(ddof=1)) if len(v) > 1 else math.nan,
    )


def group_stats(
    rows: Sequence[Mapping[str, Any]], by: str, columns: Sequence[str]
) -> list[dict[str, Any]]:
    """Mean, sample standard deviation and count of `columns` per value of `by` (ok rows only,
    NaN left out), in order of first appearance."""
    groups: dict[Any, list[Mapping[str, Any]]] = {}
    for r in rows:
        if r.get("status") == "ok":
            groups.setdefault(r[by], []).append(r)
    out = []
    for key, members in groups.items():
        entry: dict[str, Any] = {by: key, "n": len(members)}
        for c in columns:
            entry[c], entry[f"{c}_sd"] = mean_sd(float(m[c]) for m in members if c in m)
        out.append(entry)
    return out


def save_json(obj: Any, path: str | Path) -> Path:
    path = Path(path)
    path.write_text(json.dumps(obj, indent=2, default=float) + "\n")
    return path


class Log:
    """Progress lines to a file and, unless quiet, to the terminal."""

    def __init__(self, path: str | Path | None, quiet: bool = False) -> None:
        self.path = None if path is None else Path(path)
        self.quiet = quiet
        self.t0 = time.monotonic()

    def __call__(self, text: str) -> None:
        line = f"[{time.monotonic() - self.t0:8.1f} s] {text}"
        if not self.quiet:
            print(line, flush=True)
        if self.path is not None:
            with self.path.open("a") as f:
                f.write(line + "\n")
