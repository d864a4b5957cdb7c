"""Where a whole UCS test's time goes, chunk by chunk: the Lac du Bonnet preset's test at its
defaults (the specimen built first, from --cache when given, and not timed), with the engine's
wall time per step through the test beside what could make a step dearer as the specimen
cracks: neighbour-list rebuilds, the linear contacts' rows (the Verlet candidate pairs that
no bond or joint links) and those touching, the intact bonds, the crack count, and the
subnormal doubles among the engine's state that the bindings show (velocities and every float
column of the contact, bond and joint tables: a subnormal operand makes x86 arithmetic take a
slow path). One row per --bin chunks of the loading loop (200 steps each); --max-strain stops
the test early.

The time of a chunk is the wall time from the end of one history sample to the start of the
next: the engine's steps and the loop's own Python, not this script's counting (which runs
inside the sample and is left out). Measures, never asserts.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from gbmpp import BondState
from gbmpp.protocols import platens
from gbmpp.protocols.ucs import ucs

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import header  # noqa: E402  (a sibling script, not a package)
from ldb_specimen import add_specimen_args, ldb_specimen  # noqa: E402


def subnormals(*tables: dict[str, np.ndarray] | np.ndarray) -> int:
    """Nonzero doubles below the smallest normal one, over the float arrays given."""
    tiny = np.finfo(np.float64).tiny
    arrays = [a for t in tables for a in (t.values() if isinstance(t, dict) else [t])]
    return sum(
        int(np.count_nonzero((a != 0) & (np.abs(a) < tiny)))
        for a in map(np.asarray, arrays)
        if a.dtype == np.float64
    )


class Trace:
    """Wraps platens.Loading.sample: per chunk, the engine's wall time and the link counts."""

    def __init__(self) -> None:
        self.rows: list[dict[str, float]] = []
        self.last_end: float | None = None
        self.original = platens.Loading.sample

    def sample(self, load: platens.Loading, lateral_stress: float = 0.0) -> dict[str, float]:
        start = time.perf_counter()
        row = self.original(load, lateral_stress)
        sim = load.sim
        contacts, bonds = sim.contacts(), sim.bonds()
        self.rows.append(
            {
                "step": sim.step,
                "wall_s": start - self.last_end if self.last_end is not None else 0.0,
                "strain": row["axial_strain"],
                "stress_mpa": row["axial_stress"] / 1e6,
                "rebuilds": sim.n_rebuilds,
                "pairs": len(contacts["fn"]),
                "touching": int(np.count_nonzero(contacts["fn"])),
                "bonds": int(np.count_nonzero(bonds["state"] == BondState.bonded)),
                "cracks": len(sim.cracks()["step"]),
                "subnormal": subnormals(np.asarray(sim.velocities), contacts, bonds, sim.joints()),
            }
        )
        self.last_end = time.perf_counter()
        return row


def binned(rows: list[dict[str, float]], size: int) -> list[dict[str, float]]:
    """One row per `size` chunks: ms per step over them, the counts at their end."""
    out = []
    for k in range(1, len(rows), size):
        part = rows[k : k + size]
        first, last = rows[k - 1], part[-1]  # the bin runs from first's sample to last's
        steps = last["step"] - first["step"]
        out.append(
            {
                "steps_to": last["step"],
                "strain": round(last["strain"], 6),
                "stress_mpa": round(last["stress_mpa"], 2),
                "ms_per_step": round(1e3 * sum(r["wall_s"] for r in part) / steps, 3),
                "rebuilds": last["rebuilds"] - first["rebuilds"],
                "pairs": last["pairs"],
                "touching": last["touching"],
                "bonds": last["bonds"],
                "cracks": last["cracks"],
                "subnormal": last["subnormal"],
            }
        )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    add_specimen_args(ap)
    ap.add_argument("--bin", type=int, default=25, help="chunks per printed row")
    ap.add_argument("--max-strain", type=float, default=0.02, help="the test's own default")
    args = ap.parse_args()
    print(header())
    spec = ldb_specimen(args)
    trace = Trace()
    # a function, not the bound method, so that each Loading passes itself
    platens.Loading.sample = lambda load, lateral=0.0: trace.sample(load, lateral)
    t0 = time.perf_counter()
    try:
        res = ucs(spec, max_strain=args.max_strain)
    finally:
        platens.Loading.sample = trace.original
    wall = time.perf_counter() - t0
    for row in binned(trace.rows, args.bin):
        print(json.dumps(row))
    engine = sum(r["wall_s"] for r in trace.rows)
    print(
        json.dumps(
            {
                "discs": spec.n_particles,
                "steps": trace.rows[-1]["step"] - trace.rows[0]["step"],
                "wall_s": round(wall, 2),
                "chunks_s": round(engine, 2),
                "peak_mpa": round(float(np.max(res.history["axial_stress"])) / 1e6, 3),
                "stop": res.summary["stop"],
            }
        )
    )


if __name__ == "__main__":
    main()
