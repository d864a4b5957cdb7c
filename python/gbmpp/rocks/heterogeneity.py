"""Heterogeneity of a rock: the grain-size index of a mineral mixture (docs/theory.md,
"Heterogeneity index"), and property heterogeneity at one level (`with_scatter`).

Notation: minerals i with area fractions φᵢ, mean grain sizes d̄ᵢ and standard deviations sᵢ
(equivalent diameters, m). In 2D the number fraction of mineral i is pᵢ = (φᵢ/d̄ᵢ²)/Σⱼ(φⱼ/d̄ⱼ²).

- rock mean grain size (number-weighted): d̄ = Σpᵢd̄ᵢ = Σ(φᵢ/d̄ᵢ)/Σ(φᵢ/d̄ᵢ²);
- gbmpp's index H = s/d̄, the coefficient of variation of the whole grain population, with
  s² = Σpᵢ[sᵢ² + (d̄ᵢ − d̄)²] (law of total variance): it moves with within-mineral spread even
  when all mineral means are equal;
- alternatives: H_m = Σφᵢ|d̄ᵢ − d̄|/d̄ (between minerals only), H_R = (d_max − d_min)/d̄.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from gbmpp.rocks.model import GrainSize, Rock
from gbmpp.rocks.scatter import LinkScatter

ArrayLike1D = Sequence[float] | np.ndarray  # (M,) one value per mineral


def _arrays(*cols: ArrayLike1D) -> list[np.ndarray]:
    out = [np.asarray(c, dtype=float) for c in cols]
    n = len(out[0])
    for name, c in zip(("fractions", "means", "sds"), out, strict=False):
        if c.shape != (n,):
            raise ValueError(f"{name} must have one value per mineral ({n}), got {c.shape}")
    return out


def mean_grain_size(fractions: ArrayLike1D, means: ArrayLike1D) -> float:
    """d̄ = Σ(φᵢ/d̄ᵢ)/Σ(φᵢ/d̄ᵢ²), m."""
    phi, d = _arrays(fractions, means)
    return float(np.sum(phi / d) / np.sum(phi / d**2))


def heterogeneity(
    fractions: ArrayLike1D,
    means: ArrayLike1D,
    sds: ArrayLike1D,
    d_min: float,
    d_max: float,
) -> dict[str, float]:
    """H, H_m, H_R and d̄ of a mixture; d_min, d_max: the smallest and largest grain sizes."""
    phi, d, s = _arrays(fractions, means, sds)
    p = (phi / d**2) / np.sum(phi / d**2)
    mean = float(np.sum(p * d))
    var = float(np.sum(p * (s**2 + (d - mean) ** 2)))
    return {
        "mean_grain_size_m": mean,
        "H": float(np.sqrt(var) / mean),
        "H_m": float(np.sum(phi * np.abs(d - mean)) / mean),
        "H_R": float((d_max - d_min) / mean),
    }


def design_heterogeneity(rock: Rock) -> dict[str, float]:
    """H of the rock's mineral table (the requested distributions)."""
    ms = rock.minerals
    return heterogeneity(
        [m.fraction for m in ms],
        [m.grain_size.mean for m in ms],
        [m.grain_size.sd for m in ms],
        min(m.grain_size.d_min for m in ms),
        max(m.grain_size.d_max for m in ms),
    )


def realised_heterogeneity(
    diameters: np.ndarray, minerals: np.ndarray, fractions: np.ndarray, n_minerals: int
) -> dict[str, float]:
    """H measured on generated grains: `diameters` (G,) equivalent diameters of the grains used
    for sizes (the unclipped ones), `minerals` (G,) their mineral ids, `fractions` (M,) the
    realised area fractions. Also ``H_direct`` = std/mean over the grains themselves."""
    means = np.zeros(n_minerals)
    sds = np.zeros(n_minerals)
    for k in range(n_minerals):
        dk = diameters[minerals == k]
        if len(dk) == 0:
            raise ValueError(
                f"mineral {k} has no complete grain in the specimen: it is too small "
                "for its grain size"
            )
        means[k], sds[k] = dk.mean(), dk.std()
    out = heterogeneity(fractions, means, sds, float(diameters.min()), float(diameters.max()))
    out["H_direct"] = float(diameters.std() / diameters.mean())
    out["mean_grain_size_direct_m"] = float(diameters.mean())
    return out


def grain_size_level(rock: Rock, contrast: float, spread: float, mean: float | None = None) -> Rock:
    """The rock with its minerals' grain sizes re-drawn at one heterogeneity level, the rock
    mean grain size d̄ held (the base rock's unless `mean` is given, m):

    - contrast c ≥ 0 scales the between-mineral differences of the means, in logarithms:
      d̄ᵢ = k·d̄·(d̄ᵢ⁰/d̄)^c with k set so that the mixture's d̄ is the one held (c = 0: every
      mineral mean equal to d̄; c = 1: the base rock's ratios);
    - spread h in [0, 1) is each mineral's relative half-width: uniform on d̄ᵢ(1 ± h)
      (h = 0: one size per mineral).

    The area fractions, densities and micro-parameters stay. Raises ValueError when a mean
    falls below the rock's smallest allowed grain (one disc diameter)."""
    if not (math.isfinite(contrast) and contrast >= 0):
        raise ValueError(f"contrast = {contrast!r} is not allowed: it must be a finite number >= 0")
    if not (math.isfinite(spread) and 0 <= spread < 1):
        raise ValueError(f"spread = {spread!r} is not allowed: it must lie in [0, 1)")
    if mean is not None and not (math.isfinite(mean) and mean > 0):
        raise ValueError(f"mean = {mean!r} is not allowed: it must be a finite length > 0 m")
    phi = [m.fraction for m in rock.minerals]
    base = np.array([m.grain_size.mean for m in rock.minerals])
    d_bar = mean_grain_size(phi, base) if mean is None else float(mean)
    means = d_bar * (base / mean_grain_size(phi, base)) ** contrast
    means *= d_bar / mean_grain_size(phi, means)  # d̄ is homogeneous of degree 1 in the means
    minerals = tuple(
        dataclasses.replace(
            m, grain_size=GrainSize(float(mu) * (1 - spread), float(mu) * (1 + spread))
        )
        for m, mu in zip(rock.minerals, means, strict=True)
    )
    return dataclasses.replace(rock, minerals=minerals)


def with_scatter(rock: Rock, scatter: LinkScatter) -> Rock:
    """`rock` with the same property scatter on every mineral's bonds and on the grain-boundary
    joints (the seed paper's property heterogeneity, at one level)."""
    if not isinstance(scatter, LinkScatter):
        raise ValueError(f"scatter = {scatter!r} is not allowed: give a gbmpp LinkScatter")
    minerals = tuple(dataclasses.replace(m, scatter=scatter) for m in rock.minerals)
    return dataclasses.replace(rock, minerals=minerals, joint_scatter=scatter)
