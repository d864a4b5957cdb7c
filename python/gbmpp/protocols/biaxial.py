"""Biaxial test (the 2D triaxial): side walls servo-controlled to the confinement σ3 (PFC's wall
servo, every step in the engine), consolidation, then axial loading by the platens as in UCS."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from gbmpp.analysis import analyse_compression
from gbmpp.protocols.checks import (
    base_summary,
    check_steps,
    cracks_since,
    imbalance,
    quasi_static,
    spread,
    validate,
)
from gbmpp.protocols.platens import Loading, drive
from gbmpp.results import TestResult
from gbmpp.specimen import Specimen

CONFINEMENT_TOLERANCE = 0.01  # σ3 held within 1 % while loading


def _side_walls(spec: Specimen) -> tuple[int, int]:
    sim = spec.sim
    pos, r = np.array(sim.positions), np.array(sim.radii)
    left = sim.add_wall((float(np.min(pos[:, 0] - r)), 0.0), (1.0, 0.0))
    right = sim.add_wall((float(np.max(pos[:, 0] + r)), 0.0), (-1.0, 0.0))
    return left, right


def biaxial(spec: Specimen, confinement: float, *, strain_rate: float = 1.0,
            stop_fraction: float = 0.8, max_strain: float = 0.03, chunk: int = 200,
            ramp_steps: int = 2000, servo_gain: float = 0.5, progress: bool = False,
            snapshots: Sequence[float] = ()) -> TestResult:
    """Consolidate a rectangular specimen to σ3 = `confinement` (Pa) on all sides, then load it
    axially while the side walls keep σ3. Strains count from the end of consolidation."""
    if spec.outline.kind != "rectangle":
        raise ValueError(f"a biaxial test needs a rectangular specimen, got {spec.outline.kind!r}")
    confinement = validate("confinement", confinement, 0.0, 1e9)
    strain_rate = validate("strain_rate", strain_rate, 0.0, 100.0)
    check_steps(chunk, ramp_steps)
    stop_fraction = validate("stop_fraction", stop_fraction, 0.0, 1.0)
    max_strain = validate("max_strain", max_strain, 0.0, 0.5)
    servo_gain = validate("servo_gain", servo_gain, 0.0, 0.99)
    t0 = time.perf_counter()
    sim = spec.sim
    left, right = _side_walls(spec)
    load = Loading.start(sim, side_walls=(left, right))
    thickness = sim._core.thickness
    # the sides move out at about ν·ε̇·W while loading: allow the servo 4× the platens' speed
    vmax = 2.0 * strain_rate * max(load.height0, load.width0)

    def servo_sides(ld: Loading) -> float:
        height = ld.gap()
        for w in (left, right):
            sim.servo_wall(w, confinement * height * thickness, vmax, servo_gain)
        f = sim.wall_forces()
        return 0.5 * (abs(f[left, 0]) + abs(f[right, 0])) / (height * thickness)

    # consolidation: the platens servo too, until σ1 and σ3 sit within 1 % of the confinement
    width = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
    for _ in range(400):
        servo_sides(load)
        for w in (load.bottom, load.top):
            sim.servo_wall(w, confinement * width * thickness, vmax, servo_gain)
        sim.run(chunk)
        f = sim.wall_forces()
        s1 = 0.5 * (abs(f[load.bottom, 1]) + abs(f[load.top, 1])) / (width * thickness)
        s3 = 0.5 * (abs(f[left, 0]) + abs(f[right, 0])) / (load.gap() * thickness)
        width = sim.wall(right)["point"][0] - sim.wall(left)["point"][0]
        if abs(s1 / confinement - 1) < 0.01 and abs(s3 / confinement - 1) < 0.01:
            break
    for w in (load.bottom, load.top):
        sim.stop_servo(w)
    load.width0 = width
    load.restart_history()
    load.sample(servo_sides(load))
    reason = drive(load, strain_rate=strain_rate, stop_fraction=stop_fraction,
                   max_strain=max_strain, chunk=chunk, ramp_steps=ramp_steps, progress=progress,
                   snapshot_strains=snapshots,
                   label=f"biaxial σ3 = {confinement / 1e6:g} MPa", before_chunk=servo_sides)
    for w in (left, right):
        sim.stop_servo(w)
    h = load.arrays()
    th = analyse_compression(h["axial_strain"], h["lateral_strain"], h["axial_stress"],
                             h["cracks"], confinement=confinement)
    notes = quasi_static(h, th.peak_index, spec)
    # like the platen imbalance, single samples right after a crack event spike (measured 5 %
    # once, 0.2–0.3 % otherwise): the 95th percentile is judged, the maximum reported
    err = np.abs(h["lateral_stress"][1: th.peak_index + 1] / confinement - 1)
    held = spread(err)
    if held is not None and held["p95"] > CONFINEMENT_TOLERANCE:
        notes.append(f"the side walls held σ3 only within {100 * held['p95']:.2f} % (95th "
                     f"percentile) before peak (target {100 * CONFINEMENT_TOLERANCE:.0f} %)")
    cracks = cracks_since(load)
    summary = base_summary("biaxial", spec, load, cracks, t0, strain_rate, reason, notes) | {
        "confinement_pa": confinement,
        "peak_stress_pa": th.peak_stress, "youngs_modulus_pa": th.E, "poisson_ratio": th.nu,
        "crack_initiation_pa": th.ci_lsr, "crack_damage_pa": th.cd_volumetric,
        "thresholds": th.as_dict(), "confinement_error_before_peak": held,
        "platen_imbalance_before_peak": imbalance(h, th.peak_index),
        "specimen": {"width_m": load.width0, "height_m": load.height0},
    }
    return TestResult(summary, h, cracks, spec, notes, load.snapshots)
