"""The fine packing with soft contacts (Rock.packing_stiffness < 1): the overlap map that carries
its forces over to the contacts' own stiffness, the packing's genesis targets, determinism, and
bad values refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial import cKDTree

from gbmpp import rocks
from gbmpp.genesis.overlaps import scale_overlaps
from gbmpp.genesis.packing import pack_box, uniform_radii
from gbmpp.genesis.specimen import make_specimen
from gbmpp.genesis.vessel import Vessel

W, H = 0.015, 0.03  # m: ~700 discs of 0.3–0.5 mm, as test_packing.py
R_MIN, R_MAX = 0.3e-3, 0.5e-3
SIGMA0 = 0.1e6
EMOD = 62e9
SOFT = 0.004  # the fraction measured in docs/theory.md


def pack(stiffness=SOFT, threads=None, seed=1, **kw):
    """The ~700-disc box at `stiffness`; keyword arguments go to pack_box."""
    radii = uniform_radii(W * H, 0.16, R_MIN, R_MAX, np.random.default_rng(seed))
    return pack_box(
        W,
        H,
        radii,
        seed=seed,
        emod=EMOD,
        kratio=2.5,
        density=2650.0,
        isotropic_stress=SIGMA0,
        packing_stiffness=stiffness,
        threads=threads,
        **kw,
    )


@pytest.fixture(scope="module")
def soft():
    return pack()


def overlaps(pos, r, pairs):
    i, j = pairs[:, 0], pairs[:, 1]
    return r[i] + r[j] - np.linalg.norm(pos[j] - pos[i], axis=1)


def test_the_map_scales_every_overlap_and_keeps_every_near_gap():
    # a jittered square lattice in a box (4 neighbours a disc, like a frictionless packing's, so
    # the map has fewer equations than unknowns), spacing 2R less 4e-4 R, jitter up to 4e-4 R:
    # overlaps of the size a soft packing holds, gaps beside them, the bottom row on its wall
    rng = np.random.default_rng(4)
    radius, nx, ny = 1e-3, 12, 12
    x, y = np.meshgrid(np.arange(nx), np.arange(ny))
    pos = np.column_stack([x.ravel(), y.ravel()]) * 2 * radius * (1 - 2e-4) + radius
    pos += rng.uniform(-4e-4, 4e-4, pos.shape) * radius
    r = radius * (1 + rng.uniform(-2e-4, 2e-4, len(pos)))
    width, height = pos[:, 0].max() + 2 * radius, pos[:, 1].max() + 2 * radius
    pairs = cKDTree(pos).query_pairs(2.1 * radius, output_type="ndarray")
    before = overlaps(pos, r, pairs)
    assert np.count_nonzero(before > 0) > 200 and np.count_nonzero(before < 0) > 20
    margin = 1e-2 * radius
    mapped = scale_overlaps(pos, r, Vessel.box(width, height), 0.01, margin)
    after = overlaps(mapped.positions, mapped.radii, pairs)
    contact, near = before > 0, (before <= 0) & (before > -margin)
    # each contact's overlap is 1 % of before and each near gap is kept, to 1e-12 of a radius
    # (round-off on coordinates of ~1e-2 m is ~1e-18 m)
    np.testing.assert_allclose(after[contact], 0.01 * before[contact], rtol=0, atol=1e-12 * radius)
    np.testing.assert_allclose(after[near], before[near], rtol=0, atol=1e-12 * radius)
    assert mapped.residual < 1e-12 * radius
    bottom = pos[:, 1] - r < 0  # discs overlapping the bottom wall
    assert np.any(bottom)
    np.testing.assert_allclose(
        mapped.radii[bottom] - mapped.positions[bottom, 1],
        0.01 * (r[bottom] - pos[bottom, 1]),
        rtol=0,
        atol=1e-12 * radius,
    )
    # the smallest change that does it: no coordinate moves by more than the overlaps it scales
    assert mapped.largest_change < 2 * np.max(before)


def assert_genesis_targets(packing):
    """The fine packing's genesis targets: porosity, mean wall stress, floaters, contacts."""
    assert abs(packing.porosity - 0.16) < 0.01
    sx, sy = packing.stress
    assert 0.5 * (sx + sy) == pytest.approx(SIGMA0, rel=0.05)
    assert packing.n_floaters <= 0.01 * len(packing.radii)
    assert 3.5 <= packing.mean_contacts <= 4.5


def test_a_soft_packing_meets_the_genesis_targets_at_the_contacts_stiffness(soft):
    # the stress is measured on the engine after the contacts got their own stiffness back
    assert_genesis_targets(soft)
    # the overlaps are the stiff contacts' again: ~σ0·r/E* (1.6e-6 r), none near the soft
    # packing's σ0·r/(q·E*) = 4e-4 r
    x, r = soft.positions, soft.radii
    pairs = cKDTree(x).query_pairs(2 * R_MAX, output_type="ndarray")
    assert np.max(overlaps(x, r, pairs)) < 1e-4 * R_MIN


def test_a_soft_packing_is_deterministic_for_any_thread_count(soft):
    again = pack(threads=1)
    np.testing.assert_array_equal(again.positions, soft.positions)
    np.testing.assert_array_equal(again.radii, soft.radii)


def test_the_grains_do_not_depend_on_the_packing_stiffness():
    # the grain packing keeps the contacts' stiffness: a seed's grains are the same polygons
    rock = dataclasses.replace(rocks.get("ldb-granite-2026-12-17"), radius_min=0.3e-3)  # ~1,000
    kw = dict(width=0.012, height=0.012, seed=2, threads=1)
    stiff = make_specimen(rock, **kw)
    soft = make_specimen(dataclasses.replace(rock, packing_stiffness=SOFT), **kw)
    assert len(soft.grains.polygons) == len(stiff.grains.polygons)
    for a, b in zip(soft.grains.polygons, stiff.grains.polygons, strict=True):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(soft.packing.positions, stiff.packing.positions)


@pytest.mark.parametrize("value", [0, -0.1, 1.5, 1e-6, True, "0.1", float("nan")])
def test_bad_packing_stiffness_is_refused_naming_the_field(value):
    with pytest.raises(ValueError, match=r"packing_stiffness = .* is not allowed"):
        dataclasses.replace(rocks.ldb_granite(), packing_stiffness=value)
    with pytest.raises(ValueError, match=r"packing_stiffness = .* is not allowed"):
        pack(stiffness=value)


def test_the_rock_file_writes_the_packing_stiffness_only_where_it_is_not_one():
    rock = rocks.get("ldb-granite-2026-12-17")  # packing_stiffness 1
    assert rock.packing_stiffness == 1 and "packing_stiffness" not in rock.to_dict()
    soft = dataclasses.replace(rock, packing_stiffness=SOFT)
    assert soft.to_dict()["packing_stiffness"] == SOFT
    assert type(rock).from_dict(soft.to_dict()) == soft


@pytest.mark.parametrize("field", ["emod", "isotropic_stress"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("inf")])
def test_pack_box_refuses_a_bad_stiffness_or_stress_before_dividing_by_it(field, value):
    radii = uniform_radii(W * H, 0.16, R_MIN, R_MAX, np.random.default_rng(1))
    kw = dict(seed=1, emod=EMOD, kratio=2.5, density=2650.0, isotropic_stress=SIGMA0)
    with pytest.raises(ValueError, match=rf"{field} = .* is not allowed"):
        pack_box(W, H, radii, **(kw | {field: value}), packing_stiffness=SOFT)
