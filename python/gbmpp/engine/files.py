"""Plain HDF5 files through the engine's writer (the HDF5 C library): numpy datasets under
"group/name" paths, string attributes on the root and on each dataset (its "units", which xarray
and netCDF readers show), written atomically."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from gbmpp import _core


def write_h5(
    path: str | Path,
    datasets: Mapping[str, np.ndarray],
    attributes: Mapping[str, str],
    dataset_attributes: Mapping[str, Mapping[str, str]] | None = None,
) -> Path:
    """A plain HDF5 file of 1-D or 2-D numeric datasets ("group/name"), root string attributes
    and string attributes per dataset ({"group/name": {"units": "Pa"}}), written atomically by
    the engine's HDF5 writer (attributes for a dataset not given: a ValueError naming it)."""
    per_dataset = {k: dict(v) for k, v in (dataset_attributes or {}).items()}
    _core.h5_write(str(path), dict(datasets), dict(attributes), per_dataset)
    return Path(path)


def read_h5(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Every dataset and root string attribute of an HDF5 file (a missing, damaged or foreign
    file gives a ValueError naming it)."""
    datasets, attributes, _ = _core.h5_read(str(path))
    return datasets, attributes


def read_h5_annotated(
    path: str | Path,
) -> tuple[dict[str, np.ndarray], dict[str, str], dict[str, dict[str, str]]]:
    """read_h5's datasets and root attributes, and each dataset's string attributes
    ({"group/name": {"units": "Pa"}}; a dataset without any is left out)."""
    return _core.h5_read(str(path))


def release_free_heap() -> None:
    """Give the heap's free pages back to the system (glibc's malloc_trim; elsewhere nothing).
    A test calls it after each checkpoint: each is larger than the last, so glibc kept the heap
    their buffers grew, about 0.7 MB per checkpoint (bench/RESULTS.md, "Long runs")."""
    _core.release_free_heap()
