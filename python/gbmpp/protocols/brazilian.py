"""Brazilian test: a disc specimen between two frictionless rigid platens; the tensile strength
BTS = 2P/(πDt) at the peak platen force P (ISRM 1978)."""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

import numpy as np

from gbmpp import __version__
from gbmpp.protocols.platens import Loading, drive
from gbmpp.protocols.ucs import _check_steps, _imbalance, _quasi_static, _validate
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
    strain_rate = _validate("strain_rate", strain_rate, 0.0, 100.0)
    _check_steps(chunk, ramp_steps)
    stop_fraction = _validate("stop_fraction", stop_fraction, 0.0, 1.0)
    max_strain = _validate("max_strain", max_strain, 0.0, 0.5)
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
    notes = _quasi_static(h, peak, spec)
    for n in notes:
        warnings.warn(n, stacklevel=2)
    cracks = sim.cracks()
    during = cracks["step"] >= load.start_step  # not the genesis' or the consolidation's
    cracks = {k: v[during] for k, v in cracks.items()}
    fam, mode = cracks["family"], cracks["mode"]
    summary = {
        "test": "brazilian", "rock": spec.rock.name, "seed": spec.seed,
        "n_particles": spec.n_particles, "n_grains": spec.n_grains,
        "heterogeneity_index": spec.heterogeneity_index,
        "mean_grain_size_m": spec.mean_grain_size,
        "tensile_strength_pa": float(h["axial_stress"][peak]),
        "peak_force_n": float(h["axial_stress"][peak] * np.pi * diameter / 2
                              * sim._core.thickness),
        "peak_stress_pa": float(h["axial_stress"][peak]),
        "cracks": {"total": int(len(fam)), "tensile": int(np.sum(mode == 1)),
                   "shear": int(np.sum(mode == 2)), "intragrain": int(np.sum(fam == 0)),
                   "grain_boundary": int(np.sum(fam == 1))},
        "thresholds": {"peak_stress": float(h["axial_stress"][peak]), "peak_index": peak},
        "strain_rate_per_s": strain_rate, "stop": reason,
        "steps": int(sim.step - load.start_step), "wall_time_s": time.perf_counter() - t0,
        "gbmpp_version": __version__, "warnings": notes,
        "platen_imbalance_before_peak": _imbalance(h, peak),
        "specimen": {"diameter_m": diameter},
    }
    return TestResult(summary, h, cracks, spec, notes, load.snapshots)
