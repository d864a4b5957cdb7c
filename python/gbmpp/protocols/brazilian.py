"""Brazilian test: a disc specimen between two frictionless rigid platens; the tensile strength
BTS = 2P/(πDt) at the platen force P that splits the disc (ISRM 1978: the load at failure), the
first peak followed by a drop (gbmpp.analysis.failure)."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from gbmpp.analysis.failure import first_failure
from gbmpp.analysis.quasi_static import imbalance
from gbmpp.genesis import Specimen
from gbmpp.io.results import TestResult
from gbmpp.protocols.common import (
    Protocol,
    base_summary,
    cracks_since,
    loading_params,
    quasi_static_notes,
    scale_for_test,
)
from gbmpp.protocols.control import Control
from gbmpp.protocols.loading import drive
from gbmpp.protocols.platens import Loading
from gbmpp.protocols.state import TestState
from gbmpp.protocols.summary_keys import complete


def brazilian(
    spec: Specimen,
    *,
    strain_rate: float = 0.5,
    stop_fraction: float = 0.8,
    max_strain: float = 0.02,
    chunk: int = 200,
    ramp_steps: int = 2000,
    density_scaling: bool = False,
    progress: bool = False,
    snapshots: Sequence[float] = (),
    control: Control | None = None,
) -> TestResult:
    """Load a disc specimen diametrically; the history's ``axial_stress`` column is the
    Brazilian stress 2F/(πDt) of the mean platen force F, ``axial_strain`` the platen approach
    over D. The tensile strength is the stress at the first failure (the split, see
    gbmpp.analysis.failure), ``max_stress_pa`` the history's maximum. `control` (optional)
    checkpoints the running test and honours stop requests. density_scaling: as for ucs
    (gbmpp.engine.density_scaling)."""
    state = start_brazilian(
        spec,
        strain_rate=strain_rate,
        stop_fraction=stop_fraction,
        max_strain=max_strain,
        chunk=chunk,
        ramp_steps=ramp_steps,
        snapshots=snapshots,
        density_scaling=density_scaling,
    )
    return advance_brazilian(state, control=control, progress=progress)


def start_brazilian(spec: Specimen, **params: Any) -> TestState:
    """Validate the arguments, put the platens on the disc and take the first sample."""
    if spec.outline.kind != "disc":
        raise ValueError(f"a Brazilian test needs a disc specimen, got {spec.outline.kind!r}")
    p = loading_params(**params)
    load = Loading.start(spec.sim)
    # σ1 = F/(W₀t) in Loading.sample; the Brazilian stress is 2F/(πDt): rescale W₀
    load.width0 = np.pi * spec.outline.width / 2
    scale_for_test(spec, p)
    load.sample()
    return TestState("brazilian", p, spec, load)


def advance_brazilian(
    state: TestState, *, control: Control | None = None, progress: bool = False
) -> TestResult:
    """Load from wherever `state` is to the end of the test."""
    reason = drive(state, progress=progress, label="Brazilian", control=control)
    return finish_brazilian(state, reason)


def finish_brazilian(state: TestState, reason: str) -> TestResult:
    spec, load = state.spec, state.load
    diameter = spec.outline.width
    h = load.arrays()
    peak = int(np.argmax(h["axial_stress"]))
    # the splitting load: the halves of a split disc may carry more later (analysis.failure)
    split = first_failure(h["axial_stress"], h["cracks"])
    notes = quasi_static_notes(h, split, spec)
    for n in notes:
        warnings.warn(n, stacklevel=3)
    cracks = cracks_since(load)
    summary = complete(
        base_summary(state, cracks, reason, notes)
        | {
            "tensile_strength_pa": float(h["axial_stress"][split]),
            "peak_force_n": float(
                h["axial_stress"][split] * np.pi * diameter / 2 * spec.sim.thickness
            ),
            "peak_stress_pa": float(h["axial_stress"][split]),
            # the history's maximum, past the split when the halves carried more
            "max_stress_pa": float(h["axial_stress"][peak]),
            "thresholds": {
                "peak_stress": float(h["axial_stress"][split]),
                "peak_index": split,
                "max_stress": float(h["axial_stress"][peak]),
                "max_index": peak,
            },
            "platen_imbalance_before_peak": imbalance(h, split),
            "specimen": {"diameter_m": diameter},
            "interpretation": "2D: σt = 2F/(πDt), the disc's splitting stress at its first failure",
        }
    )
    return TestResult(summary, h, cracks, spec, summary["warnings"], load.snapshots)


PROTOCOL: Protocol = Protocol("brazilian", "disc", brazilian, advance_brazilian, finish_brazilian)
