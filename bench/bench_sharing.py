"""Two default runs side by side (issue 20, "sharing the cores"): `gbmpp ucs` on one specimen
file, alone and then two copies started together, with the thread count fixed at every core
(`--threads N`: gbmpp's default before core sharing) and at the default (no `--threads`: the
cores other gbmpp runs leave free, gbmpp.engine.sharing). Measures, never asserts: the figures
go into bench/RESULTS.md. Every run must give the same peak (the engine's results do not depend
on the thread count); a difference is printed as a failure.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_step import header

GBMPP = [sys.executable, "-m", "gbmpp"]
POLICY_VARS = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_NUM_THREADS")


def env() -> dict[str, str]:
    """The environment of a default run: no OpenMP policy or thread variables."""
    return {k: v for k, v in os.environ.items() if k not in POLICY_VARS}


def ucs_runs(specimen: Path, outs: list[Path], threads: int | None) -> list[tuple[float, float]]:
    """Start one `gbmpp ucs` per folder of `outs` together; (wall s, peak Pa) of each."""
    extra = [] if threads is None else ["--threads", str(threads)]
    procs = []
    for out in outs:
        cmd = [*GBMPP, "ucs", "--specimen", str(specimen), "--out", str(out), "--force", "--quiet"]
        procs.append((time.perf_counter(), subprocess.Popen([*cmd, *extra], env=env())))
    rows = []
    for t0, p in procs:
        if p.wait() != 0:
            raise SystemExit(f"gbmpp ucs failed ({p.returncode})")
        rows.append(time.perf_counter() - t0)
    peaks = [json.loads((o / "summary.json").read_text())["peak_stress_pa"] for o in outs]
    return list(zip(rows, peaks, strict=True))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.025)
    ap.add_argument("--height", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--work", type=Path, default=None, help="folder for the runs (default: tmp)")
    ap.add_argument("--shared-only", action="store_true", help="skip the fixed-count runs")
    args = ap.parse_args()
    cores = len(os.sched_getaffinity(0))
    print(header(f"cores {cores}"))
    work = args.work or Path(tempfile.mkdtemp(prefix="bench-sharing-"))
    specimen = work / "specimen.h5"
    if not specimen.exists():
        geometry = ["--width", str(args.width), "--height", str(args.height)]
        cmd = [*GBMPP, "specimen", *geometry, "--seed", str(args.seed), "--out", str(work)]
        subprocess.run([*cmd, "--force", "--quiet"], env=env(), check=True)
    peaks = set()
    modes = [("fixed, every core", cores), ("default (shared)", None)]
    for name, threads in modes[1:] if args.shared_only else modes:
        ((alone, peak),) = ucs_runs(specimen, [work / "alone"], threads)
        peaks.add(peak)
        print(f"mode={name!r} copies=1 wall_s={alone:.1f} peak_MPa={peak / 1e6:.3f}")
        for k, (wall, peak) in enumerate(ucs_runs(specimen, [work / "a", work / "b"], threads)):
            peaks.add(peak)
            print(
                f"mode={name!r} copies=2 copy={k} wall_s={wall:.1f} "
                f"over_alone={wall / alone:.2f} peak_MPa={peak / 1e6:.3f}"
            )
    if len(peaks) != 1:
        print(f"FAILURE: the runs gave different peaks: {sorted(peaks)}")


if __name__ == "__main__":
    main()
