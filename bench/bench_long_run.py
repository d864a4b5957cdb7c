"""Long runs (issue 23 step 3). `--part memory`: a cracking UCS test of ~10⁶ steps on a small
specimen (small_rock of the tests, 20 × 40 mm, 741 discs, ε̇ = 0.04/s; or --rate 0.3 --stop
0.01: loaded on to max_strain 0.02, cracking all the way) with a checkpoint every 500 chunks:
resident memory, crack count, checkpoint size and write time at each checkpoint.
`--part checkpoint`: a bonded lattice of 10⁶ discs (bench_step's bonded scene, 1000 × 500
double rows), stepped 100 steps, then its checkpoint written and read back: size and times.

    python bench/bench_long_run.py --part memory|checkpoint [--threads 1] [--dir /tmp/long]
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import gbmpp
from bench_step import bonded_scene, header
from gbmpp.genesis.specimen import make_specimen
from gbmpp.protocols import ucs
from gbmpp.protocols.control import Control
from gbmpp.protocols.state import TestState

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from conftest import small_rock  # noqa: E402 - the tests' rock, on purpose

PAGE = 4096  # bytes per page of /proc/self/statm


def rss_mb() -> float:
    """Resident set size of this process, MB (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE / 1e6


@dataclass
class Recorder(Control):
    """A Control that records, after each checkpoint it writes: (step, cracks, RSS MB,
    checkpoint MB, write s)."""

    rows: list[tuple[int, int, float, float, float]] = field(default_factory=list)

    def poll(self, state: TestState) -> None:
        written = self.written
        t0 = time.perf_counter()
        super().poll(state)
        if self.written > written and self.checkpoint is not None:
            dt = time.perf_counter() - t0
            sim = state.spec.sim
            size = self.checkpoint.stat().st_size / 1e6
            self.rows.append((sim.step, len(sim.cracks()["x"]), rss_mb(), size, dt))


def memory(args: argparse.Namespace) -> None:
    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=3, threads=args.threads)
    rec = Recorder(checkpoint=args.dir / "long.h5", every_s=1e9, every_chunks=args.every)
    print(f"before the test: RSS {rss_mb():.1f} MB, {spec.sim.n_particles} discs")
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = ucs(spec, strain_rate=args.rate, stop_fraction=args.stop, control=rec)
    s = res.summary
    print(f"{s['steps']} steps in {time.perf_counter() - t0:.0f} s, stop {s['stop']}")
    print("| step | cracks | RSS MB | checkpoint MB | write s |")
    print("|---|---|---|---|---|")
    for step, cracks, rss, size, dt in rec.rows:
        print(f"| {step:,} | {cracks:,} | {rss:.1f} | {size:.2f} | {dt:.3f} |")
    steps = np.array([r[0] for r in rec.rows], dtype=float)
    for name, k in (("RSS", 2), ("checkpoint", 3)):
        y = np.array([r[k] for r in rec.rows])
        slope = np.polyfit(steps, y, 1)[0] * 1e6 if len(y) > 1 else float("nan")
        print(f"{name}: {y.min():.2f}–{y.max():.2f} MB, fit {slope:+.3f} MB per 10⁶ steps")
    c = np.array([r[1] for r in rec.rows], dtype=float)
    y = np.array([r[3] for r in rec.rows])
    if len(c) > 1 and c[-1] > c[0]:
        print(f"checkpoint growth per crack: {(y[-1] - y[0]) / (c[-1] - c[0]) * 1e6:.0f} bytes")


def checkpoint(args: argparse.Namespace) -> None:
    t0 = time.perf_counter()
    sim = bonded_scene(1000, 500, args.threads)
    print(f"built {sim.n_particles:,} discs, {len(sim.bonds()['tag_a']):,} bonds in "
          f"{time.perf_counter() - t0:.1f} s; RSS {rss_mb():.0f} MB")  # fmt: skip
    sim.run(100)
    path = args.dir / "million.h5"
    t0 = time.perf_counter()
    sim.save_checkpoint(path, {}, {})
    write = time.perf_counter() - t0
    other = bonded_scene(10, 5, args.threads)
    t0 = time.perf_counter()
    other.load_checkpoint(path)
    read = time.perf_counter() - t0
    same = np.array_equal(np.array(other.positions), np.array(sim.positions))
    print(f"checkpoint {path.stat().st_size / 1e6:.1f} MB: write {write:.2f} s, read {read:.2f} s, "
          f"positions read back equal: {same}; RSS {rss_mb():.0f} MB")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("memory", "checkpoint"), required=True)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--rate", type=float, default=0.04, help="the memory part's ε̇, 1/s")
    ap.add_argument(
        "--stop", type=float, default=0.8, help="the memory part's post-peak stop fraction"
    )
    ap.add_argument("--every", type=int, default=500, help="chunks between checkpoints")
    ap.add_argument("--dir", type=Path, default=Path("/tmp/gbmpp-long"))
    args = ap.parse_args()
    args.dir.mkdir(parents=True, exist_ok=True)
    print(header(f"{args.threads} threads, gbmpp {gbmpp.__version__}"))
    if args.part == "memory":
        memory(args)
    else:
        checkpoint(args)


if __name__ == "__main__":
    main()
