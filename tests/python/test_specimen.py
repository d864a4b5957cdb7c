"""GBM specimens: overlay, contact classification (bond xor joint), joint normals from the grain
edges, heterogeneity, picture, shapes, determinism, bad input."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pytest
from conftest import small_rock

import gbmpp
from gbmpp.genesis.geometry import containing_polygon
from gbmpp.genesis.specimen import (
    BOND_GAP,
    GENESIS_STAGES,
    default_grain_seed,
    joint_normals,
    make_specimen,
    microcracked,
)
from gbmpp.viz import plot_specimen


@pytest.fixture(scope="module")
def rock():
    return small_rock()


@pytest.fixture(scope="module")
def spec(rock):
    return make_specimen(rock, width=0.025, height=0.05, seed=3)


def link_table(spec):
    b, j = spec.sim.bonds(), spec.sim.joints()
    return b, j


def rows(spec, tags):
    """Current rows of tags (the specimen's rows are sorted in space, so tags are not rows)."""
    return spec.sim.rows_of(tags)


def test_every_contact_is_a_bond_xor_a_joint(spec):
    b, j = link_table(spec)
    bonds = {(min(x, y), max(x, y)) for x, y in zip(b["tag_a"], b["tag_b"], strict=True)}
    joints = {(min(x, y), max(x, y)) for x, y in zip(j["tag_a"], j["tag_b"], strict=True)}
    assert bonds.isdisjoint(joints)
    assert len(bonds) == len(b["tag_a"]) and len(joints) == len(j["tag_a"])
    # every pair within the bond gap got one of them: none is left to link
    left = spec.sim.pairs_within_gap(BOND_GAP * spec.rock.radius_min)[0]
    assert len(left) == 0
    grain = np.array(spec.sim.grains)
    assert np.all(grain[rows(spec, b["tag_a"])] == grain[rows(spec, b["tag_b"])])
    assert np.all(grain[rows(spec, j["tag_a"])] != grain[rows(spec, j["tag_b"])])
    assert spec.n_bonds == len(bonds) and spec.n_joints == len(joints)
    # bonds carry their mineral's parameters: one intragrain bond per disc at least
    assert len(bonds) > spec.n_particles and len(joints) > 0.1 * len(bonds)


def test_discs_join_the_grain_containing_their_centre(spec):
    # the packing keeps the genesis order, which is the tag order; the rows are sorted in space
    owner = containing_polygon(np.array(spec.packing.positions), spec.grains.polygons)
    owner = owner[np.array(spec.sim.tags)]
    inside = owner >= 0
    assert np.mean(inside) > 0.995
    assert np.array_equal(owner[inside], spec.particle_grain[inside])
    assert np.array_equal(spec.particle_mineral, spec.grains.mineral[spec.particle_grain])
    assert np.array_equal(np.array(spec.sim.minerals), spec.particle_mineral)


def test_joint_normals_are_the_grain_edge_normals(spec):
    j = spec.sim.joints()
    x = np.array(spec.packing.positions)  # in tag order
    ga = spec.particle_grain[rows(spec, j["tag_a"])]
    gb = spec.particle_grain[rows(spec, j["tag_b"])]
    normals, _ = joint_normals(spec.grains, ga, gb, x[j["tag_a"]], x[j["tag_b"]])
    stored = np.column_stack([j["nx"], j["ny"]])
    # the engine only flips the sign (to point from the first particle's side to the second's)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", normals, stored)), 1.0, atol=1e-12)
    crossing = 0
    for k in range(len(ga)):
        segs = spec.grains.edges.get((min(ga[k], gb[k]), max(ga[k], gb[k])), [])
        for s in segs:
            t = (s[1] - s[0]) / np.linalg.norm(s[1] - s[0])
            if abs(np.dot(t, stored[k])) < 1e-9:  # perpendicular to one of the shared edges
                crossing += 1
                break
    # all but the fallbacks (grains meeting at a point, discs near a triple junction) sit on a
    # shared edge of their two grains
    assert crossing >= 0.85 * len(ga)  # measured 0.90
    u = x[j["tag_b"]] - x[j["tag_a"]]
    assert np.all(np.einsum("ij,ij->i", stored, u) > 0)


def test_heterogeneity_and_fractions_are_reported(spec, rock):
    design, real = spec.heterogeneity["design"], spec.heterogeneity["realised"]
    for h in (design, real):
        assert h["H"] > 0 and h["H_m"] >= 0 and h["H_R"] > 0 and h["mean_grain_size_m"] > 0
    assert spec.heterogeneity_index == real["H"]
    assert real["mean_grain_size_m"] == pytest.approx(design["mean_grain_size_m"], rel=0.25)
    fractions = spec.area_fractions()
    assert set(fractions) == {m.name for m in rock.minerals}
    for name, f in fractions.items():
        assert abs(f["realised"] - f["requested"]) < 0.02, name


def test_specimen_is_relaxed_and_finite(spec):
    assert np.all(np.isfinite(spec.sim.positions))
    assert spec.sim.force_ratio() < 1e-3
    assert len(spec.sim.cracks()["step"]) == 0  # relaxing the genesis stress breaks nothing


def test_picture(spec, tmp_path):
    path = plot_specimen(spec, tmp_path / "specimen.png", dpi=100)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_disc_specimen_and_determinism(rock):
    a = make_specimen(rock, shape="disc", diameter=0.03, seed=5)
    assert a.grain_seed == default_grain_seed(rock, 5, 0.03, 0.03)  # a disc: its bounding box
    x = np.array(a.sim.positions)
    assert np.all(np.hypot(x[:, 0] - 0.015, x[:, 1] - 0.015) <= 0.015)
    assert a.grains.coverage == pytest.approx(1.0, abs=0.005)
    b = make_specimen(rock, shape="disc", diameter=0.03, seed=5, threads=1)
    np.testing.assert_array_equal(np.array(b.sim.positions), x)
    np.testing.assert_array_equal(b.sim.bonds()["tag_a"], a.sim.bonds()["tag_a"])
    np.testing.assert_array_equal(b.sim.joints()["nx"], a.sim.joints()["nx"])


def test_grain_seed_holds_the_grains_when_the_discs_change(rock, spec):
    """A resolution study's confound, removed: by default the grain seed is drawn after the fine
    packing, so another radius_min gives other grains; the base specimen's grain seed, passed
    on, keeps them (grain polygons bit for bit) while the discs change."""
    held = default_grain_seed(rock, 3, 0.025, 0.05)
    assert held == spec.grain_seed  # the draw make_specimen made for `spec`
    finer = dataclasses.replace(rock, radius_min=rock.radius_min / 2**0.5)
    drawn = make_specimen(finer, width=0.025, height=0.05, seed=3)
    kept = make_specimen(finer, width=0.025, height=0.05, seed=3, grain_seed=held)
    assert drawn.grain_seed != held and kept.grain_seed == held
    assert not np.array_equal(drawn.grains.seeds, spec.grains.seeds)
    np.testing.assert_array_equal(kept.grains.seeds, spec.grains.seeds)
    np.testing.assert_array_equal(kept.grains.mineral, spec.grains.mineral)
    np.testing.assert_array_equal(kept.grains.area, spec.grains.area)
    assert kept.n_particles > 1.6 * spec.n_particles  # half the disc area: about twice the discs
    assert kept.summary()["grain_seed"] == held


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"shape": "cube"}, r"shape = 'cube' is not allowed"),
        ({"width": -0.05}, r"width = -0.05 is not allowed: it must be a finite length > 0"),
        ({"height": 0.005}, r"height = 0.005 m is not allowed: it must be at least 3"),
        ({"seed": -1}, r"seed = -1 is not allowed"),
        ({"grain_seed": -2}, r"grain_seed = -2 is not allowed: it must be None or an integer"),
        ({"grain_seed": 1.5}, r"grain_seed = 1.5 is not allowed"),
        ({"grain_method": "delaunay"}, r"grain method = 'delaunay' is not allowed"),
        ({"width": 5.0, "height": 10.0}, r"needs 4.63e\+07 discs: at most 5e\+06"),
    ],
)
def test_bad_specimen_input(rock, kw, match):
    with pytest.raises(ValueError, match=match):
        make_specimen(rock, **kw)


def test_microcracked_boundaries_are_whole_grain_pairs():
    rng = np.random.default_rng(0)
    ga, gb = rng.integers(0, 60, 4000), rng.integers(0, 60, 4000)
    keep = ga != gb
    ga, gb = ga[keep], gb[keep]
    cracked = microcracked(7, 0.3, ga, gb)
    assert not microcracked(7, 0.0, ga, gb).any()
    pairs = np.stack([np.minimum(ga, gb), np.maximum(ga, gb)], axis=1)
    unique, index = np.unique(pairs, axis=0, return_inverse=True)
    per_pair = np.zeros(len(unique))
    np.add.at(per_pair, index.ravel(), cracked)
    counts = np.bincount(index.ravel())
    # every joint of a grain pair shares its pair's state, also with the pair written (b, a)
    assert np.all((per_pair == 0) | (per_pair == counts))
    np.testing.assert_array_equal(microcracked(7, 0.3, gb, ga), cracked)
    # Bernoulli(0.3) per pair: the cracked share lies within 4 binomial standard deviations
    share, n = np.mean(per_pair > 0), len(unique)
    assert abs(share - 0.3) < 4 * np.sqrt(0.3 * 0.7 / n)


def test_microcracked_specimen_keeps_its_geometry(rock, spec):
    cracked = make_specimen(
        dataclasses.replace(rock, microcrack_fraction=0.4), width=0.025, height=0.05, seed=3
    )
    j0, j1 = spec.sim.joints(), cracked.sim.joints()
    # the same packing, grains and joint list: only the joints' starting states differ
    np.testing.assert_array_equal(cracked.packing.positions, spec.packing.positions)
    np.testing.assert_array_equal(j1["tag_a"], j0["tag_a"])
    np.testing.assert_array_equal(j1["nx"], j0["nx"])
    state = np.asarray(j1["state"])
    assert np.all(np.asarray(j0["state"]) == gbmpp.JointState.bonded)
    assert (
        cracked.n_microcracked_joints
        == np.sum(state == gbmpp.JointState.unbonded)
        == cracked.n_joints - np.sum(state == gbmpp.JointState.bonded)
    )
    # about 40 % of the ~hundreds of grain pairs: a loose bound, the pairs differ in length
    assert 0.2 < cracked.n_microcracked_joints / cracked.n_joints < 0.6
    assert cracked.summary()["n_microcracked_joints"] == cracked.n_microcracked_joints


def test_the_stage_timings_cover_the_genesis(rock):
    t0 = time.perf_counter()
    spec = make_specimen(rock, width=0.025, height=0.05, seed=3)
    wall = time.perf_counter() - t0
    assert tuple(spec.timings) == GENESIS_STAGES
    assert all(t >= 0 for t in spec.timings.values())
    # consecutive laps of one clock: their sum is the genesis less what follows the relaxation
    assert sum(spec.timings.values()) <= wall
    assert sum(spec.timings.values()) > 0.5 * wall
    assert "timings" not in spec.summary()  # the summary stays the same from run to run
