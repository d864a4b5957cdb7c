"""Continue a lab test from its state (a checkpoint read back), or close it early with what it
has computed (an interrupted run keeps its partial results)."""

from __future__ import annotations

import warnings

from gbmpp.protocols.biaxial import advance_biaxial, finish_biaxial
from gbmpp.protocols.brazilian import advance_brazilian, finish_brazilian
from gbmpp.protocols.state import Control, TestState
from gbmpp.protocols.ucs import advance_ucs, finish_ucs
from gbmpp.results import TestResult

ADVANCE = {"ucs": advance_ucs, "brazilian": advance_brazilian, "biaxial": advance_biaxial}
FINISH = {"ucs": finish_ucs, "brazilian": finish_brazilian, "biaxial": finish_biaxial}


def _protocol(state: TestState) -> str:
    if state.test not in ADVANCE:
        raise ValueError(f"test = {state.test!r} is not a known protocol: one of "
                         f"{', '.join(sorted(ADVANCE))}")
    return state.test


def resume(state: TestState, *, control: Control | None = None,
           progress: bool = False) -> TestResult:
    """Run the test in `state` to its end, as if it had never stopped."""
    return ADVANCE[_protocol(state)](state, control=control, progress=progress)


def partial_result(state: TestState) -> TestResult:
    """The results so far, summary stop reason "interrupted". Thresholds a short history cannot
    give are NaN; its notes say so rather than warn."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return FINISH[_protocol(state)](state, "interrupted")
