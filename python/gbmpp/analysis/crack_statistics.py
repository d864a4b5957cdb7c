"""What a report draws from a test's cracks: the cracking rate against the stress level before
the peak, and the crack orientations."""

from __future__ import annotations

import numpy as np


def crack_rate(
    strain: np.ndarray,
    stress: np.ndarray,
    cracks: np.ndarray,
    peak_index: int,
    bins: int = 20,
) -> tuple[np.ndarray, np.ndarray]:
    """The cracking rate before the peak, binned by the stress level σ/σ_peak.

    strain: (S,) the history's axial strain (1); stress: (S,) its stress, Pa; cracks: (S,) the
    crack count; peak_index: the peak's sample. Each interval between samples 0…peak_index goes
    to the bin of its mid stress over σ_peak (`bins` equal bins on [0, 1]); a bin's rate is its
    crack increments over its strain increments (cracks per unit strain, i.e. ΔN/Δε). Returns
    (bins,) bin centres and (bins,) rates, NaN for a bin no interval with a strain increment
    falls into."""
    strain, stress, cracks = (np.asarray(v, dtype=float) for v in (strain, stress, cracks))
    if not len(strain) == len(stress) == len(cracks):
        raise ValueError("strain, stress and cracks must be the same length")
    if not 0 <= peak_index < len(stress):
        raise ValueError(f"peak_index = {peak_index} is not a sample of {len(stress)}")
    if bins < 1:
        raise ValueError(f"bins = {bins} is not allowed: it must be at least 1")
    centres = (np.arange(bins) + 0.5) / bins
    peak = stress[peak_index]
    if peak_index == 0 or not peak > 0:
        return centres, np.full(bins, np.nan)
    sl = slice(0, peak_index + 1)
    d_strain = np.diff(strain[sl])
    d_cracks = np.diff(cracks[sl])
    level = 0.5 * (stress[sl][1:] + stress[sl][:-1]) / peak
    ok = np.isfinite(level) & np.isfinite(d_strain) & np.isfinite(d_cracks)  # NaN: no bin
    level, d_strain, d_cracks = level[ok], d_strain[ok], d_cracks[ok]
    k = np.clip((level * bins).astype(int), 0, bins - 1)
    strain_sum = np.bincount(k, weights=d_strain, minlength=bins)
    crack_sum = np.bincount(k, weights=d_cracks, minlength=bins)
    rate = np.divide(crack_sum, strain_sum, out=np.full(bins, np.nan), where=strain_sum > 0)
    return centres, rate


def orientation_counts(angle: np.ndarray, bins: int = 18) -> tuple[np.ndarray, np.ndarray]:
    """Crack lines per direction: (bins + 1,) bin edges on [0, π) rad and (bins,) counts.

    angle: (C,) the crack log's `angle` (the crack line's direction from the x axis, rad); a
    direction is a line, so θ and θ + π are one (taken modulo π)."""
    if bins < 1:
        raise ValueError(f"bins = {bins} is not allowed: it must be at least 1")
    edges = np.linspace(0.0, np.pi, bins + 1)
    counts, _ = np.histogram(np.mod(np.asarray(angle, dtype=float), np.pi), bins=edges)
    return edges, counts
