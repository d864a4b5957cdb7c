"""Argument types and shared options of the ``gbmpp`` commands: each type refuses a bad value
with a message naming it (argparse then exits with status 2)."""

from __future__ import annotations

import argparse
from pathlib import Path

from gbmpp.engine import MAX_THREADS
from gbmpp.genesis import DEFAULT_DIAMETER, DEFAULT_HEIGHT, DEFAULT_WIDTH


class DefaultsFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Each option's default after its help, but where the default means "not given"."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.default in (None, False) or "default" in text:
            return action.help
        return super()._get_help_string(action)


class Parser(argparse.ArgumentParser):
    """The gbmpp parsers: defaults shown in --help."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        kwargs.setdefault("formatter_class", DefaultsFormatter)
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]


def number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def positive(text: str) -> float:
    value = number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must be > 0")
    return value


def fraction(text: str) -> float:
    value = positive(text)
    if value > 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must lie in (0, 1]")
    return value


def unit_interval(text: str) -> float:
    value = number(text)
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must lie in [0, 1)")
    return value


def thread_count(text: str) -> int:
    value = whole(text)
    if not 1 <= value <= MAX_THREADS:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not allowed: it must lie in [1, {MAX_THREADS}]"
        )
    return value


def whole(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must be >= 0")
    return value


def strain_list(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a comma-separated list of strains"
        ) from None
    if any(not 0 <= v < 1 for v in values):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: strains lie in [0, 1)")
    return values


def add_specimen_args(p: argparse.ArgumentParser, shape: str, test: bool = True) -> None:
    p.add_argument(
        "--rock", default="ldb-granite", help="preset name (ldb-granite) or a rock .toml file"
    )
    if shape == "rectangle":
        p.add_argument("--width", type=positive, default=DEFAULT_WIDTH, help="specimen width, m")
        p.add_argument("--height", type=positive, default=DEFAULT_HEIGHT, help="specimen height, m")
    else:
        p.add_argument(
            "--diameter", type=positive, default=DEFAULT_DIAMETER, help="disc diameter, m"
        )
    p.add_argument(
        "--seed", type=whole, default=1, help="genesis seed: the same seed, the same specimen"
    )
    p.add_argument(
        "--grains",
        choices=("voids", "laguerre"),
        default="voids",
        help="grain polygons: voids of the grain packing (Potyondy) or Laguerre",
    )
    p.add_argument(
        "--threads",
        type=thread_count,
        default=None,
        help="OpenMP threads (default: the cores other gbmpp runs leave free)",
    )
    p.add_argument("--out", type=Path, default=Path("out"), help="output directory")
    p.add_argument(
        "--force", action="store_true", help="replace a result already in --out (else refused)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    if not test:
        return
    p.add_argument(
        "--specimen",
        type=Path,
        default=None,
        help="a specimen.h5 written by `gbmpp specimen` (skips the genesis; the "
        "rock and size options are then ignored)",
    )
    p.add_argument(
        "--vtk-strains",
        type=strain_list,
        default=(),
        help="axial strains for VTK snapshots, e.g. 0.001,0.002 (the end is always written)",
    )
    p.add_argument(
        "--checkpoint-every",
        type=positive,
        default=600.0,
        help="seconds between checkpoints to OUT/checkpoint.h5",
    )
