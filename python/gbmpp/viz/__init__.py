"""Pictures: the specimen, a test's report, a study's figure. Each ``*_figure`` function returns a
matplotlib Figure (no backend is chosen: they draw in a notebook as well as into files); each
``plot_*`` function writes its figure to a PNG; ``report_html`` is a test's report as one
self-contained page (report.html)."""

from gbmpp.viz.html import report_html, write_report_html
from gbmpp.viz.report import plot_report, report_figure
from gbmpp.viz.specimen import plot_specimen, specimen_figure
from gbmpp.viz.study import plot_study, study_figure

__all__ = [
    "plot_report",
    "plot_specimen",
    "plot_study",
    "report_figure",
    "report_html",
    "specimen_figure",
    "study_figure",
    "write_report_html",
]
