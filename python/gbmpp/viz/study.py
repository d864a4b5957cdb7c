"""The heterogeneity study's figure: thresholds, strength and E against the realised H."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure


def plot_study(summary: Mapping[str, Any], path: str | Path) -> Path:
    """Write study_figure(summary) as a PNG."""
    path = Path(path)
    study_figure(summary).savefig(path, dpi=120)
    return path


def study_figure(summary: Mapping[str, Any]) -> Figure:
    """σci, σcd, σc (and E) against H with seed error bars and the fitted lines; crack counts
    at peak by family. `summary`: one test's entry of gbmpp.studies.study.summarise()["tests"]
    (the UCS one)."""
    cases = summary["cases"]
    h = np.array([c["H"] for c in cases])
    hs = np.array([c["H_sd"] for c in cases])
    fig = Figure(figsize=(13, 4))
    ax = fig.subplots(1, 3)
    for q, label, colour in (
        ("peak_stress_pa", "σc", "k"),
        ("crack_damage_pa", "σcd", "tab:red"),
        ("crack_initiation_pa", "σci", "tab:blue"),
    ):
        y = np.array([c.get(q, math.nan) for c in cases]) / 1e6
        if not np.any(np.isfinite(y)):
            continue  # a table from before the column existed
        ys = np.array([c.get(f"{q}_sd", math.nan) for c in cases]) / 1e6
        ax[0].errorbar(h, y, yerr=ys, xerr=hs, fmt="o", color=colour, capsize=3, label=label)
        f = summary["fits_vs_H"].get(q)
        if f and math.isfinite(f["slope"]):
            xx = np.linspace(h.min(), h.max(), 2)
            ax[0].plot(xx, (f["intercept"] + f["slope"] * xx) / 1e6, "--", color=colour, lw=1)
    ax[0].set(xlabel="H (realised)", ylabel="stress, MPa", title="thresholds and strength")
    ax[0].legend()
    y = np.array([c["youngs_modulus_pa"] for c in cases]) / 1e9
    ys = np.array([c["youngs_modulus_pa_sd"] for c in cases]) / 1e9
    ax[1].errorbar(h, y, yerr=ys, xerr=hs, fmt="s", color="tab:green", capsize=3)
    ax[1].set(xlabel="H (realised)", ylabel="E, GPa", title="Young's modulus")
    for q, label, colour in (
        ("cracks_at_peak_parallel_bond", "intragrain", "tab:orange"),
        ("cracks_at_peak_smooth_joint", "grain boundary", "tab:purple"),
    ):
        y = np.array([c[q] for c in cases])
        ys = np.array([c[f"{q}_sd"] for c in cases])
        ax[2].errorbar(h, y, yerr=ys, xerr=hs, fmt="o", color=colour, capsize=3, label=label)
    ax[2].set(xlabel="H (realised)", ylabel="cracks at peak", title="cracks by family")
    ax[2].legend()
    fig.tight_layout()
    return fig
