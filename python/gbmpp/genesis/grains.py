"""Grain structure (Potyondy 2010): a coarse packing with one disc per grain, polygons from the
voids of its contact network, mineral labels carried over. A Laguerre (power) tessellation of the
same grain discs is the option beside it.

Construction (DESIGN.md). The contact network of the grain packing is a subgraph of its power
(regular) triangulation, computed with scipy.spatial as the lower convex hull of the centres
lifted to z = x² + y² − r². Triangles joined across non-contact edges form the voids. A grain's
polygon links, in angular order around its disc, the area centroids of the voids around it (its
Laguerre cell links the power centres of its triangles instead). Edges of a polygon are shared
with the neighbour across the contact edge, so the polygons tile the hull; they are clipped to
the specimen outline. Grain discs are sized so the polygons' equivalent diameters follow the
mineral's distribution: a disc gets diameter d·√(1 − n) for a drawn grain size d, since the
polygons also share out the voids (porosity n) of the grain packing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull

from gbmpp.genesis.cache import cached_pack_box, rock_packing_inputs
from gbmpp.genesis.geometry import Outline, clip_convex, polygon_area
from gbmpp.rocks import Rock

METHODS = ("voids", "laguerre")
GRAIN_POROSITY = 0.16  # porosity of the grain packing
CONTACT_GAP = 1e-3  # a grain pair with gap below this × mean radius is in contact


@dataclass
class GrainStructure:
    """Polygonal grains clipped to a specimen outline.

    polygons: G counter-clockwise (k, 2) vertex arrays [m]; mineral: (G,) mineral index;
    area: (G,) m² after clipping; clipped: (G,) the polygon was cut by the outline;
    edges: {(g, h), g < h: (2, 2) segment} the boundary shared by grains g and h, in grain
    indices of this structure; seeds: (G, 2) grain disc centres; seed_radii: (G,).
    """

    polygons: list[np.ndarray]
    mineral: np.ndarray
    area: np.ndarray
    clipped: np.ndarray
    edges: dict[tuple[int, int], list[np.ndarray]]
    seeds: np.ndarray
    seed_radii: np.ndarray
    outline: Outline
    method: str
    stats: dict[str, float] = field(default_factory=dict)

    @property
    def n_grains(self) -> int:
        return len(self.polygons)

    @property
    def equivalent_diameter(self) -> np.ndarray:
        """(G,) m, 2√(A/π)."""
        return 2.0 * np.sqrt(self.area / np.pi)

    def area_fractions(self, n_minerals: int) -> np.ndarray:
        """(M,) realised area fraction of each mineral."""
        return np.bincount(self.mineral, weights=self.area, minlength=n_minerals) / self.area.sum()

    @property
    def coverage(self) -> float:
        """Σ polygon area / outline area."""
        return float(self.area.sum() / self.outline.area)


def grain_disc_radii(
    rock: Rock, area: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Radii (G,) and mineral ids (G,) of grain discs filling `area` at GRAIN_POROSITY: for each
    mineral, sizes are drawn until its share φ·A·(1 − n) of disc area is reached (the last draw
    kept if it brings the total closer). Shuffled."""
    radii, minerals = [], []
    shrink = np.sqrt(1.0 - GRAIN_POROSITY)
    for k, m in enumerate(rock.minerals):
        target = m.fraction * area * (1.0 - GRAIN_POROSITY)
        filled = 0.0
        while True:
            d = rng.uniform(m.grain_size.d_min, m.grain_size.d_max) * shrink
            a = np.pi * d * d / 4
            if filled + a > target and (filled + a - target) > (target - filled):
                break
            radii.append(0.5 * d)
            minerals.append(k)
            filled += a
            if filled >= target:
                break
    order = rng.permutation(len(radii))
    return np.array(radii)[order], np.array(minerals, dtype=np.int64)[order]


def _power_triangulation(x: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Triangles (T, 3), counter-clockwise, and power centres (T, 2) of the regular triangulation
    of discs (x, r): the lower convex hull of (x, y, x² + y² − r²)."""
    lifted = np.column_stack([x, np.einsum("ij,ij->i", x, x) - r * r])
    hull = ConvexHull(lifted)
    lower = hull.equations[:, 2] < 0
    tri = hull.simplices[lower]
    eq = hull.equations[lower]  # a·x + b·y + c·z + e = 0 → z = −(a x + b y + e)/c
    centres = np.column_stack([-eq[:, 0] / eq[:, 2], -eq[:, 1] / eq[:, 2]]) * 0.5
    p0, p1, p2 = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    cross = (p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1]) - (p1[:, 1] - p0[:, 1]) * (
        p2[:, 0] - p0[:, 0]
    )
    flip = cross < 0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    keep = np.abs(cross) > 1e-12 * np.max(np.abs(cross))  # drop degenerate slivers
    return tri[keep], centres[keep]


class _UnionFind:
    def __init__(self, n: int) -> None:
        self.parent = np.arange(n)

    def find(self, a: int) -> int:
        root = a
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[a] != root:
            self.parent[a], a = root, self.parent[a]
        return root

    def union(self, a: int, b: int) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)


def _faces(
    x: np.ndarray, r: np.ndarray, tri: np.ndarray, method: str, centres: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face id per triangle (T,), face points (F, 2), open flag per face (F,): a face touching
    the hull is open (unbounded)."""
    nt = len(tri)
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    owner = np.tile(np.arange(nt), 3)
    key = np.minimum(edges[:, 0], edges[:, 1]) * len(x) + np.maximum(edges[:, 0], edges[:, 1])
    order = np.argsort(key, kind="stable")
    key, owner, edges = key[order], owner[order], edges[order]
    shared = np.flatnonzero(key[1:] == key[:-1])  # interior edges: two triangles
    on_hull = np.ones(len(key), dtype=bool)
    on_hull[shared] = on_hull[shared + 1] = False
    uf = _UnionFind(nt)
    if method == "voids":
        a, b = edges[shared, 0], edges[shared, 1]
        gap = np.linalg.norm(x[a] - x[b], axis=1) - r[a] - r[b]
        for s in shared[gap > CONTACT_GAP * r.mean()]:  # no contact: the void continues
            uf.union(owner[s], owner[s + 1])
    root = np.array([uf.find(t) for t in range(nt)])
    _, face = np.unique(root, return_inverse=True)
    nf = face.max() + 1
    is_open = np.zeros(nf, dtype=bool)
    is_open[face[owner[on_hull]]] = True
    if method == "laguerre":
        return face, centres, is_open
    p0, p1, p2 = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    t_area = 0.5 * (
        (p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1])
        - (p1[:, 1] - p0[:, 1]) * (p2[:, 0] - p0[:, 0])
    )
    t_cent = (p0 + p1 + p2) / 3.0
    f_area = np.bincount(face, weights=t_area, minlength=nf)
    first_moments = np.column_stack(
        [
            np.bincount(face, weights=t_area * t_cent[:, 0], minlength=nf),
            np.bincount(face, weights=t_area * t_cent[:, 1], minlength=nf),
        ]
    )
    points = first_moments / f_area[:, None]  # (F, 2) m, area centroid of each face
    # a non-convex void's centroid can fall outside it: use its largest triangle's centroid
    inside = np.zeros(nf, dtype=bool)
    np.logical_or.at(inside, face, _in_triangles(points[face], p0, p1, p2))
    by_area = np.lexsort((-t_area, face))  # per face, the largest triangle first
    first = by_area[np.searchsorted(face[by_area], np.arange(nf))]
    points[~inside] = t_cent[first[~inside]]
    return face, points, is_open


def _in_triangles(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(T,) whether each point p[t] lies in the counter-clockwise triangle (a, b, c)[t]."""

    def side(u, v):
        return (v[:, 0] - u[:, 0]) * (p[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (p[:, 0] - u[:, 0])

    return (side(a, b) >= 0) & (side(b, c) >= 0) & (side(c, a) >= 0)


def grain_inputs(rock: Rock) -> tuple[Any, ...]:
    """What build_grains' structure depends on besides its seed: the minerals' fractions and
    grain sizes, and the contact law and stress of its grain-disc packing (keep in step with
    build_grains)."""
    minerals = tuple((m.fraction, m.grain_size) for m in rock.minerals)
    return minerals, rock.contact, rock.isotropic_stress, rock.grain_structure


def build_grains(
    rock: Rock,
    outline: Outline,
    *,
    seed: int,
    method: str = "voids",
    progress: bool = False,
    threads: int | None = None,
    packing_cache: str | Path | None = None,
) -> GrainStructure:
    """Grain polygons over `outline` for `rock`; deterministic for a seed. threads: for the
    grain-disc packing (default: the cores other gbmpp runs leave free, gbmpp.engine.sharing; a
    process-pool worker passes its share). packing_cache: a folder for the grain-disc packing
    (gbmpp.genesis.cache), the same structure with or without it."""
    if method not in METHODS:
        raise ValueError(f"grain method = {method!r} is not allowed: use one of {METHODS}")
    d_max = max(m.grain_size.d_max for m in rock.minerals)
    pad = 2.0 * d_max  # grains on the outline need closed polygons: pack beyond it
    width, height = outline.width + 2 * pad, outline.height + 2 * pad
    rng = np.random.default_rng(seed)
    radii, minerals = grain_disc_radii(rock, width * height, rng)
    # only the grain packing's geometry is used: a loose stress band is enough
    inputs: dict[str, Any] = rock_packing_inputs(rock, rng) | {"stress_tolerance": 0.3}
    packing = cached_pack_box(
        packing_cache,
        width,
        height,
        radii,
        **inputs,
        threads=threads,
        progress=progress,
        label="grain packing",
    )  # only its geometry
    x = packing.positions - pad  # outline coordinates
    r = packing.radii
    tri, centres = _power_triangulation(x, r)
    face, points, is_open = _faces(x, r, tri, method, centres)

    # triangles around each grain disc, in angular order of their centroids
    t_cent = x[tri].mean(axis=1)
    corner = tri.ravel()
    t_of = np.repeat(np.arange(len(tri)), 3)
    ang = np.arctan2(t_cent[t_of, 1] - x[corner, 1], t_cent[t_of, 0] - x[corner, 0])
    order = np.lexsort((ang, corner))
    corner, t_of = corner[order], t_of[order]
    starts = np.searchsorted(corner, np.arange(len(x) + 1))

    polygons: list[np.ndarray] = []  # (k, 2) m each
    mineral: list[int] = []
    seeds: list[np.ndarray] = []
    seed_r: list[float] = []
    raw_edges: list[tuple[int, int, np.ndarray, np.ndarray]] = []
    full_area: list[float] = []
    index_of: dict[int, int] = {}
    for v in range(len(x)):
        ring = t_of[starts[v] : starts[v + 1]]
        if len(ring) < 3 or np.any(is_open[face[ring]]):
            continue  # on the hull of the grain packing: outside the specimen
        faces_ring = face[ring]
        keep = faces_ring != np.roll(faces_ring, 1)
        if not np.any(keep):
            continue
        full = points[faces_ring[keep]]
        poly = clip_convex(full, outline.vertices)
        if len(poly) < 3 or polygon_area(poly) <= 0:
            continue
        full_area.append(polygon_area(full))
        g = len(polygons)
        index_of[v] = g
        polygons.append(poly)
        mineral.append(minerals[v])
        seeds.append(x[v])
        seed_r.append(r[v])
        # shared boundaries: consecutive triangles in different faces are separated by the
        # contact edge (v, w), w their common other corner
        nxt = np.roll(ring, -1)
        for t0, t1 in zip(ring, nxt, strict=True):
            if face[t0] == face[t1]:
                continue
            common = set(tri[t0]) & set(tri[t1])
            common.discard(v)
            if len(common) == 1:
                raw_edges.append((v, common.pop(), points[face[t0]], points[face[t1]]))
    area = np.array([polygon_area(p) for p in polygons])
    unclipped = np.array(full_area)
    clipped = np.abs(area - unclipped) > 1e-9 * unclipped
    edges: dict[tuple[int, int], list[np.ndarray]] = {}
    for v, w, p, q in raw_edges:
        if v < w and w in index_of:
            seg = _clip_segment(p, q, outline)
            if seg is not None:
                key = (index_of[v], index_of[w])
                edges.setdefault((min(key), max(key)), []).append(seg)
    mineral_ids = np.array(mineral, dtype=np.int64)
    before = np.bincount(mineral_ids, weights=area, minlength=len(rock.minerals)) / area.sum()
    moved = _match_fractions(rock, mineral_ids, area, 2.0 * np.sqrt(unclipped / np.pi))
    structure = GrainStructure(
        polygons,
        mineral_ids,
        area,
        clipped,
        edges,
        np.array(seeds),
        np.array(seed_r),
        outline,
        method,
    )
    structure.stats = {
        "fraction_error_before_relabel": float(
            np.max(np.abs(before - [m.fraction for m in rock.minerals]))
        ),
        "relabelled_grains": moved,
        "grain_packing_porosity": packing.porosity,
        "grain_packing_floaters": packing.n_floaters,
        "grain_packing_steps": packing.steps,
        "coverage": structure.coverage,
    }
    return structure


def _match_fractions(
    rock: Rock, mineral: np.ndarray, area: np.ndarray, size: np.ndarray, tol: float = 0.005
) -> int:
    """Relabel a few grains, in place, until every mineral's area fraction is within `tol` of
    its target. The dual gives small grains a larger share of the voids (docs/theory.md, "Figures
    behind the code"), and a finite specimen samples the grain
    packing: each move takes the grain of the most over-represented mineral whose size lies in
    the most under-represented mineral's range and whose area best matches the gap. Returns the
    number of grains moved."""
    target = np.array([m.fraction for m in rock.minerals])
    lo = np.array([m.grain_size.d_min for m in rock.minerals])
    hi = np.array([m.grain_size.d_max for m in rock.minerals])
    total = area.sum()
    moved = 0
    for _ in range(len(mineral)):
        err = np.bincount(mineral, weights=area, minlength=len(target)) / total - target
        if np.max(np.abs(err)) < tol:
            break
        done = False
        for src in np.argsort(-err):  # over-represented first
            if err[src] <= 0:
                break
            for dst in np.argsort(err):  # under-represented first
                if err[dst] >= 0:
                    break
                need = min(err[src], -err[dst]) * total
                cand = np.flatnonzero(
                    (mineral == src) & (size >= lo[dst]) & (size <= hi[dst]) & (area <= 2.0 * need)
                )
                if len(cand):
                    pick = cand[np.argmin(np.abs(area[cand] - need))]
                    mineral[pick] = dst
                    moved += 1
                    done = True
                    break
            if done:
                break
        if not done:
            break
    return moved


def _clip_segment(p: np.ndarray, q: np.ndarray, outline: Outline) -> np.ndarray | None:
    """The part of segment pq inside the convex outline, or None (Cyrus–Beck, every edge at
    once: max and min are exact, so the order of the edges does not matter)."""
    a = outline.vertices
    e = np.roll(a, -1, axis=0) - a  # (m, 2)
    fp = e[:, 0] * (p[1] - a[:, 1]) - e[:, 1] * (p[0] - a[:, 0])  # (m,) < 0: p outside
    fq = e[:, 0] * (q[1] - a[:, 1]) - e[:, 1] * (q[0] - a[:, 0])
    if np.any((fp < 0) & (fq < 0)):
        return None
    cut = (fp < 0) | (fq < 0)
    t = fp[cut] / (fp[cut] - fq[cut])
    enters = fp[cut] < 0
    t0 = float(np.max(t[enters], initial=0.0))
    t1 = float(np.min(t[~enters], initial=1.0))
    if t1 - t0 <= 1e-12:
        return None
    return np.array([p + (q - p) * t0, p + (q - p) * t1])
