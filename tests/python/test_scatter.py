"""Property scatter (per-link strengths and stiffnesses): validation, the moments of the draws
against their closed forms, determinism and independent streams, the engine's per-link factors
(a bonded pair breaks at its own strength), the rock file, and a specimen's link tables."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import tomli_w
from conftest import small_rock

import gbmpp
from gbmpp.genesis.specimen import make_specimen
from gbmpp.rocks import LinkScatter, Scatter, loads_rock
from gbmpp.rocks.heterogeneity import with_scatter

N = 40_000  # draws for the moment checks
# Sample moments of N draws scatter as sd/√N (mean) and about cv·√((κ−1)/4N) (sd, κ the
# kurtosis, ≤ 6 for the laws here): 5 of those standard errors is a false alarm once in ~10⁶.
Z = 5.0


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"distribution": "gauss", "cv": 0.1}, "distribution = 'gauss'"),
        ({"distribution": "normal", "cv": -0.1}, "cv = -0.1"),
        ({"distribution": "normal", "cv": 0.5}, "cv = 0.5 .*1/3"),
        ({"distribution": "normal", "cv": float("nan")}, "cv = nan"),
        ({"distribution": "normal", "cv": True}, "cv"),
        ({"distribution": "normal"}, "takes cv"),
        ({"distribution": "normal", "cv": 0.1, "modulus": 3.0}, "no modulus"),
        ({"distribution": "weibull", "modulus": 0.0}, "modulus = 0.0 .*>= 1.0"),
        ({"distribution": "weibull", "modulus": 0.5}, "modulus = 0.5 .*decades"),
        ({"distribution": "weibull", "modulus": -2.0}, "modulus = -2.0"),
        ({"distribution": "weibull", "modulus": float("inf")}, "modulus = inf"),
        ({"distribution": "weibull", "cv": 0.2}, "takes modulus"),
    ],
)
def test_bad_scatter_is_refused_naming_the_field(kw, match):
    with pytest.raises(ValueError, match=match):
        Scatter(**kw)


def moments(scatter: Scatter, seed: int = 7) -> tuple[float, float]:
    x = scatter.draw(np.random.default_rng(seed), N)
    assert x.shape == (N,) and np.all(np.isfinite(x)) and np.all(x > 0)
    return float(x.mean()), float(x.std(ddof=1))


@pytest.mark.parametrize("cv", [0.0, 0.1, 0.23, 1.0 / 3.0])
def test_normal_factors_have_mean_one_and_the_cv(cv):
    mean, sd = moments(Scatter("normal", cv=cv))
    # the truncation at 0 moves the mean by at most φ(3)/3·cv ≈ 0.0015·cv: far inside Z·cv/√N
    assert mean == pytest.approx(1.0, abs=Z * cv / math.sqrt(N) + 1e-15)
    assert sd == pytest.approx(cv, abs=Z * cv * math.sqrt(0.5 / N) + 1e-15)


@pytest.mark.parametrize("m", [2.0, 5.0, 10.0])
def test_weibull_factors_have_mean_one_and_the_closed_form_cv(m):
    scatter = Scatter("weibull", modulus=m)
    cv = math.sqrt(math.gamma(1 + 2 / m) / math.gamma(1 + 1 / m) ** 2 - 1)
    assert scatter.mean_cv == pytest.approx(cv, rel=1e-12)
    mean, sd = moments(scatter)
    assert mean == pytest.approx(1.0, abs=Z * cv / math.sqrt(N))
    assert sd == pytest.approx(cv, abs=Z * cv * math.sqrt(1.5 / N))
    if m == 5.0:  # the docstring's figure
        assert cv == pytest.approx(0.229, abs=5e-4)


def test_factors_are_deterministic_and_streams_independent():
    ls = LinkScatter(strength=Scatter("normal", cv=0.2), stiffness=Scatter("weibull", modulus=4))
    a = ls.factors(11, "bond", 2, 5000)
    assert all(np.array_equal(a[k], ls.factors(11, "bond", 2, 5000)[k]) for k in a)
    others = [
        ls.factors(12, "bond", 2, 5000),  # another seed
        ls.factors(11, "bond", 3, 5000),  # another mineral
        ls.factors(11, "joint", 2, 5000),  # the other family
    ]
    bound = Z / math.sqrt(5000)  # |r| of independent samples: sd 1/√n
    for b in others:
        for k in a:
            assert abs(np.corrcoef(a[k], b[k])[0, 1]) < bound
    assert abs(np.corrcoef(a["tension"], a["cohesion"])[0, 1]) < bound
    # the first n draws do not depend on n: adding links keeps the earlier ones' strengths
    assert np.array_equal(ls.factors(11, "bond", 2, 100)["stiffness"], a["stiffness"][:100])
    only = LinkScatter(stiffness=Scatter("normal", cv=0.1)).factors(1, "joint", 0, 10)
    assert np.array_equal(only["tension"], np.ones(10))
    assert np.array_equal(only["cohesion"], np.ones(10))


R = 1e-3
TEN, KN = 10e6, 1e12


def pair_broken_at(factors) -> float:
    """Normal force [N] at which a bond with these factors breaks in tension, opened slowly."""
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    bond = gbmpp.ParallelBond(pb_kn=KN, pb_ks=KN / 2.5, pb_ten=TEN, pb_coh=2 * TEN)
    assert sim.add_parallel_bonds([0], [1], bond, factors) == 1
    sim.fix([0, 1])
    k = KN * 2 * R * factors.get("stiffness", [1.0])[0]
    sim.velocities[1] = (
        TEN * 2 * R * factors.get("tension", [1.0])[0] / k / 3000 / sim.timestep,
        0,
    )
    last = 0.0
    for _ in range(10_000):
        sim.run(1)
        b = sim.bonds()
        if b["state"][0] != gbmpp.BondState.bonded:
            return -last
        last = b["fn"][0]
    raise AssertionError("the bond never failed")


def test_a_bond_breaks_at_its_own_strength():
    a = 2 * R  # bond area Ā = 2R̄t
    # 1/3000 of the strength per step: the last intact force is within 0.05 % below it
    assert pair_broken_at({}) == pytest.approx(TEN * a, rel=5e-4)
    assert pair_broken_at({"tension": [1.7]}) == pytest.approx(1.7 * TEN * a, rel=5e-4)
    # a stiffer bond breaks at the same force (at a smaller opening)
    assert pair_broken_at({"stiffness": [2.0]}) == pytest.approx(TEN * a, rel=5e-4)


@pytest.mark.parametrize(
    "factors, match",
    [
        ({"tension": [1.0, 2.0]}, r"shape \(1,\)"),
        ({"cohesion": [0.0]}, r"factors\['cohesion'\]\[0\] = 0.0"),
        ({"stiffness": [float("nan")]}, "finite and > 0"),
        ({"friction": [1.0]}, "keys from"),
        ({"tension": ["x"]}, "real numbers"),
    ],
)
def test_bad_link_factors_are_refused(factors, match):
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    bond = gbmpp.ParallelBond(pb_kn=KN, pb_ks=KN, pb_ten=TEN, pb_coh=TEN)
    with pytest.raises(ValueError, match=match):
        sim.add_parallel_bonds([0], [1], bond, factors)
    joint = gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KN, sj_ten=TEN, sj_coh=TEN)
    with pytest.raises(ValueError, match=match):
        sim.add_smooth_joints([0], [1], joint, (1.0, 0.0), factors=factors)


def test_joint_factors_scale_its_strengths_and_stiffnesses():
    sim = gbmpp.Simulation()
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0], [4 * R, 0.0]], R, 2600.0)
    joint = gbmpp.SmoothJoint(sj_kn=KN, sj_ks=KN / 2, sj_fric=0.6, sj_ten=TEN, sj_coh=3 * TEN)
    f = {"tension": [0.5, 2.0], "cohesion": [1.5, 0.25], "stiffness": [3.0, 0.1]}
    sim.add_smooth_joints([0, 1], [1, 2], joint, (1.0, 0.0), factors=f)
    j = sim.joints()
    np.testing.assert_allclose(j["sj_ten"], TEN * np.array(f["tension"]), rtol=1e-15)
    np.testing.assert_allclose(j["sj_coh"], 3 * TEN * np.array(f["cohesion"]), rtol=1e-15)
    np.testing.assert_allclose(j["sj_kn"], KN * np.array(f["stiffness"]), rtol=1e-15)
    np.testing.assert_allclose(j["sj_ks"], KN / 2 * np.array(f["stiffness"]), rtol=1e-15)
    np.testing.assert_array_equal(j["sj_fric"], [0.6, 0.6])  # friction is not scattered


SCATTERED = """
[joint_scatter.strength]
distribution = "weibull"
modulus = 6.0

[minerals.scatter.strength]
distribution = "normal"
cv = 0.2
"""


def test_rock_file_round_trip_and_unchanged_dict_without_scatter():
    rock = small_rock()
    plain = rock.to_dict()
    assert "joint_scatter" not in plain and all("scatter" not in m for m in plain["minerals"])
    s = with_scatter(
        rock,
        LinkScatter(strength=Scatter("normal", cv=0.2), stiffness=Scatter("weibull", modulus=8)),
    )
    back = gbmpp.Rock.from_dict(s.to_dict())
    assert back == s and back.to_dict() == s.to_dict()
    assert back.minerals[0].scatter.stiffness == Scatter("weibull", modulus=8)
    assert back.joint_scatter.strength == Scatter("normal", cv=0.2)
    bad = plain | {"joint_scatter": {"strength": {"distribution": "normal", "cv": 0.9}}}
    with pytest.raises(ValueError, match=r"\[joint_scatter\].strength: scatter cv = 0.9"):
        gbmpp.Rock.from_dict(bad)
    bad = plain | {"joint_scatter": {"strenght": {}}}
    with pytest.raises(ValueError, match="unknown key.*strenght"):
        gbmpp.Rock.from_dict(bad)


def test_rock_file_text_with_scatter():
    one = dataclasses.replace(small_rock().minerals[0], fraction=1.0)
    base = dataclasses.replace(small_rock(), minerals=(one,))
    back = loads_rock(tomli_w.dumps(base.to_dict()) + SCATTERED)
    assert back.minerals[0].scatter.strength == Scatter("normal", cv=0.2)
    assert back.joint_scatter.strength == Scatter("weibull", modulus=6.0)
    assert back.minerals[0].scatter.stiffness is None


@pytest.fixture(scope="module")
def scattered_specimens():
    rock = small_rock()
    cv_bond, m_joint = 0.25, 5.0
    s = dataclasses.replace(
        with_scatter(rock, LinkScatter(strength=Scatter("normal", cv=cv_bond))),
        joint_scatter=LinkScatter(
            strength=Scatter("weibull", modulus=m_joint), stiffness=Scatter("normal", cv=0.1)
        ),
    )
    size = {"width": 0.02, "height": 0.04}
    return rock, s, [make_specimen(x, **size, seed=5) for x in (rock, s, s)]


def test_specimen_link_tables_carry_the_scatter(scattered_specimens):
    rock, s, (plain, a, b) = scattered_specimens
    # the same packing, grains and links: the scatter changes no other random choice
    np.testing.assert_array_equal(plain.sim.positions.shape, a.sim.positions.shape)
    pb, sb = plain.sim.bonds(), a.sim.bonds()
    np.testing.assert_array_equal(pb["tag_a"], sb["tag_a"])
    np.testing.assert_array_equal(plain.sim.joints()["tag_a"], a.sim.joints()["tag_a"])
    # no scatter: every bond has its mineral's strength exactly
    np.testing.assert_array_equal(pb["pb_ten"], rock.minerals[0].bond.pb_ten)
    # scatter: mean and cv of the factors within Z standard errors of the law's
    ratio = sb["pb_ten"] / rock.minerals[0].bond.pb_ten  # small_rock: one bond for all minerals
    n = len(ratio)
    assert n > 500
    assert ratio.mean() == pytest.approx(1.0, abs=Z * 0.25 / math.sqrt(n))
    assert ratio.std(ddof=1) == pytest.approx(0.25, abs=Z * 0.25 * math.sqrt(0.5 / n))
    np.testing.assert_array_equal(sb["pb_kn"], pb["pb_kn"])  # no stiffness scatter on bonds
    j = a.sim.joints()
    cv = Scatter("weibull", modulus=5.0).mean_cv
    r = j["sj_ten"] / rock.joint.sj_ten
    assert r.mean() == pytest.approx(1.0, abs=Z * cv / math.sqrt(len(r)))
    k = j["sj_kn"] / rock.joint.sj_kn
    assert k.std(ddof=1) == pytest.approx(0.1, abs=Z * 0.1 * math.sqrt(0.5 / len(k)))
    np.testing.assert_allclose(j["sj_ks"] / j["sj_kn"], rock.joint.sj_ks / rock.joint.sj_kn)
    # the same seed gives the same strengths, link by link
    np.testing.assert_array_equal(sb["pb_ten"], b.sim.bonds()["pb_ten"])
    np.testing.assert_array_equal(j["sj_coh"], b.sim.joints()["sj_coh"])
