"""Value checks shared by every layer: each value that comes in is converted here or refused
with a ValueError naming the field, the value and what is allowed (never numpy's or pybind's
own TypeError, OverflowError or a silent truncation)."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np


def huge(value: Any) -> str:
    """A too-large integer for a message: its size, not its hundreds of digits."""
    return f"an integer of {len(str(abs(int(value))))} digits"


def number(name: str, value: Any, allowed: str) -> float:
    """`value` as a float, or a ValueError naming the field: bools, strings, None and integers
    beyond the float range are not numbers here."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be {allowed}")
    try:
        return float(value)
    except OverflowError:
        raise ValueError(
            f"{name} = {huge(value)} is not allowed: it must be {allowed}, and it "
            "is too large for a float"
        ) from None


def finite(name: str, value: Any, allowed: str = "a finite number") -> float:
    """`value` as a finite float, else a ValueError naming the field."""
    x = number(name, value, allowed)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be {allowed}")
    return x


def finite_positive(name: str, value: Any, allowed: str = "a finite number > 0") -> float:
    """`value` as a finite float > 0, else a ValueError naming the field."""
    x = number(name, value, allowed)
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be {allowed}")
    return x


def integer(name: str, value: Any, lo: int, hi: int) -> int:
    """An integer in [lo, hi] (not a bool, not a float), or a ValueError naming the field."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(
            f"{name} = {value!r} is not allowed: it must be an integer in [{lo}, {hi}]"
        )
    if not lo <= int(value) <= hi:
        shown = huge(value) if abs(int(value)) > 10**30 else repr(int(value))
        raise ValueError(f"{name} = {shown} is not allowed: it must lie in [{lo}, {hi}]")
    return int(value)


def float_array(name: str, value: Any) -> np.ndarray:
    """`value` as a float64 array (any shape), or a ValueError naming the field (strings, ragged
    lists, complex numbers and objects are refused)."""
    try:
        arr = np.asarray(value)
        if arr.dtype.kind not in "iuf" or arr.dtype == np.bool_:
            raise TypeError(f"it holds {arr.dtype} values")
        return arr.astype(float)
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"{name} is not allowed: it must be real numbers ({err})") from None


def tag_array(name: str, value: Any) -> np.ndarray:
    """1-D int64 particle tags, or a ValueError naming the field: floats are accepted only when
    they are whole numbers (0.5 is not silently truncated to 0)."""
    arr = np.atleast_1d(float_array(name, value) if not _is_int(value) else np.asarray(value))
    if arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            raise ValueError(f"{name} = {arr.tolist()[:5]} is not allowed: tags are whole numbers")
        if arr.size and np.abs(arr).max() >= 2**62:
            raise ValueError(f"{name} is not allowed: tags must be below 2^62")
    return arr.astype(np.int64)


def _is_int(value: Any) -> bool:
    try:
        return np.asarray(value).dtype.kind in "iu"
    except (TypeError, ValueError):
        return False
