"""Numerical stability stress tests (issue 6): a fixed timestep near the limit, a 10:1 stiffness
contrast between minerals, a million undamped steps without secular energy drift, and a random
overlapping start that relaxes instead of producing NaN."""

from __future__ import annotations

import numpy as np
import pytest

import gbmpp

SPACING = 1e-3  # m, lattice pitch


def _lattice(nx: int, ny: int) -> np.ndarray:
    rows = []
    for j in range(ny):
        x = (np.arange(nx) + 0.5 * (j % 2)) * SPACING
        rows.append(np.column_stack([x, np.full(nx, j * SPACING * np.sqrt(3) / 2)]))
    return np.vstack(rows)


def _install_bonds(sim: gbmpp.Simulation, emod: float, contrast: float = 1.0) -> None:
    """Bond every lattice neighbour (gap 0.1 × pitch); bonds with both discs in the upper half
    get `contrast` × emod."""
    pos = np.array(sim.positions)
    a, b = sim.pairs_within_gap(0.1 * SPACING + 1e-6)
    a, b = np.asarray(a), np.asarray(b)
    upper = (pos[a, 1] > pos[:, 1].mean()) & (pos[b, 1] > pos[:, 1].mean())
    for mask, e in ((~upper, emod), (upper, contrast * emod)):
        if mask.any():
            bond = gbmpp.ParallelBond(pb_emod=e, pb_kratio=2.5, pb_ten=1e12, pb_coh=1e12)
            sim.add_parallel_bonds(a[mask], b[mask], bond)


def _bonded_lattice(
    nx: int = 7,
    ny: int = 7,
    contrast: float = 1.0,
    seed: int = 0,
    v: float = 1e-3,
    bonds: bool = True,
) -> gbmpp.Simulation:
    """Undamped triangular lattice of discs of radius 0.45 × pitch, every neighbour bonded
    (so no linear contact ever closes: a smooth, conservative spring network), random
    velocities and spins of scale v. With contrast ≠ 1 the upper half of the rows is a second
    "mineral" whose bonds are `contrast` times stiffer."""
    pos = _lattice(nx, ny)
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs(pos, 0.45 * SPACING, 2650.0)
    sim.set_linear(emod=1e9, kratio=2.5, fric=0.5)
    if bonds:
        _install_bonds(sim, 1e9, contrast)
    rng = np.random.default_rng(seed)
    sim.velocities[:] = rng.normal(0.0, v, (len(pos), 2))
    sim.spins[:] = rng.normal(0.0, v / SPACING, len(pos))
    return sim


def _energy_series(sim: gbmpp.Simulation, steps: int, every: int) -> np.ndarray:
    out = []
    for _ in range(steps // every):
        sim.run(every)
        e = sim.energy()
        out.append(e["kinetic"] + e["strain"] + e["strain_bond"])
    return np.array(out)


def _drift(energy: np.ndarray, every: int) -> tuple[float, float]:
    """(fitted slope per step / mean energy, fitted change over the run / mean energy)."""
    steps = np.arange(len(energy)) * every
    slope = np.polyfit(steps, energy, 1)[0] / energy.mean()
    return slope, slope * steps[-1]


def test_a_million_undamped_steps_without_secular_drift():
    sim = _bonded_lattice()
    energy = _energy_series(sim, 1_000_000, 1000)
    assert np.all(np.isfinite(energy)) and energy.min() > 0
    slope, change = _drift(energy, 1000)
    # the bound: slope below 1e-6 of the energy per step (measured 4e-10). Stronger: the
    # fitted change over the whole run stays below 1 % of the energy (measured 4e-4) while the
    # energy oscillates by ~4 % (leapfrog's bounded O(Δt²) error, not a drift)
    assert abs(slope) < 1e-6
    assert abs(change) < 1e-2
    assert sim.timestep_flags == (0, 0.0)


def test_fixed_timestep_at_095_of_the_limit_is_stable():
    sim = _bonded_lattice(seed=1)
    limit = sim.stability_limit()
    sim.timestep = 0.95 * limit
    energy = _energy_series(sim, 100_000, 500)
    # unstable leapfrog grows exponentially: within 1e5 steps it would overflow; here the energy
    # keeps its level (the bound is conservative, so 0.95 × bound is below the true limit)
    assert np.all(np.isfinite(energy))
    assert energy.max() < 1.2 * energy[0] and energy.min() > 0.8 * energy[0]
    with pytest.raises(ValueError, match=r"above the stability limit"):
        sim.timestep = 1.2 * sim.stability_limit()
    assert sim.timestep_flags == (0, 0.0)


def test_fixed_timestep_overtaken_by_stiffer_springs_is_flagged_and_stopped():
    # a fixed timestep accepted while nothing was bonded; then bonds are installed so that it
    # is 1.25 × or 3 × their limit: the run stops at once with a clear error, counts the
    # excess and falls back to the automatic timestep, with the state of the last good step
    # nothing in range: the automatic timestep comes from one nominal contact
    dt = _bonded_lattice(seed=3, bonds=False).timestep
    ratio_at_1gpa = dt / _bonded_lattice(seed=3).stability_limit()
    for target in (1.25, 3.0):
        sim = _bonded_lattice(seed=3, bonds=False)
        sim.timestep = dt
        # only bonds are within range, so the limit scales as 1/√E exactly
        _install_bonds(sim, 1e9 * (target / ratio_at_1gpa) ** 2)
        with pytest.raises(gbmpp.SimulationError, match=r"x the stability limit"):
            sim.run(10)
        assert sim.timestep < dt  # it fell back to the automatic timestep
        count, worst = sim.timestep_flags
        assert count == 1 and worst == pytest.approx(target, rel=1e-6)
        sim.run(100)  # and goes on, stably, at the automatic timestep
        assert np.all(np.isfinite(sim.positions))


def test_ten_to_one_stiffness_contrast_between_minerals():
    soft, hard = _bonded_lattice(seed=2), _bonded_lattice(seed=2, contrast=10.0)
    # the automatic timestep follows the stiffer mineral: √10 shorter, to 5 % (the disc sizes
    # are equal, so the bound scales with √k of the stiffest springs)
    assert hard.timestep == pytest.approx(soft.timestep / np.sqrt(10), rel=0.05)
    energy = _energy_series(hard, 200_000, 1000)
    slope, change = _drift(energy, 1000)
    assert np.all(np.isfinite(energy))
    assert abs(slope) < 1e-6 and abs(change) < 1e-2


def test_random_overlapping_start_relaxes_without_nan():
    rng = np.random.default_rng(4)
    n, r = 400, 0.5e-3
    pos = rng.uniform(0.0, 10e-3, (n, 2))  # packing fraction ~3: most discs overlap deeply
    pos[1] = pos[0]  # and two share a centre (the contact normal has no direction)
    sim = gbmpp.Simulation(damping=0.7)
    sim.add_discs(pos, r, 2650.0)
    sim.set_linear(emod=1e8, kratio=2.5, fric=0.5)
    for _ in range(40):
        sim.run(500)
        assert np.all(np.isfinite(sim.positions)) and np.all(np.isfinite(sim.velocities))
    # the discs have pushed apart: the deepest remaining overlap is below 1 % of a radius
    c = sim.contacts()
    x = np.array(sim.positions)
    d = np.linalg.norm(x[c["j"]] - x[c["i"]], axis=1)
    assert (2 * r - d).max(initial=0.0) < 0.01 * r
