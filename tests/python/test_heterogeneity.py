"""Heterogeneity index and rock mean grain size against closed forms and sampling."""

from __future__ import annotations

import numpy as np
import pytest

from gbmpp import rocks
from gbmpp.heterogeneity import design_heterogeneity, heterogeneity, mean_grain_size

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
    # ../shared/reference/science.md §1.3: d̄_N = 2.10 mm and a between-mineral CV of 0.30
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
    sample = np.concatenate([rng.uniform(m.grain_size.d_min, m.grain_size.d_max, c)
                             for m, c in zip(rock.minerals, counts, strict=True)])
    # 400,000 grains: the sampling error of the CV is ~0.1 %
    assert sample.std() / sample.mean() == pytest.approx(h["H"], rel=0.01)
    assert sample.mean() == pytest.approx(h["mean_grain_size_m"], rel=0.01)
