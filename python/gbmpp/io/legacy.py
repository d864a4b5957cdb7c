"""Names gbmpp 0.1.0 wrote and their current ones, so that its output folders and checkpoints
still load (docs/vocabulary.md, "Renamed since 0.1.0")."""

from __future__ import annotations

from typing import Any

import numpy as np

from gbmpp.analysis import analyse_compression

# history columns (history.csv, results.h5, test checkpoints)
HISTORY_0_1 = {
    "cracks_pb_tension": "cracks_parallel_bond_tension",
    "cracks_pb_shear": "cracks_parallel_bond_shear",
    "cracks_sj_tension": "cracks_smooth_joint_tension",
    "cracks_sj_shear": "cracks_smooth_joint_shear",
}
# the summary's "cracks" table, now flat keys
SUMMARY_CRACKS_0_1 = {
    "total": "cracks",
    "tensile": "cracks_tension",
    "shear": "cracks_shear",
    "intragrain": "cracks_parallel_bond",
    "grain_boundary": "cracks_smooth_joint",
}
# Simulation.crack_counts() keys (a test checkpoint's crack base)
CRACK_COUNTS_0_1 = {
    "total": "cracks",
    "parallel_bond_tension": "cracks_parallel_bond_tension",
    "parallel_bond_shear": "cracks_parallel_bond_shear",
    "smooth_joint_tension": "cracks_smooth_joint_tension",
    "smooth_joint_shear": "cracks_smooth_joint_shear",
}


# the arrays of a VTK snapshot (test checkpoints)
SNAPSHOT_0_1 = {"grain": "grains", "mineral": "minerals"}
# the summary's values whose definitions changed after 0.1.0
PRIMARY_KEYS = ("youngs_modulus_pa", "poisson_ratio", "crack_initiation_pa", "crack_damage_pa")


def renamed(table: dict[str, Any], names: dict[str, str]) -> dict[str, Any]:
    """`table` with every old key of `names` under its new name (other keys unchanged)."""
    return {names.get(k, k): v for k, v in table.items()}


def upgrade_history(history: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return renamed(history, HISTORY_0_1)


def upgrade_summary(summary: Any, history: dict[str, np.ndarray]) -> dict[str, Any]:
    """A 0.1.0 summary with the flat crack counts of now and, for a compression test, its
    thresholds picked again from its `history` by the current definitions (docs/thresholds.md);
    its own values stay under ``thresholds_0_1``."""
    if not isinstance(summary, dict):
        return summary  # not a summary: the reader says so
    cracks = summary.get("cracks")
    if isinstance(cracks, dict):
        summary = {k: v for k, v in summary.items() if k != "cracks"} | renamed(
            cracks, SUMMARY_CRACKS_0_1
        )
    old = summary.get("thresholds")
    if summary.get("test") not in ("ucs", "biaxial") or not isinstance(old, dict):
        return summary
    columns = ("axial_strain", "lateral_strain", "axial_stress", "cracks")
    if "ci_lsr_area" not in old or not all(c in history for c in columns):
        return summary  # 0.1.0 wrote ci_lsr_area, the current definitions do not
    th = analyse_compression(
        *(history[c] for c in columns), confinement=summary.get("confinement_pa", 0.0)
    )
    kept = {k: summary[k] for k in PRIMARY_KEYS if k in summary}
    return summary | th.summary() | {"thresholds_0_1": old | kept}
