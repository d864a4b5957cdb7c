"""The specimen a result ran on, as its results.h5 keeps it (group ``specimen/``): the discs,
the grain polygons and the outline, enough to draw the crack map over the grains and to place
each disc in its grain and mineral, without the engine state (that is a specimen file's job,
gbmpp.io.specimen_file)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gbmpp.genesis import Outline, Specimen
from gbmpp.rocks import Rock

GROUP = "specimen/"


@dataclass
class GrainPolygons:
    """The grains as polygons: G counter-clockwise (k, 2) vertex arrays, m; mineral (G,)."""

    polygons: list[np.ndarray]
    mineral: np.ndarray

    @property
    def n_grains(self) -> int:
        return len(self.polygons)


@dataclass
class SpecimenRecord:
    """A result's specimen: the rock (its full parameters), the outline, the grains and the
    discs (positions at the end of the test)."""

    rock: Rock
    outline: Outline
    grains: GrainPolygons
    positions: np.ndarray  # (N, 2) m, at the end of the test
    radii: np.ndarray  # (N,) m
    tags: np.ndarray  # (N,) int64, the engine's particle tags
    particle_grain: np.ndarray  # (N,) int64, grain index per disc (−1: none)
    particle_mineral: np.ndarray  # (N,) int64, mineral index per disc (−1: none)

    @property
    def n_particles(self) -> int:
        return len(self.radii)


def specimen_datasets(spec: Specimen) -> dict[str, np.ndarray]:
    """results.h5's specimen/ datasets of `spec` (io.columns.SPECIMEN_UNITS names them)."""
    sim, polygons = spec.sim, spec.grains.polygons
    sizes = np.array([len(p) for p in polygons], dtype=np.int64)
    return {
        GROUP + "positions": np.array(sim.positions),
        GROUP + "radii": np.array(sim.radii),
        GROUP + "tags": np.array(sim.tags),
        GROUP + "grains": np.array(sim.grains),
        GROUP + "minerals": np.array(sim.minerals),
        GROUP + "grain_vertices": np.vstack(polygons) if polygons else np.zeros((0, 2)),
        GROUP + "grain_offsets": np.concatenate([[0], np.cumsum(sizes)]),
        GROUP + "grain_minerals": np.asarray(spec.grains.mineral, dtype=np.int64),
        GROUP + "outline": np.asarray(spec.outline.vertices, dtype=float),
    }


def outline_attributes(spec: Specimen) -> dict[str, str]:
    """The root attributes that name the outline: its kind, width and height (m)."""
    o = spec.outline
    return {
        "outline_kind": o.kind,
        "outline_width_m": repr(o.width),
        "outline_height_m": repr(o.height),
    }


def read_specimen_record(
    data: dict[str, np.ndarray], attrs: dict[str, str], summary: dict[str, Any]
) -> SpecimenRecord | None:
    """The record of results.h5's datasets and attributes; None for a file that holds no grains
    (written before they were stored) or whose summary has no full rock."""
    needed = ("positions", "radii", "tags", "grains", "minerals", "grain_vertices")
    if not all(GROUP + k in data for k in needed) or "outline_kind" not in attrs:
        return None
    if not isinstance(summary.get("rock_parameters"), dict):
        return None
    offsets = data[GROUP + "grain_offsets"]
    vertices = data[GROUP + "grain_vertices"]
    if offsets[0] != 0 or offsets[-1] != len(vertices) or np.any(np.diff(offsets) < 3):
        raise ValueError("results.h5: specimen/grain_offsets does not index its grain_vertices")
    width, height = float(attrs["outline_width_m"]), float(attrs["outline_height_m"])
    kind = attrs["outline_kind"]
    outline = Outline.disc(width) if kind == "disc" else Outline.rectangle(width, height)
    return SpecimenRecord(
        rock=Rock.from_dict(summary["rock_parameters"], "summary rock_parameters"),
        outline=outline,
        grains=GrainPolygons(
            [vertices[a:b] for a, b in zip(offsets[:-1], offsets[1:], strict=True)],
            data[GROUP + "grain_minerals"],
        ),
        positions=data[GROUP + "positions"],
        radii=data[GROUP + "radii"],
        tags=data[GROUP + "tags"],
        particle_grain=data[GROUP + "grains"],
        particle_mineral=data[GROUP + "minerals"],
    )
