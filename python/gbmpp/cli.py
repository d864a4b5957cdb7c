"""Command-line entry point ``gbmpp``: ``ucs``, ``brazilian``, ``biaxial``, ``specimen``,
``resume``, ``report``, ``demo``, ``sweep``, ``calibrate`` (the last two in gbmpp.cli_studies).

Errors in arguments or rock files print one clear line and exit with status 2 (usage) or 1
(bad value, failed run); no traceback. A test checkpoints to OUT/checkpoint.h5 every
--checkpoint-every seconds; SIGINT or SIGTERM stops it at the next chunk with a final
checkpoint and the partial results (exit status 128 + signal), and ``gbmpp resume OUT``
continues it to the result an uninterrupted run gives.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import gbmpp


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _positive(text: str) -> float:
    value = _float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must be > 0")
    return value


def _fraction(text: str) -> float:
    value = _positive(text)
    if value > 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must lie in (0, 1]")
    return value


def _unit(text: str) -> float:
    value = _float(text)
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must lie in [0, 1)")
    return value


def _threads(text: str) -> int:
    from gbmpp.simulation import MAX_THREADS

    value = _seed(text)
    if not 1 <= value <= MAX_THREADS:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must lie in "
                                         f"[1, {MAX_THREADS}]")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must be >= 0")
    return value


def _strains(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of strains"
                                         ) from None
    if any(not 0 <= v < 1 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: strains lie in [0, 1)")
    return values


def _specimen_args(p: argparse.ArgumentParser, shape: str, test: bool = True) -> None:
    p.add_argument("--rock", default="ldb-granite",
                   help="preset name (ldb-granite) or a rock .toml file")
    if shape == "rectangle":
        p.add_argument("--width", type=_positive, default=0.05, help="m (default 0.05)")
        p.add_argument("--height", type=_positive, default=0.10, help="m (default 0.10)")
    else:
        p.add_argument("--diameter", type=_positive, default=0.05, help="m (default 0.05)")
    p.add_argument("--seed", type=_seed, default=1)
    p.add_argument("--grains", choices=("voids", "laguerre"), default="voids",
                   help="grain polygons: voids of the grain packing (Potyondy) or Laguerre")
    p.add_argument("--threads", type=_threads, default=None,
                   help="OpenMP threads (default: all)")
    p.add_argument("--out", type=Path, default=Path("out"), help="output directory")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    if not test:
        return
    p.add_argument("--specimen", type=Path, default=None,
                   help="a specimen.h5 written by `gbmpp specimen` (skips the genesis; the "
                        "rock and size options are then ignored)")
    p.add_argument("--vtk-strains", type=_strains, default=(),
                   help="axial strains for VTK snapshots, e.g. 0.001,0.002 (the end is always "
                        "written)")
    p.add_argument("--checkpoint-every", type=_positive, default=600.0,
                   help="seconds between checkpoints to OUT/checkpoint.h5 (default 600)")


def build_parser() -> argparse.ArgumentParser:
    """The `gbmpp` argument parser (every command, its flags and their defaults)."""
    ap = argparse.ArgumentParser(prog="gbmpp", description="grain-based model of brittle rock")
    ap.add_argument("--version", action="version", version=f"gbmpp {gbmpp.__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("ucs", help="uniaxial compression test of a rectangular specimen")
    _specimen_args(p, "rectangle")
    from gbmpp.protocols.ucs import DEFAULT_DAMPING, DEFAULT_SAFETY, DEFAULT_STRAIN_RATE

    p.add_argument("--strain-rate", type=_positive, default=DEFAULT_STRAIN_RATE,
                   help=f"1/s (default {DEFAULT_STRAIN_RATE:g}; halving it moves the LdB "
                        "preset's UCS by 4.2 %%, bench/RESULTS.md)")
    p.add_argument("--stop", type=_fraction, default=0.8,
                   help="stop once the stress falls below this fraction of the peak")
    p.add_argument("--safety", type=_fraction, default=DEFAULT_SAFETY,
                   help=f"timestep safety factor (default {DEFAULT_SAFETY:g})")
    p.add_argument("--damping", type=_unit, default=DEFAULT_DAMPING,
                   help=f"local damping while loading, in [0, 1) (default {DEFAULT_DAMPING:g})")
    p = sub.add_parser("brazilian", help="Brazilian test of a disc specimen")
    _specimen_args(p, "disc")
    p.add_argument("--strain-rate", type=_positive, default=0.5, help="1/s (default 0.5)")
    p.add_argument("--stop", type=_fraction, default=0.8)
    p = sub.add_parser("biaxial", help="biaxial test with servo-controlled sides")
    _specimen_args(p, "rectangle")
    p.add_argument("--confinement", type=_positive, required=True,
                   help="σ3 in Pa (e.g. 10e6 for 10 MPa)")
    p.add_argument("--strain-rate", type=_positive, default=1.0, help="1/s (default 1)")
    p.add_argument("--stop", type=_fraction, default=0.8)
    p = sub.add_parser("specimen", help="build a specimen; write specimen.h5 (for --specimen), "
                                        "its picture and summary")
    _specimen_args(p, "rectangle", test=False)
    p.add_argument("--shape", choices=("rectangle", "disc"), default="rectangle")
    p.add_argument("--diameter", type=_positive, default=0.05, help="m, disc shape (0.05)")
    p = sub.add_parser("resume", help="continue an interrupted test from OUT/checkpoint.h5")
    p.add_argument("dir", type=Path, help="the test's output directory")
    p.add_argument("--threads", type=_threads, default=None, help="OpenMP threads")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument("--checkpoint-every", type=_positive, default=600.0)
    p = sub.add_parser("report", help="re-draw report.png from a test's output directory")
    p.add_argument("dir", type=Path)
    sub.add_parser("demo", help="the LdB granite UCS test (make demo)")
    from gbmpp import cli_studies

    cli_studies.add_parsers(sub, _threads)
    return ap


def _make_specimen(args: argparse.Namespace) -> gbmpp.Specimen:
    if getattr(args, "specimen", None) is not None:
        from gbmpp.checkpoint import load_specimen

        return load_specimen(args.specimen, threads=args.threads)
    rock = gbmpp.rocks.get(args.rock)
    disc = getattr(args, "shape", "disc" if hasattr(args, "diameter") else "rectangle")
    shape = {"shape": "disc", "diameter": args.diameter} if disc == "disc" else {
        "width": args.width, "height": args.height}
    return gbmpp.make_specimen(rock, seed=args.seed, grain_method=args.grains,
                               threads=args.threads, progress=not args.quiet, **shape)


@contextmanager
def _stop_on_signals(request: Callable[[int], None]) -> Iterator[None]:
    """SIGINT and SIGTERM ask the test to stop at its next chunk (a consistent state for the
    checkpoint); a second signal stops at once."""
    asked: list[int] = []

    def handler(signum: int, _frame: object) -> None:
        if asked:
            raise KeyboardInterrupt
        asked.append(signum)
        request(signum)

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _report_line(res: object, out: Path) -> str:
    s = res.summary
    files = f"wrote {out}/summary.json, history.csv, cracks.csv, report.png"
    if s["test"] == "brazilian":
        return (f"BTS {s['tensile_strength_pa'] / 1e6:.2f} MPa, {s['cracks']['total']} cracks; "
                f"{files}")

    def mpa(key: str) -> str:
        v = s[key]
        return "n/a" if v is None or v != v else f"{v / 1e6:.1f} MPa"

    return (f"{s['test']}: peak {mpa('peak_stress_pa')}, "
            f"E {s['youngs_modulus_pa'] / 1e9:.1f} GPa, "
            f"nu {s['poisson_ratio']:.3f}, sigma_ci {mpa('crack_initiation_pa')}, "
            f"sigma_cd {mpa('crack_damage_pa')}, {s['cracks']['total']} cracks; {files}")


def _watch(run: Callable[[object], object], out: Path, every_s: float, command: str) -> int:
    """Run a test under checkpointing and signal handling; save its results (or, when stopped,
    the partial ones) to `out`."""
    from gbmpp.protocols import Control, Interrupted, partial_result

    ckpt = out / "checkpoint.h5"
    if command != "resume":
        ckpt.unlink(missing_ok=True)  # an earlier test's: never resume the wrong one
    control = Control(checkpoint=ckpt, every_s=every_s)

    def keep(state: object, reason: str) -> str:
        """Save the partial results; never let that hide the stop or the failure."""
        try:
            res = partial_result(state, reason)
            res.save(out, report=len(res.history["step"]) >= 5)
            return f"partial results in {out}"
        except (ValueError, OSError) as err:
            return f"the partial results could not be written ({err})"

    with warnings.catch_warnings(record=True) as caught, _stop_on_signals(control.request_stop):
        warnings.simplefilter("always")
        try:
            res = run(control)
        except gbmpp.SimulationError as err:
            if getattr(err, "state", None) is not None:  # keep what the run had computed
                print(f"gbmpp {command}: {keep(err.state, 'failed')}", file=sys.stderr)
            raise
        except Interrupted as stop:
            kept = keep(stop.state, "interrupted")
            print(f"gbmpp {command}: stopped by signal {stop.signum}: checkpoint in {ckpt}, "
                  f"{kept}; continue with: gbmpp resume {out}", file=sys.stderr)
            return 128 + stop.signum
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    res.save(out)
    ckpt.unlink(missing_ok=True)  # the test is complete: its checkpoint is stale
    print(_report_line(res, out))
    return 0


def _run(args: argparse.Namespace) -> int:
    from gbmpp import cli_studies

    if args.command in cli_studies.COMMANDS:
        return cli_studies.run(args)
    if args.command == "demo":
        from gbmpp import demo

        demo.main([])
        return 0
    if args.command == "report":
        from gbmpp.report import plot_report
        from gbmpp.results import TestResult

        res = TestResult.load(args.dir)
        print(plot_report(res, args.dir / "report.png"))
        return 0
    if args.command == "resume":
        from gbmpp.checkpoint import read_checkpoint
        from gbmpp.protocols import resume

        state = read_checkpoint(args.dir / "checkpoint.h5", threads=args.threads)
        return _watch(lambda c: resume(state, control=c, progress=not args.quiet), args.dir,
                      args.checkpoint_every, "resume")
    spec = _make_specimen(args)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.command == "specimen":
        from gbmpp.checkpoint import save_specimen

        save_specimen(spec, args.out / "specimen.h5")
        spec.picture(args.out / "specimen.png")
        (args.out / "specimen.json").write_text(json.dumps(spec.summary(), indent=2,
                                                           default=float) + "\n")
        print(f"{spec.n_particles} discs, {spec.n_grains} grains, H = "
              f"{spec.heterogeneity_index:.3f}; wrote {args.out}/specimen.h5, specimen.png, "
              "specimen.json")
        return 0
    from gbmpp.protocols import biaxial, brazilian, ucs

    kw = {"strain_rate": args.strain_rate, "stop_fraction": args.stop,
          "progress": not args.quiet, "snapshots": args.vtk_strains}
    tests = {"ucs": lambda c: ucs(spec, control=c, safety=args.safety, damping=args.damping,
                                  **kw),
             "brazilian": lambda c: brazilian(spec, control=c, **kw),
             "biaxial": lambda c: biaxial(spec, args.confinement, control=c, **kw)}
    return _watch(tests[args.command], args.out, args.checkpoint_every, args.command)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return _run(args)
    except (ValueError, OSError) as err:
        print(f"gbmpp {args.command}: error: {err}", file=sys.stderr)
        return 1
    except gbmpp.SimulationError as err:
        print(f"gbmpp {args.command}: the run failed: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # a second Ctrl-C, or one during genesis: stop at once
        print(f"gbmpp {args.command}: interrupted (the last periodic checkpoint, if any, is "
              "intact)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
