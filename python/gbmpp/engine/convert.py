"""Arguments on their way to the core: numbers, 2-vectors and per-disc columns, each refused
with a ValueError naming the field when it is not what the core takes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gbmpp.util.validate import float_array, number

ArrayLike = np.ndarray | Sequence[float] | float


def real(field: str, value: float) -> float:
    return number(field, value, "a real number")


def as_vec2(value: ArrayLike, field: str) -> np.ndarray:
    arr = float_array(field, value)
    if arr.shape != (2,):
        raise ValueError(f"{field} must be a 2-vector (x, y), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{field} = {tuple(arr)} is not allowed: components must be finite")
    return arr


def as_column(value: ArrayLike, n: int, field: str) -> np.ndarray:
    arr = float_array(field, value)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{field} must be a scalar or have shape ({n},), got shape {arr.shape}")
    return np.ascontiguousarray(arr)
