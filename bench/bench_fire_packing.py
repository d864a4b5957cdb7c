"""The fine packing's stress stage with local damping (every specimen's) against FIRE and a
secant controller (pack_box's packing_relaxation = "fire"): packing steps, wall time and the
packing's figures for the preset's specimen of a given size, seed by seed. Steps are
deterministic; wall times are this machine's."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from gbmpp import rocks
from gbmpp.genesis.geometry import Outline
from gbmpp.genesis.packing import PACKING_RELAXATIONS, pack_box
from gbmpp.genesis.specimen import _draws  # the specimen's own draws, so its packing is this one

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import header  # noqa: E402  (a sibling script, not a package)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--width", type=float, default=0.05, help="m")
    ap.add_argument("--height", type=float, default=0.10, help="m")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--relaxation", choices=PACKING_RELAXATIONS, nargs="+", default=["fire"])
    args = ap.parse_args()
    print(header())
    rock = rocks.ldb_granite()
    for seed in args.seeds:
        for method in args.relaxation:
            radii, inputs, _ = _draws(rock, Outline.rectangle(args.width, args.height), seed)
            t0 = time.perf_counter()
            p = pack_box(
                args.width,
                args.height,
                radii,
                **inputs,
                packing_relaxation=method,
                threads=args.threads,
            )
            wall = time.perf_counter() - t0
            s0 = rock.isotropic_stress
            row = {
                "seed": seed,
                "relaxation": method,
                "discs": len(radii),
                "steps": p.steps,
                "stages": p.stage_steps,
                "wall_s": round(wall, 1),
                "stress_over_sigma0": [round(x / s0, 4) for x in p.stress],
                "floaters": p.n_floaters,
                "porosity": round(p.porosity, 5),
                "contacts_per_disc": round(p.mean_contacts, 4),
            }
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
