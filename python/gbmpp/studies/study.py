"""A sweep file (`gbmpp sweep FILE.toml`): a base rock, seeds, tests and cases; each case is the
rock at one grain-size heterogeneity level (gbmpp.rocks.heterogeneity.grain_size_level). Every
(case, seed, test) is one task. The summary holds per-case means and standard deviations over
the seeds and straight-line fits of each quantity against the realised H.

    rock = "ldb-granite"      # a preset or a rock .toml (relative to this file)
    seeds = [1, 2, 3, 4, 5]
    tests = ["ucs"]           # ucs, brazilian, biaxial
    retries = 1
    hold_grains = false       # true: every case of a seed has the base rock's grains
    targets = "ldb-targets.toml"  # optional: judge every case against these bands
                              # (gbmpp.studies.bands; the file of gbmpp calibrate --targets)
    analysis = "heterogeneity-plan"  # optional: docs/heterogeneity-plan.md's analysis
                              # (gbmpp.studies.heterogeneity_fit)
    [specimen]                # m
    width = 0.05
    height = 0.10
    disc_vessel = "box"       # optional: "polygon" packs the disc tests' specimens in a 32-gon
    grains = "voids"          # optional: the grain method of every specimen (or "laguerre")
    [ucs]                     # keyword arguments of the protocol (SI units)
    strain_rate = 2.0
    [[cases]]
    name = "equal-means"
    contrast = 0.0            # between-mineral contrast of the means (0: all equal)
    spread = 0.3              # relative half-width of each mineral's sizes
    mean = 2.2e-3             # optional: the mixture's d̄ to hold, m (default the base rock's)
    radius_min = 0.191e-3     # optional: the disc size of this case, m (a resolution study;
                              # with hold_grains the grains stay those of the base rock)
    [cases.set]               # optional: micro-parameters of this case (a parameter study),
    bond.pb_kratio = 2.5      # values as in a rock file; bond.* goes to every mineral's bond
    joint.sj_ks = 2.5e13      # (or flat joint); also contact.*, boundary_flat_joint.* and the
    porosity = 0.16           # rock's scalars
    [cases.scale]             # optional: factors on micro-parameters (after set); bond.* scales
    bond.pb_emod = 4.0        # every mineral's own value, so their contrast stays
    [cases.scatter.strength]  # optional: property scatter on every bond and joint
    distribution = "weibull"  # or "normal" with cv = sd/mean
    modulus = 5.0
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp import rocks
from gbmpp.analysis import THRESHOLD_STRESSES
from gbmpp.genesis import default_grain_seed
from gbmpp.genesis.grains import METHODS, grain_inputs
from gbmpp.genesis.specimen import VESSELS
from gbmpp.protocols.registry import protocol_arguments
from gbmpp.rocks import Rock
from gbmpp.rocks.heterogeneity import design_heterogeneity, grain_size_level, with_scatter
from gbmpp.rocks.scatter import LinkScatter
from gbmpp.studies.case_values import scale_values, set_values
from gbmpp.studies.sweep import TESTS, Task, specimen_shape
from gbmpp.studies.tables import group_stats
from gbmpp.studies.targets import CalibrationSpec, load_spec
from gbmpp.util.config import check_table, pop_choice, read_toml, seed_list, specimen_sizes
from gbmpp.util.validate import finite

# quantities summarised per case (the row columns of gbmpp.studies.sweep.result_row)
STUDY_COLUMNS = (
    "H",
    "mean_grain_size_m",
    "n_grains",
    "n_joints",
    "peak_stress_pa",
    "youngs_modulus_pa",
    "poisson_ratio",
    "crack_initiation_pa",
    "crack_damage_pa",
    "youngs_modulus_tangent50_pa",
    "poisson_ratio_tangent50",
    *(f"{k}_pa" for k in THRESHOLD_STRESSES),
    "tensile_strength_pa",
    "cracks_at_peak_parallel_bond",
    "cracks_at_peak_smooth_joint",
    "cracks_parallel_bond",
    "cracks_smooth_joint",
)
ANALYSES = ("heterogeneity-plan",)  # a sweep file's analysis = ...
FITTED = (
    "crack_initiation_pa",
    "crack_damage_pa",
    "peak_stress_pa",
    "youngs_modulus_pa",
    "tensile_strength_pa",
)


@dataclass(frozen=True)
class Case:
    name: str
    rock: Rock
    labels: Mapping[str, Any] = field(default_factory=dict)


@dataclass
class SweepSpec:
    rock: Rock
    cases: list[Case]
    seeds: list[int]
    tests: list[str]
    size: dict[str, float]
    params: dict[str, dict[str, Any]]
    retries: int = 1
    hold_grains: bool = False
    targets: CalibrationSpec | None = None  # the bands each case is judged against
    analysis: str | None = None  # one of ANALYSES, run on the table
    disc_vessel: str = "box"  # the fine packing's vessel of the disc tests ([specimen])
    grain_method: str = "voids"  # every specimen's grain polygons ([specimen] grains)

    def tasks(self) -> list[Task]:
        out = []
        for case in self.cases:
            d = case.rock.to_dict()
            for seed in self.seeds:
                for test in self.tests:
                    disc = specimen_shape(test, self.size).get("shape") == "disc"
                    vessel = self.disc_vessel if disc else "box"
                    labels = {"case": case.name, **dict(case.labels)}
                    if vessel != "box":  # a column only where it is not the default
                        labels["disc_vessel"] = vessel
                    if self.grain_method != "voids":
                        labels["grains"] = self.grain_method
                    out.append(
                        Task(
                            f"{case.name}/{test}/{seed}",
                            d,
                            test,
                            seed,
                            self.size,
                            self.params.get(test, {}),
                            labels,
                            self._grain_seed(seed, test),
                            vessel,
                            self.grain_method,
                        )
                    )
        return out

    def _grain_seed(self, seed: int, test: str) -> int | None:
        """With hold_grains, the grain seed the base rock's specimen of this seed and test
        draws, so that a case that changes the fine packing (radius_min) keeps its grains."""
        if not self.hold_grains:
            return None
        shape = specimen_shape(test, self.size)
        if "diameter" in shape:  # a disc: its bounding box
            d = float(shape["diameter"])
            return default_grain_seed(self.rock, seed, d, d)
        return default_grain_seed(self.rock, seed, float(shape["width"]), float(shape["height"]))


def _level(source: str, k: int, entry: Any, base: Rock) -> Case:
    where = f"{source} cases[{k}]"
    entry = check_table(
        entry,
        ["name", "contrast", "spread", "mean", "scatter", "radius_min", "set", "scale"],
        where,
    )
    name = entry.get("name", f"case{k}")
    if not (isinstance(name, str) and name and "/" not in name):
        raise ValueError(f"{where}: name = {name!r} is not allowed: a non-empty string without /")
    labels: dict[str, Any] = {}
    rock = base
    if {"contrast", "spread", "mean"} & set(entry):
        c = entry.get("contrast", 1.0)
        h = entry.get("spread", 0.0)
        mean = entry.get("mean")
        c, h = finite(f"{where}: contrast", c), finite(f"{where}: spread", h)
        mean = None if mean is None else finite(f"{where}: mean", mean)
        try:
            rock = grain_size_level(base, c, h, mean)
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None
        labels = {"contrast": c, "spread": h}
        if mean is not None:
            labels["mean_design_m"] = mean
    if "radius_min" in entry:  # a resolution level: the disc size, everything else held
        r = finite(f"{where}: radius_min", entry["radius_min"])
        try:
            rock = dataclasses.replace(rock, radius_min=r)
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None
        labels["radius_min_m"] = r
    if "set" in entry:  # a parameter study's level: the values given, everything else held
        in_set = isinstance(entry["set"], Mapping) and "radius_min" in entry["set"]
        if "radius_min" in entry and in_set:  # (set_values refuses a set that is not a table)
            raise ValueError(f"{where}: radius_min is given twice (radius_min and set.radius_min)")
        rock, values = set_values(rock, entry["set"], f"{where}.set")
        labels |= values
    if "scale" in entry:  # multiplied after any set: scale a set value and the product holds
        rock, values = scale_values(rock, entry["scale"], f"{where}.scale")
        labels |= values
    if "scatter" in entry:
        scatter = LinkScatter.from_dict(entry["scatter"], f"{where}.scatter")
        rock = with_scatter(rock, scatter)
        for quantity in ("strength", "stiffness"):
            law = getattr(scatter, quantity)
            labels[f"{quantity}_cv"] = 0.0 if law is None else law.mean_cv
    labels["H_design"] = design_heterogeneity(rock)["H"]
    return Case(name, rock, labels)


def load_sweep(path: str | Path) -> SweepSpec:
    return sweep_from_dict(read_toml(path, "sweep file"), str(path), Path(path).parent)


def sweep_from_dict(
    data: Mapping[str, Any], source: str = "sweep", folder: Path | None = None
) -> SweepSpec:
    data = check_table(
        data,
        [
            "rock",
            "seeds",
            "tests",
            "retries",
            "hold_grains",
            "targets",
            "analysis",
            "specimen",
            "cases",
            *TESTS,
        ],
        source,
    )
    ref = data.get("rock", "ldb-granite")
    if not isinstance(ref, str):
        raise ValueError(f"{source}: rock = {ref!r} is not allowed: a preset name or a .toml path")
    base = rocks.get(ref, folder)
    seeds = seed_list(source, "seeds", data.get("seeds", [1, 2, 3, 4, 5]))
    tests = data.get("tests", ["ucs"])
    if not (isinstance(tests, list) and tests and all(t in TESTS for t in tests)):
        raise ValueError(f"{source}: tests = {tests!r} is not allowed: a list from {TESTS}")
    retries = data.get("retries", 1)
    if isinstance(retries, bool) or not isinstance(retries, int) or not 0 <= retries <= 10:
        raise ValueError(f"{source}: retries = {retries!r} is not allowed: an integer in [0, 10]")
    hold = data.get("hold_grains", False)
    if not isinstance(hold, bool):
        raise ValueError(f"{source}: hold_grains = {hold!r} is not allowed: true or false")
    specimen = data.get("specimen", {})
    specimen = dict(specimen) if isinstance(specimen, Mapping) else specimen
    vessel = pop_choice(f"{source}: specimen", specimen, "disc_vessel", VESSELS)
    method = pop_choice(f"{source}: specimen", specimen, "grains", METHODS)
    size = specimen_sizes(source, specimen)
    params = {}
    for t in TESTS:  # a protocol's keyword arguments, checked by name here, by value when it runs
        params[t] = check_table(data.get(t, {}), protocol_arguments(t), f"{source} [{t}]")
    if "biaxial" in tests and "confinement" not in params["biaxial"]:
        raise ValueError(f"{source}: a biaxial sweep needs [biaxial] confinement = ... (Pa)")
    raw = data.get("cases", [{"name": "base"}])
    if not isinstance(raw, list) or not raw:
        raise ValueError(f"{source}: cases must be a non-empty array of tables ([[cases]])")
    cases = [_level(source, k, e, base) for k, e in enumerate(raw)]
    for case in cases if hold else ():
        if grain_inputs(case.rock) != grain_inputs(base):
            raise ValueError(
                f"{source}: hold_grains cannot hold the grains of case {case.name!r}: it changes "
                "what the grain structure is built from (the minerals' fractions or grain "
                "sizes, the contact law or isotropic_stress)"
            )
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise ValueError(f"{source}: case names must be unique, got {names}")
    targets = None
    if "targets" in data:
        ref = data["targets"]
        if not isinstance(ref, str) or not ref.endswith(".toml"):
            raise ValueError(
                f"{source}: targets = {ref!r} is not allowed: the path of a targets .toml file"
            )
        targets = load_spec(Path(ref) if folder is None else folder / ref)
    analysis = data.get("analysis")
    if analysis is not None and analysis not in ANALYSES:
        raise ValueError(
            f"{source}: analysis = {analysis!r} is not allowed: one of {list(ANALYSES)}"
        )
    spec = SweepSpec(base, cases, seeds, list(tests), size, params, retries, hold, targets)
    return dataclasses.replace(spec, analysis=analysis, disc_vessel=vessel, grain_method=method)


def fit_line(x: Sequence[float], y: Sequence[float]) -> dict[str, float]:
    """Least-squares y = a + b·x over finite pairs: a, b, r² and the slope's standard error."""
    xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(xa) & np.isfinite(ya)
    xa, ya = xa[ok], ya[ok]
    n = len(xa)
    if n < 3 or np.ptp(xa) == 0:
        return {
            "n": n,
            "intercept": math.nan,
            "slope": math.nan,
            "r2": math.nan,
            "slope_se": math.nan,
        }
    b, a = np.polyfit(xa, ya, 1)
    res = ya - (a + b * xa)
    ss_tot = float(np.sum((ya - ya.mean()) ** 2))
    r2 = 1.0 - float(np.sum(res**2)) / ss_tot if ss_tot > 0 else math.nan
    se = math.sqrt(float(np.sum(res**2)) / (n - 2) / float(np.sum((xa - xa.mean()) ** 2)))
    return {"n": n, "intercept": float(a), "slope": float(b), "r2": r2, "slope_se": se}


def summarise(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Per test: per-case statistics over the seeds and fits of every FITTED quantity against the
    realised H (each ok row one point); and the failed tasks."""
    tests: dict[str, Any] = {}
    for test in dict.fromkeys(r["test"] for r in rows):
        mine = [r for r in rows if r["test"] == test]
        ok = [r for r in mine if r.get("status") == "ok"]
        tests[test] = {
            "cases": group_stats(mine, "case", STUDY_COLUMNS),
            "fits_vs_H": {
                q: fit_line([r["H"] for r in ok], [r.get(q, math.nan) for r in ok]) for q in FITTED
            },
        }
    failed = [
        {"name": r["name"], "error": r.get("error", "")} for r in rows if r.get("status") != "ok"
    ]
    return {"tests": tests, "failed": failed, "n_rows": len(rows)}


# (column, header, scale) of the markdown tables
_MD_UCS = (
    ("H", "H (realised)", 1.0),
    ("n_joints", "grain-boundary contacts", 1.0),
    ("peak_stress_pa", "σc, MPa", 1e6),
    ("crack_initiation_pa", "σci, MPa", 1e6),
    ("crack_damage_pa", "σcd, MPa", 1e6),
    ("ci_crack_fraction_pa", "onset of cracking (1 %), MPa", 1e6),
    ("youngs_modulus_pa", "E, GPa", 1e9),
    ("poisson_ratio", "ν", 1.0),
    ("cracks_at_peak_parallel_bond", "intragrain cracks at peak", 1.0),
    ("cracks_at_peak_smooth_joint", "grain-boundary cracks at peak", 1.0),
)
_MD_BTS = (
    ("H", "H (realised)", 1.0),
    ("tensile_strength_pa", "BTS, MPa", 1e6),
    ("cracks_smooth_joint", "grain-boundary cracks", 1.0),
)


def _cell(entry: Mapping[str, Any], col: str, scale: float) -> str:
    mean, sd = entry.get(col, math.nan) / scale, entry.get(f"{col}_sd", math.nan) / scale
    digits = 3 if scale == 1.0 and abs(mean) < 10 else 1
    return f"{mean:.{digits}f} ± {sd:.{digits}f}" if math.isfinite(sd) else f"{mean:.{digits}f}"


def markdown(summary: Mapping[str, Any]) -> str:
    """Per-case tables (mean ± sample standard deviation over the seeds) and the fits against
    H, as markdown."""
    lines: list[str] = []
    for test, entry in summary["tests"].items():
        cols = _MD_UCS if test != "brazilian" else _MD_BTS
        lines += [
            f"**{test}**",
            "",
            "| case | n | " + " | ".join(c[1] for c in cols) + " |",
            "|---" * (len(cols) + 2) + "|",
        ]
        for c in entry["cases"]:
            lines.append(
                f"| {c['case']} | {c['n']} | "
                + " | ".join(_cell(c, col, sc) for col, _, sc in cols)
                + " |"
            )
        lines += [
            "",
            "| fit against H | intercept | slope | slope s.e. | r² | n |",
            "|---|---|---|---|---|---|",
        ]
        for q, f in entry["fits_vs_H"].items():
            if math.isfinite(f["slope"]):
                sc = 1e9 if q == "youngs_modulus_pa" else 1e6
                unit = "GPa" if sc == 1e9 else "MPa"
                lines.append(
                    f"| {q} ({unit}) | {f['intercept'] / sc:.1f} | {f['slope'] / sc:.1f}"
                    f" | {f['slope_se'] / sc:.1f} | {f['r2']:.2f} | {f['n']} |"
                )
        lines.append("")
    for f in summary["failed"]:
        lines.append(f"- failed: {f['name']}: {f['error']}")
    return "\n".join(lines) + "\n"
