"""Pictures: the specimen, a test's report, a study's figure. Each ``*_figure`` function returns a
matplotlib Figure (no backend is chosen: they draw in a notebook as well as into files); each
``plot_*`` function writes its figure to a PNG."""

from gbmpp.viz.report import plot_report, report_figure
from gbmpp.viz.specimen import plot_specimen, specimen_figure
from gbmpp.viz.study import plot_study, study_figure

__all__ = [
    "plot_report",
    "plot_specimen",
    "plot_study",
    "report_figure",
    "specimen_figure",
    "study_figure",
]
