"""The fast grain-polygon geometry against brute force: clipping only the outline edges a polygon
reaches, the vectorised segment clip and the bisected containment search give the plain
algorithms' results bit for bit, on random polygons in, across and outside a disc and a
rectangle, with vertices on and within round-off of the outline's edges."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.path import Path

from gbmpp.genesis.geometry import Outline, clip_convex, clip_edge, containing_polygon
from gbmpp.genesis.grains import _clip_segment

OUTLINES = [Outline.disc(0.05), Outline.rectangle(0.05, 0.10)]


def full_clip(poly: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Sutherland–Hodgman over every edge of `clip` (the algorithm before edges were skipped)."""
    out = poly
    for a, b in zip(clip, np.roll(clip, -1, axis=0), strict=True):
        if len(out) == 0:
            break
        out = clip_edge(out, a, b - a)
    return out


def loop_clip_segment(p: np.ndarray, q: np.ndarray, outline: Outline) -> np.ndarray | None:
    """Cyrus–Beck one edge at a time."""
    t0, t1 = 0.0, 1.0
    v = outline.vertices
    for a, b in zip(v, np.roll(v, -1, axis=0), strict=True):
        e = b - a
        fp = e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])
        fq = e[0] * (q[1] - a[1]) - e[1] * (q[0] - a[0])
        if fp < 0 and fq < 0:
            return None
        if fp < 0 or fq < 0:
            t = fp / (fp - fq)
            if fp < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
    if t1 - t0 <= 1e-12:
        return None
    return np.array([p + (q - p) * t0, p + (q - p) * t1])


def random_polygons(outline: Outline, rng: np.random.Generator, n: int) -> list[np.ndarray]:
    """Star-shaped polygons of 3–12 vertices and grain size 1–4 mm, centred anywhere in the
    outline's box and 5 mm beyond; a quarter have a vertex moved onto an outline vertex or edge
    (exactly, or 1e-13 m off), where the skipping test is closest to its margin."""
    polys = []
    lo, hi = np.array([-0.005, -0.005]), np.array([outline.width, outline.height]) + 0.005
    v = outline.vertices
    for _ in range(n):
        k = rng.integers(3, 13)
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        rad = rng.uniform(0.5e-3, 2e-3) * rng.uniform(0.5, 1.0, k)
        c = rng.uniform(lo, hi)
        poly = c + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
        if rng.random() < 0.25:
            i = rng.integers(len(v))
            on = v[i] + rng.random() * (np.roll(v, -1, axis=0)[i] - v[i])
            poly = poly - poly[0] + on + rng.choice([0.0, 1e-13, -1e-13], 2)
        polys.append(poly)
    return polys


@pytest.mark.parametrize("outline", OUTLINES, ids=lambda o: o.kind)
def test_clip_skips_only_edges_that_change_nothing(outline):
    rng = np.random.default_rng(5)
    polys = random_polygons(outline, rng, 120 if outline.kind == "disc" else 400)
    kinds = {"inside": 0, "crossing": 0, "outside": 0}
    for poly in polys:
        fast, full = clip_convex(poly, outline.vertices), full_clip(poly, outline.vertices)
        assert fast.shape == full.shape and fast.tobytes() == full.tobytes()
        if len(full) == 0:
            kinds["outside"] += 1
        elif full.shape == poly.shape and full.tobytes() == poly.tobytes():
            kinds["inside"] += 1
        else:
            kinds["crossing"] += 1
    assert min(kinds.values()) >= 10, kinds  # every case was exercised


@pytest.mark.parametrize("outline", OUTLINES, ids=lambda o: o.kind)
def test_segment_clip_equals_the_edge_loop(outline):
    rng = np.random.default_rng(6)
    box = np.array([outline.width, outline.height])
    pts = rng.uniform(-0.1 * box, 1.1 * box, (2000, 2))
    pts[::7] = outline.vertices[rng.integers(len(outline.vertices), size=len(pts[::7]))]
    found = 0
    for p, q in zip(pts[::2], pts[1::2], strict=True):
        fast, slow = _clip_segment(p, q, outline), loop_clip_segment(p, q, outline)
        assert (fast is None) == (slow is None)
        if slow is not None:
            assert fast.tobytes() == slow.tobytes()
            found += 1
    assert 100 < found < 1000  # kept, cut and dropped segments all occur


def test_containment_equals_the_scan_of_every_polygon():
    rng = np.random.default_rng(7)
    outline = Outline.rectangle(0.05, 0.10)
    polys = random_polygons(outline, rng, 300)
    pts = rng.uniform([-0.01, -0.01], [0.06, 0.11], (20_000, 2))
    pts[:300] = np.array([p[0] for p in polys])  # on a vertex: the boundary rule decides
    expect = np.full(len(pts), -1)
    for g, poly in enumerate(polys):
        free = expect < 0
        hit = np.zeros(len(pts), dtype=bool)
        hit[free] = Path(poly).contains_points(pts[free])
        expect[hit] = g
    got = containing_polygon(pts, polys)
    assert np.array_equal(got, expect)
    assert np.count_nonzero(got >= 0) > 1000


def test_containment_edge_cases_of_the_grid():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    far = square + 10.0
    # every point at one place (a grid of one cell), inside the second polygon only
    same = np.full((5, 2), 0.5)
    assert np.array_equal(containing_polygon(same, [far, square]), np.ones(5, dtype=int))
    # boxes beyond the points on either side: nothing found, nothing out of range
    pts = np.array([[2.0, 2.0], [3.0, 5.0], [4.0, 3.0]])
    assert np.array_equal(containing_polygon(pts, [square, far]), -np.ones(3, dtype=int))
    assert len(containing_polygon(np.zeros((0, 2)), [square])) == 0
    assert np.array_equal(containing_polygon(pts, []), -np.ones(3, dtype=int))
