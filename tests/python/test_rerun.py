"""gbmpp rerun DIR --out NEW: the same results from a test's own summary.json (another thread
count too), and clear refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import small_rock

from gbmpp import cli
from gbmpp.io.results import TestResult


@pytest.fixture(scope="module")
def first(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rerun")
    rock = tmp / "small.toml"
    small_rock().save(rock)
    out = tmp / "first"
    argv = ["brazilian", "--rock", str(rock), "--diameter", "0.02", "--seed", "4"]
    argv += ["--strain-rate", "2", "--threads", "1", "--quiet", "--out", str(out)]
    assert cli.main(argv) == 0
    return out


def test_rerun_gives_the_same_results(first, tmp_path, capsys):
    new = tmp_path / "again"
    code = cli.main(["rerun", str(first), "--out", str(new), "--threads", "2", "--quiet"])
    assert code == 0 and f"the same results as {first}" in capsys.readouterr().out
    old_s = json.loads((first / "summary.json").read_text())
    new_s = json.loads((new / "summary.json").read_text())
    assert new_s["run"]["threads"] == 2 and old_s["run"]["threads"] == 1
    for key in old_s.keys() - {"run", "wall_time_s"}:
        assert new_s[key] == old_s[key], key
    a, b = TestResult.load(first), TestResult.load(new)
    for name, values in a.history.items():  # bit for bit, from results.h5
        np.testing.assert_array_equal(b.history[name], values)
    np.testing.assert_array_equal(b.cracks["step"], a.cracks["step"])


def test_rerun_refuses_what_it_cannot_repeat(first, tmp_path, capsys):
    assert cli.main(["rerun", str(first), "--out", str(first), "--quiet"]) == 1
    assert "already holds a result" in capsys.readouterr().err  # its own folder: refused
    old = tmp_path / "old"
    old.mkdir()
    summary = json.loads((first / "summary.json").read_text())
    del summary["genesis"]
    (old / "summary.json").write_text(json.dumps(summary))
    assert cli.main(["rerun", str(old), "--out", str(tmp_path / "x"), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "lacks genesis" in err and "summary.json" in err
    assert not (tmp_path / "x").exists()  # refused before the new folder was made
    assert cli.main(["rerun", str(tmp_path / "none"), "--out", str(tmp_path / "y")]) == 1
    assert "summary.json is missing" in capsys.readouterr().err
