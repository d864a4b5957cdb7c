"""Elastic constants and crack thresholds of a compression history, by the definitions that
docs/thresholds.md fixes (equations, sources, the biases each definition has by construction).

Compression is positive, so lateral extension is a negative lateral strain and dilation lowers
a volumetric strain. The model is 2D: discs of a fixed thickness t, read as plane stress, so its
own volumetric strain is the area strain ε_a + ε_l, elastic (1 − ν)(σ1 + σ3)/E. Each quantity
has one primary definition, in the summary as ``youngs_modulus_pa``, ``poisson_ratio``,
``crack_initiation_pa`` and ``crack_damage_pa``, and named alternates (``THRESHOLDS``):

- ``E``, ``nu`` (primary): least squares over the elastic window, the crack-free part of the
  loading from 5 % of the peak deviator (past the platens' seating) to the last sample before
  the crack count reaches `crack_fraction` of its value at the peak, at most to 50 % of peak.
  ``E_tangent50``, ``nu_tangent50``: the ISRM tangent over (50 ± 5) % of peak.
- ``ci_cvs_volumetric`` (primary σci): the crack area strain ε_A − ε_A,el, with the elastic part
  from ``E`` and ``nu``, departs into dilation by more than `cvs_fraction` of the elastic area
  strain at peak (or 3 × its rms in the elastic window, if larger) and stays there to the peak.
  ``ci_cvs_axisymmetric``: the same on the lab's formula ε_a + 2ε_l, elastic (1 − 2ν)q/E.
- ``ci_lsr_volumetric``, ``ci_lsr_axisymmetric``: the lateral strain response (Nicksiar &
  Martin 2012), the largest departure of ε_l from the chord to the point at ``cd_volumetric``
  or ``cd_axisymmetric``.
- ``ci_crack_onset``: the first crack; ``ci_crack_fraction``: `crack_fraction` of the cracks at
  peak (the onset of cracking).
- ``cd_volumetric`` (primary σcd): the reversal of ε_a + ε_l (its maximum before peak; the peak
  itself when it rises to the end); ``cd_axisymmetric``: the reversal of ε_a + 2ε_l.

Stresses are σ1 at the picked sample; the strain bands are taken on the deviator σ1 − σ3, at the
constant σ3 of a biaxial test. A definition that finds nothing gives NaN (an elastic curve has no
crack initiation; a window with under 3 samples gives no E); every value is finite or NaN.

Bad input raises ValueError naming the argument: arrays that are not 1-D numbers of one length
>= 5, non-finite entries (a NaN or inf in a history is a failed run, not data), a deviator that
never rises above 0 (nothing was loaded), a non-finite or negative confinement, fractions
outside (0, 1).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from gbmpp.analysis import pickers as pick

# every reported threshold, with what it is (the summary's ``thresholds`` table; Pa unless 1)
THRESHOLDS: dict[str, str] = {
    "peak_stress": "σc, the peak of σ1",
    "E": "E, elastic window (primary)",
    "nu": "ν, elastic window (primary), 1",
    "elastic_low": "σ1 at the elastic window's first sample",
    "elastic_high": "σ1 at the elastic window's last sample",
    "E_tangent50": "E, tangent at 50 % of peak (ISRM)",
    "nu_tangent50": "ν, tangent at 50 % of peak (ISRM), 1",
    "ci_cvs_volumetric": "σci, crack area strain ε_a + ε_l (primary)",
    "ci_cvs_axisymmetric": "σci, crack volumetric strain ε_a + 2ε_l (lab formula)",
    "ci_lsr_volumetric": "σci, lateral strain response, chord to the 2D σcd",
    "ci_lsr_axisymmetric": "σci, lateral strain response, chord to the lab-formula σcd",
    "ci_crack_onset": "σ1 at the first crack",
    "ci_crack_fraction": "σ1 where the crack count reaches 1 % of the count at peak",
    "cd_volumetric": "σcd, reversal of ε_a + ε_l (primary)",
    "cd_axisymmetric": "σcd, reversal of ε_a + 2ε_l (lab formula)",
}
# the σci and σcd readings, every definition (a sweep's columns <name>_pa)
THRESHOLD_STRESSES = tuple(k for k in THRESHOLDS if k.startswith(("ci_", "cd_")))
# the summary's crack_initiation_pa and crack_damage_pa
PRIMARY = {"crack_initiation": "ci_cvs_volumetric", "crack_damage": "cd_volumetric"}


@dataclass(frozen=True)
class Thresholds:
    """The values of THRESHOLDS (Pa, ν in 1) and the index of the peak sample."""

    peak_stress: float
    peak_index: int
    E: float
    nu: float
    elastic_low: float
    elastic_high: float
    E_tangent50: float
    nu_tangent50: float
    ci_cvs_volumetric: float
    ci_cvs_axisymmetric: float
    ci_lsr_volumetric: float
    ci_lsr_axisymmetric: float
    ci_crack_onset: float
    ci_crack_fraction: float
    cd_volumetric: float
    cd_axisymmetric: float

    @property
    def crack_initiation(self) -> float:
        return float(getattr(self, PRIMARY["crack_initiation"]))

    @property
    def crack_damage(self) -> float:
        return float(getattr(self, PRIMARY["crack_damage"]))

    def as_dict(self) -> dict[str, float]:
        """Every value as a float, but the peak's sample index, an int."""
        return {k: v if k == "peak_index" else float(v) for k, v in asdict(self).items()}

    def summary(self) -> dict[str, Any]:
        """The summary's keys for a compression test: the primary values and the table."""
        return {
            "peak_stress_pa": self.peak_stress,
            "youngs_modulus_pa": self.E,
            "poisson_ratio": self.nu,
            "crack_initiation_pa": self.crack_initiation,
            "crack_damage_pa": self.crack_damage,
            "thresholds": self.as_dict(),
        }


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


def analyse_compression(
    axial_strain: np.ndarray,
    lateral_strain: np.ndarray,
    axial_stress: np.ndarray,
    cracks: np.ndarray,
    *,
    confinement: float = 0.0,
    crack_fraction: float = 0.01,
    cvs_fraction: float = 0.01,
) -> Thresholds:
    """Thresholds of a uniaxial (confinement 0) or biaxial compression history; arrays (n,) in
    order of loading, strains from the start of axial loading (1), σ1 `axial_stress` (Pa),
    `cracks` the cumulative crack count. `crack_fraction` sets the onset of cracking (and so
    the end of the elastic window), `cvs_fraction` the crack-strain tolerance as a fraction of
    the elastic volumetric strain at peak."""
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
    q = s1 - confinement
    peak = int(np.argmax(s1))
    if not q[peak] > 0:
        raise ValueError(
            f"axial_stress peaks at {s1[peak] + 0.0:.6g} Pa (index {peak}), not "
            f"above the confinement {confinement:.6g} Pa: the history holds no "
            "loading"
        )
    nan = float("nan")
    onset_i = pick.first_crossing(nc[: peak + 1], 0.5)
    frac_i = pick.first_crossing(nc[: peak + 1], max(crack_fraction * nc[peak], 0.5))
    window = pick.elastic_window(q, peak, frac_i)
    e_mod, nu = pick.elastic_constants(ea, el, q, window)
    tangent = pick.tangent_window(q, peak)
    e_t50, nu_t50 = pick.elastic_constants(ea, el, q, tangent)

    ev_area, ev_axi = ea + el, ea + 2.0 * el
    cd_i, cd_axi_i = pick.reversal(ev_area, peak), pick.reversal(ev_axi, peak)

    ci_cvs: dict[str, float] = {}
    for name, ev, factor in (
        ("volumetric", ev_area, 1.0 - nu),
        ("axisymmetric", ev_axi, 1.0 - 2.0 * nu),
    ):
        compliance = factor / e_mod  # dε_v,el/dq at constant σ3
        ci_cvs[name] = nan
        if len(window) and e_mod > 0 and compliance > 0:
            crack = pick.crack_strain(ev, q, compliance, window)
            tolerance = cvs_fraction * compliance * q[peak]
            ci_cvs[name] = pick.crack_strain_onset(s1, q, crack, window, peak, tolerance)

    # a lateral departure below this strain is round-off, not cracking: no threshold then
    floor = pick.ROUND_OFF * max(abs(ea[peak] - ea[0]), 1e-300)
    window_s1 = s1[window] if len(window) else np.array([nan])
    return Thresholds(
        peak_stress=float(s1[peak]),
        peak_index=peak,
        E=e_mod,
        nu=nu,
        elastic_low=float(window_s1[0]),
        elastic_high=float(window_s1[-1]),
        E_tangent50=e_t50,
        nu_tangent50=nu_t50,
        ci_cvs_volumetric=ci_cvs["volumetric"],
        ci_cvs_axisymmetric=ci_cvs["axisymmetric"],
        ci_lsr_volumetric=pick.lateral_strain_response(el, q, s1, cd_i, floor),
        ci_lsr_axisymmetric=pick.lateral_strain_response(el, q, s1, cd_axi_i, floor),
        ci_crack_onset=float(s1[onset_i]) if onset_i is not None else nan,
        ci_crack_fraction=float(s1[frac_i]) if frac_i is not None else nan,
        cd_volumetric=float(s1[cd_i]),
        cd_axisymmetric=float(s1[cd_axi_i]),
    )
