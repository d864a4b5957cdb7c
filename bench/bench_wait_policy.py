"""OpenMP wait policy: bench_step.py's scenes under each policy, alone on the machine and with a
second copy beside it (two gbmpp processes on the same cores, each with all of them: issue 20's
"two runs at once crawl"). Measures, never asserts: the figures go into bench/RESULTS.md.

Policies, each set explicitly (gbmpp sets its own default only when neither variable is set):
libgomp's own default, GOMP_SPINCOUNT=300000 (idle threads spin up to 300,000 iterations for the
next parallel region, then sleep), OMP_WAIT_POLICY=PASSIVE (they sleep at once) and
GOMP_SPINCOUNT=100000 (a shorter spin).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

import gbmpp
from bench_step import header

STEP = Path(__file__).with_name("bench_step.py")
POLICIES = {
    "libgomp default": {"GOMP_SPINCOUNT": "300000"},
    "passive": {"OMP_WAIT_POLICY": "PASSIVE"},
    "spin 100k": {"GOMP_SPINCOUNT": "100000"},
}
PATTERN = re.compile(r"^(\w+) N=(\d+) threads=(\d) .* particle-steps/s=([\d.]+) M", re.M)


def run_copies(env: dict[str, str], copies: int, argv: list[str]) -> list[str]:
    """`copies` bench_step.py processes at once; their outputs."""
    policy_vars = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")
    full = {k: v for k, v in os.environ.items() if k not in policy_vars} | env
    cmd = [sys.executable, str(STEP), *argv]
    procs = [
        subprocess.Popen(cmd, env=full, stdout=subprocess.PIPE, text=True) for _ in range(copies)
    ]
    return [p.communicate()[0] for p in procs]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    print(header(f"openmp {gbmpp.has_openmp}"))
    argv = ["--nx", str(args.nx), "--ny", str(args.nx), "--steps", str(args.steps)]
    for name, env in POLICIES.items():
        for copies in (1, 2):
            for k, out in enumerate(run_copies(env, copies, argv)):
                for scene, n, threads, rate in PATTERN.findall(out):
                    print(
                        f"policy={name!r} copies={copies} copy={k} {scene} N={n} "
                        f"threads={threads} particle-steps/s={rate} M"
                    )


if __name__ == "__main__":
    main()
