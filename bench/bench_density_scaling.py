"""Density scaling on the LdB UCS: how much it lifts the stability limit, and (with --load) the
test with and without it, side by side on the same specimen (gbmpp.engine.density_scaling).

    python bench/bench_density_scaling.py [--seeds 1] [--threads 2] [--load]
        [--cache bench/.cache/packings]

Without --load: genesis, the platens, the limit before and after scaling (no loading step).
With --load: the UCS test at the defaults, unscaled and scaled, each on a fresh copy of the
specimen (the same packing from the cache), and their steps, wall time and primary values.
"""

from __future__ import annotations

import argparse
import time
import warnings

from bench_step import header
from gbmpp import make_specimen, rocks
from gbmpp.engine.density_scaling import scale_densities
from gbmpp.protocols import ucs
from gbmpp.protocols.platens import Loading


def limits(seed: int, threads: int, cache: str) -> None:
    spec = make_specimen(rocks.ldb_granite(), seed=seed, threads=threads, packing_cache=cache)
    Loading.start(spec.sim)
    r = scale_densities(spec.sim)
    print(
        f"| {seed} | {spec.n_particles} | {r.limit_before_s * 1e9:.2f} | "
        f"{r.limit_after_s * 1e9:.2f} | {r.gain:.3f} | {r.factor_min:.3f}–{r.factor_max:.3f} |"
    )


def load(seed: int, threads: int, cache: str) -> None:
    for scaled in (False, True):
        spec = make_specimen(rocks.ldb_granite(), seed=seed, threads=threads, packing_cache=cache)
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = ucs(spec, density_scaling=scaled).summary
        print(
            f"| {seed} | {'yes' if scaled else 'no'} | {s['steps']} | "
            f"{time.perf_counter() - t0:.0f} | {s['peak_stress_pa'] / 1e6:.2f} | "
            f"{s['youngs_modulus_pa'] / 1e9:.2f} | {s['poisson_ratio']:.3f} | "
            f"{s['crack_initiation_pa'] / 1e6:.1f} | {s['crack_damage_pa'] / 1e6:.1f} | "
            f"{s['cracks']} |"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--load", action="store_true", help="run the UCS both ways")
    ap.add_argument("--cache", default="bench/.cache/packings")
    args = ap.parse_args()
    print(header(f"{args.threads} threads"))
    if args.load:
        print(
            "| seed | scaled | steps | wall s | UCS MPa | E GPa | ν | σci MPa | σcd MPa | cracks |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|")
        for seed in args.seeds:
            load(seed, args.threads, args.cache)
    else:
        print("| seed | discs | limit before, ns | after, ns | gain | density factors |")
        print("|---|---|---|---|---|---|")
        for seed in args.seeds:
            limits(seed, args.threads, args.cache)


if __name__ == "__main__":
    main()
