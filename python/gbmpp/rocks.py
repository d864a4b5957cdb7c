"""Rock description: minerals (area fraction, grain-size distribution, density, parallel-bond
micro-parameters, colour) and the rock (grain-boundary smooth joints, linear contacts, particle
radii, porosity). Validated on construction; loadable from and savable to TOML; presets.

Grain sizes are equivalent diameters d = 2√(A/π) of the grain polygons [m], uniform between
``d_min`` and ``d_max`` (PFC's uniform size distribution). A mean and a standard deviation
are accepted as the uniform distribution with those moments (``GrainSize.from_mean_sd``).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomli_w

from gbmpp.bonds import ParallelBond
from gbmpp.checks import finite_positive, huge, number, read_toml
from gbmpp.joints import SmoothJoint

FRACTION_TOLERANCE = 1e-6  # area fractions must sum to 1 within this (they are inputs, not data)
# A random 2D packing cannot be denser than hexagonal close packing (porosity 0.093); above 0.4
# the discs no longer form a connected solid at the low genesis stress.
POROSITY_RANGE = (0.10, 0.40)
_FLOAT_MAX = 1.7976931348623157e308  # sys.float_info.max: larger integers do not fit a float


def _name(field_name: str, value: Any) -> None:
    if not (isinstance(value, str) and value):
        raise ValueError(f"{field_name} = {value!r} is not allowed: give a non-empty string")


def _instance(field_name: str, value: Any, cls: type) -> None:
    if not isinstance(value, cls):
        raise ValueError(f"{field_name} = {value!r} is not allowed: it must be a "
                         f"gbmpp.{cls.__name__}")


@dataclass(frozen=True)
class GrainSize:
    """Uniform distribution of grain equivalent diameters in [d_min, d_max] (m)."""

    d_min: float
    d_max: float

    def __post_init__(self) -> None:
        finite_positive("d_min", self.d_min)
        finite_positive("d_max", self.d_max)
        if self.d_max < self.d_min:
            raise ValueError(f"d_max = {self.d_max} is not allowed: it must be >= d_min = "
                             f"{self.d_min}")

    @classmethod
    def from_mean_sd(cls, mean: float, sd: float) -> GrainSize:
        """The uniform distribution with this mean and standard deviation (m)."""
        finite_positive("grain size mean", mean)
        allowed = "a finite number >= 0"
        sd = number("grain size sd", sd, allowed)
        if not (math.isfinite(sd) and sd >= 0):
            raise ValueError(f"grain size sd = {sd!r} is not allowed: it must be {allowed}")
        half = math.sqrt(3.0) * sd
        if half >= mean:
            raise ValueError(f"grain size sd = {sd} is too large for mean = {mean}: a uniform "
                             f"distribution needs sd < mean/√3 = {mean / math.sqrt(3):.4g}")
        return cls(mean - half, mean + half)

    @property
    def mean(self) -> float:
        return 0.5 * (self.d_min + self.d_max)

    @property
    def sd(self) -> float:
        return (self.d_max - self.d_min) / math.sqrt(12.0)


@dataclass(frozen=True)
class Mineral:
    """One mineral phase. ``fraction`` is its area fraction in the rock."""

    name: str
    fraction: float
    grain_size: GrainSize
    density: float  # kg/m³
    bond: ParallelBond
    color: str = "#999999"

    def __post_init__(self) -> None:
        _name("mineral name", self.name)
        allowed = "a number in (0, 1]"
        fraction = number(f"fraction of {self.name}", self.fraction, allowed)
        if not (math.isfinite(fraction) and 0 < fraction <= 1):
            raise ValueError(f"fraction of {self.name} = {self.fraction!r} is not allowed: it must "
                             "lie in (0, 1]")
        _instance(f"grain_size of {self.name}", self.grain_size, GrainSize)
        finite_positive(f"density of {self.name}", self.density)
        _instance(f"bond of {self.name}", self.bond, ParallelBond)
        if not isinstance(self.color, str):  # written to TOML, read back as a string
            raise ValueError(f"color of {self.name} = {self.color!r} is not allowed: give a "
                             "matplotlib colour string such as '#999999'")


@dataclass(frozen=True)
class LinearContact:
    """Linear contacts between discs (PFC ``linear``, deformability method)."""

    emod: float  # Pa, E*
    kratio: float  # kn/ks
    fric: float = 0.5

    def __post_init__(self) -> None:
        finite_positive("contact emod", self.emod)
        finite_positive("contact kratio", self.kratio)
        fric = number("contact fric", self.fric, "a finite number >= 0")
        if not (math.isfinite(fric) and fric >= 0):
            raise ValueError(f"contact fric = {self.fric!r} is not allowed: it must be >= 0")


@dataclass(frozen=True)
class Rock:
    """A rock: its minerals, grain-boundary joints, contacts and particle resolution."""

    name: str
    minerals: tuple[Mineral, ...]
    joint: SmoothJoint
    contact: LinearContact
    radius_min: float  # m, smallest disc radius of the fine packing
    radius_ratio: float = 1.66  # Rmax/Rmin
    porosity: float = 0.16  # 2D porosity of the fine packing
    isotropic_stress: float = 0.1e6  # Pa, installed at genesis
    notes: Mapping[str, str] = field(default_factory=dict)  # where each number came from
    # fraction of grain boundaries (grain pairs sharing an edge) whose smooth joints start
    # unbonded (sj_state 0): pre-existing grain-boundary microcracks, closed and frictional
    microcrack_fraction: float = 0.0

    def __post_init__(self) -> None:
        _name("rock name", self.name)
        if isinstance(self.minerals, str | Mapping) or not isinstance(self.minerals, Iterable):
            raise ValueError(f"minerals = {self.minerals!r} is not allowed: give a sequence of "
                             "gbmpp.Mineral")
        object.__setattr__(self, "minerals", tuple(self.minerals))
        for k, m in enumerate(self.minerals):
            _instance(f"minerals[{k}]", m, Mineral)
        _instance("joint", self.joint, SmoothJoint)
        _instance("contact", self.contact, LinearContact)
        if not isinstance(self.notes, Mapping) or not all(
                isinstance(k, str) and isinstance(v, str) for k, v in self.notes.items()):
            raise ValueError(f"notes = {self.notes!r} is not allowed: give a table of strings")
        if not self.minerals:
            raise ValueError("minerals is empty: a rock needs at least one mineral")
        names = [m.name for m in self.minerals]
        if len(set(names)) != len(names):
            raise ValueError(f"mineral names must be unique, got {names}")
        total = sum(m.fraction for m in self.minerals)
        if abs(total - 1.0) > FRACTION_TOLERANCE:
            listing = ", ".join(f"{m.name} {m.fraction}" for m in self.minerals)
            raise ValueError(f"mineral fractions sum to {total:.6g} ({listing}): they must sum to "
                             "1")
        finite_positive("radius_min", self.radius_min)
        ratio = number("radius_ratio", self.radius_ratio, "a finite number >= 1")
        if not (math.isfinite(ratio) and ratio >= 1):
            raise ValueError(f"radius_ratio = {self.radius_ratio!r} is not allowed: it must be "
                             ">= 1")
        lo, hi = POROSITY_RANGE
        porosity = number("porosity", self.porosity, f"a number in [{lo}, {hi}]")
        if not (math.isfinite(porosity) and lo <= porosity <= hi):
            raise ValueError(f"porosity = {self.porosity!r} is not allowed: a random 2D packing "
                             f"reaches {lo} to {hi}")
        finite_positive("isotropic_stress", self.isotropic_stress)
        cracked = number("microcrack_fraction", self.microcrack_fraction, "a number in [0, 1)")
        if not (math.isfinite(cracked) and 0 <= cracked < 1):
            raise ValueError(f"microcrack_fraction = {self.microcrack_fraction!r} is not allowed: "
                             "it must lie in [0, 1) (1 would leave no bonded grain boundary)")
        if not math.isfinite(float(self.radius_min) * ratio):
            raise ValueError(f"radius_min × radius_ratio = {self.radius_min!r} × "
                             f"{self.radius_ratio!r} is not allowed: radius_max must be finite")
        for m in self.minerals:
            if m.grain_size.mean < 2 * self.radius_max:
                raise ValueError(
                    f"grain size of {m.name} (mean {m.grain_size.mean:.4g} m) is not allowed: it "
                    f"must be at least one disc diameter, 2·radius_max = {2 * self.radius_max:.4g}"
                    " m, or its grains hold no disc")

    @property
    def radius_max(self) -> float:
        return self.radius_min * self.radius_ratio

    def mineral_index(self, name: str) -> int:
        for k, m in enumerate(self.minerals):
            if m.name == name:
                return k
        raise ValueError(f"mineral {name!r} is not in rock {self.name!r}: "
                         f"{[m.name for m in self.minerals]}")

    # ------------------------------------------------------------------ TOML
    def to_dict(self) -> dict[str, Any]:
        def strip(obj: Any) -> dict[str, Any]:
            return {k: v for k, v in dataclasses.asdict(obj).items() if v is not None}

        return {
            "name": self.name,
            "radius_min": self.radius_min,
            "radius_ratio": self.radius_ratio,
            "porosity": self.porosity,
            "isotropic_stress": self.isotropic_stress,
            "microcrack_fraction": self.microcrack_fraction,
            "contact": strip(self.contact),
            "joint": strip(self.joint),
            "minerals": [
                {"name": m.name, "fraction": m.fraction, "d_min": m.grain_size.d_min,
                 "d_max": m.grain_size.d_max, "density": m.density, "color": m.color,
                 "bond": strip(m.bond)}
                for m in self.minerals
            ],
            "notes": dict(self.notes),
        }

    def save(self, path: str | Path) -> None:
        Path(path).write_text(tomli_w.dumps(self.to_dict()), encoding="utf-8")  # TOML is UTF-8

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "rock") -> Rock:
        return _rock_from_dict(data, source)


def _take(table: Mapping[str, Any], allowed: Sequence[str], where: str,
          required: Sequence[str] = ()) -> dict[str, Any]:
    if not isinstance(table, Mapping):
        raise ValueError(f"{where} must be a table, got {type(table).__name__}")
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
    missing = [k for k in required if k not in table]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing}")
    return dict(table)


def _fields(cls: type) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def _check_types(cls: type, table: Mapping[str, Any], where: str) -> None:
    """Numbers where numbers belong, before any arithmetic sees a string."""
    for f in dataclasses.fields(cls):
        if f.name not in table:
            continue
        value, kind = table[f.name], str(f.type)
        if kind.startswith("float") and (isinstance(value, bool)
                                          or not isinstance(value, int | float)):
            raise ValueError(f"{where}: {f.name} = {value!r} is not allowed: it must be a number")
        if kind.startswith("float") and isinstance(value, int) and abs(value) > _FLOAT_MAX:
            # TOML integers are unbounded in tomllib: math.isfinite would raise OverflowError
            raise ValueError(f"{where}: {f.name} = {huge(value)} is not allowed: it is too "
                             "large for a float")
        if kind == "bool" and not isinstance(value, bool):
            raise ValueError(f"{where}: {f.name} = {value!r} is not allowed: it must be true or "
                             "false")
        if kind == "str" and not isinstance(value, str):
            raise ValueError(f"{where}: {f.name} = {value!r} is not allowed: it must be a string")


def _build(cls: type, table: Mapping[str, Any], where: str) -> Any:
    _check_types(cls, table, where)
    try:
        return cls(**table)
    except TypeError as err:  # a wrong type reaching a constructor
        raise ValueError(f"{where}: {err}") from None
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None


def _rock_from_dict(data: Mapping[str, Any], source: str) -> Rock:
    top = _take(data, ["name", "radius_min", "radius_ratio", "porosity", "isotropic_stress",
                       "microcrack_fraction", "contact", "joint", "minerals", "notes"], source,
                ["name", "radius_min", "contact", "joint", "minerals"])
    contact = _build(LinearContact, _take(top.pop("contact"), _fields(LinearContact),
                                          f"{source} [contact]"), f"{source} [contact]")
    joint = _build(SmoothJoint, _take(top.pop("joint"), _fields(SmoothJoint), f"{source} [joint]"),
                   f"{source} [joint]")
    raw = top.pop("minerals")
    if not isinstance(raw, list):
        raise ValueError(f"{source}: minerals must be an array of tables ([[minerals]])")
    minerals = []
    for k, entry in enumerate(raw):
        where = f"{source} minerals[{k}]"
        m = _take(entry, ["name", "fraction", "d_min", "d_max", "density", "color", "bond"], where,
                  ["name", "fraction", "d_min", "d_max", "density", "bond"])
        bond = _build(ParallelBond, _take(m.pop("bond"), _fields(ParallelBond), f"{where}.bond"),
                      f"{where}.bond")
        size = _build(GrainSize, {"d_min": m.pop("d_min"), "d_max": m.pop("d_max")}, where)
        minerals.append(_build(Mineral, m | {"grain_size": size, "bond": bond}, where))
    return _build(Rock, top | {"contact": contact, "joint": joint, "minerals": tuple(minerals)},
                  source)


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


# ---------------------------------------------------------------------- presets
MM = 1e-3


def ldb_granite() -> Rock:
    """Lac du Bonnet granite, calibrated (docs/validation.md). Every number carries its source
    in ``notes``; "assumed" marks a value no source gives."""
    # Intragrain parallel bonds: stiffness in proportion to the mineral's Young's modulus
    # (quartz 95.6, K-feldspar 66.6, plagioclase 80.0, biotite 33.8 GPa), strengths the same for
    # every mineral; calibrated (see notes)
    def bond(pb_emod: float) -> ParallelBond:
        return ParallelBond(pb_emod=pb_emod, pb_kratio=1.25, pb_ten=373e6, pb_coh=373e6,
                            pb_fa=0.0)

    # R_min = 0.27 mm / √2: about 16 discs per grain. At P&C's 0.27 mm (8 per grain) σci and σc
    # are not converged (+65-77 % and +23-34 % at this resolution, docs/validation.md)
    radius_min = 0.191 * MM
    minerals = (
        Mineral("quartz", 0.31, GrainSize(1.0 * MM, 3.0 * MM), 2650.0, bond(154.62e9), "#d9d9d9"),
        Mineral("k-feldspar", 0.27, GrainSize(2.0 * MM, 4.0 * MM), 2560.0, bond(107.64e9),
                "#e8a27c"),
        Mineral("plagioclase", 0.38, GrainSize(1.5 * MM, 3.5 * MM), 2680.0, bond(129.42e9),
                "#f4f1e1"),
        Mineral("biotite", 0.04, GrainSize(0.9 * MM, 1.5 * MM), 3000.0, bond(54.72e9), "#3b3024"),
    )
    notes = {
        "fractions": "quartz 31 %, K-feldspar 27 %, plagioclase 38 %, mica (biotite) 4 %: Zhao "
                     "2016, RMRE 49:747 (as quoted by a third party; ../shared/reference/"
                     "science.md §2)",
        "grain_size": "assumed: no source gives LdB per-mineral grain sizes (Liu et al.'s table "
                      "is not available). Means 2.0/3.0/2.5/1.2 mm (quartz/K-feldspar/"
                      "plagioclase/biotite) follow 'medium-grained, mean about 2-4 mm'; the "
                      "biotite minimum is set by the disc size",
        "density": "textbook mineral densities (quartz 2650, K-feldspar 2560, plagioclase 2680, "
                   "biotite 3000 kg/m³); rock mean 2650 vs 2630-2640 measured",
        "radius": "R_max/R_min = 1.66: Potyondy & Cundall 2004 LdB BPM [M]; R_min = 0.191 mm, "
                  "P&C's 0.27 mm / √2 (about 16 discs per grain): σci and σc are not converged "
                  "at 0.27 mm (docs/validation.md)",
        "porosity": "0.16 and isotropic stress 0.1 MPa: PFC bonded-material genesis (P&C 2004)",
        "contact": "E* = 62 GPa, kn/ks = 2.5, μ = 0.5: Potyondy & Cundall 2004 [M] (a genesis "
                   "parameter: not calibrated, so the packings stay the same)",
        "bond": "Ē* in proportion to the mineral moduli (quartz 95.6, K-feldspar 66.6, "
                "plagioclase 80.0, biotite 33.8 GPa: handbook values, e.g. Mavko et al., The "
                "Rock Physics Handbook), area-weighted mean 128.4 GPa; k̄n/k̄s = 1.25, σ̄c = c̄ = "
                "373 MPa, φ̄ = 0, λ̄ = 1: calibrated (see calibration); the same strengths for "
                "every mineral (no source gives per-mineral bond strengths)",
        "joint": "sj_kn = 6.3195e13 Pa/m (0.5175 × Ē*/(2R_mean) of P&C's 62 GPa), sj_ks = "
                 "sj_kn/1.25, sj_ten = 14.2375 MPa, sj_coh = 335 MPa, sj_fa = 30°, sj_fric = "
                 "0.9, no dilation: calibrated (see calibration); one set for every grain "
                 "boundary, as in Liu et al.",
        "calibration": "2026-12-14 (docs/validation.md). First gbmpp calibrate at R_min 0.27 mm "
                       "(seeds 1 and 2, knobs stiffness ×0.8216, grain ×0.6218, boundary "
                       "×0.9579 on a start of pb_emod 1.4 × 62 GPa × modulus ratio, k̄n/k̄s "
                       "1.25, σ̄c = c̄ = 600 MPa, sj 35/350 MPa, sj_fa 30°, μ_sj 0.9): UCS, E, ν "
                       "and σcd/σc met, BTS 19.9 MPa. Then, at R_min 0.191 mm (sj_kn, sj_ks ×√2 "
                       "to keep the joint stiffness per contact), by hand from two-seed runs: "
                       "stiffness ×0.9 for E and sj_ten ×0.5 (33.5 → 16.75 MPa) for BTS (ν "
                       "0.391 on five seeds). Then grains ×2 stiffer and boundaries ×2 softer "
                       "(Ē* ×2, sj_kn and sj_ks ×0.5: E held, boundary cracking before half the "
                       "peak halved, ν down) and sj_ten ×0.85 (16.75 → 14.2375 MPa) for BTS. "
                       "Five-seed table in docs/validation.md",
    }
    # sj_ks = sj_kn/1.25 to five figures, as the calibration runs had it
    joint = SmoothJoint(sj_kn=6.3195e13, sj_ks=5.05555e13, sj_fric=0.9, sj_da=0.0,
                        sj_ten=14.2375e6, sj_coh=335e6, sj_fa=30.0)
    return Rock("ldb-granite", minerals, joint, LinearContact(62e9, 2.5, 0.5), radius_min,
                notes=notes)


PRESETS = {"ldb-granite": ldb_granite}


def get(name_or_path: str | Path) -> Rock:
    """A preset by name (``ldb-granite``) or a rock TOML file."""
    key = str(name_or_path)
    if key in PRESETS:
        return PRESETS[key]()
    if key.endswith(".toml") or Path(key).exists():
        return load_rock(key)
    raise ValueError(f"unknown rock {key!r}: use one of {sorted(PRESETS)} or a .toml file")
