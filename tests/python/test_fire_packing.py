"""The fine packing's stress stage by FIRE (pack_box's packing_relaxation = "fire"): the secant
controller on a stress law with a known answer, the packing's genesis targets, determinism,
Simulation.minimize's own checks, and bad values refused. Whether it takes fewer steps depends
on the size (bench/RESULTS.md, "FIRE for the stress stage"), so no test claims it."""

from __future__ import annotations

import numpy as np
import pytest
from test_soft_packing import SIGMA0, assert_genesis_targets
from test_soft_packing import pack as soft_pack

from gbmpp.engine import Simulation
from gbmpp.genesis.stress_fire import K_START, reduce_to_stress


def pack(relaxation="fire", threads=None):
    """test_soft_packing.py's ~700-disc box, its stress stage relaxed by `relaxation`."""
    return soft_pack(threads=threads, packing_relaxation=relaxation)


@pytest.fixture(scope="module")
def fire():
    return pack()


class LinearPacking:
    """A stand-in for the engine: its stress is K·(s − s_jam) for a uniform radius scale s,
    relaxed at once (force ratio 0); it counts the radius changes and relaxations."""

    def __init__(self, k: float, s_jam: float, radii: np.ndarray) -> None:
        self.k, self.s_jam, self.r0 = k, s_jam, radii.copy()
        self.scale, self.changes, self.relaxations = 1.0, 0, 0

    def set_radii(self, r: np.ndarray) -> None:
        self.scale = float(r[0] / self.r0[0])
        self.changes += 1

    def force_ratio(self) -> float:
        return 0.0

    def stress(self) -> float:
        return max(0.0, self.k * (self.scale - self.s_jam))

    def minimize(self, tol: float, steps: int) -> int:
        self.relaxations += 1
        return 1


def control(fake: LinearPacking, radii: np.ndarray, emod: float) -> np.ndarray:
    """The stress stage's controller on the stand-in, at the default band (3 %)."""
    return reduce_to_stress(
        fake,  # type: ignore[arg-type]  # the controller needs set_radii and force_ratio only
        radii,
        fake.stress,
        fake.minimize,
        isotropic_stress=SIGMA0,
        emod=emod,
        stress_tolerance=0.03,
        force_ratio_tol=1e-3,
        max_changes=60,
    )


@pytest.mark.parametrize("k_ratio", [0.1, 0.2, K_START])
def test_the_secant_lands_on_the_target_the_step_after_it_measures_the_slope(k_ratio):
    # a linear law from 5σ0: the first change uses K_START·2E*, so it lands where K_START/K_true
    # puts it; the second uses the measured secant, exact on a line but for the change being
    # relative (r ← r(1 + Δ)): an error of order Δ = 5σ0/K, 2.5e-4 here, so 1e-3 bounds it.
    # From 5σ0 the decade rule does not bind (it binds above 10σ0)
    emod = 1e10
    k = k_ratio * 2 * emod
    fake = LinearPacking(k, 1.0, np.full(4, 1e-3))
    fake.scale = 1.0 + 5 * SIGMA0 / k
    r = fake.r0 * fake.scale
    out = control(fake, r, emod)
    assert fake.changes == (1 if k_ratio == K_START else 2)
    assert fake.stress() == pytest.approx(SIGMA0, rel=1e-3)
    np.testing.assert_allclose(out / fake.r0, fake.scale, rtol=1e-12)


def test_an_unjammed_packing_grows_back_until_it_jams():
    # started below 0.2 σ0 (unjammed): the radii grow by doubling steps, then the secant aims
    emod = 1e10
    k = 0.3 * 2 * emod
    fake = LinearPacking(k, 1.0, np.full(3, 1e-3))
    fake.scale = 1.0 - 1e-4  # below jamming: zero stress
    control(fake, fake.r0 * fake.scale, emod)
    assert fake.stress() == pytest.approx(SIGMA0, rel=0.03)
    assert fake.changes < 20


def test_a_fire_packing_meets_the_genesis_targets(fire):
    # the same targets as the damped soft packing's (test_soft_packing.py)
    assert_genesis_targets(fire)


def test_a_fire_packing_is_the_same_on_one_and_two_threads():
    # ~700 discs are one chunk of FIRE's sums (1,024 rows), so this checks the procedure's
    # own choices; tests/cpp/test_fire.cpp checks the sums on 1,600 discs (two chunks)
    one, two = pack(threads=1), pack(threads=2)
    np.testing.assert_array_equal(one.positions, two.positions)
    np.testing.assert_array_equal(one.radii, two.radii)
    assert one.steps == two.steps


def test_minimize_relaxes_and_restores_the_damping():
    sim = Simulation(damping=0.7, num_threads=1)
    rng = np.random.default_rng(3)
    x, y = np.meshgrid(np.arange(8), np.arange(8))
    pos = np.column_stack([x.ravel(), y.ravel()]) * 1.9e-3 + rng.uniform(-2e-4, 2e-4, (64, 2))
    sim.add_discs(pos, np.full(64, 1e-3), np.full(64, 2650.0))
    sim.set_linear(emod=1e9, kratio=1.0, fric=0.0)
    for point, normal in [((-1e-3, 0), (1, 0)), ((14.3e-3, 0), (-1, 0))]:
        sim.add_wall(point, normal)
    for point, normal in [((0, -1e-3), (0, 1)), ((0, 14.3e-3), (0, -1))]:
        sim.add_wall(point, normal)
    sim.refresh()
    before = sim.force_ratio()
    steps = sim.minimize(1e-4, 20000, 50)
    assert isinstance(steps, int) and 0 < steps < 20000 and steps % 50 == 0
    assert sim.force_ratio() < 1e-4 < before
    assert sim.damping == 0.7


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"force_ratio_tol": 0.0}, "force_ratio_tol"),
        ({"force_ratio_tol": float("nan")}, "force_ratio_tol"),
        ({"max_steps": -1}, "max_steps"),
        ({"max_steps": 1.5}, "max_steps"),
        ({"check_every": 0}, "check_every"),
    ],
)
def test_minimize_refuses_bad_arguments_naming_the_field(kw, field):
    sim = Simulation(num_threads=1)
    sim.add_discs([[0.0, 0.0]], [1e-3], [2650.0])
    args = {"force_ratio_tol": 1e-3, "max_steps": 10, "check_every": 1} | kw
    with pytest.raises(ValueError, match=rf"{field} = .* is not allowed"):
        sim.minimize(**args)


@pytest.mark.parametrize("value", ["FIRE", "", None, 1, "damping"])
def test_bad_packing_relaxation_is_refused_naming_the_field(value):
    with pytest.raises(ValueError, match=r"packing_relaxation = .* is not allowed"):
        pack(relaxation=value)
