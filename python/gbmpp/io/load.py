"""``gbmpp.load(dir)``: a test's output folder as pandas frames (and an xarray Dataset), with
its summary and its specimen's grains.

    res = gbmpp.load("out/demo")
    res.history.plot(x="axial_strain", y="axial_stress")
    res.cracks.groupby(["family", "mode"]).size()
    res.to_xarray()["axial_stress"].attrs["units"]  # "Pa"
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gbmpp.engine import CrackFamily, CrackMode
from gbmpp.io.columns import (
    CRACK_INTEGERS,
    CRACK_UNITS,
    FRAGMENT_UNITS,
    HISTORY_INTEGERS,
    HISTORY_UNITS,
    stored,
)
from gbmpp.io.results import TestResult
from gbmpp.io.specimen_record import SpecimenRecord
from gbmpp.viz.report import report_figure

try:  # optional: gbmpp[xarray] (the test extras install it)
    import xarray
except ImportError:  # pragma: no cover
    xarray = None  # type: ignore[assignment]


@dataclass
class LoadedResult:
    """A test's results as gbmpp.load reads them.

    summary: summary.json (docs/vocabulary.md, "A test's summary"); history: one row per
    sample, the columns of docs/vocabulary.md ("A test's history"), counts as int64; cracks: one
    row per crack, ``family`` and ``mode`` categorical by their names (CrackFamily, CrackMode);
    specimen: the rock, outline, grain polygons and discs (None for a folder written before
    results.h5 held them); fragments: the fragments' areas at the end (None as for the
    specimen); units: each column's unit per frame (io.columns)."""

    path: Path
    summary: dict[str, Any]
    history: pd.DataFrame
    cracks: pd.DataFrame
    specimen: SpecimenRecord | None
    warnings: list[str] = field(default_factory=list)
    units: dict[str, dict[str, str]] = field(default_factory=dict)
    fragments: np.ndarray | None = None  # (F,) fragment areas at the end, m², largest first
    _result: TestResult | None = field(default=None, repr=False)

    def to_xarray(self) -> Any:
        """The history as an xarray Dataset on dimension ``step`` (the engine step; ``sample``
        if a step repeats), with
        ``time`` and ``axial_strain`` as coordinates and each variable's ``units`` attribute;
        the summary's test, rock and seed as attributes. Needs xarray (gbmpp[xarray])."""
        if xarray is None:  # pragma: no cover - the test extras install it
            raise ImportError("to_xarray needs xarray: pip install 'gbmpp[xarray]'")
        if self.history["step"].is_unique:
            frame = self.history.set_index("step")
        else:  # a history that repeats a step (none that gbmpp writes): numbered samples
            frame = self.history.rename_axis("sample")
        ds = xarray.Dataset.from_dataframe(frame)
        ds = ds.set_coords([c for c in ("time", "axial_strain") if c in ds])
        for name in [*ds.data_vars, *ds.coords]:
            ds[name].attrs["units"] = HISTORY_UNITS.get(str(name), "")
        ds.attrs.update({k: self.summary[k] for k in ("test", "rock", "seed") if k in self.summary})
        return ds

    def figure(self) -> Figure:
        """The test's report (gbmpp.viz.report_figure), over the grains when they are stored."""
        if self._result is None:  # pragma: no cover - load always sets it
            raise ValueError("this result was not read by gbmpp.load")
        return report_figure(self._result)


def load(out: str | Path) -> LoadedResult:
    """A test's output folder (what `gbmpp ucs|brazilian|biaxial --out DIR` wrote). A folder that
    is not one, or a damaged one, gives a ValueError naming the file."""
    res = TestResult.load(out)
    return LoadedResult(
        path=Path(out),
        summary=res.summary,
        history=_frame(res.history, HISTORY_INTEGERS),
        cracks=_crack_frame(res.cracks),
        specimen=res.specimen if isinstance(res.specimen, SpecimenRecord) else None,
        warnings=list(res.warnings),
        units={
            "history": dict(HISTORY_UNITS),
            "cracks": dict(CRACK_UNITS),
            "fragments": dict(FRAGMENT_UNITS),
        },
        fragments=res.fragments,
        _result=res,
    )


def _frame(columns: dict[str, np.ndarray], integers: frozenset[str]) -> pd.DataFrame:
    """Columns in order, counts as int64 (io.columns.stored)."""
    return pd.DataFrame({name: stored(name, v, integers) for name, v in columns.items()})


def _crack_frame(cracks: dict[str, np.ndarray]) -> pd.DataFrame:
    frame = _frame(cracks, CRACK_INTEGERS)
    for name, enum in (("family", CrackFamily), ("mode", CrackMode)):
        if name in frame:
            codes = {int(m): m.name for m in enum}
            labels = [m.name for m in enum]
            unknown = set(frame[name].unique()) - set(codes)
            if unknown:
                raise ValueError(
                    f"cracks column {name} holds codes {sorted(unknown)}: not {enum.__name__}"
                )
            frame[name] = pd.Categorical(frame[name].map(codes), categories=labels)
    return frame
