"""The ensemble criterion of bench/RESULTS.md ("Run time against error on the recalibrated preset:
an ensemble criterion"): how far a rung's ensemble lies from a reference ensemble, per quantity.

    python bench/ensemble_difference.py --reference docs/data/ldb-recal-chaos-2.csv \
        --rung docs/data/ldb-recal-chaos-2-scaled.csv

Each CSV holds bench_chaos.py's rows (several runs per seed: its k); an ensemble may span files
(e.g. the k = 0 run of a sweep table beside the k ≥ 1 runs). Per quantity and seed s,
d_s = m_rung,s − m_ref,s (m the mean of the seed's runs) with variance v_s = S²_rung,s/n_rung,s +
S²_ref,s/n_ref,s (S² the sample variance; the plan's (S² + S²)/4 for four runs each). D is the
mean of d_s over the seeds, relative to the mean of the reference means, with variance
Σ v_s / n_seeds² and Welch–Satterthwaite degrees of freedom. The reading: within tolerance when
the 90 % interval of D lies inside ±tolerance (two one-sided tests at 5 %), outside when the
95 % interval lies entirely beyond it, undecided otherwise.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict

import numpy as np
from scipy import stats

from bench_chaos import JUDGED


def by_seed(paths: list[str], column: str) -> dict[int, np.ndarray]:
    """{seed: (runs,) the column's values} from bench_chaos CSVs (or sweep tables: any CSV with
    a seed column and the quantity's; a row without k is k = 0), every ok row of every file;
    a (seed, k) given twice is refused."""
    out: dict[int, list[float]] = defaultdict(list)
    seen: set[tuple[int, str]] = set()  # (seed, k): a run given twice would count twice
    for path in paths:
        with open(path) as f:
            for row in csv.DictReader(f):
                if row.get("status", "ok") != "ok":
                    continue  # a failed run of a sweep table carries no value
                seed, k = int(row["seed"]), row.get("k", "0")  # a sweep table's row is k = 0
                if (seed, k) in seen:
                    raise ValueError(f"{path}: seed {seed}, k = {k} is given twice")
                seen.add((seed, k))
                out[seed].append(float(row[column]))
    return {s: np.array(v) for s, v in out.items()}


def difference(ref: dict[int, np.ndarray], rung: dict[int, np.ndarray]) -> dict[str, float]:
    """D (relative), its standard error, Welch–Satterthwaite dof, over the seeds both hold."""
    seeds = sorted(set(ref) & set(rung))
    if not seeds or any(min(len(ref[s]), len(rung[s])) < 2 for s in seeds):
        raise ValueError("each seed needs at least two runs in both ensembles")
    parts = []  # (d_s, variance term of the rung, of the reference, their dofs)
    for s in seeds:
        a, b = rung[s], ref[s]
        parts.append(
            (a.mean() - b.mean(), a.var(ddof=1) / len(a), b.var(ddof=1) / len(b), len(a), len(b))
        )
    scale = np.mean([ref[s].mean() for s in seeds])
    n = len(seeds)
    d = sum(p[0] for p in parts) / n / scale
    terms = [t / (n * scale) ** 2 for p in parts for t in (p[1], p[2])]
    dofs = [k - 1 for p in parts for k in (p[3], p[4])]
    var = sum(terms)
    dof = var**2 / sum(t**2 / k for t, k in zip(terms, dofs, strict=True) if t > 0) if var else 1e9
    return {"D": float(d), "se": float(np.sqrt(var)), "dof": float(dof)}


def reading(d: dict[str, float], tolerance: float) -> tuple[str, tuple[float, float]]:
    """The plan's reading and the 90 % interval of D."""
    t90, t95 = stats.t.ppf(0.95, d["dof"]), stats.t.ppf(0.975, d["dof"])
    lo90, hi90 = d["D"] - t90 * d["se"], d["D"] + t90 * d["se"]
    lo95, hi95 = d["D"] - t95 * d["se"], d["D"] + t95 * d["se"]
    if -tolerance < lo90 and hi90 < tolerance:
        return "within tolerance", (lo90, hi90)
    if lo95 > tolerance or hi95 < -tolerance:
        return "outside", (lo90, hi90)
    return "undecided", (lo90, hi90)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", nargs="+", required=True, help="CSVs of the reference")
    ap.add_argument("--rung", nargs="+", required=True, help="CSVs of the rung")
    ap.add_argument("--tolerance", type=float, default=0.02, help="relative, ±")
    args = ap.parse_args()
    print("| quantity | D | 90 % interval | reading |")
    print("|---|---|---|---|")
    for column, name in JUDGED:
        d = difference(by_seed(args.reference, column), by_seed(args.rung, column))
        what, (lo, hi) = reading(d, args.tolerance)
        print(f"| {name} | {d['D']:+.2%} | [{lo:+.2%}, {hi:+.2%}] | {what} |")


if __name__ == "__main__":
    main()
