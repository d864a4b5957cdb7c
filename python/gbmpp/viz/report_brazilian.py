"""The report of a Brazilian test: the load against the platen displacement with the splitting
load (BTS) and the history's maximum marked, then the panels every report has."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gbmpp.viz.report_layout import Result, layout, shared_panels


def brazilian_figure(res: Result) -> Figure:
    """σt = 2F/(πDt) and the platen force F against the platens' approach (the history's axial
    strain × D); BTS at the split (thresholds.peak_index) and the maximum (max_index) marked
    apart, as a split disc's halves may carry more later. The second panel is the key figures."""
    h, s = res.history, res.summary
    th = s["thresholds"]
    diameter = float((s.get("specimen") or {}).get("diameter_m") or np.nan)  # m
    d_mm = h["axial_strain"] * diameter * 1e3  # (S,) the platens' approach, mm
    sigma = h["axial_stress"]  # (S,) σt, Pa
    split = int(th.get("peak_index") or 0)
    top = int(th.get("max_index") or split)
    # the disc's thickness t from the summary's F = σt·πDt/2 at the split (1 m when unknown)
    per_thickness = sigma[split] * np.pi * diameter / 2  # N/m
    force = float(s.get("peak_force_n") or np.nan)  # N
    thickness = force / per_thickness if np.isfinite(force) and per_thickness > 0 else 1.0
    force_kn = sigma * np.pi * diameter * thickness / 2 / 1e3  # (S,) F, kN
    fig = Figure(figsize=(17, 8.5))
    ax = layout(fig)
    a = ax["main"]
    a.plot(d_mm, sigma / 1e6, "k-")
    a.plot(d_mm[split], sigma[split] / 1e6, "rv", ms=8, label=f"BTS {sigma[split] / 1e6:.2f} MPa")
    a.plot(d_mm[top], sigma[top] / 1e6, "b^", ms=8, label=f"maximum {sigma[top] / 1e6:.2f} MPa")
    a.set_xlabel("platen approach [mm]")
    a.set_ylabel("σt = 2F/(πDt) [MPa]")
    a.set_title(f"{s.get('rock')} brazilian, D {diameter * 1e3:.0f} mm", fontsize=9)
    a.legend(fontsize=7)
    scale = np.pi * diameter * thickness / 2 / 1e3 * 1e6  # kN per MPa of σt
    if np.isfinite(scale):  # the same curve in force: the axes' limits are the stress's × πDt/2
        right = a.twinx()
        lo, hi = a.get_ylim()
        right.set_ylim(lo * scale, hi * scale)
        right.set_ylabel(f"platen force F [kN] (t = {thickness:g} m)")
    a = ax["second"]
    a.axis("off")
    lines = [
        f"BTS  {sigma[split] / 1e6:.2f} MPa at {d_mm[split]:.3f} mm",
        f"splitting force  {force_kn[split]:.1f} kN",
        f"maximum  {sigma[top] / 1e6:.2f} MPa at {d_mm[top]:.3f} mm",
        f"cracks  {s.get('cracks')} ({int(h['cracks'][split])} at the split)",
        f"steps  {s.get('steps')}",
    ]
    a.text(0.02, 0.95, "\n".join(lines), va="top", family="monospace", fontsize=9)
    a.set_title("key figures", fontsize=9)
    shared_panels(ax, res, sigma, "axial strain (approach / D) [10⁻³]", "σt/BTS")
    fig.tight_layout()
    return fig
