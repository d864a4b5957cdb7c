"""Uniaxial compression (UCS): a rectangular specimen between frictionless rigid platens driven
at a strain rate, stopped at a post-peak fraction of the peak or at a strain limit."""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

import numpy as np

from gbmpp import __version__
from gbmpp.analysis import analyse_compression
from gbmpp.protocols.platens import Loading, drive
from gbmpp.results import TestResult
from gbmpp.specimen import Specimen

IMBALANCE_LIMIT = 0.01  # platen force imbalance before peak, fraction of the mean
KINETIC_LIMIT = 1e-3  # kinetic energy / elastic work σε/2·V at peak


def _validate(name: str, value: float, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (lo < value <= hi):
        raise ValueError(f"{name} = {value!r} is not allowed: it must lie in ({lo}, {hi}]")
    return float(value)


def _check_steps(chunk: int, ramp_steps: int) -> None:
    for name, v, lo in (("chunk", chunk, 1), ("ramp_steps", ramp_steps, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{name} = {v!r} is not allowed: it must be an integer >= {lo}")


def ucs(spec: Specimen, *, strain_rate: float = 1.0, stop_fraction: float = 0.8,
        max_strain: float = 0.02, chunk: int = 200, ramp_steps: int = 2000,
        progress: bool = False,
        snapshots: Sequence[float] = ()) -> TestResult:
    """Run a UCS test on `spec` (its simulation is loaded in place). strain_rate in 1/s (each
    platen moves at ½ε̇H₀); stop when σ1 falls below stop_fraction × peak after the peak, or at
    max_strain. Returns the history, the crack log and the summary with every threshold."""
    if spec.outline.kind != "rectangle":
        raise ValueError(f"a UCS test needs a rectangular specimen, got {spec.outline.kind!r}")
    strain_rate = _validate("strain_rate", strain_rate, 0.0, 100.0)
    _check_steps(chunk, ramp_steps)
    stop_fraction = _validate("stop_fraction", stop_fraction, 0.0, 1.0)
    max_strain = _validate("max_strain", max_strain, 0.0, 0.5)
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
    notes = _quasi_static(h, th.peak_index, spec)
    for n in notes:
        warnings.warn(n, stacklevel=2)
    cracks = sim.cracks()
    during = cracks["step"] >= load.start_step  # not the genesis' or the consolidation's
    cracks = {k: v[during] for k, v in cracks.items()}
    fam, mode = cracks["family"], cracks["mode"]
    summary = {
        "test": "ucs", "rock": spec.rock.name, "seed": spec.seed,
        "n_particles": spec.n_particles, "n_grains": spec.n_grains,
        "heterogeneity_index": spec.heterogeneity_index,
        "mean_grain_size_m": spec.mean_grain_size,
        "peak_stress_pa": th.peak_stress, "youngs_modulus_pa": th.E, "poisson_ratio": th.nu,
        "crack_initiation_pa": th.ci_lsr, "crack_damage_pa": th.cd_volumetric,
        "cracks": {"total": int(len(fam)), "tensile": int(np.sum(mode == 1)),
                   "shear": int(np.sum(mode == 2)), "intragrain": int(np.sum(fam == 0)),
                   "grain_boundary": int(np.sum(fam == 1))},
        "thresholds": th.as_dict(),
        "strain_rate_per_s": strain_rate, "stop": reason,
        "platen_imbalance_before_peak": _imbalance(h, th.peak_index),
        "steps": int(sim.step - load.start_step), "wall_time_s": time.perf_counter() - t0,
        "gbmpp_version": __version__, "warnings": notes,
        "specimen": {"width_m": load.width0, "height_m": load.height0},
        "interpretation": "2D (plane stress): E and ν are the specimen's in-plane moduli",
    }
    return TestResult(summary, h, cracks, spec, notes, load.snapshots)


def _loaded(h: dict[str, np.ndarray], peak: int) -> np.ndarray:
    """Samples before peak between 20 % (after the ramp's transient) and 90 % of peak (before
    the failure's own dynamics: measured 0.02 % median, 5–7 % spikes at peak at any rate)."""
    s = h["axial_stress"]
    idx = np.arange(len(s))
    return (idx <= peak) & (s >= 0.2 * s[peak]) & (s <= 0.9 * s[peak])


def _imbalance(h: dict[str, np.ndarray], peak: int) -> dict[str, float] | None:
    """Platen force imbalance over 20–90 % of peak: the 95th percentile is the quasi-static
    measure; single samples right after a crack event spike (measured 1.4–4 % at 0.5 and 2 /s
    alike, median 4e-5–5e-4), so the maximum is reported but not judged."""
    sel = _loaded(h, peak)
    if not np.any(sel):
        return None
    x = h["platen_imbalance"][sel]
    return {"p95": float(np.percentile(x, 95)), "median": float(np.median(x)),
            "max": float(np.max(x))}


def _quasi_static(h: dict[str, np.ndarray], peak: int, spec: Specimen) -> list[str]:
    notes = []
    imb = _imbalance(h, peak)
    if imb is not None and imb["p95"] > IMBALANCE_LIMIT:
        notes.append(f"not quasi-static: the platen force imbalance (95th percentile before "
                     f"peak) is {100 * imb['p95']:.2f} % of the mean (limit "
                     f"{100 * IMBALANCE_LIMIT:.0f} %); lower the strain rate")
    volume = spec.outline.area * spec.sim._core.thickness
    work = 0.5 * h["axial_stress"][peak] * h["axial_strain"][peak] * volume
    if work > 0 and h["kinetic_energy"][peak] / work > KINETIC_LIMIT:
        notes.append(f"not quasi-static: kinetic energy at peak is "
                     f"{h['kinetic_energy'][peak] / work:.2e} of the elastic work (limit "
                     f"{KINETIC_LIMIT:g}); lower the strain rate")
    return notes
