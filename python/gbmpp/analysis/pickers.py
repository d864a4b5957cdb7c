"""One function per threshold definition of docs/thresholds.md, on validated histories.

Every array is 1-D float of one length n, in order of loading, compression positive:
``q`` the deviator σ1 − σ3 (Pa), ``s1`` the axial stress σ1 (Pa), ``ea``/``el`` the axial and
lateral strain (1), ``ev`` a volumetric strain (1); ``peak`` is the index of the peak of σ1.
Thresholds are read as σ1 at a sample; a definition that finds nothing returns NaN.
"""

from __future__ import annotations

import numpy as np

# × the deviator at peak: below it the platens seat on the specimen's rough ends, a transient
# that is not the material's response (Martin & Chandler 1994 skip crack closure the same way)
SEATING = 0.05
# × the deviator at peak: the top of the elastic window when cracking starts later than this,
# the ISRM reference level for the tangent modulus
ELASTIC_CAP = 0.5
# the ISRM tangent: least squares over (0.5 ± 0.05) × peak
TANGENT_AT, TANGENT_HALF_WIDTH = 0.5, 0.05
# a strain departure this many standard deviations of the elastic fit's residual is not noise
# (a Gaussian residual passes 3σ on 0.13 % of samples, and the pick also needs the departure to
# last to the peak)
NOISE_SIGMAS = 3.0
# × the axial strain at peak: a lateral-strain departure below it is round-off, not cracking
ROUND_OFF = 1e-3
MIN_SAMPLES = 3  # a least-squares line through fewer points says nothing about its scatter


def slope(x: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope dy/dx, NaN when x does not vary or the slope overflows (np.polyfit
    warns, RankWarning, and can return garbage there)."""
    sx, sy = float(np.max(np.abs(x))), float(np.max(np.abs(y)))
    if sx == 0.0:
        return float("nan")
    if sy == 0.0:
        return 0.0
    u, v = x / sx, y / sy  # scaled to [-1, 1]: no overflow in the sums of squares
    du, dv = u - u.mean(), v - v.mean()
    den = float(np.dot(du, du))
    if den == 0.0:
        return float("nan")
    result = float(np.dot(du, dv)) / den * (sy / sx)
    return result if np.isfinite(result) else float("nan")


def first_crossing(values: np.ndarray, level: float) -> int | None:
    """The first index where `values` reaches `level`, None when it never does."""
    hit = np.flatnonzero(values >= level)
    return int(hit[0]) if len(hit) else None


def tangent_window(q: np.ndarray, peak: int) -> np.ndarray:
    """Indices up to the peak with q within (0.5 ± 0.05)·q_peak; the nearest MIN_SAMPLES points
    to 0.5·q_peak when the sampling is coarser than that band."""
    pre = q[: peak + 1]
    target = TANGENT_AT * q[peak]
    sel = np.flatnonzero(np.abs(pre - target) <= TANGENT_HALF_WIDTH * q[peak])
    if len(sel) < MIN_SAMPLES:
        sel = np.sort(np.argsort(np.abs(pre - target))[:MIN_SAMPLES])
    return sel


def elastic_window(q: np.ndarray, peak: int, onset: int | None) -> np.ndarray:
    """The crack-free part: indices before the crack-count onset `onset` (None: no cracks) and
    up to the peak, with SEATING·q_peak <= q <= ELASTIC_CAP·q_peak. Empty when fewer than
    MIN_SAMPLES qualify (cracking began during seating, or the sampling is too coarse)."""
    end = peak + 1 if onset is None else min(onset, peak + 1)
    idx = np.arange(end)
    pre = q[:end]
    sel = idx[(pre >= SEATING * q[peak]) & (pre <= ELASTIC_CAP * q[peak])]
    return sel if len(sel) >= MIN_SAMPLES else sel[:0]


def elastic_constants(
    ea: np.ndarray, el: np.ndarray, q: np.ndarray, window: np.ndarray
) -> tuple[float, float]:
    """E = dq/dε_a and ν = −dε_l/dε_a, least squares over `window`; NaN for an empty window.
    The stress is the regressand: the axial strain is set by the platens, the stress carries
    the elastic waves, so the noise is in q and the fit of q on ε_a is unbiased."""
    if len(window) < MIN_SAMPLES:
        return float("nan"), float("nan")
    return slope(ea[window], q[window]), -slope(ea[window], el[window])


def crack_strain(
    ev: np.ndarray, q: np.ndarray, compliance: float, window: np.ndarray
) -> np.ndarray:
    """ε_v − ε_v,el: the volumetric strain less its elastic part a + compliance·q, with the
    offset a the mean over the crack-free `window` (it absorbs the seating strain). Compression
    positive: a dilating crack strain is negative."""
    elastic = compliance * q
    return ev - elastic - float(np.mean(ev[window] - elastic[window]))


def crack_strain_onset(
    s1: np.ndarray,
    q: np.ndarray,
    crack: np.ndarray,
    window: np.ndarray,
    peak: int,
    tolerance: float,
) -> float:
    """σ1 where the dilatant crack strain −`crack` rises above the larger of `tolerance` and
    NOISE_SIGMAS × its rms over `window`, and stays above it to the peak: the first sample of
    the last run above that level that ends at the peak, searched from SEATING·q_peak. NaN
    when the crack strain at the peak is within that level (no sustained dilation), or when
    the window is empty. A compactive drift is not crack initiation (it is either crack
    closure or an elastic constant that is off), so only dilation counts."""
    if len(window) < MIN_SAMPLES:
        return float("nan")
    noise = NOISE_SIGMAS * float(np.sqrt(np.mean(crack[window] ** 2)))
    level = max(tolerance, noise)
    if not (np.isfinite(level) and level > 0):
        return float("nan")
    above = -crack[: peak + 1] > level
    if not above[peak]:
        return float("nan")
    below = np.flatnonzero(~above)
    start = int(below[-1]) + 1 if len(below) else 0
    searched = first_crossing(q[: peak + 1], SEATING * q[peak])
    return float(s1[max(start, searched if searched is not None else 0)])


def reversal(ev: np.ndarray, peak: int) -> int:
    """Index of the volumetric strain's maximum up to the peak (the peak itself when ε_v rises
    to the end)."""
    return int(np.argmax(ev[: peak + 1]))


def lateral_strain_response(
    el: np.ndarray, q: np.ndarray, s1: np.ndarray, end: int, floor: float
) -> float:
    """Nicksiar & Martin (2012): σ1 at the largest departure of ε_l from the chord from the
    first sample to (ε_l, q) at index `end`; NaN when the chord has no two distinct ends or
    the departure stays below `floor`."""
    if not (end > 0 and q[end] > 0 and q[end] != q[0]):
        return float("nan")
    ref = el[0] + (el[end] - el[0]) * (q[: end + 1] - q[0]) / (q[end] - q[0])
    gap = np.abs(ref - el[: end + 1])
    if not (np.all(np.isfinite(gap)) and np.max(gap) > floor):
        return float("nan")
    return float(s1[int(np.argmax(gap))])
