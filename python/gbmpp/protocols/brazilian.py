"""Brazilian test: a disc specimen between two frictionless rigid platens; the tensile strength
BTS = 2P/(πDt) at the peak platen force P (ISRM 1978)."""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

import numpy as np

from gbmpp.protocols.checks import (
    base_summary,
    check_steps,
    cracks_since,
    imbalance,
    quasi_static,
    validate,
)
from gbmpp.protocols.platens import Loading, drive
from gbmpp.results import TestResult
from gbmpp.specimen import Specimen


def brazilian(spec: Specimen, *, strain_rate: float = 0.5, stop_fraction: float = 0.8,
              max_strain: float = 0.02, chunk: int = 200, ramp_steps: int = 2000,
              progress: bool = False, snapshots: Sequence[float] = ()) -> TestResult:
    """Load a disc specimen diametrically; the history's ``axial_stress`` column is the
    Brazilian stress 2F/(πDt) of the mean platen force F, ``axial_strain`` the platen approach
    over D."""
    if spec.outline.kind != "disc":
        raise ValueError(f"a Brazilian test needs a disc specimen, got {spec.outline.kind!r}")
    strain_rate = validate("strain_rate", strain_rate, 0.0, 100.0)
    check_steps(chunk, ramp_steps)
    stop_fraction = validate("stop_fraction", stop_fraction, 0.0, 1.0)
    max_strain = validate("max_strain", max_strain, 0.0, 0.5)
    t0 = time.perf_counter()
    sim = spec.sim
    load = Loading.start(sim)
    diameter = spec.outline.width
    # σ1 = F/(W₀t) in Loading.sample; the Brazilian stress is 2F/(πDt): rescale W₀
    load.width0 = np.pi * diameter / 2
    load.sample()
    reason = drive(load, strain_rate=strain_rate, stop_fraction=stop_fraction,
                   max_strain=max_strain, chunk=chunk, ramp_steps=ramp_steps, progress=progress,
                   snapshot_strains=snapshots,
                   label="Brazilian")
    h = load.arrays()
    peak = int(np.argmax(h["axial_stress"]))
    notes = quasi_static(h, peak, spec)
    for n in notes:
        warnings.warn(n, stacklevel=2)
    cracks = cracks_since(load)
    summary = base_summary("brazilian", spec, load, cracks, t0, strain_rate, reason, notes) | {
        "tensile_strength_pa": float(h["axial_stress"][peak]),
        "peak_force_n": float(h["axial_stress"][peak] * np.pi * diameter / 2
                              * sim._core.thickness),
        "peak_stress_pa": float(h["axial_stress"][peak]),
        "thresholds": {"peak_stress": float(h["axial_stress"][peak]), "peak_index": peak},
        "platen_imbalance_before_peak": imbalance(h, peak),
        "specimen": {"diameter_m": diameter},
    }
    return TestResult(summary, h, cracks, spec, notes, load.snapshots)
