"""The fine packing's stress stage by FIRE relaxations and a secant radius controller
(pack_vessel's ``packing_relaxation = "fire"``, an experiment no rock uses: it is not faster in
general; docs/theory.md, "Fine packing", and bench/RESULTS.md, "FIRE for the stress stage").

After the expansion the packing is jammed at several times σ0. Under local damping its wall
stress creeps down at fixed radii for tens of thousands of steps (a relaxation capped at 4,000
steps still loses 5–50 % of its stress in the next one), so a controller reading it is aiming
at a moving target. FIRE (gbmpp.engine.Simulation.minimize) brings each state to the force
ratio 1e-3, where the stress is a function of the radii; a uniform radius change Δ (relative)
then moves it by K·Δ, and K, measured on the last two relaxed states, aims the next change.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gbmpp.engine import Simulation

# K/(2E*) of the relaxed packings: 0.33–0.35 measured on six 25 × 50 mm specimens of the preset
# (seeds 1–6, from 5σ0 to σ0); the first step uses it, every later one the measured secant
K_START = 0.35
K_BOUNDS = (0.02, 1.0)  # the secant's clamp, as fractions of 2E*: a noisy pair cannot run off
RELAX_STEPS = 4000  # steps per FIRE call; a state not relaxed by then gets more calls
RELAX_CALLS = 4  # calls at most per state
JAMMED = 0.2  # a stress below this fraction of σ0: unjammed, the radii grow back by doubling


def reduce_to_stress(
    sim: Simulation,
    radii: np.ndarray,
    stress: Callable[[], float],
    minimize: Callable[[float, int], int],
    *,
    isotropic_stress: float,
    emod: float,
    stress_tolerance: float,
    force_ratio_tol: float,
    max_changes: int,
) -> np.ndarray:
    """Bring the mean wall stress (`stress()`, Pa) within `stress_tolerance` of
    `isotropic_stress` by uniform changes of `radii` (m, (N,), in the simulation's row order;
    returned as last set), each state relaxed by `minimize(tol, max_steps)` to
    `force_ratio_tol`. `emod`: the packing contacts' modulus (Pa). At most `max_changes`."""
    two_e = 2.0 * emod
    k = K_START * two_e
    grow = 0.5 * isotropic_stress / two_e

    def relax() -> None:
        for _ in range(RELAX_CALLS):
            minimize(force_ratio_tol, RELAX_STEPS)
            if sim.force_ratio() < force_ratio_tol:
                return

    relax()
    sigma = stress()
    r = radii.copy()
    for _ in range(max_changes):
        if abs(sigma / isotropic_stress - 1) < stress_tolerance:
            break
        jammed = sigma > JAMMED * isotropic_stress
        if jammed:  # to σ0, or a decade down from far above it
            change = -(sigma - max(isotropic_stress, 0.1 * sigma)) / k
            # an unjamming after this change regrows from a quarter of it, as the damped stage
            grow = max(0.5 * isotropic_stress / two_e, 0.25 * abs(change))
        else:
            change = grow
            grow *= 2.0
        r *= 1.0 + change
        sim.set_radii(r)
        relax()
        after = stress()
        relaxed = sim.force_ratio() < force_ratio_tol  # an unrelaxed state's stress still creeps
        rising = (after - sigma) * change > 0  # the stress moved with the radii
        if relaxed and jammed and rising and after > JAMMED * isotropic_stress:
            k = float(np.clip((after - sigma) / change, K_BOUNDS[0] * two_e, K_BOUNDS[1] * two_e))
        sigma = after
    return r
