"""Step throughput: particle-steps per second on standard scenes, 1 and 2 threads.

Scene ``granular`` mirrors the LAMMPS deck bench/peers/lammps/in.gran2d: a triangular
lattice of ~20,000 touching discs (diameter 0.5 % larger than the spacing, so every neighbour
overlaps), randomly perturbed, between four walls, the top one moving down. Measures, never
asserts: the figures go into bench/RESULTS.md.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import time
from pathlib import Path

import numpy as np

import gbmpp
from gbmpp.util.provenance import cpu_name


def header(extra: str = "") -> str:
    """The first line of every benchmark's output: date, CPU, cores, commit, then `extra`."""
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"],
        cwd=Path(__file__).parent,
        capture_output=True,
        text=True,
    ).stdout.strip()
    line = f"# {time.strftime('%Y-%m-%d')} {cpu_name()} {os.cpu_count()} cpus, commit {commit}"
    return f"{line}, {extra}" if extra else line


def lattice(cols: int, rows: int, a: float) -> np.ndarray:
    """(cols·rows, 2) centres of a triangular lattice of pitch a [m], row by row."""
    out = []
    for j in range(rows):
        x = (np.arange(cols) + 0.5 * (j % 2)) * a
        out.append(np.column_stack([x, np.full(cols, j * a * np.sqrt(3) / 2)]))
    return np.vstack(out)


def granular_scene(nx: int, ny: int, threads: int, seed: int = 134598738) -> gbmpp.Simulation:
    rng = np.random.default_rng(seed)
    a = 1.0e-3  # lattice spacing [m]
    pos = lattice(nx, 2 * ny, a) + rng.uniform(-0.03, 0.03, size=(2 * nx * ny, 2)) * a
    sim = gbmpp.Simulation(damping=0.7, num_threads=threads)
    sim.add_discs(pos, 0.5 * 1.005 * a, 2650.0)
    sim.set_linear(emod=1e9, kratio=2.5, fric=0.5)
    x0, x1 = pos[:, 0].min() - 0.5 * a, pos[:, 0].max() + 0.5 * a
    y0, y1 = pos[:, 1].min() - 0.5 * a, pos[:, 1].max() + 0.5 * a
    sim.add_wall((x0, 0.0), (1.0, 0.0))
    sim.add_wall((x1, 0.0), (-1.0, 0.0))
    sim.add_wall((0.0, y0), (0.0, 1.0))
    sim.add_wall((0.0, y1), (0.0, -1.0), velocity=(0.0, -0.01))
    return sim


def bonded_scene(nx: int, ny: int, threads: int, seed: int = 134598738) -> gbmpp.Simulation:
    """The LAMMPS ``in.bpm2d_ucs`` geometry: the lattice above with touching discs, every
    nearest-neighbour pair bonded (~3 bonds per disc), no walls (rows are not yet platens)."""
    rng = np.random.default_rng(seed)
    a = 1.0e-3
    sim = bonded_discs(lattice(nx, 2 * ny, a), a, threads, gap=1e-3 * a)
    sim.velocities[:] = rng.normal(0.0, 1e-3, size=(sim.n_particles, 2))
    return sim


def bonded_discs(pos: np.ndarray, a: float, threads: int, gap: float) -> gbmpp.Simulation:
    """The material of the bonded scenes: discs of diameter ``a`` at ``pos``, linear contacts,
    every pair whose gap is below ``gap`` [m] bonded, bond strengths out of reach; at rest."""
    sim = gbmpp.Simulation(damping=0.7, num_threads=threads)
    sim.add_discs(pos, 0.5 * a, 2650.0)
    sim.set_linear(emod=1e9, kratio=2.5, fric=0.5)
    sim.bond_contacts(
        gbmpp.ParallelBond(pb_emod=1e9, pb_kratio=2.5, pb_ten=1e12, pb_coh=1e12), gap=gap
    )
    return sim


def nice(steps: float) -> int:
    """Two significant figures, at least 10."""
    return int(float(f"{max(10.0, steps):.2g}"))


def calibrated_run(sim: gbmpp.Simulation, calibration: int, target: float) -> tuple[int, float]:
    """Run `calibration` steps (also the warm-up), then as many as take about `target` s at
    their rate (two significant figures); returns those steps and their wall time, s."""
    t0 = time.perf_counter()
    sim.run(calibration)
    per_step = max((time.perf_counter() - t0) / calibration, 1e-9)
    steps = nice(target / per_step)
    t0 = time.perf_counter()
    sim.run(steps)
    return steps, time.perf_counter() - t0


def measure(sim: gbmpp.Simulation, steps: int, warmup: int) -> float:
    sim.run(warmup)
    t0 = time.perf_counter()
    sim.run(steps)
    return sim.n_particles * steps / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=100, help="lattice columns (N = 2·nx·ny)")
    ap.add_argument("--ny", type=int, default=100)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--warmup", type=int, default=300)
    ap.add_argument("--energy", action="store_true", help="keep energy tracking on")
    args = ap.parse_args()
    print(header(f"openmp {gbmpp.has_openmp}"))
    scenes = (
        (
            "granular",
            granular_scene,
            "contacts",
            lambda s: np.count_nonzero(s.contacts()["fn"] > 0),
        ),
        ("bonded", bonded_scene, "bonds", lambda s: s.bonds()["state"].size),
    )
    for name, make, what, count in scenes:
        for threads in (1, 2):
            sim = make(args.nx, args.ny, threads)
            sim.track_energy = args.energy
            rate = measure(sim, args.steps, args.warmup)
            print(
                f"{name} N={sim.n_particles} threads={threads} steps={args.steps} "
                f"{what}/particle={count(sim) / sim.n_particles:.2f} "
                f"particle-steps/s={rate / 1e6:.2f} M"
            )


if __name__ == "__main__":
    main()
