"""Elastic constants and crack thresholds from a compression history (Martin & Chandler 1994,
Nicksiar & Martin 2012; docs/theory.md gives the definitions in full). Sign convention:
compression positive, so lateral extension is a negative lateral strain and dilation lowers the
volumetric strain. 2D: the
volumetric strain is ε_v = ε_a + ε_l and the elastic one ε_v,el = (1 − ν)(σ1 + σ3)/E, so at
constant σ3 its increment is (1 − ν)Δσ1/E.

Every method's value is reported under its name:

- ``E`` — tangent of σ1–ε_a at 50 % of peak (least squares over ±5 % of peak, before peak);
  ``nu`` = −dε_l/dε_a over the same window.
- ``ci_crack_onset`` — σ1 at the first crack; ``ci_crack_fraction`` — σ1 where the crack count
  first reaches a fraction (default 1 %) of the count at peak.
- ``ci_lsr`` — lateral strain response (Nicksiar & Martin 2012): the chord from the origin to
  the point at the laboratory's σcd (``cd_axisymmetric``) on σ1–ε_l; CI at the largest
  lateral-strain departure from it. ``ci_lsr_area`` draws the chord to the 2D ``cd_volumetric``
  instead (an earlier default; docs/theory.md).
- ``ci_cvs`` — crack volumetric strain (Martin & Chandler 1994): ε_v,crack = ε_v − ε_v,el; CI
  at the end of its flat portion, where it first departs from its level (the mean over 5–15 %
  of peak, past the platens' seating transient) by more than a fraction (default 2 %) of its
  largest departure before peak, searched from 15 % of peak.
- ``cd_volumetric`` — σ1 at the reversal of ε_v (its maximum before peak; the peak itself when
  ε_v rises to the end, as in most 2D UCS runs).
- ``cd_axisymmetric`` — the same reversal of the lab's volumetric strain ε_a + 2ε_l, the 2D
  lateral strain read as the radial strain of a cylinder (docs/theory.md). The 2D area strain
  ε_a + ε_l turns only when the lateral tangent ratio −dε_l/dε_a reaches 1, the lab's volume
  when it reaches 0.5, so the 2D σcd is not the lab's σcd: compare lab targets with this one.

LSR and CVS return NaN when the departure they look for stays below 1e-3 of the axial strain at
peak (an elastic curve has none); the strain bands are taken on the deviator σ1 − σ3. ``E`` and
``nu`` are NaN when the axial strain does not vary over the window (no slope to fit), and CVS is
NaN then or when E is not > 0. Every returned value is finite or NaN.

Bad input raises ValueError naming the argument: arrays that are not 1-D numbers of one length
>= 5, non-finite entries (a NaN or inf in a history is a failed run, not data), a deviator that
never rises above 0 (nothing was loaded), a non-finite or negative confinement, fractions
outside (0, 1).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

NOISE_FLOOR = 1e-3  # × the axial strain at peak: smaller departures are round-off


@dataclass(frozen=True)
class Thresholds:
    peak_stress: float  # Pa
    peak_index: int
    E: float  # Pa
    nu: float
    ci_crack_onset: float  # Pa (nan without cracks)
    ci_crack_fraction: float
    ci_lsr: float
    ci_cvs: float
    cd_volumetric: float
    cd_axisymmetric: float  # Pa
    ci_lsr_area: float  # Pa, LSR with the chord to cd_volumetric

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


def _window(
    stress: np.ndarray, peak: int, at: float, half_width: float, minimum: int = 3
) -> np.ndarray:
    """Indices before peak with stress within (at ± half_width)·peak; widened to the nearest
    `minimum` points when the sampling is coarse."""
    pre = stress[: peak + 1]
    target = at * stress[peak]
    sel = np.flatnonzero(np.abs(pre - target) <= half_width * stress[peak])
    if len(sel) < minimum:
        sel = np.sort(np.argsort(np.abs(pre - target))[:minimum])
    return sel


def _slope(x: np.ndarray, y: np.ndarray) -> float:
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
    slope = float(np.dot(du, dv)) / den * (sy / sx)
    return slope if np.isfinite(slope) else float("nan")


def _history(name: str, values: object) -> np.ndarray:
    """One history column as a 1-D float array, or a ValueError naming it."""
    try:
        arr = np.asarray(values)
        # complex would lose its imaginary part with only a warning; strings would be parsed
        if arr.dtype.kind in "cmMSUV":
            raise TypeError(f"dtype {arr.dtype}")
        arr = arr.astype(float)
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"{name} must hold real numbers: {err}") from None
    if arr.ndim != 1:
        raise ValueError(f"{name} must be 1-D (one value per sample), got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if len(bad):
        raise ValueError(
            f"{name}[{bad[0]}] = {arr[bad[0]]} is not allowed: history values must "
            f"be finite ({len(bad)} of {len(arr)} are not)"
        )
    return arr


def _real(value: object) -> float:
    """A real number as a float; NaN for anything else (bools, strings, too-large integers)."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.number):
        return float("nan")
    try:
        return float(value)
    except (TypeError, OverflowError):  # complex, or an integer beyond the float range
        return float("nan")


def _parameter(name: str, value: float, lo: float, hi: float, hi_open: bool) -> float:
    x = _real(value)
    if not (np.isfinite(x) and lo < x and (x < hi if hi_open else x <= hi)):
        raise ValueError(
            f"{name} = {value!r} is not allowed: it must lie in ({lo:g}, {hi:g}"
            f"{')' if hi_open else ']'}"
        )
    return x


def _first_crossing(values: np.ndarray, level: float) -> int | None:
    hit = np.flatnonzero(values >= level)
    return int(hit[0]) if len(hit) else None


def analyse_compression(
    axial_strain: np.ndarray,
    lateral_strain: np.ndarray,
    axial_stress: np.ndarray,
    cracks: np.ndarray,
    *,
    confinement: float = 0.0,
    crack_fraction: float = 0.01,
    cvs_fraction: float = 0.02,
) -> Thresholds:
    """Thresholds of a uniaxial (confinement 0) or biaxial compression history; arrays (n,) in
    order of loading. σ1 is `axial_stress`; the deviator σ1 − σ3 is used for E and ν."""
    ea = _history("axial_strain", axial_strain)
    el = _history("lateral_strain", lateral_strain)
    s1 = _history("axial_stress", axial_stress)
    nc = _history("cracks", cracks)
    n = len(s1)
    if not (len(ea) == len(el) == len(nc) == n) or n < 5:
        raise ValueError(
            f"history arrays must have one equal length >= 5, got {len(ea)}, "
            f"{len(el)}, {n}, {len(nc)}"
        )
    sigma3 = _real(confinement)
    if not (np.isfinite(sigma3) and sigma3 >= 0):
        raise ValueError(
            f"confinement = {confinement!r} is not allowed: it must be a finite stress >= 0 Pa"
        )
    crack_fraction = _parameter("crack_fraction", crack_fraction, 0.0, 1.0, hi_open=False)
    cvs_fraction = _parameter("cvs_fraction", cvs_fraction, 0.0, 1.0, hi_open=True)
    # huge (unphysical) magnitudes may overflow below: such values come out NaN, without warnings
    with np.errstate(all="ignore"):
        return _analyse(ea, el, s1, nc, sigma3, crack_fraction, cvs_fraction)


def _analyse(
    ea: np.ndarray,
    el: np.ndarray,
    s1: np.ndarray,
    nc: np.ndarray,
    confinement: float,
    crack_fraction: float,
    cvs_fraction: float,
) -> Thresholds:
    dev = s1 - confinement
    peak = int(np.argmax(s1))
    if not dev[peak] > 0:
        raise ValueError(
            f"axial_stress peaks at {s1[peak] + 0.0:.6g} Pa (index {peak}), not "
            f"above the confinement {confinement:.6g} Pa: the history holds no "
            "loading"
        )
    sel = _window(dev, peak, 0.5, 0.05)
    e_mod = _slope(ea[sel], dev[sel])
    nu = -_slope(ea[sel], el[sel])

    # crack damage: volumetric strain reversal before peak
    ev = ea + el
    cd_i = int(np.argmax(ev[: peak + 1]))
    cd = float(s1[cd_i])
    cd_axi_i = int(np.argmax((ev + el)[: peak + 1]))  # ε_a + 2ε_l
    cd_axi = float(s1[cd_axi_i])

    # crack counts
    onset_i = _first_crossing(nc[: peak + 1], 0.5)
    frac_i = _first_crossing(nc[: peak + 1], max(crack_fraction * nc[peak], 0.5))
    ci_onset = float(s1[onset_i]) if onset_i is not None else float("nan")
    ci_frac = float(s1[frac_i]) if frac_i is not None else float("nan")

    # a departure below this strain is round-off, not cracking: no threshold then
    floor = NOISE_FLOOR * max(abs(ea[peak] - ea[0]), 1e-300)

    # lateral strain response: departure from the chord origin → (ε_l(cd), σcd); the lab's
    # chord ends at its own σcd, the reversal of ε_a + 2ε_l
    ci_lsr = _lsr(el, dev, s1, cd_axi_i, floor)
    ci_lsr_area = _lsr(el, dev, s1, cd_i, floor)

    # crack volumetric strain
    # strains count from the start of axial loading, at constant σ3: Δε_v,el = (1 − ν)Δσ1/E
    ci_cvs = float("nan")
    if np.isfinite(nu) and e_mod > 0:  # the elastic strain needs a modulus
        crack = (ev - ev[0]) - (1.0 - nu) * (s1 - s1[0]) / e_mod
        # the flat portion's level from 5–15 % of peak (the start of loading carries the platens'
        # seating transient), searched from 15 % of peak on
        pre_s, pre = dev[: peak + 1], crack[: peak + 1]  # bands on the deviator (biaxial: σ1 − σ3)
        base_band = (pre_s >= 0.05 * dev[peak]) & (pre_s <= 0.15 * dev[peak])
        base = float(np.mean(pre[base_band])) if np.any(base_band) else 0.0
        search = pre_s >= 0.15 * dev[peak]
        depart = np.abs(pre - base) * search
        if np.all(np.isfinite(depart)) and np.max(depart) > floor:
            out = np.flatnonzero(depart > cvs_fraction * np.max(depart))
            ci_cvs = float(s1[out[0]])
    return Thresholds(
        float(s1[peak]), peak, e_mod, nu, ci_onset, ci_frac, ci_lsr, ci_cvs, cd, cd_axi, ci_lsr_area
    )


def _lsr(el: np.ndarray, dev: np.ndarray, s1: np.ndarray, cd_i: int, floor: float) -> float:
    """σ1 at the largest departure of ε_l from the chord origin → (ε_l, σ) at index cd_i; NaN
    when the chord has no two distinct ends or the departure stays below `floor`."""
    if not (cd_i > 0 and dev[cd_i] > 0 and dev[cd_i] != dev[0]):
        return float("nan")
    ref = el[0] + (el[cd_i] - el[0]) * (dev[: cd_i + 1] - dev[0]) / (dev[cd_i] - dev[0])
    gap = np.abs(ref - el[: cd_i + 1])
    if not (np.all(np.isfinite(gap)) and np.max(gap) > floor):
        return float("nan")
    return float(s1[int(np.argmax(gap))])
