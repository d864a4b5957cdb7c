"""Each performance technique measured on its own (issue 6), on the same objects:

- spatial sort: a bonded lattice built in a random row order, stepped, then sorted with
  ``Simulation.sort_spatially()`` and stepped again (20,000 and 90,000 discs, 1 thread);
- skin: the LdB specimen under UCS platen loading (the cached specimen of
  bench_ucs_error.py) for several Verlet skins: step rate and list rebuilds;
- energy bookkeeping on/off and 1/2 threads on the same loaded specimen.
Measures, never asserts: the figures go to bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import bonded_discs, lattice, measure  # noqa: E402
from bench_ucs_error import specimen_file  # noqa: E402
from gbmpp.io.specimen_file import load_specimen  # noqa: E402
from gbmpp.protocols.platens import Loading  # noqa: E402


def sort_ablation(steps: int) -> None:
    for side in (100, 300):
        pos = lattice(2 * side, side // 2, 1e-3)
        pos = pos[np.random.default_rng(0).permutation(len(pos))]
        sim = bonded_discs(pos, 1e-3, 1, 1e-6)
        sim.track_energy = False
        before = measure(sim, steps, 100)
        sim.sort_spatially()
        after = measure(sim, steps, 100)
        print(
            f"sort  N={len(pos):6d}  random order {before / 1e6:6.2f} M  sorted "
            f"{after / 1e6:6.2f} M particle-steps/s  ({after / before:.2f}x)",
            flush=True,
        )


def loaded_specimen(path: Path, threads: int, skin: float | None = None, energy: bool = False):
    spec = load_specimen(path, threads=threads)
    sim = spec.sim
    if skin is not None:
        sim.skin = skin * float(np.min(sim.radii))
    sim.track_energy = energy
    load = Loading.start(sim)
    speed = 0.5 * 1.0 * load.height0  # 1/s
    sim.set_wall_velocity(load.bottom, (0.0, speed))
    sim.set_wall_velocity(load.top, (0.0, -speed))
    return sim


def specimen_runs(path: Path, steps: int) -> None:
    for skin in (0.05, 0.1, 0.2, 0.4, 0.8):
        sim = loaded_specimen(path, 2, skin)
        sim.run(500)
        r0 = sim.n_rebuilds
        t0 = time.perf_counter()
        sim.run(steps)
        rate = sim.n_particles * steps / (time.perf_counter() - t0)
        print(
            f"skin {skin:4.2f} R_min  {rate / 1e6:6.2f} M particle-steps/s, "
            f"{sim.n_rebuilds - r0} rebuilds in {steps} steps",
            flush=True,
        )
    for threads in (1, 2):
        for energy in (False, True):
            sim = loaded_specimen(path, threads, energy=energy)
            rate = measure(sim, steps, 500)
            print(
                f"threads {threads}  energy tracking {'on ' if energy else 'off'}  "
                f"{rate / 1e6:6.2f} M particle-steps/s",
                flush=True,
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    sort_ablation(args.steps)
    specimen_runs(specimen_file(0.05, 0.10, 1), args.steps)


if __name__ == "__main__":
    main()
