"""The threshold definitions of docs/thresholds.md on synthetic compression curves whose answers
are known in closed form, and their scatter under noise against bounds derived from the curves.

The synthetic curve: linear elastic (E, ν, plane stress) to σci; from there a lateral crack
strain −c(σ − σci)^p, with c set so that the area strain ε_a + ε_l turns at σcd; the crack count
jumps to 2 % of its final value at σci and grows to 1,000 at the peak. So the crack-count onset
(1 %) is σci, the elastic window ends just below it, and every pick has a formula in σci, σcd,
σc, p, ν and the tolerance fraction f."""

from __future__ import annotations

import numpy as np
import pytest

from gbmpp.analysis import PRIMARY, THRESHOLD_STRESSES, analyse_compression
from gbmpp.analysis.pickers import ELASTIC_CAP, SEATING

E, NU = 60e9, 0.25
CI, CD, PEAK = 80e6, 150e6, 200e6
N = 2001
STEP = PEAK / (N - 1)  # the stress between samples: a pick is exact to within it
F = 0.01  # analyse_compression's default cvs_fraction


def crack_constant(p: float, ci: float = CI, cd: float = CD) -> float:
    """c with d(ε_a + ε_l)/dσ = (1 − ν)/E − p·c·(σ − σci)^(p−1) = 0 at σcd."""
    return (1 - NU) / (E * p * (cd - ci) ** (p - 1))


def curve(p: float = 2.0, ci: float = CI, cd: float = CD, axial_crack: float = 0.0):
    """(ε_a, ε_l, σ1, cracks) of the loading branch and a post-peak drop; `axial_crack` adds
    an axial crack strain axial_crack·(σ − σci)² (a compactive one)."""
    up = np.linspace(0, PEAK, N)
    grow = np.clip(up - ci, 0, None)
    ea = up / E + axial_crack * grow**2
    el = -NU * up / E - crack_constant(p, ci, cd) * grow**p
    tail = np.linspace(0, 1e-3, 50)[1:]
    ea = np.concatenate([ea, ea[-1] + tail])
    el = np.concatenate([el, el[-1] - tail])
    s = np.concatenate([up, np.linspace(PEAK, 0.8 * PEAK, 50)[1:]])
    cracks = np.where(s >= ci, 20 + 980 * ((s - ci) / (PEAK - ci)) ** 2, 0.0)
    cracks[N:] = 1000 + np.arange(1, 50)
    return ea, el, s, np.floor(cracks)


def cvs_expected(p: float, factor: float, strains: float) -> float:
    """Where the dilatant crack strain strains·c(σ − σci)^p first exceeds the tolerance
    f·factor·σc/E (factor 1 − ν for ε_a + ε_l, where strains = 1; 1 − 2ν for ε_a + 2ε_l, where
    strains = 2)."""
    tolerance = F * factor * PEAK / E
    return CI + (tolerance / (strains * crack_constant(p))) ** (1 / p)


def lsr_expected(p: float, chord_end: float) -> float:
    """The chord from the origin to the curve at D is parallel to it where
    p(σ − σci)^(p−1) = (D − σci)^p / D."""
    return CI + ((chord_end - CI) ** p / (p * chord_end)) ** (1 / (p - 1))


@pytest.mark.parametrize("p", [1.5, 2.0, 3.0])
def test_every_definition_on_a_synthetic_curve(p):
    ea, el, s, cracks = curve(p)
    t = analyse_compression(ea, el, s, cracks)
    assert t.peak_stress == PEAK and t.peak_index == N - 1
    # the elastic window is crack-free: E and ν to round-off; it spans 5 % of peak to σci
    assert t.E == pytest.approx(E, rel=1e-9) and t.nu == pytest.approx(NU, rel=1e-9)
    assert t.elastic_low == pytest.approx(SEATING * PEAK, abs=STEP)
    assert t.elastic_high == pytest.approx(CI - STEP, abs=STEP)
    assert t.ci_crack_onset == t.ci_crack_fraction == pytest.approx(CI, abs=STEP)
    # the reversals: ε_a + ε_l at σcd by construction; ε_a + 2ε_l where 2pc(σ − σci)^(p−1)
    # reaches (1 − 2ν)/E
    axi = CI + ((1 - 2 * NU) / (2 * p * crack_constant(p) * E)) ** (1 / (p - 1))
    assert t.cd_volumetric == pytest.approx(CD, abs=STEP)
    assert t.cd_axisymmetric == pytest.approx(axi, abs=STEP)
    assert t.ci_cvs_volumetric == pytest.approx(cvs_expected(p, 1 - NU, 1), abs=STEP)
    assert t.ci_cvs_axisymmetric == pytest.approx(cvs_expected(p, 1 - 2 * NU, 2), abs=STEP)
    assert t.ci_lsr_volumetric == pytest.approx(lsr_expected(p, CD), abs=2 * STEP)
    assert t.ci_lsr_axisymmetric == pytest.approx(lsr_expected(p, t.cd_axisymmetric), abs=2 * STEP)
    # the summary's primary values are these definitions
    summary = t.summary()
    assert summary["crack_initiation_pa"] == getattr(t, PRIMARY["crack_initiation"])
    assert summary["crack_damage_pa"] == getattr(t, PRIMARY["crack_damage"])
    assert summary["youngs_modulus_pa"] == t.E and summary["poisson_ratio"] == t.nu
    assert PRIMARY == {"crack_initiation": "ci_cvs_volumetric", "crack_damage": "cd_volumetric"}


def test_the_tangent_at_half_the_peak_sees_the_cracks():
    # σci below 50 % of peak: the ISRM tangent ν is inflated by the crack strain,
    # ν + E·p·c·(σ − σci)^(p−1) averaged over its window; the elastic window's ν is not
    ci = 0.3 * PEAK
    ea, el, s, cracks = curve(2.0, ci=ci)
    t = analyse_compression(ea, el, s, cracks)
    band = s[:N][np.abs(s[:N] - 0.5 * PEAK) <= 0.05 * PEAK]
    inflated = NU + E * np.mean(2 * crack_constant(2.0, ci) * (band - ci))
    assert t.nu_tangent50 == pytest.approx(inflated, rel=1e-6)
    assert t.nu_tangent50 > NU + 0.1
    assert t.nu == pytest.approx(NU, rel=1e-9) and t.E_tangent50 == pytest.approx(E, rel=1e-9)


def test_cracking_later_than_half_the_peak_caps_the_window():
    ea, el, s, cracks = curve(2.0, ci=0.7 * PEAK, cd=0.9 * PEAK)
    t = analyse_compression(ea, el, s, cracks)
    assert t.elastic_high == pytest.approx(ELASTIC_CAP * PEAK, abs=STEP)
    assert t.E == pytest.approx(E, rel=1e-9) and t.nu == pytest.approx(NU, rel=1e-9)


def test_a_compactive_crack_strain_is_not_crack_initiation():
    # only an axial crack strain (the specimen softens along σ1 without dilating): the crack
    # area strain grows compactive; the count sees the cracks, the strain definitions do not
    up = np.linspace(0, PEAK, N)
    ea = up / E + 1e-20 * np.clip(up - CI, 0, None) ** 2
    el = -NU * up / E
    cracks = np.where(up >= CI, 20 + (up - CI) / 1e5, 0.0)
    t = analyse_compression(ea, el, up, np.floor(cracks))
    assert t.ci_crack_fraction == pytest.approx(CI, abs=STEP)
    assert np.isnan(t.ci_cvs_volumetric) and np.isnan(t.ci_cvs_axisymmetric)
    assert t.E == pytest.approx(E, rel=1e-9)


def test_a_dilation_must_last_to_the_peak():
    # the count's onset at 60 MPa ends the window there; a dilatant bump over 62-72 MPa twice
    # the tolerance closes again before the strain onset at σci: the pick is the onset of the
    # departure that lasts to the peak, not the bump
    ea, el, s, _ = curve(2.0)
    loading = np.arange(len(s)) < N
    bump = loading & (s > 62e6) & (s < 72e6)
    tolerance = F * (1 - NU) * PEAK / E
    el = el - np.where(bump, 2 * tolerance * np.sin(np.pi * (s - 62e6) / 10e6), 0.0)
    cracks = np.where(s >= 60e6, 20 + 980 * ((s - 60e6) / (PEAK - 60e6)) ** 2, 0.0)
    cracks[N:] = 1000 + np.arange(1, 50)
    t = analyse_compression(ea, el, s, np.floor(cracks))
    assert t.elastic_high == pytest.approx(60e6 - STEP, abs=STEP)
    assert t.ci_cvs_volumetric == pytest.approx(cvs_expected(2.0, 1 - NU, 1), abs=STEP)


def test_no_crack_free_part_gives_no_elastic_constants():
    # cracking from 2 % of peak, inside the platens' seating band: no window, so E, ν and the
    # crack strains are NaN; the ISRM tangent still reads
    ea, el, s, cracks = curve(2.0, ci=0.02 * PEAK)
    t = analyse_compression(ea, el, s, cracks)
    assert np.isnan(t.E) and np.isnan(t.nu) and np.isnan(t.elastic_low)
    assert np.isnan(t.ci_cvs_volumetric) and np.isnan(t.crack_initiation)
    assert np.isfinite(t.E_tangent50) and np.isfinite(t.cd_volumetric)


def test_elastic_curve_has_no_crack_initiation():
    s = np.linspace(0, PEAK, 1001)
    t = analyse_compression(s / E, -NU * s / E, s, np.zeros_like(s))
    for key in THRESHOLD_STRESSES:
        if key.startswith("ci_"):
            assert np.isnan(getattr(t, key)), key
    assert t.E == pytest.approx(E, rel=1e-9) and t.nu == pytest.approx(NU, rel=1e-9)
    assert t.elastic_high == pytest.approx(ELASTIC_CAP * PEAK, abs=PEAK / 1000)


def test_bad_history():
    with pytest.raises(ValueError, match="equal length"):
        analyse_compression([0, 1], [0, 1], [0, 1], [0, 1])


def test_biaxial_curve_uses_the_deviator():
    # the synthetic curve shifted by σ3: thresholds move by σ3, E and ν do not change
    ea, el, s, cracks = curve(2.0)
    sigma3 = 60e6
    base = analyse_compression(ea, el, s, cracks)
    conf = analyse_compression(ea, el, s + sigma3, cracks, confinement=sigma3)
    assert conf.E == pytest.approx(base.E, rel=1e-9) and conf.nu == pytest.approx(base.nu)
    for key in (*THRESHOLD_STRESSES, "elastic_low", "elastic_high"):
        assert getattr(conf, key) == pytest.approx(getattr(base, key) + sigma3, rel=1e-9), key


# ---------------------------------------------------------------------------- scatter under noise
# Stress noise: the platen force carries the elastic waves, the axial strain is the platen gap,
# set by the loading. 0.2 MPa is 0.1 % of the peak; the bounds below follow from the curve.
STRESS_NOISE = 0.2e6
REALISATIONS = 200


def noisy_runs(stress_noise: float = 0.0, lateral_noise: float = 0.0):
    rng = np.random.default_rng(20261217)
    ea, el, s, cracks = curve(2.0)
    for _ in range(REALISATIONS):
        yield analyse_compression(
            ea,
            el + rng.normal(0.0, lateral_noise, el.shape) if lateral_noise else el,
            s + rng.normal(0.0, stress_noise, s.shape) if stress_noise else s,
            cracks,
        )


def ols_sd(x: np.ndarray, noise: float) -> float:
    """The standard deviation of a least-squares slope on x with noise of sd `noise` in y."""
    return noise / float(np.sqrt(np.sum((x - x.mean()) ** 2)))


def test_stress_noise_scatters_e_as_least_squares_predicts():
    runs = list(noisy_runs(stress_noise=STRESS_NOISE))
    e_hat = np.array([t.E for t in runs])
    ea, _, s, _ = curve(2.0)
    window = ea[(s >= SEATING * PEAK) & (s < CI)]
    sd = ols_sd(window, STRESS_NOISE)  # Pa per unit strain
    # a sample sd over 200 draws has a relative standard error of 1/√400 = 5 %: ±20 % is 4 of
    # them; the mean to 4 standard errors of a mean
    assert np.std(e_hat, ddof=1) == pytest.approx(sd, rel=0.2)
    assert abs(np.mean(e_hat) - E) < 4 * sd / np.sqrt(REALISATIONS)
    # ν is a slope of strain on strain: stress noise moves only the window's ends, inside the
    # elastic part, so it does not move ν
    assert all(t.nu == pytest.approx(NU, rel=1e-9) for t in runs)


def test_lateral_noise_scatters_nu_as_least_squares_predicts():
    lateral_noise = 1e-6  # 1 µε, a strain gauge's resolution; the elastic ε_l at σci is 333 µε
    runs = list(noisy_runs(lateral_noise=lateral_noise))
    nu_hat = np.array([t.nu for t in runs])
    ea, _, s, _ = curve(2.0)
    sd = ols_sd(ea[(s >= SEATING * PEAK) & (s < CI)], lateral_noise)
    assert np.std(nu_hat, ddof=1) == pytest.approx(sd, rel=0.2)
    assert abs(np.mean(nu_hat) - NU) < 4 * sd / np.sqrt(REALISATIONS)
    # the reversal of ε_a + ε_l ≈ max − c(σ − σcd)²: a sample d away wins only when the noise
    # of two samples (each within ±4 sd, bar 6e-5 of draws) makes up c·d², so d < √(8 sd/c)
    reach = np.sqrt(8 * lateral_noise / crack_constant(2.0))
    cd = np.array([t.cd_volumetric for t in runs])
    assert np.all(np.abs(cd - CD) <= reach + STEP)


def test_stress_noise_scatter_of_the_crack_strain_pick():
    runs = list(noisy_runs(stress_noise=STRESS_NOISE))
    expected = cvs_expected(2.0, 1 - NU, 1)
    # the crack strain's noise is (1 − ν)/E times the stress noise, well below the tolerance
    # (3 rms = 0.6 MPa·(1 − ν)/E against f·σc(1 − ν)/E = 2 MPa·(1 − ν)/E), so the level is the
    # tolerance; near the crossing the strain rises at 2c(σ* − σci) per Pa, so a ±4 sd noise
    # moves the crossing by 4(1 − ν)σ_noise/(E·2c(σ* − σci)); the reading at the sample adds
    # ±4 σ_noise of its own
    noise_strain = (1 - NU) * STRESS_NOISE / E
    rise = 2 * crack_constant(2.0) * (expected - CI)
    bound = 4 * noise_strain / rise + 4 * STRESS_NOISE + 2 * STEP
    ci = np.array([t.ci_cvs_volumetric for t in runs])
    assert np.all(np.abs(ci - expected) <= bound), (ci.min(), ci.max(), expected, bound)
    # its scatter is the crossing's, not more
    assert np.std(ci, ddof=1) <= noise_strain / rise + STRESS_NOISE


def test_stress_noise_scatter_of_the_lateral_strain_response():
    runs = list(noisy_runs(stress_noise=STRESS_NOISE))
    expected = lsr_expected(2.0, CD)
    # the gap between chord and curve is flat at its maximum, G ≈ G* − c(σ − σ*)²: noise of sd
    # g in the gap lets a sample d away win when c·d² < 8g, with g the chord's slope
    # |ε_l(σcd)|/σcd times the stress noise
    slope = (NU * CD / E + crack_constant(2.0) * (CD - CI) ** 2) / CD
    g = slope * STRESS_NOISE
    bound = np.sqrt(8 * g / crack_constant(2.0)) + 4 * STRESS_NOISE + 2 * STEP
    lsr = np.array([t.ci_lsr_volumetric for t in runs])
    assert np.all(np.abs(lsr - expected) <= bound), (lsr.min(), lsr.max(), expected, bound)
