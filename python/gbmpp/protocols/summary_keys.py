"""Every test's summary has the same keys (docs/vocabulary.md, "A test's summary"): the common
ones of base_summary, then each test's own, NaN (null in summary.json) where a number does not
apply to the test (a UCS's tensile strength, a Brazilian test's E) and None where a table, a text
or a sample index does not. The ``thresholds`` and ``specimen`` tables likewise hold every
test's keys."""

from __future__ import annotations

import math
from typing import Any

from gbmpp.analysis.thresholds import THRESHOLDS

# numbers past the common ones, in summary.json's order
TEST_NUMBERS = (
    "peak_stress_pa",
    "youngs_modulus_pa",
    "poisson_ratio",
    "crack_initiation_pa",
    "crack_damage_pa",
    "tensile_strength_pa",
    "peak_force_n",
    "max_stress_pa",
    "confinement_pa",
)
# tables and text past the common ones (None where they do not apply)
TEST_TABLES = (
    "platen_imbalance_before_peak",
    "confinement_error_before_peak",
    "thresholds",
    "specimen",
    "interpretation",
)
# the thresholds table: a compression test's, then the Brazilian test's maximum
THRESHOLD_KEYS = ("peak_stress", "peak_index", *list(THRESHOLDS)[1:], "max_stress", "max_index")
SPECIMEN_KEYS = ("width_m", "height_m", "diameter_m")  # m; a disc's diameter, a prism's sides


def complete(summary: dict[str, Any]) -> dict[str, Any]:
    """`summary` with every key of TEST_NUMBERS and TEST_TABLES (and of the thresholds and
    specimen tables) present; a key outside them and the common ones is a programming error,
    which the tests catch (tests/python/test_protocols.py compares the tests' key sets)."""
    own = (*TEST_NUMBERS, *TEST_TABLES)
    out = {k: v for k, v in summary.items() if k not in own}  # the common keys, in their order
    out |= {k: summary.get(k, math.nan) for k in TEST_NUMBERS}
    out |= {k: summary.get(k) for k in TEST_TABLES}
    given = out["thresholds"] or {}
    # a value that does not apply: NaN, an index None (a sample index is no float)
    out["thresholds"] = {
        k: given.get(k, None if k.endswith("_index") else math.nan) for k in THRESHOLD_KEYS
    }
    size = out["specimen"] or {}
    out["specimen"] = {k: size.get(k, math.nan) for k in SPECIMEN_KEYS}
    return out
