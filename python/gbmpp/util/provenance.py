"""What a result records about the run that made it (a summary's ``run``): the versions of gbmpp
(and the git commit its engine was built from) and of the packages that decide its numbers, the
platform, the thread count, the command line and the UTC time it finished. These differ between
runs of the same inputs, so comparisons of results leave ``run`` out, as they leave out the wall
time."""

from __future__ import annotations

import datetime
import platform
import sys
from importlib import metadata
from typing import Any

from gbmpp._version import __version__

PACKAGES = ("numpy", "scipy", "matplotlib")  # the Python packages behind genesis and analysis


def run_record(threads: int, commit: str) -> dict[str, Any]:
    """The ``run`` entry of a summary; `threads`: the engine's OpenMP threads; `commit`: the git
    commit the engine was built from (gbmpp.engine.SOURCE_COMMIT)."""
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return {
        "gbmpp_version": __version__,
        "commit": commit,
        "python": platform.python_version(),
        "packages": versions,
        "platform": platform.platform(),
        "machine": platform.machine(),
        "threads": int(threads),
        "argv": list(sys.argv),
        "finished_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
