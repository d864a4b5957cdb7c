"""Uniaxial compression (UCS): a rectangular specimen between frictionless rigid platens driven
at a strain rate, stopped at a post-peak fraction of the peak or at a strain limit."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

from gbmpp.analysis import analyse_compression
from gbmpp.analysis.quasi_static import imbalance
from gbmpp.genesis import Specimen
from gbmpp.io.results import TestResult
from gbmpp.protocols.common import (
    Protocol,
    apply_numerics,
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

# The loading defaults: the fastest setting of the run-time-against-error table within its
# tolerance of a converged reference (bench/bench_ucs_error.py; the table, and what halving the
# rate moves on the calibrated preset, are in bench/RESULTS.md). A lower rate is closer to
# quasi-static and slower in proportion.
DEFAULT_STRAIN_RATE = 2.0  # 1/s
DEFAULT_SAFETY = 0.95  # × the (conservative) stability bound
DEFAULT_DAMPING = 0.3  # local damping while loading


def ucs(
    spec: Specimen,
    *,
    strain_rate: float = DEFAULT_STRAIN_RATE,
    stop_fraction: float = 0.8,
    max_strain: float = 0.02,
    chunk: int = 200,
    ramp_steps: int = 2000,
    safety: float | None = DEFAULT_SAFETY,
    damping: float | None = DEFAULT_DAMPING,
    density_scaling: bool = False,
    progress: bool = False,
    snapshots: Sequence[float] = (),
    control: Control | None = None,
) -> TestResult:
    """Run a UCS test on `spec` (its simulation is loaded in place). strain_rate in 1/s (each
    platen moves at ½ε̇H₀); stop when σ1 falls below stop_fraction × peak after the peak, or at
    max_strain. safety and damping are set on the specimen for the test (None keeps the
    specimen's: PFC's 0.8 and 0.7). density_scaling gives every disc the density that equalises
    its stability limit, the specimen's mass kept (gbmpp.engine.density_scaling: fewer steps,
    changed inertia). Returns the history, the crack log and the summary with
    every threshold. `control` (optional) checkpoints the running test and honours stop
    requests."""
    state = start_ucs(
        spec,
        strain_rate=strain_rate,
        stop_fraction=stop_fraction,
        max_strain=max_strain,
        chunk=chunk,
        ramp_steps=ramp_steps,
        snapshots=snapshots,
        safety=safety,
        damping=damping,
        density_scaling=density_scaling,
    )
    return advance_ucs(state, control=control, progress=progress)


def start_ucs(spec: Specimen, **params: Any) -> TestState:
    """Validate the arguments, put the platens on the specimen and take the first sample."""
    if spec.outline.kind != "rectangle":
        raise ValueError(f"a UCS test needs a rectangular specimen, got {spec.outline.kind!r}")
    p = loading_params(**params)
    apply_numerics(spec, p)
    load = Loading.start(spec.sim)
    scale_for_test(spec, p)
    load.sample()
    return TestState("ucs", p, spec, load)


def advance_ucs(
    state: TestState, *, control: Control | None = None, progress: bool = False
) -> TestResult:
    """Load from wherever `state` is to the end of the test."""
    reason = drive(state, progress=progress, label="UCS", control=control)
    return finish_ucs(state, reason)


def finish_ucs(state: TestState, reason: str) -> TestResult:
    spec, load = state.spec, state.load
    h = load.arrays()
    th = analyse_compression(h["axial_strain"], h["lateral_strain"], h["axial_stress"], h["cracks"])
    notes = quasi_static_notes(h, th.peak_index, spec)
    for n in notes:
        warnings.warn(n, stacklevel=3)
    cracks = cracks_since(load)
    summary = complete(
        base_summary(state, cracks, reason, notes)
        | th.summary()
        | {
            "confinement_pa": 0.0,  # unconfined
            "platen_imbalance_before_peak": imbalance(h, th.peak_index),
            "specimen": {"width_m": load.width0, "height_m": load.height0},
            "interpretation": "2D (plane stress): E and ν are the specimen's in-plane moduli",
        }
    )
    return TestResult(summary, h, cracks, spec, summary["warnings"], load.snapshots)


PROTOCOL: Protocol = Protocol("ucs", "rectangle", ucs, advance_ucs, finish_ucs)
