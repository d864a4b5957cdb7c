"""The bonded specimen's relaxation (Rock.specimen_relaxation): FIRE reaches the damped
relaxation's criterion on the same links, breaks nothing, lands on the same equilibrium to far
below a disc's size, is the same for any thread count; the default keeps the rock files of
earlier versions; bad values are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import small_rock

from gbmpp.genesis.relaxation import RELAXED_FORCE_RATIO, relax_specimen
from gbmpp.genesis.specimen import make_specimen
from gbmpp.rocks import Rock

SIZE = {"width": 0.02, "height": 0.04, "seed": 3}


@pytest.fixture(scope="module")
def rock():
    return small_rock()


@pytest.fixture(scope="module")
def damped(rock):
    return make_specimen(rock, **SIZE)


@pytest.fixture(scope="module")
def fire(rock):
    return make_specimen(dataclasses.replace(rock, specimen_relaxation="fire"), **SIZE)


def positions_by_tag(spec):
    return np.array(spec.sim.positions)[np.argsort(np.array(spec.sim.tags))]


def test_fire_meets_the_criterion_on_the_same_links_and_breaks_nothing(damped, fire):
    assert damped.sim.force_ratio() < RELAXED_FORCE_RATIO  # the stage's criterion, both ways
    assert fire.sim.force_ratio() < RELAXED_FORCE_RATIO
    assert len(fire.sim.cracks()["step"]) == 0 == len(damped.sim.cracks()["step"])
    for table in ("bonds", "joints"):  # the links are installed before the relaxation
        a, b = getattr(damped.sim, table)(), getattr(fire.sim, table)()
        np.testing.assert_array_equal(a["tag_a"], b["tag_a"])
        np.testing.assert_array_equal(a["tag_b"], b["tag_b"])


def test_fire_lands_on_the_damped_equilibrium(rock, damped, fire):
    # The relaxation moves a disc by about the locked-in elastic strain times the specimen's
    # size, σ0/E*·H = 0.1 MPa / 62 GPa × 40 mm = 6.5e-8 m (1.6e-4 R_min): two equilibria of
    # the same links reached from the same state differ by less than that
    shift = np.abs(positions_by_tag(fire) - positions_by_tag(damped)).max()
    bound = rock.isotropic_stress / rock.contact.emod * SIZE["height"]
    assert 0 < shift < bound
    # and so does the locked-in stress the links carry, to the residual force ratio's order
    fn_damped = np.mean(np.abs(damped.sim.bonds()["fn"]))
    fn_fire = np.mean(np.abs(fire.sim.bonds()["fn"]))
    assert fn_fire == pytest.approx(fn_damped, rel=1e-3)  # 10× the criterion (measured 1.3e-4)


def test_fire_relaxation_is_the_same_for_any_thread_count(rock, fire):
    one = make_specimen(dataclasses.replace(rock, specimen_relaxation="fire"), threads=1, **SIZE)
    np.testing.assert_array_equal(np.array(one.sim.positions), np.array(fire.sim.positions))
    assert one.sim.step == fire.sim.step


def test_the_default_keeps_earlier_rock_files(rock):
    assert rock.specimen_relaxation == "damped" and "specimen_relaxation" not in rock.to_dict()
    fire = dataclasses.replace(rock, specimen_relaxation="fire")
    assert fire.to_dict()["specimen_relaxation"] == "fire"
    assert Rock.from_dict(fire.to_dict()).specimen_relaxation == "fire"


@pytest.mark.parametrize("value", ["slow", "FIRE", "", 1, None])
def test_bad_specimen_relaxation(rock, value):
    with pytest.raises(ValueError, match="specimen_relaxation = .* is not allowed: it must be"):
        dataclasses.replace(rock, specimen_relaxation=value)
    d = rock.to_dict() | {"specimen_relaxation": value}
    if value is not None:  # TOML has no null
        with pytest.raises(ValueError, match="specimen_relaxation"):
            Rock.from_dict(d)


def test_relax_specimen_refuses_an_unknown_method(damped):
    with pytest.raises(ValueError, match="specimen_relaxation = 'slow' is not allowed"):
        relax_specimen(damped.sim, "slow")
