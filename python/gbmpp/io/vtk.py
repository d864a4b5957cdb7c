"""VTK XML files for ParaView (written by meshio, which also reads them back): per snapshot
particles_NNN.vtu (vertices with radius, grain, mineral, velocity, force, displacement since the
first snapshot, damage) and links_NNN.vtu (every bond and joint as a line between disc centres,
the broken ones included, with family, state and forces); cracks.vtu (each crack a segment
along its crack line, with family, mode and strain); and
snapshots.pvd, the collection ParaView opens as one time series, its time the axial strain.

The first snapshot is the state when loading began (strain 0), so displacements count from it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import meshio
import numpy as np

from gbmpp.engine import (
    BondState,
    CrackFamily,
    CrackMode,
    FlatElementState,
    JointState,
    Simulation,
)

# the links file's family codes (CrackFamily's: a link is what a crack breaks)
LINK_FAMILIES = {f.name: int(f) for f in CrackFamily}


def _xyz(xy: np.ndarray) -> np.ndarray:
    """(n, 2) → (n, 3) with z = 0 (VTK points and vectors are 3D)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return np.column_stack([xy, np.zeros(len(xy))])


def _rows(tags: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """Current rows of the particle tags `wanted` (tags (N,) in row order)."""
    row = np.full(int(tags.max()) + 1 if len(tags) else 0, -1, dtype=np.int64)
    row[tags] = np.arange(len(tags))
    return row[np.asarray(wanted, dtype=np.int64)]


def snapshot(sim: Simulation) -> dict[str, np.ndarray]:
    """Copies of what the VTK files show, taken now: the discs, and every link as (row a, row b,
    family, state, intact fraction): the tables' bonds and joints, and the parallel bonds the
    crack log holds that the bond table no longer does (failed bonds leave it at the next list
    rebuild). A flat joint's state is its number of bonded elements, its intact fraction that
    over its element count."""
    tags = np.array(sim.tags)
    b, j, fj = sim.bonds(), sim.joints(), sim.flat_joints()
    cracks = sim.cracks()
    pb = cracks["family"] == CrackFamily.parallel_bond
    in_table = set(zip(b["tag_a"].tolist(), b["tag_b"].tolist(), strict=True))
    gone = np.array(
        [
            (a, c) not in in_table and (c, a) not in in_table
            for a, c in zip(cracks["tag_a"][pb].tolist(), cracks["tag_b"][pb].tolist(), strict=True)
        ],
        dtype=bool,
    )
    broke_a, broke_b = cracks["tag_a"][pb][gone], cracks["tag_b"][pb][gone]
    broke_state = np.where(
        cracks["mode"][pb][gone] == CrackMode.tension,
        int(BondState.broke_tension),
        int(BondState.broke_shear),
    )
    n_el = np.asarray(fj["n_elements"], dtype=np.int64)
    fj_bonded = np.sum(np.asarray(fj["element_state"]) == FlatElementState.bonded, axis=1)
    return {
        "step": np.array([sim.step], dtype=np.int64),
        "tags": tags,
        "positions": np.array(sim.positions),
        "radii": np.array(sim.radii),
        "velocities": np.array(sim.velocities),
        "forces": np.array(sim.forces),
        "grains": np.array(sim.grains),
        "minerals": np.array(sim.minerals),
        "link_a": _rows(tags, np.concatenate([b["tag_a"], broke_a, j["tag_a"], fj["tag_a"]])),
        "link_b": _rows(tags, np.concatenate([b["tag_b"], broke_b, j["tag_b"], fj["tag_b"]])),
        "link_family": np.concatenate(
            [
                np.full(len(b["tag_a"]) + len(broke_a), LINK_FAMILIES["parallel_bond"]),
                np.full(len(j["tag_a"]), LINK_FAMILIES["smooth_joint"]),
                np.full(len(fj["tag_a"]), LINK_FAMILIES["flat_joint"]),
            ]
        ).astype(np.int64),
        "link_state": np.concatenate([b["state"], broke_state, j["state"], fj_bonded]).astype(
            np.int64
        ),
        "link_fn": np.concatenate([b["fn"], np.zeros(len(broke_a)), j["fn"], fj["fn"]]),
        "link_fs": np.concatenate([b["fs"], np.zeros(len(broke_a)), j["fs"], fj["fs"]]),
        "link_intact": np.concatenate(
            [
                (np.asarray(b["state"]) == BondState.bonded).astype(float),
                np.zeros(len(broke_a)),
                (np.asarray(j["state"]) == JointState.bonded).astype(float),
                fj_bonded / np.maximum(n_el, 1),
            ]
        ),
    }


def upgrade_snapshot(snap: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A snapshot of a checkpoint written before this layout (bond_*, joint_* columns; no tags,
    forces or step) in the current one: rows as tags, forces 0, the tables' links only."""
    if "link_a" in snap:
        return snap
    n = len(snap["radii"])
    bonds, joints = len(snap["bond_a"]), len(snap["joint_a"])
    return {
        "step": np.array([-1], dtype=np.int64),
        "tags": np.arange(n, dtype=np.int64),
        "positions": snap["positions"],
        "radii": snap["radii"],
        "velocities": snap["velocities"],
        "forces": np.zeros((n, 2)),
        "grains": snap["grains"],
        "minerals": snap["minerals"],
        "link_a": np.concatenate([snap["bond_a"], snap["joint_a"]]).astype(np.int64),
        "link_b": np.concatenate([snap["bond_b"], snap["joint_b"]]).astype(np.int64),
        "link_family": np.repeat(
            [LINK_FAMILIES["parallel_bond"], LINK_FAMILIES["smooth_joint"]], [bonds, joints]
        ).astype(np.int64),
        "link_state": np.concatenate([snap["bond_state"], snap["joint_state"]]).astype(np.int64),
        "link_fn": np.zeros(bonds + joints),
        "link_fs": np.zeros(bonds + joints),
        "link_intact": np.concatenate(
            [snap["bond_state"] == BondState.bonded, snap["joint_state"] == JointState.bonded]
        ).astype(float),
    }


def damage(snap: dict[str, np.ndarray]) -> np.ndarray:
    """(N,) the fraction of each disc's links that are broken (a flat joint by its elements;
    an unbonded smooth joint counts as broken); 0 for a disc without links."""
    n = len(snap["radii"])
    a, b, intact = snap["link_a"], snap["link_b"], snap["link_intact"]
    links = np.bincount(a, minlength=n) + np.bincount(b, minlength=n)
    broken = np.bincount(a, 1 - intact, minlength=n) + np.bincount(b, 1 - intact, minlength=n)
    return np.divide(broken, links, out=np.zeros(n), where=links > 0)


def write_particles(
    path: str | Path, snap: dict[str, np.ndarray], first: dict[str, np.ndarray]
) -> Path:
    """The discs of `snap`; displacement = position − its position in `first` (by tag)."""
    xy = snap["positions"]
    moved = xy - first["positions"][_rows(first["tags"], snap["tags"])]
    mesh = meshio.Mesh(
        _xyz(xy),
        [("vertex", np.arange(len(xy), dtype=np.int64)[:, None])],
        point_data={
            "radius": snap["radii"],
            "grain": snap["grains"].astype(np.int32),
            "mineral": snap["minerals"].astype(np.int32),
            "velocity": _xyz(snap["velocities"]),
            "force": _xyz(snap["forces"]),
            "displacement": _xyz(moved),
            "damage": damage(snap),
        },
    )
    mesh.write(path)
    return Path(path)


def write_links(path: str | Path, snap: dict[str, np.ndarray]) -> Path:
    """Every link as a line between its discs' centres, cell data family (CrackFamily codes),
    state (BondState, JointState; a flat joint: its bonded elements), intact (1 bonded, 0
    broken, a flat joint its bonded fraction), fn and fs (N, compression positive; 0 for a
    broken bond)."""
    lines = np.column_stack([snap["link_a"], snap["link_b"]]).astype(np.int64)
    mesh = meshio.Mesh(
        _xyz(snap["positions"]),
        [("line", lines.reshape(-1, 2))],
        cell_data={
            "family": [snap["link_family"].astype(np.int32)],
            "state": [snap["link_state"].astype(np.int32)],
            "intact": [snap["link_intact"]],
            "fn": [snap["link_fn"]],
            "fs": [snap["link_fs"]],
        },
    )
    mesh.write(path)
    return Path(path)


def write_cracks(
    path: str | Path,
    cracks: dict[str, np.ndarray],
    snap: dict[str, np.ndarray],
    history: dict[str, np.ndarray],
) -> Path:
    """Each crack as a line segment along its crack line through its contact point, 2·min(R_a,
    R_b) long (a parallel bond's diameter at pb_rmul 1; radii from `snap`), with cell data
    family, mode (CrackFamily, CrackMode), energy (J), step and strain (the axial strain at its
    step, interpolated in the test's `history`)."""
    n = len(cracks["x"])
    radius = np.zeros(int(snap["tags"].max()) + 1 if len(snap["tags"]) else 0)
    radius[snap["tags"]] = snap["radii"]
    tag_a, tag_b = (np.asarray(cracks[k], dtype=np.int64) for k in ("tag_a", "tag_b"))
    known = (tag_a < len(radius)) & (tag_b < len(radius))
    half = np.where(
        known,
        np.minimum(radius[np.where(known, tag_a, 0)], radius[np.where(known, tag_b, 0)]),
        0.0,
    )
    angle = np.asarray(cracks["angle"], dtype=float)
    along = half[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
    centre = np.column_stack([cracks["x"], cracks["y"]]) if n else np.zeros((0, 2))
    points = np.vstack([centre - along, centre + along])
    segments = np.column_stack([np.arange(n), n + np.arange(n)]).astype(np.int64)
    step = np.asarray(cracks["step"], dtype=np.int64)
    strain = (
        np.interp(step, history["step"], history["axial_strain"])
        if len(history["step"])
        else np.zeros(n)
    )
    mesh = meshio.Mesh(
        _xyz(points),
        [("line", segments.reshape(-1, 2))],
        cell_data={
            "family": [np.asarray(cracks["family"], dtype=np.int32)],
            "mode": [np.asarray(cracks["mode"], dtype=np.int32)],
            "energy": [np.asarray(cracks["energy"], dtype=float)],
            "step": [step],
            "strain": [strain],
        },
    )
    mesh.write(path)
    return Path(path)


def write_collection(path: str | Path, entries: Sequence[tuple[float, str, str]]) -> Path:
    """A ParaView collection (.pvd): each (axial strain, particles file, links file), names
    relative to it, one timestep of two parts (0 the particles, 1 the links)."""
    root = ET.Element("VTKFile", type="Collection", version="0.1")
    coll = ET.SubElement(root, "Collection")
    for strain, *names in entries:
        for part, name in enumerate(names):
            ET.SubElement(coll, "DataSet", timestep=repr(float(strain)), part=str(part), file=name)
    ET.ElementTree(root).write(path, xml_declaration=True, encoding="utf-8")
    return Path(path)
