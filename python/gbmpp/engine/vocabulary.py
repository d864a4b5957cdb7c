"""The engine's codes and the names of what is counted, in one place (docs/vocabulary.md lists
every code and key with its unit).

The codes are the C++ core's own enums, as Python IntEnums: ``CrackFamily`` and ``CrackMode`` in
the crack log's ``family`` and ``mode`` columns, ``BondState`` (PFC's pb_state) and
``JointState`` (sj_state) in the link tables' ``state`` columns, ``FlatElementState`` (fj_state)
in the flat-joint table's ``element_state``. An IntEnum compares equal to its
code, so ``cracks["family"] == CrackFamily.smooth_joint`` selects grain-boundary cracks.

Crack counts are named ``cracks`` (all), ``cracks_<mode>``, ``cracks_<family>`` and
``cracks_<family>_<mode>`` with the enum members' names, e.g. ``cracks_smooth_joint_shear``:
the same name in ``Simulation.crack_counts()``, a test's history columns and summary, the sweep
tables and every file. In a grain-based specimen parallel bonds are the intragrain links and
smooth joints the grain boundaries; flat joints (each element a crack of its own) may be either,
as the rock file chooses.
"""

from __future__ import annotations

import numpy as np

from gbmpp._core import BondState, CrackFamily, CrackMode, FlatElementState, JointState

__all__ = [
    "BY_FAMILY_AND_MODE",
    "CRACK_COUNTS",
    "BondState",
    "CrackFamily",
    "CrackMode",
    "FlatElementState",
    "JointState",
    "count_cracks",
]


def _name(family: CrackFamily | None = None, mode: CrackMode | None = None) -> str:
    parts = ["cracks", *(m.name for m in (family, mode) if m is not None)]
    return "_".join(parts)


# every count, in the order of a summary: all, by mode, by family, by family and mode
CRACK_COUNTS: tuple[str, ...] = (
    _name(),
    *(_name(mode=m) for m in CrackMode),
    *(_name(family=f) for f in CrackFamily),
    *(_name(f, m) for f in CrackFamily for m in CrackMode),
)
# the four disjoint counts (a test's history keeps these; the others are their sums)
BY_FAMILY_AND_MODE: tuple[str, ...] = tuple(_name(f, m) for f in CrackFamily for m in CrackMode)


def count_cracks(family: np.ndarray, mode: np.ndarray) -> dict[str, int]:
    """Every count of CRACK_COUNTS for a crack log's ``family`` and ``mode`` columns (C,)."""
    family, mode = np.asarray(family), np.asarray(mode)
    out = {_name(): int(len(family))}
    out |= {_name(mode=m): int(np.count_nonzero(mode == m)) for m in CrackMode}
    out |= {_name(family=f): int(np.count_nonzero(family == f)) for f in CrackFamily}
    out |= {
        _name(f, m): int(np.count_nonzero((family == f) & (mode == m)))
        for f in CrackFamily
        for m in CrackMode
    }
    return out
