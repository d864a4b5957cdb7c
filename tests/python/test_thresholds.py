"""Threshold picking on synthetic compression curves with known E, ν, σci, σcd, σc."""

from __future__ import annotations

import numpy as np
import pytest

from gbmpp.analysis import analyse_compression

E, NU = 60e9, 0.25
CI, CD, PEAK = 80e6, 150e6, 200e6


def synthetic(n=2001):
    """Elastic to σci; then lateral cracking strain c(σ − σci)² (dilation) with cracks growing
    from σci; the volumetric strain turns at σcd by construction; then the post-peak drop."""
    up = np.linspace(0, PEAK, n)
    # choose c so that dε_v/dσ = 0 at σcd: (1 − ν)/E − 2c(σcd − σci) = 0
    c = (1 - NU) / E / (2 * (CD - CI))
    crack = c * np.clip(up - CI, 0, None) ** 2
    ea = up / E
    el = -NU * up / E - crack
    down = np.linspace(PEAK, 0.8 * PEAK, 50)[1:]
    ea = np.concatenate([ea, ea[-1] + np.linspace(0, 1e-3, 50)[1:]])
    el = np.concatenate([el, el[-1] - np.linspace(0, 1e-3, 50)[1:]])
    s = np.concatenate([up, down])
    cracks = np.where(s >= CI, 1000.0 * ((s - CI) / (PEAK - CI)) ** 2, 0.0)
    cracks[up.size :] = 1000 + np.arange(1, 50)
    return ea, el, s, np.floor(cracks), c


def test_thresholds_on_a_synthetic_curve():
    ea, el, s, cracks, c = synthetic()
    t = analyse_compression(ea, el, s, cracks)
    step = PEAK / 2000  # the sampling resolution of the stress
    assert t.peak_stress == PEAK
    # the window at 50 % of peak lies above σci: E from ε_a is exact, ν sees the crack strain
    assert t.E == pytest.approx(E, rel=1e-9)
    window = np.linspace(0.45 * PEAK, 0.55 * PEAK, 101)
    nu_expected = NU + E * np.mean(2 * c * (window - CI))
    assert t.nu == pytest.approx(nu_expected, rel=1e-3)
    assert t.cd_volumetric == pytest.approx(CD, abs=step)
    # crack count: the first crack, and 1 % of the count at peak: σci + (σc − σci)·√0.01
    assert t.ci_crack_onset == pytest.approx(CI + (PEAK - CI) * np.sqrt(1 / 1000), abs=step)
    assert t.ci_crack_fraction == pytest.approx(CI + (PEAK - CI) * 0.1, abs=step)
    # LSR's chord to a σcd D is parallel to the curve at σci + (D − σci)²/(2D): its own bias.
    # The lab's chord ends at the lab's σcd (the reversal of ε_a + 2ε_l, next test), the 2D
    # variant at the area strain's reversal
    assert t.ci_lsr == pytest.approx(
        CI + (t.cd_axisymmetric - CI) ** 2 / (2 * t.cd_axisymmetric), abs=2 * step
    )
    assert t.ci_lsr_area == pytest.approx(CI + (CD - CI) ** 2 / (2 * CD), abs=2 * step)
    assert CI < t.ci_lsr < t.ci_lsr_area


def test_lab_volumetric_strain_turns_where_the_lateral_ratio_reaches_one_half():
    # ε_a + 2ε_l has slope (1 − 2ν)/E − 4c(σ − σci): zero at σci + (1 − 2ν)/(4cE), which on the
    # synthetic curve is σci + (1 − 2ν)(σcd − σci)/(2(1 − ν)) = 103.3 MPa, below the 2D σcd
    ea, el, s, cracks, c = synthetic()
    t = analyse_compression(ea, el, s, cracks)
    expected = CI + (1 - 2 * NU) / (4 * c * E)
    assert expected == pytest.approx(CI + (1 - 2 * NU) * (CD - CI) / (2 * (1 - NU)))
    assert t.cd_axisymmetric == pytest.approx(expected, abs=PEAK / 2000)
    assert t.cd_axisymmetric < t.cd_volumetric


def test_cvs_recovers_ci_when_nu_is_measured_in_the_elastic_range():
    # a curve whose 50 % window is elastic (σci above it): CVS sees the crack strain exactly
    ci = 120e6
    up = np.linspace(0, PEAK, 4001)
    ea = up / E
    el = -NU * up / E - 1e-20 * np.clip(up - ci, 0, None) ** 2
    cracks = np.where(up >= ci, 1.0 + (up - ci) / 1e5, 0.0)
    t = analyse_compression(ea, el, up, cracks, cvs_fraction=0.02)
    assert t.E == pytest.approx(E, rel=1e-9) and t.nu == pytest.approx(NU, rel=1e-9)
    # |ε_v,crack| reaches 2 % of its peak value at σci + √0.02·(σc − σci)
    assert t.ci_cvs == pytest.approx(ci + np.sqrt(0.02) * (PEAK - ci), abs=PEAK / 4000)
    assert t.ci_crack_onset == pytest.approx(ci, abs=PEAK / 4000)


def test_bad_history():
    with pytest.raises(ValueError, match="equal length"):
        analyse_compression([0, 1], [0, 1], [0, 1], [0, 1])


def test_elastic_curve_has_no_crack_initiation():
    s = np.linspace(0, PEAK, 1001)
    t = analyse_compression(s / E, -NU * s / E, s, np.zeros_like(s))
    assert np.isnan(t.ci_lsr) and np.isnan(t.ci_cvs) and np.isnan(t.ci_crack_onset)
    assert t.E == pytest.approx(E, rel=1e-9) and t.nu == pytest.approx(NU, rel=1e-9)


def test_biaxial_curve_uses_the_deviator():
    # the synthetic curve shifted by σ3: thresholds move by σ3, E and ν do not change
    ea, el, s, cracks, _ = synthetic()
    sigma3 = 60e6
    base = analyse_compression(ea, el, s, cracks)
    conf = analyse_compression(ea, el, s + sigma3, cracks, confinement=sigma3)
    assert conf.E == pytest.approx(base.E, rel=1e-9) and conf.nu == pytest.approx(base.nu)
    for key in (
        "ci_crack_onset",
        "ci_crack_fraction",
        "ci_lsr",
        "cd_volumetric",
        "ci_cvs",
        "cd_axisymmetric",
        "ci_lsr_area",
    ):
        assert getattr(conf, key) == pytest.approx(getattr(base, key) + sigma3, rel=1e-9), key
