"""What every test report shares: the result it reads (Result, as protocols), the panel layout
and the panels every layout has (gbmpp.viz.panels)."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from matplotlib.figure import Figure

import gbmpp.viz.panels as panels
from gbmpp.genesis import Outline
from gbmpp.rocks import Rock


class Grains(Protocol):
    """What the crack map reads of a specimen's grains."""

    @property
    def polygons(self) -> list[np.ndarray]: ...  # G (k, 2) vertex arrays, m

    @property
    def mineral(self) -> np.ndarray: ...  # (G,) mineral index


class DrawnSpecimen(Protocol):
    """What the crack map reads of a specimen (a Specimen, or a loaded result's record)."""

    @property
    def rock(self) -> Rock: ...

    @property
    def outline(self) -> Outline: ...

    @property
    def grains(self) -> Grains: ...


class Result(Protocol):
    """What a report reads of a test result (gbmpp.io.results.TestResult is one)."""

    @property
    def summary(self) -> dict[str, Any]: ...

    @property
    def history(self) -> dict[str, np.ndarray]: ...

    @property
    def cracks(self) -> dict[str, np.ndarray]: ...

    @property
    def specimen(self) -> DrawnSpecimen | None: ...

    @property
    def fragments(self) -> np.ndarray | None: ...  # (F,) fragment areas at the end, m²


def layout(fig: Figure) -> dict[str, Any]:
    """The axes of a report: two rows of three panels and the crack map, two rows tall, at the
    right; `rose` is polar."""
    gs = fig.add_gridspec(2, 4, width_ratios=(1, 1, 1, 1.1))
    return {
        "main": fig.add_subplot(gs[0, 0]),
        "cracks": fig.add_subplot(gs[1, 0]),
        "second": fig.add_subplot(gs[0, 1]),
        "rate": fig.add_subplot(gs[1, 1]),
        "rose": fig.add_subplot(gs[0, 2], projection="polar"),
        "fragments": fig.add_subplot(gs[1, 2]),
        "map": fig.add_subplot(gs[:, 3]),
    }


def shared_panels(
    ax: dict[str, Any],
    res: Result,
    stress: np.ndarray,
    strain_label: str,
    level_name: str,
    sigma3: float = 0.0,
) -> None:
    """The panels every report has. stress: (S,) the history's stress the rate is binned by, Pa
    (a biaxial test's deviator σ1 − σ3); sigma3: what the summary's σ1 thresholds lose to be on
    that stress's scale, Pa (the confinement; 0 otherwise)."""
    h, s = res.history, res.summary
    th = s["thresholds"]
    peak = int(th.get("peak_index") or 0)
    panels.cracks_over(ax["cracks"], h["axial_strain"] * 1e3, h, strain_label)
    onset = th.get("ci_crack_fraction")
    level = None
    if onset is not None and np.isfinite(onset) and th["peak_stress"] > sigma3:
        level = (onset - sigma3) / (th["peak_stress"] - sigma3)
    panels.rate_before_peak(ax["rate"], h["axial_strain"], stress, h, peak, level_name, level)
    panels.rose(ax["rose"], res.cracks)
    panels.fragment_sizes(ax["fragments"], res.fragments)
    panels.crack_map(ax["map"], res.specimen, res.cracks, int(s["cracks"]))
