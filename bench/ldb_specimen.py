"""The Lac du Bonnet preset's UCS specimen for the UCS bench scripts: its command-line options
(size, seed, threads, packing cache) and the specimen they describe."""

from __future__ import annotations

import argparse
from pathlib import Path

from gbmpp import rocks
from gbmpp.genesis.specimen import Specimen, make_specimen


def add_specimen_args(ap: argparse.ArgumentParser) -> None:
    """--width, --height (m), --seed, --threads, --cache: the demo's 50 × 100 mm, seed 201."""
    ap.add_argument("--width", type=float, default=0.05, help="m")
    ap.add_argument("--height", type=float, default=0.10, help="m")
    ap.add_argument("--seed", type=int, default=201)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--cache", type=Path, default=None, help="packing cache folder")


def ldb_specimen(args: argparse.Namespace) -> Specimen:
    """The preset's specimen for the options of add_specimen_args (packings from --cache)."""
    return make_specimen(
        rocks.ldb_granite(),
        width=args.width,
        height=args.height,
        seed=args.seed,
        threads=args.threads,
        packing_cache=args.cache,
    )
