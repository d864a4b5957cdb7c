"""Golden files: the state of small fixed-seed scenes, stored once and compared on every run.

A scene's record is a dict of numpy arrays, every per-particle array ordered by tag and every
per-link array by its tag pair, so a record does not depend on the row order of the engine. A
record is compared with its file under tests/data/golden/ to RTOL; the files are written only
when pytest is run with ``--update-golden`` (then the test fails, to say so).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

GOLDEN_DIR = Path(__file__).resolve().parents[1] / "data" / "golden"

# The engine is deterministic on one build: a refactoring that keeps the arithmetic gives the
# same bits. 1e-12 leaves room only for a last-digit change of a few operations (such as a
# compiler contracting a multiply-add), not for a change of any physics (1e-6 and up).
RTOL = 1e-12

PARTICLE_FIELDS = ("positions", "velocities", "spins", "rotations", "forces", "moments")


def _by_pair(
    table: dict[str, np.ndarray], a: np.ndarray, b: np.ndarray, prefix: str
) -> dict[str, np.ndarray]:
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    order = np.lexsort((hi, lo))
    out = {f"{prefix}/tag_lo": lo[order], f"{prefix}/tag_hi": hi[order]}
    for k, v in table.items():
        if k in ("tag_a", "tag_b", "i", "j"):
            continue
        out[f"{prefix}/{k}"] = np.asarray(v)[order]
    return out


def record(sim, prefix: str = "") -> dict[str, np.ndarray]:
    """Particles by tag, contacts, bonds and joints by tag pair, walls, energies, cracks."""
    # first: a writeable view (below) marks the forces stale, and the next query of the
    # timestep would refresh them (with a zero increment: the same forces, but the joints' slip
    # flags of the last step are cleared)
    clock = np.array([sim.step, sim.time, sim.timestep])
    tags = np.array(sim.tags)
    order = np.argsort(tags)
    out: dict[str, np.ndarray] = {f"{prefix}tags": tags[order], f"{prefix}clock": clock}
    for name in PARTICLE_FIELDS:
        out[f"{prefix}{name}"] = np.array(getattr(sim, name))[order]
    contacts = sim.contacts()
    live = np.asarray(contacts["fn"]) != 0.0  # candidates out of range carry nothing
    out |= _by_pair(
        {k: np.asarray(v)[live] for k, v in contacts.items()},
        tags[np.asarray(contacts["i"])[live]],
        tags[np.asarray(contacts["j"])[live]],
        f"{prefix}contacts",
    )
    bonds = sim.bonds()
    out |= _by_pair(bonds, bonds["tag_a"], bonds["tag_b"], f"{prefix}bonds")
    joints = sim.joints()
    out |= _by_pair(joints, joints["tag_a"], joints["tag_b"], f"{prefix}joints")
    out[f"{prefix}wall_forces"] = np.array(sim.wall_forces()).reshape(-1, 2)
    out[f"{prefix}wall_points"] = np.array(
        [sim.wall(w)["point"] for w in range(len(out[f"{prefix}wall_forces"]))]
    ).reshape(-1, 2)
    energy = sim.energy()
    out[f"{prefix}energy"] = np.array([energy[k] for k in sorted(energy)])
    cracks = sim.cracks()  # in the order they happened (deterministic), keyed by tags
    for k, v in cracks.items():
        out[f"{prefix}cracks/{k}"] = np.asarray(v)
    return out


def compare(name: str, actual: dict[str, np.ndarray], update: bool) -> None:
    """Compare with tests/data/golden/<name>.npz, or write it when `update`."""
    path = GOLDEN_DIR / f"{name}.npz"
    if update:
        GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, **actual)
        pytest.fail(f"golden file {path.name} rewritten (--update-golden): review and commit it")
    if not path.exists():
        pytest.fail(f"golden file {path} is missing: run pytest --update-golden once")
    with np.load(path) as stored:
        expected = {k: stored[k] for k in stored.files}
    assert sorted(actual) == sorted(expected), f"{name}: the recorded quantities changed"
    for key, want in expected.items():
        got = actual[key]
        assert got.shape == want.shape, f"{name}: {key} has shape {got.shape}, not {want.shape}"
        if want.dtype.kind in "iub":
            np.testing.assert_array_equal(got, want, err_msg=f"{name}: {key}")
        else:
            # relative to each value, with a floor relative to the array's scale (a value that
            # crosses zero, e.g. a shear force, has no relative error of its own)
            scale = float(np.max(np.abs(want))) if want.size else 0.0
            np.testing.assert_allclose(
                got, want, rtol=RTOL, atol=RTOL * scale, err_msg=f"{name}: {key}"
            )
