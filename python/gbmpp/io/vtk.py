"""Legacy-VTK polydata files for ParaView: particles (radius, grain, mineral, velocity), links
(parallel bonds and smooth joints as lines, with family and state) and crack events (points with
family, mode, energy). ASCII, so any VTK reader takes them; one file per snapshot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gbmpp.engine import Simulation


def _header(title: str) -> list[str]:
    return ["# vtk DataFile Version 3.0", title[:255], "ASCII", "DATASET POLYDATA"]


def _points(xy: np.ndarray) -> list[str]:
    out = [f"POINTS {len(xy)} double"]
    out += [f"{x:.10g} {y:.10g} 0" for x, y in xy]
    return out


def _scalars(name: str, values: np.ndarray, kind: str = "double") -> list[str]:
    fmt = "{:.10g}" if kind == "double" else "{:d}"
    return [
        f"SCALARS {name} {kind} 1",
        "LOOKUP_TABLE default",
        *(fmt.format(v) for v in (values if kind == "double" else values.astype(int))),
    ]


def write_particles(path: str | Path, snap: dict[str, np.ndarray]) -> Path:
    """snap: positions (N, 2), radii, velocities (N, 2), grain, mineral."""
    xy = snap["positions"]
    n = len(xy)
    lines = _header("gbmpp particles") + _points(xy)
    lines += [f"VERTICES {n} {2 * n}", *(f"1 {k}" for k in range(n))]
    lines += [f"POINT_DATA {n}"]
    lines += _scalars("radius", snap["radii"])
    lines += _scalars("grains", snap["grains"], "int")
    lines += _scalars("minerals", snap["minerals"], "int")
    v = snap["velocities"]
    lines += ["VECTORS velocity double", *(f"{a:.10g} {b:.10g} 0" for a, b in v)]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def write_links(path: str | Path, snap: dict[str, np.ndarray]) -> Path:
    """Bonds and joints as lines between particle centres: cell data family (0 bond, 1 joint)
    and state (PFC pb_state / sj_state codes)."""
    xy = snap["positions"]
    a = np.concatenate([snap["bond_a"], snap["joint_a"]]).astype(int)
    b = np.concatenate([snap["bond_b"], snap["joint_b"]]).astype(int)
    family = np.concatenate([np.zeros(len(snap["bond_a"])), np.ones(len(snap["joint_a"]))])
    state = np.concatenate([snap["bond_state"], snap["joint_state"]])
    lines = _header("gbmpp bonds and joints") + _points(xy)
    lines += [f"LINES {len(a)} {3 * len(a)}", *(f"2 {i} {j}" for i, j in zip(a, b, strict=True))]
    lines += [f"CELL_DATA {len(a)}"]
    lines += _scalars("family", family, "int") + _scalars("state", state, "int")
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def write_cracks(path: str | Path, cracks: dict[str, np.ndarray]) -> Path:
    xy = np.column_stack([cracks["x"], cracks["y"]]) if len(cracks["x"]) else np.zeros((0, 2))
    n = len(xy)
    lines = _header("gbmpp cracks") + _points(xy)
    lines += [f"VERTICES {n} {2 * n}", *(f"1 {k}" for k in range(n))]
    lines += [f"POINT_DATA {n}"]
    for name in ("family", "mode"):
        lines += _scalars(name, np.asarray(cracks[name]), "int")
    lines += _scalars("energy", np.asarray(cracks["energy"], dtype=float))
    lines += _scalars("step", np.asarray(cracks["step"]), "int")
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def snapshot(sim: Simulation) -> dict[str, np.ndarray]:
    """Copies of what the VTK files show, taken now. Tags are mapped to current rows."""
    tags = np.array(sim.tags)
    row = np.full(int(tags.max()) + 1 if len(tags) else 0, -1, dtype=np.int64)
    row[tags] = np.arange(len(tags))
    b, j = sim.bonds(), sim.joints()
    return {
        "positions": np.array(sim.positions),
        "radii": np.array(sim.radii),
        "velocities": np.array(sim.velocities),
        "grains": np.array(sim.grains),
        "minerals": np.array(sim.minerals),
        "bond_a": row[b["tag_a"]],
        "bond_b": row[b["tag_b"]],
        "bond_state": np.array(b["state"]),
        "joint_a": row[j["tag_a"]],
        "joint_b": row[j["tag_b"]],
        "joint_state": np.array(j["state"]),
    }
