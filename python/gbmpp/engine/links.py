"""Link parameters in PFC's names: the parallel bond (``linearpbond``, inside grains), the
smooth joint (``smoothjoint``, on grain boundaries) and the flat joint (``flatjoint``, either),
with their conversion for the engine."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from gbmpp.util.validate import number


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
        for name in (
            "pb_ten",
            "pb_coh",
            "pb_fa",
            "pb_kn",
            "pb_ks",
            "pb_emod",
            "pb_kratio",
            "pb_rmul",
            "pb_mcf",
        ):
            value = getattr(self, name)
            if value is not None:  # a number (not a bool or a string), named if not
                number(name, value, "a real number")
        direct = self.pb_kn is not None or self.pb_ks is not None
        deform = self.pb_emod is not None or self.pb_kratio is not None
        if direct == deform:
            raise ValueError("a parallel bond needs pb_kn and pb_ks, or pb_emod and pb_kratio")
        if direct and (self.pb_kn is None or self.pb_ks is None):
            raise ValueError("pb_kn and pb_ks must both be given")
        if deform:
            if self.pb_emod is None or self.pb_kratio is None:
                raise ValueError("pb_emod and pb_kratio must both be given")
            if not (math.isfinite(self.pb_emod) and self.pb_emod > 0):
                raise ValueError(f"pb_emod = {self.pb_emod} is not allowed: it must be > 0 Pa")
            if not (math.isfinite(self.pb_kratio) and self.pb_kratio > 0):
                raise ValueError(f"pb_kratio = {self.pb_kratio} is not allowed: it must be > 0")
        for name in ("pb_ten", "pb_coh", "pb_kn", "pb_ks"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} = {value} is not allowed: it must be finite and >= 0")
        if not (math.isfinite(self.pb_rmul) and self.pb_rmul > 0.0):
            raise ValueError(f"pb_rmul = {self.pb_rmul} is not allowed: it must be finite and > 0")
        if not 0.0 <= self.pb_mcf <= 1.0:
            raise ValueError(f"pb_mcf = {self.pb_mcf} is not allowed: it must lie in [0, 1]")
        if not 0.0 <= self.pb_fa < 90.0:
            raise ValueError(f"pb_fa = {self.pb_fa} is not allowed: it must lie in [0, 90) deg")

    def stiffness(self, r_a: np.ndarray, r_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-bond (k̄n, k̄s) in Pa/m for bonds between discs of radii r_a, r_b [m]."""
        if self.pb_emod is not None and self.pb_kratio is not None:
            kn = self.pb_emod / (np.asarray(r_a) + np.asarray(r_b))
            return kn, kn / self.pb_kratio
        n = np.broadcast(r_a, r_b).shape
        assert self.pb_kn is not None and self.pb_ks is not None  # __post_init__: both or none
        return np.full(n, float(self.pb_kn)), np.full(n, float(self.pb_ks))

    def scaled(
        self,
        tension: float = 1.0,
        cohesion: float = 1.0,
        stiffness: float = 1.0,
        kratio: float = 1.0,
    ) -> ParallelBond:
        """This bond with its strengths times `tension` and `cohesion`, its normal stiffness times
        `stiffness` and its kn/ks ratio times `kratio` (calibration knobs)."""
        if self.pb_emod is not None and self.pb_kratio is not None:
            stiff = {"pb_emod": self.pb_emod * stiffness, "pb_kratio": self.pb_kratio * kratio}
        else:
            assert self.pb_kn is not None and self.pb_ks is not None  # __post_init__
            stiff = {"pb_kn": self.pb_kn * stiffness, "pb_ks": self.pb_ks * stiffness / kratio}
        return replace(self, pb_ten=self.pb_ten * tension, pb_coh=self.pb_coh * cohesion, **stiff)


@dataclass(frozen=True)
class SmoothJoint:
    """Micro-parameters of a smooth joint (2D, thickness t). Stiffnesses per unit area in Pa/m,
    stresses in Pa, angles in degrees.

    A bonded joint (``bonded=True``, PFC sj_state 3) is elastic until ``sj_ten`` or the Coulomb
    strength ``sj_coh + σ·tan(sj_fa)`` is exceeded; an unbonded or broken one carries no tension
    and slips at ``sj_fric·Fn``, dilating at ``sj_da``. The section is A = 2·sj_rmul·min(R1, R2)·t.
    """

    sj_kn: float
    sj_ks: float
    sj_fric: float = 0.0
    sj_da: float = 0.0
    sj_ten: float = 0.0
    sj_coh: float = 0.0
    sj_fa: float = 0.0
    sj_rmul: float = 1.0
    bonded: bool = True

    def __post_init__(self) -> None:
        for name in ("sj_kn", "sj_ks", "sj_fric", "sj_da", "sj_ten", "sj_coh", "sj_fa", "sj_rmul"):
            number(name, getattr(self, name), "a real number")
        if not isinstance(self.bonded, bool | np.bool_):
            raise ValueError(f"bonded = {self.bonded!r} is not allowed: it must be True or False")
        for name in ("sj_kn", "sj_ks", "sj_fric", "sj_ten", "sj_coh"):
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
        return replace(
            self,
            sj_kn=self.sj_kn * stiffness,
            sj_ks=self.sj_ks * stiffness / kratio,
            sj_ten=self.sj_ten * tension,
            sj_coh=self.sj_coh * cohesion,
        )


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
        for name in (
            "fj_ten",
            "fj_coh",
            "fj_fa",
            "fj_fric",
            "fj_kn",
            "fj_ks",
            "fj_emod",
            "fj_kratio",
            "fj_rmul",
            "fj_gap0",
        ):
            value = getattr(self, name)
            if value is not None:
                number(name, value, "a real number")
        direct = self.fj_kn is not None or self.fj_ks is not None
        deform = self.fj_emod is not None or self.fj_kratio is not None
        if direct == deform:
            raise ValueError("a flat joint needs fj_kn and fj_ks, or fj_emod and fj_kratio")
        if direct and (self.fj_kn is None or self.fj_ks is None):
            raise ValueError("fj_kn and fj_ks must both be given")
        if deform and (self.fj_emod is None or self.fj_kratio is None):
            raise ValueError("fj_emod and fj_kratio must both be given")
        for name in ("fj_emod", "fj_kratio", "fj_rmul"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value} is not allowed: it must be finite and > 0")
        for name in ("fj_ten", "fj_coh", "fj_fric", "fj_kn", "fj_ks", "fj_gap0"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value >= 0.0):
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
        if self.fj_emod is not None and self.fj_kratio is not None:
            kn = self.fj_emod / (np.asarray(r_a) + np.asarray(r_b))
            return kn, kn / self.fj_kratio
        n = np.broadcast(r_a, r_b).shape
        assert self.fj_kn is not None and self.fj_ks is not None  # __post_init__: both or none
        return np.full(n, float(self.fj_kn)), np.full(n, float(self.fj_ks))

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
        if self.fj_emod is not None and self.fj_kratio is not None:
            return replace(out, fj_emod=self.fj_emod * stiffness, fj_kratio=self.fj_kratio * kratio)
        assert self.fj_kn is not None and self.fj_ks is not None  # __post_init__
        return replace(out, fj_kn=self.fj_kn * stiffness, fj_ks=self.fj_ks * stiffness / kratio)
