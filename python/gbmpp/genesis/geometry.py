"""Plane geometry for grain polygons: specimen outlines, areas, convex clipping, containment."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.path import Path

DISC_SIDES = 720  # a disc outline as a regular 720-gon: area short by 1.3e-5 relative
# a vertex this far inside a clip edge (relative to the outline's size) needs no clipping there
CLEAR_INSIDE = 1e-9
# containing_polygon's grid: cells the size of a typical polygon, at most this many a side
MAX_CELLS_PER_SIDE = 4096


def polygon_area(poly: np.ndarray) -> float:
    """Signed area (counter-clockwise positive) of a (k, 2) polygon, m²."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def clip_edge(poly: np.ndarray, a: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """One Sutherland–Hodgman step: the part of `poly` (k, 2) left of the line through `a` along
    `edge` (the inside of a counter-clockwise outline's edge)."""
    side = edge[0] * (poly[:, 1] - a[1]) - edge[1] * (poly[:, 0] - a[0])  # > 0: inside
    nxt = np.roll(poly, -1, axis=0)
    side_n = np.roll(side, -1)
    kept = []
    for p, q, sp, sq in zip(poly, nxt, side, side_n, strict=True):
        if sp >= 0:
            kept.append(p)
        if (sp >= 0) != (sq >= 0):
            kept.append(p + (q - p) * (sp / (sp - sq)))
    return np.array(kept) if kept else np.zeros((0, 2))


def clip_convex(poly: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Sutherland–Hodgman: the part of `poly` inside the convex counter-clockwise `clip`.

    Only the clip edges that some vertex of `poly` is not clearly inside of are applied (for a
    grain inside a 720-gon, none or a few): an edge every vertex is inside of by more than
    CLEAR_INSIDE of the clip's size leaves every later polygon unchanged, since the later
    vertices lie on segments between earlier ones, and round-off moves them by ~1e-16 of the size.
    So the result is that of clip_edge over every edge, bit for bit."""
    edges = np.roll(clip, -1, axis=0) - clip  # (m, 2)
    size = float(np.max(np.ptp(clip, axis=0)))
    # (m, k) the side test of every vertex against every edge, > 0: inside
    side = edges[:, None, 0] * (poly[None, :, 1] - clip[:, None, 1]) - edges[:, None, 1] * (
        poly[None, :, 0] - clip[:, None, 0]
    )
    reach = np.any(side <= CLEAR_INSIDE * size * np.hypot(*edges.T)[:, None], axis=1)
    out = poly
    for e in np.flatnonzero(reach):
        if len(out) == 0:
            break
        out = clip_edge(out, clip[e], edges[e])
    return out


@dataclass(frozen=True)
class Outline:
    """A convex specimen outline, counter-clockwise vertices (k, 2) in m."""

    kind: str  # "rectangle" or "disc"
    vertices: np.ndarray
    width: float
    height: float

    @classmethod
    def rectangle(cls, width: float, height: float) -> Outline:
        v = np.array([[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]])
        return cls("rectangle", v, width, height)

    @classmethod
    def disc(cls, diameter: float) -> Outline:
        t = np.linspace(0.0, 2 * np.pi, DISC_SIDES, endpoint=False)
        c = 0.5 * diameter
        v = np.column_stack([c + c * np.cos(t), c + c * np.sin(t)])
        return cls("disc", v, diameter, diameter)

    @property
    def area(self) -> float:
        return polygon_area(self.vertices)

    def contains(self, points: np.ndarray) -> np.ndarray:
        """(n,) bool: points (n, 2) inside the outline (a disc: the exact circle)."""
        if self.kind == "disc":
            c = 0.5 * self.width
            return np.hypot(points[:, 0] - c, points[:, 1] - c) <= c
        return Path(self.vertices).contains_points(points)


def containing_polygon(points: np.ndarray, polygons: list[np.ndarray]) -> np.ndarray:
    """(n,) index of the polygon containing each point, −1 for none, the first one for points on
    a shared edge (checked in polygon order). The points are binned on a grid of cells the size of
    a typical polygon's box; each polygon tests the points of the cells its bounding box covers:
    O(n log n + polygons × (log n + box)), whatever the specimen's aspect (a band of x alone
    holds a whole column of points: O(polygons × n / columns))."""
    points = np.asarray(points, dtype=float)
    owner = np.full(len(points), -1, dtype=np.int64)
    if len(points) == 0 or not polygons:
        return owner
    lo_all = np.array([poly.min(axis=0) for poly in polygons])  # (g, 2) m
    hi_all = np.array([poly.max(axis=0) for poly in polygons])  # (g, 2) m
    origin = points.min(axis=0)
    span = float(np.max(np.ptp(points, axis=0)))
    # at most MAX_CELLS_PER_SIDE cells a side, however small the polygons
    cell = max(float(np.median(np.max(hi_all - lo_all, axis=1))), span / MAX_CELLS_PER_SIDE)
    if not cell > 0:
        cell = 1.0  # every point at one place
    ij = np.floor((points - origin) / cell).astype(np.int64)  # (n, 2) cell of each point
    shape = ij.max(axis=0) + 1
    key = ij[:, 0] * shape[1] + ij[:, 1]  # cells column by column
    by_cell = np.argsort(key, kind="stable")
    keys = key[by_cell]
    # the cells each box covers (floor is monotone: a point inside the box is inside its cells)
    first = np.clip(np.floor((lo_all - origin) / cell).astype(np.int64), 0, shape - 1)
    last = np.clip(np.floor((hi_all - origin) / cell).astype(np.int64), 0, shape - 1)
    # one (polygon, column) pair per row: the sorted points of its cells are one slice
    n_cols = last[:, 0] - first[:, 0] + 1
    ptr = np.concatenate([[0], np.cumsum(n_cols)])
    of = np.repeat(np.arange(len(polygons)), n_cols)
    column = (first[of, 0] + np.arange(ptr[-1]) - ptr[of]) * shape[1]
    starts = np.searchsorted(keys, column + first[of, 1], "left")
    ends = np.searchsorted(keys, column + last[of, 1], "right")
    for g, poly in enumerate(polygons):
        lo, hi = lo_all[g], hi_all[g]
        # any order: a point's test and its owner do not depend on the others
        rows = range(ptr[g], ptr[g + 1])
        band = np.concatenate([by_cell[starts[k] : ends[k]] for k in rows])
        x, y = points[band, 0], points[band, 1]
        box = (x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1])
        cand = band[(owner[band] < 0) & box]
        if len(cand):
            inside = Path(poly).contains_points(points[cand])
            owner[cand[inside]] = g
    return owner
