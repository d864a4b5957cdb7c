"""Specimen files and test files, one HDF5 file each, written atomically by the engine
(temporary file, then rename: an interrupted write leaves the previous file intact).

A file holds the whole engine state (group ``engine/``: particles, contact history, bonds,
joints, walls with their servo state, crack events, energies, step and time) and the specimen
(``specimen/``: grains, packing, mineral labels; the rock and the scalars as JSON in the
``specimen`` attribute). A test file adds what its protocol keeps (``protocol/`` datasets and a
JSON record in the ``protocol`` attribute; gbmpp.protocols.checkpoint fills them). Restoring
continues bit for bit. A run after genesis draws no random numbers, so the generator state
needs no saving: the seed is kept with the specimen.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.engine import Simulation
from gbmpp.genesis.geometry import Outline
from gbmpp.genesis.grains import GrainStructure
from gbmpp.genesis.packing import Packing
from gbmpp.genesis.specimen import Specimen
from gbmpp.rocks import Rock

SPECIMEN_FORMAT = "gbmpp specimen 1"
CHECKPOINT_FORMAT = "gbmpp checkpoint 1"

Datasets = dict[str, np.ndarray]


def _json(value: Any) -> str:
    """JSON that keeps NaN and infinities (Python reads them back), numpy scalars as numbers."""

    def default(v: Any) -> Any:
        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, np.ndarray):
            return v.tolist()
        raise TypeError(f"cannot store {type(v).__name__} in a checkpoint")

    return json.dumps(value, default=default)


def _specimen_data(spec: Specimen) -> tuple[Datasets, dict[str, Any]]:
    g = spec.grains
    polys = [np.asarray(p, dtype=float).reshape(-1, 2) for p in g.polygons]
    pairs = sorted(g.edges)
    owner = [k for k, e in enumerate(pairs) for _ in g.edges[e]]
    segs = [np.asarray(s, dtype=float).reshape(4) for e in pairs for s in g.edges[e]]
    data = {
        "specimen/grains/vertices": np.vstack(polys) if polys else np.zeros((0, 2)),
        "specimen/grains/offsets": np.cumsum([0] + [len(p) for p in polys]),
        "specimen/grains/mineral": np.asarray(g.mineral, dtype=np.int64),
        "specimen/grains/area": np.asarray(g.area, dtype=float),
        "specimen/grains/clipped": np.asarray(g.clipped, dtype=np.int64),
        "specimen/grains/seeds": np.asarray(g.seeds, dtype=float).reshape(-1, 2),
        "specimen/grains/seed_radii": np.asarray(g.seed_radii, dtype=float),
        "specimen/grains/edge_pairs": np.asarray(pairs, dtype=np.int64).reshape(-1, 2),
        "specimen/grains/edge_owner": np.asarray(owner, dtype=np.int64),
        "specimen/grains/edge_segments": np.vstack(segs) if segs else np.zeros((0, 4)),
        "specimen/grains/outline_vertices": np.asarray(g.outline.vertices, dtype=float),
        "specimen/outline_vertices": np.asarray(spec.outline.vertices, dtype=float),
        "specimen/packing/positions": np.asarray(spec.packing.positions, dtype=float),
        "specimen/packing/radii": np.asarray(spec.packing.radii, dtype=float),
        "specimen/particle_grain": np.asarray(spec.particle_grain, dtype=np.int64),
        "specimen/particle_mineral": np.asarray(spec.particle_mineral, dtype=np.int64),
    }
    p = spec.packing
    meta = {
        "rock": spec.rock.to_dict(),
        "seed": spec.seed,
        "grain_seed": spec.grain_seed,
        "outline": {
            "kind": spec.outline.kind,
            "width": spec.outline.width,
            "height": spec.outline.height,
        },
        "grains": {
            "outline": {
                "kind": g.outline.kind,
                "width": g.outline.width,
                "height": g.outline.height,
            },
            "method": g.method,
            "stats": g.stats,
        },
        "packing": p.meta(),
        "n_bonds": spec.n_bonds,
        "n_joints": spec.n_joints,
        "n_centre_line_normals": spec.n_centre_line_normals,
        "n_microcracked_joints": spec.n_microcracked_joints,
        "heterogeneity": spec.heterogeneity,
    }
    return data, meta


def _outline(meta: dict[str, Any], vertices: np.ndarray) -> Outline:
    return Outline(meta["kind"], vertices, float(meta["width"]), float(meta["height"]))


def _specimen_from(data: Datasets, meta: dict[str, Any], sim: Simulation) -> Specimen:
    def d(name: str) -> np.ndarray:
        try:
            return data[f"specimen/{name}"]
        except KeyError:
            raise ValueError(
                f"specimen dataset specimen/{name} is missing: the file is damaged"
            ) from None

    verts, offsets = d("grains/vertices"), d("grains/offsets")
    polys = [verts[offsets[k] : offsets[k + 1]] for k in range(len(offsets) - 1)]
    pairs, owner, segs = d("grains/edge_pairs"), d("grains/edge_owner"), d("grains/edge_segments")
    edges: dict[tuple[int, int], list[np.ndarray]] = {
        (int(a), int(b)): [] for a, b in pairs.reshape(-1, 2)
    }
    keys = list(edges)
    for k, s in zip(owner, segs, strict=True):
        edges[keys[int(k)]].append(s.reshape(2, 2))
    gm = meta["grains"]
    grains = GrainStructure(
        polys,
        d("grains/mineral"),
        d("grains/area"),
        d("grains/clipped").astype(bool),
        edges,
        d("grains/seeds"),
        d("grains/seed_radii"),
        _outline(gm["outline"], d("grains/outline_vertices")),
        gm["method"],
        dict(gm["stats"]),
    )
    packing = Packing.from_meta(d("packing/positions"), d("packing/radii"), meta["packing"])
    return Specimen(
        Rock.from_dict(meta["rock"], "checkpoint"),
        _outline(meta["outline"], d("outline_vertices")),
        int(meta["seed"]),
        sim,
        grains,
        packing,
        d("particle_grain"),
        d("particle_mineral"),
        int(meta["n_bonds"]),
        int(meta["n_joints"]),
        int(meta["n_centre_line_normals"]),
        # files written before microcracks existed have none
        n_microcracked_joints=int(meta.get("n_microcracked_joints", 0)),
        heterogeneity=meta["heterogeneity"],
        grain_seed=_grain_seed(meta),
    )


def _grain_seed(meta: dict[str, Any]) -> int | None:
    """The stored grain seed; None in files from before it was stored (2026-12-17)."""
    value = meta.get("grain_seed")
    return None if value is None else int(value)


def _read(
    path: str | Path, fmt: str, threads: int | None
) -> tuple[Simulation, Datasets, dict[str, str]]:
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    sim = Simulation(num_threads=threads, share_cores=threads is None)
    data, attrs = sim.load_checkpoint(path)
    if attrs.get("format") != fmt:
        raise ValueError(
            f"{path} is a gbmpp file of format {attrs.get('format')!r}, expected {fmt!r}"
        )
    return sim, data, attrs


def _meta(attrs: dict[str, str], key: str, path: str | Path) -> dict[str, Any]:
    try:
        return json.loads(attrs[key])
    except (KeyError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: the {key} record is missing or damaged ({err})") from None


def save_specimen(spec: Specimen, path: str | Path) -> Path:
    """Write a specimen (engine state and grain structure) to reuse it without a new genesis."""
    data, meta = _specimen_data(spec)
    return spec.sim.save_checkpoint(
        path, data, {"format": SPECIMEN_FORMAT, "specimen": _json(meta)}
    )


def _rebuild_specimen(
    path: str | Path, data: Datasets, attrs: dict[str, str], sim: Simulation
) -> Specimen:
    try:
        spec = _specimen_from(data, _meta(attrs, "specimen", path), sim)
    except (KeyError, IndexError, TypeError, AttributeError, ValueError) as err:
        raise ValueError(f"{path}: the specimen record is damaged ({err!r})") from None
    if len(spec.particle_grain) != sim.n_particles:
        raise ValueError(
            f"{path}: the specimen has {len(spec.particle_grain)} grain labels for "
            f"{sim.n_particles} discs: the file is damaged"
        )
    return spec


def load_specimen(path: str | Path, threads: int | None = None) -> Specimen:
    """Read a file written by save_specimen (a damaged file gives a ValueError naming it).
    threads: OpenMP threads (default: the cores other gbmpp runs leave free,
    gbmpp.engine.sharing)."""
    sim, data, attrs = _read(path, SPECIMEN_FORMAT, threads)
    return _rebuild_specimen(path, data, attrs, sim)


def write_test_file(
    path: str | Path, spec: Specimen, datasets: Datasets, record: dict[str, Any]
) -> Path:
    """A running test's file: the specimen as save_specimen writes it, the caller's
    ``protocol/...`` datasets and its JSON record (the ``protocol`` attribute), atomically."""
    data, meta = _specimen_data(spec)
    for name in datasets:
        if not name.startswith("protocol/"):
            raise ValueError(f"dataset {name}: a test file's own datasets live in protocol/")
    data.update(datasets)
    return spec.sim.save_checkpoint(
        path,
        data,
        {"format": CHECKPOINT_FORMAT, "specimen": _json(meta), "protocol": _json(record)},
    )


def read_test_file(
    path: str | Path, threads: int | None = None
) -> tuple[Specimen, Datasets, dict[str, Any]]:
    """What write_test_file wrote: the specimen (engine state restored), the ``protocol/...``
    datasets and the record (a damaged file gives a ValueError naming it)."""
    sim, data, attrs = _read(path, CHECKPOINT_FORMAT, threads)
    spec = _rebuild_specimen(path, data, attrs, sim)
    protocol = {k: v for k, v in data.items() if k.startswith("protocol/")}
    return spec, protocol, _meta(attrs, "protocol", path)
