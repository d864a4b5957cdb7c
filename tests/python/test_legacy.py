"""Files of gbmpp 0.1.0 (tests/data/legacy, written by that version) still load: its test
checkpoint resumes to the result 0.1.0 computed, bit for bit, and its output folder reads with
the current names."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import gbmpp
from gbmpp.analysis import analyse_compression
from gbmpp.io.legacy import HISTORY_0_1
from gbmpp.protocols import read_checkpoint, resume
from gbmpp.viz import report_figure

LEGACY = Path(__file__).resolve().parents[1] / "data" / "legacy"


@pytest.fixture(scope="module")
def result_0_1() -> dict[str, np.ndarray]:
    with np.load(LEGACY / "ucs_result_0.1.0.npz") as f:
        return {k: f[k] for k in f.files}


def test_a_0_1_checkpoint_resumes_to_the_0_1_result(result_0_1):
    state = read_checkpoint(LEGACY / "ucs_checkpoint_0.1.0.h5", threads=1)
    assert state.test == "ucs" and state.load.sim.step > 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = resume(state)
    assert res.summary["stop"] == "post_peak"
    for key, want in result_0_1.items():
        group, name = key.split("/", 1)
        got = res.history if group == "history" else res.cracks
        np.testing.assert_array_equal(got[HISTORY_0_1.get(name, name)], want, err_msg=key)
    assert res.summary["cracks"] == len(result_0_1["cracks/step"]) > 0


def test_a_0_1_output_folder_reads_with_the_current_names(result_0_1):
    res = gbmpp.TestResult.load(LEGACY / "ucs_output_0.1.0")
    s, family, mode = res.summary, res.cracks["family"], res.cracks["mode"]
    assert s["cracks"] == len(family) == len(result_0_1["cracks/step"])
    assert s["cracks_smooth_joint"] == np.sum(family == gbmpp.CrackFamily.smooth_joint)
    assert s["cracks_shear"] == np.sum(mode == gbmpp.CrackMode.shear)
    np.testing.assert_allclose(  # the CSV keeps 10 significant digits
        res.history["cracks_smooth_joint_shear"], result_0_1["history/cracks_sj_shear"]
    )
    assert len(report_figure(res).axes) == 7  # six panels and the crack map


def test_a_0_1_summary_gets_the_current_thresholds_and_keeps_its_own():
    res = gbmpp.TestResult.load(LEGACY / "ucs_output_0.1.0")
    h, s = res.history, res.summary
    th = analyse_compression(h["axial_strain"], h["lateral_strain"], h["axial_stress"], h["cracks"])
    assert s["crack_initiation_pa"] == th.crack_initiation or np.isnan(th.crack_initiation)
    assert s["youngs_modulus_pa"] == th.E and s["thresholds"]["E"] == th.E
    old = s["thresholds_0_1"]
    written = json.loads((LEGACY / "ucs_output_0.1.0" / "summary.json").read_text())
    assert old["ci_lsr"] == written["thresholds"]["ci_lsr"]
    assert old["crack_initiation_pa"] == written["crack_initiation_pa"]
    # definitions that only changed their names read the same from the 10-digit CSV
    assert th.E_tangent50 == pytest.approx(old["E"], rel=1e-6)
    assert th.ci_lsr_axisymmetric == pytest.approx(old["ci_lsr"], rel=1e-6)
    assert th.cd_axisymmetric == pytest.approx(old["cd_axisymmetric"], rel=1e-6)
