"""Flat joints (PFC ``flatjoint``, 2D) against closed forms (docs/theory.md, "Flat joint"):
stiffness, tension, shear with and without compression, bending, partial breakage one element at
a time, unbonded rocking, the installation gap, energy, the timestep bound, checkpoints and bad
input.

Two equal discs of radius R touch; both are kinematic (the test prescribes their motion), so the
interface sees exactly the prescribed relative motion. R̄ = λR, A = 2R̄t, I = t(2R̄)³/12, t = 1.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import tomli_w
from conftest import small_rock

import gbmpp
from gbmpp import CrackFamily, CrackMode, FlatElementState
from gbmpp.genesis.specimen import make_specimen
from gbmpp.rocks import loads_rock

R = 1e-3  # m
KN, KS = 1e12, 4e11  # Pa/m
TEN, COH = 10e6, 20e6  # Pa
A = 2 * R  # m², λ = 1, t = 1 m
INERTIA = (2 * R) ** 3 / 12  # m⁴


def pair(fix: bool = True, **kw) -> gbmpp.Simulation:
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    params = {"fj_kn": KN, "fj_ks": KS, "fj_ten": TEN, "fj_coh": COH} | kw
    assert sim.add_flat_joints([0], [1], gbmpp.FlatJoint(**params)) == 1
    if fix:
        sim.fix([0, 1])
    return sim


def one(sim) -> dict:
    return {k: v[0] for k, v in sim.flat_joints().items()}


@pytest.mark.parametrize("n", [1, 2, 4])
def test_stiffness_closed_forms_for_any_element_count(n):
    steps = 50
    sim = pair(fj_nr=n)
    dt = sim.timestep
    sim.velocities[1] = (1e-4, 0.0)  # opening: F_n = −k_n A δ (compression +)
    sim.run(steps)
    assert one(sim)["fn"] == pytest.approx(-KN * A * 1e-4 * dt * steps, rel=1e-9)
    assert one(sim)["gap"] == pytest.approx(1e-4 * dt * steps, rel=1e-9)
    sim = pair(fj_nr=n)
    sim.velocities[1] = (0.0, 1e-4)  # sliding along t̂ = ŷ: F_s = −k_s A δ
    sim.run(steps)
    assert one(sim)["fs"] == pytest.approx(-KS * A * 1e-4 * dt * steps, rel=1e-6)
    sim = pair(fj_nr=n)
    # pure bending: opposite spins, so the contact point does not slide; θ = 2ω·t
    sim.spins[0], sim.spins[1] = -0.5e-2, 0.5e-2
    sim.run(steps)
    f = one(sim)
    theta = 1e-2 * dt * steps
    assert f["rotation"] == pytest.approx(theta, rel=1e-12)
    assert f["moment"] == pytest.approx(-KN * INERTIA * theta, rel=1e-9)
    assert abs(f["fn"]) < 1e-9 * KN * A * R * theta and abs(f["fs"]) < 1e-12 * KN * A * R


def drive_until(sim, velocity=(0.0, 0.0), spins=(0.0, 0.0), broken=1, max_steps=200_000):
    """Move disc 1 (and spin both) until `broken` elements have broken; returns the joint's row
    of the last step before that."""
    sim.velocities[1] = velocity
    sim.spins[0], sim.spins[1] = spins
    last = one(sim)
    for _ in range(max_steps):
        sim.run(1)
        now = one(sim)
        if (
            np.count_nonzero(now["element_state"] != FlatElementState.bonded)
            - (8 - now["n_elements"])
            >= broken
        ):
            return last, now
        last = now
    raise AssertionError("no element broke")


def speed(sim, load: float, stiffness: float, steps: int = 2000) -> float:
    return load / stiffness / steps / sim.timestep


@pytest.mark.parametrize("n", [1, 3])
def test_tension_breaks_every_element_at_once(n):
    sim = pair(fj_nr=n)
    sim.track_energy = True
    last, now = drive_until(sim, (speed(sim, TEN * A, KN * A), 0.0), broken=n)
    # 1/2000 of the strength per step: the last intact force lies within 0.05 % below it
    assert -last["fn"] / (TEN * A) == pytest.approx(1.0, abs=5e-4) and -last["fn"] <= TEN * A
    assert list(now["element_state"][:n]) == [FlatElementState.broke_tension] * n
    assert now["fn"] == 0.0 and now["moment"] == 0.0  # open and unbonded: nothing
    c = sim.cracks()
    assert len(c["family"]) == n and set(c["family"]) == {CrackFamily.flat_joint}
    assert set(c["mode"]) == {CrackMode.tension}
    # one crack per element, at its centroid ρ_e = R̄(N − 2e − 1)/N along t̂ = ŷ
    rho = R * (n - 2 * np.arange(n) - 1) / n
    np.testing.assert_allclose(np.sort(c["y"]), np.sort(rho), atol=1e-12 * R)
    assert sim.crack_counts()["cracks_flat_joint_tension"] == n
    # the energy released is the interface's strain energy at the break, ½F²/(k_n A)
    released = 0.5 * (TEN * A) ** 2 / (KN * A)
    assert c["energy"].sum() == pytest.approx(released, rel=2e-3)
    assert sim.energy()["dissipated_bond"] == pytest.approx(c["energy"].sum(), rel=1e-12)


def test_shear_break_then_friction_under_held_compression():
    p, mu, fa = 5e6, 0.6, 30.0  # Pa held normal stress, friction, bond friction angle [deg]
    sim = pair(fj_nr=2, fj_fric=mu, fj_fa=fa)
    steps = 1000
    sim.velocities[1] = (-p / KN / (steps * sim.timestep), 0.0)  # close by σ/k_n: σ = p
    sim.run(steps)
    sim.velocities[1] = (0.0, 0.0)
    assert one(sim)["fn"] == pytest.approx(p * A, rel=1e-9)
    strength = A * (COH + p * np.tan(np.radians(fa)))
    # shear by equal spins: the contact points slide by 2ωR·Δt and the centres stay put, so the
    # compression is held exactly (a translation would turn the centre line)
    w = -speed(sim, strength, KS * A) / (2 * R)
    last, now = drive_until(sim, spins=(w, w), broken=2)
    assert -last["fs"] / strength == pytest.approx(1.0, abs=5e-4)
    assert list(now["element_state"][:2]) == [FlatElementState.broke_shear] * 2
    assert now["fs"] == 0.0  # PFC 6/7: the shear force drops to zero at the break
    assert now["fn"] == pytest.approx(p * A, rel=1e-9)  # still closed: the compression stays
    sim.run(4000)  # it rebuilds at k_s A to the Coulomb limit μ·F_n and slides there
    assert one(sim)["fs"] == pytest.approx(-mu * p * A, rel=1e-9)
    assert set(sim.cracks()["mode"]) == {CrackMode.shear}


def test_pure_shear_without_compression_breaks_at_the_cohesion():
    sim = pair(fj_nr=2)
    w = -speed(sim, COH * A, KS * A) / (2 * R)
    last, now = drive_until(sim, spins=(w, w), broken=2)
    assert -last["fs"] / (COH * A) == pytest.approx(1.0, abs=5e-4)
    sim.run(10)
    assert one(sim)["fs"] == 0.0  # no compression, no friction


def test_bending_breaks_one_element_at_a_time():
    n = 2
    sim = pair(fj_nr=n)
    # first break at the outer centroid |ρ| = R̄(N−1)/N: θ1 = Nσc/((N−1)k_n R̄)
    theta1 = n * TEN / ((n - 1) * KN * R)
    w = theta1 / (4000 * sim.timestep)  # θ̇ = 2w… per step θ1/2000
    last, now = drive_until(sim, spins=(-w / 2, w / 2), broken=1)
    assert last["rotation"] == pytest.approx(theta1, rel=1e-3) and last["rotation"] <= theta1
    m1 = 2 / 3 * R**2 * TEN * n / (n - 1)  # M1 = (2/3)tR̄²σc·N/(N−1) = (4/3)tR̄²σc for N = 2
    assert -last["moment"] == pytest.approx(m1, rel=1e-3)
    # element 1 (ρ < 0, the side that opens for θ > 0) broke; element 0 is bonded
    assert list(now["element_state"][:2]) == [
        FlatElementState.bonded,
        FlatElementState.broke_tension,
    ]
    assert len(sim.cracks()["family"]) == 1
    # with the centre gap held: M̃ = −(1/3)k_n tR̄³θ (half of intact), F_n = ½k_n tR̄²θ
    sim.run(500)
    f = one(sim)
    theta = f["rotation"]
    assert f["moment"] == pytest.approx(-KN * R**3 * theta / 3, rel=1e-9)
    assert f["fn"] == pytest.approx(0.5 * KN * R**2 * theta, rel=1e-9)
    assert np.count_nonzero(f["element_state"][:2] == FlatElementState.bonded) == 1


def test_one_element_never_breaks_in_pure_bending():
    sim = pair(fj_nr=1)
    theta_pb = TEN / (KN * R)  # a parallel bond (β̄ = 1) breaks here
    w = 5 * theta_pb / (2000 * sim.timestep)
    sim.spins[0], sim.spins[1] = -w / 2, w / 2
    sim.run(2000)
    f = one(sim)
    assert f["rotation"] == pytest.approx(5 * theta_pb, rel=1e-9)
    assert f["element_state"][0] == FlatElementState.bonded and len(sim.cracks()["family"]) == 0


@pytest.mark.parametrize("n", [1, 2, 4])
def test_unbonded_rocking_with_the_gap_held(n):
    """Unbonded, closed by a (held) overlap a: the stress kₙ(a + ρθ) on the closed part
    ρ > −a/θ. Opening starts at θ_o = a/R̄ with |M| = P R̄/3 (the middle third); beyond,
    F = k_n t(a + θR̄)²/(2θ) and M = −k_n t[a(R̄² − a²/θ²)/2 + θ(R̄³ + a³/θ³)/3], for any N
    (the integration is exact)."""
    a = 1e-6  # m
    sim = pair(fj_nr=n, bonded=False)
    steps = 500
    sim.velocities[1] = (-a / (steps * sim.timestep), 0.0)
    sim.run(steps)
    sim.velocities[1] = (0.0, 0.0)
    load = KN * A * a
    assert one(sim)["fn"] == pytest.approx(load, rel=1e-9)
    theta_o = a / R
    w = theta_o / (steps * sim.timestep)
    sim.spins[0], sim.spins[1] = -w / 2, w / 2
    sim.run(steps)
    f = one(sim)
    assert f["rotation"] == pytest.approx(theta_o, rel=1e-9)
    assert -f["moment"] == pytest.approx(load * R / 3, rel=1e-6)
    sim.run(2 * steps)  # θ = 3θ_o
    f = one(sim)
    th = f["rotation"]
    assert th == pytest.approx(3 * theta_o, rel=1e-9)
    assert f["fn"] == pytest.approx(KN * (a + th * R) ** 2 / (2 * th), rel=1e-9)
    moment = -KN * (a * (R**2 - a**2 / th**2) / 2 + th * (R**3 + a**3 / th**3) / 3)
    assert f["moment"] == pytest.approx(moment, rel=1e-9)


def test_installation_gap_delays_contact():
    g0 = 1e-6
    sim = pair(fj_gap0=g0, bonded=False)
    assert one(sim)["gap"] == g0
    steps = 1000
    sim.velocities[1] = (-2 * g0 / (steps * sim.timestep), 0.0)  # close by 2 g0
    sim.run(steps // 4)  # closed by g0/2: still open
    assert one(sim)["fn"] == 0.0
    sim.run(3 * steps // 4)
    assert one(sim)["fn"] == pytest.approx(KN * A * g0, rel=1e-9)
    assert len(sim.contacts()["i"]) == 0  # the pair never also gets a linear contact


def test_energy_is_the_interface_strain_energy():
    sim = pair(fj_nr=2)
    sim.track_energy = True
    steps = 300
    sim.velocities[1] = (1e-4, 0.0)
    sim.spins[0], sim.spins[1] = -1e-3, 1e-3
    sim.run(steps)
    f = one(sim)
    sim.run(1)  # the energies refer to the last velocity update: the forces of one step before
    # two bonded elements: each ½F²/(k_n A_e) + ½M²/(k_n I_e) + ½F_s²/(k_s A_e) sums to the
    # whole interface's ½F²/(k_n A) + ½M²/(k_n I) (the stress is linear across it)
    expected = 0.5 * f["fn"] ** 2 / (KN * A) + 0.5 * f["moment"] ** 2 / (KN * INERTIA)
    assert sim.energy()["strain_joint"] == pytest.approx(expected, rel=1e-9)


def test_timestep_bound_equals_the_parallel_bond_with_the_same_springs():
    bonded = gbmpp.Simulation(damping=0.0)
    bonded.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    # a bonded pair also has its linear contact, which a flat joint replaces: make it negligible
    bonded.set_linear(kn=1e-3, ks=0.0)
    bonded.add_parallel_bonds([0], [1], gbmpp.ParallelBond(pb_kn=KN, pb_ks=KS, pb_ten=1, pb_coh=1))
    # K_n = k_n A, K_s = k_s A, K_θ = k_n t(2R̄)³/12 = the bond's k̄n Ī
    flat = pair(fix=False).stability_limit()
    assert flat == pytest.approx(bonded.stability_limit(), rel=1e-9)


def test_checkpoint_mid_damage_continues_bit_for_bit(tmp_path):
    def partly_broken():
        sim = pair(fj_nr=4)
        theta1 = 4 * TEN / (3 * KN * R)
        w = theta1 / (500 * sim.timestep)
        sim.spins[0], sim.spins[1] = -w / 2, w / 2
        sim.velocities[1] = (0.0, 1e-3)
        sim.run(600)
        return sim

    a = partly_broken()
    assert 0 < len(a.cracks()["family"]) < 4  # some elements broken, not all
    a.save_checkpoint(tmp_path / "c.h5", {}, {})
    b = gbmpp.Simulation()
    b.load_checkpoint(tmp_path / "c.h5")
    a.run(300)
    b.run(300)
    fa, fb = a.flat_joints(), b.flat_joints()
    for key in fa:
        np.testing.assert_array_equal(fa[key], fb[key], err_msg=key)
    np.testing.assert_array_equal(a.cracks()["step"], b.cracks()["step"])


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"fj_nr": 0}, "fj_nr = 0 .*1 to 8"),
        ({"fj_nr": 9}, "fj_nr = 9"),
        ({"fj_nr": 1.5}, "fj_nr = 1.5 .*whole number"),
        ({"fj_nr": True}, "fj_nr = True"),
        ({"fj_ten": -1.0}, "fj_ten = -1.0"),
        ({"fj_coh": float("nan")}, "fj_coh = nan"),
        ({"fj_fa": 90.0}, r"fj_fa = 90.0 .*\[0, 90\)"),
        ({"fj_rmul": 0.0}, "fj_rmul = 0.0"),
        ({"fj_gap0": 1e-6}, "fj_gap0 = 1e-06 with bonded = true"),
        ({"fj_emod": 1e9}, "fj_kn and fj_ks, or fj_emod and fj_kratio"),
        ({"fj_ten": "x"}, "fj_ten"),
    ],
)
def test_bad_flat_joint_parameters(kw, match):
    params = {"fj_kn": KN, "fj_ks": KS, "fj_ten": TEN, "fj_coh": COH} | kw
    with pytest.raises(ValueError, match=match):
        gbmpp.FlatJoint(**params)


def test_one_link_per_pair():
    sim = pair()
    bond = gbmpp.ParallelBond(pb_kn=KN, pb_ks=KS, pb_ten=TEN, pb_coh=COH)
    with pytest.raises(ValueError, match="have a flat joint and would get a parallel bond"):
        sim.add_parallel_bonds([0], [1], bond)
    joint = gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KS)
    with pytest.raises(ValueError, match="have a flat joint and would get a smooth joint"):
        sim.add_smooth_joints([0], [1], joint, (1.0, 0.0))
    fj = gbmpp.FlatJoint(fj_kn=KN, fj_ks=KS, fj_ten=TEN, fj_coh=COH)
    with pytest.raises(ValueError, match="two flat joints"):
        sim.add_flat_joints([1], [0], fj)
    assert len(sim.pairs_within_gap(1e-9)[0]) == 0  # a flat-jointed pair is no candidate


def flat_rock(inside: bool, boundary: bool):
    """small_rock with flat joints inside its grains and/or on its grain boundaries."""
    rock = small_rock()
    fj = gbmpp.FlatJoint(fj_emod=62e9, fj_kratio=2.5, fj_ten=157e6, fj_coh=157e6, fj_fric=0.5)
    minerals = rock.minerals
    if inside:
        minerals = tuple(dataclasses.replace(m, bond=fj) for m in minerals)
    joint = fj.scaled(tension=0.5, cohesion=0.5) if boundary else rock.joint
    return dataclasses.replace(rock, minerals=minerals, joint=joint)


@pytest.mark.parametrize("inside, boundary", [(True, False), (False, True), (True, True)])
def test_rock_file_chooses_flat_joints_for_grains_or_boundaries(inside, boundary):
    rock = flat_rock(inside, boundary)
    d = rock.to_dict()
    assert ("boundary_flat_joint" in d) == boundary and ("joint" in d) != boundary
    assert all(("flat_joint" in m) == inside and ("bond" in m) != inside for m in d["minerals"])
    back = loads_rock(tomli_w.dumps(d))
    assert back == rock
    assert isinstance(back.joint, gbmpp.FlatJoint) == boundary


def test_rock_file_needs_exactly_one_link_per_place():
    d = small_rock().to_dict()
    d["boundary_flat_joint"] = {"fj_kn": 1e12, "fj_ks": 1e12, "fj_ten": 1e6, "fj_coh": 1e6}
    with pytest.raises(ValueError, match=r"exactly one of \[joint\] or \[boundary_flat_joint\]"):
        gbmpp.Rock.from_dict(d)
    d = small_rock().to_dict()
    d["minerals"][0].pop("bond")
    with pytest.raises(ValueError, match=r"minerals\[0\]: give exactly one of \[bond\]"):
        gbmpp.Rock.from_dict(d)
    d = small_rock().to_dict()
    d["minerals"][0]["flat_joint"] = {"fj_kn": 1e12, "fj_ks": 1e12, "fj_ten": 1, "fj_coh": 1}
    d["minerals"][0].pop("bond")
    d["minerals"][0]["flat_joint"]["fj_nr"] = 0
    with pytest.raises(ValueError, match=r"minerals\[0\].flat_joint: fj_nr = 0"):
        gbmpp.Rock.from_dict(d)


def test_flat_jointed_specimen_links_every_contact_once():
    rock = flat_rock(True, True)
    spec = make_specimen(rock, width=0.016, height=0.032, seed=2)
    sim = spec.sim
    assert len(sim.bonds()["fn"]) == 0 and len(sim.joints()["fn"]) == 0
    f = sim.flat_joints()
    assert len(f["fn"]) == spec.n_bonds + spec.n_joints > 100
    # no pair is linked twice and no linked pair has a linear contact
    keys = set(
        zip(np.minimum(f["tag_a"], f["tag_b"]), np.maximum(f["tag_a"], f["tag_b"]), strict=True)
    )
    assert len(keys) == len(f["fn"])
    tags = np.array(sim.tags)
    c = sim.contacts()
    ci, cj = tags[c["i"]], tags[c["j"]]
    contact_keys = set(zip(np.minimum(ci, cj), np.maximum(ci, cj), strict=True))
    assert not keys & contact_keys
    # grain-boundary joints got the boundary's strength, interiors the mineral's
    rows = sim.rows_of(f["tag_a"]), sim.rows_of(f["tag_b"])
    across = sim.grains[rows[0]] != sim.grains[rows[1]]
    np.testing.assert_array_equal(f["fj_ten"][across], 0.5 * 157e6)
    np.testing.assert_array_equal(f["fj_ten"][~across], 157e6)
    assert np.all(f["element_state"][:, :2] == FlatElementState.bonded)  # relaxed: none broke
    assert np.all(np.isfinite(sim.positions)) and len(sim.cracks()["family"]) == 0


def test_flat_jointed_ucs_logs_one_crack_per_broken_element():
    spec = make_specimen(flat_rock(True, True), width=0.016, height=0.032, seed=2)
    res = gbmpp.ucs(spec, strain_rate=4.0, progress=False)
    s = res.summary
    assert np.isfinite(s["peak_stress_pa"]) and s["peak_stress_pa"] > 0
    c = spec.sim.cracks()
    assert len(c["family"]) > 20 and set(c["family"]) == {CrackFamily.flat_joint}
    f = spec.sim.flat_joints()
    n = f["n_elements"][:, None] > np.arange(8)[None, :]
    state = f["element_state"]
    broken = (
        (state == FlatElementState.broke_tension) | (state == FlatElementState.broke_shear)
    ) & n
    # every broken element was logged once, and the log holds nothing else
    assert broken.sum() == len(c["family"]) == s["cracks"] == s["cracks_flat_joint"]
    per_joint = broken.sum(axis=1)
    assert np.any((per_joint > 0) & (per_joint < f["n_elements"]))  # partial damage happens
    tension = (state == FlatElementState.broke_tension) & n
    assert tension.sum() == s["cracks_flat_joint_tension"]
