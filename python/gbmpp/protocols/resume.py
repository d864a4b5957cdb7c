"""Continue a lab test from its state (a checkpoint read back), or close it early with what it
has computed (an interrupted run keeps its partial results)."""

from __future__ import annotations

import warnings

import numpy as np

from gbmpp.io.results import TestResult
from gbmpp.protocols.common import base_summary, cracks_since
from gbmpp.protocols.control import Control
from gbmpp.protocols.registry import protocol
from gbmpp.protocols.state import TestState
from gbmpp.protocols.summary_keys import complete


def resume(
    state: TestState, *, control: Control | None = None, progress: bool = False
) -> TestResult:
    """Run the test in `state` to its end, as if it had never stopped."""
    return protocol(state.test).advance(state, control=control, progress=progress)


def partial_result(state: TestState, reason: str = "interrupted") -> TestResult:
    """The results so far, with stop reason `reason`. A history too short to analyse (a stop
    in the first chunks, or during a biaxial consolidation) gives the common summary fields,
    the peak so far and a note instead of thresholds."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return protocol(state.test).finish(state, reason)
        except ValueError as err:
            load = state.load
            h = load.arrays()
            cracks = cracks_since(load)
            peak = float(np.max(h["axial_stress"])) if len(h["axial_stress"]) else 0.0
            note = (
                f"too short to analyse ({len(h['axial_stress'])} samples, stage "
                f"{state.stage}): {err}"
            )
            summary = complete(
                base_summary(state, cracks, reason, [note])
                | {"peak_stress_pa": peak, "thresholds": {"peak_stress": peak}}
            )
            return TestResult(summary, h, cracks, state.spec, [note], load.snapshots)
