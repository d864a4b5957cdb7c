"""Automatic calibration of a rock's micro-parameters against laboratory targets.

Each target is paired with the one group of micro-parameters that governs it most, in the order
a PFC user calibrates by hand (../shared/reference/science.md §2):

=========  ============================================================  ==========
knob       what it multiplies                                            target
=========  ============================================================  ==========
stiffness  every mineral's pb_emod, and sj_kn, sj_ks                     E
kratio     every mineral's pb_kratio and the joints' sj_kn/sj_ks         ν
tension    every pb_ten and sj_ten                                       BTS
cohesion   every pb_coh and sj_coh                                       UCS
grain      every pb_ten and pb_coh (intragrain strength)                 UCS
strength   every strength: pb_ten, pb_coh, sj_ten, sj_coh                UCS
boundary   sj_ten and sj_coh (grain boundary against intragrain)         σci/σc
joint_ten  sj_ten alone (grain-boundary tension, not its cohesion)       BTS
=========  ============================================================  ==========

``tension`` and ``joint_ten`` both steer BTS: the Brazilian disc splits along grain boundaries,
so ``joint_ten`` moves BTS with little effect on UCS, where ``tension`` also weakens the grains.
``cohesion``, ``grain`` and ``strength`` all steer UCS: a calibration uses one of them
(``knobs`` in the targets file). ``strength`` is exact by dimensional analysis (every failure
stress scales with it, the stress ratios stay). In the LdB GBM the UCS peak is set by
intragrain tensile failure (docs/validation.md), so ``grain`` is the default.

Knobs are factors on the starting rock, so the per-mineral contrasts it holds are kept. A round
runs a UCS test and a Brazilian test on every seed (a sweep: local pool or Dask) and averages
over the seeds; then every knob moves at once by a Newton step in logarithms,
``Δlog f = −J⁻¹(log y − log y*)``, where J = d log y/d log f starts as the diagonal of prior
sensitivities and learns the cross terms by Broyden's rank-one update after every round (a
boundary strength that also lifts UCS). Steps are capped at ×2 per knob. It stops when every
target is met on the seed mean, or after ``max_rounds``. Every round is logged.

The packings are computed once per seed and reused (gbmpp.packing_cache): a round costs only
bonding and the tests. The contact stiffness is a genesis parameter and stays as given.
"""

from __future__ import annotations

import dataclasses
import datetime
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gbmpp import rocks
from gbmpp.checks import finite, finite_positive, read_toml, seed_list, specimen_sizes
from gbmpp.rocks import Rock
from gbmpp.sweep import Log, Task, mean_sd, run_tasks, save_json, write_table

# measured quantity -> how it is computed from the seed-mean table (SI units)
QUANTITIES = ("ucs", "E", "nu", "bts", "ucs_bts", "ci_ratio", "cd_ratio")
CI_METHODS = ("ci_lsr", "ci_cvs", "ci_crack_fraction")
# knob -> (target it steers, prior sensitivity d log y / d log f, allowed range of s)
KNOBS: dict[str, tuple[str, float, tuple[float, float]]] = {
    "stiffness": ("E", 0.9, (0.6, 1.3)),
    "kratio": ("nu", 0.5, (0.05, 2.0)),
    "tension": ("bts", 0.9, (0.2, 2.0)),
    "cohesion": ("ucs", 0.6, (0.1, 2.0)),
    "grain": ("ucs", 0.5, (0.1, 2.0)),  # with boundary's 0.5 on UCS: slope 1 together
    "strength": ("ucs", 1.0, (0.5, 1.5)),
    "boundary": ("ci_ratio", 0.4, (0.05, 2.0)),
    "joint_ten": ("bts", 1.1, (0.1, 2.0)),
}
DEFAULT_KNOBS = ("stiffness", "kratio", "tension", "grain", "boundary")
# Prior cross sensitivities (target, knob) -> d log y/d log f, from dimensional analysis: with
# the stiffnesses fixed, scaling every strength by s scales every failure stress by s (the model
# is rate-independent and elastic-brittle; friction is a ratio), so grain and boundary
# strengths together move UCS with slope 1 and leave σci/σc unchanged. The LdB runs
# (docs/validation.md) put the split near half and half.
CROSS_PRIORS: dict[tuple[str, str], float] = {
    ("ucs", "boundary"): 0.5, ("ci_ratio", "grain"): -0.4, ("bts", "boundary"): 0.8,
    ("bts", "grain"): 0.1, ("ucs", "tension"): 0.3,
    # sj_ten ×0.6 on the LdB preset's rock (docs/validation.md): BTS ×0.56, UCS ×0.83
    ("ucs", "joint_ten"): 0.35,
}
MAX_STEP = math.log(2.0)  # a knob moves by at most ×2 or ÷2 in a round


@dataclass(frozen=True)
class Target:
    """A value with a ± tolerance, or a range [low, high] (either end may be open)."""

    quantity: str
    value: float = math.nan
    tolerance: float = math.nan
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        if self.quantity not in QUANTITIES:
            raise ValueError(f"target {self.quantity!r} is not known: use one of {QUANTITIES}")

    @property
    def bounds(self) -> tuple[float, float]:
        if math.isfinite(self.value):
            return self.value - self.tolerance, self.value + self.tolerance
        return self.low, self.high

    @property
    def aim(self) -> float:
        """The value a knob steers to: the value, else the middle of a closed range, else a
        little inside its one bound."""
        lo, hi = self.bounds
        if math.isfinite(self.value):
            return self.value
        if math.isfinite(lo) and math.isfinite(hi):
            return 0.5 * (lo + hi)
        return lo * 1.1 if math.isfinite(lo) else hi / 1.1

    def met(self, measured: float) -> bool:
        lo, hi = self.bounds
        return math.isfinite(measured) and lo <= measured <= hi


@dataclass
class CalibrationSpec:
    """What `gbmpp calibrate --targets FILE.toml` reads."""

    rock: Rock
    targets: dict[str, Target]
    seeds: list[int] = field(default_factory=lambda: [1, 2, 3, 4, 5])
    max_rounds: int = 8
    start: dict[str, float] = field(default_factory=dict)  # starting knob factors
    knobs: list[str] = field(default_factory=lambda: list(DEFAULT_KNOBS))
    ci_method: str = "ci_cvs"
    width: float = 0.05
    height: float = 0.10
    diameter: float = 0.05
    report: dict[str, Target] = field(default_factory=dict)  # measured and logged, not steered
    ucs: dict[str, Any] = field(default_factory=dict)  # protocol keyword arguments
    brazilian: dict[str, Any] = field(default_factory=dict)


def _target(name: str, table: Any) -> Target:
    where = f"targets.{name}"
    if not isinstance(table, Mapping):
        raise ValueError(f"{where} must be a table such as {{value = 200e6, tolerance = 22e6}} "
                         "or {min = 15}")
    unknown = sorted(set(table) - {"value", "tolerance", "min", "max"})
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: value, tolerance, min, max")
    if "value" in table:
        if "tolerance" not in table or {"min", "max"} & set(table):
            raise ValueError(f"{where}: give value with tolerance, or min and/or max")
        tol = finite(f"{where}.tolerance", table["tolerance"])
        if tol <= 0:
            raise ValueError(f"{where}.tolerance = {tol} is not allowed: it must be > 0")
        return Target(name, value=finite(f"{where}.value", table["value"]), tolerance=tol)
    if not {"min", "max"} & set(table):
        raise ValueError(f"{where}: give value with tolerance, or min and/or max")
    lo = finite(f"{where}.min", table["min"]) if "min" in table else -math.inf
    hi = finite(f"{where}.max", table["max"]) if "max" in table else math.inf
    if not lo < hi:
        raise ValueError(f"{where}: min = {lo} must be below max = {hi}")
    return Target(name, low=lo, high=hi)


def load_spec(path: str | Path) -> CalibrationSpec:
    """Read a targets TOML file (see examples/ldb-targets.toml); errors name the field."""
    return spec_from_dict(read_toml(path, "targets file"), str(path))


def spec_from_dict(data: Mapping[str, Any], source: str = "targets") -> CalibrationSpec:
    allowed = {"rock", "seeds", "max_rounds", "start", "knobs", "ci_method", "targets", "report",
               "specimen", "ucs", "brazilian"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    if "targets" not in data or not isinstance(data["targets"], Mapping) or not data["targets"]:
        raise ValueError(f"{source}: a [targets] table is needed, e.g. ucs = {{value = 200e6, "
                         "tolerance = 22e6}")
    targets = {k: _target(k, v) for k, v in data["targets"].items()}
    report = data.get("report", {})
    if not isinstance(report, Mapping):
        raise ValueError(f"{source}: [report] must be a table of targets like [targets]")
    report = {k: _target(f"{k}", v) for k, v in report.items()}
    both = sorted(set(report) & set(targets))
    if both:
        raise ValueError(f"{source}: {both} are in both [targets] and [report]")
    rock_ref = data.get("rock", "ldb-granite")
    if isinstance(rock_ref, Mapping):
        rock = Rock.from_dict(rock_ref, f"{source} [rock]")
    elif isinstance(rock_ref, str):
        rock = rocks.get(rock_ref)
    else:
        raise ValueError(f"{source}: rock = {rock_ref!r} is not allowed: a preset name, a .toml "
                         "path or a [rock] table")
    spec = CalibrationSpec(rock, targets, report=report)
    spec.seeds = seed_list(source, "seeds", data.get("seeds", spec.seeds))
    rounds = data.get("max_rounds", spec.max_rounds)
    if isinstance(rounds, bool) or not isinstance(rounds, int) or not 1 <= rounds <= 100:
        raise ValueError(f"{source}: max_rounds = {rounds!r} is not allowed: an integer in "
                         "[1, 100]")
    spec.max_rounds = rounds
    knobs = data.get("knobs", spec.knobs)
    if not (isinstance(knobs, list) and all(k in KNOBS for k in knobs)):
        raise ValueError(f"{source}: knobs = {knobs!r} is not allowed: a list from "
                         f"{list(KNOBS)}")
    steered = [KNOBS[k][0] for k in knobs]
    twice = sorted({t for t in steered if steered.count(t) > 1})
    if twice:
        raise ValueError(f"{source}: knobs = {knobs} steer {twice} twice: keep one knob per "
                         "target")
    spec.knobs = list(knobs)
    start = data.get("start", {})
    if not isinstance(start, Mapping) or set(start) - set(KNOBS):
        raise ValueError(f"{source}: start = {start!r} is not allowed: factors for "
                         f"{list(KNOBS)}")
    spec.start = {k: finite_positive(f"{source}: start.{k}", v, "a factor > 0")
                  for k, v in start.items()}
    method = data.get("ci_method", spec.ci_method)
    if method not in CI_METHODS:
        raise ValueError(f"{source}: ci_method = {method!r} is not allowed: use one of "
                         f"{CI_METHODS}")
    spec.ci_method = method
    for k, v in specimen_sizes(source, data.get("specimen", {})).items():
        setattr(spec, k, v)
    for test in ("ucs", "brazilian"):
        params = data.get(test, {})
        if not isinstance(params, Mapping):
            raise ValueError(f"{source}: [{test}] must be a table of protocol arguments")
        setattr(spec, test, dict(params))
    for name, target in targets.items():
        if name in ("ucs", "E", "nu", "bts", "ucs_bts") and target.bounds[1] <= 0:
            raise ValueError(f"{source}: targets.{name} lies at or below 0: it is a positive "
                             "quantity")
    return spec


# ------------------------------------------------------------------ the rock at given knobs
def apply_knobs(rock: Rock, factors: Mapping[str, float]) -> Rock:
    """The rock with every knob's factor applied to its micro-parameters."""
    f = {k: float(factors.get(k, 1.0)) for k in KNOBS}
    f["tension"] *= f["strength"]  # every strength: tension and cohesion alike
    f["cohesion"] *= f["strength"]
    j = rock.joint
    sj_kn = j.sj_kn * f["stiffness"]
    joint = dataclasses.replace(
        j, sj_kn=sj_kn, sj_ks=j.sj_ks * f["stiffness"] / f["kratio"],
        sj_ten=j.sj_ten * f["tension"] * f["boundary"] * f["joint_ten"],
        sj_coh=j.sj_coh * f["cohesion"] * f["boundary"])
    minerals = []
    for m in rock.minerals:
        b = m.bond
        stiff = ({"pb_emod": b.pb_emod * f["stiffness"], "pb_kratio": b.pb_kratio * f["kratio"]}
                 if b.pb_emod is not None else
                 {"pb_kn": b.pb_kn * f["stiffness"],
                  "pb_ks": b.pb_ks * f["stiffness"] / f["kratio"]})
        bond = dataclasses.replace(b, pb_ten=b.pb_ten * f["tension"] * f["grain"],
                                   pb_coh=b.pb_coh * f["cohesion"] * f["grain"], **stiff)
        minerals.append(dataclasses.replace(m, bond=bond))
    return dataclasses.replace(rock, minerals=tuple(minerals), joint=joint)


def tasks_for(spec: CalibrationSpec, rock: Rock, label: str) -> list[Task]:
    d = rock.to_dict()
    tasks = []
    for s in spec.seeds:
        tasks.append(Task(f"{label}/ucs/{s}", d, "ucs", s,
                          {"width": spec.width, "height": spec.height}, spec.ucs))
        tasks.append(Task(f"{label}/brazilian/{s}", d, "brazilian", s,
                          {"diameter": spec.diameter}, spec.brazilian))
    return tasks


def measure(rows: Sequence[Mapping[str, Any]], ci_method: str) -> dict[str, Any]:
    """Seed means (and sample standard deviations) of every quantity from a round's rows; a
    failed row is named in ``failed`` and left out of the means."""
    ucs = [r for r in rows if r["test"] == "ucs" and r["status"] == "ok"]
    bts = [r for r in rows if r["test"] == "brazilian" and r["status"] == "ok"]

    per = {
        "ucs": [r["peak_stress_pa"] for r in ucs],
        "E": [r["youngs_modulus_pa"] for r in ucs],
        "nu": [r["poisson_ratio"] for r in ucs],
        "bts": [r["tensile_strength_pa"] for r in bts],
        "ci_ratio": [r[f"{ci_method}_pa"] / r["peak_stress_pa"] for r in ucs],
        # σcd as the laboratory measures it: the reversal of ε_a + 2ε_l (docs/theory.md)
        "cd_ratio": [r["cd_axisymmetric_pa"] / r["peak_stress_pa"] for r in ucs],
    }
    out: dict[str, Any] = {"failed": [r["name"] for r in rows if r["status"] != "ok"]}
    for k, v in per.items():
        out[k], out[f"{k}_sd"] = mean_sd(v)
        out[f"{k}_n"] = int(np.count_nonzero(np.isfinite(np.asarray(v, dtype=float))))
    out["ucs_bts"] = out["ucs"] / out["bts"] if out["bts"] > 0 else math.nan
    return out


def _active(spec: CalibrationSpec) -> list[str]:
    """The knobs that steer a target of this calibration."""
    return [k for k in spec.knobs if KNOBS[k][0] in spec.targets]


def _point(spec: CalibrationSpec, entry: Mapping[str, Any], knobs: Sequence[str]
           ) -> tuple[np.ndarray, np.ndarray]:
    """(log factors, log measured − log aim) of one round for the given knobs."""
    x = np.log([entry["factors"][k] for k in knobs])
    with np.errstate(divide="ignore", invalid="ignore"):
        y = np.array([entry["measured"].get(KNOBS[k][0], math.nan) for k in knobs], dtype=float)
        r = np.log(y) - np.log([spec.targets[KNOBS[k][0]].aim for k in knobs])
    return x, r


def jacobian(spec: CalibrationSpec, history: Sequence[Mapping[str, Any]],
             knobs: Sequence[str]) -> np.ndarray:
    """d log y/d log f for the knobs, by Broyden's rank-one updates over the rounds so far,
    starting from the prior sensitivities (KNOBS on the diagonal, CROSS_PRIORS off it): the
    cross terms (a boundary strength that also lifts UCS) are learnt from the rounds instead of
    being mistaken for the pairing's own slope. A diagonal term that goes non-positive or out
    of its knob's range is clipped back."""
    jac = np.diag([KNOBS[k][1] for k in knobs])
    for i, ki in enumerate(knobs):
        for j, kj in enumerate(knobs):
            if i != j:
                jac[i, j] = CROSS_PRIORS.get((KNOBS[ki][0], kj), 0.0)
    points = [_point(spec, h, knobs) for h in history]
    for (x0, r0), (x1, r1) in zip(points[:-1], points[1:], strict=True):
        dx, dr = x1 - x0, r1 - r0
        if not (np.all(np.isfinite(dr)) and float(dx @ dx) > 1e-6):
            continue
        jac = jac + np.outer(dr - jac @ dx, dx) / float(dx @ dx)
        for i, k in enumerate(knobs):
            lo, hi = KNOBS[k][2]
            jac[i, i] = min(max(jac[i, i], lo), hi)
    return jac


def next_factors(spec: CalibrationSpec, history: Sequence[dict[str, Any]]) -> dict[str, float]:
    """A Newton step in logarithms, Δlog f = −J⁻¹(log y − log y*), with J from jacobian(); the
    step is scaled down so that no knob moves by more than ×2. Where the newest round lacks a
    target (NaN) or J is singular, each knob takes its own diagonal step."""
    knobs = _active(spec)
    factors = dict(history[-1]["factors"])
    if not knobs:
        return factors
    x, r = _point(spec, history[-1], knobs)
    jac = jacobian(spec, history, knobs)
    step = np.full(len(knobs), math.nan)
    if np.all(np.isfinite(r)):
        try:
            step = -np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            pass
    if not np.all(np.isfinite(step)):
        step = np.where(np.isfinite(r), -r / np.diag(jac), 0.0)
    step *= min(1.0, MAX_STEP / max(float(np.max(np.abs(step))), 1e-300))
    for k, dx in zip(knobs, step, strict=True):
        factors[k] = float(factors[k] * math.exp(dx))
    return factors


def load_rounds(spec: CalibrationSpec, path: str | Path) -> list[dict[str, Any]]:
    """The rounds of an earlier calibration (its rounds.json) to continue from; each round's
    rock must be this calibration's starting rock at that round's factors, or the factors
    would mean something else."""
    import json

    try:
        rounds = json.loads(Path(path).read_text())
        ok = isinstance(rounds, list) and all(
            {"round", "factors", "measured", "rock"} <= set(r) for r in rounds)
    except (OSError, ValueError) as err:
        raise ValueError(f"rounds file {path} cannot be read: {err}") from None
    if not ok or not rounds:
        raise ValueError(f"rounds file {path} is not a gbmpp calibration record")
    for r in rounds:
        expected = apply_knobs(spec.rock, r["factors"]).to_dict()
        if Rock.from_dict(r["rock"], "round rock").to_dict() != expected:
            raise ValueError(f"rounds file {path}: round {r['round']} was run from another "
                             "starting rock; continue only with the same targets file's rock")
    return rounds


def calibrate(spec: CalibrationSpec, out: str | Path, *, scheduler: str | None = None,
              workers: int | None = None, threads: int = 1,
              packing_cache: str | Path | None = None, quiet: bool = False,
              runner: Callable[..., dict[str, Any]] | None = None,
              previous: Sequence[dict[str, Any]] = ()) -> dict[str, Any]:
    """Run the calibration; write OUT/calibration.log (progress), OUT/rounds.json (every
    round's factors, rock and seed means), OUT/rounds.csv (every test's row) and
    OUT/calibrated.toml (the rock of the best round, its provenance in its notes). Returns the
    record of rounds and the best one. `previous`: rounds of an earlier run (load_rounds) to
    continue from: they seed the Jacobian and the first step, and count towards max_rounds."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    log = Log(out / "calibration.log", quiet)
    cache = packing_cache if packing_cache is not None else out / "packings"
    history: list[dict[str, Any]] = [dict(r) for r in previous]
    factors = (next_factors(spec, history) if history else
               {k: spec.start.get(k, 1.0) for k in KNOBS})
    all_rows: list[dict[str, Any]] = []
    kw: dict[str, Any] = {"threads": threads, "packing_cache": cache, "workers": workers}
    if runner is not None:
        kw["runner"] = runner
    log(f"calibrating {spec.rock.name}: seeds {spec.seeds}, knobs {spec.knobs}, targets "
        + ", ".join(f"{q} in [{t.bounds[0]:.4g}, {t.bounds[1]:.4g}]"
                    for q, t in spec.targets.items()))
    for rnd in range(len(history) + 1, spec.max_rounds + 1):
        rock = apply_knobs(spec.rock, factors)
        tasks = tasks_for(spec, rock, f"round{rnd}")
        log(f"round {rnd}: " + ", ".join(f"{k} ×{v:.4g}" for k, v in factors.items()))

        def done(k: int, row: dict[str, Any]) -> None:
            log(f"  {row['name']}: {row['status']}"
                + (f" {row['error']}" if row["status"] != "ok" else
                   f" peak {row.get('peak_stress_pa', math.nan) / 1e6:.2f} MPa"))

        rows = run_tasks(tasks, scheduler=scheduler, on_done=done, **kw)
        for r in rows:
            r["round"] = rnd
        all_rows += rows
        measured = measure(rows, spec.ci_method)
        met = {q: t.met(measured.get(q, math.nan)) for q, t in spec.targets.items()}
        history.append({"round": rnd, "factors": dict(factors), "measured": measured,
                        "met": met, "rock": rock.to_dict()})
        shown = met | {q: t.met(measured.get(q, math.nan)) for q, t in spec.report.items()}
        history[-1]["reported"] = {q: shown[q] for q in spec.report}
        log(f"round {rnd} means: " + ", ".join(
            f"{q} {measured.get(q, math.nan):.4g}{'' if ok else ' (off)'}"
            + (" [report]" if q in spec.report else "") for q, ok in shown.items()))
        write_table(all_rows, out / "rounds.csv")
        save_json(history, out / "rounds.json")
        if measured["failed"]:
            log(f"round {rnd}: failed tasks {measured['failed']}")
        if all(met.values()) and not measured["failed"]:
            log(f"round {rnd}: every target met")
            break
        if rnd < spec.max_rounds:
            factors = next_factors(spec, history)
    # a round with failed tasks averaged fewer seeds: it ranks below every complete round
    best = max(history, key=lambda h: (not h["measured"]["failed"], sum(h["met"].values()),
                                       -_miss(spec, h["measured"])))
    rock = Rock.from_dict(best["rock"], "calibrated rock")
    note = (f"calibrated by gbmpp calibrate on {datetime.date.today().isoformat()}: round "
            f"{best['round']} of {len(history)}, seeds {spec.seeds}, "
            f"{spec.width * 1e3:g} × {spec.height * 1e3:g} mm UCS and {spec.diameter * 1e3:g} mm "
            "Brazilian; factors " + ", ".join(f"{k} ×{v:.4g}" for k, v in best["factors"].items())
            + "; seed means " + ", ".join(f"{q} {best['measured'].get(q, math.nan):.4g}"
                                          for q in [*spec.targets, *spec.report]))
    rock = dataclasses.replace(rock, notes=dict(rock.notes) | {"calibration": note})
    rock.save(out / "calibrated.toml")
    log(f"best round {best['round']}: {sum(best['met'].values())}/{len(best['met'])} targets met; "
        f"rock written to {out / 'calibrated.toml'}")
    converged = all(best["met"].values()) and not best["measured"]["failed"]
    return {"rounds": history, "best": best, "converged": converged}


def _miss(spec: CalibrationSpec, measured: Mapping[str, float]) -> float:
    """Sum of relative distances outside the targets' bounds (0 when all are met)."""
    total = 0.0
    for q, t in spec.targets.items():
        y = measured.get(q, math.nan)
        lo, hi = t.bounds
        if not math.isfinite(y):
            total += 1.0
        elif y < lo:
            total += (lo - y) / abs(t.aim)
        elif y > hi:
            total += (y - hi) / abs(t.aim)
    return total
