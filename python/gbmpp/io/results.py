"""A lab test's results: summary (fixed keys, SI units), history columns, crack events; written
as summary.json, results.h5 (HDF5), history.csv, cracks.csv, a PNG report and VTK snapshots
(vtk/)."""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.analysis.fragments import snapshot_fragments
from gbmpp.engine import read_h5, write_h5
from gbmpp.genesis import Specimen
from gbmpp.io import vtk
from gbmpp.io.columns import (
    CRACK_INTEGERS,
    CRACK_UNITS,
    HISTORY_INTEGERS,
    HISTORY_UNITS,
    stored,
    units,
)
from gbmpp.io.legacy import HISTORY_0_1, upgrade_history, upgrade_summary
from gbmpp.io.specimen_record import (
    SpecimenRecord,
    outline_attributes,
    read_specimen_record,
    specimen_datasets,
)
from gbmpp.viz.html import write_report_html
from gbmpp.viz.report import plot_report

# a history.csv's columns: today's, and 0.1.0's names (upgrade_history renames them)
HISTORY_COLUMNS = frozenset(HISTORY_UNITS) | frozenset(HISTORY_0_1)


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no NaN: a threshold that could not be picked
    return value


@dataclass
class TestResult:
    """What a protocol returns. ``summary`` holds the documented keys; ``history`` the sampled
    columns (one row per chunk); ``cracks`` the crack events as numpy columns."""

    summary: dict[str, Any]
    history: dict[str, np.ndarray]
    cracks: dict[str, np.ndarray]
    # the specimen it ran on; a loaded result: its record (grains, discs) when results.h5 has it
    specimen: Specimen | SpecimenRecord | None = None
    warnings: list[str] = field(default_factory=list)
    snapshots: list[tuple[float, dict[str, np.ndarray]]] = field(default_factory=list)
    # (F,) the in-plane areas of the fragments at the end of the test, m², largest first
    # (gbmpp.analysis.fragments); from the last snapshot, or as results.h5 stored them
    fragments: np.ndarray | None = None

    __test__ = False  # not a pytest class

    def __post_init__(self) -> None:
        if self.fragments is None and self.snapshots:
            self.fragments = snapshot_fragments(self.snapshots[-1][1])

    def save(self, out: str | Path, report: bool = True) -> Path:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(_jsonable(self.summary), indent=2) + "\n")
        _write_csv(out / "history.csv", self.history)
        _write_csv(out / "cracks.csv", self.cracks)
        self.write_h5(out / "results.h5")
        if self.snapshots:
            write_vtk(out / "vtk", self.snapshots, self.cracks, self.history)
        if report:
            png = plot_report(self, out / "report.png")
            write_report_html(self, out / "report.html", png.read_bytes())
        return out

    def write_h5(self, path: str | Path) -> Path:
        """results.h5 through the engine's HDF5 writer: history/*, cracks/*, specimen/* (each
        dataset with its ``units`` attribute; counts as int64) and the summary as a JSON string
        attribute; written to a temporary file, then renamed."""
        data: dict[str, np.ndarray] = {}
        data.update(
            {f"history/{k}": stored(k, v, HISTORY_INTEGERS) for k, v in self.history.items()}
        )
        data.update({f"cracks/{k}": stored(k, v, CRACK_INTEGERS) for k, v in self.cracks.items()})
        if self.fragments is not None:
            data["fragments/area"] = np.asarray(self.fragments, dtype=float)
        attrs = {"summary": json.dumps(_jsonable(self.summary)), "format": "gbmpp results 1"}
        if isinstance(self.specimen, Specimen):
            data.update(specimen_datasets(self.specimen))
            attrs.update(outline_attributes(self.specimen))
        per_dataset = {}
        for name in data:
            unit = units(*name.split("/", 1))
            if unit:
                per_dataset[name] = {"units": unit}
        return write_h5(path, data, attrs, per_dataset)

    @classmethod
    def read_h5(cls, path: str | Path) -> TestResult:
        """Read results.h5 (a damaged or foreign file gives a ValueError naming it)."""
        data, attrs = read_h5(path)
        if attrs.get("format") != "gbmpp results 1" or "summary" not in attrs:
            raise ValueError(f"{path} is an HDF5 file but not gbmpp results")
        history = {k.split("/", 1)[1]: v for k, v in data.items() if k.startswith("history/")}
        cracks = {k.split("/", 1)[1]: v for k, v in data.items() if k.startswith("cracks/")}
        history = _in_order(upgrade_history(history), HISTORY_UNITS)
        cracks = _in_order(cracks, CRACK_UNITS)
        summary = upgrade_summary(json.loads(attrs["summary"]), history)
        specimen = read_specimen_record(data, attrs, summary)
        return cls(summary, history, cracks, specimen, fragments=data.get("fragments/area"))

    @classmethod
    def load(cls, out: str | Path) -> TestResult:
        """Read what `save` wrote: summary.json, and the history, cracks and specimen record of
        results.h5 (exact, counts as integers; its content digest proves it undamaged);
        history.csv and cracks.csv (10 digits) when results.h5 is missing or damaged, which the
        result's warnings then say. Where summary.json is damaged (unreadable, or not the
        summary results.h5 holds), results.h5's copy is read, and a warning says so."""
        out = Path(out)
        try:
            summary = json.loads((out / "summary.json").read_text())
            damaged = None
        except FileNotFoundError as err:
            raise ValueError(
                f"{out} is not a gbmpp test output: {err.filename} is missing"
            ) from None
        except (json.JSONDecodeError, ValueError) as err:  # UnicodeDecodeError is one
            summary, damaged = None, err
        h5 = out / "results.h5"
        note = f"{h5.name} is missing: read history.csv and cracks.csv (10 digits)"
        if h5.exists():
            try:
                res = cls.read_h5(h5)
            except ValueError as err:
                note = f"{h5.name} is unreadable ({err}): read history.csv and cracks.csv"
            else:
                notes = []
                if damaged is None:
                    summary = upgrade_summary(summary, res.history)
                if damaged is not None or _json_text(summary) != _json_text(res.summary):
                    notes.append(
                        "summary.json is damaged or differs from results.h5's copy: read "
                        "results.h5's"
                    )
                    summary = res.summary
                _check_summary(summary, out / "summary.json")
                return cls(
                    summary,
                    res.history,
                    res.cracks,
                    res.specimen,
                    warnings=notes,
                    fragments=res.fragments,
                )
        if damaged is not None:
            raise ValueError(f"{out} holds a damaged result file: {damaged}") from None
        try:
            history = _read_csv(out / "history.csv", HISTORY_COLUMNS, ("step", "axial_stress"))
            cracks = _read_csv(out / "cracks.csv", frozenset(CRACK_UNITS), ("step", "family"))
        except FileNotFoundError as err:
            raise ValueError(
                f"{out} is not a gbmpp test output: {err.filename} is missing"
            ) from None
        except ValueError as err:
            raise ValueError(f"{out} holds a damaged result file: {err}") from None
        history = upgrade_history(history)
        summary = upgrade_summary(summary, history)
        _check_summary(summary, out / "summary.json")
        return cls(summary, history, cracks, warnings=[note])


def write_vtk(
    folder: Path,
    snapshots: list[tuple[float, dict[str, np.ndarray]]],
    cracks: dict[str, np.ndarray],
    history: dict[str, np.ndarray],
) -> None:
    """vtk/: particles_NNN.vtu and links_NNN.vtu per snapshot, cracks.vtu, and snapshots.pvd
    (ParaView's time series: part 0 the particles, part 1 the links, time the axial strain)."""
    folder.mkdir(exist_ok=True)
    first = snapshots[0][1]
    entries = []
    for k, (strain, snap) in enumerate(snapshots):
        particles, links = f"particles_{k:03d}.vtu", f"links_{k:03d}.vtu"
        vtk.write_particles(folder / particles, snap, first)
        vtk.write_links(folder / links, snap)
        entries.append((strain, particles, links))
    vtk.write_cracks(folder / "cracks.vtu", cracks, snapshots[-1][1], history)
    vtk.write_collection(folder / "snapshots.pvd", entries)


def _in_order(columns: dict[str, np.ndarray], order: dict[str, str]) -> dict[str, np.ndarray]:
    """The columns in the order `save` writes them (HDF5 lists datasets by name), any others
    after them by name: a folder reads the same from results.h5 as from its CSVs."""
    rank = {name: k for k, name in enumerate(order)}
    return dict(sorted(columns.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[0])))


def _json_text(summary: Any) -> str:
    """A summary as canonical JSON text (NaN as null), to compare two copies."""
    return json.dumps(_jsonable(summary), sort_keys=True)


def _check_summary(summary: Any, path: Path) -> None:
    """The fields the report reads: a summary without them is not one of ours (or damaged)."""
    ok = (
        isinstance(summary, dict)
        and isinstance(summary.get("test"), str)
        and isinstance(summary.get("rock"), str)
        and isinstance(summary.get("thresholds"), dict)
        and isinstance(summary["thresholds"].get("peak_stress"), int | float)
        and isinstance(summary.get("cracks"), int)
    )
    if not ok:
        raise ValueError(
            f"{path} is not a gbmpp test summary: it needs test, rock, "
            "thresholds.peak_stress and cracks"
        )


def _read_csv(
    path: Path, known: frozenset[str], required: tuple[str, ...]
) -> dict[str, np.ndarray]:
    """The columns of a CSV that `save` wrote; a header that is not of its table (names it
    does not know, or without `required`) gives a ValueError naming the file."""
    with path.open() as f:
        names = f.readline().strip().split(",")
    if not set(required) <= set(names) or not set(names) <= known:
        raise ValueError(
            f"{path.name} does not hold the columns of {path.stem} (docs/vocabulary.md): "
            f"{', '.join(names)[:200]}"
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # a header-only file: no rows, no warning
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        return {k: np.zeros(0) for k in names}
    if data.shape[1] != len(names):
        raise ValueError(f"{path.name} has {data.shape[1]} columns for {len(names)} names")
    return {k: data[:, i] for i, k in enumerate(names)}


def _write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    names = list(columns)
    data = (
        np.column_stack([np.asarray(columns[k], dtype=float) for k in names])
        if names
        else np.zeros((0, 0))
    )
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")
