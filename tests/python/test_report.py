"""The test reports (issue 22 step 6): fragments, the cracking rate and crack directions
against closed forms and brute force; each test's figure draws what its history holds; the
self-contained report.html holds every summary value with the vocabulary's unit and loads in
headless Chromium with no console message and its figure decoded."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from conftest import VOCABULARY, vocabulary_table
from matplotlib.collections import PathCollection
from matplotlib.patches import Rectangle

from gbmpp.analysis.crack_statistics import crack_rate, orientation_counts
from gbmpp.analysis.fragments import fragment_areas, snapshot_fragments
from gbmpp.io.results import TestResult
from gbmpp.viz import report_figure, report_html
from gbmpp.viz.html import flatten, format_value, summary_unit

# Debian's package only: Ubuntu's chromium is a snap, whose private /tmp cannot open pytest's files
CHROMIUM = shutil.which("chromium-headless-shell")


def union_find_areas(radii, a, b, intact):
    """Brute force: merge the two ends of every holding link, sum πR² per root."""
    parent = list(range(len(radii)))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for i, j, f in zip(a, b, intact, strict=True):
        if f > 0:
            parent[root(i)] = root(j)
    sums: dict[int, float] = {}
    for i, r in enumerate(radii):
        sums[root(i)] = sums.get(root(i), 0.0) + math.pi * r * r
    return sorted(sums.values(), reverse=True)


def test_fragments_of_a_chain_and_of_random_graphs():
    r = np.array([1.0, 2.0, 3.0, 4.0])
    # 0–1 holds, 1–2 broken, 2–3 a flat joint with half its elements bonded
    areas = fragment_areas(r, np.array([0, 1, 2]), np.array([1, 2, 3]), np.array([1, 0, 0.5]))
    assert areas == pytest.approx([math.pi * 25, math.pi * 5])
    rng = np.random.default_rng(7)
    for _ in range(50):
        n, m = int(rng.integers(1, 40)), int(rng.integers(0, 60))
        radii = rng.uniform(0.5, 1.5, n)
        a, b = rng.integers(0, n, m), rng.integers(0, n, m)
        intact = rng.choice([0.0, 0.25, 1.0], m)
        got = fragment_areas(radii, a, b, intact)
        assert got == pytest.approx(union_find_areas(radii, a, b, intact), rel=1e-12)
        assert got.sum() == pytest.approx(math.pi * np.sum(radii**2), rel=1e-12)
    assert len(fragment_areas(np.zeros(0), [], [], [])) == 0
    with pytest.raises(ValueError, match="link rows must lie in"):
        fragment_areas(r, np.array([0]), np.array([4]), np.array([1.0]))


def test_a_tests_fragments_hold_every_disc_and_survive_the_file(ucs_result, tmp_path):
    last = ucs_result.snapshots[-1][1]
    areas = ucs_result.fragments
    assert areas is not None and np.all(np.diff(areas) <= 0)
    assert areas == pytest.approx(snapshot_fragments(last))
    assert areas.sum() == pytest.approx(math.pi * np.sum(last["radii"] ** 2), rel=1e-12)
    # cracks broke links, yet most of the specimen is one piece at 80 % post-peak
    assert len(areas) >= 1 and areas[0] > 0.5 * areas.sum()
    ucs_result.save(tmp_path, report=False)
    assert np.array_equal(TestResult.load(tmp_path).fragments, areas)


def test_crack_rate_against_the_closed_form():
    """N = a ε² with σ = E ε: a bin's ΔN/Δε telescopes to a (ε_first + ε_last) of its samples."""
    a, e_mod = 4e7, 60e9
    strain = np.linspace(0, 3e-3, 301)
    stress, cracks = e_mod * strain, a * strain**2
    peak = 300
    centres, rate = crack_rate(strain, stress, cracks, peak, bins=10)
    assert centres == pytest.approx((np.arange(10) + 0.5) / 10)
    # interval i (samples i, i + 1) has mid stress (i + ½)/300 σ_peak: bin k holds i = 30k…30k+29
    for k in range(10):
        first, last = strain[30 * k], strain[30 * k + 30]
        assert rate[k] == pytest.approx(a * (first + last), rel=1e-9)
    # a NaN sample (a failed run's last row) leaves its two intervals out, with no warning
    broken = stress.copy()
    broken[150] = np.nan
    _, with_nan = crack_rate(strain, broken, cracks, peak, bins=10)
    assert with_nan[0] == pytest.approx(rate[0]) and np.all(np.isfinite(with_nan))
    # only samples to the peak count: with the peak at sample 100 the top bin holds the
    # intervals of mid stress 0.905…0.995 σ_peak, samples 90 to 100, and nothing past them
    _, early = crack_rate(strain, stress, cracks, 100, bins=10)
    assert early[-1] == pytest.approx(a * (strain[90] + strain[100]), rel=1e-9)
    _, none = crack_rate(strain, stress, cracks, 0)
    assert np.all(np.isnan(none))
    with pytest.raises(ValueError, match="peak_index = 301"):
        crack_rate(strain, stress, cracks, 301)
    with pytest.raises(ValueError, match="bins = 0"):
        crack_rate(strain, stress, cracks, 10, bins=0)


def test_orientation_counts_take_a_line_both_ways():
    angles = np.array([0.1, 0.1 + np.pi, -np.pi + 0.1, 1.0, 3.0])
    edges, counts = orientation_counts(angles, bins=18)
    assert edges[0] == 0 and edges[-1] == pytest.approx(np.pi) and counts.sum() == 5
    assert counts[0] == 3 and counts[int(1.0 // (np.pi / 18))] == 1
    with pytest.raises(ValueError, match="bins = 0"):
        orientation_counts(angles, bins=0)


def _axes(fig, title_start):
    return next(a for a in fig.axes if a.get_title().startswith(title_start))


@pytest.mark.parametrize("which", ["ucs_result", "biaxial_result", "disc_result"])
def test_every_report_draws_its_cracks_and_fragments(which, request):
    res = request.getfixturevalue(which)
    fig = report_figure(res)
    n = int(res.summary["cracks"])
    crack_map = _axes(fig, "crack map")
    drawn = sum(
        len(c.get_offsets()) for c in crack_map.collections if isinstance(c, PathCollection)
    )
    assert drawn == n == len(res.cracks["x"])
    rose = _axes(fig, "crack directions")
    bars = [p.get_height() for p in rose.patches if isinstance(p, Rectangle)]
    assert sum(bars) == pytest.approx(2 * n)  # every line at θ and θ + π
    share = _axes(fig, "fragments").lines[0].get_ydata()
    assert share[-1] == pytest.approx(1.0) and np.all(np.diff(share) >= 0)
    rate = _axes(fig, "cracking rate").lines[0].get_ydata()
    assert np.nanmax(rate) > 0  # every fixture cracks before its peak


def test_biaxial_report_draws_the_deviator(biaxial_result):
    h, th = biaxial_result.history, biaxial_result.summary["thresholds"]
    fig = report_figure(biaxial_result)
    onset = [ln for ln in _axes(fig, "cracking rate").lines if ln.get_label().startswith("onset")]
    sigma3 = biaxial_result.summary["confinement_pa"]  # the onset on the deviator's scale
    expected = (th["ci_crack_fraction"] - sigma3) / (th["peak_stress"] - sigma3)
    assert onset[0].get_xdata()[0] == pytest.approx(expected)
    main = fig.axes[0]
    assert "σ1 − σ3" in main.get_ylabel()
    assert main.lines[0].get_ydata() == pytest.approx(
        (h["axial_stress"] - h["lateral_stress"]) / 1e6
    )


def test_brazilian_report_marks_the_split_and_the_maximum(disc_result):
    s, h = disc_result.summary, disc_result.history
    main = report_figure(disc_result).axes[0]
    marks = {line.get_label().split()[0]: line for line in main.lines[1:]}
    split, top = s["thresholds"]["peak_index"], s["thresholds"]["max_index"]
    d = h["axial_strain"] * 0.03 * 1e3
    assert marks["BTS"].get_xydata()[0] == pytest.approx([d[split], s["tensile_strength_pa"] / 1e6])
    assert marks["maximum"].get_xydata()[0] == pytest.approx([d[top], s["max_stress_pa"] / 1e6])
    force_axis = [a for a in report_figure(disc_result).axes if "platen force" in a.get_ylabel()]
    lo, hi = force_axis[0].get_ylim()  # kN, the stress axis × πDt/2
    stress_lo, stress_hi = main.get_ylim()
    kn_per_mpa = s["peak_force_n"] / 1e3 / (s["tensile_strength_pa"] / 1e6)
    assert (lo, hi) == pytest.approx((stress_lo * kn_per_mpa, stress_hi * kn_per_mpa))
    reduced = TestResult(
        {k: v for k, v in s.items() if k not in ("specimen", "peak_force_n", "steps")},
        h,
        disc_result.cracks,
    )
    assert report_figure(reduced) is not None  # no diameter, force or steps: drawn without them
    words = []  # every title, axis label and legend entry: no UCS threshold on a Brazilian test
    for a in report_figure(disc_result).axes:
        words += [a.get_title(), a.get_xlabel(), a.get_ylabel()]
        if a.get_legend() is not None:
            words += [t.get_text() for t in a.get_legend().get_texts()]
    assert not any("σcd" in w or "σci" in w or "σ1" in w for w in words), words


class Cells(HTMLParser):
    """The text of every <td> of the tables with an id, per table."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.table: str | None = None
        self.cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.table = dict(attrs).get("id")
            self.tables.setdefault(self.table or "", [])
        elif tag == "tr" and self.table is not None:
            self.tables[self.table].append([])
        elif tag == "td":
            self.cell = []

    def handle_endtag(self, tag):
        if tag == "td" and self.cell is not None and self.table is not None:
            self.tables[self.table][-1].append("".join(self.cell))
            self.cell = None
        elif tag == "table":
            self.table = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell.append(data)


@pytest.mark.parametrize("which", ["ucs_result", "disc_result"])
def test_report_html_holds_every_summary_value_with_its_unit(which, request):
    res = request.getfixturevalue(which)
    page = Cells()
    page.feed(report_html(res, png=b"\x89PNG"))
    rows = {r[0]: r[1:] for r in page.tables["summary"] if r}
    main = {k: v for k, v in res.summary.items() if k not in ("run", "rock_parameters")}
    for path, value in flatten(main):
        assert rows[path] == [format_value(value), summary_unit(path)], path
    vocab = vocabulary_table("A test's summary", r"[a-zA-Z_.0-9]+")
    for path in rows:
        if path in vocab and vocab[path] in ("Pa", "m", "N", "s", "1/s"):
            assert rows[path][1] == vocab[path], path
        elif path in vocab and vocab[path] == "–":
            assert rows[path][1] == "–", path
    # the units the vocabulary gives in its descriptions, as `.name` (unit)
    args = VOCABULARY.read_text().split("| `protocol_arguments` |", 1)[1].split("\n", 1)[0]
    described = dict(re.findall(r"`\.([a-z_]+)` \(([^)]+)\)", args))
    assert {"strain_rate", "confinement", "servo_vmax"} <= described.keys()
    for name, unit in described.items():
        path = f"protocol_arguments.{name}"
        if path in rows and unit in ("Pa", "1/s", "m/s"):
            assert rows[path][1] == unit, path
    runs = {r[0]: r[1] for r in page.tables["run"] if r}
    assert runs["gbmpp_version"] == res.summary["run"]["gbmpp_version"]
    key = {r[0]: r[1] for r in page.tables["key-figures"] if r}
    peak = key["peak stress σc (Brazilian: at the split)"]
    assert float(peak) == pytest.approx(res.summary["peak_stress_pa"] / 1e6, rel=1e-5)


def _chromium(path: Path) -> tuple[str, str]:
    out = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--enable-logging=stderr",
         "--v=0", "--virtual-time-budget=5000", "--dump-dom", path.as_uri()],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    return out.stdout, out.stderr


@pytest.mark.skipif(
    CHROMIUM is None, reason="no headless Chromium (Debian: chromium-headless-shell)"
)
def test_report_html_loads_in_headless_chromium(ucs_result, tmp_path):
    ucs_result.save(tmp_path)
    dom, log = _chromium(tmp_path / "report.html")
    assert 'data-images="loaded"' in dom
    assert ":CONSOLE" not in log, log
    page = Cells()
    page.feed(dom)
    shown = {r[0]: r[1] for r in page.tables["summary"] if r}
    main = {k: v for k, v in ucs_result.summary.items() if k not in ("run", "rock_parameters")}
    assert shown == {p: format_value(v) for p, v in flatten(main)}
    # the checks can fail: a page with a broken image and a script error is caught by both
    bad = tmp_path / "bad.html"
    bad.write_text(
        report_html(ucs_result, png=b"not a png").replace(
            "</body>", "<script>nope();</script></body>"
        )
    )
    dom, log = _chromium(bad)
    assert 'data-images="broken"' in dom and ":CONSOLE" in log
