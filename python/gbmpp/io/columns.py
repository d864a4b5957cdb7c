"""The unit and type of every column a test's results hold (docs/vocabulary.md, "A test's
history" and "Crack log"), written as each results.h5 dataset's ``units`` attribute and used by
gbmpp.load. Units are UDUNITS strings, as xarray and netCDF readers expect ("1": a pure number
or a count)."""

from __future__ import annotations

from typing import Any

import numpy as np

from gbmpp.engine import CRACK_COUNTS

HISTORY_UNITS: dict[str, str] = {
    "step": "1",
    "time": "s",
    "axial_strain": "1",
    "lateral_strain": "1",
    "volumetric_strain": "1",
    "axial_stress": "Pa",
    "lateral_stress": "Pa",
    "platen_imbalance": "1",
    "kinetic_energy": "J",
    **{k: "1" for k in CRACK_COUNTS},
}
# history columns that count something: integers in results.h5 and in gbmpp.load's frames
HISTORY_INTEGERS = frozenset({"step", *CRACK_COUNTS})

CRACK_UNITS: dict[str, str] = {
    "step": "1",
    "time": "s",
    "x": "m",
    "y": "m",
    "tag_a": "1",
    "tag_b": "1",
    "family": "1",  # a CrackFamily code
    "mode": "1",  # a CrackMode code
    "angle": "rad",
    "grain_a": "1",
    "grain_b": "1",
    "mineral_a": "1",
    "mineral_b": "1",
    "energy": "J",
}
CRACK_INTEGERS = frozenset(
    {"step", "tag_a", "tag_b", "family", "mode", "grain_a", "grain_b", "mineral_a", "mineral_b"}
)

# results.h5's specimen/ group: the discs and grains at genesis
SPECIMEN_UNITS: dict[str, str] = {
    "positions": "m",
    "radii": "m",
    "tags": "1",
    "grains": "1",
    "minerals": "1",
    "grain_vertices": "m",  # (V, 2) every grain polygon's vertices, grain after grain
    "grain_offsets": "1",  # (G + 1,) grain g's vertices are rows offsets[g]:offsets[g + 1]
    "grain_minerals": "1",  # (G,) mineral index of each grain
    "outline": "m",  # (k, 2) the specimen outline's vertices
}


# results.h5's fragments/ group: the pieces left at the end (gbmpp.analysis.fragments)
FRAGMENT_UNITS: dict[str, str] = {"area": "m2"}  # (F,) in-plane area per fragment


def units(group: str, name: str) -> str:
    """The unit of column `name` of results.h5 group `group` ("" when it is not documented)."""
    table = {
        "history": HISTORY_UNITS,
        "cracks": CRACK_UNITS,
        "specimen": SPECIMEN_UNITS,
        "fragments": FRAGMENT_UNITS,
    }
    return table.get(group, {}).get(name, "")


def stored(name: str, values: Any, integers: frozenset[str]) -> np.ndarray:
    """Column `name` as results.h5 and gbmpp.load hold it: a count (in `integers`) whose values
    are whole numbers as int64 (a history samples its counts as floats; a CSV reads them back as
    floats), anything else as it is."""
    a = np.asarray(values)
    whole = a.dtype.kind == "f" and bool(np.all(np.isfinite(a) & (a == np.round(a))))
    return a.astype(np.int64) if name in integers and whole else a
