"""The specimen picture: grains coloured by mineral, grain boundaries, discs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import EllipseCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from gbmpp.genesis import Specimen


def plot_specimen(spec: Specimen, path: str | Path, *, dpi: int = 400, discs: bool = True) -> Path:
    """Write specimen_figure(spec) as a PNG (at 400 dpi a 0.27 mm disc on a 100 mm specimen is
    about 4 px across: the discs show when zoomed)."""
    path = Path(path)
    specimen_figure(spec, discs=discs).savefig(path, dpi=dpi, bbox_inches="tight")
    return path


def specimen_figure(spec: Specimen, *, discs: bool = True) -> Figure:
    """Grains filled by mineral colour with black boundaries and, thin, the discs."""
    rock, grains = spec.rock, spec.grains
    w, h = spec.outline.width, spec.outline.height
    fig = Figure(figsize=(6.0 * w / max(w, h) + 1.6, 6.0 * h / max(w, h)))
    ax = fig.subplots()
    colours = [rock.minerals[k].color for k in grains.mineral]
    ax.add_collection(
        PolyCollection(
            [p * 1e3 for p in grains.polygons], facecolors=colours, edgecolors="k", linewidths=0.4
        )
    )
    if discs:
        xy = np.array(spec.sim.positions) * 1e3
        d = 2e3 * np.array(spec.sim.radii)
        ax.add_collection(
            EllipseCollection(
                d,
                d,
                0.0,
                units="xy",
                offsets=xy,
                offset_transform=ax.transData,
                facecolors="none",
                edgecolors="0.35",
                linewidths=0.08,
            )
        )
    ax.set_xlim(0, w * 1e3)
    ax.set_ylim(0, h * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    fractions = spec.area_fractions()
    handles = [
        Patch(
            facecolor=m.color,
            edgecolor="k",
            label=f"{m.name} {100 * fractions[m.name]['realised']:.1f} %",
        )
        for m in rock.minerals
    ]
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False
    )
    ax.set_title(
        f"{rock.name}: {spec.n_grains} grains, {spec.n_particles} discs, "
        f"H = {spec.heterogeneity_index:.3f}",
        fontsize=8,
    )
    return fig
