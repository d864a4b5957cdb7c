"""Slow validation runs (pytest -m validation; deselected by default): the calibrated LdB preset
against its laboratory targets on a few seeds, and `gbmpp calibrate` recovering parameters from
a perturbed start on real specimens. docs/validation.md has the full five-seed table."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sweep import tiny_rock

from gbmpp import rocks
from gbmpp.calibration import calibrate, measure, spec_from_dict, tasks_for
from gbmpp.sweep import run_local

pytestmark = pytest.mark.validation

# The targets the preset meets on the five-seed mean (docs/validation.md), as (quantity, low,
# high, allowance). Two seeds scatter more than five: each band is widened by two standard
# errors of a two-seed mean, 2·sd/√2, with the five-seed standard deviations of
# docs/validation.md (UCS 12.3 MPa, E 0.4 GPa, ν 0.018, σcd/σc 0.12).
MET = [("ucs", 178e6, 222e6, 2 * 12.3e6 / math.sqrt(2)),
       ("E", 63e9, 75e9, 2 * 0.4e9 / math.sqrt(2)),
       ("nu", 0.20, 0.32, 2 * 0.018 / math.sqrt(2)),
       ("cd_ratio", 0.70, 0.80, 2 * 0.12 / math.sqrt(2))]


@pytest.fixture(scope="module")
def ldb_two_seeds(tmp_path_factory):
    spec = spec_from_dict({"rock": "ldb-granite", "seeds": [1, 2], "ci_method": "ci_lsr",
                           "targets": {"ucs": {"value": 200e6, "tolerance": 22e6}}}, "v")
    rows = run_local(tasks_for(spec, rocks.ldb_granite(), "validation"),
                     packing_cache=tmp_path_factory.mktemp("packings"))
    assert all(r["status"] == "ok" for r in rows), [r["error"] for r in rows]
    return measure(rows, "ci_lsr")


@pytest.mark.parametrize(("quantity", "low", "high", "scatter"), MET, ids=[m[0] for m in MET])
def test_calibrated_ldb_meets_its_targets(ldb_two_seeds, quantity, low, high, scatter):
    assert low - scatter <= ldb_two_seeds[quantity] <= high + scatter


def test_calibrate_recovers_a_perturbed_start(tmp_path):
    """Targets measured on the tiny rock itself (± 5 %, about twice the seed scatter of these
    300-disc specimens); from E ×1.25, grain strength ×0.75 and tension ×1.3 the calibration
    must meet them and land near the factors 1 that produced them."""
    size = {"width": 0.012, "height": 0.024, "diameter": 0.012}
    rock = tiny_rock()
    probe = spec_from_dict({"rock": rock.to_dict(), "seeds": [1, 2], "specimen": size,
                            "ucs": {"strain_rate": 4.0},
                            "targets": {"ucs": {"value": 1.0, "tolerance": 0.5}}}, "probe")
    cache = tmp_path / "packings"
    truth = measure(run_local(tasks_for(probe, rock, "truth"), packing_cache=cache), "ci_lsr")
    targets = {q: {"value": truth[q], "tolerance": 0.05 * truth[q]} for q in ("E", "ucs", "bts")}
    spec = spec_from_dict({"rock": rock.to_dict(), "seeds": [1, 2], "specimen": size,
                           "ucs": {"strain_rate": 4.0}, "max_rounds": 6,
                           "knobs": ["stiffness", "tension", "grain"],
                           "start": {"stiffness": 1.25, "grain": 0.75, "tension": 1.3},
                           "targets": targets}, "perturbed")
    res = calibrate(spec, tmp_path / "out", packing_cache=cache, quiet=True)
    assert res["converged"], res["best"]["measured"]
    for knob in ("stiffness", "tension", "grain"):
        assert res["best"]["factors"][knob] == pytest.approx(1.0, abs=0.2), knob
    assert np.isfinite(res["best"]["measured"]["ucs"])
