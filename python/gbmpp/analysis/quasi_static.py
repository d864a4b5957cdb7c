"""Is a test quasi-static? The platen force imbalance and the kinetic energy against the elastic
work over the loading before the peak, judged by their 95th percentiles (pure numpy on the
history columns ``axial_stress``, ``axial_strain``, ``platen_imbalance``, ``kinetic_energy``)."""

from __future__ import annotations

import numpy as np

IMBALANCE_LIMIT = 0.01  # platen force imbalance before peak, fraction of the mean
KINETIC_LIMIT = 1e-3  # kinetic energy / elastic work σε/2·V at peak


def loaded(h: dict[str, np.ndarray], peak: int) -> np.ndarray:
    """Samples before peak between 20 % (after the ramp's transient) and 90 % of peak (before
    the failure's own dynamics, whose spikes at the peak come at any rate)."""
    s = h["axial_stress"]
    idx = np.arange(len(s))
    return (idx <= peak) & (s >= 0.2 * s[peak]) & (s <= 0.9 * s[peak])


def imbalance(h: dict[str, np.ndarray], peak: int) -> dict[str, float] | None:
    """Platen force imbalance over 20–90 % of peak: the 95th percentile is the quasi-static
    measure; single samples right after a crack event spike whatever the rate, so the maximum
    is reported but not judged (docs/theory.md, "Figures behind the code")."""
    sel = loaded(h, peak)
    return spread(h["platen_imbalance"][sel])


def spread(x: np.ndarray) -> dict[str, float] | None:
    """95th percentile (the judged value), median and maximum; None for no samples."""
    if len(x) == 0:
        return None
    return {
        "p95": float(np.percentile(x, 95)),
        "median": float(np.median(x)),
        "max": float(np.max(x)),
    }


def quasi_static(h: dict[str, np.ndarray], peak: int, volume: float) -> list[str]:
    """Notes for each quasi-static check the loading before `peak` fails (none: it passed);
    `volume` is the specimen's, m³ (area × thickness)."""
    notes = []
    imb = imbalance(h, peak)
    if imb is not None and imb["p95"] > IMBALANCE_LIMIT:
        notes.append(
            f"not quasi-static: the platen force imbalance (95th percentile before "
            f"peak) is {100 * imb['p95']:.2f} % of the mean (limit "
            f"{100 * IMBALANCE_LIMIT:.0f} %); lower the strain rate"
        )
    ke = kinetic_ratio(h, peak, volume)
    if ke is not None and ke["p95"] > KINETIC_LIMIT:
        notes.append(
            f"not quasi-static: kinetic energy is {ke['p95']:.2e} of the elastic work "
            f"(95th percentile before peak; limit {KINETIC_LIMIT:g}); lower the strain "
            "rate"
        )
    return notes


def kinetic_ratio(h: dict[str, np.ndarray], peak: int, volume: float) -> dict[str, float] | None:
    """Kinetic energy over the elastic work ½σεV over 20–90 % of peak. Judged like the platen
    imbalance, by the 95th percentile: the sample at the peak itself carries the energy of the
    cracks forming there."""
    sel = loaded(h, peak)
    work = 0.5 * h["axial_stress"][sel] * h["axial_strain"][sel] * volume
    good = work > 0
    return spread(h["kinetic_energy"][sel][good] / work[good])
