"""Command-line entry point ``gbmpp``: ``ucs``, ``brazilian``, ``biaxial``, ``specimen``,
``resume``, ``rerun`` (gbmpp.cli.rerun), ``report``, ``demo``, ``rock`` (gbmpp.cli.rock),
``sweep``, ``calibrate`` (the last two in gbmpp.cli.studies).

Errors in arguments or rock files print one clear line and exit with status 2 (usage) or 1
(bad value, failed run); no traceback. A test checkpoints to OUT/checkpoint.h5 every
--checkpoint-every seconds; SIGINT or SIGTERM stops it at the next chunk with a final
checkpoint and the partial results (exit status 128 + signal), and ``gbmpp resume OUT``
continues it to the result an uninterrupted run gives.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from gbmpp import rocks
from gbmpp._version import __version__
from gbmpp.cli import demo, lock, rerun, rock, studies
from gbmpp.cli.args import (
    Parser,
    add_specimen_args,
    fraction,
    positive,
    thread_count,
    unit_interval,
)
from gbmpp.cli.watch import watch
from gbmpp.engine import SimulationError
from gbmpp.genesis import DEFAULT_DIAMETER, Specimen, make_specimen
from gbmpp.io import TestResult, load_specimen, save_specimen
from gbmpp.protocols import protocol, read_checkpoint, resume
from gbmpp.protocols.ucs import DEFAULT_DAMPING, DEFAULT_SAFETY, DEFAULT_STRAIN_RATE
from gbmpp.viz import plot_report, plot_specimen, write_report_html


def build_parser() -> argparse.ArgumentParser:
    """The `gbmpp` argument parser (every command, its flags and their defaults)."""
    ap = Parser(prog="gbmpp", description="grain-based model of brittle rock")
    ap.add_argument("--version", action="version", version=f"gbmpp {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=Parser)
    p = sub.add_parser("ucs", help="uniaxial compression test of a rectangular specimen")
    add_specimen_args(p, "rectangle")
    p.add_argument(
        "--strain-rate",
        type=positive,
        default=DEFAULT_STRAIN_RATE,
        help=f"axial strain rate, 1/s (default {DEFAULT_STRAIN_RATE:g}; lower is closer to "
        "quasi-static and slower in proportion)",
    )
    p.add_argument(
        "--stop",
        type=fraction,
        default=0.8,
        help="stop once the stress falls below this fraction of the peak",
    )
    p.add_argument(
        "--safety",
        type=fraction,
        default=DEFAULT_SAFETY,
        help=f"timestep safety factor (default {DEFAULT_SAFETY:g})",
    )
    p.add_argument(
        "--damping",
        type=unit_interval,
        default=DEFAULT_DAMPING,
        help=f"local damping while loading, in [0, 1) (default {DEFAULT_DAMPING:g})",
    )
    p.add_argument(
        "--density-scaling",
        action="store_true",
        help="give every disc the density that equalises its stability limit, the specimen's "
        "mass kept: fewer steps, changed inertia (docs/theory.md, 'Density scaling')",
    )
    p = sub.add_parser("brazilian", help="Brazilian test of a disc specimen")
    add_specimen_args(p, "disc")
    p.add_argument("--strain-rate", type=positive, default=0.5, help="axial strain rate, 1/s")
    p.add_argument(
        "--stop",
        type=fraction,
        default=0.8,
        help="stop when the stress falls below this fraction of the peak, after it",
    )
    p = sub.add_parser("biaxial", help="biaxial test with servo-controlled sides")
    add_specimen_args(p, "rectangle")
    p.add_argument(
        "--confinement", type=positive, required=True, help="σ3 in Pa (e.g. 10e6 for 10 MPa)"
    )
    p.add_argument("--strain-rate", type=positive, default=1.0, help="axial strain rate, 1/s")
    p.add_argument(
        "--stop",
        type=fraction,
        default=0.8,
        help="stop when the stress falls below this fraction of the peak, after it",
    )
    p = sub.add_parser(
        "specimen",
        help="build a specimen; write specimen.h5 (for --specimen), its picture and summary",
    )
    add_specimen_args(p, "rectangle", test=False)
    p.add_argument(
        "--shape", choices=("rectangle", "disc"), default="rectangle", help="specimen outline"
    )
    p.add_argument(
        "--diameter",
        type=positive,
        default=DEFAULT_DIAMETER,
        help="disc diameter, m (disc shape)",
    )
    p = sub.add_parser("resume", help="continue an interrupted test from OUT/checkpoint.h5")
    p.add_argument("dir", type=Path, help="the test's output directory")
    p.add_argument("--threads", type=thread_count, default=None, help="OpenMP threads")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument(
        "--checkpoint-every", type=positive, default=600.0, help="seconds between checkpoints"
    )
    p = sub.add_parser(
        "report", help="re-draw report.png and report.html from a test's output directory"
    )
    p.add_argument("dir", type=Path, help="the test's output directory")
    demo.add_arguments(sub.add_parser("demo", help="the LdB granite UCS test (make demo)"))
    studies.add_parsers(sub, thread_count)
    rerun.add_parser(sub, thread_count)
    rock.add_parser(sub)
    return ap


def _make_specimen(args: argparse.Namespace) -> Specimen:
    if getattr(args, "specimen", None) is not None:
        _claim_output(args.out, args.force, args.command)
        return load_specimen(args.specimen, threads=args.threads)
    rock = rocks.get(args.rock)  # a bad rock is refused before the folder is touched
    _claim_output(args.out, args.force, args.command)
    disc = getattr(args, "shape", "disc" if hasattr(args, "diameter") else "rectangle")
    shape = (
        {"shape": "disc", "diameter": args.diameter}
        if disc == "disc"
        else {"width": args.width, "height": args.height}
    )
    return make_specimen(
        rock,
        seed=args.seed,
        grain_method=args.grains,
        threads=args.threads,
        progress=not args.quiet,
        **shape,
    )


# what a finished or interrupted run leaves in its folder, by command
RESULT_FILES = {"specimen": ("specimen.h5",), "test": ("summary.json", "checkpoint.h5")}


def _claim_output(out: Path, force: bool, command: str) -> None:
    """Before any work: refuse a folder that holds a result of this kind unless `force`, one
    another process writes to, and one that cannot be written (taking the lock writes a file
    there: the OSError names it)."""
    kind = "specimen" if command == "specimen" else "test"
    held = [name for name in RESULT_FILES[kind] if (out / name).exists()]
    if held and not force:
        hint = " or `gbmpp resume` it" if "checkpoint.h5" in held else ""
        raise ValueError(
            f"{out} already holds a result ({', '.join(held)}): give --force to replace it, "
            f"another --out{hint}"
        )
    out.mkdir(parents=True, exist_ok=True)
    lock.take(out)  # held until the run ends (_run releases it)


def _run(args: argparse.Namespace) -> int:
    if args.command in studies.COMMANDS:
        return studies.run(args)
    if args.command == "rock":
        return rock.run(args)
    if args.command == "demo":
        args.out = args.out or demo.default_out(args.quick)
        _claim_output(args.out, args.force, "demo")
        try:
            demo.run(args)
        finally:
            lock.release(args.out)
        return 0
    if args.command == "rerun":
        return _rerun(args)
    if args.command == "report":
        res = TestResult.load(args.dir)
        png = plot_report(res, args.dir / "report.png")
        print(png)
        print(write_report_html(res, args.dir / "report.html", png.read_bytes()))
        return 0
    if args.command == "resume":
        state = read_checkpoint(args.dir / "checkpoint.h5", threads=args.threads)
        lock.take(args.dir)
        try:
            return watch(
                lambda c: resume(state, control=c, progress=not args.quiet),
                args.dir,
                args.checkpoint_every,
                "resume",
            )
        finally:
            lock.release(args.dir)
    try:
        return _test_or_specimen(args)
    finally:
        lock.release(args.out)


def _rerun(args: argparse.Namespace) -> int:
    old = rerun.read_inputs(args.dir)  # refused before the new folder is touched
    _claim_output(args.out, args.force, "rerun")
    try:
        spec = rerun.rebuild(old, args.threads, not args.quiet)
        kw = rerun.protocol_kwargs(old, progress=not args.quiet)
        run = protocol(old["test"]).run
        status = watch(
            lambda c: run(spec, control=c, **kw), args.out, args.checkpoint_every, old["test"]
        )
    finally:
        lock.release(args.out)
    if status == 0:
        new = json.loads((args.out / "summary.json").read_text())
        differ = rerun.compare(old, new)
        print(
            f"the same results as {args.dir}"
            if not differ
            else f"differs from {args.dir} in: {', '.join(differ)}"
        )
    return status


def _test_or_specimen(args: argparse.Namespace) -> int:
    spec = _make_specimen(args)
    if args.command == "specimen":
        save_specimen(spec, args.out / "specimen.h5")
        plot_specimen(spec, args.out / "specimen.png")
        (args.out / "specimen.json").write_text(
            json.dumps(spec.summary(), indent=2, default=float) + "\n"
        )
        print(
            f"{spec.n_particles} discs, {spec.n_grains} grains, H = "
            f"{spec.heterogeneity_index:.3f}; wrote {args.out}/specimen.h5, specimen.png, "
            "specimen.json"
        )
        return 0
    kw = {
        "strain_rate": args.strain_rate,
        "stop_fraction": args.stop,
        "progress": not args.quiet,
        "snapshots": args.vtk_strains,
    }
    if args.command == "ucs":
        kw |= {
            "safety": args.safety,
            "damping": args.damping,
            "density_scaling": args.density_scaling,
        }
    if args.command == "biaxial":
        kw |= {"confinement": args.confinement}
    run = protocol(args.command).run
    return watch(
        lambda c: run(spec, control=c, **kw), args.out, args.checkpoint_every, args.command
    )


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return _run(args)
    except (ValueError, OSError) as err:
        print(f"gbmpp {args.command}: error: {err}", file=sys.stderr)
        return 1
    except SimulationError as err:
        print(f"gbmpp {args.command}: the run failed: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # a second Ctrl-C, or one during genesis: stop at once
        print(
            f"gbmpp {args.command}: interrupted (the last periodic checkpoint, if any, is intact)",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
