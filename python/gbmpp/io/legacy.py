"""Names gbmpp 0.1.0 wrote and their current ones, so that its output folders and checkpoints
still load (docs/vocabulary.md, "Renamed since 0.1.0")."""

from __future__ import annotations

from typing import Any

import numpy as np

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


def renamed(table: dict[str, Any], names: dict[str, str]) -> dict[str, Any]:
    """`table` with every old key of `names` under its new name (other keys unchanged)."""
    return {names.get(k, k): v for k, v in table.items()}


def upgrade_history(history: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return renamed(history, HISTORY_0_1)


def upgrade_summary(summary: dict[str, Any]) -> dict[str, Any]:
    """A 0.1.0 summary's ``cracks`` table as the flat crack counts of now."""
    cracks = summary.get("cracks")
    if not isinstance(cracks, dict):
        return summary
    flat = {k: v for k, v in summary.items() if k != "cracks"}
    return flat | renamed(cracks, SUMMARY_CRACKS_0_1)
