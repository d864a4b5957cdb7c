"""What a result records about the run that made it (a summary's ``run``): the versions of gbmpp
(and the git commit its engine was built from) and of the packages that decide its numbers, the
platform, the thread count, the command line and the UTC time it finished. These differ between
runs of the same inputs, so comparisons of results leave ``run`` out, as they leave out the wall
time."""

from __future__ import annotations

import datetime
import importlib
import platform
import sys
from importlib import metadata
from typing import Any

from gbmpp._version import __version__

PACKAGES = ("numpy", "scipy", "matplotlib")  # the Python packages behind genesis and analysis


def cpu_name() -> str:
    """The CPU's model name (Linux: /proc/cpuinfo), else platform.processor() or the machine."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def numpy_simd() -> list[str]:
    """The SIMD dispatch targets numpy uses in this process (its baseline not counted; the ones
    NPY_DISABLE_CPU_FEATURES turned off left out). numpy keeps them in a private module, named
    numpy._core since 2.0 and numpy.core before: [] when neither is there."""
    for name in ("numpy._core._multiarray_umath", "numpy.core._multiarray_umath"):
        try:
            umath = importlib.import_module(name)
        except ImportError:
            continue
        features = getattr(umath, "__cpu_features__", {})
        return [f for f in getattr(umath, "__cpu_dispatch__", ()) if features.get(f)]
    return []


def run_record(threads: int, commit: str) -> dict[str, Any]:
    """The ``run`` entry of a summary; `threads`: the engine's OpenMP threads at the end (a
    run that shares the cores may have used other counts before; no result depends on it);
    `commit`: the git commit the engine was built from (gbmpp.engine.SOURCE_COMMIT)."""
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
        # what can change the last digits between machines with the same packages: the CPU,
        # numpy's SIMD dispatch on it, the C library's version (README, "Reproducibility")
        "cpu": cpu_name(),
        "numpy_simd": numpy_simd(),
        "libc": " ".join(platform.libc_ver()).strip(),
        "threads": int(threads),
        "argv": list(sys.argv),
        "finished_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
