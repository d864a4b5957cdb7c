"""Property heterogeneity: per-link scatter of strengths and stiffnesses.

Each bond or joint gets its micro-parameter times a factor drawn for it, with mean 1, so the rock
file's value stays the mean (Potyondy & Cundall 2004 draw their parallel-bond strengths as
157 ± 36 MPa: a normal factor of coefficient of variation 0.23). Two distributions:

- ``normal`` with coefficient of variation ``cv`` = sd/mean. A factor below 0 would be a
  strength or stiffness below 0; it is drawn again (a normal truncated at 0). ``cv`` is at most
  1/3, so at most Φ(−3) = 0.13 % of the draws are redrawn and the mean moves by less than 0.02 %;
  a larger cv makes negative values more than rare and is refused.
- ``weibull`` with shape ``modulus`` m ≥ 1 (below, the factors spread over decades) and scale
  1/Γ(1 + 1/m), so the mean is 1; its coefficient of variation is
  √(Γ(1 + 2/m)/Γ(1 + 1/m)² − 1) (0.23 at m = 5).

Strength scatter draws the tension and the cohesion of each link independently; stiffness scatter
draws one factor per link for both its normal and shear stiffness, so the k-ratio is kept. The
draws come from their own streams of the specimen seed (one per link family, mineral and
quantity), so a scatter changes no other random choice of the genesis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gbmpp.util.config import check_table
from gbmpp.util.validate import number

DISTRIBUTIONS = ("normal", "weibull")
MAX_NORMAL_CV = 1.0 / 3.0
# A weibull draw is E^(1/m) of a standard exponential E. Below m = 1 its coefficient of variation
# exceeds 1 (that of E itself) and the factors spread over decades: the largest of 10^6 is 95
# times the mean at m = 0.5, a stiffness that divides the timestep by 10, and below m ≈ 0.05 the
# smallest underflow to 0, a factor no link can take (Γ(1 + 1/m) overflows below 0.006).
# Measured Weibull moduli of rock strength lie well above 1.
MIN_WEIBULL_MODULUS = 1.0
# stream ids: family (1 parallel bond, 2 smooth joint), then quantity
FAMILY_STREAM = {"bond": 1, "joint": 2}
QUANTITY_STREAM = {"tension": 0, "cohesion": 1, "stiffness": 2}


@dataclass(frozen=True)
class Scatter:
    """A distribution of per-link factors with mean 1 (module docstring)."""

    distribution: str
    cv: float | None = None  # normal: sd/mean, in [0, 1/3]
    modulus: float | None = None  # weibull: shape m >= MIN_WEIBULL_MODULUS

    def __post_init__(self) -> None:
        if self.distribution not in DISTRIBUTIONS:
            raise ValueError(
                f"scatter distribution = {self.distribution!r} is not allowed: use one of "
                f"{DISTRIBUTIONS}"
            )
        if self.distribution == "normal":
            if self.modulus is not None or self.cv is None:
                raise ValueError("a normal scatter takes cv (sd/mean) and no modulus")
            cv = number("scatter cv", self.cv, f"a number in [0, {MAX_NORMAL_CV:.4g}]")
            if not (math.isfinite(cv) and 0.0 <= cv <= MAX_NORMAL_CV):
                raise ValueError(
                    f"scatter cv = {self.cv!r} is not allowed: it must lie in [0, 1/3] (above, "
                    "more than 0.13 % of the normal draws would be negative strengths or "
                    "stiffnesses; use a weibull scatter for wider spreads)"
                )
        else:
            if self.cv is not None or self.modulus is None:
                raise ValueError("a weibull scatter takes modulus (its shape m) and no cv")
            m = number("scatter modulus", self.modulus, f"a finite number >= {MIN_WEIBULL_MODULUS}")
            if not (math.isfinite(m) and m >= MIN_WEIBULL_MODULUS):
                raise ValueError(
                    f"scatter modulus = {self.modulus!r} is not allowed: it must be finite and "
                    f">= {MIN_WEIBULL_MODULUS} (below, the factors spread over decades, and "
                    "they underflow to 0 below about 0.05)"
                )

    @property
    def mean_cv(self) -> float:
        """The coefficient of variation of the factors (the truncation of a normal aside)."""
        if self.cv is not None:
            return float(self.cv)
        assert self.modulus is not None  # __post_init__: a weibull has one
        g1, g2 = math.gamma(1 + 1 / self.modulus), math.gamma(1 + 2 / self.modulus)
        return math.sqrt(g2 / g1**2 - 1.0)

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """(n,) factors, mean 1."""
        if self.cv is not None:
            out = 1.0 + self.cv * rng.standard_normal(n)
            bad = out <= 0.0
            while np.any(bad):  # truncate at 0: at most 0.13 % of draws, a few rounds
                out[bad] = 1.0 + self.cv * rng.standard_normal(int(bad.sum()))
                bad = out <= 0.0
            return out
        assert self.modulus is not None
        return rng.weibull(self.modulus, n) / math.gamma(1 + 1 / self.modulus)

    def to_dict(self) -> dict[str, Any]:
        extra = {"cv": self.cv} if self.cv is not None else {"modulus": self.modulus}
        return {"distribution": self.distribution} | extra

    @classmethod
    def from_dict(cls, data: Any, where: str) -> Scatter:
        table = check_table(data, ["distribution", "cv", "modulus"], where, ["distribution"])
        try:
            return cls(**table)
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None


@dataclass(frozen=True)
class LinkScatter:
    """The scatter of one link family's strengths and stiffnesses (None: every link alike)."""

    strength: Scatter | None = None
    stiffness: Scatter | None = None

    def __post_init__(self) -> None:
        for name in ("strength", "stiffness"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, Scatter):
                raise ValueError(f"scatter {name} = {value!r} is not allowed: give a gbmpp Scatter")

    @property
    def empty(self) -> bool:
        return self.strength is None and self.stiffness is None

    def factors(self, seed: int, family: str, group: int, n: int) -> dict[str, np.ndarray]:
        """(n,) factors for ``tension``, ``cohesion`` and ``stiffness`` of `n` links of `family`
        (``bond`` or ``joint``) in `group` (the mineral index; 0 for the joints), each from its
        own stream of `seed`; ones where there is no scatter."""
        out = {}
        for quantity, qid in QUANTITY_STREAM.items():
            scatter = self.stiffness if quantity == "stiffness" else self.strength
            if scatter is None:
                out[quantity] = np.ones(n)
            else:
                stream = [int(seed), FAMILY_STREAM[family], int(group), qid]
                out[quantity] = scatter.draw(np.random.default_rng(stream), n)
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            name: value.to_dict()
            for name in ("strength", "stiffness")
            if (value := getattr(self, name)) is not None
        }

    @classmethod
    def from_dict(cls, data: Any, where: str) -> LinkScatter:
        table = check_table(data, ["strength", "stiffness"], where)
        return cls(**{k: Scatter.from_dict(v, f"{where}.{k}") for k, v in table.items()})
