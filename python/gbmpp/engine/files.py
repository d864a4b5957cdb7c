"""Plain HDF5 files through the engine's writer (the HDF5 C library): numpy datasets under
"group/name" paths and string attributes on the root, written atomically."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from gbmpp import _core


def write_h5(
    path: str | Path, datasets: Mapping[str, np.ndarray], attributes: Mapping[str, str]
) -> Path:
    """A plain HDF5 file of 1-D or 2-D numeric datasets ("group/name") and root string
    attributes, written atomically by the engine's HDF5 writer."""
    _core.h5_write(str(path), dict(datasets), dict(attributes))
    return Path(path)


def read_h5(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Every dataset and root string attribute of an HDF5 file (a missing, damaged or foreign
    file gives a ValueError naming it)."""
    return _core.h5_read(str(path))
