"""The timestep of a density-scaled UCS test through its loading: scaled once (the rescaling
turned off) or with the loading loop's rescaling, against the unscaled test.

    python bench/bench_density_trace.py --mode once|rescale|off [--rate 4] [--seed 1]
        [--width 0.025 --height 0.05] [--threads 2]

Prints the test's steps and results, the number of rescalings, the timestep and stability limit
every fifteenth of the loading, and the five discs with the largest Q_k/m_k at the end with their
Q_k/m_k at the start (Q_k: Simulation.unit_mass_stiffness's largest row). bench/RESULTS.md,
"Density scaling under load".
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from bench_step import header
from gbmpp import make_specimen, rocks
from gbmpp.protocols import loading, platens, ucs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", choices=("off", "once", "rescale"), default="rescale")
    ap.add_argument("--rate", type=float, default=4.0, help="strain rate, 1/s")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--width", type=float, default=0.025, help="m")
    ap.add_argument("--height", type=float, default=0.05, help="m")
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    print(header(f"{args.threads} threads, mode {args.mode}"))
    spec = make_specimen(
        rocks.ldb_granite(),
        width=args.width,
        height=args.height,
        seed=args.seed,
        threads=args.threads,
    )
    sim = spec.sim
    trace: list[tuple[int, float, float, float]] = []  # step, timestep s, limit s, stress Pa
    start: dict[str, np.ndarray] = {}
    rescalings = 0
    sample, rescale = platens.Loading.sample, loading.rescale_if_spread

    def traced_sample(self, lateral=0.0):
        row = sample(self, lateral)
        if not start:  # the first sample: the platens on, the densities scaled once
            start["q_over_m"] = sim.unit_mass_stiffness().max(axis=1) / np.asarray(sim.masses)
        trace.append((sim.step, sim.timestep, sim.stability_limit(), row["axial_stress"]))
        return row

    def counted_rescale(s):
        nonlocal rescalings
        record = rescale(s) if args.mode == "rescale" else None
        rescalings += record is not None
        return record

    platens.Loading.sample = traced_sample
    loading.rescale_if_spread = counted_rescale
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        summary = ucs(spec, strain_rate=args.rate, density_scaling=args.mode != "off").summary
    wall = time.perf_counter() - t0
    print(
        f"steps {summary['steps']}, {wall:.0f} s; peak {summary['peak_stress_pa'] / 1e6:.2f} MPa, "
        f"E {summary['youngs_modulus_pa'] / 1e9:.2f} GPa, ν {summary['poisson_ratio']:.4f}, "
        f"σci {summary['crack_initiation_pa'] / 1e6:.1f} MPa, "
        f"σcd {summary['crack_damage_pa'] / 1e6:.1f} MPa, {summary['cracks']} cracks; "
        f"rescalings {rescalings}"
    )
    every = max(1, len(trace) // 15)
    for step, dt, limit, stress in trace[::every] + trace[-1:]:
        print(
            f"  step {step}: timestep {dt * 1e9:.2f} ns, limit {limit * 1e9:.2f} ns, "
            f"{stress / 1e6:.1f} MPa"
        )
    end = sim.unit_mass_stiffness().max(axis=1) / np.asarray(sim.masses)
    for k in np.argsort(end)[-5:][::-1]:
        print(f"  disc {k}: Q/m {start['q_over_m'][k]:.3e} at the start, {end[k]:.3e} at the end")


if __name__ == "__main__":
    main()
