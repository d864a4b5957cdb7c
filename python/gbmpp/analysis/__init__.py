"""Analysis of lab-test histories: elastic constants, crack thresholds, the failure point."""

from gbmpp.analysis.failure import first_failure
from gbmpp.analysis.thresholds import (
    PRIMARY,
    THRESHOLD_STRESSES,
    THRESHOLDS,
    Thresholds,
    analyse_compression,
)

__all__ = [
    "PRIMARY",
    "THRESHOLDS",
    "THRESHOLD_STRESSES",
    "Thresholds",
    "analyse_compression",
    "first_failure",
]
