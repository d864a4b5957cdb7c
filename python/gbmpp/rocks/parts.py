"""The parts of a rock that stand alone: the grain-size distribution of a mineral and the linear
contacts between discs (with their stiffness convention)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from gbmpp.util.validate import finite_positive, number


@dataclass(frozen=True)
class GrainSize:
    """Uniform distribution of grain equivalent diameters in [d_min, d_max] (m)."""

    d_min: float
    d_max: float

    def __post_init__(self) -> None:
        finite_positive("d_min", self.d_min)
        finite_positive("d_max", self.d_max)
        if self.d_max < self.d_min:
            raise ValueError(
                f"d_max = {self.d_max} is not allowed: it must be >= d_min = {self.d_min}"
            )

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
            raise ValueError(
                f"grain size sd = {sd} is too large for mean = {mean}: a uniform "
                f"distribution needs sd < mean/√3 = {mean / math.sqrt(3):.4g}"
            )
        return cls(mean - half, mean + half)

    @property
    def mean(self) -> float:
        return 0.5 * (self.d_min + self.d_max)

    @property
    def sd(self) -> float:
        return (self.d_max - self.d_min) / math.sqrt(12.0)


# How a contact's stiffness follows from emod (docs/theory.md, "Contact-stiffness conventions"):
# "deformability" PFC 5+: k_n = 2 min(R1, R2) t E*/(R1 + R2); "pfc2d-3" PFC2D 3.x (Potyondy &
# Cundall 2004): each ball has k_n = 2t E_c and a contact's is the two in series, k_n = t E_c,
# whatever the radii
CONVENTIONS = ("deformability", "pfc2d-3")


@dataclass(frozen=True)
class LinearContact:
    """Linear contacts between discs (PFC ``linear``): stiffness from ``emod`` by the
    ``convention`` (deformability method, or PFC2D 3.x's per-ball stiffness)."""

    emod: float  # Pa, E* (E_c in the pfc2d-3 convention)
    kratio: float  # kn/ks
    fric: float = 0.5
    convention: str = "deformability"

    def __post_init__(self) -> None:
        if self.convention not in CONVENTIONS:
            raise ValueError(
                f"contact convention = {self.convention!r} is not allowed: use one of {CONVENTIONS}"
            )
        finite_positive("contact emod", self.emod)
        finite_positive("contact kratio", self.kratio)
        fric = number("contact fric", self.fric, "a finite number >= 0")
        if not (math.isfinite(fric) and fric >= 0):
            raise ValueError(f"contact fric = {self.fric!r} is not allowed: it must be >= 0")
