"""Platen loading shared by the compression protocols: two rigid frictionless platens driven
at a strain rate (ramped), the engine stepping in chunks, one history sample per chunk.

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

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from tqdm import tqdm

from gbmpp._core import SimulationError
from gbmpp.simulation import Simulation
from gbmpp.vtk import snapshot

MIN_SAMPLES = 20  # no post-peak stop before this many samples

HISTORY_KEYS = ("step", "time", "axial_strain", "lateral_strain", "volumetric_strain",
                "axial_stress", "lateral_stress", "platen_imbalance", "kinetic_energy",
                "cracks", "cracks_pb_tension", "cracks_pb_shear", "cracks_sj_tension",
                "cracks_sj_shear")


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
    crack_base: dict[str, int] = field(default_factory=dict)  # counts when loading began
    history: dict[str, list[float]] = field(default_factory=lambda: {k: [] for k in HISTORY_KEYS})

    def gap(self) -> float:
        return self.sim.wall(self.top)["point"][1] - self.sim.wall(self.bottom)["point"][1]

    def sample(self, lateral_stress: float = 0.0) -> dict[str, float]:
        sim = self.sim
        f = sim.wall_forces()
        f_bot, f_top = abs(f[self.bottom, 1]), abs(f[self.top, 1])
        thickness = sim._core.thickness
        axial = 0.5 * (f_bot + f_top) / (self.width0 * thickness)
        if self.side_walls is not None:  # biaxial: the servo walls are the specimen's sides
            left, right = self.side_walls
            width = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
        else:
            x = np.array(sim.positions)[:, 0]
            width = x[self.gauge_right].mean() - x[self.gauge_left].mean()
        gauge0 = self.gauge0
        row = {
            "step": sim.step, "time": sim.time,
            "axial_strain": (self.height0 - self.gap()) / self.height0,
            "lateral_strain": -(width - gauge0) / gauge0,
            "axial_stress": axial, "lateral_stress": lateral_stress,
            "platen_imbalance": abs(f_top - f_bot) / max(0.5 * (f_top + f_bot), 1e-300),
            "kinetic_energy": float(0.5 * np.sum(np.array(sim.masses)
                                                 * np.sum(np.array(sim.velocities) ** 2, 1))),
        }
        row["volumetric_strain"] = row["axial_strain"] + row["lateral_strain"]
        c = {k: v - self.crack_base.get(k, 0) for k, v in sim.crack_counts().items()}
        row.update(cracks=c["total"], cracks_pb_tension=c["parallel_bond_tension"],
                   cracks_pb_shear=c["parallel_bond_shear"],
                   cracks_sj_tension=c["smooth_joint_tension"],
                   cracks_sj_shear=c["smooth_joint_shear"])
        for k in HISTORY_KEYS:
            self.history[k].append(float(row[k]))
        return row

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.array(v) for k, v in self.history.items()}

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
            self.gauge0 = (self.sim.wall(right)["point"][0] - self.sim.wall(left)["point"][0])
        self.start_step = self.sim.step
        self.crack_base = self.sim.crack_counts()  # cracks of the consolidation are not counted
        self.history = {k: [] for k in HISTORY_KEYS}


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


def drive(state: Any, *, progress: bool, label: str,
          before_chunk: Callable[[Loading], float] | None = None,
          control: Any = None) -> str:
    """Load `state` (a protocols.state.TestState; its params hold strain_rate, stop_fraction,
    max_strain, chunk, ramp_steps, snapshots) until the stress falls below stop_fraction × peak
    after the peak, or the axial strain reaches max_strain. Returns why it stopped.
    `before_chunk` (optional) runs before every chunk and returns the lateral stress to record
    (biaxial servo). A VTK snapshot is kept at the first sample past each snapshot strain, and
    at the end. Everything the loop needs is read from the state, so a test resumed from a
    checkpoint (`control` polls between chunks) continues exactly as it would have."""
    load, p = state.load, state.params
    chunk, ramp_steps = int(p["chunk"]), int(p["ramp_steps"])
    stop_fraction, max_strain = float(p["stop_fraction"]), float(p["max_strain"])
    pending = sorted(float(e) for e in p["snapshots"])[len(load.snapshots):]
    sim = load.sim
    speed = 0.5 * float(p["strain_rate"]) * load.height0  # each platen
    # the first sample is the state before loading: not a peak
    peak = max(load.history["axial_stress"][1:], default=0.0)
    bar = tqdm(desc=label, unit="step", disable=not progress, leave=False, mininterval=1.0)
    reason = "max_strain"
    try:
        while True:
            if control is not None:
                control.poll(state)
            done = sim.step - load.start_step
            ramp = min(1.0, (done + chunk) / ramp_steps) if ramp_steps > 0 else 1.0
            sim.set_wall_velocity(load.bottom, (0.0, speed * ramp))
            sim.set_wall_velocity(load.top, (0.0, -speed * ramp))
            lateral = before_chunk(load) if before_chunk else 0.0
            sim.run(chunk)
            bar.update(chunk)
            row = load.sample(lateral)
            while pending and row["axial_strain"] >= pending[0]:
                load.snapshots.append((row["axial_strain"], snapshot(sim)))
                pending.pop(0)
            s = row["axial_stress"]
            peak = max(peak, s)
            bar.set_postfix(stress_mpa=f"{s / 1e6:.1f}", strain=f"{row['axial_strain']:.2e}")
            # after enough samples to analyse (a seating blip at the start is not a peak)
            if len(load.history["step"]) >= MIN_SAMPLES and s < stop_fraction * peak:
                reason = "post_peak"
                break
            if row["axial_strain"] >= max_strain:
                break
    except SimulationError as err:
        err.state = state  # the caller can keep the partial results
        raise
    finally:
        bar.close()
        load.snapshots.append((load.history["axial_strain"][-1], snapshot(sim)))
        sim.set_wall_velocity(load.bottom, (0.0, 0.0))
        sim.set_wall_velocity(load.top, (0.0, 0.0))
    return reason
