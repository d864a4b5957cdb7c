"""The state of a running lab test between two chunks: what a checkpoint keeps besides the
engine state, so that a resumed test continues to the same result as an uninterrupted one."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from gbmpp.genesis import Specimen
from gbmpp.protocols.platens import Loading


@dataclass
class TestState:
    """A lab test between two chunks: everything `resume` needs besides the engine state.

    test: "ucs", "brazilian" or "biaxial"; params: the protocol's validated arguments (JSON
    values); stage: "consolidation" (biaxial only) or "loading"; stage_data: the stage's loop
    state (JSON values); elapsed_s: wall time spent in earlier processes."""

    test: str
    params: dict[str, Any]
    spec: Specimen
    load: Loading
    stage: str = "loading"
    stage_data: dict[str, Any] = field(default_factory=dict)
    elapsed_s: float = 0.0
    started: float = field(default_factory=time.perf_counter, repr=False)

    __test__ = False  # not a pytest class

    def wall_time(self) -> float:
        """Wall time of the test so far, over every process that ran it (s)."""
        return self.elapsed_s + time.perf_counter() - self.started
