"""Genesis and step cost against N: the Lac du Bonnet preset's 1:2 specimen at the preset's disc
size, scaled in area from about 10³ to 10⁶ discs (the grains keep their size, so the grain count
grows with N too).

Each size runs in a fresh process, so its memory is its own. Reported per size: the wall time
of each genesis stage (Specimen.timings), the packing steps, the packing's ns per particle-step,
the resident memory the specimen keeps and the genesis's peak (both per disc, above the
process's start), then the bonded specimen's step (no walls: the lab tests' step less its
platens) in ns per particle-step over about --step-seconds. Measures, never asserts.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import subprocess
import sys
import time
from pathlib import Path

from gbmpp import rocks
from gbmpp.genesis.specimen import GENESIS_STAGES, make_specimen

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import calibrated_run, header  # noqa: E402  (a sibling script, not a package)

# the preset's 50 × 100 mm specimen holds this many discs (bench/RESULTS.md, "Specimen genesis")
REFERENCE_DISCS = 20_301
REFERENCE_WIDTH = 0.05  # m


def resident_bytes(field: str) -> int:
    """VmRSS (now) or VmHWM (peak) of this process, bytes (Linux)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1]) * 1024
    raise RuntimeError(f"no {field} in /proc/self/status")


def one_size(n: int, seed: int, threads: int | None, stiffness: float | None, secs: float) -> dict:
    rock = rocks.ldb_granite()
    if stiffness is not None:
        rock = dataclasses.replace(rock, packing_stiffness=stiffness)
    d_max = max(m.grain_size.d_max for m in rock.minerals)
    # the area for n discs at the reference's density, and at least genesis's 3 largest grains
    width = max(REFERENCE_WIDTH * math.sqrt(n / REFERENCE_DISCS), 3 * d_max)
    before = resident_bytes("VmRSS")
    Path("/proc/self/clear_refs").write_text("5")  # VmHWM back to VmRSS: the genesis's own peak
    t0 = time.perf_counter()
    spec = make_specimen(rock, width=width, height=2 * width, seed=seed, threads=threads)
    genesis = time.perf_counter() - t0
    after, peak = resident_bytes("VmRSS"), resident_bytes("VmHWM")
    discs = spec.n_particles
    sim = spec.sim
    relaxation_steps = sim.step  # the specimen's engine has run only its relaxation
    steps, step_s = calibrated_run(sim, 20, secs)
    return {
        "requested": n,
        "discs": discs,
        "grains": spec.n_grains,
        "width_m": round(width, 5),
        "bonds": spec.n_bonds,
        "joints": spec.n_joints,
        "packing_steps": spec.packing.steps,
        "grain_packing_steps": spec.grains.stats["grain_packing_steps"],
        "relaxation_steps": relaxation_steps,
        "genesis_s": round(genesis, 2),
        "stages_s": {k: round(spec.timings[k], 3) for k in GENESIS_STAGES},
        "packing_ns_per_particle_step": round(
            1e9 * spec.timings["fine packing"] / (discs * spec.packing.steps), 1
        ),
        # resident growth per disc: the specimen kept, and the genesis's peak above the start
        "kept_bytes_per_disc": round((after - before) / discs),
        "peak_bytes_per_disc": round((peak - before) / discs),
        "steps_timed": steps,
        "step_ns_per_particle_step": round(1e9 * step_s / (steps * discs), 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1_000, 10_000, 100_000])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--packing-stiffness", type=float, default=None)
    ap.add_argument("--step-seconds", type=float, default=5.0, help="of timed steps per size")
    ap.add_argument("--one", type=int, default=None, help=argparse.SUPPRESS)  # the child's size
    args = ap.parse_args()
    if args.one is not None:
        print(
            json.dumps(
                one_size(
                    args.one, args.seed, args.threads, args.packing_stiffness, args.step_seconds
                )
            )
        )
        return
    print(header())
    for n in args.sizes:
        cmd = [sys.executable, __file__, "--one", str(n), "--seed", str(args.seed)]
        cmd += ["--step-seconds", str(args.step_seconds)]
        if args.threads is not None:
            cmd += ["--threads", str(args.threads)]
        if args.packing_stiffness is not None:
            cmd += ["--packing-stiffness", str(args.packing_stiffness)]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        print(out.strip().splitlines()[-1], flush=True)


if __name__ == "__main__":
    main()
