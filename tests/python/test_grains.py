"""Grain structure on a 50 × 100 mm LdB specimen: the polygons tile the outline, the mineral
area fractions meet their targets, and grain sizes follow the mineral table."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.path import Path

from gbmpp import rocks
from gbmpp.genesis.geometry import Outline, clip_convex, containing_polygon, polygon_area
from gbmpp.genesis.grains import build_grains

OUTLINE = Outline.rectangle(0.05, 0.10)


@pytest.fixture(scope="module", params=["voids", "laguerre"])
def grains(request):
    return build_grains(rocks.ldb_granite(), OUTLINE, seed=7, method=request.param)


def test_polygons_tile_the_outline(grains):
    assert grains.coverage == pytest.approx(1.0, abs=0.005)
    # no gaps and no overlaps: every sample point lies in exactly one polygon
    pts = np.random.default_rng(0).uniform([0, 0], [0.05, 0.10], (50_000, 2))
    count = np.zeros(len(pts), dtype=int)
    for poly in grains.polygons:
        count += Path(poly).contains_points(pts)
    assert np.mean(count == 1) > 0.9995  # points on shared edges may count twice or none
    assert all(polygon_area(p) > 0 for p in grains.polygons)  # counter-clockwise, non-degenerate


def test_area_fractions_meet_the_targets(grains):
    rock = rocks.ldb_granite()
    real = grains.area_fractions(len(rock.minerals))
    target = np.array([m.fraction for m in rock.minerals])
    assert np.max(np.abs(real - target)) < 0.02  # the bound (relabelling aims at 0.5 %)
    assert grains.stats["relabelled_grains"] < 0.05 * grains.n_grains


def test_grain_sizes_follow_the_mineral_table(grains):
    rock = rocks.ldb_granite()
    d = grains.equivalent_diameter[~grains.clipped]
    m = grains.mineral[~grains.clipped]
    for k, mineral in enumerate(rock.minerals):
        # the polygons share out the voids unevenly (small grains gain), so 20 %, not exact
        assert d[m == k].mean() == pytest.approx(mineral.grain_size.mean, rel=0.2), mineral.name


def test_shared_edges_belong_to_both_polygons(grains):
    for (g, h), segs in list(grains.edges.items())[:200]:
        for seg in segs:
            mid = seg.mean(axis=0)
            for poly in (grains.polygons[g], grains.polygons[h]):
                # the midpoint lies on the polygon's boundary: distance to it ~ 0
                edges = np.stack([poly, np.roll(poly, -1, axis=0)], axis=1)
                a, b = edges[:, 0], edges[:, 1]
                t = np.clip(
                    np.einsum("ij,ij->i", mid - a, b - a) / np.einsum("ij,ij->i", b - a, b - a),
                    0,
                    1,
                )
                dist = np.linalg.norm(a + t[:, None] * (b - a) - mid, axis=1).min()
                assert dist < 1e-12


def test_geometry_helpers():
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    assert polygon_area(square) == 4.0
    tri = np.array([[1.0, 1.0], [3.0, 1.0], [1.0, 3.0]])
    assert polygon_area(clip_convex(tri, square)) == pytest.approx(1.0, rel=1e-12)  # [1, 2]²
    disc = Outline.disc(2.0)
    assert disc.area == pytest.approx(np.pi, rel=2e-5)  # 720-gon
    owner = containing_polygon(np.array([[0.5, 0.5], [5.0, 5.0]]), [square])
    assert owner.tolist() == [0, -1]
