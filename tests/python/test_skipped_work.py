"""Skipped work leaves results unchanged (issue 6): sampling the history less often changes
nothing in the run; energy bookkeeping off is tested in test_engine.py."""

from __future__ import annotations

import warnings

import numpy as np
from conftest import small_rock

from gbmpp.genesis.specimen import make_specimen
from gbmpp.io.specimen_file import load_specimen, save_specimen
from gbmpp.protocols import ucs


def test_history_sampling_interval_does_not_change_the_run(tmp_path):
    path = save_specimen(
        make_specimen(small_rock(), width=0.015, height=0.03, seed=6), tmp_path / "s.h5"
    )
    runs = {}
    for chunk in (100, 300):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # no ramp: the platen speed is the same whatever the chunk, so only sampling differs
            runs[chunk] = ucs(
                load_specimen(path), strain_rate=4.0, max_strain=0.002, chunk=chunk, ramp_steps=0
            ).history
    fine, coarse = runs[100], runs[300]
    common = np.isin(fine["step"], coarse["step"])
    assert common.sum() >= 5
    keep = np.isin(coarse["step"], fine["step"])
    for k in fine:
        np.testing.assert_array_equal(fine[k][common], coarse[k][keep], err_msg=k)
