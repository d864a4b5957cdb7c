"""What the protocols share: argument checks, the numerics they set, the crack log of a test
and the summary fields every test reports."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gbmpp._version import __version__
from gbmpp.analysis.quasi_static import quasi_static
from gbmpp.engine import SOURCE_COMMIT
from gbmpp.engine.density_scaling import RESCALE_SPREAD, scale_densities
from gbmpp.engine.vocabulary import count_cracks
from gbmpp.genesis import Specimen
from gbmpp.io import TestResult
from gbmpp.protocols.platens import Loading
from gbmpp.protocols.state import TestState
from gbmpp.util.provenance import run_record

SUMMARY_SCHEMA_VERSION = 1  # a summary's schema_version: raised when a key changes meaning
MIN_GRAINS_ACROSS = 10  # mean grain sizes across the smaller side below which a note is given


@dataclass(frozen=True)
class Protocol:
    """One lab test, as gbmpp.protocols.registry lists it: its name (the CLI command, the sweep
    test, a checkpoint's test), the specimen outline it needs, and its entry points: ``run(spec,
    **arguments)`` from the start, ``advance(state, control=, progress=)`` from a checkpoint,
    ``finish(state, reason)`` for the result so far."""

    name: str
    shape: str  # "rectangle" or "disc" (gbmpp.genesis.make_specimen's shapes)
    run: Callable[..., TestResult]
    advance: Callable[..., TestResult]
    finish: Callable[[TestState, str], TestResult]


def validate(name: str, value: float, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (lo < value <= hi):
        raise ValueError(f"{name} = {value!r} is not allowed: it must lie in ({lo}, {hi}]")
    return float(value)


def check_steps(chunk: int, ramp_steps: int) -> None:
    for name, v, lo in (("chunk", chunk, 1), ("ramp_steps", ramp_steps, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{name} = {v!r} is not allowed: it must be an integer >= {lo}")


def loading_params(
    *,
    strain_rate: float,
    stop_fraction: float,
    max_strain: float,
    chunk: int,
    ramp_steps: int,
    snapshots: Sequence[float],
    safety: float | None = None,
    damping: float | None = None,
    density_scaling: bool = False,
) -> dict[str, Any]:
    """The platen-loading arguments every compression-type test takes, validated, as the JSON
    values a checkpoint keeps. safety (timestep safety factor) and damping (local damping) are
    applied to the specimen when the test starts; None keeps the specimen's. density_scaling:
    equalise the discs' stability limits once the platens are on (scale_for_test)."""
    check_steps(chunk, ramp_steps)
    if not isinstance(density_scaling, bool):
        raise ValueError(
            f"density_scaling = {density_scaling!r} is not allowed: it must be true or false"
        )
    try:
        strains = [float(e) for e in snapshots]
    except (TypeError, ValueError):
        raise ValueError(
            f"snapshots = {snapshots!r} is not allowed: it must be a sequence of "
            "axial strains in [0, 1)"
        ) from None
    if not all(0.0 <= e < 1.0 for e in strains):
        raise ValueError(f"snapshots = {strains} is not allowed: strains lie in [0, 1)")
    if safety is not None:
        safety = validate("safety", safety, 0.0, 1.0)
    if damping is not None and not (
        isinstance(damping, int | float) and not isinstance(damping, bool) and 0.0 <= damping < 1.0
    ):
        raise ValueError(f"damping = {damping!r} is not allowed: it must lie in [0, 1)")
    return {
        "safety": safety,
        "damping": None if damping is None else float(damping),
        "density_scaling": density_scaling,
        "strain_rate": validate("strain_rate", strain_rate, 0.0, 100.0),
        "stop_fraction": validate("stop_fraction", stop_fraction, 0.0, 1.0),
        "max_strain": validate("max_strain", max_strain, 0.0, 0.5),
        "chunk": chunk,
        "ramp_steps": ramp_steps,
        "snapshots": strains,
    }


def apply_numerics(spec: Specimen, params: dict[str, Any]) -> None:
    """Put the test's timestep safety factor and damping on the specimen's simulation."""
    if params["safety"] is not None:
        spec.sim.safety = params["safety"]
    if params["damping"] is not None:
        spec.sim.damping = params["damping"]


def scale_for_test(spec: Specimen, params: dict[str, Any]) -> None:
    """Density scaling when the test asks for it, after the platens are on (their springs count):
    gbmpp.engine.density_scaling says what it changes. A checkpoint keeps the scaled densities,
    so a resumed test does not scale again."""
    if params.get("density_scaling", False):
        scale_densities(spec.sim)


def cracks_since(load: Loading) -> dict[str, np.ndarray]:
    """The crack log from the start of loading (not the genesis' or the consolidation's)."""
    cracks = load.sim.cracks()
    during = cracks["step"] >= load.start_step
    return {k: v[during] for k, v in cracks.items()}


def base_summary(
    state: TestState, cracks: dict[str, np.ndarray], reason: str, notes: list[str]
) -> dict[str, Any]:
    """The summary fields every test has (SI units); each protocol adds its own."""
    spec, load, test = state.spec, state.load, state.test
    return {
        "schema_version": SUMMARY_SCHEMA_VERSION,
        "test": test,
        "rock": spec.rock.name,
        "rock_parameters": spec.rock.to_dict(),  # the whole rock file, as Rock.save writes it
        "protocol_arguments": dict(state.params),
        "seed": spec.seed,
        "grain_seed": spec.grain_seed,  # None: a specimen file from before it was recorded
        # make_specimen's outline and grain method: with the rock and the seeds, the specimen
        # again (gbmpp rerun)
        "genesis": {
            "shape": spec.outline.kind,
            "width_m": spec.outline.width,
            "height_m": spec.outline.height,
            "grain_method": spec.grains.method,
        },
        "n_particles": spec.n_particles,
        "n_grains": spec.n_grains,
        "n_bonds": spec.n_bonds,
        "n_joints": spec.n_joints,  # at genesis
        "heterogeneity_index": spec.heterogeneity_index,
        "mean_grain_size_m": spec.mean_grain_size,
        **count_cracks(cracks["family"], cracks["mode"]),  # cracks, cracks_shear, ...
        "strain_rate_per_s": state.params["strain_rate"],
        "stop": reason,
        "steps": int(load.sim.step - load.start_step),
        "wall_time_s": state.wall_time(),
        "gbmpp_version": __version__,
        "warnings": [*notes, *size_notes(spec)],
        "run": run_record(spec.sim.num_threads, SOURCE_COMMIT),
        "numerics": {
            "timestep_safety": spec.sim.safety,
            "damping": spec.sim.damping,
            "density_scaling": bool(state.params.get("density_scaling", False)),
            # the loading loop's rescaling rule (rescale_if_spread); null: no density scaling
            "density_rescale_spread": (
                RESCALE_SPREAD if state.params.get("density_scaling", False) else None
            ),
        },
    }


def size_notes(spec: Specimen) -> list[str]:
    """A note when the specimen is under MIN_GRAINS_ACROSS mean grain sizes across its smaller
    side: its strength and thresholds then depend on the specimen's size and on which grains
    the outline cuts. The ISRM's suggested method asks for a diameter of at least 10 times the
    largest grain, which is stricter."""
    across = min(spec.outline.width, spec.outline.height) / spec.mean_grain_size
    if across >= MIN_GRAINS_ACROSS:
        return []
    return [
        f"the specimen is {across:.1f} mean grain sizes across its smaller side (d̄ = "
        f"{spec.mean_grain_size * 1e3:.3g} mm): under about {MIN_GRAINS_ACROSS} its results "
        "depend on the specimen's size"
    ]


def specimen_volume(spec: Specimen) -> float:
    """The specimen's volume, m³: its outline's area × the disc thickness."""
    return spec.outline.area * spec.sim.thickness


def quasi_static_notes(h: dict[str, np.ndarray], peak: int, spec: Specimen) -> list[str]:
    """The quasi-static checks of gbmpp.analysis.quasi_static for this specimen's test."""
    return quasi_static(h, peak, specimen_volume(spec))
