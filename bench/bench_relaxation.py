"""The bonded specimen's relaxation (the last genesis stage) by local damping and by FIRE
(Rock.specimen_relaxation, gbmpp.genesis.relaxation): the `ldb-granite` 1:2 specimen of each
width and seed built twice from one cached packing, once each way. Per specimen: the discs,
the relaxation's steps and wall time, the force ratio it ended at, the cracks (links broken
while relaxing), the locked-in stress it leaves (the mean |F̄n| of the bonds and of the joints)
and, on the FIRE row, how far its discs lie from the damped specimen's (the largest
coordinate difference, in R_min).
Measures, never asserts; the steps do not depend on the machine's load, the wall times do.

    python bench/bench_relaxation.py [--widths 0.025 0.05] [--seeds 1 2 3] [--threads 1]
        [--cache /tmp/relax-packings]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from bench_step import header
from gbmpp import rocks
from gbmpp.genesis.relaxation import RELAXED_FORCE_RATIO
from gbmpp.genesis.specimen import make_specimen
from gbmpp.rocks.model import SPECIMEN_RELAXATIONS


def one(rock: rocks.Rock, width: float, seed: int, threads: int | None, cache: str) -> dict:
    spec = make_specimen(
        rock, width=width, height=2 * width, seed=seed, threads=threads, packing_cache=cache
    )
    sim = spec.sim
    bonds, joints = sim.bonds(), sim.joints()
    return {
        "discs": spec.n_particles,
        "steps": sim.step,  # the specimen's engine has run only its relaxation
        "wall_s": spec.timings["relaxation"],
        "force_ratio": sim.force_ratio(),
        "broken": sim.crack_counts()["cracks"],  # links that failed while relaxing
        "bond_fn": float(np.mean(np.abs(bonds["fn"]))),
        "joint_fn": float(np.mean(np.abs(joints["fn"]))) if len(joints["fn"]) else 0.0,
        "positions": np.array(sim.positions)[np.argsort(np.array(sim.tags))],  # (N, 2) m by tag
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--widths", type=float, nargs="+", default=[0.025, 0.05], help="m")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--cache", default="/tmp/relax-packings", help="packing cache folder")
    args = ap.parse_args()
    print(header(f"threads {args.threads}, relaxed to force ratio {RELAXED_FORCE_RATIO:g}"))
    print("| width mm | seed | discs | method | steps | wall s | force ratio | cracks | ", end="")
    print("mean \\|F̄n\\| bonds N | joints N | discs moved, R_min |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    base = rocks.ldb_granite()
    for width in args.widths:
        for seed in args.seeds:
            first = None
            for method in SPECIMEN_RELAXATIONS:
                rock = dataclasses.replace(base, specimen_relaxation=method)
                r = one(rock, width, seed, args.threads, args.cache)
                first = first if first is not None else r["positions"]
                moved = np.abs(r["positions"] - first).max() / base.radius_min
                print(
                    f"| {1e3 * width:g} | {seed} | {r['discs']:,} | {method} | {r['steps']:,} | "
                    f"{r['wall_s']:.2f} | {r['force_ratio']:.2e} | {r['broken']} | "
                    f"{r['bond_fn']:.3f} | {r['joint_fn']:.3f} | {moved:.2e} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
