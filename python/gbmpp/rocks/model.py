"""Rock description: minerals (area fraction, grain-size distribution, density, parallel-bond
micro-parameters, colour) and the rock (grain-boundary smooth joints, linear contacts, particle
radii, porosity). Grain interiors are parallel bonds or flat joints (``[minerals.bond]`` or
``[minerals.flat_joint]``), grain boundaries smooth joints or flat joints (``[joint]`` or
``[boundary_flat_joint]``), as the rock file chooses. Validated on construction; loadable from
and savable to TOML (the rock file format: rocks/presets/ldb-granite.toml is an annotated
example).

Grain sizes are equivalent diameters d = 2√(A/π) of the grain polygons [m], uniform between
``d_min`` and ``d_max`` (PFC's uniform size distribution). A mean and a standard deviation
are accepted as the uniform distribution with those moments (``GrainSize.from_mean_sd``).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomli_w

from gbmpp.engine import FlatJoint, ParallelBond, SmoothJoint
from gbmpp.rocks.parts import GrainSize, LinearContact
from gbmpp.rocks.scatter import LinkScatter
from gbmpp.util.config import build_dataclass, check_table, dataclass_fields, read_toml
from gbmpp.util.validate import finite_positive, number

FRACTION_TOLERANCE = 1e-6  # area fractions must sum to 1 within this (they are inputs, not data)
# A random 2D packing cannot be denser than hexagonal close packing (porosity 0.093); above 0.4
# the discs no longer form a connected solid at the low genesis stress.
POROSITY_RANGE = (0.10, 0.40)
# softest packing contacts: E*·packing_stiffness >= this × isotropic_stress keeps the packing's
# overlaps below ~1e-3 of a radius, where the overlap map's first-order geometry holds (at 250
# the map lost a third of the contacts of a 5,075-disc box; docs/theory.md, "Fine packing")
MIN_STIFFNESS_OVER_STRESS = 1000.0
# how the bonded specimen relaxes once the vessel is gone (gbmpp.genesis.relaxation): local
# damping (PFC's, the default) or FIRE minimisation
SPECIMEN_RELAXATIONS = ("damped", "fire")


def check_packing_stiffness(value: object, emod: float, isotropic_stress: float) -> float:
    """A fraction in (0, 1] whose contacts stay stiff enough for the overlap map (emod and
    isotropic_stress in Pa, both > 0); else a ValueError naming `packing_stiffness`."""
    lowest = MIN_STIFFNESS_OVER_STRESS * isotropic_stress / emod
    allowed = (
        f"a number in [{lowest:.3g}, 1]" if lowest < 1 else "1 (this rock's contacts are that soft)"
    )
    why = (
        f"{allowed}: at least {MIN_STIFFNESS_OVER_STRESS:g} × isotropic_stress / contact emod, or "
        "the packing's overlaps outgrow the overlap map"
    )
    q = number("packing_stiffness", value, why)
    if q == 1:  # the contacts' own stiffness: no overlap map, any rock
        return q
    if not lowest <= q < 1:
        raise ValueError(f"packing_stiffness = {value!r} is not allowed: it must be {why}")
    return q


RADIUS_RATIO = 1.66  # default Rmax/Rmin (Potyondy & Cundall 2004)


def _name(field_name: str, value: Any) -> None:
    if not (isinstance(value, str) and value):
        raise ValueError(f"{field_name} = {value!r} is not allowed: give a non-empty string")


def _instance(field_name: str, value: Any, cls: type | tuple[type, ...]) -> None:
    if not isinstance(value, cls):
        names = " or ".join(
            f"gbmpp.{c.__name__}" for c in (cls if isinstance(cls, tuple) else (cls,))
        )
        raise ValueError(f"{field_name} = {value!r} is not allowed: it must be a {names}")


@dataclass(frozen=True)
class Mineral:
    """One mineral phase. ``fraction`` is its area fraction in the rock."""

    name: str
    fraction: float
    grain_size: GrainSize
    density: float  # kg/m³
    bond: ParallelBond | FlatJoint  # the links inside its grains
    color: str = "#999999"
    # per-bond scatter of this mineral's bond strengths and stiffnesses (none: all alike)
    scatter: LinkScatter = field(default_factory=LinkScatter)

    def __post_init__(self) -> None:
        _name("mineral name", self.name)
        allowed = "a number in (0, 1]"
        fraction = number(f"fraction of {self.name}", self.fraction, allowed)
        if not (math.isfinite(fraction) and 0 < fraction <= 1):
            raise ValueError(
                f"fraction of {self.name} = {self.fraction!r} is not allowed: it must lie in (0, 1]"
            )
        _instance(f"grain_size of {self.name}", self.grain_size, GrainSize)
        finite_positive(f"density of {self.name}", self.density)
        _instance(f"bond of {self.name}", self.bond, (ParallelBond, FlatJoint))
        _instance(f"scatter of {self.name}", self.scatter, LinkScatter)
        if not isinstance(self.color, str):  # written to TOML, read back as a string
            raise ValueError(
                f"color of {self.name} = {self.color!r} is not allowed: give a "
                "matplotlib colour string such as '#999999'"
            )


@dataclass(frozen=True)
class Rock:
    """A rock: its minerals, grain-boundary joints, contacts and particle resolution."""

    name: str
    minerals: tuple[Mineral, ...]
    joint: SmoothJoint | FlatJoint | None  # the links on grain boundaries (None: a BPM's)
    contact: LinearContact
    radius_min: float  # m, smallest disc radius of the fine packing
    radius_ratio: float = RADIUS_RATIO  # Rmax/Rmin
    porosity: float = 0.16  # 2D porosity of the fine packing
    isotropic_stress: float = 0.1e6  # Pa, installed at genesis
    notes: Mapping[str, str] = field(default_factory=dict)  # where each number came from
    # fraction of grain boundaries (grain pairs sharing an edge) whose smooth joints start
    # unbonded (sj_state 0): pre-existing grain-boundary microcracks, closed and frictional
    microcrack_fraction: float = 0.0
    # per-joint scatter of the grain-boundary joints' strengths and stiffnesses (none: all alike)
    joint_scatter: LinkScatter = field(default_factory=LinkScatter)
    # False: a plain bonded-particle model (BPM): no grains, every contact its one mineral's
    # bond, no joint (the mineral's grain size is then the disc diameters', 2R_min to 2R_max)
    grain_structure: bool = True
    # the fine packing's contact stiffness as a fraction of [contact] emod's (1: PFC's own);
    # below 1 the packing relaxes faster and its overlaps are then scaled to the contacts' own
    packing_stiffness: float = 1.0
    # the bonded specimen's relaxation after the vessel is removed (SPECIMEN_RELAXATIONS)
    specimen_relaxation: str = "damped"

    def __post_init__(self) -> None:
        _name("rock name", self.name)
        if isinstance(self.minerals, str | Mapping) or not isinstance(self.minerals, Iterable):
            raise ValueError(
                f"minerals = {self.minerals!r} is not allowed: give a sequence of gbmpp.Mineral"
            )
        object.__setattr__(self, "minerals", tuple(self.minerals))
        for k, m in enumerate(self.minerals):
            _instance(f"minerals[{k}]", m, Mineral)
        if not isinstance(self.grain_structure, bool):
            raise ValueError(
                f"grain_structure = {self.grain_structure!r} is not allowed: true or false"
            )
        if self.grain_structure or self.joint is not None:
            _instance("joint", self.joint, (SmoothJoint, FlatJoint))
        _instance("contact", self.contact, LinearContact)
        _instance("joint_scatter", self.joint_scatter, LinkScatter)
        if not isinstance(self.notes, Mapping) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in self.notes.items()
        ):
            raise ValueError(f"notes = {self.notes!r} is not allowed: give a table of strings")
        if not self.minerals:
            raise ValueError("minerals is empty: a rock needs at least one mineral")
        names = [m.name for m in self.minerals]
        if len(set(names)) != len(names):
            raise ValueError(f"mineral names must be unique, got {names}")
        total = sum(m.fraction for m in self.minerals)
        if abs(total - 1.0) > FRACTION_TOLERANCE:
            listing = ", ".join(f"{m.name} {m.fraction}" for m in self.minerals)
            raise ValueError(
                f"mineral fractions sum to {total:.6g} ({listing}): they must sum to 1"
            )
        finite_positive("radius_min", self.radius_min)
        ratio = number("radius_ratio", self.radius_ratio, "a finite number >= 1")
        if not (math.isfinite(ratio) and ratio >= 1):
            raise ValueError(
                f"radius_ratio = {self.radius_ratio!r} is not allowed: it must be >= 1"
            )
        lo, hi = POROSITY_RANGE
        porosity = number("porosity", self.porosity, f"a number in [{lo}, {hi}]")
        if not (math.isfinite(porosity) and lo <= porosity <= hi):
            raise ValueError(
                f"porosity = {self.porosity!r} is not allowed: a random 2D packing "
                f"reaches {lo} to {hi}"
            )
        finite_positive("isotropic_stress", self.isotropic_stress)
        check_packing_stiffness(self.packing_stiffness, self.contact.emod, self.isotropic_stress)
        if (
            not isinstance(self.specimen_relaxation, str)
            or self.specimen_relaxation not in SPECIMEN_RELAXATIONS
        ):
            raise ValueError(
                f"specimen_relaxation = {self.specimen_relaxation!r} is not allowed: it must be "
                + " or ".join(repr(v) for v in SPECIMEN_RELAXATIONS)
            )
        cracked = number("microcrack_fraction", self.microcrack_fraction, "a number in [0, 1)")
        if not (math.isfinite(cracked) and 0 <= cracked < 1):
            raise ValueError(
                f"microcrack_fraction = {self.microcrack_fraction!r} is not allowed: "
                "it must lie in [0, 1) (1 would leave no bonded grain boundary)"
            )
        if not math.isfinite(float(self.radius_min) * ratio):
            raise ValueError(
                f"radius_min × radius_ratio = {self.radius_min!r} × "
                f"{self.radius_ratio!r} is not allowed: radius_max must be finite"
            )
        if not self.grain_structure and len(self.minerals) != 1:
            raise ValueError(
                f"a rock with grain_structure = false has {len(self.minerals)} minerals: a "
                "bonded-particle model has exactly one (its bond is every contact's)"
            )
        for m in self.minerals if self.grain_structure else ():  # a BPM's grains are its discs
            if m.grain_size.mean < 2 * self.radius_max:
                raise ValueError(
                    f"grain size of {m.name} (mean {m.grain_size.mean:.4g} m) is not allowed: it "
                    f"must be at least one disc diameter, 2·radius_max = {2 * self.radius_max:.4g}"
                    " m, or its grains hold no disc"
                )

    @property
    def radius_max(self) -> float:
        return self.radius_min * self.radius_ratio

    def mineral_index(self, name: str) -> int:
        for k, m in enumerate(self.minerals):
            if m.name == name:
                return k
        raise ValueError(
            f"mineral {name!r} is not in rock {self.name!r}: {[m.name for m in self.minerals]}"
        )

    # ------------------------------------------------------------------ TOML
    def to_dict(self) -> dict[str, Any]:
        def strip(obj: Any) -> dict[str, Any]:
            out = {k: v for k, v in dataclasses.asdict(obj).items() if v is not None}
            if out.get("convention") == "deformability":  # the default, as before it existed
                del out["convention"]
            return out

        def scatter(value: LinkScatter) -> dict[str, Any]:
            # written only where there is one: a rock without scatter keeps the dict (and so the
            # cache keys and specimen files) of the versions before scatter existed
            return {} if value.empty else {"scatter": value.to_dict()}

        minerals = [
            {
                "name": m.name,
                "fraction": m.fraction,
                "d_min": m.grain_size.d_min,
                "d_max": m.grain_size.d_max,
                "density": m.density,
                "color": m.color,
                ("flat_joint" if isinstance(m.bond, FlatJoint) else "bond"): strip(m.bond),
            }
            | scatter(m.scatter)
            for m in self.minerals
        ]
        joint_scatter = scatter(self.joint_scatter)
        return (
            {
                "name": self.name,
                "radius_min": self.radius_min,
                "radius_ratio": self.radius_ratio,
                "porosity": self.porosity,
                "isotropic_stress": self.isotropic_stress,
                "microcrack_fraction": self.microcrack_fraction,
                "contact": strip(self.contact),
            }
            | (
                {}
                if self.joint is None
                else {
                    (
                        "boundary_flat_joint" if isinstance(self.joint, FlatJoint) else "joint"
                    ): strip(self.joint)
                }
            )
            | ({} if self.grain_structure else {"grain_structure": False})
            # written only where it is not 1: the dict (cache keys, files) of earlier versions
            | ({} if self.packing_stiffness == 1 else {"packing_stiffness": self.packing_stiffness})
            | (
                {}
                if self.specimen_relaxation == "damped"
                else {"specimen_relaxation": self.specimen_relaxation}
            )
            | ({"joint_scatter": joint_scatter["scatter"]} if joint_scatter else {})
            | {"minerals": minerals, "notes": dict(self.notes)}
        )

    def save(self, path: str | Path) -> None:
        Path(path).write_text(tomli_w.dumps(self.to_dict()), encoding="utf-8")  # TOML is UTF-8

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "rock") -> Rock:
        return _rock_from_dict(data, source)


def _rock_from_dict(data: Mapping[str, Any], source: str) -> Rock:
    top = check_table(
        data,
        [
            "name",
            "radius_min",
            "radius_ratio",
            "porosity",
            "isotropic_stress",
            "packing_stiffness",
            "specimen_relaxation",
            "microcrack_fraction",
            "contact",
            "joint",
            "boundary_flat_joint",
            "joint_scatter",
            "grain_structure",
            "minerals",
            "notes",
        ],
        source,
        ["name", "radius_min", "contact", "minerals"],
    )
    contact = build_dataclass(
        LinearContact,
        check_table(top.pop("contact"), dataclass_fields(LinearContact), f"{source} [contact]"),
        f"{source} [contact]",
    )
    grains = top.get("grain_structure", True)
    if not isinstance(grains, bool):
        raise ValueError(f"{source}: grain_structure = {grains!r} is not allowed: true or false")
    kinds = {"joint": SmoothJoint, "boundary_flat_joint": FlatJoint}
    # a bonded-particle model has no grain boundary: a joint is optional and unused
    joint = _one_link(top, source, kinds) if grains or set(kinds) & set(top) else None
    if "joint_scatter" in top:
        top["joint_scatter"] = LinkScatter.from_dict(
            top["joint_scatter"], f"{source} [joint_scatter]"
        )
    raw = top.pop("minerals")
    if not isinstance(raw, list):
        raise ValueError(f"{source}: minerals must be an array of tables ([[minerals]])")
    minerals = []
    for k, entry in enumerate(raw):
        where = f"{source} minerals[{k}]"
        m = check_table(
            entry,
            ["name", "fraction", "d_min", "d_max", "density", "color", "bond", "flat_joint"]
            + ["scatter"],
            where,
            ["name", "fraction", "density"] + (["d_min", "d_max"] if grains else []),
        )
        if not grains and "d_min" not in m and "d_max" not in m:
            # a bonded-particle model: each disc is a grain of its own
            r_min = finite_positive("radius_min", top["radius_min"])
            ratio = finite_positive("radius_ratio", top.get("radius_ratio", RADIUS_RATIO))
            m |= {"d_min": 2 * r_min, "d_max": 2 * r_min * ratio}
        for key in ("d_min", "d_max"):
            if key not in m:
                raise ValueError(f"{where}: missing key(s) ['{key}']")
        bond = _one_link(m, where, {"bond": ParallelBond, "flat_joint": FlatJoint}, ".")
        if "scatter" in m:
            m["scatter"] = LinkScatter.from_dict(m["scatter"], f"{where}.scatter")
        size = build_dataclass(GrainSize, {"d_min": m.pop("d_min"), "d_max": m.pop("d_max")}, where)
        minerals.append(build_dataclass(Mineral, m | {"grain_size": size, "bond": bond}, where))
    return build_dataclass(
        Rock, top | {"contact": contact, "joint": joint, "minerals": tuple(minerals)}, source
    )


def _one_link(table: dict[str, Any], where: str, kinds: Mapping[str, type], sep: str = " ") -> Any:
    """The one link table of `kinds` (key → class) that `table` holds, built and removed from it;
    a ValueError names `where` if it holds none or more than one."""
    given = [k for k in kinds if k in table]
    if len(given) != 1:
        listing = " or ".join(f"[{k}]" for k in kinds)
        raise ValueError(f"{where}: give exactly one of {listing}, got {len(given)}")
    key = given[0]
    cls = kinds[key]
    label = f"{where}{sep}[{key}]" if sep == " " else f"{where}.{key}"
    return build_dataclass(cls, check_table(table.pop(key), dataclass_fields(cls), label), label)


def loads_rock(text: str, source: str = "rock") -> Rock:
    """Read a rock from TOML text (the format ``Rock.save`` writes); `source` names it in
    errors. Bad text or values raise ValueError naming the field."""
    if not isinstance(text, str):
        raise ValueError(f"{source}: TOML text must be a str, got {type(text).__name__}")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"rock file {source} is not valid TOML: {err}") from None
    return _rock_from_dict(data, source)


def load_rock(path: str | Path) -> Rock:
    """Read a rock from a TOML file (the format ``Rock.save`` writes)."""
    return _rock_from_dict(read_toml(path, "rock file"), str(Path(path)))
