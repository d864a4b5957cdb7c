"""Run time against error for the LdB UCS test (issue 6): vary the strain rate, the timestep
safety factor, density scaling and the local damping; compare UCS and E with a converged
reference (the slowest loading). Measures, never asserts: the table goes to bench/RESULTS.md.

The specimen is built once (seed 1, 50 × 100 mm) and cached as a specimen file, so every
variant starts from the same bonded state. Density scaling comes in two forms:
- uniform × s: exactly the dynamics of the unscaled specimen at ε̇·√s (m → s·m with t → √s·t
  leaves m ẍ = F unchanged, local damping is scale-free), so it is a check, not a gain;
- PFC-style per disc: ρ_k × (R_max/R_k)², which equalises the discs' own critical timesteps
  (2D contact stiffness does not depend on R, mass goes as R²).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from gbmpp import make_specimen, rocks
from gbmpp.io.specimen_file import load_specimen, save_specimen
from gbmpp.protocols import ucs

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import header  # noqa: E402  (a sibling script, not a package)

CACHE = Path(__file__).resolve().parent / ".cache"


def specimen_file(width: float, height: float, seed: int) -> Path:
    path = CACHE / f"ldb_{width * 1e3:.0f}x{height * 1e3:.0f}_seed{seed}.h5"
    if not path.exists():
        CACHE.mkdir(exist_ok=True)
        t0 = time.perf_counter()
        spec = make_specimen(
            rocks.ldb_granite(), width=width, height=height, seed=seed, progress=True
        )
        print(f"# genesis {spec.n_particles} discs in {time.perf_counter() - t0:.0f} s")
        save_specimen(spec, path)
    return path


def run(
    path: Path,
    *,
    rate: float,
    safety: float = 0.8,
    damping: float = 0.7,
    density: str = "none",
    threads: int = 2,
) -> dict[str, float]:
    spec = load_specimen(path, threads=threads)
    sim = spec.sim
    sim.safety = safety
    sim.damping = damping
    rho = np.array(sim.densities)
    if density.startswith("uniform"):
        sim.set_density(rho * float(density.split("x")[1]))
    elif density == "pfc":
        r = np.array(sim.radii)
        sim.set_density(rho * (r.max() / r) ** 2)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the notes are reported in the table instead
        res = ucs(spec, strain_rate=rate)
    s = res.summary
    imb = s["platen_imbalance_before_peak"] or {"p95": float("nan")}
    return {
        "wall_s": time.perf_counter() - t0,
        "steps": s["steps"],
        "n": s["n_particles"],
        "ucs": s["peak_stress_pa"],
        "e": s["youngs_modulus_pa"],
        "nu": s["poisson_ratio"],
        "imbalance_p95": imb["p95"],
        "cracks": s["cracks"],
    }


VARIANTS = [
    ("reference: rate 0.25/s", {"rate": 0.25}),
    ("rate 0.5/s", {"rate": 0.5}),
    ("rate 1/s", {"rate": 1.0}),
    ("rate 2/s", {"rate": 2.0}),
    ("rate 4/s", {"rate": 4.0}),
    ("rate 1/s, safety 0.5", {"rate": 1.0, "safety": 0.5}),
    ("rate 1/s, safety 0.95", {"rate": 1.0, "safety": 0.95}),
    ("rate 1/s, damping 0.5", {"rate": 1.0, "damping": 0.5}),
    ("rate 1/s, damping 0.8", {"rate": 1.0, "damping": 0.8}),
    ("rate 1/s, density uniform x4", {"rate": 1.0, "density": "uniformx4"}),
    ("rate 1/s, density PFC-style", {"rate": 1.0, "density": "pfc"}),
    ("rate 2/s, density PFC-style", {"rate": 2.0, "density": "pfc"}),
    ("rate 1/s, safety 0.95, damping 0.5", {"rate": 1.0, "safety": 0.95, "damping": 0.5}),
    ("rate 1.5/s, safety 0.95", {"rate": 1.5, "safety": 0.95}),
    ("rate 1.5/s, safety 0.95, damping 0.5", {"rate": 1.5, "safety": 0.95, "damping": 0.5}),
    ("rate 1/s, safety 0.95, PFC-style", {"rate": 1.0, "safety": 0.95, "density": "pfc"}),
    (
        "rate 1/s, safety 0.95, damp 0.5, PFC",
        {"rate": 1.0, "safety": 0.95, "damping": 0.5, "density": "pfc"},
    ),
    ("rate 2/s, safety 0.95, damping 0.5", {"rate": 2.0, "safety": 0.95, "damping": 0.5}),
    ("rate 2.5/s, safety 0.95, damping 0.5", {"rate": 2.5, "safety": 0.95, "damping": 0.5}),
    ("rate 3/s, safety 0.95, damping 0.5", {"rate": 3.0, "safety": 0.95, "damping": 0.5}),
    ("rate 2/s, safety 0.95, damping 0.3", {"rate": 2.0, "safety": 0.95, "damping": 0.3}),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.05)
    ap.add_argument("--height", type=float, default=0.10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument(
        "--only",
        nargs="*",
        default=None,
        help="variant numbers to run (0 = the reference); differences are then "
        "against the first one run",
    )
    args = ap.parse_args()
    print(header(f"{args.threads} threads"))
    path = specimen_file(args.width, args.height, args.seed)
    ref = None
    print(
        f"{'variant':34s} {'N':>6s} {'steps':>7s} {'wall s':>7s} {'UCS MPa':>8s} {'dUCS %':>7s} "
        f"{'E GPa':>6s} {'dE %':>6s} {'nu':>6s} {'imb p95':>8s} {'cracks':>6s}"
    )
    for k, (name, kw) in enumerate(VARIANTS):
        if args.only is not None and str(k) not in args.only:
            continue
        m = run(path, threads=args.threads, **kw)
        ref = ref or m
        print(
            f"{name:34s} {m['n']:6d} {m['steps']:7d} {m['wall_s']:7.1f} {m['ucs'] / 1e6:8.2f} "
            f"{100 * (m['ucs'] / ref['ucs'] - 1):+7.2f} {m['e'] / 1e9:6.2f} "
            f"{100 * (m['e'] / ref['e'] - 1):+6.2f} {m['nu']:6.3f} {m['imbalance_p95']:8.2e} "
            f"{m['cracks']:6d}",
            flush=True,
        )


if __name__ == "__main__":
    main()
