"""Density scaling for quasi-static tests (PFC's timestep scaling, here with the specimen's mass
kept): every disc gets a density for which its own stability limit is the same, so the smallest
and stiffest discs no longer set the timestep of all the others.

Explicit integration is stable while Δt < 2/ω_max. With unit masses, disc k's Gershgorin rows
Q_k (N/m, the largest of its x, y and θ rows, θ weighed in radii:
Simulation.unit_mass_stiffness)
bound its own ω² by Q_k/m_k, so the disc with the largest Q_k/m_k sets the timestep. Setting
m_k = c·Q_k makes Q_k/m_k = 1/c for every disc; c is chosen so that the specimen keeps its total
mass, so its slowest mode (the platens against the specimen's mass) is about where it was and a
test at a given strain rate stays as quasi-static as before. M⁻¹K is similar to a matrix whose
Gershgorin rows are disc k's over m_k, so after the scaling ω² ≤ 1/c for the whole specimen and the
per-disc bound of the limit grows by √(c · max_k Q_k/m_k). The run uses the engine's own bound,
which mixes the masses of the two discs of each spring and may gain less (DensityScaling.gain is
what it gained).

A test scales once when its platens are on and again whenever the springs have changed enough
(rescale_if_spread, checked by the loading loop before every chunk): a disc made light while it
had few springs can gain contacts under load, and the engine's timestep, recomputed at every
list rebuild, then falls back towards the unscaled one (bench/RESULTS.md, "Density scaling under
load"; python bench/bench_density_trace.py). A rescaling keeps the
velocities, so it changes the momentum and kinetic energy of the discs it reweighs; whether a
scaled test stays within tolerance of the reference is what bench/RESULTS.md's run-time-against-
error plan measures, not something assumed here.

What it changes: inertia, not statics. A disc's density becomes c·Q_k/(πR_k²t); the inertia
follows the density (I = m R²/2), so the total rotational inertia is not kept: mass moves to the
small discs, so it falls. Wave speeds change locally (light, stiff discs are made heavier, large
or weakly linked ones lighter), so dynamic effects (crack-tip speeds, the kinetic energy at a
break) change, and a static equilibrium does not. Between two scalings a contact that closes adds
stiffness the scaling did not see; the engine's automatic timestep, recomputed from the current
springs at every list rebuild, keeps the run stable meanwhile.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gbmpp.engine.simulation import Simulation

# max_k Q_k/m_k over Σ Q_k / Σ m_k above which a test scales again: the per-disc bound's limit
# is then about 2 % (√1.04) below the equalised one
RESCALE_SPREAD = 1.04


@dataclass(frozen=True)
class DensityScaling:
    """What a scaling did: the stability limits before and after [s] and the range of the
    density factors (new/old, dimensionless) over the scaled discs."""

    limit_before_s: float
    limit_after_s: float
    factor_min: float
    factor_max: float
    scaled_discs: int

    @property
    def gain(self) -> float:
        """The stability limit after over before: the fewer steps a test takes, as a factor."""
        return self.limit_after_s / self.limit_before_s


def scale_densities(sim: Simulation) -> DensityScaling:
    """Give every disc with a spring on it the density that equalises its own stability limit,
    keeping the total mass of those discs (module docstring). Discs with no spring keep theirs.
    Raises ValueError when no disc has a spring (there is nothing to scale)."""
    need = sim.unit_mass_stiffness().max(axis=1)  # (N,) N/m
    if not (need > 0.0).any():
        raise ValueError(
            "density scaling needs springs (contacts, bonds or joints) on the discs: none of the "
            f"{sim.n_particles} discs has one"
        )
    return _scale(sim, need)


def rescale_if_spread(sim: Simulation, spread: float = RESCALE_SPREAD) -> DensityScaling | None:
    """Scale again (scale_densities) when the springs have changed since the last scaling so
    that the largest Q_k/m_k exceeds `spread` × the mean Σ Q_k / Σ m_k over the discs with a
    spring (1 right after a scaling); None when it does not, or when no disc has a spring. The
    rule reads only the current state, so a test resumed from a checkpoint rescales at the same
    steps as one run through."""
    need = sim.unit_mass_stiffness().max(axis=1)  # (N,) N/m
    scaled = need > 0.0  # (N,) bool
    if not scaled.any():
        return None
    mass = np.asarray(sim.masses)[scaled]  # kg
    if (need[scaled] / mass).max() <= spread * need[scaled].sum() / mass.sum():
        return None
    return _scale(sim, need)


def _scale(sim: Simulation, need: np.ndarray) -> DensityScaling:
    """m_k = c·need_k on the discs with need_k > 0 (`need` (N,) N/m), Σ m kept over them."""
    before = sim.stability_limit()
    scaled = need > 0.0  # (N,) bool: the discs with a spring (a NaN row is left out too)
    mass = np.array(sim.masses)  # (N,) kg, a copy: set_density below reallocates the view
    c = mass[scaled].sum() / need[scaled].sum()  # s²: mass per unit stiffness
    factor = np.ones_like(mass)  # (N,) new/old density, dimensionless
    factor[scaled] = c * need[scaled] / mass[scaled]
    sim.set_density(np.asarray(sim.densities) * factor)
    return DensityScaling(
        limit_before_s=before,
        limit_after_s=sim.stability_limit(),
        factor_min=float(factor[scaled].min()),
        factor_max=float(factor[scaled].max()),
        scaled_discs=int(scaled.sum()),
    )
