"""The loading loop of the compression protocols: platens driven at a strain rate (ramped), the
engine stepping in chunks, one history sample per chunk, until the post-peak stop."""

from __future__ import annotations

from collections.abc import Callable

from tqdm import tqdm

from gbmpp.engine import SimulationError
from gbmpp.engine.density_scaling import rescale_if_spread
from gbmpp.io.vtk import snapshot
from gbmpp.protocols.control import Control
from gbmpp.protocols.eta import steps_left
from gbmpp.protocols.history import Column
from gbmpp.protocols.platens import Loading
from gbmpp.protocols.state import TestState

MIN_SAMPLES = 20  # no post-peak stop before this many samples


def drive(
    state: TestState,
    *,
    progress: bool,
    label: str,
    before_chunk: Callable[[Loading], float] | None = None,
    control: Control | None = None,
) -> str:
    """Load `state` (its params hold strain_rate, stop_fraction, max_strain, chunk, ramp_steps,
    snapshots) until the stress falls below stop_fraction × peak
    after the peak, or the axial strain reaches max_strain. Returns why it stopped.
    `before_chunk` (optional) runs before every chunk and returns the lateral stress to record
    (biaxial servo). With density_scaling in the params, the densities are scaled again before a
    chunk whenever the springs have drifted from the last scaling (rescale_if_spread). A VTK
    snapshot is kept before loading begins (strain 0), at the first sample past each snapshot
    strain, and at the end. Everything the loop needs is read from the
    state, so a test resumed from a checkpoint (`control` polls between chunks) continues
    exactly as it would have."""
    load, p = state.load, state.params
    chunk, ramp_steps = int(p["chunk"]), int(p["ramp_steps"])
    stop_fraction, max_strain = float(p["stop_fraction"]), float(p["max_strain"])
    sim = load.sim
    rescale = bool(p.get("density_scaling", False))  # keep the discs' limits equal under load
    if not load.snapshots and sim.step == load.start_step:  # the state before loading: strain 0
        load.snapshots.append((0.0, snapshot(sim)))
        load.initial_snapshot = True
    taken = len(load.snapshots) - int(load.initial_snapshot)  # of the requested strains
    pending = sorted(float(e) for e in p["snapshots"])[taken:]
    speed = 0.5 * float(p["strain_rate"]) * load.height0  # each platen
    # the first sample is the state before loading: not a peak
    stresses = load.history["axial_stress"].values
    peak = float(stresses[1:].max()) if len(stresses) > 1 else 0.0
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
            if rescale:
                rescale_if_spread(sim)
            sim.run(chunk)
            bar.update(chunk)
            row = load.sample(lateral)
            while pending and row["axial_strain"] >= pending[0]:
                load.snapshots.append((row["axial_strain"], snapshot(sim)))
                pending.pop(0)
            s = row["axial_stress"]
            peak = max(peak, s)
            _estimate(bar, load.history, label, stop_fraction, max_strain)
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


def _estimate(
    bar: tqdm, history: dict[str, Column], label: str, stop_fraction: float, max_strain: float
) -> None:
    """The bar's total (so its ETA) from steps_left: "≤" in its label while it is a bound."""
    if bar.disable:
        return
    left = steps_left(
        history["step"].values,
        history["axial_strain"].values,
        history["axial_stress"].values,
        stop_fraction=stop_fraction,
        max_strain=max_strain,
    )
    if left is not None:
        bar.total = bar.n + left[0]
        bar.set_description(f"{label} (total ≤ max strain)" if left[1] else label, refresh=False)
