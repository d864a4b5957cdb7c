"""Link parameters in PFC's names: the parallel bond (``linearpbond``, inside grains), the
smooth joint (``smoothjoint``, on grain boundaries) and the flat joint (``flatjoint``, either),
with their conversion for the engine."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from gbmpp.util.validate import number


def _check_numbers(link: Any, p: str, names: tuple[str, ...]) -> None:
    """Each of `names` a real number (not None, a bool or a string), and each stiffness a number
    or None (one of the two pairs is not given), else a ValueError naming the field. `p` is the
    PFC prefix (pb, sj, fj)."""
    for name in names:
        number(name, getattr(link, name), "a real number")
    for name in (f"{p}_kn", f"{p}_ks", f"{p}_emod", f"{p}_kratio"):
        value = getattr(link, name)
        if value is not None:
            number(name, value, "a real number")


# Every link's stiffness per unit area is given directly (kn, ks in Pa/m) or by the deformability
# method (emod E* in Pa and kratio κ*: k_n = E*/(R1 + R2), k_s = k_n/κ*, so that the stiffness
# per contact, k_n·2R̄t, does not change with the disc size). `p` is the PFC prefix (pb, sj, fj).
def _check_stiffness(p: str, what: str, kn: Any, ks: Any, emod: Any, kratio: Any) -> None:
    direct = kn is not None or ks is not None
    deform = emod is not None or kratio is not None
    if direct == deform:
        raise ValueError(f"{what} needs {p}_kn and {p}_ks, or {p}_emod and {p}_kratio")
    if direct and (kn is None or ks is None):
        raise ValueError(f"{p}_kn and {p}_ks must both be given")
    if deform:
        if emod is None or kratio is None:
            raise ValueError(f"{p}_emod and {p}_kratio must both be given")
        if not (math.isfinite(emod) and emod > 0):
            raise ValueError(f"{p}_emod = {emod} is not allowed: it must be > 0 Pa")
        if not (math.isfinite(kratio) and kratio > 0):
            raise ValueError(f"{p}_kratio = {kratio} is not allowed: it must be > 0")
    for name, value in ((f"{p}_kn", kn), (f"{p}_ks", ks)):
        if value is not None and not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{name} = {value} is not allowed: it must be finite and >= 0")


def _pair_stiffness(
    kn: float | None,
    ks: float | None,
    emod: float | None,
    kratio: float | None,
    r_a: np.ndarray,
    r_b: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Per-link (k_n, k_s) in Pa/m for links between discs of radii r_a, r_b [m]."""
    if emod is not None and kratio is not None:
        k = emod / (np.asarray(r_a) + np.asarray(r_b))
        return k, k / kratio
    n = np.broadcast(r_a, r_b).shape
    assert kn is not None and ks is not None  # _check_stiffness: one pair or the other
    return np.full(n, float(kn)), np.full(n, float(ks))


def _scaled_stiffness(
    kn: float | None,
    ks: float | None,
    emod: float | None,
    kratio: float | None,
    stiffness: float,
    kratio_factor: float,
) -> tuple[bool, float, float]:
    """(deformability?, first, second) of the stiffness pair scaled by the calibration knobs:
    (emod × stiffness, kratio × kratio_factor) or (kn × stiffness, ks × stiffness/kratio_factor)."""
    if emod is not None and kratio is not None:
        return True, emod * stiffness, kratio * kratio_factor
    assert kn is not None and ks is not None
    return False, kn * stiffness, ks * stiffness / kratio_factor


@dataclass(frozen=True)
class ParallelBond:
    """Micro-parameters of a parallel bond (2D, thickness t). Stresses in Pa, angles in degrees.

    Stiffness is given either directly (``pb_kn``, ``pb_ks`` in Pa/m) or by the deformability
    method (``pb_emod`` Ē* in Pa and ``pb_kratio`` κ̄*: k̄n = Ē*/(R1 + R2), k̄s = k̄n/κ̄*).
    """

    pb_ten: float
    pb_coh: float
    pb_fa: float = 0.0
    pb_kn: float | None = None
    pb_ks: float | None = None
    pb_emod: float | None = None
    pb_kratio: float | None = None
    pb_rmul: float = 1.0
    pb_mcf: float = 1.0

    def __post_init__(self) -> None:
        _check_numbers(self, "pb", ("pb_ten", "pb_coh", "pb_fa", "pb_rmul", "pb_mcf"))
        _check_stiffness(
            "pb", "a parallel bond", self.pb_kn, self.pb_ks, self.pb_emod, self.pb_kratio
        )
        for name in ("pb_ten", "pb_coh"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} = {value} is not allowed: it must be finite and >= 0")
        if not (math.isfinite(self.pb_rmul) and self.pb_rmul > 0.0):
            raise ValueError(f"pb_rmul = {self.pb_rmul} is not allowed: it must be finite and > 0")
        if not 0.0 <= self.pb_mcf <= 1.0:
            raise ValueError(f"pb_mcf = {self.pb_mcf} is not allowed: it must lie in [0, 1]")
        if not 0.0 <= self.pb_fa < 90.0:
            raise ValueError(f"pb_fa = {self.pb_fa} is not allowed: it must lie in [0, 90) deg")

    def stiffness(self, r_a: np.ndarray, r_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-bond (k̄n, k̄s) in Pa/m for bonds between discs of radii r_a, r_b [m]."""
        return _pair_stiffness(self.pb_kn, self.pb_ks, self.pb_emod, self.pb_kratio, r_a, r_b)

    def scaled(
        self,
        tension: float = 1.0,
        cohesion: float = 1.0,
        stiffness: float = 1.0,
        kratio: float = 1.0,
    ) -> ParallelBond:
        """This bond with its strengths times `tension` and `cohesion`, its normal stiffness times
        `stiffness` and its kn/ks ratio times `kratio` (calibration knobs)."""
        out = replace(self, pb_ten=self.pb_ten * tension, pb_coh=self.pb_coh * cohesion)
        k = (self.pb_kn, self.pb_ks, self.pb_emod, self.pb_kratio)
        deform, first, second = _scaled_stiffness(*k, stiffness, kratio)
        if deform:
            return replace(out, pb_emod=first, pb_kratio=second)
        return replace(out, pb_kn=first, pb_ks=second)


@dataclass(frozen=True)
class SmoothJoint:
    """Micro-parameters of a smooth joint (2D, thickness t). Stiffnesses per unit area in Pa/m,
    stresses in Pa, angles in degrees.

    A bonded joint (``bonded=True``, PFC sj_state 3) is elastic until ``sj_ten`` or the Coulomb
    strength ``sj_coh + σ·tan(sj_fa)`` is exceeded; an unbonded or broken one carries no tension
    and slips at ``sj_fric·Fn``, dilating at ``sj_da``. The section is A = 2·sj_rmul·min(R1, R2)·t.

    Stiffness is given directly (``sj_kn``, ``sj_ks``) or by the deformability method
    (``sj_emod`` E* in Pa and ``sj_kratio`` κ*: k_n = E*/(R1 + R2), k_s = k_n/κ*, as the parallel
    bond's). A given sj_kn keeps a grain boundary's compliance per unit length, and so E, when
    the discs are made smaller; sj_emod keeps the stiffness per contact instead and stiffens the
    boundary (docs/theory.md, "Smooth joint").
    """

    sj_kn: float | None = None
    sj_ks: float | None = None
    sj_fric: float = 0.0
    sj_da: float = 0.0
    sj_ten: float = 0.0
    sj_coh: float = 0.0
    sj_fa: float = 0.0
    sj_rmul: float = 1.0
    bonded: bool = True
    sj_emod: float | None = None
    sj_kratio: float | None = None

    def __post_init__(self) -> None:
        _check_numbers(self, "sj", ("sj_fric", "sj_da", "sj_ten", "sj_coh", "sj_fa", "sj_rmul"))
        if not isinstance(self.bonded, bool | np.bool_):
            raise ValueError(f"bonded = {self.bonded!r} is not allowed: it must be True or False")
        _check_stiffness(
            "sj", "a smooth joint", self.sj_kn, self.sj_ks, self.sj_emod, self.sj_kratio
        )
        for name in ("sj_fric", "sj_ten", "sj_coh"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} = {value} is not allowed: it must be finite and >= 0")
        for name in ("sj_da", "sj_fa"):
            value = getattr(self, name)
            if not 0.0 <= value < 90.0:
                raise ValueError(f"{name} = {value} is not allowed: it must lie in [0, 90) deg")
        if not (math.isfinite(self.sj_rmul) and self.sj_rmul > 0.0):
            raise ValueError(f"sj_rmul = {self.sj_rmul} is not allowed: it must be finite and > 0")

    def scaled(
        self,
        tension: float = 1.0,
        cohesion: float = 1.0,
        stiffness: float = 1.0,
        kratio: float = 1.0,
    ) -> SmoothJoint:
        """This joint with its strengths times `tension` and `cohesion`, its normal stiffness
        times `stiffness` and its kn/ks ratio times `kratio` (calibration knobs)."""
        out = replace(self, sj_ten=self.sj_ten * tension, sj_coh=self.sj_coh * cohesion)
        k = (self.sj_kn, self.sj_ks, self.sj_emod, self.sj_kratio)
        deform, first, second = _scaled_stiffness(*k, stiffness, kratio)
        if deform:
            return replace(out, sj_emod=first, sj_kratio=second)
        return replace(out, sj_kn=first, sj_ks=second)

    def stiffness(self, r_a: np.ndarray, r_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-joint (k_n, k_s) in Pa/m for joints between discs of radii r_a, r_b [m]."""
        return _pair_stiffness(self.sj_kn, self.sj_ks, self.sj_emod, self.sj_kratio, r_a, r_b)


MAX_FLAT_ELEMENTS = 8  # the engine's kMaxFlatElements


@dataclass(frozen=True)
class FlatJoint:
    """Micro-parameters of a flat joint (PFC ``flatjoint``, 2D; Potyondy 2012): an interface of
    ``fj_nr`` elements of length 2R̄/N, R̄ = ``fj_rmul``·min(R1, R2), between two discs. Each
    element is bonded (tension ``fj_ten``, Coulomb ``fj_coh`` + σ·tan ``fj_fa``) or unbonded
    (compression only, friction ``fj_fric``), and breaks on its own. Stresses in Pa, angles in
    degrees, ``fj_gap0`` in m (an installation gap > 0: every element starts unbonded).

    Stiffness is given directly (``fj_kn``, ``fj_ks`` in Pa/m) or by the deformability method
    (``fj_emod`` E* in Pa and ``fj_kratio`` κ*: k_n = E*/(R1 + R2), k_s = k_n/κ*, PFC eq. 29).
    """

    fj_ten: float
    fj_coh: float
    fj_fa: float = 0.0
    fj_fric: float = 0.0
    fj_kn: float | None = None
    fj_ks: float | None = None
    fj_emod: float | None = None
    fj_kratio: float | None = None
    fj_nr: int = 2
    fj_rmul: float = 1.0
    fj_gap0: float = 0.0
    bonded: bool = True

    def __post_init__(self) -> None:
        _check_numbers(self, "fj", ("fj_ten", "fj_coh", "fj_fa", "fj_fric", "fj_rmul", "fj_gap0"))
        _check_stiffness("fj", "a flat joint", self.fj_kn, self.fj_ks, self.fj_emod, self.fj_kratio)
        if not (math.isfinite(self.fj_rmul) and self.fj_rmul > 0.0):
            raise ValueError(f"fj_rmul = {self.fj_rmul} is not allowed: it must be finite and > 0")
        for name in ("fj_ten", "fj_coh", "fj_fric", "fj_gap0"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} = {value} is not allowed: it must be finite and >= 0")
        if not 0.0 <= self.fj_fa < 90.0:
            raise ValueError(f"fj_fa = {self.fj_fa} is not allowed: it must lie in [0, 90) deg")
        nr = self.fj_nr
        if isinstance(nr, bool) or not isinstance(nr, int | np.integer):
            raise ValueError(f"fj_nr = {nr!r} is not allowed: it must be a whole number")
        if not 1 <= nr <= MAX_FLAT_ELEMENTS:
            raise ValueError(
                f"fj_nr = {nr} is not allowed: a 2D flat joint has 1 to {MAX_FLAT_ELEMENTS} "
                "elements"
            )
        if not isinstance(self.bonded, bool | np.bool_):
            raise ValueError(f"bonded = {self.bonded!r} is not allowed: it must be True or False")
        if self.bonded and self.fj_gap0 > 0.0:
            raise ValueError(
                f"fj_gap0 = {self.fj_gap0} with bonded = true is not allowed: only elements with "
                "zero gap can be bonded (PFC); give fj_gap0 = 0 or bonded = false"
            )

    def stiffness(self, r_a: np.ndarray, r_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-joint (k_n, k_s) in Pa/m for flat joints between discs of radii r_a, r_b [m]."""
        return _pair_stiffness(self.fj_kn, self.fj_ks, self.fj_emod, self.fj_kratio, r_a, r_b)

    def scaled(
        self,
        tension: float = 1.0,
        cohesion: float = 1.0,
        stiffness: float = 1.0,
        kratio: float = 1.0,
    ) -> FlatJoint:
        """This flat joint with its strengths times `tension` and `cohesion`, its normal stiffness
        times `stiffness` and its kn/ks ratio times `kratio` (calibration knobs)."""
        out = replace(self, fj_ten=self.fj_ten * tension, fj_coh=self.fj_coh * cohesion)
        k = (self.fj_kn, self.fj_ks, self.fj_emod, self.fj_kratio)
        deform, first, second = _scaled_stiffness(*k, stiffness, kratio)
        if deform:
            return replace(out, fj_emod=first, fj_kratio=second)
        return replace(out, fj_kn=first, fj_ks=second)
