"""The PNG report of a test, one layout per kind of test: a compression test (UCS; biaxial on
its deviator σ1 − σ3, gbmpp.viz.report_compression) and the Brazilian test
(gbmpp.viz.report_brazilian). Both draw the panels of gbmpp.viz.panels: cracks by family and
mode, the crack map over the grains, the crack directions, the cracking rate before the peak and
the fragments at the end."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from gbmpp.viz.report_brazilian import brazilian_figure
from gbmpp.viz.report_compression import compression_figure
from gbmpp.viz.report_layout import Result


def plot_report(res: Result, path: str | Path, dpi: int = 150) -> Path:
    """Write report_figure(res) as a PNG."""
    path = Path(path)
    report_figure(res).savefig(path, dpi=dpi)
    return path


def report_figure(res: Result) -> Figure:
    """The report of `res`'s test: the Brazilian layout for a Brazilian test, the compression
    layout for the others."""
    if res.summary.get("test") == "brazilian":
        return brazilian_figure(res)
    return compression_figure(res)
