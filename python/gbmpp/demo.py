"""``make demo``: the most complete end-to-end job gbmpp has today.

A loose granular packing of ~1,700 polydisperse discs (radii 0.4–0.66 mm, linear contacts with
friction 0.5) in a box is compressed between two platens: side walls fixed, the top platen driven
down at constant speed. It prints the axial and lateral stress against the axial strain (the
loose packing densifies and the lateral stress builds up), and the energy balance of the run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gbmpp import Simulation


def build_packing(width: float, height: float, rmin: float, ratio: float, seed: int) -> Simulation:
    """Discs on a jittered grid (non-overlapping) inside four frictionless walls."""
    rng = np.random.default_rng(seed)
    rmax = ratio * rmin
    pitch = 2.0 * rmax * 1.02
    nx, ny = int(width / pitch), int(height / pitch)
    gx, gy = np.meshgrid(np.arange(nx), np.arange(ny))
    pos = np.column_stack([(gx.ravel() + 0.5) * pitch, (gy.ravel() + 0.5) * pitch])
    radius = rng.uniform(rmin, rmax, size=len(pos))
    pos += rng.uniform(-1, 1, size=pos.shape) * (pitch / 2 - radius)[:, None]

    sim = Simulation(damping=0.7)
    sim.add_discs(pos, radius, density=2650.0)
    sim.set_linear(emod=1e8, kratio=2.5, fric=0.5)
    sim.add_wall((0.0, 0.0), (1.0, 0.0))  # left
    sim.add_wall((nx * pitch, 0.0), (-1.0, 0.0))  # right
    sim.add_wall((0.0, 0.0), (0.0, 1.0))  # bottom platen
    sim.add_wall((0.0, ny * pitch), (0.0, -1.0))  # top platen
    return sim


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=0.04, help="box width [m]")
    ap.add_argument("--height", type=float, default=0.08, help="box height [m]")
    ap.add_argument("--rmin", type=float, default=0.4e-3, help="smallest radius [m]")
    ap.add_argument("--strain", type=float, default=0.35, help="final axial strain")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    sim = build_packing(args.width, args.height, args.rmin, 1.66, args.seed)
    print(f"gbmpp demo: {sim.n_particles} discs, box {args.width * 1e3:.0f} x "
          f"{args.height * 1e3:.0f} mm, linear contacts E* = 100 MPa, mu = 0.5")
    width = sim.wall(1)["point"][0] - sim.wall(0)["point"][0]
    h0 = sim.wall(3)["point"][1] - sim.wall(2)["point"][1]
    speed = 0.1  # m/s, a strain rate of ~1.3 /s: ~400 wave transits over the test
    sim.set_wall_velocity(3, (0.0, -speed))
    n_rows = 25
    print(f"{'axial strain':>14} {'axial stress [kPa]':>20} {'lateral stress [kPa]':>22}")
    sim.run(1)
    e0 = sim.energy()
    for row in range(1, n_rows + 1):
        # run until the platen has moved to the next printed strain (the timestep may change)
        target = h0 * (1.0 - args.strain * row / n_rows)
        while (h := sim.wall(3)["point"][1] - sim.wall(2)["point"][1]) > target:
            sim.run(max(1, int((h - target) / speed / sim.timestep)))
        f = sim.wall_forces()  # force of the particles on each wall; compression positive below
        axial = 0.5 * (f[3, 1] - f[2, 1]) / width
        lateral = 0.5 * (f[1, 0] - f[0, 0]) / h
        print(f"{(h0 - h) / h0:14.4f} {axial / 1e3:20.2f} {lateral / 1e3:22.2f}")
    e = sim.energy()
    stored = e["kinetic"] + e["strain"] - e0["kinetic"] - e0["strain"]
    lost = sum(e[k] - e0[k] for k in ("dissipated_damping", "dissipated_friction"))
    work = sum(e[k] - e0[k] for k in ("work_boundary", "work_body"))
    print(f"energy [J/m]: work in {work:.4g}, stored {stored:.4g}, dissipated {lost:.4g}, "
          f"imbalance {(work - stored - lost) / max(abs(work), 1e-30):+.2%}")
    print(f"{sim.step} steps, dt = {sim.timestep:.3g} s, "
          f"{time.perf_counter() - t0:.1f} s wall time")


if __name__ == "__main__":
    main()
