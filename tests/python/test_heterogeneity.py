"""Heterogeneity index and rock mean grain size against closed forms and sampling."""

from __future__ import annotations

import numpy as np
import pytest

from gbmpp import rocks
from gbmpp.rocks.heterogeneity import (
    design_heterogeneity,
    grain_size_level,
    heterogeneity,
    mean_grain_size,
)

MM = 1e-3


def test_mono_sized_rock_has_zero_heterogeneity():
    h = heterogeneity([1.0], [2 * MM], [0.0], 2 * MM, 2 * MM)
    assert h == {"mean_grain_size_m": pytest.approx(2 * MM), "H": 0.0, "H_m": 0.0, "H_R": 0.0}


def test_two_minerals_closed_form():
    # φ = (½, ½), d = (1, 2) mm, no spread: p ∝ φ/d² = (0.5, 0.125) → (0.8, 0.2);
    # d̄ = 1.2 mm, s² = 0.8·0.2² + 0.2·0.8² = 0.16 mm² → H = 0.4/1.2; H_m = (0.1 + 0.4)/1.2
    h = heterogeneity([0.5, 0.5], [1 * MM, 2 * MM], [0.0, 0.0], 1 * MM, 2 * MM)
    assert h["mean_grain_size_m"] == pytest.approx(1.2 * MM, rel=1e-12)
    assert h["H"] == pytest.approx(1 / 3, rel=1e-12)
    assert h["H_m"] == pytest.approx(0.5 / 1.2, rel=1e-12)
    assert h["H_R"] == pytest.approx(1 / 1.2, rel=1e-12)
    assert mean_grain_size([0.5, 0.5], [1 * MM, 2 * MM]) == pytest.approx(1.2 * MM, rel=1e-12)


def test_reference_worked_example():
    # the LdB mineral table with one size per mineral (docs/theory.md, "Heterogeneity index"):
    # d̄_N = 2.10 mm and a between-mineral CV of 0.30, worked by hand
    phi, d = [0.27, 0.38, 0.31, 0.04], [3.0 * MM, 2.5 * MM, 2.0 * MM, 1.0 * MM]
    h = heterogeneity(phi, d, [0.0] * 4, 1.0 * MM, 3.0 * MM)
    assert h["mean_grain_size_m"] == pytest.approx(2.10 * MM, abs=0.005 * MM)
    assert h["H"] == pytest.approx(0.30, abs=0.005)


def test_equal_means_still_heterogeneous():
    # the paper's claim: the index must see spread even when every mineral mean is the same
    narrow = heterogeneity([0.5, 0.5], [2 * MM, 2 * MM], [0.1 * MM, 0.1 * MM], 1.8 * MM, 2.2 * MM)
    wide = heterogeneity([0.5, 0.5], [2 * MM, 2 * MM], [0.5 * MM, 0.5 * MM], 1.1 * MM, 2.9 * MM)
    assert narrow["H_m"] == wide["H_m"] == 0.0
    assert narrow["H"] == pytest.approx(0.05, rel=1e-12)
    assert wide["H"] > 4 * narrow["H"]


def test_law_of_total_variance_against_sampling():
    rock = rocks.ldb_granite()
    h = design_heterogeneity(rock)
    rng = np.random.default_rng(3)
    phi = np.array([m.fraction for m in rock.minerals])
    d = np.array([m.grain_size.mean for m in rock.minerals])
    p = (phi / d**2) / np.sum(phi / d**2)
    counts = rng.multinomial(400_000, p)
    sample = np.concatenate(
        [
            rng.uniform(m.grain_size.d_min, m.grain_size.d_max, c)
            for m, c in zip(rock.minerals, counts, strict=True)
        ]
    )
    # 400,000 grains: the sampling error of the CV is ~0.1 %
    assert sample.std() / sample.mean() == pytest.approx(h["H"], rel=0.01)
    assert sample.mean() == pytest.approx(h["mean_grain_size_m"], rel=0.01)


def test_grain_size_levels_hold_the_rock_mean():
    rock = rocks.ldb_granite()
    phi = [m.fraction for m in rock.minerals]
    base = [m.grain_size.mean for m in rock.minerals]
    d_bar = mean_grain_size(phi, base)
    hs = []
    for c, h in [(0.0, 0.1), (0.0, 0.4), (0.75, 0.45), (1.25, 0.6), (1.5, 0.8)]:
        level = grain_size_level(rock, c, h)
        means = [m.grain_size.mean for m in level.minerals]
        # d̄ is homogeneous of degree 1 in the means: one rescale holds it to round-off
        assert mean_grain_size(phi, means) == pytest.approx(d_bar, rel=1e-12)
        for m in level.minerals:
            assert m.grain_size.d_min == pytest.approx(m.grain_size.mean * (1 - h), rel=1e-12)
        if c == 0.0:
            assert np.ptp(means) < 1e-15 and design_heterogeneity(level)["H_m"] < 1e-12
        hs.append(design_heterogeneity(level)["H"])
        assert [m.fraction for m in level.minerals] == phi
        assert [m.bond for m in level.minerals] == [m.bond for m in rock.minerals]
    assert np.all(np.diff(hs) > 0)  # the study's levels rise in H
    # contrast 1 keeps the base rock's mean ratios; spread 0 is one size per mineral
    same = grain_size_level(rock, 1.0, 0.0)
    assert [m.grain_size.mean for m in same.minerals] == pytest.approx(base, rel=1e-12)
    assert design_heterogeneity(grain_size_level(rock, 0.0, 0.0))["H"] == pytest.approx(
        0.0, abs=1e-12
    )


@pytest.mark.parametrize(
    ("c", "h", "mean", "match"),
    [
        (-1.0, 0.2, None, r"contrast = -1.0 is not allowed"),
        (1.0, 1.0, None, r"spread = 1.0 is not allowed"),
        (float("nan"), 0.2, None, r"contrast = nan is not allowed"),
        (1.0, 0.2, -1e-3, r"mean = -0.001 is not allowed"),
        # grains of 0.5 mm hold no 0.27–0.45 mm disc: the rock refuses them
        (1.0, 0.2, 0.5e-3, r"grain size of quartz .* is not allowed"),
    ],
)
def test_grain_size_level_bad_input(c, h, mean, match):
    with pytest.raises(ValueError, match=match):
        grain_size_level(rocks.ldb_granite(), c, h, mean)
