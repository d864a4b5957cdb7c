"""Grain-size heterogeneity of a mineral mixture (DESIGN.md, ../shared/reference/science.md §1).

Notation: minerals i with area fractions φᵢ, mean grain sizes d̄ᵢ and standard deviations sᵢ
(equivalent diameters, m). In 2D the number fraction of mineral i is pᵢ = (φᵢ/d̄ᵢ²)/Σⱼ(φⱼ/d̄ⱼ²).

- rock mean grain size (number-weighted): d̄ = Σpᵢd̄ᵢ = Σ(φᵢ/d̄ᵢ)/Σ(φᵢ/d̄ᵢ²);
- gbmpp's index H = s/d̄, the coefficient of variation of the whole grain population, with
  s² = Σpᵢ[sᵢ² + (d̄ᵢ − d̄)²] (law of total variance): it moves with within-mineral spread even
  when all mineral means are equal;
- alternatives: H_m = Σφᵢ|d̄ᵢ − d̄|/d̄ (between minerals only), H_R = (d_max − d_min)/d̄.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def _arrays(*cols: Sequence[float]) -> list[np.ndarray]:
    out = [np.asarray(c, dtype=float) for c in cols]
    n = len(out[0])
    for name, c in zip(("fractions", "means", "sds"), out, strict=False):
        if c.shape != (n,):
            raise ValueError(f"{name} must have one value per mineral ({n}), got {c.shape}")
    return out


def mean_grain_size(fractions: Sequence[float], means: Sequence[float]) -> float:
    """d̄ = Σ(φᵢ/d̄ᵢ)/Σ(φᵢ/d̄ᵢ²), m."""
    phi, d = _arrays(fractions, means)
    return float(np.sum(phi / d) / np.sum(phi / d**2))


def heterogeneity(fractions: Sequence[float], means: Sequence[float], sds: Sequence[float],
                  d_min: float, d_max: float) -> dict[str, float]:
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


def design_heterogeneity(rock) -> dict[str, float]:
    """H of the rock's mineral table (the requested distributions)."""
    ms = rock.minerals
    return heterogeneity([m.fraction for m in ms], [m.grain_size.mean for m in ms],
                         [m.grain_size.sd for m in ms], min(m.grain_size.d_min for m in ms),
                         max(m.grain_size.d_max for m in ms))


def realised_heterogeneity(diameters: np.ndarray, minerals: np.ndarray, fractions: np.ndarray,
                           n_minerals: int) -> dict[str, float]:
    """H measured on generated grains: `diameters` (G,) equivalent diameters of the grains used
    for sizes (the unclipped ones), `minerals` (G,) their mineral ids, `fractions` (M,) the
    realised area fractions. Also ``H_direct`` = std/mean over the grains themselves."""
    means = np.zeros(n_minerals)
    sds = np.zeros(n_minerals)
    for k in range(n_minerals):
        dk = diameters[minerals == k]
        if len(dk) == 0:
            raise ValueError(f"mineral {k} has no complete grain in the specimen: it is too small "
                             "for its grain size")
        means[k], sds[k] = dk.mean(), dk.std()
    out = heterogeneity(fractions, means, sds, float(diameters.min()), float(diameters.max()))
    out["H_direct"] = float(diameters.std() / diameters.mean())
    out["mean_grain_size_direct_m"] = float(diameters.mean())
    return out
