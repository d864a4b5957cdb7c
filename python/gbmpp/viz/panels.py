"""The panels the test reports are made of, each drawn onto a matplotlib Axes given to it (a
report lays them out; gbmpp.viz.report, gbmpp.viz.report_brazilian)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection

from gbmpp.analysis.crack_statistics import crack_rate, orientation_counts
from gbmpp.engine import CrackFamily, CrackMode

# what each link family is in a grain-based specimen
LINK_LABELS = {
    CrackFamily.parallel_bond: "parallel bond (intragrain)",
    CrackFamily.smooth_joint: "smooth joint (grain boundary)",
    CrackFamily.flat_joint: "flat-joint element",
}
FAMILY_COLOURS = {
    CrackFamily.parallel_bond: "tab:red",
    CrackFamily.smooth_joint: "tab:blue",
    CrackFamily.flat_joint: "tab:green",
}
MODE_MARKERS = {CrackMode.tension: ".", CrackMode.shear: "x"}


def cracks_over(ax: Axes, x: np.ndarray, history: dict[str, np.ndarray], xlabel: str) -> None:
    """Crack counts by family and mode, and the total, against `x` (one value per sample)."""
    for family in CrackFamily:
        for mode in CrackMode:
            key = f"cracks_{family.name}_{mode.name}"
            # a family the specimen does not have is left out (and files from before it existed
            # have no column for it)
            if key in history and np.any(history[key]):
                ax.plot(x, history[key], label=f"{LINK_LABELS[family]}, {mode.name}")
    ax.plot(x, history["cracks"], "k-", lw=1.5, label="total")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("cracks")
    ax.legend(fontsize=7)
    ax.set_title("cracks by family and mode", fontsize=9)


def crack_map(ax: Axes, specimen: Any, cracks: dict[str, np.ndarray], total: int) -> None:
    """The grains (coloured by mineral) when `specimen` is known, and every crack at its place:
    colour by family, marker by mode (one scatter per family × mode, labelled with its count)."""
    if specimen is not None:
        colours = [specimen.rock.minerals[k].color for k in specimen.grains.mineral]
        ax.add_collection(
            PolyCollection(
                [p * 1e3 for p in specimen.grains.polygons],
                facecolors=colours,
                edgecolors="0.4",
                linewidths=0.2,
                alpha=0.5,
            )
        )
        ax.set_xlim(0, specimen.outline.width * 1e3)
        ax.set_ylim(0, specimen.outline.height * 1e3)
    if len(cracks.get("x", ())):
        for family in CrackFamily:
            for mode in CrackMode:
                sel = (cracks["family"] == family) & (cracks["mode"] == mode)
                if np.any(sel):
                    ax.scatter(
                        cracks["x"][sel] * 1e3,
                        cracks["y"][sel] * 1e3,
                        s=6 if mode == CrackMode.tension else 14,
                        c=FAMILY_COLOURS[family],
                        marker=MODE_MARKERS[mode],
                        linewidths=0.8,
                        label=f"{LINK_LABELS[family]}, {mode.name}: {int(np.sum(sel))}",
                    )
        # below the map: inside it would hide the cracks near a platen
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.08))
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"crack map: {total} cracks", fontsize=9)


def rose(ax: Axes, cracks: dict[str, np.ndarray], bins: int = 18) -> None:
    """Rose diagram of the crack lines' directions (`ax` polar): the counts per direction bin,
    stacked by family, drawn at θ and θ + π (a line has both)."""
    angle = np.asarray(cracks.get("angle", ()), dtype=float)
    family = np.asarray(cracks.get("family", ()))
    edges, _ = orientation_counts(angle, bins)
    width = edges[1] - edges[0]
    base = np.zeros(bins)
    for fam in CrackFamily:
        _, counts = orientation_counts(angle[family == fam], bins)
        if not np.any(counts):
            continue
        for shift in (0.0, np.pi):
            ax.bar(
                edges[:-1] + shift,
                counts,
                width=width,
                bottom=base,
                align="edge",
                color=FAMILY_COLOURS[fam],
                edgecolor="k",
                linewidth=0.3,
                label=LINK_LABELS[fam] if shift == 0.0 else None,
            )
        base = base + counts
    ax.set_title(f"crack directions ({len(angle)} cracks, {180 / bins:.0f}° bins)", fontsize=9)
    ax.tick_params(axis="y", labelsize=6)
    if len(angle):
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(0.85, 1.12))


def rate_before_peak(
    ax: Axes,
    strain: np.ndarray,
    stress: np.ndarray,
    history: dict[str, np.ndarray],
    peak_index: int,
    level_name: str,
    onset: float | None = None,
) -> None:
    """The cracking rate ΔN/Δε before the peak against the stress level (crack_rate), the
    onset of cracking (a stress level) marked when given."""
    level, rate = crack_rate(strain, stress, history["cracks"], peak_index)
    ax.plot(level, rate / 1e3, "ko-", ms=3)  # cracks per 10⁻³ strain
    if onset is not None and np.isfinite(onset):
        ax.axvline(onset, color="tab:brown", ls="--", lw=0.8, label=f"onset {onset:.2f}")
        ax.legend(fontsize=7)
    ax.set_xlim(0, 1)
    ax.set_xlabel(level_name)
    ax.set_ylabel("cracking rate [cracks per 10⁻³ strain]")
    ax.set_title("cracking rate before the peak", fontsize=9)


def fragment_sizes(ax: Axes, areas: np.ndarray | None) -> None:
    """The fragments at the end of the test: the share of the specimen's area in fragments of at
    most a given area (a sieve curve), largest fragment and count in the title."""
    if areas is None or len(areas) == 0:
        ax.text(0.5, 0.5, "no fragment record", ha="center", va="center", transform=ax.transAxes)
        ax.set_title("fragments", fontsize=9)
        return
    a = np.sort(np.asarray(areas, dtype=float))
    share = np.cumsum(a) / a.sum()
    ax.step(a * 1e6, share, where="post", color="k")
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("fragment area [mm²]")
    ax.set_ylabel("share of the area in fragments ≤ this")
    ax.set_title(f"fragments: {len(a)}, the largest {a[-1] / a.sum():.1%} of the area", fontsize=9)
