"""UCS protocol plumbing on a small specimen, the summary keys, the files, the CLI."""

from __future__ import annotations

import datetime
import json
import os
import re
import socket
import subprocess
import sys
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import jsonschema
import meshio
import numpy as np
import pytest
from conftest import small_rock

from gbmpp import cli, rocks
from gbmpp._version import __version__
from gbmpp.cli import lock
from gbmpp.engine import CrackFamily
from gbmpp.genesis.specimen import make_specimen
from gbmpp.io.results import TestResult
from gbmpp.protocols import ucs
from gbmpp.protocols.common import MIN_GRAINS_ACROSS, SUMMARY_SCHEMA_VERSION, size_notes
from gbmpp.protocols.platens import HISTORY_KEYS
from gbmpp.rocks import Rock
from gbmpp.rocks.heterogeneity import design_heterogeneity

SUMMARY_KEYS = {
    "test",
    "rock",
    "seed",
    "n_particles",
    "n_grains",
    "n_bonds",
    "n_joints",
    "heterogeneity_index",
    "mean_grain_size_m",
    "peak_stress_pa",
    "youngs_modulus_pa",
    "poisson_ratio",
    "crack_initiation_pa",
    "crack_damage_pa",
    "cracks",
    "thresholds",
    "steps",
    "wall_time_s",
    "gbmpp_version",
}


@pytest.fixture(scope="module")
def result():
    spec = make_specimen(small_rock(), width=0.02, height=0.04, seed=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the quasi-static check is asserted below instead
        return ucs(spec, strain_rate=1.0, snapshots=(0.0005,))  # the default rate


def test_ucs_history_and_summary(result):
    h, s = result.history, result.summary
    assert SUMMARY_KEYS <= set(s)
    n = len(h["step"])
    assert all(len(h[k]) == n for k in HISTORY_KEYS) and n > 20
    assert s["stop"] == "post_peak"
    peak = int(s["thresholds"]["peak_index"])
    assert s["peak_stress_pa"] == h["axial_stress"][peak] > 0
    # loaded in compression: axial strain grows, the sides bulge out (lateral strain < 0)
    assert np.all(np.diff(h["axial_strain"]) > 0)
    assert h["lateral_strain"][peak] < 0
    assert h["axial_stress"][-1] < 0.8 * s["peak_stress_pa"]
    np.testing.assert_allclose(h["volumetric_strain"], h["axial_strain"] + h["lateral_strain"])
    # cracks by family and mode add up, and match the crack log
    parts = (
        h["cracks_parallel_bond_tension"]
        + h["cracks_parallel_bond_shear"]
        + h["cracks_smooth_joint_tension"]
        + h["cracks_smooth_joint_shear"]
    )
    np.testing.assert_array_equal(parts, h["cracks"])
    assert s["cracks"] == len(result.cracks["step"]) == h["cracks"][-1]
    assert s["cracks_tension"] + s["cracks_shear"] == s["cracks"]
    assert s["cracks_parallel_bond"] + s["cracks_smooth_joint"] == s["cracks"]
    # the elastic part: E from the σ–ε_a slope, of the order of the contact modulus
    assert 10e9 < s["youngs_modulus_pa"] < 200e9 and 0.0 < s["poisson_ratio"] < 0.5


def test_ucs_is_quasi_static(result):
    # platen force imbalance below 1 % of the mean before peak (20–90 % of peak, 95th
    # percentile: the samples right after a crack event spike whatever the rate)
    imb = result.summary["platen_imbalance_before_peak"]
    assert imb["p95"] < 0.01 and imb["median"] < imb["p95"] <= imb["max"]
    assert not any("imbalance" in w for w in result.warnings)


def test_the_summary_records_its_inputs_and_its_run(result):
    s = result.summary
    assert s["schema_version"] == SUMMARY_SCHEMA_VERSION
    assert Rock.from_dict(s["rock_parameters"]) == result.specimen.rock  # the whole rock
    assert s["protocol_arguments"]["strain_rate"] == 1.0 == s["strain_rate_per_s"]
    assert s["protocol_arguments"]["snapshots"] == [0.0005]
    run = s["run"]
    assert run["threads"] == result.specimen.sim.num_threads
    assert run["packages"]["numpy"] == np.__version__ and run["gbmpp_version"] == __version__
    # the commit the engine was built from: a commit of this repository (when it is one)
    commit = run["commit"].removesuffix("-dirty")
    assert run["commit"] == "unknown" or re.fullmatch("[0-9a-f]{40}", commit)
    root = Path(__file__).resolve().parents[2]
    if commit != "unknown" and (root / ".git").exists():
        kind = subprocess.run(
            ["git", "-C", str(root), "cat-file", "-t", commit], capture_output=True, text=True
        )
        assert kind.stdout.strip() == "commit"
    finished = datetime.datetime.fromisoformat(run["finished_utc"])
    age = datetime.datetime.now(datetime.UTC) - finished
    assert datetime.timedelta(0) <= age < datetime.timedelta(hours=1)
    json.dumps(s)  # every value is JSON
    schema = json.loads(
        (Path(__file__).resolve().parents[2] / "docs/summary.schema.json").read_text()
    )
    jsonschema.validate(s, schema, cls=jsonschema.Draft202012Validator)


def test_a_specimen_few_grains_across_is_noted_in_the_summary(result):
    # 20 mm wide with grains of d̄ about 3 mm: under 10 grain sizes across
    across = 0.02 / result.summary["mean_grain_size_m"]
    assert across < MIN_GRAINS_ACROSS
    notes = [w for w in result.summary["warnings"] if "mean grain sizes across" in w]
    assert len(notes) == 1 and f"{across:.1f} mean grain sizes" in notes[0]
    wide = SimpleNamespace(outline=SimpleNamespace(width=0.05, height=0.10), mean_grain_size=2.3e-3)
    assert size_notes(wide) == []  # the LdB specimen: 21.7 across
    edge = SimpleNamespace(outline=SimpleNamespace(width=0.1, height=0.05), mean_grain_size=5e-3)
    assert size_notes(edge) == []  # exactly 10 across: no note


def test_files_round_trip(result, tmp_path):
    result.save(tmp_path)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(s)
    back = TestResult.load(tmp_path)
    np.testing.assert_allclose(
        back.history["axial_stress"], result.history["axial_stress"], rtol=1e-9
    )
    assert (tmp_path / "report.png").read_bytes()[:4] == b"\x89PNG"
    # results.h5 through the engine's HDF5 writer, read back exactly
    h5 = TestResult.read_h5(tmp_path / "results.h5")
    for k, v in result.history.items():
        np.testing.assert_array_equal(h5.history[k], v)
    np.testing.assert_array_equal(h5.cracks["tag_a"], result.cracks["tag_a"])
    assert h5.summary["peak_stress_pa"] == result.summary["peak_stress_pa"]
    assert not (tmp_path / "results.h5.tmp").exists()
    # a truncated or foreign file: a clear error, never a crash
    damaged = tmp_path / "damaged.h5"
    damaged.write_bytes((tmp_path / "results.h5").read_bytes()[:2000])
    with pytest.raises(ValueError, match="damaged.h5"):
        TestResult.read_h5(damaged)
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(ValueError, match="is not an HDF5 file"):
        TestResult.read_h5(tmp_path / "text.h5")
    # VTK (meshio reads it back): snapshots at strain 0, past 5e-4 and at the end, in a .pvd
    vtk_dir = tmp_path / "vtk"
    steps = ET.parse(vtk_dir / "snapshots.pvd").getroot().findall("Collection/DataSet")
    strains = [float(d.get("timestep")) for d in steps]
    assert len(steps) == 6 and strains[0] == strains[1] == 0.0 and strains[2] >= 5e-4
    assert [d.get("file") for d in steps[:2]] == ["particles_000.vtu", "links_000.vtu"]
    first = meshio.read(vtk_dir / "particles_000.vtu")
    last = meshio.read(vtk_dir / "particles_002.vtu")
    n = result.specimen.n_particles
    assert len(first.points) == n and not np.any(first.point_data["displacement"])
    # the discs follow the platens: top tenth against bottom tenth shortens by about ε_end·H
    y, uy = first.points[:, 1], last.point_data["displacement"][:, 1]
    top, bottom = y > np.quantile(y, 0.9), y < np.quantile(y, 0.1)
    shortening = (uy[bottom].mean() - uy[top].mean()) / (y[top].mean() - y[bottom].mean())
    assert shortening == pytest.approx(strains[-1], rel=0.25)
    damage = last.point_data["damage"]
    assert 0 < damage.mean() and damage.max() <= 1 and damage.min() >= 0
    links = meshio.read(vtk_dir / "links_002.vtu")
    family, intact = links.cell_data["family"][0], links.cell_data["intact"][0]
    # every parallel bond ever broken is a broken line (the table drops failed bonds)
    log = result.specimen.sim.cracks()
    pb = CrackFamily.parallel_bond
    assert np.count_nonzero((family == pb) & (intact == 0)) == np.count_nonzero(log["family"] == pb)
    # damage is each disc's broken share of its links
    ends = links.cells_dict["line"]
    k = int(np.argmax(damage))
    mine = np.any(ends == k, axis=1)
    assert damage[k] == pytest.approx(np.mean(1 - intact[mine]), rel=1e-12)
    fn = links.cell_data["fn"][0]
    broken_bond = (family == pb) & (intact == 0)  # no force (a broken joint still slides)
    assert np.all(fn[broken_bond] == 0) and np.any(fn[intact == 1] != 0)
    cracks = meshio.read(vtk_dir / "cracks.vtu")
    seg = cracks.points[cracks.cells_dict["line"]]  # (C, 2, 3): each crack a segment
    assert len(seg) == len(result.cracks["x"])
    mid = seg.mean(axis=1)[:, :2]
    np.testing.assert_allclose(mid, np.column_stack([result.cracks["x"], result.cracks["y"]]))
    d = seg[:, 1, :2] - seg[:, 0, :2]  # along the crack line's angle
    np.testing.assert_allclose(np.arctan2(d[:, 1], d[:, 0]) % np.pi, result.cracks["angle"])
    strain = cracks.cell_data["strain"][0]
    assert np.all(np.diff(strain[np.argsort(result.cracks["step"])]) >= 0)
    assert 0 <= strain.min() and strain.max() <= strains[-1]


def test_bad_protocol_input(result):
    with pytest.raises(ValueError, match=r"strain_rate = -1 is not allowed"):
        ucs(result.specimen, strain_rate=-1)
    with pytest.raises(ValueError, match=r"stop_fraction = 1.5 is not allowed"):
        ucs(result.specimen, stop_fraction=1.5)


def test_cli_ucs_writes_every_file(tmp_path, capsys):
    rock = tmp_path / "small.toml"
    small_rock().save(rock)
    out = tmp_path / "run"
    code = cli.main(
        [
            "ucs",
            "--rock",
            str(rock),
            "--width",
            "0.02",
            "--height",
            "0.04",
            "--seed",
            "2",
            "--strain-rate",
            "2",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0
    for name in ("summary.json", "results.h5", "history.csv", "cracks.csv", "report.png"):
        assert (out / name).stat().st_size > 0, name
    assert SUMMARY_KEYS <= set(json.loads((out / "summary.json").read_text()))
    assert "ucs: peak" in capsys.readouterr().out
    assert cli.main(["report", str(out)]) == 0


def test_cli_bad_input_is_one_line_and_nonzero(tmp_path, capsys):
    assert cli.main(["ucs", "--rock", "granite-x", "--quiet", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "unknown rock 'granite-x'" in err and "Traceback" not in err
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [")
    assert cli.main(["ucs", "--rock", str(bad), "--quiet", "--out", str(tmp_path)]) == 1
    assert "not valid TOML" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        cli.main(["ucs", "--width", "-3"])
    assert stop.value.code == 2
    assert "must be > 0" in capsys.readouterr().err
    assert cli.main(["report", str(tmp_path / "nothing")]) == 1
    assert "not a gbmpp test output" in capsys.readouterr().err


def test_cli_never_overwrites_a_result_without_force(tmp_path, capsys, monkeypatch):
    rock = tmp_path / "small.toml"
    small_rock().save(rock)
    out = tmp_path / "spec"
    args = ["specimen", "--rock", str(rock), "--width", "0.02", "--height", "0.04", "--quiet"]
    assert cli.main([*args, "--out", str(out)]) == 0
    first = (out / "specimen.h5").read_bytes()
    capsys.readouterr()

    def no_work(*a, **k):  # a refused run builds nothing
        raise AssertionError("genesis ran")

    monkeypatch.setattr(sys.modules["gbmpp.cli.main"], "make_specimen", no_work)
    assert cli.main([*args, "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "already holds a result (specimen.h5): give --force" in err
    assert (out / "specimen.h5").read_bytes() == first
    (out / "summary.json").write_text("{}")  # a finished test in the folder
    ucs_args = ["ucs", "--specimen", str(out / "specimen.h5"), "--quiet", "--out", str(out)]
    assert cli.main(ucs_args) == 1
    assert "(summary.json)" in capsys.readouterr().err
    (out / "checkpoint.h5").write_text("")  # an interrupted one: resume it instead
    assert cli.main(ucs_args) == 1
    assert "or `gbmpp resume` it" in capsys.readouterr().err
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    assert cli.main([*args, "--out", str(blocked / "sub")]) == 1  # cannot be made: refused
    assert "a-file" in capsys.readouterr().err
    monkeypatch.undo()
    before = json.loads((out / "specimen.json").read_text())
    assert cli.main([*args, "--out", str(out), "--force"]) == 0
    assert json.loads((out / "specimen.json").read_text()) == before  # the same specimen


def test_one_process_per_output_folder(tmp_path, capsys):
    rock = tmp_path / "small.toml"
    small_rock().save(rock)
    out = tmp_path / "spec"
    out.mkdir()
    args = ["specimen", "--rock", str(rock), "--width", "0.02", "--height", "0.04", "--quiet"]
    held = out / lock.LOCK_NAME
    held.write_text(f"{os.getpid()} {socket.gethostname()}")  # a live process holds it
    assert cli.main([*args, "--out", str(out)]) == 1
    assert f"in use by gbmpp process {os.getpid()}" in capsys.readouterr().err
    assert held.exists()  # another's lock is left alone
    gone = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        check=True,
        capture_output=True,
        text=True,
    )
    held.write_text(f"{gone.stdout.strip()} {socket.gethostname()}")  # killed: a stale lock
    assert cli.main([*args, "--out", str(out)]) == 0
    assert not held.exists() and (out / "specimen.h5").exists()  # taken over, then released
    held.write_text("12345 another-host")  # cannot be checked from here: refused
    assert cli.main([*args, "--out", str(out), "--force"]) == 1
    assert "another-host" in capsys.readouterr().err


def test_demo_takes_the_tests_options(tmp_path, capsys):
    rock = tmp_path / "small.toml"
    small_rock().save(rock)
    out = tmp_path / "demo"
    argv = ["demo", "--rock", str(rock), "--width", "0.02", "--height", "0.04", "--seed", "3"]
    assert (
        cli.main([*argv, "--strain-rate", "4", "--threads", "1", "--quiet", "--out", str(out)]) == 0
    )
    s = json.loads((out / "summary.json").read_text())
    assert s["genesis"]["width_m"] == 0.02 and s["genesis"]["height_m"] == 0.04
    assert s["seed"] == 3 and s["strain_rate_per_s"] == 4.0 and s["run"]["threads"] == 1
    assert s["rock"] == small_rock().name and (out / "report.png").exists()
    assert "UCS test" in capsys.readouterr().out
    assert (out / "report.html").exists() and not (out / ".gbmpp.lock").exists()
    before = (out / "summary.json").read_bytes()
    # a second demo into the same folder is refused before any work, unless --force
    assert cli.main([*argv, "--quiet", "--out", str(out)]) == 1
    assert "--force" in capsys.readouterr().err
    assert (out / "summary.json").read_bytes() == before
    from gbmpp.cli.demo import QUICK_HEIGHT, QUICK_WIDTH, default_out  # noqa: PLC0415

    assert default_out(True) != default_out(False)  # --quick does not replace the full demo

    # --quick stays above the size note's limit for the demo's preset
    mean = design_heterogeneity(rocks.get("ldb-granite"))["mean_grain_size_m"]
    assert min(QUICK_WIDTH, QUICK_HEIGHT) / mean >= MIN_GRAINS_ACROSS
