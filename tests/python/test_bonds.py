"""Parallel bonds against closed forms: stiffness, tensile, shear and bending failure, crack log,
energy balance through failure."""

from __future__ import annotations

import numpy as np
import pytest

import gbmpp

R = 1e-3  # disc radius [m]; bond R̄ = R, Ā = 2R·t = 2e-3 m², Ī = (2/3)R³t
A, INERTIA = 2 * R, 2.0 / 3.0 * R**3
KN, KS = 1e12, 4e11  # Pa/m
TEN, COH = 10e6, 20e6  # Pa


def bonded_pair(**kw) -> tuple[gbmpp.Simulation, gbmpp.ParallelBond]:
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    params = {"pb_kn": KN, "pb_ks": KS, "pb_ten": TEN, "pb_coh": COH} | kw
    bond = gbmpp.ParallelBond(**params)
    assert sim.bond_contacts(bond, gap=1e-9) == 1
    sim.fix([0, 1])  # both discs kinematic: the test prescribes the motion of disc 1
    return sim, bond


def drive(sim, velocity=(0.0, 0.0), spin=0.0, max_steps=200000):
    """Move disc 1 until the bond fails; returns the last intact (fn, fs, moment)."""
    sim.velocities[1] = velocity
    sim.spins[1] = spin
    last = None
    for _ in range(max_steps):
        sim.run(1)
        b = sim.bonds()
        if b["state"][0] != gbmpp.BondState.bonded:
            return last
        last = (b["fn"][0], b["fs"][0], b["moment"][0])
    raise AssertionError("the bond never failed")


def step_size(sim, load: float, stiffness: float, steps: int = 2000) -> float:
    """Speed that reaches a force `load` in about `steps` steps at the given stiffness."""
    return load / stiffness / steps / sim.timestep


def test_stiffness_closed_forms():
    sim, _ = bonded_pair()
    dt = sim.timestep
    n = 50
    sim.velocities[1] = (1e-4, 0.0)  # opening: F̄n = −k̄n·Ā·δn
    sim.run(n)
    assert sim.bonds()["fn"][0] == pytest.approx(-KN * A * 1e-4 * dt * n, rel=1e-9)
    sim, _ = bonded_pair()
    sim.velocities[1] = (0.0, 1e-4)  # sliding along t̂ = ŷ: F̄s = −k̄s·Ā·δs
    sim.run(n)
    assert sim.bonds()["fs"][0] == pytest.approx(-KS * A * 1e-4 * dt * n, rel=1e-6)
    sim, _ = bonded_pair()
    sim.spins[1] = 1e-2  # relative rotation: M̄ = −k̄n·Ī·Δθ
    sim.run(n)
    assert sim.bonds()["moment"][0] == pytest.approx(-KN * INERTIA * 1e-2 * dt * n, rel=1e-9)


def test_tensile_failure_at_strength():
    sim, _ = bonded_pair()
    v = step_size(sim, TEN * A, KN * A)
    fn, _, _ = drive(sim, (v, 0.0))
    assert -fn / (TEN * A) == pytest.approx(1.0, abs=0.005)
    assert -fn <= TEN * A
    counts = sim.crack_counts()
    assert counts["cracks_parallel_bond_tension"] == 1 and counts["cracks"] == 1
    ev = sim.cracks()
    # contact point mid-gap: x_i + R + gap/2, the gap at failure being σ̄c/k̄n
    assert ev["x"][0] == pytest.approx(R + 0.5 * TEN / KN, rel=1e-4) and abs(ev["y"][0]) < 1e-12
    assert ev["angle"][0] == pytest.approx(np.pi / 2)  # bond along x: the crack runs along y
    assert ev["energy"][0] == pytest.approx(0.5 * (TEN * A) ** 2 / (KN * A), rel=0.011)
    assert sim.energy()["dissipated_bond"] == pytest.approx(ev["energy"][0])


@pytest.mark.parametrize("compression", [0.0, 5e6])
def test_shear_failure_with_and_without_normal_stress(compression):
    sim, _ = bonded_pair(pb_fa=30.0)
    if compression:
        n = 400
        sim.velocities[1] = (-compression / KN / n / sim.timestep, 0.0)
        sim.run(n)
        sim.velocities[1] = (0.0, 0.0)
    fn0 = sim.bonds()["fn"][0]
    assert fn0 / A == pytest.approx(compression, rel=1e-9)
    tan_fa = np.tan(np.radians(30.0))
    v = step_size(sim, (COH + tan_fa * fn0 / A) * A, KS * A)
    fn, fs, _ = drive(sim, (0.0, v))
    # sliding disc 1 along ŷ turns the centre line, which opens the bond by y²/4R: the strength
    # uses the normal stress at failure, σn = −F̄n/Ā (tension positive), τ̄c = c̄ − σn·tan φ̄
    assert fn / A == pytest.approx(compression, abs=1e6)  # k̄n·y²/4R ≈ 0.6–0.8 MPa
    strength = (COH - tan_fa * min(-fn / A, TEN)) * A
    assert abs(fs) / strength == pytest.approx(1.0, abs=0.005)
    assert sim.crack_counts()["cracks_parallel_bond_shear"] == 1


def test_bending_failure():
    sim, _ = bonded_pair(pb_coh=1e12)  # shear cannot fail first
    w = step_size(sim, TEN * INERTIA / R, KN * INERTIA)
    _, _, m = drive(sim, spin=w)
    assert abs(m) * R / INERTIA / TEN == pytest.approx(1.0, abs=0.005)
    assert sim.crack_counts()["cracks_parallel_bond_tension"] == 1


def test_broken_pair_carries_compression_not_tension():
    sim, _ = bonded_pair()
    drive(sim, (step_size(sim, TEN * A, KN * A), 0.0))
    sim.velocities[1] = (0.0, 0.0)
    sim.positions[1] = (2 * R + 1e-6, 0.0)  # open: no force at all
    sim.run(1)
    assert np.allclose(sim.forces, 0.0)
    sim.positions[1] = (2 * R - 1e-6, 0.0)  # closed: the linear contact pushes back
    sim.run(1)
    assert sim.forces[1, 0] == pytest.approx(1e9 * 1e-6, rel=1e-9)
    assert sim.bonds()["fn"].size == 0 or sim.bonds()["state"][0] != gbmpp.BondState.bonded


def bonded_block(nx=12, ny=12):
    sim = gbmpp.Simulation(damping=0.7)
    gx, gy = np.meshgrid(np.arange(nx), np.arange(ny))
    pos = np.column_stack([gx.ravel(), gy.ravel()]) * 2 * R
    sim.add_discs(pos, R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    sim.bond_contacts(gbmpp.ParallelBond(pb_kn=KN, pb_ks=KS, pb_ten=TEN, pb_coh=COH), gap=1e-9)
    bottom = np.flatnonzero(pos[:, 1] == 0.0)
    top = np.flatnonzero(pos[:, 1] == pos[:, 1].max())
    sim.fix(np.concatenate([bottom, top]))
    return sim, top


def test_energy_balance_through_bond_failure():
    sim, top = bonded_block()
    sim.velocities[top] = (0.0, 0.02)  # pull the top row up: the block fails in tension
    sim.run(1)
    e0 = sim.energy()
    sim.run(20000)
    e = sim.energy()
    assert sim.crack_counts()["cracks"] >= 10
    d = {k: e[k] - e0[k] for k in e}
    stored = d["kinetic"] + d["strain"] + d["strain_bond"]
    lost = d["dissipated_damping"] + d["dissipated_friction"] + d["dissipated_bond"]
    assert d["dissipated_bond"] > 0
    assert abs(d["work_boundary"] - stored - lost) < 0.01 * d["work_boundary"]


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"pb_ten": -1.0}, r"pb_ten = -1.0 .*>= 0"),
        ({"pb_coh": -1.0}, r"pb_coh = -1.0"),
        ({"pb_kn": -1.0}, r"pb_kn = -1.0"),
        ({"pb_rmul": 0.0}, r"pb_rmul = 0.0 .*> 0"),
    ],
)
def test_bad_bond_parameters(kw, match):
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    params = {"pb_kn": KN, "pb_ks": KS, "pb_ten": TEN, "pb_coh": COH} | kw
    with pytest.raises(ValueError, match=match):
        sim.bond_contacts(gbmpp.ParallelBond(**params), gap=1e-9)
    assert sim.bonds()["state"].size == 0  # nothing half-installed


def test_engine_checks_bond_arrays_too():
    # the engine validates on its own (arrays can reach it without the dataclass)
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    with pytest.raises(ValueError, match=r"pb_ten\[0\] = -1 .*>= 0"):
        sim._core.add_parallel_bonds([0], [1], [KN], [KS], [-1.0], [COH], [0.0], [1.0], [1.0])
    with pytest.raises(ValueError, match=r"pb_rmul\[0\] = 0 .*> 0"):
        sim._core.add_parallel_bonds([0], [1], [KN], [KS], [TEN], [COH], [0.0], [0.0], [1.0])
    assert sim.bonds()["state"].size == 0


def test_bond_to_self_or_missing_tag_or_twice():
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    bond = gbmpp.ParallelBond(pb_kn=KN, pb_ks=KS, pb_ten=TEN, pb_coh=COH)
    with pytest.raises(ValueError, match="to itself"):
        sim.add_parallel_bonds([0], [0], bond)
    with pytest.raises(ValueError, match="tag 7 does not name a particle"):
        sim.add_parallel_bonds([0], [7], bond)
    sim.add_parallel_bonds([0], [1], bond)
    with pytest.raises(ValueError, match="two parallel bonds"):
        sim.add_parallel_bonds([1], [0], bond)
    assert sim.bonds()["state"].size == 1
