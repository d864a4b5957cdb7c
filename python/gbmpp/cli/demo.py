"""``make demo``: the Lac du Bonnet granite UCS test with its report.

Builds a 50 × 100 mm LdB specimen (about 20,000 discs, 1,300 grains; the calibrated preset),
loads it between frictionless platens at the UCS defaults (gbmpp.protocols.ucs) to 80 % post-
peak, and writes out/demo/: the specimen picture, summary.json, results.h5, history.csv,
cracks.csv, report.png and vtk/."""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path
from typing import Any

from gbmpp import rocks
from gbmpp.analysis import PRIMARY, THRESHOLD_STRESSES, THRESHOLDS
from gbmpp.cli.args import positive, thread_count, whole
from gbmpp.genesis import DEFAULT_HEIGHT, DEFAULT_WIDTH, make_specimen
from gbmpp.protocols import ucs
from gbmpp.protocols.ucs import DEFAULT_STRAIN_RATE
from gbmpp.viz import plot_specimen

# --quick: a quarter of the area (about 5,000 discs, 11 mean grain sizes across), same discs
QUICK_WIDTH, QUICK_HEIGHT = 0.025, 0.05
# and twice the default rate, to stay under a minute and a half on 2 cores (half the steps; the
# rate ladder of bench/RESULTS.md puts 2/s's UCS ~2.5 % above 0.25/s's, so 4/s reads higher still)
QUICK_STRAIN_RATE = 2 * DEFAULT_STRAIN_RATE


def add_arguments(ap: argparse.ArgumentParser) -> None:
    """The demo's options (`gbmpp demo --help`)."""
    ap.add_argument("--rock", default="ldb-granite", help="preset name or rock .toml file")
    ap.add_argument(
        "--width", type=positive, default=DEFAULT_WIDTH, help="specimen width, m (default 0.05)"
    )
    ap.add_argument(
        "--height", type=positive, default=DEFAULT_HEIGHT, help="specimen height, m (default 0.1)"
    )
    ap.add_argument(
        "--quick",
        action="store_true",
        help=f"a {QUICK_WIDTH * 1e3:g} × {QUICK_HEIGHT * 1e3:g} mm specimen instead (about a "
        f"quarter of the discs, the same preset) at {QUICK_STRAIN_RATE:g}/s: a first look, not "
        "the calibrated figures",
    )
    ap.add_argument("--seed", type=whole, default=1, help="genesis seed (default 1)")
    ap.add_argument(
        "--strain-rate",
        type=positive,
        default=None,
        help=f"axial strain rate, 1/s (default {DEFAULT_STRAIN_RATE:g}; with --quick "
        f"{QUICK_STRAIN_RATE:g})",
    )
    ap.add_argument(
        "--threads",
        type=thread_count,
        default=None,
        help="OpenMP threads (default: the cores other gbmpp runs leave free)",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=None,
        help="output directory (default out/demo; with --quick out/demo-quick)",
    )
    ap.add_argument(
        "--force", action="store_true", help="replace a result already in --out (else refused)"
    )
    ap.add_argument("--quiet", action="store_true", help="no progress bars")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_arguments(ap)
    run(ap.parse_args(argv))


def default_out(quick: bool) -> Path:
    """Where the demo writes when --out is not given: the quick demo apart from the full one."""
    return Path("out/demo-quick" if quick else "out/demo")


def run(args: argparse.Namespace) -> None:
    """The demo with the options of add_arguments."""
    args.out = args.out or default_out(args.quick)
    width, height = (QUICK_WIDTH, QUICK_HEIGHT) if args.quick else (args.width, args.height)
    t0 = time.perf_counter()
    rock = rocks.get(args.rock)
    spec = make_specimen(
        rock,
        width=width,
        height=height,
        seed=args.seed,
        threads=args.threads,
        progress=not args.quiet,
    )
    t1 = time.perf_counter()
    args.out.mkdir(parents=True, exist_ok=True)
    plot_specimen(spec, args.out / "specimen.png")
    print(
        f"specimen: {spec.n_particles} discs, {spec.n_grains} grains, porosity "
        f"{spec.packing.porosity:.3f}, H = {spec.heterogeneity_index:.3f}, "
        f"d = {spec.mean_grain_size * 1e3:.2f} mm ({t1 - t0:.0f} s)"
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rate = args.strain_rate or (QUICK_STRAIN_RATE if args.quick else DEFAULT_STRAIN_RATE)
        res = ucs(spec, strain_rate=rate, progress=not args.quiet)
    res.save(args.out)
    t2 = time.perf_counter()
    s = res.summary
    print(f"UCS test ({s['steps']} steps, {t2 - t1:.0f} s):")
    _print_thresholds(s)
    print(
        f"  cracks             {s['cracks']:8d} ({s['cracks_parallel_bond']} in parallel bonds "
        f"(intragrain), {s['cracks_smooth_joint']} in smooth joints (grain boundaries); "
        f"{s['cracks_tension']} tension, {s['cracks_shear']} shear)"
    )
    for w in caught:
        print(f"  warning: {w.message}")
    print(
        f"wrote {args.out}/specimen.png, report.png, report.html, summary.json, results.h5, "
        f"history.csv, cracks.csv, vtk/ ({t2 - t0:.0f} s in all). LdB laboratory: "
        "UCS 200 ± 22 MPa, E 69 ± 6 GPa, ν 0.26 ± 0.06, σci/σc 0.39–0.47, σcd/σc 0.70–0.80 "
        "(the preset against them: docs/validation.md)."
    )


def _print_thresholds(s: dict[str, Any]) -> None:
    """The primary values (docs/thresholds.md), then every other reading under its name."""
    th, peak = s["thresholds"], s["peak_stress_pa"]

    def ratio(v: float) -> str:
        return f"{v / 1e6:8.1f} MPa = {v / peak:.2f} σc"

    print(f"  peak stress σc     {peak / 1e6:8.1f} MPa")
    print(
        f"  Young's modulus E  {s['youngs_modulus_pa'] / 1e9:8.1f} GPa (elastic window "
        f"{th['elastic_low'] / 1e6:.0f}–{th['elastic_high'] / 1e6:.0f} MPa; tangent at 50 % of "
        f"peak {th['E_tangent50'] / 1e9:.1f} GPa)"
    )
    print(
        f"  Poisson's ratio ν  {s['poisson_ratio']:8.3f} (elastic window; tangent at 50 % of "
        f"peak {th['nu_tangent50']:.3f})"
    )
    for name, symbol in (("crack_initiation", "σci"), ("crack_damage", "σcd")):
        print(f"  {symbol:18s} {ratio(s[name + '_pa'])} ({THRESHOLDS[PRIMARY[name]]})")
    print("  other readings:")
    for key in THRESHOLD_STRESSES:
        if key not in PRIMARY.values():
            print(f"    {key:20s} {ratio(th[key])} ({THRESHOLDS[key]})")


if __name__ == "__main__":
    main()
