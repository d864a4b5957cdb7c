"""Golden-file tests: five small fixed-seed scenes whose forces, positions, link tables and crack
logs must not change unless a change of physics is meant (then: pytest --update-golden, review
the diff, commit the files with the change that explains them).

The scenes cover every force family and control path of a step: a frictional contact pair, a
parallel bond loaded to failure, an unbonded smooth joint in slip with dilation, a servo wall on
a small packing, and a few-hundred-disc GBM specimen loaded by the UCS protocol. The specimen is
read from a file written by gbmpp 0.1.0 (tests/data/golden/gbm_specimen_0.1.0.h5), so the test
also proves that such files still load. Only the public ``gbmpp`` names are used.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from conftest import small_rock
from golden import GOLDEN_DIR, compare, record

import gbmpp

R = 1e-3  # m, disc radius of the two-disc scenes
SPECIMEN = GOLDEN_DIR / "gbm_specimen_0.1.0.h5"
GENESIS = {"width": 0.015, "height": 0.03, "seed": 3}  # how SPECIMEN was made (small_rock)


@pytest.fixture
def update(request) -> bool:
    return bool(request.config.getoption("--update-golden"))


def test_contact_pair(update):
    """A disc pressed by gravity onto a spinning kinematic disc: normal spring, Coulomb slip
    and the shear history while it slides off sideways."""
    sim = gbmpp.Simulation(damping=0.3, gravity=(0.0, -1e4))
    seated = np.sqrt((1.8 * R - 3e-8) ** 2 - (0.1 * R) ** 2)  # 30 nm overlap, about m·g/kn
    sim.add_discs([[0.0, 0.0], [0.1 * R, seated]], [R, 0.8 * R], [2600.0, 3000.0])
    sim.set_linear(kn=2e9, ks=8e8, fric=0.3)
    sim.fix([0])
    sim.spins[:] = [20.0, -3.0]
    sim.velocities[1] = (0.01, 0.0)
    parts = {}
    for k in range(4):
        sim.run(250)
        parts |= record(sim, f"{k}/")
        assert len(parts[f"{k}/contacts/fn"]) == 1, "the discs are meant to stay in contact"
    compare("contact_pair", parts, update)


def test_bonded_pair_to_failure(update):
    """A parallel bond opened, sheared and bent by a prescribed motion until it breaks, then
    the two discs in frictional contact."""
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    bond = gbmpp.ParallelBond(pb_kn=1e12, pb_ks=4e11, pb_ten=10e6, pb_coh=20e6, pb_fa=20.0)
    assert sim.bond_contacts(bond, gap=1e-9) == 1
    sim.fix([0])
    sim.fix([1], spin=False)
    sim.velocities[1] = (2e-3, 3e-3)
    sim.spins[1] = 0.5
    parts = {}
    for k in range(4):
        sim.run(400)
        parts |= record(sim, f"{k}/")
    assert len(sim.cracks()["step"]) == 1, "the scene is meant to break its bond"
    compare("bonded_pair", parts, update)


def test_smooth_joint_in_slip(update):
    """An unbonded smooth joint at 30° to the centre line closed, then sheared past its
    friction limit with dilation; a bonded one beside it breaks in tension."""
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * R, 0.0], [0.0, 3 * R], [2 * R, 3 * R]], R, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    theta = np.radians(30.0)
    normal = np.array([np.cos(theta), np.sin(theta)])
    free = gbmpp.SmoothJoint(sj_kn=2e13, sj_ks=1e13, sj_fric=0.4, sj_da=10.0, bonded=False)
    bonded = gbmpp.SmoothJoint(
        sj_kn=2e13, sj_ks=1e13, sj_fric=0.4, sj_ten=5e6, sj_coh=50e6, sj_fa=30.0
    )
    sim.add_smooth_joints([0], [1], free, normal)
    sim.add_smooth_joints([2], [3], bonded, -normal)
    sim.fix([0, 1, 2, 3])
    parts = {}
    sim.velocities[1] = -1e-3 * normal  # close the free joint
    sim.velocities[3] = 2e-3 * normal  # open the bonded one
    sim.run(300)
    parts |= record(sim, "0/")
    sim.velocities[1] = 5e-3 * np.array([-normal[1], normal[0]])  # slide along the plane
    for k in range(1, 4):
        sim.run(300)
        parts |= record(sim, f"{k}/")
    assert np.any(sim.joints()["slip"] == 1), "the scene is meant to slip"
    compare("smooth_joint", parts, update)


def test_servo_wall_on_a_packing(update):
    """A polydisperse packing in a box whose lid is servo-controlled to a target force."""
    rng = np.random.default_rng(11)
    n, pitch = 10, 2.0e-3
    gx, gy = np.meshgrid(np.arange(n), np.arange(n))
    pos = (np.column_stack([gx.ravel(), gy.ravel()]) + 0.5) * pitch
    pos += rng.uniform(-0.05, 0.05, size=pos.shape) * pitch
    radius = rng.uniform(0.45, 0.55, size=len(pos)) * pitch
    sim = gbmpp.Simulation(damping=0.7)
    sim.add_discs(pos, radius, 2650.0)
    sim.set_linear(emod=1e8, kratio=2.5, fric=0.5)
    sim.add_wall((0.0, 0.0), (1.0, 0.0))
    sim.add_wall((n * pitch, 0.0), (-1.0, 0.0))
    sim.add_wall((0.0, 0.0), (0.0, 1.0), fric=0.2)
    lid = sim.add_wall((0.0, n * pitch + 1e-4), (0.0, -1.0))
    sim.servo_wall(lid, force=2e4, vmax=0.5, gain=0.4)
    parts = {}
    for k in range(4):
        sim.run(250)
        parts |= record(sim, f"{k}/")
    compare("servo_wall", parts, update)


def _make_golden_specimen() -> gbmpp.Specimen:
    return gbmpp.make_specimen(
        small_rock(),
        width=GENESIS["width"],
        height=GENESIS["height"],
        seed=GENESIS["seed"],
        threads=1,
    )


def _numpy_dispatch() -> list[str]:
    """The SIMD targets numpy dispatches to on this machine (its sums may differ by them)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return sorted(k for k in __cpu_dispatch__ if __cpu_features__.get(k))


def test_gbm_specimen_under_ucs(update, tmp_path):
    """The UCS protocol on a 0.1.0 specimen file: 16 chunks of 50 steps at 60/s, fast enough to
    crack it; the protocol's history and the engine state are compared."""
    # SPECIMEN was written by gbmpp 0.1.0 and is never rewritten: it is the test that such files
    # still load (made from GENESIS on the machine of gbm_specimen_machine.json)
    spec = gbmpp.load_specimen(SPECIMEN, threads=1)
    assert 200 <= spec.n_particles <= 800
    control = gbmpp.Control(stop_after_chunks=15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(gbmpp.Interrupted) as stop:
            gbmpp.ucs(spec, strain_rate=60.0, chunk=50, ramp_steps=100, control=control)
    history = stop.value.state.load.history
    parts = record(spec.sim) | {f"history/{k}": np.asarray(v) for k, v in history.items()}
    assert len(parts["cracks/step"]) > 0, "the scene is meant to crack"
    compare("gbm_specimen_ucs", parts, update)


def test_gbm_genesis_matches_the_stored_specimen():
    """A new genesis with the stored seed gives the stored specimen, bit for bit, where numpy
    dispatches to the same SIMD targets as the machine that wrote it (its float sums depend on
    them; across such machines see the README's reproducibility note)."""
    machine = json.loads((GOLDEN_DIR / "gbm_specimen_machine.json").read_text())
    if machine["numpy_dispatch"] != _numpy_dispatch() or machine["numpy"] != np.__version__:
        pytest.skip(
            f"written with numpy {machine['numpy']} on {machine['numpy_dispatch']}, "
            f"this is numpy {np.__version__} on {_numpy_dispatch()}"
        )
    stored = gbmpp.load_specimen(SPECIMEN, threads=1)
    fresh = _make_golden_specimen()
    assert fresh.n_particles == stored.n_particles
    assert (fresh.n_bonds, fresh.n_joints) == (stored.n_bonds, stored.n_joints)
    assert fresh.heterogeneity == stored.heterogeneity
    a, b = record(fresh.sim), record(stored.sim)
    for key in (
        "tags",
        "positions",
        "rotations",
        "bonds/tag_lo",
        "bonds/tag_hi",
        "joints/tag_lo",
        "joints/tag_hi",
        "joints/nx",
        "joints/ny",
        "joints/area",
    ):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    np.testing.assert_array_equal(fresh.particle_grain, stored.particle_grain)
