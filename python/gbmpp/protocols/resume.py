"""Continue a lab test from its state (a checkpoint read back), or close it early with what it
has computed (an interrupted run keeps its partial results)."""

from __future__ import annotations

import warnings

import numpy as np

from gbmpp.protocols.biaxial import advance_biaxial, finish_biaxial
from gbmpp.protocols.brazilian import advance_brazilian, finish_brazilian
from gbmpp.protocols.checks import base_summary, cracks_since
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


def partial_result(state: TestState, reason: str = "interrupted") -> TestResult:
    """The results so far, with stop reason `reason`. A history too short to analyse (a stop
    in the first chunks, or during a biaxial consolidation) gives the common summary fields,
    the peak so far and a note instead of thresholds."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return FINISH[_protocol(state)](state, reason)
        except ValueError as err:
            load = state.load
            h = load.arrays()
            cracks = cracks_since(load)
            peak = float(np.max(h["axial_stress"])) if len(h["axial_stress"]) else 0.0
            note = (f"too short to analyse ({len(h['axial_stress'])} samples, stage "
                    f"{state.stage}): {err}")
            summary = base_summary(state, cracks, reason, [note]) | {
                "peak_stress_pa": peak, "thresholds": {"peak_stress": peak}}
            return TestResult(summary, h, cracks, state.spec, [note], load.snapshots)
