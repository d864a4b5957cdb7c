"""Platens shared by the compression protocols: two rigid frictionless walls on the specimen's
ends, the side gauges, and one history sample per chunk (gbmpp.protocols.loading drives them).

Measurements (compression positive):
- axial stress σ1 = ½(|F_top| + |F_bottom|)/(W₀·t), W₀ the initial specimen width;
- axial strain ε_a = (H₀ − H)/H₀ from the platen gap;
- lateral strain ε_l = −(W − W₀)/W₀ (extension negative), W = x̄_right − x̄_left from the mean
  x of the discs forming each side of the specimen within the middle half of its height (gauge
  discs, chosen at the start);
- platen force imbalance |F_top − F_bottom|/mean and the kinetic energy, for the
  quasi-static check.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gbmpp.engine import Simulation
from gbmpp.engine.vocabulary import BY_FAMILY_AND_MODE
from gbmpp.protocols.history import Column, empty_history

# the history's columns (docs/vocabulary.md gives their units); crack counts by family and mode
HISTORY_KEYS = (
    "step",
    "time",
    "axial_strain",
    "lateral_strain",
    "volumetric_strain",
    "axial_stress",
    "lateral_stress",
    "platen_imbalance",
    "kinetic_energy",
    "cracks",
    *BY_FAMILY_AND_MODE,
)


@dataclass
class Loading:
    """State of a platen test while it runs."""

    sim: Simulation
    width0: float  # m, specimen width used for the stress
    height0: float  # m, initial platen gap
    bottom: int  # wall indices
    top: int
    gauge_left: np.ndarray  # disc rows on each side at mid-height
    gauge_right: np.ndarray
    gauge0: float  # m, initial x̄_right − x̄_left
    start_step: int  # engine step when loading began
    side_walls: tuple[int, int] | None = None  # (left, right) servo walls of a biaxial test
    snapshots: list[tuple[float, dict[str, np.ndarray]]] = field(default_factory=list)
    initial_snapshot: bool = False  # snapshots[0] is the state when loading began (strain 0)
    crack_base: dict[str, int] = field(default_factory=dict)  # counts when loading began
    history: dict[str, Column] = field(default_factory=lambda: empty_history(HISTORY_KEYS))

    def sides(self) -> tuple[int, int]:
        """The (left, right) side walls of a biaxial test (ValueError for a test without)."""
        if self.side_walls is None:
            raise ValueError("this test has no side walls (only a biaxial test has)")
        return self.side_walls

    def gap(self) -> float:
        return self.sim.wall(self.top)["point"][1] - self.sim.wall(self.bottom)["point"][1]

    def sample(self, lateral_stress: float = 0.0) -> dict[str, float]:
        sim = self.sim
        f = sim.wall_forces()
        f_bot, f_top = abs(f[self.bottom, 1]), abs(f[self.top, 1])
        thickness = sim.thickness
        axial = 0.5 * (f_bot + f_top) / (self.width0 * thickness)
        if self.side_walls is not None:  # biaxial: the servo walls are the specimen's sides
            left, right = self.side_walls
            width = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
        else:
            x = np.array(sim.positions)[:, 0]
            width = x[self.gauge_right].mean() - x[self.gauge_left].mean()
        gauge0 = self.gauge0
        row = {
            "step": sim.step,
            "time": sim.time,
            "axial_strain": (self.height0 - self.gap()) / self.height0,
            "lateral_strain": -(width - gauge0) / gauge0,
            "axial_stress": axial,
            "lateral_stress": lateral_stress,
            "platen_imbalance": abs(f_top - f_bot) / max(0.5 * (f_top + f_bot), 1e-300),
            "kinetic_energy": float(
                0.5 * np.sum(np.array(sim.masses) * np.sum(np.array(sim.velocities) ** 2, 1))
            ),
        }
        row["volumetric_strain"] = row["axial_strain"] + row["lateral_strain"]
        # cracks since loading began (a biaxial test's consolidation ones are its crack_base)
        row |= {k: v - self.crack_base.get(k, 0) for k, v in sim.crack_counts().items()}
        for k in HISTORY_KEYS:
            self.history[k].append(float(row[k]))
        return row

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: v.values.copy() for k, v in self.history.items()}

    @classmethod
    def start(cls, sim: Simulation, side_walls: tuple[int, int] | None = None) -> Loading:
        """Platens on the specimen, gauges on its sides (or its side walls), history empty."""
        bottom, top, height0, width0, _ = add_platens(sim)
        left, right = side_gauges(sim)
        if side_walls is not None:
            gauge0 = sim.wall(side_walls[1])["point"][0] - sim.wall(side_walls[0])["point"][0]
        else:
            x = np.array(sim.positions)[:, 0]
            gauge0 = float(x[right].mean() - x[left].mean())
        return cls(sim, width0, height0, bottom, top, left, right, gauge0, sim.step, side_walls)

    def restart_history(self) -> None:
        """Count strains from now (after a consolidation stage)."""
        self.height0 = self.gap()
        if self.side_walls is not None:
            left, right = self.side_walls
            self.gauge0 = self.sim.wall(right)["point"][0] - self.sim.wall(left)["point"][0]
        self.start_step = self.sim.step
        self.crack_base = self.sim.crack_counts()  # cracks of the consolidation are not counted
        self.history = empty_history(HISTORY_KEYS)


def add_platens(sim: Simulation) -> tuple[int, int, float, float, float]:
    """Two frictionless platens touching the specimen's bottom and top; returns their wall
    indices, the initial gap, the specimen width and its left edge."""
    pos, r = np.array(sim.positions), np.array(sim.radii)
    y_lo, y_hi = float(np.min(pos[:, 1] - r)), float(np.max(pos[:, 1] + r))
    x_lo, x_hi = float(np.min(pos[:, 0] - r)), float(np.max(pos[:, 0] + r))
    bottom = sim.add_wall((0.0, y_lo), (0.0, 1.0))
    top = sim.add_wall((0.0, y_hi), (0.0, -1.0))
    return bottom, top, y_hi - y_lo, x_hi - x_lo, x_lo


def side_gauges(sim: Simulation, band: float = 0.25) -> tuple[np.ndarray, np.ndarray]:
    """Disc rows on the left and right sides (within one largest diameter of the edge) in the
    middle half of the height (|y − y_mid| ≤ band·H)."""
    pos, r = np.array(sim.positions), np.array(sim.radii)
    y_mid = 0.5 * (np.min(pos[:, 1] - r) + np.max(pos[:, 1] + r))
    height = np.max(pos[:, 1] + r) - np.min(pos[:, 1] - r)
    mid = np.abs(pos[:, 1] - y_mid) <= band * height
    reach = 2 * r.max()
    left = np.flatnonzero(mid & (pos[:, 0] - r <= np.min(pos[:, 0] - r) + reach))
    right = np.flatnonzero(mid & (pos[:, 0] + r >= np.max(pos[:, 0] + r) - reach))
    return left, right
