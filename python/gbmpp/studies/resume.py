"""A sweep that resumes: each task's result is kept under OUT/tasks/ the moment it finishes, so
`gbmpp sweep FILE --out OUT` run again (after a kill, a reboot, or to add seeds) runs only the
tasks without a finished record and writes the same table.

A record is two files named by the task's key: ``<key>.npz`` (the history's columns) and then
``<key>.json`` (the row). Each is written to a temporary name and renamed into place, so a kill
leaves either a whole record or none; the row is written last, so a row means its history is
there too. The key hashes everything that decides the result (the task's rock, test, seed,
size, protocol arguments, grain seed, name, labels, and a disc test's vessel and the grain
method where they are not the box and voids, so the keys made before each was a choice still
hold) with the gbmpp version: a changed case, a changed protocol argument or another gbmpp
version runs again. Failed tasks are not kept.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp._version import __version__
from gbmpp.studies.sweep import Task
from gbmpp.studies.tables import HISTORY

KEY_FORMAT = 1  # bump when the record's layout changes: older records then run again


def _plain(value: Any) -> Any:
    """numpy scalars as Python numbers (a row's counts may be numpy integers)."""
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot store {type(value).__name__} in a task record")


def task_key(task: Task) -> str:
    """A hex digest of the task and the gbmpp version (24 hex digits: 96 bits)."""
    payload = {"format": KEY_FORMAT, "gbmpp": __version__, **dataclasses.asdict(task)}
    for name, default in (("disc_vessel", "box"), ("grain_method", "voids")):
        if payload[name] == default:  # the default: the keys of the records made before it
            del payload[name]
    text = json.dumps(payload, sort_keys=True, default=_plain)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _replace(path: Path, write: Any) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(tmp)
    os.replace(tmp, path)


class TaskStore:
    """The finished tasks of one sweep output folder."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def load(self, task: Task) -> dict[str, Any] | None:
        """The task's finished row (with its history), or None: no record, or one that cannot
        be read (it then runs again)."""
        key = task_key(task)
        path = self.folder / f"{key}.json"
        try:
            row = json.loads(path.read_text())
            if row.get("status") != "ok":
                return None
            history = self.folder / f"{key}.npz"
            if history.exists():
                with np.load(history) as z:
                    row[HISTORY] = {k: z[k] for k in z.files}
        except (OSError, ValueError):  # missing, torn or not a record
            return None
        return row

    def save(self, task: Task, row: dict[str, Any]) -> None:
        """Keep a finished task: its history first, then its row (kept only if ok)."""
        if row.get("status") != "ok":
            return
        key = task_key(task)
        history = row.get(HISTORY)
        if history:
            _replace(self.folder / f"{key}.npz", lambda p: _savez(p, history))
        plain = {k: v for k, v in row.items() if k != HISTORY}
        text = json.dumps(plain, default=_plain)
        _replace(self.folder / f"{key}.json", lambda p: p.write_text(text))


def _savez(path: Path, history: dict[str, np.ndarray]) -> None:
    savez: Any = np.savez  # its typed keywords (allow_pickle) clash with a dict of columns
    with open(path, "wb") as f:  # a file object: np.savez would append .npz to the name
        savez(f, **history)
