"""Plain bonded-particle models (no grain structure) and the two contact-stiffness conventions:
the rock file, the specimen's links, and the stiffness of every contact against its formula."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import tomli_w

import gbmpp
from gbmpp.genesis.specimen import make_specimen
from gbmpp.rocks import LinearContact, loads_rock

SIZE = {"width": 0.012, "height": 0.024}


@pytest.fixture(scope="module")
def bpm():
    return gbmpp.rocks.get("pc2004-bpm")


@pytest.fixture(scope="module")
def spec(bpm):
    return make_specimen(bpm, **SIZE, seed=4)


def test_the_published_bpm_preset(bpm):
    assert not bpm.grain_structure and bpm.joint is None and len(bpm.minerals) == 1
    assert bpm.contact.convention == "pfc2d-3"
    # each disc is a grain: the grain size is the disc diameters'
    g = bpm.minerals[0].grain_size
    assert g.d_min == pytest.approx(2 * bpm.radius_min) and g.d_max == pytest.approx(
        2 * bpm.radius_max
    )
    back = loads_rock(tomli_w.dumps(bpm.to_dict()))
    assert back == bpm


def test_every_contact_is_a_bond_and_no_grain_exists(spec, bpm):
    sim = spec.sim
    assert spec.n_joints == 0 and len(sim.joints()["fn"]) == 0 and spec.n_bonds > 500
    assert np.all(sim.grains == 0) and np.all(sim.minerals == 0)
    # nothing left to bond: every pair within the bond gap already is
    assert len(sim.pairs_within_gap(1e-5 * bpm.radius_min)[0]) == 0
    # H over the disc diameters, which are uniform in [2R_min, 2R_max]
    d = 2 * np.array(sim.radii)
    assert spec.heterogeneity_index == pytest.approx(d.std() / d.mean(), rel=1e-12)
    ratio = bpm.radius_ratio
    h_uniform = (ratio - 1) / (np.sqrt(3) * (ratio + 1))
    assert spec.heterogeneity["design"]["H"] == pytest.approx(h_uniform, rel=1e-9)
    # the bond strengths carry the published scatter, 157 ± 36 MPa
    ten = sim.bonds()["pb_ten"]
    se = 36e6 / np.sqrt(len(ten))
    assert ten.mean() == pytest.approx(157e6, abs=5 * se)


@pytest.mark.parametrize("convention", ["pfc2d-3", "deformability"])
def test_contact_stiffness_follows_the_convention(bpm, convention):
    rock = dataclasses.replace(bpm, contact=dataclasses.replace(bpm.contact, convention=convention))
    spec = make_specimen(rock, **SIZE, seed=4)
    sim = spec.sim
    c = sim.contacts()
    assert len(c["kn"]) > 100
    r = np.array(sim.radii)
    ri, rj = r[c["i"]], r[c["j"]]
    e, t = rock.contact.emod, sim.thickness
    if convention == "pfc2d-3":  # two balls of k = 2tE_c in series, whatever the radii
        expected = np.full(len(ri), t * e)
    else:  # PFC 5+: k_n = 2 min(R) t E*/(R1 + R2)
        expected = 2 * np.minimum(ri, rj) * t * e / (ri + rj)
    np.testing.assert_allclose(c["kn"], expected, rtol=1e-12)
    np.testing.assert_allclose(c["ks"], expected / rock.contact.kratio, rtol=1e-12)


def test_the_default_convention_keeps_the_rock_file_as_it_was():
    rock = gbmpp.rocks.get("ldb-granite")
    assert "convention" not in rock.to_dict()["contact"] and "grain_structure" not in rock.to_dict()


@pytest.mark.parametrize(
    "change, match",
    [
        ({"convention": "pfc3"}, "convention = 'pfc3'"),
    ],
)
def test_bad_contact_convention(change, match):
    with pytest.raises(ValueError, match=match):
        LinearContact(emod=1e9, kratio=2.0, **change)


def test_a_bpm_has_one_mineral_and_a_grained_rock_needs_its_joint(bpm):
    with pytest.raises(ValueError, match="grain_structure = false has 4 minerals"):
        dataclasses.replace(gbmpp.rocks.get("ldb-granite"), grain_structure=False, joint=None)
    d = gbmpp.rocks.get("ldb-granite").to_dict()
    d.pop("joint")
    with pytest.raises(ValueError, match=r"exactly one of \[joint\] or \[boundary_flat_joint\]"):
        gbmpp.Rock.from_dict(d)
    d = bpm.to_dict() | {"grain_structure": "no"}
    with pytest.raises(ValueError, match="grain_structure = 'no' is not allowed"):
        gbmpp.Rock.from_dict(d)


def test_cli_runs_a_bpm_ucs(tmp_path, bpm):
    from gbmpp.cli import main  # noqa: PLC0415 - the CLI is the thing under test

    bpm.save(tmp_path / "bpm.toml")
    out = tmp_path / "run"
    args = ["ucs", "--rock", str(tmp_path / "bpm.toml"), "--width", "0.012", "--height", "0.024"]
    assert main([*args, "--strain-rate", "4", "--out", str(out), "--quiet"]) == 0
    assert (out / "report.png").stat().st_size > 0
    s = json.loads((out / "summary.json").read_text())
    assert s["cracks"] == s["cracks_parallel_bond"] > 0 and s["cracks_smooth_joint"] == 0
    assert s["n_joints"] == 0 and s["n_grains"] == 1
