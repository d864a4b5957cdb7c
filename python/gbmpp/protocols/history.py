"""A test's history column in memory: float64 samples in a numpy buffer that doubles when full.

A list of Python floats held about 32 bytes a sample (the float object and its pointer); the
buffer holds 8, so a long test's memory grows by the history's data alone (bench/RESULTS.md,
"Long runs")."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

FIRST_CAPACITY = 64  # samples


class Column:
    """Append-only samples; ``values`` is a (n,) float64 view of them (no copy)."""

    __slots__ = ("_buffer", "_n")

    def __init__(self, values: Iterable[float] = ()) -> None:
        given = np.asarray(list(values) if not isinstance(values, np.ndarray) else values, float)
        self._buffer = np.empty(max(FIRST_CAPACITY, 2 * given.size))
        self._buffer[: given.size] = given.ravel()
        self._n = given.size

    def append(self, value: float) -> None:
        if self._n == self._buffer.size:  # amortised O(1): the buffer doubles
            grown = np.empty(2 * self._buffer.size)
            grown[: self._n] = self._buffer[: self._n]
            self._buffer = grown
        self._buffer[self._n] = value
        self._n += 1

    @property
    def values(self) -> np.ndarray:
        return self._buffer[: self._n]

    def __len__(self) -> int:
        return self._n

    def __getitem__(self, index: Any) -> Any:
        return self.values[index]

    def __iter__(self) -> Iterator[float]:
        return iter(self.values.tolist())

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return np.array(self.values, dtype=dtype)  # a copy: later appends do not reach it

    def tolist(self) -> list[float]:
        return self.values.tolist()


def empty_history(keys: Iterable[str]) -> dict[str, Column]:
    return {k: Column() for k in keys}
