"""The hardware floor of a bonded step (issue 6): bytes moved and flops per particle-step of
the bonded lattice, the machine's measured memory bandwidth (numpy copy, at the working-set
size and far beyond the caches) and the measured step rate as a fraction of the floor rate.

Byte model (float64 = 8 B, index = 4 B; a write counts once, as its read does): what each loop
of cpp/gbm/simulation*.cpp touches per item, particle data of the two ends excluded (they are
re-read from cache lines the sort keeps close):
- contact (linear model): i, j 8; kn, ks, μ 24; fs read 8; fn, fs, fx, fy, m_i, m_j written
  48 → 88 B, ~35 flops (distance, frame, Coulomb cap);
- bond (parallel bond): state 1; i, j 8; parameters 48; section 24; fn, fs, M read 24 and
  written 24; fx, fy, m_i, m_j written 32 → 161 B, ~70 flops (increments, stresses, checks);
- gather, per adjacency entry (2 per contact and per bond): index 4 + fx, fy, m 24 → 28 B,
  3 flops; per particle: 3 offsets 12, force and moment written 24 → 36 B;
- integrate, per particle: x, v, ω, θ read and written 96; F, M, m, I read 32; fixity 1;
  build position 16 → 145 B, ~40 flops.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import bonded_scene, measure  # noqa: E402

CONTACT_B, CONTACT_F = 88, 35
BOND_B, BOND_F = 161, 70
ENTRY_B, ENTRY_F = 28, 3
PARTICLE_B, PARTICLE_F = 36 + 145, 40


def bandwidth(nbytes: int, repeats: int = 20) -> float:
    """Best-of copy bandwidth (bytes read + written per second) for arrays of nbytes each."""
    a = np.ones(nbytes // 8)
    b = np.empty_like(a)
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.copyto(b, a)
        best = min(best, time.perf_counter() - t0)
    return 2 * nbytes / best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--ny", type=int, default=100)
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    sim = bonded_scene(args.nx, args.ny, 1)
    sim.track_energy = False
    rate = measure(sim, args.steps, 300)
    n = sim.n_particles
    nc = len(sim.contacts()["fn"])
    nb = len(sim.bonds()["state"])
    per = (nc * CONTACT_B + nb * BOND_B + 2 * (nc + nb) * ENTRY_B) / n + PARTICLE_B
    flops = (nc * CONTACT_F + nb * BOND_F + 2 * (nc + nb) * ENTRY_F) / n + PARTICLE_F
    working = per * n
    print(f"N {n}, {nc / n:.2f} contact candidates and {nb / n:.2f} bonds per particle")
    print(
        f"model: {per:.0f} B and {flops:.0f} flops per particle-step; working set "
        f"{working / 1e6:.1f} MB"
    )
    print(
        f"measured: {rate / 1e6:.2f} M particle-steps/s on 1 thread = "
        f"{rate * per / 1e9:.1f} GB/s, {rate * flops / 1e9:.2f} GFlop/s"
    )
    for label, size in (("working-set size", int(working)), ("1 GB (DRAM)", 1 << 30)):
        bw = bandwidth(size, repeats=20 if size < (1 << 28) else 3)
        floor = bw / per
        print(
            f"copy bandwidth at {label}: {bw / 1e9:.1f} GB/s -> floor "
            f"{floor / 1e6:.1f} M particle-steps/s; measured = {rate / floor:.0%} of it"
        )


if __name__ == "__main__":
    main()
