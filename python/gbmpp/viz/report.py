"""The PNG report of a compression test: stress–strain with σci, σcd, σc marked; volumetric
strain; cracks against strain by family and mode; the crack map over the grains."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

from gbmpp.engine import CrackFamily, CrackMode
from gbmpp.genesis import Outline
from gbmpp.rocks import Rock

# what each link family is in a grain-based specimen
LINK_LABELS = {
    CrackFamily.parallel_bond: "parallel bond (intragrain)",
    CrackFamily.smooth_joint: "smooth joint (grain boundary)",
    CrackFamily.flat_joint: "flat-joint element",
}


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


def plot_report(res: Result, path: str | Path, dpi: int = 150) -> Path:
    """Write report_figure(res) as a PNG."""
    path = Path(path)
    report_figure(res).savefig(path, dpi=dpi)
    return path


def report_figure(res: Result) -> Figure:
    """Four panels: stress against strains with the thresholds, the volumetric strain, cracks
    by family and mode against strain, the crack map over the grains."""
    h, s = res.history, res.summary
    th = s["thresholds"]
    ea, el, ev = h["axial_strain"] * 1e3, h["lateral_strain"] * 1e3, h["volumetric_strain"] * 1e3
    sig = h["axial_stress"] / 1e6
    fig = Figure(figsize=(11, 8.5))
    ax = fig.subplots(2, 2)
    a = ax[0, 0]
    a.plot(ea, sig, "k-", label="axial ε_a")
    a.plot(el, sig, "b-", label="lateral ε_l")
    a.plot(ev, sig, "g-", label="volumetric ε_v")
    for key, colour, name in (
        ("ci_cvs_volumetric", "tab:purple", "σci (crack area strain)"),
        ("ci_lsr_axisymmetric", "tab:orange", "σci (LSR, lab chord)"),
        ("ci_crack_fraction", "tab:brown", "onset (1 % of cracks)"),
        ("cd_volumetric", "tab:red", "σcd (ε_a + ε_l)"),
        ("cd_axisymmetric", "tab:pink", "σcd (ε_a + 2ε_l)"),
        ("peak_stress", "k", "σc"),
    ):
        v = th.get(key)
        if v is not None and np.isfinite(v):
            a.axhline(v / 1e6, color=colour, lw=0.8, ls="--", label=f"{name} {v / 1e6:.0f} MPa")
    lo, hi = th.get("elastic_low", np.nan), th.get("elastic_high", np.nan)
    if np.isfinite(lo) and np.isfinite(hi):  # where E and ν come from
        a.axhspan(lo / 1e6, hi / 1e6, color="0.9", zorder=0, label="elastic window")
    a.set_xlabel("strain [10⁻³]")
    a.set_ylabel("axial stress σ1 [MPa]")
    if np.isfinite(th.get("E", np.nan)):  # a compression test (a Brazilian test's E is NaN)
        a.set_title(
            f"{s['rock']} {s['test']}: σc {th['peak_stress'] / 1e6:.1f} MPa, "
            f"E {th['E'] / 1e9:.1f} GPa, ν {th['nu']:.3f}",
            fontsize=9,
        )
    else:
        a.set_title(
            f"{s['rock']} {s['test']}: {th['peak_stress'] / 1e6:.2f} MPa at peak", fontsize=9
        )
    a.legend(fontsize=7)
    a = ax[0, 1]
    a.plot(ea, ev, "g-")
    a.set_xlabel("axial strain [10⁻³]")
    a.set_ylabel("volumetric strain ε_a + ε_l [10⁻³]")
    a.set_title("volumetric strain (reversal = σcd)", fontsize=9)
    a = ax[1, 0]
    for family in CrackFamily:
        for mode in CrackMode:
            key = f"cracks_{family.name}_{mode.name}"
            # a family the specimen does not have is left out (and files from before it existed
            # have no column for it)
            if key in h and np.any(h[key]):
                a.plot(ea, h[key], label=f"{LINK_LABELS[family]}, {mode.name}")
    a.plot(ea, h["cracks"], "k-", lw=1.5, label="total")
    a.set_xlabel("axial strain [10⁻³]")
    a.set_ylabel("cracks")
    a.legend(fontsize=7)
    a.set_title("cracks by family and mode", fontsize=9)
    a = ax[1, 1]
    spec = res.specimen
    if spec is not None:
        colours = [spec.rock.minerals[k].color for k in spec.grains.mineral]
        a.add_collection(
            PolyCollection(
                [p * 1e3 for p in spec.grains.polygons],
                facecolors=colours,
                edgecolors="0.4",
                linewidths=0.2,
                alpha=0.5,
            )
        )
        a.set_xlim(0, spec.outline.width * 1e3)
        a.set_ylim(0, spec.outline.height * 1e3)
    c = res.cracks
    if len(c["x"]):
        for family, colour in (
            (CrackFamily.parallel_bond, "tab:red"),
            (CrackFamily.smooth_joint, "tab:blue"),
            (CrackFamily.flat_joint, "tab:green"),
        ):
            sel = c["family"] == family
            if not np.any(sel):
                continue
            a.scatter(
                c["x"][sel] * 1e3, c["y"][sel] * 1e3, s=2, c=colour, label=LINK_LABELS[family]
            )
        a.legend(fontsize=7, loc="upper right")
    a.set_aspect("equal")
    a.set_xlabel("x [mm]")
    a.set_ylabel("y [mm]")
    a.set_title(f"crack map: {s['cracks']} cracks", fontsize=9)
    fig.tight_layout()
    return fig
