"""What the protocols share: argument checks, the quasi-static checks, the crack log of a test
and the summary fields every test reports."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from gbmpp import __version__
from gbmpp.protocols.platens import Loading
from gbmpp.protocols.state import TestState
from gbmpp.specimen import Specimen

IMBALANCE_LIMIT = 0.01  # platen force imbalance before peak, fraction of the mean
KINETIC_LIMIT = 1e-3  # kinetic energy / elastic work σε/2·V at peak


def validate(name: str, value: float, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (lo < value <= hi):
        raise ValueError(f"{name} = {value!r} is not allowed: it must lie in ({lo}, {hi}]")
    return float(value)


def check_steps(chunk: int, ramp_steps: int) -> None:
    for name, v, lo in (("chunk", chunk, 1), ("ramp_steps", ramp_steps, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{name} = {v!r} is not allowed: it must be an integer >= {lo}")


def loading_params(*, strain_rate: float, stop_fraction: float, max_strain: float, chunk: int,
                   ramp_steps: int, snapshots: Sequence[float], safety: float | None = None,
                   damping: float | None = None) -> dict[str, Any]:
    """The platen-loading arguments every compression-type test takes, validated, as the JSON
    values a checkpoint keeps. safety (timestep safety factor) and damping (local damping) are
    applied to the specimen when the test starts; None keeps the specimen's."""
    check_steps(chunk, ramp_steps)
    try:
        strains = [float(e) for e in snapshots]
    except (TypeError, ValueError):
        raise ValueError(f"snapshots = {snapshots!r} is not allowed: it must be a sequence of "
                         "axial strains in [0, 1)") from None
    if not all(0.0 <= e < 1.0 for e in strains):
        raise ValueError(f"snapshots = {strains} is not allowed: strains lie in [0, 1)")
    if safety is not None:
        safety = validate("safety", safety, 0.0, 1.0)
    if damping is not None and not (isinstance(damping, int | float)
                                    and not isinstance(damping, bool) and 0.0 <= damping < 1.0):
        raise ValueError(f"damping = {damping!r} is not allowed: it must lie in [0, 1)")
    return {"safety": safety, "damping": None if damping is None else float(damping),
            "strain_rate": validate("strain_rate", strain_rate, 0.0, 100.0),
            "stop_fraction": validate("stop_fraction", stop_fraction, 0.0, 1.0),
            "max_strain": validate("max_strain", max_strain, 0.0, 0.5),
            "chunk": chunk, "ramp_steps": ramp_steps, "snapshots": strains}


def apply_numerics(spec: Specimen, params: dict[str, Any]) -> None:
    """Put the test's timestep safety factor and damping on the specimen's simulation."""
    if params["safety"] is not None:
        spec.sim._core.safety = params["safety"]
    if params["damping"] is not None:
        spec.sim.damping = params["damping"]


def loaded(h: dict[str, np.ndarray], peak: int) -> np.ndarray:
    """Samples before peak between 20 % (after the ramp's transient) and 90 % of peak (before
    the failure's own dynamics: measured 0.02 % median, 5–7 % spikes at peak at any rate)."""
    s = h["axial_stress"]
    idx = np.arange(len(s))
    return (idx <= peak) & (s >= 0.2 * s[peak]) & (s <= 0.9 * s[peak])


def imbalance(h: dict[str, np.ndarray], peak: int) -> dict[str, float] | None:
    """Platen force imbalance over 20–90 % of peak: the 95th percentile is the quasi-static
    measure; single samples right after a crack event spike (measured 1.4–4 % at 0.5 and 2 /s
    alike, median 4e-5–5e-4), so the maximum is reported but not judged."""
    sel = loaded(h, peak)
    return spread(h["platen_imbalance"][sel])


def spread(x: np.ndarray) -> dict[str, float] | None:
    """95th percentile (the judged value), median and maximum; None for no samples."""
    if len(x) == 0:
        return None
    return {"p95": float(np.percentile(x, 95)), "median": float(np.median(x)),
            "max": float(np.max(x))}


def quasi_static(h: dict[str, np.ndarray], peak: int, spec: Specimen) -> list[str]:
    notes = []
    imb = imbalance(h, peak)
    if imb is not None and imb["p95"] > IMBALANCE_LIMIT:
        notes.append(f"not quasi-static: the platen force imbalance (95th percentile before "
                     f"peak) is {100 * imb['p95']:.2f} % of the mean (limit "
                     f"{100 * IMBALANCE_LIMIT:.0f} %); lower the strain rate")
    ke = kinetic_ratio(h, peak, spec)
    if ke is not None and ke["p95"] > KINETIC_LIMIT:
        notes.append(f"not quasi-static: kinetic energy is {ke['p95']:.2e} of the elastic work "
                     f"(95th percentile before peak; limit {KINETIC_LIMIT:g}); lower the strain "
                     "rate")
    return notes


def kinetic_ratio(h: dict[str, np.ndarray], peak: int, spec: Specimen) -> dict[str, float] | None:
    """Kinetic energy over the elastic work ½σεV over 20–90 % of peak. Judged like the platen
    imbalance, by the 95th percentile: the sample at the peak itself carries the energy of the
    cracks forming there (measured 1.6e-3 on a Brazilian disc whose pre-peak median is 3e-6 and
    95th percentile 7.6e-5)."""
    sel = loaded(h, peak)
    volume = spec.outline.area * spec.sim._core.thickness
    work = 0.5 * h["axial_stress"][sel] * h["axial_strain"][sel] * volume
    good = work > 0
    return spread(h["kinetic_energy"][sel][good] / work[good])


def cracks_since(load: Loading) -> dict[str, np.ndarray]:
    """The crack log from the start of loading (not the genesis' or the consolidation's)."""
    cracks = load.sim.cracks()
    during = cracks["step"] >= load.start_step
    return {k: v[during] for k, v in cracks.items()}


def base_summary(state: TestState, cracks: dict[str, np.ndarray], reason: str,
                 notes: list[str]) -> dict[str, Any]:
    """The summary fields every test has (SI units); each protocol adds its own."""
    spec, load, test = state.spec, state.load, state.test
    fam, mode = cracks["family"], cracks["mode"]
    return {
        "test": test, "rock": spec.rock.name, "seed": spec.seed,
        "n_particles": spec.n_particles, "n_grains": spec.n_grains,
        "n_bonds": spec.n_bonds, "n_joints": spec.n_joints,  # at genesis
        "heterogeneity_index": spec.heterogeneity_index,
        "mean_grain_size_m": spec.mean_grain_size,
        "cracks": {"total": int(len(fam)), "tensile": int(np.sum(mode == 1)),
                   "shear": int(np.sum(mode == 2)), "intragrain": int(np.sum(fam == 0)),
                   "grain_boundary": int(np.sum(fam == 1))},
        "strain_rate_per_s": state.params["strain_rate"], "stop": reason,
        "steps": int(load.sim.step - load.start_step), "wall_time_s": state.wall_time(),
        "gbmpp_version": __version__, "warnings": notes,
    }
