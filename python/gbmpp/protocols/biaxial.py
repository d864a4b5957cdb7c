"""Biaxial test (the 2D triaxial): side walls servo-controlled to the confinement σ3 (PFC's wall
servo, every step in the engine), consolidation, then axial loading by the platens as in UCS."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from gbmpp.analysis import analyse_compression
from gbmpp.analysis.quasi_static import imbalance, spread
from gbmpp.genesis import Specimen
from gbmpp.io.results import TestResult
from gbmpp.protocols.common import (
    Protocol,
    base_summary,
    cracks_since,
    loading_params,
    quasi_static_notes,
    scale_for_test,
    validate,
)
from gbmpp.protocols.control import Control
from gbmpp.protocols.loading import drive
from gbmpp.protocols.platens import Loading
from gbmpp.protocols.state import TestState
from gbmpp.protocols.summary_keys import complete

CONFINEMENT_TOLERANCE = 0.01  # σ3 held within 1 % while loading
CONSOLIDATION_CHUNKS = 400  # at most this many chunks to reach σ1 = σ3 = confinement


def _side_walls(spec: Specimen) -> tuple[int, int]:
    sim = spec.sim
    pos, r = np.array(sim.positions), np.array(sim.radii)
    left = sim.add_wall((float(np.min(pos[:, 0] - r)), 0.0), (1.0, 0.0))
    right = sim.add_wall((float(np.max(pos[:, 0] + r)), 0.0), (-1.0, 0.0))
    return left, right


def biaxial(
    spec: Specimen,
    confinement: float,
    *,
    strain_rate: float = 1.0,
    stop_fraction: float = 0.8,
    max_strain: float = 0.03,
    chunk: int = 200,
    ramp_steps: int = 2000,
    servo_gain: float = 0.5,
    density_scaling: bool = False,
    progress: bool = False,
    snapshots: Sequence[float] = (),
    control: Control | None = None,
) -> TestResult:
    """Consolidate a rectangular specimen to σ3 = `confinement` (Pa) on all sides, then load it
    axially while the side walls keep σ3. Strains count from the end of consolidation.
    `control` (optional) checkpoints the running test and honours stop requests.
    density_scaling: as for ucs (gbmpp.engine.density_scaling)."""
    state = start_biaxial(
        spec,
        confinement,
        strain_rate=strain_rate,
        stop_fraction=stop_fraction,
        max_strain=max_strain,
        chunk=chunk,
        ramp_steps=ramp_steps,
        servo_gain=servo_gain,
        snapshots=snapshots,
        density_scaling=density_scaling,
    )
    return advance_biaxial(state, control=control, progress=progress)


def start_biaxial(
    spec: Specimen, confinement: float, *, servo_gain: float = 0.5, **params: Any
) -> TestState:
    """Validate the arguments and put the four walls on the specimen."""
    if spec.outline.kind != "rectangle":
        raise ValueError(f"a biaxial test needs a rectangular specimen, got {spec.outline.kind!r}")
    confinement = validate("confinement", confinement, 0.0, 1e9)
    servo_gain = validate("servo_gain", servo_gain, 0.0, 0.99)
    p = loading_params(**params)
    left, right = _side_walls(spec)
    load = Loading.start(spec.sim, side_walls=(left, right))
    scale_for_test(spec, p)
    # the sides move out at about ν·ε̇·W while loading: allow the servo 4× the platens' speed
    vmax = 2.0 * p["strain_rate"] * max(load.height0, load.width0)
    p |= {"confinement": confinement, "servo_gain": servo_gain, "servo_vmax": vmax}
    return TestState("biaxial", p, spec, load, "consolidation", {"chunk": 0})


def _servo_sides(state: TestState, ld: Loading) -> float:
    """Side-wall targets for the current height; returns the σ3 they measure now."""
    sim, p = ld.sim, state.params
    left, right = ld.sides()
    thickness = sim.thickness
    height = ld.gap()
    for w in (left, right):
        sim.servo_wall(w, p["confinement"] * height * thickness, p["servo_vmax"], p["servo_gain"])
    f = sim.wall_forces()
    return 0.5 * (abs(f[left, 0]) + abs(f[right, 0])) / (height * thickness)


def _consolidate(state: TestState, control: Control | None) -> None:
    """The platens servo too, until σ1 and σ3 sit within 1 % of the confinement."""
    load, p = state.load, state.params
    sim = load.sim
    left, right = load.sides()
    thickness = sim.thickness
    confinement = p["confinement"]
    while state.stage_data["chunk"] < CONSOLIDATION_CHUNKS:
        if control is not None:
            control.poll(state)
        width = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
        _servo_sides(state, load)
        for w in (load.bottom, load.top):
            sim.servo_wall(w, confinement * width * thickness, p["servo_vmax"], p["servo_gain"])
        sim.run(p["chunk"])
        state.stage_data["chunk"] += 1
        f = sim.wall_forces()
        s1 = 0.5 * (abs(f[load.bottom, 1]) + abs(f[load.top, 1])) / (width * thickness)
        s3 = 0.5 * (abs(f[left, 0]) + abs(f[right, 0])) / (load.gap() * thickness)
        if abs(s1 / confinement - 1) < 0.01 and abs(s3 / confinement - 1) < 0.01:
            break
    for w in (load.bottom, load.top):
        sim.stop_servo(w)
    load.width0 = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
    load.restart_history()
    load.sample(_servo_sides(state, load))
    state.stage = "loading"


def advance_biaxial(
    state: TestState, *, control: Control | None = None, progress: bool = False
) -> TestResult:
    """Consolidate (if not done yet) and load from wherever `state` is to the end."""
    if state.stage == "consolidation":
        _consolidate(state, control)
    reason = drive(
        state,
        progress=progress,
        label=f"biaxial σ3 = {state.params['confinement'] / 1e6:g} MPa",
        before_chunk=lambda ld: _servo_sides(state, ld),
        control=control,
    )
    return finish_biaxial(state, reason)


def finish_biaxial(state: TestState, reason: str) -> TestResult:
    spec, load = state.spec, state.load
    confinement = state.params["confinement"]
    for w in load.sides():
        spec.sim.stop_servo(w)
    h = load.arrays()
    th = analyse_compression(
        h["axial_strain"],
        h["lateral_strain"],
        h["axial_stress"],
        h["cracks"],
        confinement=confinement,
    )
    notes = quasi_static_notes(h, th.peak_index, spec)
    # like the platen imbalance, single samples right after a crack event spike: the 95th
    # percentile is judged, the maximum reported (docs/theory.md, "Figures behind the code")
    err = np.abs(h["lateral_stress"][1 : th.peak_index + 1] / confinement - 1)
    held = spread(err)
    if held is not None and held["p95"] > CONFINEMENT_TOLERANCE:
        notes.append(
            f"the side walls held σ3 only within {100 * held['p95']:.2f} % (95th "
            f"percentile) before peak (target {100 * CONFINEMENT_TOLERANCE:.0f} %)"
        )
    cracks = cracks_since(load)
    summary = complete(
        base_summary(state, cracks, reason, notes)
        | th.summary()
        | {
            "confinement_pa": confinement,
            "confinement_error_before_peak": held,
            "platen_imbalance_before_peak": imbalance(h, th.peak_index),
            "specimen": {"width_m": load.width0, "height_m": load.height0},
            "interpretation": "2D (plane stress): E and ν are the specimen's in-plane moduli, "
            "from the deviator σ1 − σ3",
        }
    )
    return TestResult(summary, h, cracks, spec, summary["warnings"], load.snapshots)


PROTOCOL: Protocol = Protocol("biaxial", "rectangle", biaxial, advance_biaxial, finish_biaxial)
