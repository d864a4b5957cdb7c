"""``gbmpp rerun DIR --out NEW``: a test again from its own summary.json: the rock
(``rock_parameters``), the specimen (``genesis``, ``seed``, ``grain_seed``) and the protocol's
arguments (``protocol_arguments``). Genesis and the engine are deterministic for any thread
count, so on the same machine and packages the new summary equals the old one but for ``run``
and the wall time (tested); elsewhere see the README's determinism note."""

from __future__ import annotations

import inspect
import json
from pathlib import Path
from typing import Any

from gbmpp.genesis import Specimen, make_specimen
from gbmpp.protocols import protocol
from gbmpp.rocks import Rock

GENESIS_KEYS = ("shape", "width_m", "height_m", "grain_method")


def add_parser(sub: Any, thread_count: Any) -> None:
    p = sub.add_parser(
        "rerun", help="run a test again from its output directory's summary.json, into --out"
    )
    p.add_argument("dir", type=Path, help="the test's output directory (its summary.json)")
    p.add_argument("--out", type=Path, required=True, help="the new output directory")
    p.add_argument("--force", action="store_true", help="replace a result already in --out")
    p.add_argument("--threads", type=thread_count, default=None, help="OpenMP threads")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument(
        "--checkpoint-every", type=float, default=600.0, help="seconds between checkpoints"
    )


def read_inputs(folder: Path) -> dict[str, Any]:
    """The inputs of the test in `folder`: test, rock, seeds, genesis and protocol arguments
    (ValueError naming the file and what it lacks)."""
    path = folder / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{folder} is not a test's output: {path.name} is missing") from None
    except json.JSONDecodeError as err:
        raise ValueError(f"{path} is damaged: {err}") from None
    need = ("test", "rock_parameters", "seed", "grain_seed", "genesis", "protocol_arguments")
    missing = [k for k in need if not isinstance(summary, dict) or k not in summary]
    if missing:
        raise ValueError(
            f"{path} lacks {', '.join(missing)}: it was written by a gbmpp without run inputs "
            "(0.2.0 records them from f2edf84 on), so it cannot be rerun"
        )
    genesis = summary["genesis"]
    if not isinstance(genesis, dict) or any(k not in genesis for k in GENESIS_KEYS):
        raise ValueError(f"{path}: genesis must hold {', '.join(GENESIS_KEYS)}")
    return summary


def rebuild(summary: dict[str, Any], threads: int | None, progress: bool) -> Specimen:
    """The specimen of a summary (read_inputs), by genesis."""
    g = summary["genesis"]
    size = (
        {"diameter": g["width_m"]}
        if g["shape"] == "disc"
        else {"width": g["width_m"], "height": g["height_m"]}
    )
    return make_specimen(
        Rock.from_dict(summary["rock_parameters"], "summary.json rock_parameters"),
        shape=g["shape"],
        seed=summary["seed"],
        grain_seed=summary["grain_seed"],
        grain_method=g["grain_method"],
        threads=threads,
        progress=progress,
        **size,
    )


def protocol_kwargs(summary: dict[str, Any], progress: bool) -> dict[str, Any]:
    """The protocol call's keyword arguments: the recorded protocol arguments the test's
    function takes (the others, such as a biaxial test's derived speed cap, follow from these),
    and `progress`."""
    takes = inspect.signature(protocol(summary["test"]).run).parameters
    recorded = {k: v for k, v in summary["protocol_arguments"].items() if k in takes}
    return recorded | {"progress": progress}


def compare(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """The keys whose values differ between two summaries, but for those of the run itself."""
    skip = {"run", "wall_time_s"}
    return sorted(k for k in old.keys() | new.keys() if k not in skip and old.get(k) != new.get(k))
