"""Smooth joints against closed forms: the joint plane (not the centre line) governs stiffness,
slip and dilation; bonded failure in tension and shear; no linear contact on a joint pair; the
stability limit against the eigenvalues of the joint's stiffness matrix; bad input."""

from __future__ import annotations

import numpy as np
import pytest

import gbmpp

R = 1e-3  # disc radius [m]; joint A = 2·R·t = 2e-3 m² (t = 1 m, sj_rmul = 1)
A = 2 * R
KN, KS = 2e13, 1e13  # Pa/m
THETA = np.radians(30.0)  # angle between the joint normal and the centre line
NJ = np.array([np.cos(THETA), np.sin(THETA)])  # joint normal, from disc 0's side to disc 1's
SJ = np.array([-NJ[1], NJ[0]])  # joint plane direction ŝ = ẑ × n̂_j


def jointed_pair(**kw) -> gbmpp.Simulation:
    """Two touching discs on the x axis with a joint whose normal is at 30° to the x axis; both
    kinematic (the test prescribes disc 1's motion)."""
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    strong = {"sj_ten": 1e12, "sj_coh": 1e12}  # unbreakable unless the test says otherwise
    joint = gbmpp.SmoothJoint(**({"sj_kn": KN, "sj_ks": KS} | strong | kw))
    assert sim.add_smooth_joints([0], [1], joint, -NJ) == 1  # sign is free: flipped inside
    sim.fix([0, 1])
    return sim


def move(sim, direction, distance: float, steps: int = 200) -> None:
    """Move disc 1 by `distance` along `direction` in `steps` equal steps."""
    sim.velocities[1] = np.asarray(direction) * distance / (steps * sim.timestep)
    sim.run(steps)


def force_on_disc1(sim) -> np.ndarray:
    return np.array(sim.forces[1])


def test_normal_is_oriented_and_stored():
    sim = jointed_pair()
    j = sim.joints()
    np.testing.assert_allclose([j["nx"][0], j["ny"][0]], NJ, rtol=1e-15)
    assert j["area"][0] == pytest.approx(A, rel=1e-15)
    assert j["state"][0] == gbmpp.JointState.bonded


def test_stiffness_acts_along_the_joint_normal_and_plane():
    delta = 1e-8
    sim = jointed_pair()
    move(sim, NJ, delta)  # opening along n̂_j: a bonded joint pulls back with k_n·A·δ
    f = force_on_disc1(sim)
    np.testing.assert_allclose(f, -KN * A * delta * NJ, rtol=1e-9)
    sim = jointed_pair()
    move(sim, SJ, delta)  # sliding along the plane: shear force only, no normal force
    np.testing.assert_allclose(force_on_disc1(sim), -KS * A * delta * SJ, rtol=1e-9, atol=1e-9)
    assert sim.joints()["fn"][0] == pytest.approx(0.0, abs=1e-9)
    # the force acts at the contact point (midway on the centre line): moment r × F on disc 1
    r = np.array([R, 0.0]) - sim.positions[1]
    f = force_on_disc1(sim)
    assert sim.moments[1] == pytest.approx(r[0] * f[1] - r[1] * f[0], rel=1e-9)
    # Newton's third law for the pair
    np.testing.assert_allclose(sim.forces[0], -f, rtol=1e-12)


def test_joint_pair_never_gets_a_linear_contact():
    sim = jointed_pair(bonded=False)
    move(sim, -NJ, 1e-6)  # closes the joint: the discs overlap by about 0.9 µm
    assert np.linalg.norm(sim.positions[1]) < 2 * R
    c = sim.contacts()
    assert len(c["i"]) == 0
    np.testing.assert_allclose(force_on_disc1(sim), KN * A * 1e-6 * NJ, rtol=1e-9)


def test_unbonded_joint_slips_at_mu_fn_and_dilates():
    mu, psi = 0.6, np.radians(5.0)
    sim = jointed_pair(bonded=False, sj_fric=mu, sj_da=np.degrees(psi))
    closure = 1e-7
    move(sim, -NJ, closure)
    fn0 = KN * A * closure
    assert sim.joints()["fn"][0] == pytest.approx(fn0, rel=1e-9)
    travel = 10 * mu * fn0 / (KS * A)  # ten times the elastic slip distance
    move(sim, SJ, travel, steps=2000)
    j = sim.joints()
    assert j["slip"][0] == 1
    fs = abs(j["fs"][0])
    # plastic slip = travel − elastic part; dilation = plastic slip · tan ψ (exact telescoping)
    plastic = travel - fs / (KS * A)
    assert j["dilation"][0] == pytest.approx(plastic * np.tan(psi), rel=1e-9)
    assert j["fn"][0] == pytest.approx(KN * A * (closure + j["dilation"][0]), rel=1e-9)
    # the shear force sits on the Coulomb limit of the last step's normal force before dilation
    per_step_growth = KN / KS * (travel / 2000) * KS * A * np.tan(psi)
    assert fs == pytest.approx(mu * j["fn"][0], abs=mu * per_step_growth * 1.01)
    # without dilation the normal force does not change and |F_s| = μ·F_n exactly
    sim = jointed_pair(bonded=False, sj_fric=mu)
    move(sim, -NJ, closure)
    move(sim, SJ, travel, steps=2000)
    j = sim.joints()
    assert j["fn"][0] == pytest.approx(fn0, rel=1e-9)
    assert abs(j["fs"][0]) == pytest.approx(mu * fn0, rel=1e-12)


def test_unbonded_joint_carries_no_tension():
    sim = jointed_pair(bonded=False, sj_fric=0.5)
    move(sim, NJ, 1e-7)
    assert sim.joints()["fn"][0] == 0.0
    np.testing.assert_allclose(force_on_disc1(sim), 0.0, atol=0.0)


def run_until_break(sim, direction, speed_steps: int, load: float, stiffness: float):
    """Drive disc 1 along `direction` at a speed reaching `load` in ~speed_steps steps; returns
    (last intact fn, fs) and the joint table after the break."""
    sim.velocities[1] = np.asarray(direction) * load / stiffness / speed_steps / sim.timestep
    last = None
    for _ in range(5 * speed_steps):
        sim.run(1)
        j = sim.joints()
        if j["state"][0] != gbmpp.JointState.bonded:
            return last, j
        last = (j["fn"][0], j["fs"][0])
    raise AssertionError("the joint never broke")


def test_bonded_joint_breaks_in_tension_at_strength():
    ten = 5e6
    sim = jointed_pair(sj_ten=ten, sj_coh=50e6, sj_fric=0.5)
    (fn, _), j = run_until_break(sim, NJ, 2000, ten * A, KN * A)
    # one step moves the force by 1/2000 of the strength: that is the resolution
    assert -fn == pytest.approx(ten * A, rel=1e-3)
    assert j["state"][0] == gbmpp.JointState.broke_tension and j["fn"][0] == 0.0
    c = sim.cracks()
    assert len(c["step"]) == 1
    assert (
        c["family"][0] == gbmpp.CrackFamily.smooth_joint and c["mode"][0] == gbmpp.CrackMode.tension
    )
    # the crack runs along the joint plane, not across the centre line
    assert c["angle"][0] == pytest.approx(np.arctan2(SJ[1], SJ[0]) % np.pi, rel=1e-9)
    assert sim.crack_counts()["cracks_smooth_joint_tension"] == 1


@pytest.mark.parametrize("sigma", [0.0, 10e6])
def test_bonded_joint_breaks_in_shear_at_coulomb_strength(sigma):
    coh, fa, mu = 20e6, 35.0, 0.5
    sim = jointed_pair(sj_ten=100e6, sj_coh=coh, sj_fa=fa, sj_fric=mu)
    if sigma > 0:
        move(sim, -NJ, sigma / KN)  # normal stress σ on the joint
    sim.velocities[1] = 0.0
    strength = (coh + sigma * np.tan(np.radians(fa))) * A
    (fn, fs), j = run_until_break(sim, SJ, 4000, strength, KS * A)
    assert fn / A == pytest.approx(sigma, rel=1e-9, abs=1e-3)
    assert abs(fs) == pytest.approx(strength, rel=5e-4)
    assert j["state"][0] == gbmpp.JointState.broke_shear
    c = sim.cracks()
    assert (
        c["family"][0] == gbmpp.CrackFamily.smooth_joint and c["mode"][0] == gbmpp.CrackMode.shear
    )
    assert c["energy"][0] == pytest.approx(
        0.5 * fs**2 / (KS * A) - 0.5 * (mu * fn) ** 2 / (KS * A), rel=2e-3
    )
    # after the break the shear force is on the Coulomb limit μ·F_n (zero without compression)
    assert abs(j["fs"][0]) == pytest.approx(mu * j["fn"][0], rel=1e-9, abs=1e-9)


def joint_stiffness_matrix(sim) -> np.ndarray:
    """(6, 6) stiffness of the joint in the DOFs (x, y, θ) of both discs, from its two springs
    acting at the contact point: K = Σ k·b·bᵀ, b = (−e, −r_i × e, e, r_j × e)."""
    pos = np.array(sim.positions)
    xc = 0.5 * (pos[0] + pos[1])  # equal radii: the contact point is midway
    ri, rj = xc - pos[0], xc - pos[1]

    def cross(r, e):
        return r[0] * e[1] - r[1] * e[0]

    k = np.zeros((6, 6))
    for e, stiff in ((NJ, KN * A), (SJ, KS * A)):
        b = np.array([-e[0], -e[1], -cross(ri, e), e[0], e[1], cross(rj, e)])
        k += stiff * np.outer(b, b)
    return k


def test_stability_limit_bounds_the_exact_joint_limit():
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1.0, ks=0.0)  # negligible: the joint dominates
    sim.add_smooth_joints([0], [1], gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KS), NJ)
    m = sim.masses[0]
    inertia = 0.5 * m * R**2
    minv = np.diag(1.0 / np.array([m, m, inertia, m, m, inertia]))
    w2 = np.max(np.linalg.eigvals(minv @ joint_stiffness_matrix(sim)).real)
    exact = 2.0 / np.sqrt(w2)
    limit = sim.stability_limit()
    assert limit <= exact * (1 + 1e-12)  # Gershgorin: never above the true limit
    assert limit >= 0.7 * exact  # and not uselessly small (measured 0.81 for this joint)


def test_free_jointed_pair_conserves_momentum_and_energy():
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8)
    joint = gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KS, sj_ten=1e12, sj_coh=1e12)  # stays bonded
    sim.add_smooth_joints([0], [1], joint, NJ)
    v = sim.velocities
    v[0] = (0.01, -0.02)
    v[1] = (-0.01, 0.03)
    sim.spins[1] = 5.0
    # a tenth of the limit: the Verlet band, O((ωΔt)²), is then ~1e-4 of the energy
    sim.timestep = 0.1 * sim.stability_limit()
    m = np.array(sim.masses)
    inertia = np.array(sim.inertias)

    def momenta():
        x, u = np.array(sim.positions), np.array(sim.velocities)
        p = (m[:, None] * u).sum(axis=0)
        # leapfrog conserves Σ m x(t)×v(t − Δt/2) + Iω exactly when the torques balance
        ang = float(np.sum(m * (x[:, 0] * u[:, 1] - x[:, 1] * u[:, 0])) + inertia @ sim.spins)
        return p, ang

    sim.run(1)
    p0, l0 = momenta()
    e0 = sim.energy()
    sim.run(20000)
    e = sim.energy()
    p1, l1 = momenta()
    assert sim.joints()["state"][0] == gbmpp.JointState.bonded and e["strain_joint"] > 0
    np.testing.assert_allclose(p1, p0, atol=1e-12 * np.abs(p0).max())
    assert l1 == pytest.approx(l0, rel=1e-10)
    total0 = e0["kinetic"] + e0["strain_joint"]
    total = e["kinetic"] + e["strain_joint"]
    assert total == pytest.approx(total0, rel=1e-3)


def test_bad_joint_input_is_refused_and_nothing_half_installed():
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0], [4 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9)
    good = gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KS)
    with pytest.raises(ValueError, match=r"joint normal\[1\]"):
        sim.add_smooth_joints([0, 1], [1, 2], good, [[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(ValueError, match="itself"):
        sim.add_smooth_joints([0, 1], [1, 1], good, (1.0, 0.0))
    with pytest.raises(ValueError, match="tag"):
        sim.add_smooth_joints([0], [7], good, (1.0, 0.0))
    with pytest.raises(ValueError, match="two smooth joints"):
        sim.add_smooth_joints([0, 1], [1, 0], good, (1.0, 0.0))
    with pytest.raises(ValueError, match="shape"):
        sim.add_smooth_joints([0, 1], [1, 2], good, [[1.0, 0.0]])
    assert len(sim.joints()["tag_a"]) == 0
    for field, value in (
        ("sj_kn", -1.0),
        ("sj_ten", float("nan")),
        ("sj_rmul", 0.0),
        ("sj_da", 95.0),
        ("sj_fric", -0.1),
    ):
        with pytest.raises(ValueError, match=field):
            gbmpp.SmoothJoint(**({"sj_kn": KN, "sj_ks": KS} | {field: value}))
    # a pair is either inside a grain (bond) or across a boundary (joint), never both
    sim.add_parallel_bonds(
        [1], [2], gbmpp.ParallelBond(pb_kn=1e12, pb_ks=1e12, pb_ten=1e6, pb_coh=1e6)
    )
    with pytest.raises(ValueError, match="parallel bond"):
        sim.add_smooth_joints([2], [1], good, (1.0, 0.0))
    sim.add_smooth_joints([0], [1], good, (1.0, 0.0))
    with pytest.raises(ValueError, match="smooth joint"):
        sim.add_parallel_bonds(
            [1], [0], gbmpp.ParallelBond(pb_kn=1e12, pb_ks=1e12, pb_ten=1e6, pb_coh=1e6)
        )


def two_grain_block(nx=12, ny=12):
    """A square block of two grains (left and right halves): bonds inside, bonded smooth joints
    across the vertical boundary, with the joint normal tilted 20° off the centre lines."""
    sim = gbmpp.Simulation(damping=0.7)
    gx, gy = np.meshgrid(np.arange(nx), np.arange(ny))
    pos = np.column_stack([gx.ravel(), gy.ravel()]) * 2 * R
    sim.add_discs(pos, R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    tags = np.array(sim.tags)
    grain = (gx.ravel() >= nx // 2).astype(int)
    a, b = sim.pairs_within_gap(1e-9)
    inside = grain[a] == grain[b]
    sim.add_parallel_bonds(
        a[inside], b[inside], gbmpp.ParallelBond(pb_kn=1e12, pb_ks=4e11, pb_ten=50e6, pb_coh=100e6)
    )
    tilt = np.radians(20.0)
    joint = gbmpp.SmoothJoint(
        sj_kn=KN, sj_ks=KS, sj_fric=0.4, sj_da=5.0, sj_ten=2e6, sj_coh=4e6, sj_fa=30.0
    )
    sim.add_smooth_joints(a[~inside], b[~inside], joint, (np.cos(tilt), np.sin(tilt)))
    left = np.flatnonzero(pos[:, 0] == 0.0)
    right = np.flatnonzero(pos[:, 0] == pos[:, 0].max())
    sim.fix(np.concatenate([left, right]))
    assert len(tags) == nx * ny
    return sim, right


def test_energy_balance_through_joint_failure():
    sim, right = two_grain_block()
    sim.velocities[right] = (0.01, 0.005)  # pull the right side out: the joints open and break
    sim.run(1)
    e0 = sim.energy()
    sim.run(20000)
    e = sim.energy()
    counts = sim.crack_counts()
    assert counts["cracks_smooth_joint"] >= 5
    assert np.any(sim.joints()["state"] != gbmpp.JointState.bonded)
    d = {k: e[k] - e0[k] for k in e}
    stored = d["kinetic"] + d["strain"] + d["strain_bond"] + d["strain_joint"]
    lost = d["dissipated_damping"] + d["dissipated_friction"] + d["dissipated_bond"]
    assert d["dissipated_bond"] > 0
    # the balance closes to 1e-5 of the work; bound it by 5 % of the energy the joints released
    # (0.5 % of the work), so an error in the joint energies cannot hide in the damping
    assert abs(d["work_boundary"] - stored - lost) < 0.05 * d["dissipated_bond"]


def test_slip_and_dilation_energy_closes():
    # close, slide out and back with dilation, then open: every joule the prescribed motion put
    # in is dissipated by slip (net of what dilation stored) once the joint is open again
    mu = 0.6
    sim = jointed_pair(bonded=False, sj_fric=mu, sj_da=5.0)
    sim.run(1)
    e0 = sim.energy()
    closure = 1e-7
    travel = 10 * mu * KN * A * closure / (KS * A)
    move(sim, -NJ, closure)
    move(sim, SJ, travel, steps=2000)
    move(sim, -SJ, travel, steps=2000)
    move(sim, NJ, 3 * closure, steps=2000)
    e = sim.energy()
    assert e["strain_joint"] == 0.0 and sim.joints()["fn"][0] == 0.0
    work = e["work_boundary"] - e0["work_boundary"]
    slip = e["dissipated_friction"] - e0["dissipated_friction"]
    assert slip > 0.9 * mu * KN * A * closure * 2 * travel  # μF_n·(path), F_n grew by dilation
    # 0.1 % measured: the prescribed velocity jumps at each phase change (an O(Δt) work error)
    assert slip == pytest.approx(work, rel=5e-3)


@pytest.mark.parametrize(
    "kind, kw",
    [
        (gbmpp.SmoothJoint, {"sj_emod": 62e9, "sj_kratio": 2.5}),
        (gbmpp.ParallelBond, {"pb_emod": 62e9, "pb_kratio": 2.5, "pb_ten": 1.0, "pb_coh": 1.0}),
        (gbmpp.FlatJoint, {"fj_emod": 62e9, "fj_kratio": 2.5, "fj_ten": 1.0, "fj_coh": 1.0}),
    ],
)
def test_deformability_keeps_the_stiffness_per_contact_when_discs_shrink(kind, kw):
    """k_n = E*/(R1 + R2) per unit area on a section 2λ min(R) t: the contact's k_n·A is
    2E* t min(R)/(R1 + R2), unchanged when every radius is scaled (so E does not move with
    R_min in a lattice, whose E depends on the contact stiffnesses only)."""
    link = kind(**kw)
    rng = np.random.default_rng(0)
    r_a, r_b = rng.uniform(1e-4, 1.66e-4, 50), rng.uniform(1e-4, 1.66e-4, 50)
    per_contact = []
    for scale in (1.0, 0.5, 1 / 3):
        kn, ks = link.stiffness(scale * r_a, scale * r_b)
        area = 2 * np.minimum(r_a, r_b) * scale
        per_contact.append((kn * area, ks * area))
        np.testing.assert_allclose(kn / ks, 2.5, rtol=1e-14)
    for other in per_contact[1:]:
        np.testing.assert_allclose(other, per_contact[0], rtol=1e-12)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"sj_emod": 1e9}, "sj_emod and sj_kratio must both be given"),
        ({"sj_emod": -1e9, "sj_kratio": 2.0}, "sj_emod = -1000000000.0 is not allowed"),
        ({"sj_emod": 1e9, "sj_kratio": 2.0, "sj_kn": 1.0, "sj_ks": 1.0}, "sj_kn and sj_ks, or"),
        ({}, "a smooth joint needs sj_kn and sj_ks, or sj_emod and sj_kratio"),
    ],
)
def test_smooth_joint_stiffness_is_given_one_way(kw, match):
    with pytest.raises(ValueError, match=match):
        gbmpp.SmoothJoint(**kw)
