"""The fragments a test leaves: the connected pieces of the specimen, discs joined by the links
that still hold (a parallel bond or smooth joint still bonded, a flat joint with a bonded
element). Contacts in compression or friction join nothing: a fragment is what would come away
in one piece if the platens were lifted."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def fragment_areas(
    radii: np.ndarray, link_a: np.ndarray, link_b: np.ndarray, link_intact: np.ndarray
) -> np.ndarray:
    """(F,) the in-plane area of each fragment, m² (the sum of its discs' πR²), largest first.

    radii: (N,) m; link_a, link_b: (L,) the disc rows each link joins; link_intact: (L,) the
    link's intact share in [0, 1] (a bond 1 or 0, a flat joint its bonded elements' share).
    A disc with no holding link is a fragment of its own."""
    radii = np.asarray(radii, dtype=float)
    n = len(radii)
    if n == 0:
        return np.zeros(0)
    hold = np.asarray(link_intact) > 0
    a, b = np.asarray(link_a)[hold], np.asarray(link_b)[hold]
    if np.any((a < 0) | (a >= n) | (b < 0) | (b >= n)):
        raise ValueError(f"link rows must lie in [0, {n}): a link names a disc that is not there")
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    area = np.bincount(label, weights=np.pi * radii**2, minlength=count)
    return np.sort(area)[::-1]


def snapshot_fragments(snap: dict[str, np.ndarray]) -> np.ndarray:
    """fragment_areas of a VTK snapshot (gbmpp.io.vtk.snapshot's columns)."""
    return fragment_areas(snap["radii"], snap["link_a"], snap["link_b"], snap["link_intact"])
