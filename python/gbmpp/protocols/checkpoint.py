"""A running test in a file and back: its TestState as the ``protocol/`` datasets and record of
a gbmpp.io test file (history so far, gauges, VTK snapshots; test name, arguments, stage and
counters), so that a resumed test continues to the result an uninterrupted one gives."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from gbmpp.engine import CrackFamily, Simulation
from gbmpp.genesis import Specimen
from gbmpp.io.legacy import CRACK_COUNTS_0_1, HISTORY_0_1, SNAPSHOT_0_1, renamed
from gbmpp.io.specimen_file import read_test_file, write_test_file
from gbmpp.io.vtk import upgrade_snapshot
from gbmpp.protocols.history import Column
from gbmpp.protocols.platens import HISTORY_KEYS, Loading
from gbmpp.protocols.state import TestState

FLAT_COUNTS = f"cracks_{CrackFamily.flat_joint.name}"  # the counts added with flat joints


def write_checkpoint(path: str | Path, state: TestState) -> Path:
    """Write a running test atomically."""
    load = state.load
    data: dict[str, np.ndarray] = {
        f"protocol/history/{k}": np.asarray(load.history[k], dtype=float) for k in HISTORY_KEYS
    }
    data["protocol/gauge_left"] = np.asarray(load.gauge_left, dtype=np.int64)
    data["protocol/gauge_right"] = np.asarray(load.gauge_right, dtype=np.int64)
    for k, (_, snap) in enumerate(load.snapshots):
        data.update(
            {f"protocol/snapshots/{k:04d}/{name}": np.asarray(v) for name, v in snap.items()}
        )
    record = {
        "test": state.test,
        "params": state.params,
        "stage": state.stage,
        "stage_data": state.stage_data,
        "elapsed_s": state.wall_time(),
        "loading": {
            "width0": load.width0,
            "height0": load.height0,
            "bottom": load.bottom,
            "top": load.top,
            "gauge0": load.gauge0,
            "start_step": load.start_step,
            "side_walls": load.side_walls,
            "crack_base": load.crack_base,
            "snapshot_strains": [s for s, _ in load.snapshots],
            "initial_snapshot": load.initial_snapshot,
        },
    }
    return write_test_file(path, state.spec, data, record)


def read_checkpoint(path: str | Path, threads: int | None = None) -> TestState:
    """Read a test checkpoint back into a TestState (a damaged file gives a ValueError)."""
    spec, data, proto = read_test_file(path, threads)
    sim = spec.sim
    try:
        return _state(spec, sim, data, proto)
    except (KeyError, IndexError, TypeError, AttributeError, ValueError) as err:
        raise ValueError(f"{path}: the protocol record is damaged ({err!r})") from None


def _state(
    spec: Specimen, sim: Simulation, data: dict[str, np.ndarray], proto: dict[str, Any]
) -> TestState:
    lm = proto["loading"]
    side = tuple(lm["side_walls"]) if lm["side_walls"] is not None else None
    load = Loading(
        sim,
        float(lm["width0"]),
        float(lm["height0"]),
        int(lm["bottom"]),
        int(lm["top"]),
        data["protocol/gauge_left"],
        data["protocol/gauge_right"],
        float(lm["gauge0"]),
        int(lm["start_step"]),
        side,
    )
    # a 0.1.0 file names the crack counts and history columns as 0.1.0 did (gbmpp.io.legacy)
    load.crack_base = renamed({k: int(v) for k, v in lm["crack_base"].items()}, CRACK_COUNTS_0_1)
    stored = renamed(
        {
            k[len("protocol/history/") :]: v
            for k, v in data.items()
            if k.startswith("protocol/history/")
        },
        HISTORY_0_1,
    )
    # a file written before flat joints existed has no flat-joint crack columns: it had none
    n_rows = len(stored["axial_strain"])
    load.history = {
        k: Column(stored[k] if k in stored or not k.startswith(FLAT_COUNTS) else np.zeros(n_rows))
        for k in HISTORY_KEYS
    }
    for k, strain in enumerate(lm["snapshot_strains"]):
        prefix = f"protocol/snapshots/{k:04d}/"
        snap = {name[len(prefix) :]: v for name, v in data.items() if name.startswith(prefix)}
        load.snapshots.append((float(strain), upgrade_snapshot(renamed(snap, SNAPSHOT_0_1))))
    load.initial_snapshot = bool(lm.get("initial_snapshot", False))  # False: an older file
    n, n_walls = sim.n_particles, len(sim.wall_forces())
    rows = np.concatenate([load.gauge_left, load.gauge_right])
    walls = [load.bottom, load.top, *(side or ())]
    if np.any((rows < 0) | (rows >= n)) or any(not 0 <= w < n_walls for w in walls):
        raise ValueError("a gauge row or wall index is out of range")
    return TestState(
        proto["test"],
        proto["params"],
        spec,
        load,
        proto["stage"],
        proto["stage_data"],
        float(proto["elapsed_s"]),
    )
