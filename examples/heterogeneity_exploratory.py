"""Exploratory readings of the heterogeneity study (docs/heterogeneity.md), made after its data:
none of them is one of docs/heterogeneity-plan.md's tests, and none changes an answer.

    python examples/heterogeneity_exploratory.py [docs/data/heterogeneity-study/table.csv]

1. Each family's own H slope (the plan's model with the slope split by family: within is the
   plan's β_H, between is β_H + β_HB), with 95 % CIs on the same 91 residual degrees of freedom.
2. How far the one confirmatory rejection (T1 on σci) rests on single specimens: β_H and its raw
   p with each of the 96 geometric specimens left out in turn, and without the within level-1
   cells, whose realised H depends on the seed (ordered packings of one-size grain discs).
3. The plan's model on quantities the plan does not test: E, the onset of cracking (1 % of the
   peak's cracks) and the two ratios σci/σc and σcd/σc.
4. The strength-scatter arm: σc and the onset of each scatter level against its unscattered
   cell (the same grains, paired by seed), beside the σc range of the between family at d̄ 2.3 mm.

5. The plan's T4 model with a 95 % CI on every coefficient, which the plan asks for and the
   planned analysis's output lacks (it keeps their point estimates): planned, computed late.

It first prints the two per-cell columns the plan's "also reported" list names and the sweep's
summary.md leaves out: the realised d̄ and the grain count (mean ± sd over the cell's seeds).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np
from scipy import stats

from gbmpp.studies.heterogeneity_fit import H_CENTRE, ols, split

TABLE = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/data/heterogeneity-study/table.csv")
with TABLE.open() as f:
    geometric, scatter, _ = split(list(csv.DictReader(f)))


def column(rows: list[dict], name: str) -> np.ndarray:
    """(n,) one table column as floats; stresses and E stay in Pa (scaled where printed)."""
    return np.array([float(r[name]) for r in rows])


def design(rows: list[dict], split_slope: bool) -> np.ndarray:
    """The plan's columns (1, h, B, B·h, D) or, split, (1, (1 − B)·h, B·h, B, D)."""
    h = column(rows, "H") - H_CENTRE
    b, d = column(rows, "B"), column(rows, "D")
    one = np.ones_like(h)
    if split_slope:
        return np.column_stack([one, (1 - b) * h, b * h, b, d])
    return np.column_stack([one, h, b, b * h, d])


def outcome(rows: list[dict], name: str) -> np.ndarray:
    """(n,) the outcome: MPa for stresses, GPa for E, a fraction for a ratio."""
    if name.endswith("/sigma_c"):
        top = {"sigma_ci": "crack_initiation_pa", "sigma_cd": "crack_damage_pa"}[name[:-8]]
        return column(rows, top) / column(rows, "peak_stress_pa")
    scale = 1e9 if name == "youngs_modulus_pa" else 1e6
    return column(rows, name) / scale


def ci(fit: dict, i: int) -> str:
    beta, low, high = fit["beta"][i], fit["low"][i], fit["high"][i]
    return f"{beta:+.4g} [{low:+.4g}, {high:+.4g}] (p {fit['p'][i]:.3g})"


OUTCOMES = {
    "sigma_c, MPa": "peak_stress_pa",
    "sigma_ci, MPa": "crack_initiation_pa",
    "sigma_cd, MPa": "crack_damage_pa",
    "E, GPa": "youngs_modulus_pa",
    "onset (1 %), MPa": "ci_crack_fraction_pa",
    "sigma_ci/sigma_c": "sigma_ci/sigma_c",
    "sigma_cd/sigma_c": "sigma_cd/sigma_c",
}

print("0. Per cell: realised d̄ (mm) and grains, mean ± sd")
for case in dict.fromkeys(r["case"] for r in [*geometric, *scatter]):
    rows = [r for r in [*geometric, *scatter] if r["case"] == case]
    d, g = column(rows, "mean_grain_size_m") * 1e3, column(rows, "n_grains")
    spread = f"{d.mean():.3f} ± {d.std(ddof=1):.3f} mm, {g.mean():.0f} ± {g.std(ddof=1):.0f}"
    print(f"  {case}: {spread}")

print("1 and 3. H slope per family (per unit H), and the d̄ 3.2 mm term, 95 % CI, raw p")
x_split = design(geometric, split_slope=True)
x_plan = design(geometric, split_slope=False)
for label, name in OUTCOMES.items():
    y = outcome(geometric, name)
    fs, fp = ols(x_split, y), ols(x_plan, y)
    print(f"  {label}: within {ci(fs, 1)}; between {ci(fs, 2)}; D {ci(fp, 4)}")

print("2. T1 on sigma_ci (the plan's beta_H), leaving specimens out")
y = outcome(geometric, "crack_initiation_pa")
loo = [ols(np.delete(x_plan, k, axis=0), np.delete(y, k)) for k in range(len(y))]
slopes = np.array([f["beta"][1] for f in loo])
pvals = np.array([f["p"][1] for f in loo])
k = int(np.argmax(slopes))
print(
    f"  all 96: {ci(ols(x_plan, y), 1)}; one left out: beta_H {slopes.min():+.4g} to "
    f"{slopes.max():+.4g}, raw p {pvals.min():.3g} to {pvals.max():.3g} (the largest p: "
    f"{geometric[k]['case']} seed {geometric[k]['seed']}, sigma_ci {y[k]:.1f} MPa)"
)
keep = np.array([not r["case"].startswith("within-1") for r in geometric])
print(f"  without the within level-1 cells (n {keep.sum()}): {ci(ols(x_plan[keep], y[keep]), 1)}")

print("4. The scatter arm against its unscattered cell (same grains, paired by seed)")
base = {r["seed"]: r for r in geometric if r["case"] == "between-2-d2.3"}
between = [r for r in geometric if r["B"] and not r["D"]]
cells = {r["case"]: float(r["peak_stress_pa"]) for r in between}
means = [
    np.mean([float(r["peak_stress_pa"]) for r in between if r["case"] == c]) / 1e6 for c in cells
]
low, high = min(means), max(means)
print(
    f"  between family at 2.3 mm, cell means of sigma_c: {low:.1f} to {high:.1f} MPa "
    f"(range {high - low:.1f})"
)
for cv in sorted({float(r["strength_cv"]) for r in scatter}):
    rows = [r for r in scatter if float(r["strength_cv"]) == cv]
    for label, name in (("sigma_c", "peak_stress_pa"), ("onset", "ci_crack_fraction_pa")):
        diff = np.array([float(r[name]) - float(base[r["seed"]][name]) for r in rows]) / 1e6
        half = stats.t.ppf(0.975, len(diff) - 1) * diff.std(ddof=1) / np.sqrt(len(diff))
        print(
            f"  cv {cv:.2f}, {label}: {diff.mean():+.1f} MPa [{diff.mean() - half:+.1f}, "
            f"{diff.mean() + half:+.1f}] over {len(diff)} seeds"
        )

print("5. The plan's T4 model, ratio = a + b σc + c P + d P σc (σc in MPa), with 95 % CIs")
print("   (planned coefficients; heterogeneity-fit.json keeps their point estimates only)")
paired = [*between, *scatter]
sc = column(paired, "peak_stress_pa") / 1e6
pp = column(paired, "P")
x_t4 = np.column_stack([np.ones_like(sc), sc, pp, pp * sc])
for label in ("sigma_ci/sigma_c", "sigma_cd/sigma_c"):
    fit = ols(x_t4, outcome(paired, label))
    print(f"  {label}: " + "; ".join(f"{n} {ci(fit, i)}" for i, n in enumerate("abcd")))
