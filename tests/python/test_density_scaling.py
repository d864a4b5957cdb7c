"""Density scaling (gbmpp.engine.density_scaling): each disc's own stability limit made equal with
the total mass kept; a scaled test's statics (E, ν) against the same test unscaled."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import make_box_packing, make_two_discs, small_rock

from gbmpp.engine.density_scaling import RESCALE_SPREAD, rescale_if_spread, scale_densities
from gbmpp.genesis.specimen import make_specimen
from gbmpp.protocols import loading, ucs
from gbmpp.protocols.common import loading_params


def test_scaling_equalises_each_discs_limit_and_keeps_the_mass():
    sim = make_box_packing(nx=12, ny=12)
    sim.refresh()
    mass0 = np.array(sim.masses)
    q0 = sim.unit_mass_stiffness().max(axis=1)
    record = scale_densities(sim)
    mass1 = np.array(sim.masses)
    # the total mass is kept to rounding (a sum of 144 positive terms)
    assert mass1.sum() == pytest.approx(mass0.sum(), rel=1e-12)
    # the springs are where they were, so each disc's rows are too, and Q_k/m_k is one number
    q1 = sim.unit_mass_stiffness().max(axis=1)
    np.testing.assert_allclose(q1, q0, rtol=1e-12)
    ratio = q1 / mass1
    assert ratio.max() / ratio.min() == pytest.approx(1.0, abs=1e-12)
    assert record.scaled_discs == 144
    assert record.factor_min < 1.0 < record.factor_max  # lighter and heavier discs both
    # not a theorem (the engine's bound mixes two discs' masses): a fact of this packing,
    # deterministic, that the scaling must keep
    assert record.gain > 1.0
    # the densities follow the masses: ρ = m/(πR²t)
    area = np.pi * np.asarray(sim.radii) ** 2 * sim.thickness
    np.testing.assert_allclose(np.asarray(sim.densities) * area, mass1, rtol=1e-12)


def test_with_equal_masses_the_engine_bound_is_the_unit_mass_one():
    # equal masses and inertias over the discs' own R²/2: the engine's b̃ is the unit-mass one over
    # √m for every DOF, so its limit is 2/√(max Q/m) exactly (a wrong θ weighting would show)
    sim = make_box_packing(nx=8, ny=8)
    radius = np.asarray(sim.radii)
    sim.set_density(2650.0 * (radius.mean() / radius) ** 2)
    mass = np.array(sim.masses)
    np.testing.assert_allclose(mass, mass[0], rtol=1e-12)
    q = sim.unit_mass_stiffness().max(axis=1)
    assert sim.stability_limit() == pytest.approx(2.0 / np.sqrt(q.max() / mass[0]), rel=1e-12)


def test_equal_discs_in_equal_surroundings_keep_their_density():
    # two equal discs in contact: each sees the same springs, so the factor is 1 for both
    sim = make_two_discs(gap=-1e-5)
    rho0 = np.array(sim.densities)
    record = scale_densities(sim)
    np.testing.assert_allclose(sim.densities, rho0, rtol=1e-12)
    assert record.gain == pytest.approx(1.0, rel=1e-12)


def _spread(sim) -> float:
    """max_k Q_k/m_k over Σ Q_k / Σ m_k, over the discs with a spring (1 right after a scaling)."""
    need = sim.unit_mass_stiffness().max(axis=1)
    mass = np.asarray(sim.masses)
    on = need > 0
    return float((need[on] / mass[on]).max() / (need[on].sum() / mass[on].sum()))


def test_a_fresh_scaling_is_left_alone():
    sim = make_box_packing(nx=10, ny=10)
    scale_densities(sim)
    rho = np.array(sim.densities)
    assert _spread(sim) == pytest.approx(1.0, abs=1e-12)
    assert rescale_if_spread(sim) is None
    np.testing.assert_array_equal(sim.densities, rho)


def test_a_drifted_scaling_is_made_again_and_a_small_drift_is_not():
    sim = make_box_packing(nx=10, ny=10)
    scale_densities(sim)
    rho = np.array(sim.densities)
    mass_scaled = np.array(sim.masses).sum()
    # one disc 1 % lighter: its Q/m rises 1.01-fold, under the 1.04 that triggers a rescaling
    small = rho.copy()
    small[17] *= 0.99
    sim.set_density(small)
    assert 1.0 < _spread(sim) < RESCALE_SPREAD
    assert rescale_if_spread(sim) is None
    # one disc half as heavy: Q/m doubles, as a light disc's does when it gains springs
    halved = rho.copy()
    halved[17] *= 0.5
    sim.set_density(halved)
    assert _spread(sim) > RESCALE_SPREAD
    mass_before = np.array(sim.masses).sum()
    record = rescale_if_spread(sim)
    assert record is not None and record.scaled_discs == 100
    assert np.array(sim.masses).sum() == pytest.approx(mass_before, rel=1e-12)
    assert _spread(sim) == pytest.approx(1.0, abs=1e-12)
    # the springs did not change, so m_k = c·Q_k both times, c in the ratio of the two totals
    np.testing.assert_allclose(sim.densities, rho * mass_before / mass_scaled, rtol=1e-12)


def test_no_spring_is_refused_by_name():
    sim = make_two_discs(gap=1e-2)
    with pytest.raises(ValueError, match="density scaling needs springs"):
        scale_densities(sim)


def test_bad_density_scaling_argument_is_named():
    args = {"strain_rate": 2.0, "stop_fraction": 0.8, "max_strain": 0.02, "chunk": 200}
    with pytest.raises(ValueError, match="density_scaling = 'yes' is not allowed"):
        loading_params(**args, ramp_steps=0, snapshots=(), density_scaling="yes")  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def plain_and_scaled():
    out = []
    for scaled in (False, True):
        spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=3)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            out.append(ucs(spec, strain_rate=4.0, density_scaling=scaled))
    return out


def test_a_scaled_ucs_takes_fewer_steps_with_the_same_elastic_response(plain_and_scaled):
    plain, scaled = (r.summary for r in plain_and_scaled)
    assert scaled["numerics"]["density_scaling"] is True
    assert plain["numerics"]["density_scaling"] is False
    assert scaled["steps"] < plain["steps"]
    # E and ν are statics: the masses move them only through the test's departure from
    # equilibrium. By analogy with the rate (a different change of the dynamics), halving the
    # rate moves them by under 1.2 % on the calibrated preset (bench/RESULTS.md, the rate
    # ladder); 2 % allows that and the coarse specimen's scatter between two loadings
    assert scaled["youngs_modulus_pa"] == pytest.approx(plain["youngs_modulus_pa"], rel=0.02)
    assert scaled["poisson_ratio"] == pytest.approx(plain["poisson_ratio"], rel=0.02)


def test_the_loading_loop_keeps_the_limits_equal_before_every_chunk(monkeypatch):
    # after the rule has run, before a chunk, no disc's Q/m lies more than the spread above the
    # mean: the loop calls it before every chunk, and it equalises when it must
    spreads: list[float] = []
    rescaled = 0
    real = loading.rescale_if_spread

    def checked(sim):
        nonlocal rescaled
        record = real(sim)
        rescaled += record is not None
        spreads.append(_spread(sim))
        return record

    monkeypatch.setattr(loading, "rescale_if_spread", checked)
    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = ucs(spec, strain_rate=4.0, density_scaling=True, max_strain=0.004, chunk=100)
    assert len(spreads) == len(result.history["step"]) - 1  # one call per chunk
    assert max(spreads) <= RESCALE_SPREAD
    assert rescaled >= 1, "the test must drift past the spread for this to test the rescaling"
    assert result.summary["numerics"]["density_rescale_spread"] == RESCALE_SPREAD


def test_an_unscaled_test_records_no_rescaling_rule(plain_and_scaled):
    plain, scaled = (r.summary for r in plain_and_scaled)
    assert plain["numerics"]["density_rescale_spread"] is None
    assert scaled["numerics"]["density_rescale_spread"] == RESCALE_SPREAD
