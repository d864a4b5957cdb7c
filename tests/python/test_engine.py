"""The engine through the Python API: dynamics, views, walls, energy, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_box_packing

import gbmpp


def test_import_and_version():
    assert gbmpp.__version__.count(".") == 2
    assert isinstance(gbmpp.has_openmp, bool)


def test_two_disc_collision_duration(two_discs):
    sim = two_discs
    m = sim.masses[0]
    expected = np.pi * np.sqrt(0.5 * m / 1e6)  # π·√(m_eff/kn), m_eff = m/2
    sim.timestep = expected / 400
    in_contact = 0
    for _ in range(2000):
        sim.run(1)
        c = sim.contacts()
        in_contact += int(c["fn"].size > 0 and c["fn"][0] > 0)
    assert in_contact * expected / 400 == pytest.approx(expected, rel=0.01)
    assert sim.velocities[0, 0] == pytest.approx(-0.1, rel=1e-3)  # elastic rebound


def test_views_share_engine_memory(two_discs):
    sim = two_discs
    a, b = sim.positions, sim.positions
    assert np.shares_memory(a, b)
    a[1, 0] -= 1.5e-5  # push the discs together through the view: overlap 0.5e-5 m
    assert sim.positions[1, 0] == a[1, 0]
    sim.run(0)
    assert sim.contacts()["fn"][0] == pytest.approx(1e6 * 0.5e-5, rel=1e-9)
    assert not sim.forces.flags.writeable
    with pytest.raises(ValueError):
        sim.radii[0] = 1.0  # read-only: radius changes go through set_radii (mass follows)


def test_stale_view_after_resize_is_harmless(two_discs):
    sim = two_discs
    old = sim.positions
    sim.add_discs([[1.0, 1.0]], 1e-3, 2500.0)
    old[:] = 123.0  # writes into retired memory, never into freed memory
    assert sim.n_particles == 3
    assert np.all(sim.positions[:2] != 123.0)


def test_disc_on_wall_carries_its_weight():
    sim = gbmpp.Simulation(gravity=(0.0, -9.81))
    sim.add_discs([[0.0, 1.1e-3]], 1e-3, 2650.0)
    sim.set_linear(kn=1e7, ks=4e6, fric=0.5)
    sim.add_wall((0.0, 0.0), (0.0, 1.0), fric=0.5)
    sim.run(100000)
    weight = sim.masses[0] * 9.81
    assert sim.wall_forces()[0, 1] == pytest.approx(-weight, rel=1e-6)


def test_energy_balance_of_damped_compression(box_packing):
    """Work in = change of stored energy + dissipation, within 1 % of the work."""
    sim = box_packing
    # the jittered start holds strain energy and releases it violently (leapfrog errors of a few
    # % at 0.8 x the limit); let it settle, then balance the quasi-static compression
    sim.run(5000)

    def totals():
        e = sim.energy()
        return (
            e["work_boundary"] + e["work_body"],
            e["kinetic"] + e["strain"],
            e["dissipated_damping"] + e["dissipated_friction"],
            e["dissipated_friction"],
        )

    w0, s0, d0, f0 = totals()
    sim.run(25000)
    w1, s1, d1, friction = totals()
    work = w1 - w0
    assert work > 0 and friction > f0
    assert abs(work - (s1 - s0) - (d1 - d0)) < 0.01 * work


def test_run_split_equals_run_whole():
    a, b = make_box_packing(seed=3), make_box_packing(seed=3)
    a.run(4000)
    b.run(1500)
    _ = b.positions  # taking a view between runs must not change the trajectory
    b.run(2500)
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.velocities, b.velocities)
    assert a.energy() == b.energy()


@pytest.mark.skipif(not gbmpp.has_openmp, reason="built without OpenMP")
def test_thread_count_does_not_change_results():
    a = make_box_packing(nx=60, ny=60, seed=5, threads=1)
    b = make_box_packing(nx=60, ny=60, seed=5, threads=2)
    a.run(3000)
    b.run(3000)
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.wall_forces(), b.wall_forces())
    assert a.energy() == b.energy()


def test_energy_tracking_does_not_change_the_motion():
    # skipping the energy bookkeeping is skipped work only: positions identical bit for bit
    runs = []
    for track in (True, False):
        sim = make_box_packing(nx=12, ny=12)
        sim.bond_contacts(
            gbmpp.ParallelBond(pb_kn=1e13, pb_ks=4e12, pb_ten=2e5, pb_coh=4e5), gap=1e-4
        )
        sim.track_energy = track
        sim.run(3000)
        runs.append((np.array(sim.positions), sim.crack_counts()["cracks"]))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1] > 0


def test_spatial_sort_keeps_every_tag_and_its_forces():
    ref = make_box_packing(nx=30, ny=30, seed=7)
    order = np.random.default_rng(0).permutation(ref.n_particles)  # a random packing's rows
    sim = gbmpp.Simulation(damping=0.7)
    sim.add_discs(np.array(ref.positions)[order], np.array(ref.radii)[order], 2650.0)
    sim.set_linear(emod=1e8, kratio=2.5, fric=0.5)
    for k in range(4):
        w = ref.wall(k)
        sim.add_wall(w["point"], w["normal"], velocity=w["velocity"])
    sim.bond_contacts(
        gbmpp.ParallelBond(pb_kn=1e13, pb_ks=4e12, pb_ten=1e12, pb_coh=1e12), gap=1e-4
    )
    sim.run(2000)  # loaded contacts with shear history, bonds carrying force
    tags = np.array(sim.tags)
    force = dict(zip(tags, map(tuple, np.array(sim.forces)), strict=True))
    pos = dict(zip(tags, map(tuple, np.array(sim.positions)), strict=True))
    n_bonds = len(sim.bonds()["tag_a"])
    x = np.array(sim.positions)
    diameter = 2 * float(np.max(sim.radii))

    def local(xy):  # share of consecutive rows within two diameters of each other
        return np.mean(np.linalg.norm(np.diff(xy, axis=0), axis=1) < 2 * diameter)

    assert local(x) < 0.05
    sim.sort_spatially()
    sim.refresh()
    tags2 = np.array(sim.tags)
    assert sorted(tags2) == sorted(tags)
    for t, p, f in zip(tags2, np.array(sim.positions), np.array(sim.forces), strict=True):
        assert tuple(p) == pos[t]  # positions move with their tags, exactly
        # the same contacts and bonds act, summed in another order: equal to round-off
        np.testing.assert_allclose(f, force[t], rtol=1e-9, atol=1e-9 * np.abs(f).max())
    assert len(sim.bonds()["tag_a"]) == n_bonds
    assert local(np.array(sim.positions)) > 0.8  # neighbours in memory are neighbours in space
    sim.run(100)
    assert np.all(np.isfinite(sim.positions))
