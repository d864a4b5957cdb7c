"""The failure point of a test whose load can rise again after the specimen has failed.

A Brazilian disc that splits along weak grain boundaries between strong grains can go on
carrying load after the split: its two halves are crushed between the platens, and the load may
climb past the splitting load (docs/theory.md, "Figures behind the code"). The tensile strength
is the splitting load, the first failure, not that later maximum (ISRM 1978: the load at
failure).

``first_failure`` takes the first running maximum of the stress after which the stress falls by
at least ``drop`` (a fraction of that maximum) before rising above it again, counting only
maxima reached once the specimen has cracked: an uncracked, elastic specimen cannot fail, so a
dip before the first crack is the loading's dynamic noise. Without such a drop it is the overall
maximum. The default drop, 5 %, lies well above the dips the first cracks' bursts make in the
loading branch of the calibrated LdB disc (docs/theory.md gives them) and at a quarter of the
drop that ends the test (``stop_fraction`` 0.8)."""

from __future__ import annotations

import numpy as np

DEFAULT_DROP = 0.05


def first_failure(stress: np.ndarray, cracks: np.ndarray, drop: float = DEFAULT_DROP) -> int:
    """Index of the first failure in a stress history (n,) [Pa] with its crack counts (n,)."""
    s = np.asarray(stress, dtype=float)
    c = np.asarray(cracks, dtype=float)
    if s.ndim != 1 or c.shape != s.shape or len(s) == 0:
        raise ValueError(
            f"stress {s.shape} and cracks {c.shape} must be 1-D, non-empty and equally long"
        )
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(c))):
        raise ValueError("stress and cracks must be finite: a NaN or inf is a failed run")
    if not (isinstance(drop, int | float) and 0.0 < drop < 1.0):
        raise ValueError(f"drop = {drop!r} is not allowed: it must lie in (0, 1)")
    best = 0
    for i in range(1, len(s)):
        if s[i] > s[best]:
            best = i
        elif c[best] > 0 and s[i] < (1.0 - drop) * s[best]:
            return best
    return int(np.argmax(s))
