"""The fine packing alone at about N discs, with the stress stage's relaxation budget per radius
reduction set to max(4,000, --per-width × W/d̄) steps (W the box's smaller side, d̄ the mean
disc diameter; --per-width 0 keeps the package's 4,000). The Lac du Bonnet preset's 1:2 box at
its disc size, scaled in area as bench/bench_scaling.py scales it, from the same draws as
make_specimen's for --seed. Prints each wall-stress reading of the stress stage as it is taken
(flushed, so a run stopped early keeps them), then the packing's steps, wall time, stress,
porosity, contacts and floaters per disc. Measures, never asserts: an experiment on the budget
before it is changed in gbmpp.genesis.packing (bench/RESULTS.md has the plan).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from gbmpp import rocks
from gbmpp.genesis import packing, specimen
from gbmpp.genesis.packing import pack_box

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_scaling import REFERENCE_DISCS, REFERENCE_WIDTH  # noqa: E402  (a sibling script)
from bench_step import header  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--discs", type=int, default=1_000_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--packing-stiffness", type=float, default=0.004)
    ap.add_argument("--per-width", type=float, default=16.0, help="steps per W/d̄; 0: package's")
    args = ap.parse_args()
    print(header(), flush=True)
    rock = dataclasses.replace(rocks.ldb_granite(), packing_stiffness=args.packing_stiffness)
    d_max = max(m.grain_size.d_max for m in rock.minerals)
    width = max(REFERENCE_WIDTH * math.sqrt(args.discs / REFERENCE_DISCS), 3 * d_max)
    outline = specimen.Outline.rectangle(width, 2 * width)
    radii, inputs, _ = specimen._draws(rock, outline, args.seed)
    widths = width / (2 * float(np.mean(radii)))  # W/d̄, the smaller side in mean diameters
    budget = packing.STRESS_RELAX_STEPS
    if args.per_width > 0:
        budget = max(packing.STRESS_RELAX_STEPS, int(round(args.per_width * widths)))
    packing.STRESS_RELAX_STEPS = budget  # read by pack_vessel at each reduction
    t0 = time.perf_counter()
    read = packing._wall_stress

    def logged(sim, vessel):  # type: ignore[no-untyped-def]
        s = read(sim, vessel)
        line = {"t_s": round(time.perf_counter() - t0, 1), "step": sim.step, "stress_pa": s}
        print(json.dumps(line), flush=True)
        return s

    packing._wall_stress = logged
    p = pack_box(width, 2 * width, radii, **inputs, threads=args.threads)
    wall = time.perf_counter() - t0
    solid = float(np.sum(np.pi * p.radii**2))
    row = {
        "discs": len(p.radii),
        "width_m": round(width, 5),
        "width_in_diameters": round(widths, 1),
        "budget_steps": budget,
        "steps": p.steps,
        "stage_steps": p.stage_steps,
        "wall_s": round(wall, 1),
        "stress_over_sigma0": [round(s / rock.isotropic_stress, 4) for s in p.stress],
        "porosity": round(1 - solid / (p.width * p.height), 5),
        "contacts_per_disc": round(p.mean_contacts, 4),
        "floaters_per_disc": round(p.n_floaters / len(p.radii), 5),
    }
    print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
