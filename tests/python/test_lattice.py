"""A regular hexagonal bonded lattice under small uniaxial strain against its closed-form elastic
constants (derivation in docs/theory.md, "Hexagonal lattice").

Each disc has 6 neighbours at distance d; every link has a normal spring k_n and a shear spring
k_s (bond: k̄n·Ā, k̄s·Ā). Under a homogeneous strain the affine field with zero rotations is an
equilibrium (the lattice is centrosymmetric and its second moments are isotropic), and the
energy per unit area gives the Lamé constants λ = (√3/4)(k_n − k_s)/t, μ = (√3/4)(k_n + k_s)/t,
so in 2D E = 2√3 k_n (k_n + k_s) / ((3k_n + k_s) t) and ν = (k_n − k_s)/(3k_n + k_s).
"""

from __future__ import annotations

import numpy as np
import pytest

import gbmpp

R = 1e-3  # disc radius [m]
KN = 1e12  # Pa/m, per unit area
STRAIN = 1e-5


def hex_lattice(nx: int = 30, ny: int = 30) -> tuple[np.ndarray, float]:
    # a gap of 1e-4·R keeps the linear contacts out of it: compression at 1e-5 strain is 2e-5·R
    d = 2 * R * (1 + 5e-5)
    rows, cols = np.meshgrid(np.arange(ny), np.arange(nx), indexing="ij")
    x = (cols + 0.5 * (rows % 2)) * d
    y = rows * d * np.sqrt(3) / 2
    return np.column_stack([x.ravel(), y.ravel()]), d


def lame_from_interior(sim, x0: np.ndarray, d: float) -> tuple[float, float]:
    """λ, μ from the central window: strain from an affine fit of the displacements, stress from
    the link forces, σ = −(1/V) Σ w (F_on_j ⊗ l), each link weighted by its share of ends in the
    window, V = (window discs)·(√3/2)d²·t (exact for a homogeneous field)."""
    x = np.array(sim.positions)
    centre = x0.mean(axis=0)
    span = x0.max(axis=0) - x0.min(axis=0)
    inner = np.all(np.abs(x0 - centre) < 0.3 * span, axis=1)
    fit = np.column_stack([x0[inner] - centre, np.ones(inner.sum())])
    coef, *_ = np.linalg.lstsq(fit, (x - x0)[inner], rcond=None)
    grad = coef[:2].T  # ∂u_i/∂x_j
    eps = 0.5 * (grad + grad.T)

    links = next(t for t in (sim.bonds(), sim.joints(), sim.flat_joints()) if len(t["fn"]))
    a, b = links["tag_a"], links["tag_b"]  # tags are rows here: nothing was removed
    weight = (inner[a].astype(float) + inner[b]) / 2
    arm = x[b] - x[a]
    if "nx" in links:  # joint frame: its fixed normal and ŝ = ẑ × n̂
        n = np.column_stack([links["nx"], links["ny"]])
    else:
        n = arm / np.linalg.norm(arm, axis=1)[:, None]
    t = np.column_stack([-n[:, 1], n[:, 0]])
    force_on_b = links["fn"][:, None] * n + links["fs"][:, None] * t
    volume = inner.sum() * np.sqrt(3) / 2 * d * d * 1.0
    sigma = -np.einsum("k,ki,kj->ij", weight, force_on_b, arm) / volume
    # σ = λ tr(ε) I + 2μ ε: three equations, two unknowns
    tr = eps[0, 0] + eps[1, 1]
    lhs = np.array([[tr, 2 * eps[0, 0]], [tr, 2 * eps[1, 1]], [0.0, 2 * eps[0, 1]]])
    rhs = np.array([sigma[0, 0], sigma[1, 1], sigma[0, 1]])
    (lam, mu), *_ = np.linalg.lstsq(lhs, rhs, rcond=None)
    assert abs(eps[1, 1] / STRAIN - 1) < 0.02 and abs(eps[0, 0]) < 0.02 * STRAIN
    return lam, mu


def strained_lattice(kind: str, ks_over_kn: float):
    """Lattice whose outer two layers are driven to uniaxial strain ε_yy; the interior is free and
    relaxes (local damping) to equilibrium."""
    x0, d = hex_lattice()
    sim = gbmpp.Simulation(damping=0.7)
    sim.add_discs(x0, R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8)
    ks = ks_over_kn * KN
    a, b = sim.pairs_within_gap(2e-4 * R)
    if kind == "bond":
        sim.add_parallel_bonds(
            a, b, gbmpp.ParallelBond(pb_kn=KN, pb_ks=ks, pb_ten=1e12, pb_coh=1e12)
        )
    elif kind == "flat":  # two-element flat joints: the same springs and the bond's bending
        sim.add_flat_joints(a, b, gbmpp.FlatJoint(fj_kn=KN, fj_ks=ks, fj_ten=1e12, fj_coh=1e12))
    else:  # smooth joints whose normals are the centre lines: the same springs, no moment
        normals = x0[b] - x0[a]
        sim.add_smooth_joints(
            a, b, gbmpp.SmoothJoint(sj_kn=KN, sj_ks=ks, sj_ten=1e12, sj_coh=1e12), normals
        )
    # 29·30 links along the rows, 2·30 − 1 between each of the 29 pairs of adjacent rows
    assert len(a) == 29 * 30 + 29 * 59
    lo, hi = x0.min(axis=0), x0.max(axis=0)
    ring = 2.01 * d
    edge = np.flatnonzero(np.any((x0 < lo + ring) | (x0 > hi - ring), axis=1))
    sim.fix(edge)
    ramp = 2000
    rate = STRAIN / (ramp * sim.timestep)
    sim.velocities[edge] = np.column_stack(
        [np.zeros(len(edge)), rate * (x0[edge, 1] - x0[:, 1].mean())]
    )
    sim.run(ramp)
    sim.velocities[edge] = 0.0
    sim.run(6000)
    return sim, x0, d


@pytest.mark.parametrize("kind", ["bond", "joint", "flat"])
@pytest.mark.parametrize("ks_over_kn", [0.1, 0.4, 1.0])
def test_hexagonal_lattice_elastic_constants(kind, ks_over_kn):
    sim, x0, d = strained_lattice(kind, ks_over_kn)
    lam, mu = lame_from_interior(sim, x0, d)
    e_2d = 4 * mu * (lam + mu) / (lam + 2 * mu)
    nu_2d = lam / (lam + 2 * mu)
    kn_link, ks_link = KN * 2 * R, ks_over_kn * KN * 2 * R  # k̄·Ā with Ā = 2R·t, t = 1 m
    e_closed = 2 * np.sqrt(3) * kn_link * (kn_link + ks_link) / (3 * kn_link + ks_link)
    nu_closed = (kn_link - ks_link) / (3 * kn_link + ks_link)
    # measured 1e-5 (geometric nonlinearity at 1e-5 strain); bound 1e-3, inside the 1 %
    assert e_2d == pytest.approx(e_closed, rel=1e-3)
    assert nu_2d == pytest.approx(nu_closed, rel=1e-3, abs=1e-4)
