"""Step cost against N: bench_step.py's bonded (or granular) scene, 1,000 to 200,000 discs.

An O(N) step shows as a flat ns per particle-step. Each point is a fresh scene: its build time
(lattice, discs, bonds) is reported apart from the stepping; a calibration run (which also serves
as warm-up: the first neighbour build falls in it) sets the number of timed steps so that each
point takes about ``--target`` seconds. Measures, never asserts.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import gbmpp

BENCH = Path(__file__).resolve().parent
SIZES = (1_000, 2_000, 5_000, 10_000, 20_000, 50_000, 100_000, 200_000)


sys.path.insert(0, str(BENCH))
import bench_step  # noqa: E402  (a sibling script, not a package)

SCENES = {"bonded": bench_step.bonded_scene, "granular": bench_step.granular_scene}


def lattice_shape(n: int) -> tuple[int, int]:
    """(nx, ny) for bench_step's lattice (2·nx·ny discs, nx wide, ny·√3 spacings high) closest
    to n discs in a square."""
    ny = max(1, round(math.sqrt(n / (2 * math.sqrt(3)))))
    return max(1, round(n / (2 * ny))), ny


def point(scene: str, n: int, threads: int, target: float, energy: bool, guess: float) -> dict:
    nx, ny = lattice_shape(n)
    t0 = time.perf_counter()
    sim = SCENES[scene](nx, ny, threads)
    sim.track_energy = energy
    setup = time.perf_counter() - t0
    n = sim.n_particles
    cal = bench_step.nice(0.1 * target * guess / n)  # ~10 % of the target at the guessed rate
    steps, wall = bench_step.calibrated_run(sim, cal, target)
    return {
        "n": n,
        "steps": steps,
        "setup": setup,
        "cal": cal,
        "wall": wall,
        "rate": n * steps / wall,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--sizes",
        type=int,
        nargs="+",
        default=list(SIZES),
        help="target disc counts (the lattice gives the nearest 2·nx·ny)",
    )
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--scene", choices=("bonded", "granular", "both"), default="bonded")
    ap.add_argument("--target", type=float, default=2.0, help="seconds of timed stepping a point")
    ap.add_argument(
        "--guess",
        type=float,
        default=1e7,
        help="particle-steps/s guessed for sizing the calibration run",
    )
    ap.add_argument("--energy", action="store_true", help="keep energy tracking on")
    ap.add_argument(
        "--quick", action="store_true", help="smoke run: sizes 1,000 and 2,000, 0.1 s a point"
    )
    args = ap.parse_args()
    if args.quick:
        args.sizes, args.target = [1_000, 2_000], 0.1
    scenes = ("bonded", "granular") if args.scene == "both" else (args.scene,)

    print(
        bench_step.header(
            f"openmp {gbmpp.has_openmp}, energy tracking "
            f"{'on' if args.energy else 'off'}, ~{args.target} s a point"
        )
    )
    print(
        f"{'scene':<10}{'threads':>8}{'N':>9}{'steps':>8}{'setup s':>9}{'wall s':>9}"
        f"{'particle-steps/s':>18}{'ns/particle-step':>18}"
    )
    for scene in scenes:
        for n in args.sizes:
            for threads in args.threads:
                r = point(scene, n, threads, args.target, args.energy, args.guess)
                print(
                    f"{scene:<10}{threads:>8}{r['n']:>9}{r['steps']:>8}{r['setup']:>9.3f}"
                    f"{r['wall']:>9.3f}{r['rate'] / 1e6:>16.2f} M"
                    f"{1e9 * r['wall'] / (r['n'] * r['steps']):>18.1f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
