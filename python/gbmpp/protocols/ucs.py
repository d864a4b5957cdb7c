"""Uniaxial compression (UCS): a rectangular specimen between frictionless rigid platens driven
at a strain rate, stopped at a post-peak fraction of the peak or at a strain limit."""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

from gbmpp.analysis import analyse_compression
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


def ucs(spec: Specimen, *, strain_rate: float = 1.0, stop_fraction: float = 0.8,
        max_strain: float = 0.02, chunk: int = 200, ramp_steps: int = 2000,
        progress: bool = False,
        snapshots: Sequence[float] = ()) -> TestResult:
    """Run a UCS test on `spec` (its simulation is loaded in place). strain_rate in 1/s (each
    platen moves at ½ε̇H₀); stop when σ1 falls below stop_fraction × peak after the peak, or at
    max_strain. Returns the history, the crack log and the summary with every threshold."""
    if spec.outline.kind != "rectangle":
        raise ValueError(f"a UCS test needs a rectangular specimen, got {spec.outline.kind!r}")
    strain_rate = validate("strain_rate", strain_rate, 0.0, 100.0)
    check_steps(chunk, ramp_steps)
    stop_fraction = validate("stop_fraction", stop_fraction, 0.0, 1.0)
    max_strain = validate("max_strain", max_strain, 0.0, 0.5)
    t0 = time.perf_counter()
    sim = spec.sim
    load = Loading.start(sim)
    load.sample()
    reason = drive(load, strain_rate=strain_rate, stop_fraction=stop_fraction,
                   max_strain=max_strain, chunk=chunk, ramp_steps=ramp_steps, progress=progress,
                   snapshot_strains=snapshots,
                   label="UCS")
    h = load.arrays()
    th = analyse_compression(h["axial_strain"], h["lateral_strain"], h["axial_stress"],
                             h["cracks"])
    notes = quasi_static(h, th.peak_index, spec)
    for n in notes:
        warnings.warn(n, stacklevel=2)
    cracks = cracks_since(load)
    summary = base_summary("ucs", spec, load, cracks, t0, strain_rate, reason, notes) | {
        "peak_stress_pa": th.peak_stress, "youngs_modulus_pa": th.E, "poisson_ratio": th.nu,
        "crack_initiation_pa": th.ci_lsr, "crack_damage_pa": th.cd_volumetric,
        "thresholds": th.as_dict(),
        "platen_imbalance_before_peak": imbalance(h, th.peak_index),
        "specimen": {"width_m": load.width0, "height_m": load.height0},
        "interpretation": "2D (plane stress): E and ν are the specimen's in-plane moduli",
    }
    return TestResult(summary, h, cracks, spec, notes, load.snapshots)
