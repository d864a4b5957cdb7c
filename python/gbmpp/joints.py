"""Smooth-joint parameters (PFC ``smoothjoint`` names) for grain boundaries."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gbmpp.checks import number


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
        for name in ("sj_kn", "sj_ks", "sj_fric", "sj_da", "sj_ten", "sj_coh", "sj_fa",
                     "sj_rmul"):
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
