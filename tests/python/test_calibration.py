"""Automatic calibration: the knobs act on the named micro-parameters exactly; the Newton
iteration meets targets on a model with known power laws (cross-coupled, so the pairing must
hold against the others' moves); targets files are checked field by field."""

from __future__ import annotations

import json
import math

import pytest

from gbmpp import rocks
from gbmpp.rocks import load_rock
from gbmpp.studies.calibration import calibrate, judged, load_rounds, measure, seed_fraction
from gbmpp.studies.sweep import Task
from gbmpp.studies.targets import KNOBS, Target, apply_knobs, spec_from_dict

LDB = {
    "ucs": {"value": 200e6, "tolerance": 22e6},
    "E": {"value": 69e9, "tolerance": 6e9},
    "nu": {"value": 0.26, "tolerance": 0.06},
    "bts": {"value": 9.3e6, "tolerance": 1.3e6},
    "ucs_bts": {"min": 15},
    "ci_ratio": {"min": 0.39, "max": 0.47},
}


def test_knobs_scale_exactly_the_parameters_they_name():
    rock = rocks.ldb_granite()
    f = {
        "stiffness": 1.3,
        "kratio": 0.8,
        "tension": 0.5,
        "cohesion": 2.0,
        "grain": 3.0,
        "boundary": 0.25,
    }
    out = apply_knobs(rock, f)
    for m0, m in zip(rock.minerals, out.minerals, strict=True):
        assert m.bond.pb_emod == pytest.approx(1.3 * m0.bond.pb_emod, rel=1e-15)
        assert m.bond.pb_kratio == pytest.approx(0.8 * m0.bond.pb_kratio, rel=1e-15)
        assert m.bond.pb_ten == pytest.approx(0.5 * 3.0 * m0.bond.pb_ten, rel=1e-15)
        assert m.bond.pb_coh == pytest.approx(2.0 * 3.0 * m0.bond.pb_coh, rel=1e-15)
        assert m.grain_size == m0.grain_size and m.bond.pb_fa == m0.bond.pb_fa
    j0, j = rock.joint, out.joint
    assert j.sj_kn == pytest.approx(1.3 * j0.sj_kn, rel=1e-15)
    assert j.sj_kn / j.sj_ks == pytest.approx(0.8 * j0.sj_kn / j0.sj_ks, rel=1e-14)
    assert j.sj_ten == pytest.approx(0.5 * 0.25 * j0.sj_ten, rel=1e-15)
    assert j.sj_coh == pytest.approx(2.0 * 0.25 * j0.sj_coh, rel=1e-15)
    assert out.contact == rock.contact  # a genesis parameter: the packings stay valid
    every = apply_knobs(rock, {"strength": 0.6})
    assert every.joint.sj_ten == pytest.approx(0.6 * j0.sj_ten, rel=1e-15)
    assert every.joint.sj_coh == pytest.approx(0.6 * j0.sj_coh, rel=1e-15)
    assert every.minerals[0].bond.pb_ten == pytest.approx(
        0.6 * rock.minerals[0].bond.pb_ten, rel=1e-15
    )
    assert every.minerals[0].bond.pb_emod == rock.minerals[0].bond.pb_emod
    joint_only = apply_knobs(rock, {"joint_ten": 0.4, "boundary": 0.5})
    assert joint_only.joint.sj_ten == pytest.approx(0.4 * 0.5 * j0.sj_ten, rel=1e-15)
    assert joint_only.joint.sj_coh == pytest.approx(0.5 * j0.sj_coh, rel=1e-15)
    assert joint_only.minerals == rock.minerals
    assert apply_knobs(rock, {}) == rock


def _factors(task: Task) -> dict[str, float]:
    """Recover the default knobs' factors from a task's rock (apply_knobs inverted; cohesion
    is not a default knob, so pb_coh carries the grain factor alone)."""
    base = rocks.ldb_granite()
    b0, b = base.minerals[0].bond, task.rock["minerals"][0]["bond"]
    j0, j = base.joint, task.rock["joint"]
    grain = b["pb_coh"] / b0.pb_coh
    tension = b["pb_ten"] / b0.pb_ten / grain
    return {
        "stiffness": b["pb_emod"] / b0.pb_emod,
        "kratio": b["pb_kratio"] / b0.pb_kratio,
        "tension": tension,
        "grain": grain,
        "boundary": j["sj_ten"] / j0.sj_ten / tension,
    }


def power_law_model(task: Task, cache: str | None, threads: int) -> dict:
    """A stand-in for a specimen: every output a product of powers of the knob factors, with
    cross terms (UCS rises with tension, BTS and σci with the boundary strength), plus a
    seed-dependent scatter of ±1 %."""
    f = _factors(task)
    noise = 1.0 + 0.01 * ((task.seed * 7919) % 11 - 5) / 5
    row = {"name": task.name, "test": task.test, "seed": task.seed, "status": "ok", "error": ""}
    if task.test == "ucs":
        ucs = 99e6 * f["grain"] ** 0.6 * f["tension"] ** 0.3 * f["boundary"] ** 0.2 * noise
        return row | {
            "peak_stress_pa": ucs,
            "youngs_modulus_pa": 54e9 * f["stiffness"] ** 0.9 * noise,
            "poisson_ratio": 0.2 * f["kratio"] ** 0.5 / f["stiffness"] ** 0.05,
            "crack_initiation_pa": 0.30 * ucs * f["boundary"] ** 0.3 / f["grain"] ** 0.1,
            "crack_damage_pa": ucs,
            "ci_lsr_axisymmetric_pa": math.nan,
            "ci_crack_fraction_pa": math.nan,
        }
    return row | {"tensile_strength_pa": 16e6 * f["tension"] ** 0.9 * f["boundary"] ** 0.3 * noise}


def test_newton_rounds_meet_coupled_targets(tmp_path):
    spec = spec_from_dict(
        {
            "rock": "ldb-granite",
            "seeds": [1, 2, 3],
            "max_rounds": 12,
            "targets": LDB,
            "report": {"cd_ratio": {"min": 0.7, "max": 0.8}},
        },
        "t.toml",
    )
    res = calibrate(spec, tmp_path, workers=2, runner=power_law_model, quiet=True)
    assert res["converged"], res["best"]["measured"]
    assert len(res["rounds"]) <= 8
    # a [report] quantity is measured and logged but does not hold convergence back
    assert (
        "cd_ratio 1 (0% of seeds in) (off) [report]" in (tmp_path / "calibration.log").read_text()
    )
    assert res["rounds"][-1]["seeds_inside"]["ucs"] == 1.0
    assert res["rounds"][-1]["reported"] == {"cd_ratio": False}
    best = res["best"]["measured"]
    for q, t in spec.targets.items():
        lo, hi = t.bounds
        assert lo <= best[q] <= hi, q
    rounds = json.loads((tmp_path / "rounds.json").read_text())
    assert len(rounds) == len(res["rounds"]) and (tmp_path / "calibration.log").exists()
    rock = load_rock(tmp_path / "calibrated.toml")
    assert "calibrated by gbmpp calibrate" in rock.notes["calibration"]
    expected = apply_knobs(rocks.ldb_granite(), res["best"]["factors"])
    assert (rock.minerals, rock.joint) == (expected.minerals, expected.joint)


def test_measure_names_failed_tasks_and_averages_the_rest():
    rows = [
        {
            "name": "u1",
            "test": "ucs",
            "status": "ok",
            "peak_stress_pa": 100e6,
            "youngs_modulus_pa": 50e9,
            "poisson_ratio": 0.2,
            "crack_initiation_pa": 40e6,
            "ci_lsr_axisymmetric_pa": 30e6,
            "crack_damage_pa": 80e6,
            "cd_axisymmetric_pa": 95e6,
        },
        {
            "name": "u2",
            "test": "ucs",
            "status": "ok",
            "peak_stress_pa": 120e6,
            "youngs_modulus_pa": 60e9,
            "poisson_ratio": 0.3,
            "crack_initiation_pa": 60e6,
            "ci_lsr_axisymmetric_pa": 30e6,
            "crack_damage_pa": 120e6,
            "cd_axisymmetric_pa": 118e6,
        },
        {"name": "u3", "test": "ucs", "status": "failed", "error": "boom"},
        {"name": "b1", "test": "brazilian", "status": "ok", "tensile_strength_pa": 10e6},
    ]
    m = measure(rows)  # the ratios use the primary definitions, not the alternates beside them
    assert m["failed"] == ["u3"]
    assert m["ucs"] == pytest.approx(110e6) and m["ucs_sd"] == pytest.approx(math.sqrt(200e12))
    assert m["ci_ratio"] == pytest.approx(0.45) and m["cd_ratio"] == pytest.approx(0.9)
    assert m["ucs_bts"] == pytest.approx(11.0) and m["bts_n"] == 1


def test_a_target_is_met_only_when_enough_seeds_are_inside():
    spec = spec_from_dict({"rock": "ldb-granite", "targets": LDB}, "t.toml")
    ucs = spec.targets["ucs"]
    lo, hi = ucs.bounds
    inside, outside = 0.5 * (lo + hi), hi * 1.1
    four_of_five = {"ucs": inside, "ucs_seeds": [inside] * 4 + [outside]}
    three_of_five = {"ucs": inside, "ucs_seeds": [inside] * 3 + [outside] * 2}
    assert seed_fraction(ucs, four_of_five) == pytest.approx(0.8)
    assert judged(spec, ucs, four_of_five) and not judged(spec, ucs, three_of_five)
    # a mean outside the band fails however many seeds are in
    assert not judged(spec, ucs, {"ucs": outside, "ucs_seeds": [inside] * 5})
    spec.seed_fraction = 0.0  # the mean alone, as gbmpp 0.1 judged
    assert judged(spec, ucs, three_of_five)
    with pytest.raises(ValueError, match="seed_fraction = 1.5 is not allowed"):
        spec_from_dict({"rock": "ldb-granite", "targets": LDB, "seed_fraction": 1.5}, "t.toml")


def test_target_bounds_and_aim():
    assert Target("ucs", value=200, tolerance=20).bounds == (180, 220)
    assert Target("ci_ratio", low=0.39, high=0.47).aim == pytest.approx(0.43)
    assert Target("ucs_bts", low=15).aim == pytest.approx(16.5)
    assert not Target("ucs_bts", low=15).met(math.nan)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"targets": {}}, r"a \[targets\] table is needed"),
        (
            {"targets": {"strength": {"value": 1, "tolerance": 1}}},
            r"target 'strength' is not known",
        ),
        ({"targets": {"ucs": {"value": 200e6}}}, r"give value with tolerance"),
        (
            {"targets": {"ucs": {"value": 200e6, "tolerance": -1}}},
            r"tolerance = -1.0 is not allowed",
        ),
        ({"targets": {"ucs_bts": {"min": 20, "max": 10}}}, r"min = 20.0 must be below max = 10.0"),
        ({"targets": {"ucs": {"value": "big", "tolerance": 1}}}, r"targets.ucs.value = 'big'"),
        ({"seeds": [1, 1]}, r"seeds = \[1, 1\] repeats a value"),
        ({"max_rounds": 0}, r"max_rounds = 0 is not allowed"),
        ({"knobs": ["friction"]}, r"knobs = \['friction'\] is not allowed"),
        ({"knobs": ["grain", "cohesion"]}, r"steer \['ucs'\] twice"),
        ({"start": {"tension": 0}}, r"start.tension = 0 is not allowed"),
        ({"ci_method": "ci_lsr"}, r"ci_method = 'ci_lsr' is not read any more"),
        ({"rock": "basalt"}, r"unknown rock 'basalt'"),
        ({"specimen": {"width": 0}}, r"specimen.width = 0 is not allowed"),
        ({"speed": 1}, r"unknown key\(s\) \['speed'\]"),
        ({"report": {"ucs": {"min": 1}}}, r"\['ucs'\] are in both \[targets\] and \[report\]"),
        ({"report": {"bts": 3}}, r"targets.bts must be a table"),
    ],
)
def test_bad_targets_files(change, match):
    with pytest.raises(ValueError, match=match):
        spec_from_dict({"targets": LDB} | change, "t.toml")


def test_every_knob_steers_a_known_quantity():
    from gbmpp.studies.targets import QUANTITIES

    assert all(target in QUANTITIES for target, _, _ in KNOBS.values())


def test_a_calibration_continues_from_its_rounds(tmp_path):
    data = {"rock": "ldb-granite", "seeds": [1, 2], "targets": LDB}
    short = spec_from_dict(data | {"max_rounds": 2}, "t.toml")
    first = calibrate(short, tmp_path / "a", workers=2, runner=power_law_model, quiet=True)
    assert not first["converged"] and len(first["rounds"]) == 2
    spec = spec_from_dict(data | {"max_rounds": 10}, "t.toml")
    previous = load_rounds(spec, tmp_path / "a" / "rounds.json")
    res = calibrate(
        spec, tmp_path / "b", workers=2, runner=power_law_model, quiet=True, previous=previous
    )
    assert res["converged"] and res["rounds"][2]["round"] == 3
    assert res["rounds"][:2] == previous
    other = spec_from_dict(data | {"rock": str(_stiffer_rock(tmp_path))}, "t.toml")
    with pytest.raises(ValueError, match="round 1 was run from another starting rock"):
        load_rounds(other, tmp_path / "a" / "rounds.json")
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(ValueError, match="not a gbmpp calibration record"):
        load_rounds(spec, tmp_path / "bad.json")


def _stiffer_rock(tmp_path):
    path = tmp_path / "stiffer.toml"
    apply_knobs(rocks.ldb_granite(), {"stiffness": 1.1}).save(path)
    return path


def half_failing_model(task: Task, cache: str | None, threads: int) -> dict:
    """The power-law stand-in with seed 2's Brazilian test always failing."""
    if task.test == "brazilian" and task.seed == 2:
        raise ValueError("mineral 3 has no complete grain in the specimen")
    return power_law_model(task, cache, threads)


def test_a_round_with_failed_tasks_never_counts_as_converged(tmp_path):
    targets = {"E": LDB["E"], "ucs": LDB["ucs"], "bts": LDB["bts"]}
    spec = spec_from_dict(
        {
            "rock": "ldb-granite",
            "seeds": [1, 2],
            "max_rounds": 4,
            "knobs": ["stiffness", "tension", "grain"],
            "targets": targets,
        },
        "t",
    )
    res = calibrate(spec, tmp_path, workers=2, runner=half_failing_model, quiet=True)
    assert len(res["rounds"]) == 4 and not res["converged"]
    assert all(r["measured"]["failed"] == [f"round{r['round']}/brazilian/2"] for r in res["rounds"])
    assert "no complete grain" in (tmp_path / "rounds.csv").read_text()
