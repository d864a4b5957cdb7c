"""A calibration's inputs: the targets file (gbmpp calibrate --targets FILE.toml; see
examples/ldb-targets.toml), the knobs that steer each target and the rock at given knob factors
(gbmpp.studies.calibration explains the pairing and the method)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gbmpp import rocks
from gbmpp.genesis import DEFAULT_DIAMETER, DEFAULT_HEIGHT, DEFAULT_WIDTH
from gbmpp.protocols.registry import protocol_arguments
from gbmpp.rocks import Rock
from gbmpp.util.config import check_table, read_toml, seed_list, specimen_sizes
from gbmpp.util.validate import finite, finite_positive

# measured quantity -> how it is computed from the seed-mean table (SI units;
# gbmpp.studies.calibration.measure): onset_ratio is the onset of cracking (1 % of the peak's
# cracks, ci_crack_fraction_pa) over σc; boundary_shear_cracks counts the grain-boundary shear
# cracks of the whole UCS test
QUANTITIES = (
    "ucs",
    "E",
    "nu",
    "bts",
    "ucs_bts",
    "ci_ratio",
    "cd_ratio",
    "onset_ratio",
    "boundary_shear_cracks",
)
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
    ("ucs", "boundary"): 0.5,
    ("ci_ratio", "grain"): -0.4,
    ("bts", "boundary"): 0.8,
    ("bts", "grain"): 0.1,
    ("ucs", "tension"): 0.3,
    # sj_ten ×0.6 on the LdB preset's rock (docs/validation.md): BTS ×0.56, UCS ×0.83
    ("ucs", "joint_ten"): 0.35,
}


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
        if math.isfinite(lo):  # a tenth of the bound inside it, whatever its sign
            return lo * 1.1 if lo >= 0 else lo / 1.1
        return hi / 1.1 if hi >= 0 else hi * 1.1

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
    width: float = DEFAULT_WIDTH
    height: float = DEFAULT_HEIGHT
    diameter: float = DEFAULT_DIAMETER
    report: dict[str, Target] = field(default_factory=dict)  # measured and logged, not steered
    ucs: dict[str, Any] = field(default_factory=dict)  # protocol keyword arguments
    brazilian: dict[str, Any] = field(default_factory=dict)
    # a target is met when the seed mean is inside its band and at least this fraction of the
    # seeds is too (issue 19: 8 of 10); 0 judges the mean alone, as gbmpp 0.1 did
    seed_fraction: float = 0.8


def _target(name: str, table: Any) -> Target:
    where = f"targets.{name}"
    if not isinstance(table, Mapping):
        raise ValueError(
            f"{where} must be a table such as {{value = 200e6, tolerance = 22e6}} or {{min = 15}}"
        )
    table = check_table(table, ["value", "tolerance", "min", "max"], where)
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
    """Read a targets TOML file (see examples/ldb-targets.toml); errors name the field. A rock
    file it names is found relative to the targets file, as a sweep file's is."""
    return spec_from_dict(read_toml(path, "targets file"), str(path), Path(path).parent)


def spec_from_dict(
    data: Mapping[str, Any], source: str = "targets", folder: Path | None = None
) -> CalibrationSpec:
    allowed = [
        "rock",
        "seeds",
        "max_rounds",
        "start",
        "knobs",
        "targets",
        "report",
        "specimen",
        "ucs",
        "brazilian",
        "seed_fraction",
    ]
    if "ci_method" in data:  # the σci definition is not a calibration's choice
        raise ValueError(
            f"{source}: ci_method = {data['ci_method']!r} is not read any more: ci_ratio compares "
            "the summary's crack_initiation_pa (its definition: docs/thresholds.md) with its "
            "target; remove the line"
        )
    data = check_table(data, allowed, source)
    if "targets" not in data or not isinstance(data["targets"], Mapping) or not data["targets"]:
        raise ValueError(
            f"{source}: a [targets] table is needed, e.g. ucs = {{value = 200e6, tolerance = 22e6}}"
        )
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
        rock = rocks.get(rock_ref, folder)
    else:
        raise ValueError(
            f"{source}: rock = {rock_ref!r} is not allowed: a preset name, a .toml "
            "path or a [rock] table"
        )
    spec = CalibrationSpec(rock, targets, report=report)
    spec.seeds = seed_list(source, "seeds", data.get("seeds", spec.seeds))
    rounds = data.get("max_rounds", spec.max_rounds)
    if isinstance(rounds, bool) or not isinstance(rounds, int) or not 1 <= rounds <= 100:
        raise ValueError(
            f"{source}: max_rounds = {rounds!r} is not allowed: an integer in [1, 100]"
        )
    spec.max_rounds = rounds
    frac = finite(f"{source}: seed_fraction", data.get("seed_fraction", spec.seed_fraction))
    if not 0.0 <= frac <= 1.0:
        raise ValueError(f"{source}: seed_fraction = {frac} is not allowed: it must lie in [0, 1]")
    spec.seed_fraction = frac
    knobs = data.get("knobs", spec.knobs)
    if not (isinstance(knobs, list) and all(isinstance(k, str) and k in KNOBS for k in knobs)):
        raise ValueError(f"{source}: knobs = {knobs!r} is not allowed: a list from {list(KNOBS)}")
    steered = [KNOBS[k][0] for k in knobs]
    twice = sorted({t for t in steered if steered.count(t) > 1})
    if twice:
        raise ValueError(f"{source}: knobs = {knobs} steer {twice} twice: keep one knob per target")
    spec.knobs = list(knobs)
    start = data.get("start", {})
    if not isinstance(start, Mapping) or set(start) - set(KNOBS):
        raise ValueError(f"{source}: start = {start!r} is not allowed: factors for {list(KNOBS)}")
    spec.start = {
        k: finite_positive(f"{source}: start.{k}", v, "a factor > 0") for k, v in start.items()
    }
    for k, v in specimen_sizes(source, data.get("specimen", {})).items():
        setattr(spec, k, v)
    for test in ("ucs", "brazilian"):  # a protocol's keyword arguments, checked by name
        setattr(
            spec,
            test,
            check_table(data.get(test, {}), protocol_arguments(test), f"{source} [{test}]"),
        )
    for name, target in targets.items():
        if name in ("ucs", "E", "nu", "bts", "ucs_bts") and target.bounds[1] <= 0:
            raise ValueError(
                f"{source}: targets.{name} lies at or below 0: it is a positive quantity"
            )
    return spec


def apply_knobs(rock: Rock, factors: Mapping[str, float]) -> Rock:
    """The rock with every knob's factor applied to its micro-parameters."""
    f = {k: float(factors.get(k, 1.0)) for k in KNOBS}
    f["tension"] *= f["strength"]  # every strength: tension and cohesion alike
    f["cohesion"] *= f["strength"]
    stiff = {"stiffness": f["stiffness"], "kratio": f["kratio"]}
    joint = (
        None
        if rock.joint is None  # a bonded-particle model has no grain boundary
        else rock.joint.scaled(
            tension=f["tension"] * f["boundary"] * f["joint_ten"],
            cohesion=f["cohesion"] * f["boundary"],
            **stiff,
        )
    )
    minerals = [
        dataclasses.replace(
            m,
            bond=m.bond.scaled(
                tension=f["tension"] * f["grain"], cohesion=f["cohesion"] * f["grain"], **stiff
            ),
        )
        for m in rock.minerals
    ]
    return dataclasses.replace(rock, minerals=tuple(minerals), joint=joint)
