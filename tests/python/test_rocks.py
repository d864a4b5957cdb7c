"""Rock description: validation, TOML round trip, presets, bad input."""

from __future__ import annotations

import dataclasses
import re

import pytest

from gbmpp import rocks
from gbmpp.rocks import GrainSize, Rock


@pytest.mark.parametrize(
    "name", ["ldb-granite", "ldb-granite-2026-12-17", "ldb-granite-2026-12-14"]
)
def test_ldb_preset_is_valid_and_sourced(name):
    rock = rocks.get(name)
    assert rock.name == name
    assert [m.name for m in rock.minerals] == ["quartz", "k-feldspar", "plagioclase", "biotite"]
    assert [m.fraction for m in rock.minerals] == [0.31, 0.27, 0.38, 0.04]
    assert sum(m.fraction for m in rock.minerals) == pytest.approx(1.0, abs=1e-12)
    for key in (
        "fractions",
        "grain_size",
        "density",
        "radius",
        "contact",
        "bond",
        "joint",
        "calibration",
    ):
        assert rock.notes[key]  # every number says where it came from
    assert "assumed" in rock.notes["grain_size"]
    assert "calibrated" in rock.notes["bond"] and "calibrated" in rock.notes["joint"]
    # intragrain stiffness in proportion to the mineral moduli the note cites (to its rounding)
    moduli = {"quartz": 95.6, "k-feldspar": 66.6, "plagioclase": 80.0, "biotite": 33.8}
    for m in rock.minerals:
        ratio = m.bond.pb_emod / rock.minerals[0].bond.pb_emod
        assert ratio == pytest.approx(moduli[m.name] / moduli["quartz"], rel=2e-3), m.name
    mean = sum(m.fraction * m.bond.pb_emod for m in rock.minerals)
    quoted = re.search(r"area-weighted mean ([0-9.]+) GPa", rock.notes["bond"])
    assert quoted, rock.notes["bond"]
    assert mean == pytest.approx(float(quoted.group(1)) * 1e9, rel=1e-3)  # the note's figure
    assert rocks.get(name) == rocks.presets.preset(name)


def test_the_preset_is_its_2026_12_17_rock_packed_on_soft_contacts():
    # adopted by the plan of docs/validation.md; the dated preset keeps the rows before it
    now, then = rocks.get("ldb-granite"), rocks.get("ldb-granite-2026-12-17")
    assert now.packing_stiffness == 0.004 and then.packing_stiffness == 1.0
    same = dataclasses.replace(now, name=then.name, notes=then.notes, packing_stiffness=1.0)
    assert same == then
    assert "Adopted 2026-12-18" in now.notes["packing_stiffness"]


def test_toml_round_trip(tmp_path):
    rock = rocks.ldb_granite()
    path = tmp_path / "rock.toml"
    rock.save(path)
    again = rocks.load_rock(path)
    assert again == rock
    assert rocks.get(str(path)) == rock


def test_grain_size_from_mean_and_sd():
    g = GrainSize.from_mean_sd(2e-3, 0.5e-3)
    assert g.mean == pytest.approx(2e-3, rel=1e-12)
    assert g.sd == pytest.approx(0.5e-3, rel=1e-12)
    with pytest.raises(ValueError, match="sd = 0.002 is too large"):
        GrainSize.from_mean_sd(2e-3, 2e-3)


def replace_mineral(rock: Rock, k: int, **kw) -> Rock:
    ms = list(rock.minerals)
    ms[k] = dataclasses.replace(ms[k], **kw)
    return dataclasses.replace(rock, minerals=tuple(ms))


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda r: replace_mineral(r, 0, fraction=0.5), r"fractions sum to 1.19 .*quartz 0.5"),
        (lambda r: dataclasses.replace(r, radius_min=-1e-3), r"radius_min = -0.001 .*> 0"),
        (lambda r: dataclasses.replace(r, porosity=0.05), r"porosity = 0.05 .*0.1 to 0.4"),
        (lambda r: dataclasses.replace(r, radius_ratio=0.5), r"radius_ratio = 0.5"),
        (
            lambda r: replace_mineral(r, 3, grain_size=GrainSize(0.5e-3, 0.6e-3)),
            r"grain size of biotite .*one disc diameter",
        ),
        (lambda r: replace_mineral(r, 1, density=0.0), r"density of k-feldspar = 0.0"),
        (lambda r: replace_mineral(r, 1, name="quartz"), r"mineral names must be unique"),
        (lambda r: dataclasses.replace(r, minerals=()), r"minerals is empty"),
        (
            lambda r: dataclasses.replace(r, microcrack_fraction=1.0),
            r"microcrack_fraction = 1.0 is not allowed: it must lie in \[0, 1\)",
        ),
        (
            lambda r: dataclasses.replace(r, microcrack_fraction=-0.1),
            r"microcrack_fraction = -0.1 is not allowed",
        ),
        (
            lambda r: dataclasses.replace(r, microcrack_fraction="some"),
            r"microcrack_fraction = 'some' is not allowed",
        ),
    ],
)
def test_bad_rock_is_refused_with_the_field(change, match):
    with pytest.raises(ValueError, match=match):
        change(rocks.ldb_granite())


def test_bad_grain_size():
    with pytest.raises(ValueError, match=r"d_max = 0.001 .*>= d_min = 0.002"):
        GrainSize(2e-3, 1e-3)
    with pytest.raises(ValueError, match=r"d_min = -1"):
        GrainSize(-1.0, 1e-3)


def test_unknown_rock():
    with pytest.raises(
        ValueError,
        match=r"unknown rock 'granite-x': use one of "
        r"\['ldb-granite', 'ldb-granite-2026-12-14', 'ldb-granite-2026-12-17', 'pc2004-bpm'\]",
    ):
        rocks.get("granite-x")


def test_bad_rock_files(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\nradius_min = [")
    with pytest.raises(ValueError, match="not valid TOML"):
        rocks.load_rock(bad)
    with pytest.raises(ValueError, match="does not exist"):
        rocks.load_rock(tmp_path / "missing.toml")
    good = tmp_path / "good.toml"
    rocks.ldb_granite().save(good)
    text = good.read_text()
    (tmp_path / "typo.toml").write_text(text.replace("porosity", "porosityy"))
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['porosityy'\]"):
        rocks.load_rock(tmp_path / "typo.toml")
    (tmp_path / "nokey.toml").write_text(text.replace("radius_min =", "# radius_min ="))
    with pytest.raises(ValueError, match=r"missing key\(s\) \['radius_min'\]"):
        rocks.load_rock(tmp_path / "nokey.toml")
    (tmp_path / "neg.toml").write_text(re.sub(r"pb_ten = \S+", "pb_ten = -1.0", text, count=1))
    with pytest.raises(ValueError, match=r"minerals\[0\]\.bond"):
        rocks.load_rock(tmp_path / "neg.toml")
    (tmp_path / "type.toml").write_text(text.replace("porosity = 0.16", "porosity = 'high'"))
    with pytest.raises(ValueError, match="porosity = 'high'"):
        rocks.load_rock(tmp_path / "type.toml")
