"""Elastic constants and crack thresholds from a compression history
(../shared/reference/science.md §4). Sign convention: compression positive, so lateral
extension is a negative lateral strain and dilation lowers the volumetric strain. 2D: the
volumetric strain is ε_v = ε_a + ε_l and the elastic one ε_v,el = (1 − ν)(σ1 + σ3)/E, so at
constant σ3 its increment is (1 − ν)Δσ1/E.

Every method's value is reported under its name:

- ``E`` — tangent of σ1–ε_a at 50 % of peak (least squares over ±5 % of peak, before peak);
  ``nu`` = −dε_l/dε_a over the same window.
- ``ci_crack_onset`` — σ1 at the first crack; ``ci_crack_fraction`` — σ1 where the crack count
  first reaches a fraction (default 1 %) of the count at peak.
- ``ci_lsr`` — lateral strain response (Nicksiar & Martin 2012): the chord from the origin to
  the point at σcd on σ1–ε_l; CI at the largest lateral-strain departure from it.
- ``ci_cvs`` — crack volumetric strain (Martin & Chandler 1994): ε_v,crack = ε_v − ε_v,el; CI
  at the end of its flat portion, where it first departs from its level (the mean over 5–15 %
  of peak, past the platens' seating transient) by more than a fraction (default 2 %) of its
  largest departure before peak, searched from 15 % of peak.
- ``cd_volumetric`` — σ1 at the reversal of ε_v (its maximum before peak; the peak itself when
  ε_v rises to the end, as in most 2D UCS runs).

LSR and CVS return NaN when the departure they look for stays below 1e-3 of the axial strain at
peak (an elastic curve has none); the strain bands are taken on the deviator σ1 − σ3.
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

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


def _window(stress: np.ndarray, peak: int, at: float, half_width: float, minimum: int = 3
            ) -> np.ndarray:
    """Indices before peak with stress within (at ± half_width)·peak; widened to the nearest
    `minimum` points when the sampling is coarse."""
    pre = stress[: peak + 1]
    target = at * stress[peak]
    sel = np.flatnonzero(np.abs(pre - target) <= half_width * stress[peak])
    if len(sel) < minimum:
        sel = np.sort(np.argsort(np.abs(pre - target))[:minimum])
    return sel


def _first_crossing(values: np.ndarray, level: float) -> int | None:
    hit = np.flatnonzero(values >= level)
    return int(hit[0]) if len(hit) else None


def analyse_compression(axial_strain: np.ndarray, lateral_strain: np.ndarray,
                        axial_stress: np.ndarray, cracks: np.ndarray, *,
                        confinement: float = 0.0, crack_fraction: float = 0.01,
                        cvs_fraction: float = 0.02) -> Thresholds:
    """Thresholds of a uniaxial (confinement 0) or biaxial compression history; arrays (n,) in
    order of loading. σ1 is `axial_stress`; the deviator σ1 − σ3 is used for E and ν."""
    ea = np.asarray(axial_strain, dtype=float)
    el = np.asarray(lateral_strain, dtype=float)
    s1 = np.asarray(axial_stress, dtype=float)
    nc = np.asarray(cracks, dtype=float)
    n = len(s1)
    if not (len(ea) == len(el) == len(nc) == n) or n < 5:
        raise ValueError(f"history arrays must have one equal length >= 5, got {len(ea)}, "
                         f"{len(el)}, {n}, {len(nc)}")
    dev = s1 - confinement
    peak = int(np.argmax(s1))
    sel = _window(dev, peak, 0.5, 0.05)
    e_mod = float(np.polyfit(ea[sel], dev[sel], 1)[0])
    nu = float(-np.polyfit(ea[sel], el[sel], 1)[0])

    # crack damage: volumetric strain reversal before peak
    ev = ea + el
    cd_i = int(np.argmax(ev[: peak + 1]))
    cd = float(s1[cd_i])

    # crack counts
    onset_i = _first_crossing(nc[: peak + 1], 0.5)
    frac_i = _first_crossing(nc[: peak + 1], max(crack_fraction * nc[peak], 0.5))
    ci_onset = float(s1[onset_i]) if onset_i is not None else float("nan")
    ci_frac = float(s1[frac_i]) if frac_i is not None else float("nan")

    # a departure below this strain is round-off, not cracking: no threshold then
    floor = NOISE_FLOOR * max(abs(ea[peak] - ea[0]), 1e-300)

    # lateral strain response: departure from the chord origin → (ε_l(cd), σcd)
    ci_lsr = float("nan")
    if cd_i > 0 and dev[cd_i] > 0:
        ref = el[0] + (el[cd_i] - el[0]) * (dev[: cd_i + 1] - dev[0]) / (dev[cd_i] - dev[0])
        gap = np.abs(ref - el[: cd_i + 1])
        if np.max(gap) > floor:
            ci_lsr = float(s1[int(np.argmax(gap))])

    # crack volumetric strain
    # strains count from the start of axial loading, at constant σ3: Δε_v,el = (1 − ν)Δσ1/E
    crack = (ev - ev[0]) - (1.0 - nu) * (s1 - s1[0]) / e_mod
    # the flat portion's level from 5–15 % of peak (the start of loading carries the platens'
    # seating transient), searched from 15 % of peak on
    pre_s, pre = dev[: peak + 1], crack[: peak + 1]  # bands on the deviator (biaxial: σ1 − σ3)
    base_band = (pre_s >= 0.05 * dev[peak]) & (pre_s <= 0.15 * dev[peak])
    base = float(np.mean(pre[base_band])) if np.any(base_band) else 0.0
    search = pre_s >= 0.15 * dev[peak]
    depart = np.abs(pre - base) * search
    if np.max(depart) > floor:
        out = np.flatnonzero(depart > cvs_fraction * np.max(depart))
        ci_cvs = float(s1[out[0]])
    else:
        ci_cvs = float("nan")
    return Thresholds(float(s1[peak]), peak, e_mod, nu, ci_onset, ci_frac, ci_lsr, ci_cvs, cd)
