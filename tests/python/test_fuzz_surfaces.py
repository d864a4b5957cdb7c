"""Property-based fuzzing (hypothesis) of the surfaces added since test_fuzz.py was written
(issue 23 step 4): flat joints (parameters, and the engine on random pairs), property scatter
(parameters, draws, per-link factors), rock files with flat joints and scatter, sweep and targets
files (the examples, randomly edited), and ``gbmpp.load`` on damaged result folders.

The property is test_fuzz.py's: bad input raises a ValueError naming one of its bad fields (an
oracle says which fields are bad, so good input must be accepted); what is accepted is finite and
well formed. Deterministic (derandomize, no example database); examples per test in ``EXAMPLES``
(5,200 in all). The bugs it found are fixed, each with a regression test at the end.
"""

from __future__ import annotations

import copy
import json
import math
import tomllib
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import tomli_w
from fuzzing import (
    any_float,
    expect,
    finite,
    fuzz_settings,
    is_real,
    junk,
    mutate,
    numbers_in,
    positive,
    some_broken,
    toml_values,
    wild_number,
)
from hypothesis import event, given
from hypothesis import strategies as st

import gbmpp
from gbmpp import FlatElementState, rocks
from gbmpp.engine.links import MAX_FLAT_ELEMENTS
from gbmpp.rocks import LinkScatter, Scatter
from gbmpp.studies.study import sweep_from_dict
from gbmpp.studies.targets import spec_from_dict

EXAMPLES = {
    "flat_joint": 800,
    "flat_joint_run": 300,
    "scatter": 700,
    "scatter_draws": 300,
    "factors": 400,
    "rock_toml": 700,
    "sweep_file": 900,
    "targets_file": 500,
    "damaged_results": 600,
}
fuzz = fuzz_settings(EXAMPLES)
ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_FILES = ROOT / "examples"


# ------------------------------------------------------------------------ flat-joint parameters
def _stiffness_value() -> st.SearchStrategy[Any]:
    return st.one_of(st.none(), st.floats(1e9, 1e14), wild_number(1e9, 1e14))


FLAT_SPEC = {
    "fj_ten": (st.floats(0.0, 1e8), wild_number(1e6, 1e8)),
    "fj_coh": (st.floats(0.0, 1e8), wild_number(1e6, 1e8)),
    "fj_fa": (st.floats(0.0, 89.0), wild_number(1.0, 90.0)),
    "fj_fric": (st.floats(0.0, 2.0), wild_number(0.1, 2.0)),
    "fj_kn": (st.just(1e12), _stiffness_value()),
    "fj_ks": (st.just(4e11), _stiffness_value()),
    "fj_emod": (st.none(), _stiffness_value()),
    "fj_kratio": (st.none(), st.one_of(st.none(), st.floats(0.5, 5.0), wild_number(0.5, 5.0))),
    "fj_nr": (
        st.integers(1, MAX_FLAT_ELEMENTS),
        st.one_of(st.integers(-2, 12), st.floats(1.0, 4.0), junk),
    ),
    "fj_rmul": (st.floats(0.1, 2.0), wild_number(0.1, 2.0)),
    "fj_gap0": (st.just(0.0), st.one_of(st.floats(0.0, 1e-4), wild_number(1e-6, 1e-4))),
    "bonded": (st.booleans(), st.one_of(st.booleans(), junk)),
}
STIFFNESS = ("fj_kn", "fj_ks", "fj_emod", "fj_kratio")


def flat_joint_problems(f: dict[str, Any]) -> dict[str, tuple[str, ...]]:
    """The oracle: which fields of a FlatJoint's keyword arguments are bad."""
    bad: dict[str, tuple[str, ...]] = {}
    for name in (*STIFFNESS, "fj_ten", "fj_coh", "fj_fa", "fj_fric", "fj_rmul", "fj_gap0"):
        optional = name in STIFFNESS  # a pair not given is None
        if not is_real(f[name]) and not (optional and f[name] is None):
            bad[name] = (name,)
    if bad:
        return bad
    given_ = {k for k in STIFFNESS if f[k] is not None}
    if given_ not in ({"fj_kn", "fj_ks"}, {"fj_emod", "fj_kratio"}):
        bad["stiffness"] = STIFFNESS
    else:
        for k in given_:
            lowest_ok = 0.0 if k in ("fj_kn", "fj_ks") else math.ulp(0.0)
            if not (finite(f[k]) and float(f[k]) >= lowest_ok):
                bad[k] = (k,)
    if not positive(f["fj_rmul"]):
        bad["fj_rmul"] = ("fj_rmul",)
    for name in ("fj_ten", "fj_coh", "fj_fric", "fj_gap0"):
        if not (finite(f[name]) and float(f[name]) >= 0):
            bad[name] = (name,)
    if not (finite(f["fj_fa"]) and 0 <= float(f["fj_fa"]) < 90):
        bad["fj_fa"] = ("fj_fa",)
    nr = f["fj_nr"]
    if isinstance(nr, bool) or not isinstance(nr, int) or not 1 <= nr <= MAX_FLAT_ELEMENTS:
        bad["fj_nr"] = ("fj_nr",)
    if not isinstance(f["bonded"], bool):
        bad["bonded"] = ("bonded",)
    elif f["bonded"] and "fj_gap0" not in bad and float(f["fj_gap0"]) > 0:
        bad["gap"] = ("fj_gap0",)
    return bad


@fuzz("flat_joint")
@given(some_broken(FLAT_SPEC))
def test_flat_joint_fields(f: dict[str, Any]) -> None:
    fj = expect(lambda: gbmpp.FlatJoint(**f), flat_joint_problems(f))
    if fj is not None:
        kn, ks = fj.stiffness(np.array([1e-3]), np.array([2e-3]))
        assert np.all(np.isfinite(kn)) and np.all(kn >= 0) and np.all(ks >= 0)


@st.composite
def flat_pairs(draw: st.DrawFn) -> dict[str, Any]:
    """Two discs joined by a random valid flat joint, with random relative motion."""
    r = draw(st.floats(1e-4, 1e-2))
    kn = draw(st.floats(1e9, 1e14))
    bonded = draw(st.booleans())
    return {
        "r": (r, r * draw(st.floats(0.5, 2.0))),
        "joint": gbmpp.FlatJoint(
            fj_ten=draw(st.floats(0.0, 5e7)),
            fj_coh=draw(st.floats(0.0, 5e7)),
            fj_fa=draw(st.floats(0.0, 60.0)),
            fj_fric=draw(st.floats(0.0, 1.5)),
            fj_kn=kn,
            fj_ks=kn / draw(st.floats(0.5, 4.0)),
            fj_nr=draw(st.integers(1, MAX_FLAT_ELEMENTS)),
            fj_rmul=draw(st.floats(0.2, 1.5)),
            fj_gap0=0.0 if bonded else draw(st.floats(0.0, 1e-2 * r)),
            bonded=bonded,
        ),
        "overlap": draw(st.floats(-1e-2, 1e-2)) * r,
        "velocity": draw(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0))),
        "spins": draw(st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))),
        "damping": draw(st.floats(0.0, 0.9)),
        "steps": draw(st.integers(1, 60)),
    }


@fuzz("flat_joint_run")
@given(flat_pairs())
def test_random_flat_joint_pairs_keep_their_invariants(p: dict[str, Any]) -> None:
    # each element breaks once and is logged once; an element without a bond carries no
    # tension and at most friction; a bonded one no more than its strength; the state stays
    # finite
    r1, r2 = p["r"]
    sim = gbmpp.Simulation(damping=p["damping"], num_threads=1)
    sim.add_discs([[0.0, 0.0], [r1 + r2 - p["overlap"], 0.0]], [r1, r2], 2600.0)
    sim.set_linear(kn=1e9, ks=4e8, fric=0.5)
    fj: gbmpp.FlatJoint = p["joint"]
    assert sim.add_flat_joints([0], [1], fj) == 1
    sim.velocities[1] = p["velocity"]
    sim.spins[0], sim.spins[1] = p["spins"]
    n = fj.fj_nr
    was_bonded = sim.flat_joints()["element_state"][0, :n] == FlatElementState.bonded
    try:
        for _ in range(p["steps"]):
            sim.run(1)
            row = {k: v[0] for k, v in sim.flat_joints().items()}
            state = row["element_state"][:n]
            bonded = state == FlatElementState.bonded
            assert not np.any(bonded & ~was_bonded), "an element bonded again"
            was_bonded = bonded
            length = 2 * row["radius"] / n  # m (t = 1 m)
            fn, fs = row["element_fn"][:n], row["element_fs"][:n]  # N, compression +
            tol = 1e-9 * (np.abs(fn) + np.abs(fs) + 1e-300)
            free = ~bonded
            assert np.all(fn[free] >= -tol[free]), "tension on an element without a bond"
            assert np.all(np.abs(fs[free]) <= fj.fj_fric * fn[free] + tol[free])
            assert np.all(-fn[bonded] <= fj.fj_ten * length * (1 + 1e-9) + tol[bonded])
    except gbmpp.SimulationError as err:  # documented: a run that goes wrong says so
        assert "step" in str(err)
        event("SimulationError")
        return
    broken = np.isin(state, [FlatElementState.broke_tension, FlatElementState.broke_shear])
    cracks = sim.cracks()
    assert broken.sum() == len(cracks["family"]) == sim.crack_counts()["cracks_flat_joint"]
    event(f"{int(broken.sum())} broken")
    for arr in (sim.positions, sim.velocities, sim.spins, sim.forces, sim.moments):
        assert np.all(np.isfinite(arr))


# -------------------------------------------------------------------------------- scatter
SCATTER_SPEC = {
    "distribution": (
        st.sampled_from(["normal", "weibull"]),
        st.one_of(st.sampled_from(["Normal", "lognormal", ""]), junk),
    ),
    "cv": (st.one_of(st.none(), st.floats(0.0, 1 / 3)), wild_number(0.01, 1 / 3)),
    "modulus": (st.one_of(st.none(), st.floats(1.0, 50.0)), wild_number(0.01, 50.0)),
}


def scatter_problems(f: dict[str, Any]) -> dict[str, tuple[str, ...]]:
    if f["distribution"] not in ("normal", "weibull"):
        return {"distribution": ("distribution",)}
    own, other = ("cv", "modulus") if f["distribution"] == "normal" else ("modulus", "cv")
    if f[other] is not None or f[own] is None:
        return {"pair": ("cv", "modulus")}
    x = f[own]
    if not finite(x):
        return {own: (own,)}
    if own == "cv" and not 0 <= float(x) <= 1 / 3:
        return {"cv": ("cv",)}
    if own == "modulus" and not float(x) >= rocks.scatter.MIN_WEIBULL_MODULUS:
        return {"modulus": ("modulus",)}
    return {}


@fuzz("scatter")
@given(some_broken(SCATTER_SPEC), st.sampled_from(["strength", "stiffness", "both", "junk"]))
def test_scatter_fields(f: dict[str, Any], where: str) -> None:
    scatter = expect(lambda: Scatter(**f), scatter_problems(f))
    if scatter is None:
        return
    assert 0 <= scatter.mean_cv < math.inf
    assert Scatter.from_dict(scatter.to_dict(), "fuzz") == scatter
    kw: dict[str, Any] = {where: scatter} if where in ("strength", "stiffness") else {}
    if where == "both":
        kw = {"strength": scatter, "stiffness": scatter}
    if where == "junk":
        with pytest.raises(ValueError, match="strength"):
            LinkScatter(strength=f["distribution"])  # a string, not a Scatter
        return
    link = LinkScatter(**kw)
    assert LinkScatter.from_dict(link.to_dict(), "fuzz") == link


@fuzz("scatter_draws")
@given(
    st.one_of(
        st.builds(lambda cv: Scatter("normal", cv=cv), st.floats(0.0, 1 / 3)),
        st.builds(lambda m: Scatter("weibull", modulus=m), st.floats(1.0, 50.0)),
    ),
    st.integers(0, 3000),
    st.integers(0, 2**63 - 1),
)
def test_scatter_draws_are_factors_a_link_takes(scatter: Scatter, n: int, seed: int) -> None:
    # every factor finite and > 0 (what add_*_bonds requires), the same for the same seed, and
    # a mean of 1 within 6 standard errors
    link = LinkScatter(strength=scatter, stiffness=scatter)
    f = link.factors(seed, "joint", 0, n)
    assert set(f) == {"tension", "cohesion", "stiffness"}
    for name, x in f.items():
        assert x.shape == (n,) and np.all(np.isfinite(x)) and np.all(x > 0), name
    again = link.factors(seed, "joint", 0, n)
    assert all(np.array_equal(f[k], again[k]) for k in f)
    if n >= 1000:
        sd = scatter.mean_cv / math.sqrt(n)
        assert abs(f["tension"].mean() - 1) <= 6 * sd + 1e-12, (scatter, f["tension"].mean())


@fuzz("factors")
@given(
    st.dictionaries(
        st.sampled_from(["tension", "cohesion", "stiffness", "strength", ""]),
        st.one_of(
            st.lists(st.floats(0.5, 2.0), min_size=3, max_size=3),
            st.lists(any_float, min_size=3, max_size=3),
            st.lists(st.floats(0.5, 2.0), max_size=5),
            junk,
        ),
        max_size=3,
    ),
    st.sampled_from(["bond", "joint", "flat"]),
)
def test_link_factors_are_checked_per_link(factors: dict[str, Any], family: str) -> None:
    sim = gbmpp.Simulation(num_threads=1)
    sim.add_discs([[0.0, 0.0], [2e-3, 0.0], [0.0, 2e-3], [2e-3, 2e-3]], 1e-3, 2600.0)
    sim.set_linear(kn=1e9, ks=4e8)
    bad: dict[str, tuple[str, ...]] = {}
    for name, value in factors.items():
        if name not in ("tension", "cohesion", "stiffness"):
            bad["names"] = ("factors",)
            continue
        arr = np.asarray(value, dtype=object)
        ok = arr.shape == (3,) and all(positive(x) for x in arr)
        if not ok:
            bad[name] = ("factors",)
    a, b = [0, 0, 1], [1, 2, 3]
    if family == "bond":
        bond = gbmpp.ParallelBond(pb_emod=62e9, pb_kratio=2.5, pb_ten=1e7, pb_coh=1e7)
        expect(lambda: sim.add_parallel_bonds(a, b, bond, factors=factors), bad)
        table = sim.bonds()
        strength = "pb_ten"
    elif family == "joint":
        joint = gbmpp.SmoothJoint(sj_kn=1e13, sj_ks=4e12, sj_ten=1e7, sj_coh=1e7)
        expect(lambda: sim.add_smooth_joints(a, b, joint, [1.0, 1.0], factors=factors), bad)
        table = sim.joints()
        strength = "sj_ten"
    else:
        fj = gbmpp.FlatJoint(fj_kn=1e13, fj_ks=4e12, fj_ten=1e7, fj_coh=1e7)
        expect(lambda: sim.add_flat_joints(a, b, fj, factors=factors), bad)
        table = sim.flat_joints()
        strength = "fj_ten"
    if bad:
        assert len(table[strength]) == 0  # a refused call installs nothing
    elif "tension" in factors:
        assert np.allclose(table[strength], 1e7 * np.asarray(factors["tension"]), rtol=1e-15)


# --------------------------------------------------------------- rock files: flat joints, scatter
def _surface_rocks() -> list[dict[str, Any]]:
    """Rock trees that hold the new surfaces: flat-jointed boundaries, flat-jointed grains,
    bond scatter on a plain bonded-particle rock, and both scatters on the preset."""
    flat = rocks.load_rock(EXAMPLE_FILES / "ldb-flat-boundaries-rock.toml").to_dict()
    grains = copy.deepcopy(flat)
    for m in grains["minerals"]:
        m["flat_joint"] = {"fj_ten": 2e7, "fj_coh": 4e7, "fj_emod": 6e10, "fj_kratio": 2.5}
        del m["bond"]
    scattered = rocks.ldb_granite().to_dict()
    law = {"strength": {"distribution": "weibull", "modulus": 5.0}}
    scattered["joint_scatter"] = law | {"stiffness": {"distribution": "normal", "cv": 0.1}}
    scattered["minerals"][0]["scatter"] = law
    trees = [flat, grains, rocks.get("pc2004-bpm").to_dict(), scattered]
    for tree in trees:
        rocks.loads_rock(tomli_w.dumps(tree))  # each base is a valid rock
    return trees


SURFACE_ROCKS = _surface_rocks()
# the words an error may use for a key (beside the key itself)
SURFACE_RELATED = {
    "fj_kn": ("fj_ks", "fj_emod"),
    "fj_ks": ("fj_kn", "fj_kratio"),
    "fj_emod": ("fj_kratio", "fj_kn"),
    "fj_kratio": ("fj_emod", "fj_ks"),
    "fj_gap0": ("bonded",),
    "bonded": ("fj_gap0",),
    "cv": ("modulus", "distribution"),
    "modulus": ("cv", "distribution"),
    "distribution": ("cv", "modulus"),
    "flat_joint": ("bond", "link"),
    "bond": ("flat_joint", "link"),
    "joint": ("boundary_flat_joint", "link"),
    "boundary_flat_joint": ("joint", "link"),
    "fraction": ("fractions",),
    "radius_min": ("radius_max", "grain size"),
    "radius_ratio": ("radius_max", "grain size"),
    "d_min": ("grain size", "d_max"),
    "d_max": ("grain size", "d_min"),
    "name": ("names",),
    "grain_structure": ("minerals", "grain", "joint"),
    "minerals": ("fractions", "mineral"),
}


def key_words(path: tuple, related: dict[str, tuple[str, ...]]) -> list[str]:
    """The words an error about `path` may use: its last key and the words related to it (a
    table's name where the table is refused whole)."""
    keys = [p for p in path if isinstance(p, str)]
    return [w for k in keys[-1:] for w in (k, *related.get(k, ()))]


def read_edited(
    tree: dict[str, Any],
    data: st.DataObject,
    values: st.SearchStrategy,
    new_keys: list[str],
    related: dict[str, tuple[str, ...]],
    read: Callable[[dict[str, Any]], Any],
    added_related: dict[str, tuple[str, ...]] | None = None,
    source: str = "",
) -> Any:
    """Edit `tree` at random (fuzzing.mutate), then `read` it: a refusal must be a ValueError
    naming `source` and an edited key (or a word related to it; an added key with its words in
    `added_related`), and gives None; else what `read` returned."""
    words: list[str] = []
    for _what, path, added in mutate(tree, data, values, new_keys):
        words += key_words(path, related)
        if added is not None:
            words += [added, *(added_related or {}).get(added, ())]
    try:
        out = read(tree)
    except ValueError as err:
        msg = str(err)
        assert source in msg, msg
        assert any(w in msg for w in words), f"{msg!r} names none of {sorted(set(words))}"
        event("refused")
        return None
    event("accepted")
    return out


@fuzz("rock_toml")
@given(st.sampled_from(range(len(SURFACE_ROCKS))), st.data())
def test_rock_files_with_flat_joints_and_scatter(k: int, data: st.DataObject) -> None:
    rock = read_edited(
        copy.deepcopy(SURFACE_ROCKS[k]),
        data,
        toml_values,
        ["zz", "fj_x", "scatter", "flat_joint", "joint_scatter", "bond"],
        SURFACE_RELATED,
        lambda tree: rocks.loads_rock(tomli_w.dumps(tree), source="fuzz.toml"),
        added_related=SURFACE_RELATED,
        source="fuzz.toml",
    )
    if rock is None:
        return
    assert rocks.loads_rock(tomli_w.dumps(rock.to_dict())) == rock  # a round trip
    assert all(math.isfinite(v) for v in numbers_in(rock.to_dict()))


# --------------------------------------------------------------------- sweep and targets files
def _read(path: Path) -> dict[str, Any]:
    with path.open("rb") as f:
        return tomllib.load(f)


SWEEP_FILES = sorted(
    p for p in EXAMPLE_FILES.glob("*.toml") if not p.name.endswith(("-rock.toml", "-targets.toml"))
)
SWEEPS = {p.name: _read(p) for p in SWEEP_FILES}
SWEEP_RELATED = {
    "cases": ("case",),
    "name": ("case", "names"),
    "specimen": ("width", "height", "diameter"),
    "rock": ("rock",),
    "seeds": ("seed",),
    "hold_grains": ("grains",),
    "strength": ("scatter",),
    "stiffness": ("scatter",),
    "contrast": ("contrast", "spread"),
    "spread": ("contrast", "spread"),
    "mean": ("mean", "d̄"),
    **SURFACE_RELATED,
}
SWEEP_VALUES = st.one_of(
    toml_values,
    st.sampled_from(["ldb-granite", "pc2004-bpm", "nowhere-rock", "ucs", "brazilian"]),
    st.lists(st.integers(-2, 400), max_size=3),
    st.lists(st.sampled_from(["ucs", "brazilian", "biaxial", "x"]), max_size=3),
)


@fuzz("sweep_file")
@given(st.sampled_from(sorted(SWEEPS)), st.data())
def test_sweep_files_randomly_edited(name: str, data: st.DataObject) -> None:
    study = read_edited(
        copy.deepcopy(SWEEPS[name]),
        data,
        SWEEP_VALUES,
        ["zz", "strain_rate", "set"],
        SWEEP_RELATED,
        lambda tree: sweep_from_dict(tree, "fuzz-sweep.toml", EXAMPLE_FILES),
    )
    if study is None:
        return
    tasks = study.tasks()
    assert len(tasks) == len(study.cases) * len(study.seeds) * len(study.tests) > 0
    assert len({t.name for t in tasks}) == len(tasks)  # a task key names one task
    for task in tasks:  # each task's rock is a valid rock that survives its round trip
        assert rocks.Rock.from_dict(task.rock).to_dict() == task.rock
        assert all(math.isfinite(v) for v in numbers_in(task.rock))


TARGETS = _read(EXAMPLE_FILES / "ldb-targets.toml")


@fuzz("targets_file")
@given(st.data())
def test_targets_file_randomly_edited(data: st.DataObject) -> None:
    related = {"value": ("tolerance", "min", "max"), "tolerance": ("value",), **SWEEP_RELATED}
    related |= {"min": ("max", "value"), "max": ("min", "value")}
    spec = read_edited(
        copy.deepcopy(TARGETS),
        data,
        SWEEP_VALUES,
        ["zz", "ucs", "max"],
        related,
        lambda tree: spec_from_dict(tree, "fuzz-targets.toml", EXAMPLE_FILES),
    )
    if spec is None:
        return
    assert spec.targets or spec.report
    for band in [*spec.targets.values(), *spec.report.values()]:
        lo, hi = band.bounds
        assert lo <= hi and not math.isnan(lo) and not math.isnan(hi), band
        assert band.met(band.aim) or not math.isfinite(band.aim), band  # it holds its aim


# ------------------------------------------------------------------ gbmpp.load on damaged folders
RESULT_FILES = ("summary.json", "results.h5", "history.csv", "cracks.csv")


class SavedFiles(dict):
    """The saved folder's files {name: bytes}, with a short repr (hypothesis prints the
    arguments of a failing example)."""

    def __repr__(self) -> str:
        return f"SavedFiles({', '.join(f'{k}: {len(v)} B' for k, v in self.items())})"


@pytest.fixture(scope="module")
def saved_files(ucs_result: Any, tmp_path_factory: Any) -> SavedFiles:
    out = tmp_path_factory.mktemp("saved")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ucs_result.save(out, report=False)
    return SavedFiles({name: (out / name).read_bytes() for name in RESULT_FILES})


@st.composite
def damages(draw: st.DrawFn) -> list[tuple[str, str, float, int]]:
    """1–3 (file, what, where in it as a fraction, a byte) edits of a saved folder."""
    edit = st.tuples(
        st.sampled_from(RESULT_FILES),
        st.sampled_from(["flip", "flip", "truncate", "delete", "empty", "append", "swap"]),
        st.floats(0.0, 1.0, exclude_max=True),
        st.integers(0, 255),
    )
    return draw(st.lists(edit, min_size=1, max_size=3))


def _damage(data: bytes, what: str, where: float, byte: int, other: bytes) -> bytes | None:
    at = int(where * len(data)) if data else 0
    if what == "flip" and data:
        return data[:at] + bytes([data[at] ^ (1 << (byte % 8))]) + data[at + 1 :]
    if what == "truncate":
        return data[:at]
    if what == "empty":
        return b""
    if what == "append":
        return data + bytes([byte]) * 7
    if what == "swap":  # another result file's bytes under this name
        return other
    return None if what == "delete" else data


@fuzz("damaged_results")
@given(edits=damages())
def test_load_on_damaged_folders(
    edits: list, saved_files: dict[str, bytes], tmp_path: Path
) -> None:
    # a damaged folder is refused with a ValueError naming it, or read with what it held: from
    # results.h5, exactly the saved result (its content digest proves it; summary.json's damage
    # is overruled by results.h5's copy); else from history.csv and cracks.csv, with the warning
    # that says so, their columns checked. (Damage to results.h5 and a CSV at once is found only
    # where it breaks the CSV: a changed digit in a CSV is a number like any other.)
    folder = tmp_path / f"case{len(list(tmp_path.iterdir()))}"
    folder.mkdir()
    files: dict[str, bytes | None] = dict(saved_files)
    for name, what, where, byte in edits:
        current = files[name]
        if current is not None:
            other = saved_files[RESULT_FILES[(RESULT_FILES.index(name) + 1) % 4]]
            files[name] = _damage(current, what, where, byte, other)
    for name, content in files.items():
        if content is not None:
            (folder / name).write_bytes(content)
    try:
        got = gbmpp.load(folder)
    except ValueError as err:
        assert str(folder) in str(err), err
        event("refused")
        return
    original = gbmpp.load(_intact(tmp_path, saved_files))
    if not any(w.startswith("results.h5 is") for w in got.warnings):  # read it: exactly
        if files["summary.json"] == saved_files["summary.json"]:
            assert not got.warnings
        assert _text(got.summary) == _text(original.summary)
        assert got.history.equals(original.history) and got.cracks.equals(original.cracks)
        event("read results.h5")
        return
    assert files["results.h5"] != saved_files["results.h5"]  # it fell back for a reason
    assert list(got.history.columns) == list(original.history.columns)
    assert list(got.cracks.columns) == list(original.cracks.columns)
    if all(files[n] == saved_files[n] for n in ("history.csv", "cracks.csv")):
        for frame in ("history", "cracks"):  # the CSVs' 10 digits
            a, b = getattr(got, frame), getattr(original, frame)
            codes = [c for c in ("family", "mode") if c in a]  # categoricals
            assert a[codes].equals(b[codes])
            a, b = a.drop(columns=codes), b.drop(columns=codes)
            np.testing.assert_allclose(a.to_numpy(float), b.to_numpy(float), rtol=1e-9, atol=0)
    event("read the CSVs")


def _text(summary: dict[str, Any]) -> str:
    return json.dumps(summary, sort_keys=True, default=str)


def _intact(tmp_path: Path, saved_files: dict[str, bytes]) -> Path:
    folder = tmp_path / "intact"
    if not folder.exists():
        folder.mkdir()
        for name, content in saved_files.items():
            (folder / name).write_bytes(content)
    return folder


# ------------------------------------------------------------ regressions of fuzz findings
# Each reproduces a bug this fuzzing found in links.py, scatter.py, study.py, targets.py or
# results.py, since fixed.
@pytest.mark.parametrize(
    "make, field",
    [
        (
            lambda: gbmpp.FlatJoint(fj_ten=1.0, fj_coh=1.0, fj_kn=1.0, fj_ks=1.0, fj_fa=None),
            "fj_fa",
        ),
        (lambda: gbmpp.FlatJoint(fj_ten=None, fj_coh=1.0, fj_kn=1.0, fj_ks=1.0), "fj_ten"),
        (
            lambda: gbmpp.ParallelBond(pb_ten=1.0, pb_coh=1.0, pb_kn=1.0, pb_ks=1.0, pb_mcf=None),
            "pb_mcf",
        ),
        (lambda: gbmpp.ParallelBond(pb_ten=None, pb_coh=1.0, pb_kn=1.0, pb_ks=1.0), "pb_ten"),
    ],
)
def test_regression_none_is_not_a_strength(make: Any, field: str) -> None:
    # a TypeError from a comparison with None, or (pb_ten) accepted and crashing later
    with pytest.raises(ValueError, match=f"{field} = None"):
        make()


def test_regression_a_weibull_scatter_that_underflows() -> None:
    # modulus 0.01 drew factors of exactly 0, which add_*_bonds refuse mid-genesis; 0.003
    # raised OverflowError in Γ(1 + 1/m)
    for m in (0.003, 0.01):
        with pytest.raises(ValueError, match=f"modulus = {m} .*underflow"):
            Scatter("weibull", modulus=m)


def test_regression_sweep_and_targets_tables() -> None:
    case = {"name": "a", "radius_min": 2e-4, "set": 1.5}  # a set that is not a table
    with pytest.raises(ValueError, match=r"cases\[0\]\.set"):
        sweep_from_dict({"cases": [case]}, "fuzz-sweep.toml")
    with pytest.raises(ValueError, match="knobs"):  # a list in the list gave a TypeError
        spec_from_dict(TARGETS | {"knobs": [["grain"]]}, "fuzz-targets.toml", EXAMPLE_FILES)
    spec = spec_from_dict(
        TARGETS | {"report": {"ucs_bts": {"min": -1.0}}}, "fuzz-targets.toml", EXAMPLE_FILES
    )
    band = spec.report["ucs_bts"]
    assert band.met(band.aim)  # its aim was -1.1, outside [-1, inf)


def test_regression_damaged_results_h5_and_swapped_csv(
    saved_files: SavedFiles, tmp_path: Path
) -> None:
    folder = _intact(tmp_path, saved_files)
    original = gbmpp.load(folder)
    assert list(original.history.columns) == saved_files["history.csv"].decode().split("\n")[
        0
    ].split(",")
    h5 = bytearray(saved_files["results.h5"])
    probe = np.float64(original.history["axial_stress"].iloc[-1]).tobytes()
    at = bytes(h5).find(probe)
    assert at > 0
    h5[at] ^= 1  # one bit of one stress: read before as a stress 1 ulp away
    (folder / "results.h5").write_bytes(bytes(h5))
    got = gbmpp.load(folder)
    assert got.warnings and got.warnings[0].startswith("results.h5 is unreadable")
    assert "damaged" in got.warnings[0]
    assert list(got.history.columns) == list(original.history.columns)  # same order as from h5
    (folder / "history.csv").write_bytes(saved_files["cracks.csv"])  # the wrong table
    with pytest.raises(ValueError, match="history.csv does not hold the columns of history"):
        gbmpp.load(folder)


def test_regression_summary_json_is_checked_against_results_h5(
    saved_files: SavedFiles, tmp_path: Path
) -> None:
    folder = _intact(tmp_path, saved_files)
    original = gbmpp.load(folder)
    summary = json.loads(saved_files["summary.json"])
    summary["cracks"] += 1  # an edited or damaged number, still valid JSON
    (folder / "summary.json").write_text(json.dumps(summary))
    got = gbmpp.load(folder)
    assert got.summary["cracks"] == original.summary["cracks"]
    assert got.warnings == [
        "summary.json is damaged or differs from results.h5's copy: read results.h5's"
    ]
