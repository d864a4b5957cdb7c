"""The bonded specimen's relaxation: once the vessel is removed, the genesis stress locked into
the links relaxes until the force ratio (Simulation.force_ratio) is below RELAXED_FORCE_RATIO,
checked every RELAX_CHUNK steps, or RELAX_MAX_STEPS have run. Rock.specimen_relaxation picks
how: "damped" runs the engine with its local damping (PFC's procedure); "fire" minimises with
FIRE (Simulation.minimize), which needs fewer steps for the same criterion (docs/theory.md,
"Relaxation of the bonded specimen")."""

from __future__ import annotations

from gbmpp.engine import Simulation

RELAXED_FORCE_RATIO = 1e-4
RELAX_CHUNK = 250  # steps between checks
RELAX_MAX_STEPS = 40 * RELAX_CHUNK


def relax_specimen(sim: Simulation, method: str) -> int:
    """Relax `sim` by `method` ("damped" or "fire", Rock.specimen_relaxation); the steps run."""
    if method == "fire":
        return sim.minimize(RELAXED_FORCE_RATIO, RELAX_MAX_STEPS, RELAX_CHUNK)
    if method != "damped":
        raise ValueError(f"specimen_relaxation = {method!r} is not allowed: 'damped' or 'fire'")
    steps = 0
    while steps < RELAX_MAX_STEPS:
        sim.run(RELAX_CHUNK)
        steps += RELAX_CHUNK
        if sim.force_ratio() < RELAXED_FORCE_RATIO:
            break
    return steps
