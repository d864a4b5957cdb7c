"""Factories for small scenes shared by the Python tests."""

from __future__ import annotations

import json
import os
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import gbmpp


def make_two_discs(gap: float = 1e-5, v0: float = 0.1, radius: float = 1e-3) -> gbmpp.Simulation:
    sim = gbmpp.Simulation(damping=0.0)
    sim.add_discs([[0.0, 0.0], [2 * radius + gap, 0.0]], radius, 2500.0)
    sim.set_linear(kn=1e6, ks=0.0, fric=0.0)
    v = sim.velocities
    v[0, 0], v[1, 0] = v0, -v0
    return sim


def make_box_packing(
    nx: int = 20, ny: int = 20, seed: int = 1, fric: float = 0.5, threads: int | None = None
) -> gbmpp.Simulation:
    """Jittered grid of touching polydisperse discs in a box whose top wall moves down."""
    rng = np.random.default_rng(seed)
    pitch = 2.0e-3
    gx, gy = np.meshgrid(np.arange(nx), np.arange(ny))
    pos = np.column_stack([gx.ravel(), gy.ravel()]) * pitch + pitch / 2
    pos += rng.uniform(-0.05, 0.05, size=pos.shape) * pitch
    radius = rng.uniform(0.45, 0.55, size=len(pos)) * pitch
    sim = gbmpp.Simulation(damping=0.7, num_threads=threads)
    sim.add_discs(pos, radius, 2650.0)
    sim.set_linear(emod=1e8, kratio=2.5, fric=fric)
    sim.add_wall((0.0, 0.0), (1.0, 0.0))
    sim.add_wall((nx * pitch, 0.0), (-1.0, 0.0))
    sim.add_wall((0.0, 0.0), (0.0, 1.0))
    sim.add_wall((0.0, ny * pitch), (0.0, -1.0), velocity=(0.0, -0.05))
    return sim


@pytest.fixture
def two_discs() -> gbmpp.Simulation:
    return make_two_discs()


@pytest.fixture
def box_packing() -> gbmpp.Simulation:
    return make_box_packing()


def small_rock():
    """LdB granite at a coarser resolution, for fast specimen tests: discs of 0.4–0.66 mm and
    grains of 2–5 mm (so every grain holds several discs), with the uncalibrated micro-parameters
    of Potyondy & Cundall's BPM (pb 157 MPa, joints half of it): the mechanics tests stay
    independent of the preset's calibration, and a UCS of it peaks at ~100 MPa in few steps.
    Its packing is PFC's (packing_stiffness 1, the 2026-12-17 preset's): the specimens of the
    tests did not change when the preset's packing did."""
    import dataclasses

    from gbmpp import rocks
    from gbmpp.engine import ParallelBond, SmoothJoint
    from gbmpp.rocks import GrainSize

    rock = rocks.get("ldb-granite-2026-12-17")
    bond = ParallelBond(pb_emod=62e9, pb_kratio=2.5, pb_ten=157e6, pb_coh=157e6, pb_fa=0.0)
    sj_kn = 62e9 / (2 * 0.27e-3 * (1 + 1.66) / 2)
    joint = SmoothJoint(
        sj_kn=sj_kn,
        sj_ks=sj_kn / 2.5,
        sj_fric=0.5,
        sj_da=0.0,
        sj_ten=78.5e6,
        sj_coh=78.5e6,
        sj_fa=0.0,
    )
    sizes = [(2.0e-3, 4.0e-3), (3.0e-3, 5.0e-3), (2.5e-3, 4.5e-3), (1.6e-3, 2.4e-3)]
    minerals = tuple(
        dataclasses.replace(m, grain_size=GrainSize(*s), bond=bond)
        for m, s in zip(rock.minerals, sizes, strict=True)
    )
    return dataclasses.replace(rock, minerals=minerals, radius_min=0.4e-3, joint=joint)


@pytest.fixture(autouse=True, scope="session")
def private_core_registry(tmp_path_factory):
    """The suite's simulations keep their core-sharing entries in a registry of their own, so a
    study running beside the tests is not told to make room for them (gbmpp.engine.sharing)."""
    old = os.environ.get("GBMPP_SHARE_DIR")
    os.environ["GBMPP_SHARE_DIR"] = str(tmp_path_factory.mktemp("core-registry"))
    yield
    if old is None:
        os.environ.pop("GBMPP_SHARE_DIR", None)
    else:
        os.environ["GBMPP_SHARE_DIR"] = old


def pytest_addoption(parser):
    parser.addoption(
        "--update-golden",
        action="store_true",
        default=False,
        help="rewrite the golden files of tests/data/golden (then review the diff)",
    )


def assert_same_result(a: Path, b: Path) -> None:
    """Two test output folders hold the same result: summary.json but for the wall time and the
    run record (argv, threads, time), and history.csv and cracks.csv byte for byte."""
    first, second = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for s in (first, second):
        s.pop("wall_time_s"), s.pop("run")
    assert first == second
    for name in ("history.csv", "cracks.csv"):
        assert (a / name).read_text() == (b / name).read_text(), name


SIGMA3 = 10e6  # the biaxial fixture's confinement, Pa


@pytest.fixture(scope="session")
def disc_result():
    """A Brazilian test of a 30 mm disc of small_rock (shared by the protocol and report tests)."""
    from gbmpp.genesis.specimen import make_specimen
    from gbmpp.protocols import brazilian

    spec = make_specimen(small_rock(), shape="disc", diameter=0.03, seed=5)
    return brazilian(spec)  # 0.5 /s: the 95th-percentile imbalance is 0.7 % (1.6 % at 1 /s)


@pytest.fixture(scope="session")
def biaxial_result():
    """A biaxial test at SIGMA3 of a 20 × 40 mm specimen of small_rock."""
    from gbmpp.genesis.specimen import make_specimen
    from gbmpp.protocols import biaxial

    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return biaxial(spec, SIGMA3, strain_rate=2.0)


@pytest.fixture(scope="session")
def ucs_result():
    """A UCS test of a 20 × 40 mm specimen of small_rock at 4/s (coarse and fast)."""
    from gbmpp.genesis.specimen import make_specimen
    from gbmpp.protocols import ucs

    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ucs(spec, strain_rate=4.0)


VOCABULARY = Path(__file__).resolve().parents[2] / "docs" / "vocabulary.md"


def vocabulary_table(title: str, names: str = r"[a-zA-Z_.0-9<>]+") -> dict[str, str]:
    """docs/vocabulary.md's table under "## title": each `name` of a row's first cell (matching
    the regex `names`) → its unit cell as written (a row listing several names and units gives
    the k-th unit to the k-th name, the last unit to the rest)."""
    body = VOCABULARY.read_text().split(f"## {title}", 1)[1].split("\n## ", 1)[0]
    out = {}
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if not line.startswith("| `") or len(cells) < 2:
            continue
        units = [u.strip() for u in cells[1].split(",")]
        for k, name in enumerate(re.findall(f"`({names})`", cells[0])):
            out[name] = units[min(k, len(units) - 1)]
    return out
