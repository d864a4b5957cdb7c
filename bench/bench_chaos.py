"""How far apart do two UCS tests of one specimen land when their inputs differ by nothing a
laboratory could see? The validation specimen of each seed loaded at ε̇ × (1 + k·1e-9), k = 0..K,
every other input the same: the spread over k is the run-to-run scatter that chaos alone gives
(a cracking specimen amplifies a last-bit difference of the platen velocity), the floor below
which a rate ladder's differences cannot be read. Plan and criterion: bench/RESULTS.md,
"Chaos floor".

    python bench/bench_chaos.py [--seeds 201 202] [--rate 2] [--k 4] [--workers 2]
        [--density-scaling] [--rock ldb-granite-2026-12-17] [--width 0.05 --height 0.10]
        [--cache /tmp/recal/packings] [--out chaos.csv] [--done chaos-done.jsonl]

With --done, each finished run's row is appended to that file as it finishes, and a run whose
row is already there (status ok) is not run again: an ensemble of long runs (0.25/s: about
45 minutes each on one core) may span sittings, the file committed between them.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from bench_step import header
from gbmpp import rocks
from gbmpp.studies.sweep import Task, run_local

COLUMNS = (
    "seed",
    "k",
    "strain_rate",
    "density_scaling",
    "steps",
    "wall_time_s",
    "peak_stress_pa",
    "youngs_modulus_pa",
    "poisson_ratio",
    "crack_initiation_pa",
    "crack_damage_pa",
    "cracks",
)
# the quantities the rate criterion judges (bench/RESULTS.md), as (column, table name)
JUDGED = (
    ("peak_stress_pa", "UCS"),
    ("youngs_modulus_pa", "E"),
    ("poisson_ratio", "ν"),
    ("crack_initiation_pa", "σci"),
    ("crack_damage_pa", "σcd"),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[201, 202])
    ap.add_argument("--rate", type=float, default=2.0, help="ε̇ before the perturbation, 1/s")
    ap.add_argument("--k", type=int, default=3, help="largest k of ε̇ × (1 + k·1e-9)")
    ap.add_argument(
        "--from-k", type=int, default=0, help="smallest k (1: k = 0 is a row already measured)"
    )
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument(
        "--density-scaling", action="store_true", help="the UCS with density scaling (theory.md)"
    )
    # the validation's rock (packing_stiffness 1) and specimen: k = 0 repeats its rows
    ap.add_argument("--rock", default="ldb-granite-2026-12-17", help="a preset's name")
    ap.add_argument("--width", type=float, default=0.05, help="specimen width, m")
    ap.add_argument("--height", type=float, default=0.10, help="specimen height, m")
    ap.add_argument("--cache", default="bench/.cache/packings")
    ap.add_argument("--out", default="chaos.csv")
    ap.add_argument("--done", help="JSON lines of finished rows: appended to, and resumed from")
    args = ap.parse_args()
    print(header(f"{args.workers} workers × 1 thread"))
    rock = rocks.get(args.rock).to_dict()
    tasks = [
        Task(
            name=f"chaos-{seed}-{k}",
            rock=rock,
            test="ucs",
            seed=seed,
            size={"width": args.width, "height": args.height},
            params={
                "strain_rate": args.rate * (1 + k * 1e-9),
                "density_scaling": args.density_scaling,
            },
            labels={
                "k": k,
                "strain_rate": args.rate * (1 + k * 1e-9),
                "density_scaling": args.density_scaling,
            },
        )
        for seed in args.seeds
        for k in range(args.from_k, args.k + 1)
    ]
    rows = run_resumable(tasks, args)
    with open(args.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r.get(c, r.get("error")) for c in COLUMNS])
    print("| seed | quantity | min | max | (max − min)/mean |")
    print("|---|---|---|---|---|")
    for seed in args.seeds:
        mine = [r for r in rows if r["seed"] == seed and r["status"] == "ok"]
        for col, name in JUDGED:
            v = [float(r[col]) for r in mine]
            spread = (max(v) - min(v)) / (sum(v) / len(v))
            print(f"| {seed} | {name} | {min(v):.4g} | {max(v):.4g} | {spread:.2%} |")


def run_resumable(tasks: list[Task], args: argparse.Namespace) -> list[dict]:
    """The tasks' rows in task order: those of args.done's file kept, the others run (and
    appended to it as each finishes)."""
    done: dict[str, dict] = {}
    path = Path(args.done) if args.done else None
    if path is not None and path.exists():
        for line in path.read_text().splitlines():
            row = json.loads(line)
            if row.get("status") == "ok":
                done[row["name"]] = row
    todo = [t for t in tasks if t.name not in done]
    print(f"{len(tasks) - len(todo)} runs finished before, {len(todo)} to run", flush=True)

    def keep(_: int, row: dict) -> None:
        if path is not None:
            with path.open("a") as f:
                kept = {k: row.get(k) for k in ("name", "status", "error", *COLUMNS)}
                f.write(json.dumps(kept, default=float) + "\n")

    new = run_local(todo, workers=args.workers, threads=1, packing_cache=args.cache, on_done=keep)
    done |= {t.name: row for t, row in zip(todo, new, strict=True)}
    return [done[t.name] for t in tasks]


if __name__ == "__main__":
    main()
