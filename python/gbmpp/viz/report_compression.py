"""The report of a compression test: a UCS test, or a biaxial test on its deviator σ1 − σ3."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from gbmpp.viz.report_layout import Result, layout, shared_panels

# the thresholds a compression report marks: (thresholds key, colour, label)
MARKED = (
    ("ci_cvs_volumetric", "tab:purple", "σci (crack area strain)"),
    ("ci_lsr_axisymmetric", "tab:orange", "σci (LSR, lab chord)"),
    ("ci_crack_fraction", "tab:brown", "onset (1 % of cracks)"),
    ("cd_volumetric", "tab:red", "σcd (ε_a + ε_l)"),
    ("cd_axisymmetric", "tab:pink", "σcd (ε_a + 2ε_l)"),
    ("peak_stress", "k", "σc"),
)


def compression_figure(res: Result) -> Figure:
    """A UCS or biaxial test: the stress (UCS: σ1; biaxial: the deviator σ1 − σ3, every
    threshold drawn at its σ1 − σ3) against the axial, lateral and volumetric strains with the
    thresholds and the elastic window; the volumetric strain; then the shared panels."""
    h, s = res.history, res.summary
    th = s["thresholds"]
    biaxial = s.get("test") == "biaxial"
    sigma3 = float(s.get("confinement_pa") or 0.0) if biaxial else 0.0
    ea, el, ev = h["axial_strain"] * 1e3, h["lateral_strain"] * 1e3, h["volumetric_strain"] * 1e3
    lateral = np.asarray(h.get("lateral_stress", np.zeros_like(ea)), dtype=float)  # (S,) σ3, Pa
    # (S,) the stress drawn, Pa: σ1, or a biaxial test's deviator σ1 − σ3
    stress = h["axial_stress"] - lateral if biaxial else h["axial_stress"]
    at = " (σ1)" if biaxial else ""  # a biaxial threshold's label gives its σ1, drawn at σ1 − σ3
    fig = Figure(figsize=(17, 8.5))
    ax = layout(fig)
    a = ax["main"]
    a.plot(ea, stress / 1e6, "k-", label="axial ε_a")
    a.plot(el, stress / 1e6, "b-", label="lateral ε_l")
    a.plot(ev, stress / 1e6, "g-", label="volumetric ε_v")
    for key, colour, name in MARKED:
        v = th.get(key)
        if v is not None and np.isfinite(v):
            a.axhline(
                (v - sigma3) / 1e6,
                color=colour,
                lw=0.8,
                ls="--",
                label=f"{name} {v / 1e6:.0f} MPa{at}",
            )
    lo, hi = th.get("elastic_low", np.nan), th.get("elastic_high", np.nan)
    if lo is not None and hi is not None and np.isfinite(lo) and np.isfinite(hi):
        a.axhspan((lo - sigma3) / 1e6, (hi - sigma3) / 1e6, color="0.9", zorder=0,
                  label="elastic window")  # fmt: skip
    a.set_xlabel("strain [10⁻³]")
    a.set_ylabel("deviator stress σ1 − σ3 [MPa]" if biaxial else "axial stress σ1 [MPa]")
    title = f"{s['rock']} {s['test']}: σc {th['peak_stress'] / 1e6:.1f} MPa"
    if biaxial:
        title += f" at σ3 {sigma3 / 1e6:.1f} MPa"
    if th.get("E") is not None and np.isfinite(th["E"]):
        title += f", E {th['E'] / 1e9:.1f} GPa"
    if th.get("nu") is not None and np.isfinite(th["nu"]):
        title += f", ν {th['nu']:.3f}"
    a.set_title(title, fontsize=9)
    a.legend(fontsize=6)
    a = ax["second"]
    a.plot(ea, ev, "g-")
    a.set_xlabel("axial strain [10⁻³]")
    a.set_ylabel("volumetric strain ε_a + ε_l [10⁻³]")
    a.set_title("volumetric strain (reversal = σcd)", fontsize=9)
    level_name = "(σ1 − σ3) over its peak" if biaxial else "σ1/σc"
    shared_panels(ax, res, stress, "axial strain [10⁻³]", level_name, sigma3)
    fig.tight_layout()
    return fig
