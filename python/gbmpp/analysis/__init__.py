"""Analysis of lab-test histories: elastic constants and crack thresholds."""

from gbmpp.analysis.thresholds import Thresholds, analyse_compression

__all__ = ["Thresholds", "analyse_compression"]
