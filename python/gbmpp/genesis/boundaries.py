"""Grain-boundary geometry of a specimen: the joint normal of each contact across two grains (the
normal of the grain edge it crosses), and which grain boundaries start microcracked."""

from __future__ import annotations

import numpy as np

from gbmpp.genesis.grains import GrainStructure

PARALLEL_TOLERANCE = 1e-3  # |n̂_j·û| below this: the edge is along the centre line, use û


def _segments_cross(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    def orient(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])

    return (orient(p, q, a) * orient(p, q, b) <= 0) and (orient(a, b, p) * orient(a, b, q) <= 0)


def _point_segment_distance(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = np.clip(np.dot(x - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
    return float(np.linalg.norm(a + t * ab - x))


def joint_normals(
    grains: GrainStructure, ga: np.ndarray, gb: np.ndarray, xa: np.ndarray, xb: np.ndarray
) -> tuple[np.ndarray, int]:
    """(J, 2) unit joint normals for contacts between discs at xa, xb (J, 2) in grains ga ≠ gb:
    the normal of the shared grain edge that the centre line crosses, else of the shared edge
    nearest the contact point, else (near triple junctions, grains meeting at a point) of the
    nearest edge of either grain; the centre line where that edge runs along it. Returns the
    normals and how many fell back to the centre line."""
    per_grain: dict[int, list[np.ndarray]] = {}
    for (g, h), segs in grains.edges.items():
        per_grain.setdefault(g, []).extend(segs)
        per_grain.setdefault(h, []).extend(segs)
    normals = np.zeros((len(ga), 2))
    fallback = 0
    for k in range(len(ga)):
        a, b = xa[k], xb[k]
        mid = 0.5 * (a + b)
        segs = grains.edges.get((min(ga[k], gb[k]), max(ga[k], gb[k])), [])
        chosen = next((s for s in segs if _segments_cross(a, b, s[0], s[1])), None)
        if chosen is None:
            pool = segs or per_grain.get(int(ga[k]), []) + per_grain.get(int(gb[k]), [])
            if pool:
                chosen = min(pool, key=lambda s: _point_segment_distance(mid, s[0], s[1]))
        u = (b - a) / np.linalg.norm(b - a)
        if chosen is None:
            normals[k] = u
            fallback += 1
            continue
        t = chosen[1] - chosen[0]
        n = np.array([-t[1], t[0]]) / np.linalg.norm(t)
        if abs(np.dot(n, u)) < PARALLEL_TOLERANCE:
            n = u
            fallback += 1
        normals[k] = n
    return normals, fallback


def microcracked(seed: int, fraction: float, ga: np.ndarray, gb: np.ndarray) -> np.ndarray:
    """(J,) bools: which joints between grains ga and gb (J,) lie on a pre-cracked grain
    boundary. Each distinct grain pair is cracked with probability `fraction`, drawn from its own
    stream of `seed` so that the rest of the specimen does not depend on the fraction."""
    pairs = np.stack([np.minimum(ga, gb), np.maximum(ga, gb)], axis=1)
    unique, index = np.unique(pairs, axis=0, return_inverse=True)
    draw = np.random.default_rng([seed, 0x6D63]).random(len(unique))  # 0x6D63: "mc"
    return (draw < fraction)[index.ravel()]
