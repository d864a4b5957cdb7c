"""Is the default UCS rate quasi-static for the calibrated preset? The same LdB specimen (seed 1,
50 × 100 mm) loaded at the default ε̇ = 2/s and at half of it, both at the default safety 0.95
and damping 0.3; science.md §5 asks that halving ε̇ move UCS by < 2 % and σci by < 5 %.

    python bench/bench_rate_halving.py [--seed 1] [--threads 2] [--cache bench/.cache/packings]
"""

from __future__ import annotations

import argparse
import time
import warnings

from bench_step import header
from gbmpp import make_specimen, rocks
from gbmpp.protocols import ucs
from gbmpp.protocols.ucs import DEFAULT_STRAIN_RATE


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cache", default="bench/.cache/packings")
    args = ap.parse_args()
    print(header(f"{args.threads} threads"))
    rows = []
    for rate in (DEFAULT_STRAIN_RATE, DEFAULT_STRAIN_RATE / 2):
        spec = make_specimen(
            rocks.ldb_granite(), seed=args.seed, threads=args.threads, packing_cache=args.cache
        )
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = ucs(spec, strain_rate=rate).summary
        th = s["thresholds"]
        rows.append(
            (
                rate,
                s["steps"],
                time.perf_counter() - t0,
                th["peak_stress"],
                th["E"],
                th["nu"],
                s["crack_initiation_pa"],
                th["ci_crack_fraction"],
                s["crack_damage_pa"],
            )
        )
    print("| ε̇, 1/s | steps | wall s | UCS MPa | E GPa | ν | σci MPa | onset (1 %) MPa | σcd MPa |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r[0]:g} | {r[1]} | {r[2]:.0f} | {r[3] / 1e6:.2f} | {r[4] / 1e9:.2f} | "
            f"{r[5]:.3f} | {r[6] / 1e6:.1f} | {r[7] / 1e6:.1f} | {r[8] / 1e6:.1f} |"
        )
    a, b = rows
    for name, k in (("UCS", 3), ("E", 4), ("nu", 5), ("σci", 6), ("onset 1 %", 7), ("σcd", 8)):
        print(f"halving the rate changes {name} by {100 * (b[k] / a[k] - 1):+.2f} %")


if __name__ == "__main__":
    main()
