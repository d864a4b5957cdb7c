"""Bad input gives a ValueError (or IndexError) naming the field and what is allowed."""

from __future__ import annotations

import numpy as np
import pytest

import gbmpp


@pytest.fixture
def sim() -> gbmpp.Simulation:
    s = gbmpp.Simulation()
    s.set_linear(kn=1e6, ks=4e5, fric=0.5)
    return s


@pytest.mark.parametrize(
    ("radius", "density", "match"),
    [
        (0.0, 2600.0, r"radius\[0\] = 0 .*> 0"),
        (-1e-3, 2600.0, r"radius\[0\] = -0.001 .*> 0"),
        (np.nan, 2600.0, r"radius\[0\] = nan"),
        (1e-3, 0.0, r"density\[0\] = 0 .*> 0"),
        (1e-3, -5.0, r"density\[0\] = -5 .*> 0"),
    ],
)
def test_bad_disc_values(sim, radius, density, match):
    with pytest.raises(ValueError, match=match):
        sim.add_discs([[0.0, 0.0]], radius, density)
    assert sim.n_particles == 0  # nothing half-added


def test_nan_coordinates(sim):
    with pytest.raises(ValueError, match=r"position\[1\] = \(nan, 0\).*finite"):
        sim.add_discs([[0.0, 0.0], [np.nan, 0.0]], 1e-3, 2600.0)


def test_arrays_of_different_lengths(sim):
    with pytest.raises(ValueError, match=r"radius must be a scalar or have shape \(2,\)"):
        sim.add_discs([[0.0, 0.0], [1.0, 0.0]], [1e-3, 1e-3, 1e-3], 2600.0)
    with pytest.raises(ValueError, match=r"positions must have shape \(N, 2\)"):
        sim.add_discs([[0.0, 0.0, 0.0]], 1e-3, 2600.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"kn": 0.0, "ks": 1.0}, r"kn = 0 .*> 0"),
        ({"kn": -1.0, "ks": 1.0}, r"kn = -1 .*> 0"),
        ({"kn": 1e6, "ks": -1.0}, r"ks = -1 .*>= 0"),
        ({"emod": -1e9, "kratio": 2.5}, r"emod = -1000000000 .*> 0"),
        ({"emod": 1e9, "kratio": 0.0}, r"kratio = 0 .*> 0"),
        ({"kn": 1e6, "ks": 1e5, "fric": -0.1}, r"fric = -0.1 .*>= 0"),
        ({"kn": 1e6, "emod": 1e9}, r"either kn .* or emod"),
    ],
)
def test_bad_stiffness(sim, kwargs, match):
    with pytest.raises(ValueError, match=match):
        sim.set_linear(**kwargs)


def test_zero_length_wall_normal(sim):
    with pytest.raises(ValueError, match=r"wall normal = \(0, 0\).*non-zero"):
        sim.add_wall((0.0, 0.0), (0.0, 0.0))


def test_timestep_above_limit_is_refused(sim):
    sim.add_discs([[0.0, 0.0], [1.99e-3, 0.0]], 1e-3, 2600.0)
    limit = sim.stability_limit()
    with pytest.raises(ValueError, match=r"timestep = .* above the stability limit"):
        sim.timestep = 1.2 * limit
    sim.timestep = 0.95 * limit  # allowed
    assert sim.timestep == 0.95 * limit
    with pytest.raises(ValueError, match=r"timestep = -1 s .*>= 0"):
        sim.timestep = -1.0


def test_bad_damping_and_steps(sim):
    with pytest.raises(ValueError, match=r"damping = 1 .*\[0, 1\)"):
        sim.damping = 1.0
    sim.add_discs([[0.0, 0.0]], 1e-3, 2600.0)
    with pytest.raises(ValueError, match=r"n_steps = -3"):
        sim.run(-3)
    with pytest.raises(ValueError, match=r"n_steps = 2.5"):
        sim.run(2.5)


def test_indices_are_checked(sim):
    sim.add_discs([[0.0, 0.0]], 1e-3, 2600.0)
    with pytest.raises(IndexError, match=r"wall index 3 is out of range"):
        sim.wall(3)
    with pytest.raises(IndexError, match=r"particle row 7 is out of range"):
        sim.fix([7])
    with pytest.raises(ValueError, match=r"tag 99 does not name a particle"):
        sim.index_of(99)


def test_run_without_particles_or_contact_model():
    s = gbmpp.Simulation()
    with pytest.raises(ValueError, match="no particles"):
        s.run(1)
    s.add_discs([[0.0, 0.0]], 1e-3, 2600.0)
    with pytest.raises(ValueError, match="linear contact model is not set"):
        s.run(1)


def test_nan_state_stops_the_run_and_names_the_particle(sim):
    sim.add_discs([[0.0, 0.0], [3e-3, 0.0]], 1e-3, 2600.0)
    sim.run(2)
    sim.velocities[1, 1] = np.inf
    with pytest.raises(gbmpp.SimulationError, match=r"particle tag 1 .* at step"):
        sim.run(5)
