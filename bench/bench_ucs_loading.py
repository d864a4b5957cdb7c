"""Wall time of a UCS test's loading on the Lac du Bonnet preset, the specimen built first (from
--cache when given, so that repeated runs share its packings) and not timed. For A/B timings of
an engine change: run it alternately with each package first on PYTHONPATH. Prints the loading's
steps and wall time, the peak of the axial stress history and a digest of the final positions,
which say whether two packages ran the same test bit for bit. Measures, never asserts."""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np

import gbmpp
from gbmpp.protocols.ucs import ucs

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import header  # noqa: E402  (a sibling script, not a package)
from ldb_specimen import add_specimen_args, ldb_specimen  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    add_specimen_args(ap)
    ap.add_argument("--strain-rate", type=float, default=4.0, help="1/s")
    ap.add_argument("--max-strain", type=float, default=0.001, help="the loading stops here")
    args = ap.parse_args()
    print(header(f"package {Path(gbmpp.__file__).parent}"))
    spec = ldb_specimen(args)
    steps0 = spec.sim.step
    t0 = time.perf_counter()
    res = ucs(spec, strain_rate=args.strain_rate, max_strain=args.max_strain)
    wall = time.perf_counter() - t0
    positions = np.ascontiguousarray(np.asarray(spec.sim.positions))
    print(
        json.dumps(
            {
                "discs": spec.n_particles,
                "steps": spec.sim.step - steps0,
                "wall_s": round(wall, 2),
                "peak_pa": float(np.max(res.history["axial_stress"])),
                "positions_sha1": hashlib.sha1(positions.tobytes()).hexdigest()[:12],
            }
        ),
        flush=True,
    )


if __name__ == "__main__":
    main()
