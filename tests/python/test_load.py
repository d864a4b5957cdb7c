"""gbmpp.load(dir): pandas frames with their types, xarray with units, the specimen's grains
from results.h5, the CSV fallback, and units on every results.h5 dataset."""

from __future__ import annotations

import meshio
import numpy as np
import pandas as pd
import pytest
from conftest import vocabulary_table
from matplotlib.collections import PolyCollection

import gbmpp
from gbmpp.engine import CrackFamily, CrackMode, read_h5_annotated, write_h5
from gbmpp.io import vtk
from gbmpp.io.columns import CRACK_UNITS, FRAGMENT_UNITS, HISTORY_UNITS, SPECIMEN_UNITS


@pytest.fixture(scope="module")
def saved(tmp_path_factory, ucs_result):
    res = ucs_result
    out = tmp_path_factory.mktemp("ucs")
    res.save(out, report=False)
    return res, out


def test_frames_keep_values_and_types(saved):
    res, out = saved
    got = gbmpp.load(out)
    assert isinstance(got.history, pd.DataFrame) and len(got.history) == len(res.history["step"])
    for name, values in res.history.items():  # exact: read from results.h5, not the CSV
        np.testing.assert_array_equal(got.history[name].to_numpy(), values)
    assert got.history["step"].dtype == np.int64 and got.history["cracks"].dtype == np.int64
    assert got.history["axial_stress"].dtype == np.float64
    assert got.cracks["tag_a"].dtype == np.int64 and len(got.cracks) == res.summary["cracks"] > 0
    # family and mode: categoricals by the enums' names, the same cracks as the codes
    assert isinstance(got.cracks["family"].dtype, pd.CategoricalDtype)
    assert list(got.cracks["mode"].cat.categories) == [m.name for m in CrackMode]
    for family in CrackFamily:
        n = int(np.count_nonzero(res.cracks["family"] == family))
        assert int((got.cracks["family"] == family.name).sum()) == n
    assert got.summary == gbmpp.TestResult.load(out).summary and got.warnings == []


def test_specimen_record_holds_the_grains(saved):
    res, out = saved
    rec = gbmpp.load(out).specimen
    assert rec is not None and rec.grains.n_grains == res.specimen.n_grains
    for a, b in zip(rec.grains.polygons, res.specimen.grains.polygons, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(rec.grains.mineral, res.specimen.grains.mineral)
    np.testing.assert_array_equal(rec.particle_grain, res.specimen.sim.grains)
    assert rec.outline.kind == "rectangle" and rec.outline.width == res.specimen.outline.width
    assert rec.rock == res.specimen.rock  # the full rock, from the summary's rock_parameters
    fig = gbmpp.load(out).figure()  # the report's crack map over the stored grains
    crack_map = next(a for a in fig.axes if a.get_title().startswith("crack map"))
    polys = [c for c in crack_map.collections if isinstance(c, PolyCollection)]
    assert len(polys) == 1 and len(polys[0].get_paths()) == rec.grains.n_grains


def test_xarray_has_coordinates_and_units(saved):
    res, out = saved
    ds = gbmpp.load(out).to_xarray()
    assert list(ds.sizes) == ["step"] and ds.sizes["step"] == len(res.history["step"])
    assert {"axial_strain", "time"} <= set(ds.coords)
    assert ds["axial_stress"].attrs["units"] == "Pa" and ds["time"].attrs["units"] == "s"
    np.testing.assert_array_equal(ds["axial_stress"].values, res.history["axial_stress"])
    assert ds.attrs["test"] == "ucs" and ds.attrs["seed"] == 3
    twice = gbmpp.load(out)
    twice.history.loc[1, "step"] = twice.history.loc[0, "step"]  # a repeated step: numbered rows
    assert list(twice.to_xarray().sizes) == ["sample"]


def test_every_dataset_carries_its_unit(saved):
    _, out = saved
    data, attrs, per_dataset = read_h5_annotated(out / "results.h5")
    tables = {
        "history": HISTORY_UNITS,
        "cracks": CRACK_UNITS,
        "specimen": SPECIMEN_UNITS,
        "fragments": FRAGMENT_UNITS,
    }
    assert "fragments/area" in data
    for name in data:
        group, column = name.split("/", 1)
        assert per_dataset[name] == {"units": tables[group][column]}, name
    assert attrs["outline_kind"] == "rectangle"
    with pytest.raises(ValueError, match="not among the datasets"):
        write_h5(out / "x.h5", {"a/b": np.zeros(2)}, {}, {"a/c": {"units": "m"}})


def test_csv_fallback_when_results_h5_is_gone_or_damaged(saved, tmp_path):
    res, out = saved
    for name in ("summary.json", "history.csv", "cracks.csv"):
        (tmp_path / name).write_bytes((out / name).read_bytes())
    got = gbmpp.load(tmp_path)  # no results.h5
    assert got.specimen is None and "results.h5 is missing" in got.warnings[0]
    assert got.history["step"].dtype == np.int64  # whole numbers in the CSV: integers again
    np.testing.assert_allclose(got.history["axial_stress"], res.history["axial_stress"], rtol=1e-9)
    (tmp_path / "results.h5").write_bytes((out / "results.h5").read_bytes()[:1500])
    got = gbmpp.load(tmp_path)
    assert "results.h5 is unreadable" in got.warnings[0] and len(got.cracks) == len(res.cracks["x"])
    with pytest.raises(ValueError, match="not a gbmpp test output"):
        gbmpp.load(tmp_path / "nowhere")


def test_units_agree_with_the_vocabulary():
    """docs/vocabulary.md's history and crack-log tables against io.columns ("–" is "1")."""

    def table(title: str) -> dict[str, str]:
        return {
            name: "1" if unit in ("–", "") or "Crack" in unit else unit.split(" ")[0]
            for name, unit in vocabulary_table(title, r"[a-z_<>]+").items()
        }

    history = table("A test's history")
    assert history["cracks_<family>_<mode>"] == "1"
    for name, unit in history.items():
        if "<" not in name:
            assert HISTORY_UNITS[name] == unit, name
    for name, unit in table("Crack log").items():
        assert CRACK_UNITS[name] == unit, name


def test_an_older_checkpoints_snapshot_still_writes(saved, tmp_path):
    """A snapshot in the layout before VTU (bond_*, joint_* columns) is upgraded and written."""
    res, _ = saved
    sim = res.specimen.sim
    b, j = sim.bonds(), sim.joints()
    old = {
        "positions": np.array(sim.positions),
        "radii": np.array(sim.radii),
        "velocities": np.array(sim.velocities),
        "grains": np.array(sim.grains),
        "minerals": np.array(sim.minerals),
        "bond_a": sim.rows_of(b["tag_a"]),
        "bond_b": sim.rows_of(b["tag_b"]),
        "bond_state": np.array(b["state"]),
        "joint_a": sim.rows_of(j["tag_a"]),
        "joint_b": sim.rows_of(j["tag_b"]),
        "joint_state": np.array(j["state"]),
    }
    snap = vtk.upgrade_snapshot(old)
    vtk.write_particles(tmp_path / "p.vtu", snap, snap)
    vtk.write_links(tmp_path / "l.vtu", snap)
    links = meshio.read(tmp_path / "l.vtu")
    assert len(links.cells_dict["line"]) == len(b["tag_a"]) + len(j["tag_a"])
    intact = links.cell_data["intact"][0]
    assert intact.sum() == np.count_nonzero(b["state"] == 3) + np.count_nonzero(j["state"] == 3)
    assert not np.any(meshio.read(tmp_path / "p.vtu").point_data["displacement"])
