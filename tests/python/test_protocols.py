"""Brazilian and biaxial protocols on small specimens."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from conftest import SIGMA3, small_rock

from gbmpp.genesis.specimen import make_specimen
from gbmpp.protocols import biaxial, ucs
from gbmpp.protocols.eta import steps_left
from gbmpp.protocols.history import FIRST_CAPACITY, Column


def test_brazilian_strength_is_2p_over_pi_d_t(disc_result):
    s, h = disc_result.summary, disc_result.history
    assert s["stop"] == "post_peak" and s["tensile_strength_pa"] > 0
    # BTS = 2P/(πDt) with P the peak mean platen force
    assert s["tensile_strength_pa"] == pytest.approx(
        2 * s["peak_force_n"] / (np.pi * 0.03 * 1.0), rel=1e-12
    )
    # the split: the first peak followed by a 5 % drop, after the first crack
    split = s["thresholds"]["peak_index"]
    assert s["tensile_strength_pa"] == h["axial_stress"][split] <= s["max_stress_pa"]
    assert s["max_stress_pa"] == np.max(h["axial_stress"]) and h["cracks"][split] > 0
    assert np.all(h["axial_stress"][:split] <= h["axial_stress"][split])
    after = h["axial_stress"][split:]
    fall = np.flatnonzero(after < 0.95 * after[0])
    assert len(fall) and np.all(after[: fall[0]] <= after[0])
    assert s["cracks"] > 0
    assert s["platen_imbalance_before_peak"]["p95"] < 0.01


def test_protocols_refuse_the_wrong_shape(disc_result):
    with pytest.raises(ValueError, match="rectangular specimen"):
        ucs(disc_result.specimen)
    with pytest.raises(ValueError, match="rectangular specimen"):
        biaxial(disc_result.specimen, SIGMA3)


def test_biaxial_servo_holds_the_confinement(biaxial_result):
    s, h = biaxial_result.summary, biaxial_result.history
    assert s["confinement_pa"] == SIGMA3
    assert s["confinement_error_before_peak"]["p95"] < 0.01  # the 1 %
    # consolidated to σ3 on all sides before the axial loading starts
    assert h["axial_stress"][0] == pytest.approx(SIGMA3, rel=0.01)
    assert h["lateral_stress"][0] == pytest.approx(SIGMA3, rel=0.01)
    assert s["stop"] == "post_peak" and s["peak_stress_pa"] > 2 * SIGMA3
    for key in (
        "confinement_pa",
        "youngs_modulus_pa",
        "poisson_ratio",
        "crack_initiation_pa",
        "crack_damage_pa",
        "heterogeneity_index",
        "mean_grain_size_m",
    ):
        assert key in s


def test_cli_brazilian(tmp_path, capsys):
    from gbmpp import cli

    rock = tmp_path / "small.toml"
    small_rock().save(rock)
    code = cli.main(
        [
            "brazilian",
            "--rock",
            str(rock),
            "--diameter",
            "0.03",
            "--seed",
            "5",
            "--strain-rate",
            "0.5",
            "--out",
            str(tmp_path / "b"),
            "--quiet",
        ]
    )
    assert code == 0 and "BTS" in capsys.readouterr().out
    assert (tmp_path / "b" / "report.png").exists()
    keys = set(json.loads((tmp_path / "b" / "summary.json").read_text()))
    assert {
        "test",
        "rock",
        "seed",
        "n_particles",
        "n_grains",
        "heterogeneity_index",
        "mean_grain_size_m",
        "tensile_strength_pa",
        "cracks",
        "thresholds",
        "steps",
        "wall_time_s",
        "gbmpp_version",
    } <= keys
    with pytest.raises(SystemExit) as stop:
        cli.main(["biaxial", "--quiet"])  # --confinement is required
    assert stop.value.code == 2


SCHEMA = json.loads(
    (Path(__file__).resolve().parents[2] / "docs" / "summary.schema.json").read_text()
)


def test_every_tests_summary_follows_the_schema(disc_result, biaxial_result):
    validator = jsonschema.Draft202012Validator(SCHEMA)
    for res in (disc_result, biaxial_result):
        validator.validate(res.summary)
        validator.validate(json.loads(json.dumps(res.summary)))  # as summary.json reads back
    broken = dict(disc_result.summary)
    del broken["tensile_strength_pa"]  # a Brazilian summary without its BTS
    assert not validator.is_valid(broken)
    wrong = dict(biaxial_result.summary) | {"steps": -1}
    assert not validator.is_valid(wrong)
    assert not validator.is_valid(dict(biaxial_result.summary) | {"schema_version": 2})

    # the keys that do not apply are null, the ones that do may not be
    def as_saved(summary):  # summary.json writes NaN as null
        return json.loads(json.dumps(summary).replace("NaN", "null"))

    bts = as_saved(disc_result.summary)
    assert bts["youngs_modulus_pa"] is None and bts["thresholds"]["E"] is None
    assert not validator.is_valid(bts | {"tensile_strength_pa": None})
    biax = as_saved(biaxial_result.summary)
    assert biax["tensile_strength_pa"] is None and biax["specimen"]["diameter_m"] is None
    assert not validator.is_valid(biax | {"youngs_modulus_pa": None})


def test_every_test_has_the_same_keys(disc_result, biaxial_result):
    """issue 22: one key set for every test's summary, and for its thresholds and specimen
    tables (the UCS's from a short run to 0.1 % strain)."""
    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ucs_summary = ucs(spec, strain_rate=4.0, max_strain=1e-3).summary
    summaries = [disc_result.summary, biaxial_result.summary, ucs_summary]
    for table in (None, "thresholds", "specimen"):
        keys = [list(s if table is None else s[table]) for s in summaries]
        assert keys[0] == keys[1] == keys[2], table  # the same keys, in the same order
    assert isinstance(ucs_summary["thresholds"]["peak_index"], int)
    assert math.isnan(ucs_summary["tensile_strength_pa"]) and ucs_summary["confinement_pa"] == 0.0


def test_steps_left_before_and_after_the_peak():
    """Closed forms: a linear rise gives the steps to max_strain (a bound); a linear fall
    after the peak, the steps for the stress to reach stop_fraction × peak."""
    steps = [0.0, 100.0, 200.0, 300.0]
    strain = [0.0, 1e-3, 2e-3, 3e-3]
    assert steps_left(steps, strain, [0.0, 50e6, 100e6, 150e6], stop_fraction=0.8,
                      max_strain=0.01) == (700, True)  # fmt: skip
    # the peak 200 MPa at step 300, then 2 MPa per 100 steps: 188 → 160 MPa needs 1,400 steps
    steps = [100.0 * i for i in range(10)]
    strain = [1e-3 * i for i in range(10)]
    stress = [0, 100e6, 150e6, 200e6, 198e6, 196e6, 194e6, 192e6, 190e6, 188e6]
    stress[4:] = [200e6 - 2e6 * (i - 3) for i in range(4, 10)]
    left = steps_left(steps, strain, stress, stop_fraction=0.8, max_strain=0.02)
    assert left == (1400, False)
    # a window that still holds the peak (samples 2…7 with the peak at 3) is not "after the
    # peak": the bound again
    assert steps_left(steps[:8], strain[:8], stress[:8], stop_fraction=0.8, max_strain=0.02)[1]
    assert steps_left([0.0], [0.0], [0.0], stop_fraction=0.8, max_strain=0.02) is None
    assert (
        steps_left([0.0, 10.0], [0.0, 0.0], [0.0, 1.0], stop_fraction=0.8, max_strain=0.02) is None
    )
    # a history column's values (numpy) give the same answers as the lists
    columns = [Column(v) for v in (steps, strain, stress)]
    got = steps_left(*(c.values for c in columns), stop_fraction=0.8, max_strain=0.02)
    assert got == (1400, False)


def test_a_history_column_holds_every_sample_in_8_bytes():
    """Appends past several doublings keep every value exactly, in order; `values` is a view
    (no copy), np.asarray a copy that later appends do not change; the buffer holds at most
    twice the samples (8 bytes each, where a list of floats held about 32)."""
    rng = np.random.default_rng(5)
    data = rng.normal(size=1000)
    col = Column()
    for k, x in enumerate(data):
        col.append(float(x))
        assert len(col) == k + 1
    assert np.array_equal(col.values, data) and col.values.dtype == np.float64
    assert col[-1] == data[-1] and np.array_equal(col[10:20], data[10:20])
    assert col.tolist() == data.tolist() and list(col) == data.tolist()
    frozen = np.asarray(col)
    col.append(1.5)
    assert len(frozen) == 1000 and col.values[-1] == 1.5
    assert col.values.base is not None  # a view of the buffer
    assert col.values.base.nbytes <= 2 * 8 * len(col) + 8 * FIRST_CAPACITY
    assert np.array_equal(Column(data).values, data) and len(Column()) == 0
